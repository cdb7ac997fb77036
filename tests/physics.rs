//! Physics of the trajectories the solver produces: chamber mass balance, energy balance, no
//! drift, end stops, the cavitation floor, and each effect doing what its name says.
use hydrowave::model::chamber::P_FLOOR_PA;
use hydrowave::model::params::{input, output, param, N_INPUTS};
use hydrowave::model::{state, Drive, Parameters};
use hydrowave::simulator::{Simulator, DEFAULT_TOLERANCE};

fn params(pairs: &[(usize, f64)]) -> Parameters {
    let mut p = Parameters::default();
    for &(i, v) in pairs {
        p.set(i, v).unwrap();
    }
    p
}

fn sim(p: Parameters) -> Simulator {
    Simulator::new(p, [0.0; N_INPUTS], 0.0, DEFAULT_TOLERANCE).unwrap()
}

/// Closed-loop 37 cm step with external leakage on: large flows, transients and every leak term.
fn busy_params() -> Parameters {
    params(&[
        (param::REFERENCE_KIND, 1.0),
        (param::INITIAL_POSITION, -0.185),
        (param::CYLINDER_EXTERNAL_LEAKAGE, 2e-12),
        (param::CYLINDER_INTERNAL_LEAKAGE, 1e-12),
    ])
}

#[test]
fn each_chamber_conserves_oil_mass() {
    // With a constant bulk modulus the oil density is rho0 exp(p / beta), so the mass in A is
    // proportional to V_A exp(p_A / beta) and changes only by the port and leakage flows.
    let p = busy_params();
    let beta = p.get(param::FLUID_BULK_MODULUS);
    let mut s = sim(p);
    let dt = 1e-5;
    let mass = |s: &Simulator| {
        let x = s.state();
        let (va, vb) = s.rig.chambers.volumes(x[state::POSITION]);
        (
            va * (x[state::PRESSURE_A] / beta).exp(),
            vb * (x[state::PRESSURE_B] / beta).exp(),
        )
    };
    let inflow = |s: &Simulator| {
        let x = s.state();
        let e = s.rig.evaluate(x, &Drive::default());
        let wa = (x[state::PRESSURE_A] / beta).exp();
        let wb = (x[state::PRESSURE_B] / beta).exp();
        (
            wa * (e.flows.q_a() + e.internal_leak - e.external_leak_a),
            wb * (e.flows.q_b() - e.internal_leak - e.external_leak_b),
        )
    };
    let m0 = mass(&s);
    let (mut ia, mut ib, mut throughput) = (0.0, 0.0, 0.0);
    let mut q_prev = inflow(&s);
    for k in 1..=200_000 {
        s.step_to(k as f64 * dt).unwrap();
        let q = inflow(&s);
        ia += 0.5 * (q.0 + q_prev.0) * dt;
        ib += 0.5 * (q.1 + q_prev.1) * dt;
        throughput += 0.5 * (q.0.abs() + q_prev.0.abs()) * dt;
        q_prev = q;
    }
    let m1 = mass(&s);
    let (ea, eb) = ((m1.0 - m0.0) - ia, (m1.1 - m0.1) - ib);
    println!(
        "mass balance over 2 s: A {ea:.3e} m3, B {eb:.3e} m3 of {throughput:.3e} m3 through A"
    );
    assert!(throughput > 1e-4, "the test must move oil: {throughput}");
    assert!(ea.abs() < 1e-5 * throughput && eb.abs() < 1e-5 * throughput);
}

#[test]
fn hydraulic_power_in_equals_losses_pto_and_stored_energy() {
    let p = busy_params();
    let mut s = sim(p);
    let dt = 1e-5;
    // Power terms that depend on the state only, integrated by the trapezoidal rule.
    let powers = |s: &Simulator| {
        let x = s.state();
        let e = s.rig.evaluate(x, &Drive::default());
        let f = &e.flows;
        let throttling = f.q_pa * (e.p_s - e.p_a)
            + f.q_at * (e.p_a - e.p_t)
            + f.q_pb * (e.p_s - e.p_b)
            + f.q_bt * (e.p_b - e.p_t);
        let tank = e.p_t * (f.q_at + f.q_bt);
        let leak = e.internal_leak * (e.p_b - e.p_a)
            + e.external_leak_a * e.p_a
            + e.external_leak_b * e.p_b;
        let v = x[state::VELOCITY];
        let mech = s.rig.rod.viscous_friction * v * v + e.friction * v + e.end_stop * v;
        let pto = e.pto_load * v;
        [
            e.p_s * (f.q_pa + f.q_pb),
            throttling + tank + leak,
            mech,
            pto,
        ]
    };
    let stored_weight = |s: &Simulator| {
        let x = s.state();
        let e = s.rig.evaluate(x, &Drive::default());
        (
            e.volume_a * e.p_a / e.beta_a,
            e.volume_b * e.p_b / e.beta_b,
            x[state::PRESSURE_A],
            x[state::PRESSURE_B],
        )
    };
    let ke = |s: &Simulator| 0.5 * s.rig.rod.mass_kg * s.state()[state::VELOCITY].powi(2);
    let ke0 = ke(&s);
    let mut acc = [0.0; 4];
    let mut compression = 0.0;
    let mut prev = powers(&s);
    let mut w_prev = stored_weight(&s);
    for k in 1..=300_000 {
        s.step_to(k as f64 * dt).unwrap();
        let now = powers(&s);
        for i in 0..4 {
            acc[i] += 0.5 * (now[i] + prev[i]) * dt;
        }
        // Compression work: integral of V p / beta dp along the solver's pressure trajectory.
        let w = stored_weight(&s);
        compression +=
            0.5 * (w.0 + w_prev.0) * (w.2 - w_prev.2) + 0.5 * (w.1 + w_prev.1) * (w.3 - w_prev.3);
        prev = now;
        w_prev = w;
    }
    let d_ke = ke(&s) - ke0;
    let out = acc[1] + acc[2] + acc[3] + compression + d_ke;
    let rel = (acc[0] - out) / acc[0];
    println!(
        "energy over 3 s: in {:.2} J = throttling+leak {:.2} + friction {:.2} + PTO {:.2} + compression {:.3} + kinetic {:.4} (residual {:.2e})",
        acc[0], acc[1], acc[2], acc[3], compression, d_ke, rel
    );
    assert!(
        acc[3] > 0.01 * acc[0],
        "the PTO must take a share of the power"
    );
    assert!(
        rel.abs() < 0.01,
        "energy balance off by {:.3} %",
        100.0 * rel
    );
}

#[test]
fn a_centred_leak_free_valve_does_not_drift() {
    let p = params(&[
        (param::CONTROLLER_MODE, 0.0),
        (param::VALVE_RADIAL_CLEARANCE, 0.0),
        (param::CYLINDER_INTERNAL_LEAKAGE, 0.0),
    ]);
    let mut s = sim(p);
    s.step_to(10.0).unwrap();
    let x = s.state();
    assert!(
        x[state::POSITION].abs() < 1e-12,
        "drift {}",
        x[state::POSITION]
    );
    assert!(
        (x[state::PRESSURE_A] - 50e5).abs() < 1e-3 && (x[state::PRESSURE_B] - 50e5).abs() < 1e-3
    );
}

#[test]
fn end_stops_hold_the_rod_inside_the_stroke() {
    for u in [10.0, -10.0] {
        let mut s = sim(params(&[(param::CONTROLLER_MODE, 0.0)]));
        s.set_input(input::VALVE_COMMAND, u).unwrap();
        let mut extreme = 0.0_f64;
        for k in 1..=5000 {
            s.step_to(k as f64 * 1e-3).unwrap();
            extreme = extreme.max(s.state()[state::POSITION].abs());
        }
        let y = s.state()[state::POSITION];
        println!("command {u} V: rod at {y:.6} m, deepest {extreme:.6} m");
        // Penetration: at most the full supply force over the stop stiffness (about 0.13 mm).
        assert!(extreme < 0.25 + 0.5e-3, "penetration {}", extreme - 0.25);
        assert!((y.abs() - 0.25).abs() < 0.5e-3 && y.signum() == u.signum());
        assert!(s.s.events.end_stop > 0);
    }
}

#[test]
fn the_cavitation_floor_holds() {
    // A closed valve while a co-simulated PTO pulls the rod: chamber B expands and empties.
    let mut s = sim(params(&[
        (param::CONTROLLER_MODE, 0.0),
        (param::PTO_DAMPING, 0.0),
    ]));
    s.set_input(input::PTO_FORCE, -15_000.0).unwrap();
    let mut lowest = f64::INFINITY;
    for k in 1..=2000 {
        s.step_to(k as f64 * 1e-3).unwrap();
        let o = s.outputs();
        lowest = lowest.min(o[output::PRESSURE_A]).min(o[output::PRESSURE_B]);
    }
    println!("lowest chamber pressure {lowest:.1} Pa (floor {P_FLOOR_PA} Pa)");
    assert!(lowest >= P_FLOOR_PA, "{lowest}");
    assert!(
        lowest < P_FLOOR_PA + 1.0,
        "the test must reach the floor: {lowest}"
    );
    assert!(s.s.events.cavitation_floor > 0);
}

/// Spool position `t` s after a 0 -> 5 V step at 10 ms in open loop.
fn spool_after_step(p: Parameters, t: f64) -> f64 {
    let mut s = sim(p);
    s.step_to(0.01).unwrap();
    s.set_input(input::VALVE_COMMAND, 5.0).unwrap();
    s.step_to(0.01 + t).unwrap();
    s.state()[state::SPOOL_POSITION]
}

#[test]
fn dead_time_delays_the_spool_by_exactly_the_dead_time() {
    let base = params(&[(param::CONTROLLER_MODE, 0.0)]);
    let mut delayed = base.clone();
    delayed.set(param::VALVE_DEAD_TIME, 0.0025).unwrap();
    let a = spool_after_step(base, 0.003);
    let b = spool_after_step(delayed.clone(), 0.0055);
    println!(
        "spool 3 ms after the step: {a:.4e} m; with 2.5 ms dead time, 5.5 ms after: {b:.4e} m"
    );
    assert!(a > 1e-4 && (a - b).abs() < 1e-4 * a, "{a} vs {b}");
    assert_eq!(spool_after_step(delayed, 0.0024), 0.0);
}

#[test]
fn overlap_makes_a_dead_band_around_centre() {
    let run = |overlap: f64| {
        let p = params(&[
            (param::CONTROLLER_MODE, 0.0),
            (param::VALVE_OVERLAP, overlap),
        ]);
        let mut s = sim(p);
        s.set_input(input::VALVE_COMMAND, 0.8).unwrap(); // 0.08 mm of spool travel
        s.step_to(1.0).unwrap();
        s.state()[state::POSITION]
    };
    let (open, band) = (run(0.0), run(0.1e-3));
    println!("0.8 V for 1 s: {open:.5} m without overlap, {band:.2e} m with 0.1 mm overlap");
    assert!(open > 5e-3);
    assert!(band.abs() < 0.01 * open);
}

#[test]
fn coulomb_friction_adds_its_force_to_the_piston_at_steady_velocity() {
    let run = |fc: f64| {
        let p = params(&[
            (param::CONTROLLER_MODE, 0.0),
            (param::FRICTION_COULOMB, fc),
            (param::FRICTION_STATIC, 1.3 * fc),
        ]);
        let mut s = sim(p);
        s.set_input(input::VALVE_COMMAND, 3.0).unwrap();
        s.step_to(0.8).unwrap();
        let o = s.outputs();
        (o[output::PISTON_FORCE], o[output::VELOCITY])
    };
    let ((f0, v0), (f1, v1)) = (run(0.0), run(300.0));
    println!("3 V open loop: piston force {f0:.1} N at {v0:.4} m/s; with 300 N Coulomb friction {f1:.1} N at {v1:.4} m/s");
    // At steady velocity the extra piston force is the friction less the load the lost speed sheds.
    let shed = (1500.0 + 10000.0) * (v0 - v1);
    assert!(
        ((f1 - f0) - (300.0 - shed)).abs() < 5.0,
        "{} vs {}",
        f1 - f0,
        300.0 - shed
    );
}

#[test]
fn entrained_air_softens_the_oil_most_at_low_pressure() {
    let mut p = Parameters::default();
    p.set(param::FLUID_AIR_FRACTION, 0.01).unwrap();
    let f = hydrowave::model::chamber::Fluid::new(&p);
    let (low, high) = (
        f.effective_bulk_modulus(5e5),
        f.effective_bulk_modulus(100e5),
    );
    println!(
        "beta_e with 1 % air: {:.3e} Pa at 5 bar, {:.3e} Pa at 100 bar",
        low, high
    );
    assert!(low < 0.3 * 1.2e9 && high > 0.8 * 1.2e9 && high < 1.2e9);
    let none = hydrowave::model::chamber::Fluid::new(&Parameters::default());
    assert_eq!(none.effective_bulk_modulus(5e5), 1.2e9);
}

#[test]
fn a_small_pump_makes_the_supply_droop_and_the_relief_caps_it() {
    let run = |pump_flow: f64| {
        let p = params(&[
            (param::CONTROLLER_MODE, 0.0),
            (param::SUPPLY_MODEL, 1.0),
            (param::SUPPLY_PUMP_FLOW, pump_flow),
        ]);
        let mut s = sim(p);
        s.step_to(0.5).unwrap();
        let closed = s.outputs()[output::SUPPLY_PRESSURE];
        s.set_input(input::VALVE_COMMAND, 10.0).unwrap();
        s.step_to(1.0).unwrap();
        (closed, s.outputs()[output::SUPPLY_PRESSURE])
    };
    let (closed, open) = run(4e-4);
    let (_, small_open) = run(1e-4);
    println!(
        "24 L/min pump: {:.2} bar closed, {:.2} bar open; 6 L/min pump open: {:.2} bar",
        closed * 1e-5,
        open * 1e-5,
        small_open * 1e-5
    );
    // Closed valve: the whole pump flow passes the relief, p_S sits about 3.9 bar above its setting.
    assert!((closed - 103.9e5).abs() < 0.3e5, "{closed}");
    assert!(open > 100e5 && small_open < 0.7 * 100e5);
}

/// A closed-loop 37 cm step run until it has settled: position, chamber pressures, spool and
/// command at the end.
fn step_end(p: Parameters, pto_force: f64) -> [f64; 5] {
    let mut inputs = [0.0; N_INPUTS];
    inputs[input::PTO_FORCE] = pto_force;
    let mut s = Simulator::new(p, inputs, 0.0, 1e-8).unwrap();
    s.step_to(10.0).unwrap();
    let o = s.outputs();
    [
        o[output::POSITION],
        o[output::PRESSURE_A],
        o[output::PRESSURE_B],
        o[output::SPOOL_POSITION],
        o[output::COMMAND],
    ]
}

#[test]
fn a_constant_correction_enters_its_balance_as_the_docs_say() {
    use hydrowave::model::correction::{Balance, Form};
    let slot = |b: Balance, c: f64| {
        let i = b.slot_parameter(0);
        vec![(i, Form::Constant.code() as f64), (i + 1, c)]
    };
    let with = |extra: Vec<(usize, f64)>| {
        let mut pairs = vec![
            (param::REFERENCE_KIND, 1.0),
            (param::INITIAL_POSITION, -0.185),
        ];
        pairs.extend(extra);
        params(&pairs)
    };
    let close = |a: [f64; 5], b: [f64; 5], what: &str| {
        let scale = [1e-7, 1.0, 1.0, 1e-9, 1e-6];
        for i in 0..5 {
            assert!(
                (a[i] - b[i]).abs() < scale[i],
                "{what}: {a:?} against {b:?}"
            );
        }
    };
    let nominal = step_end(with(vec![]), 0.0);
    // A force of +300 N on the rod is a PTO force of -300 N; it moves the load pressure.
    let force = step_end(with(slot(Balance::Force, 300.0)), 0.0);
    close(force, step_end(with(vec![]), -300.0), "force");
    assert!((force[2] - force[1] - (nominal[2] - nominal[1])).abs() > 1e5);
    // +5 bar at the valve's P port is a supply 5 bar higher.
    let supply = step_end(with(slot(Balance::Supply, 5e5)), 0.0);
    close(
        supply,
        step_end(with(vec![(param::SUPPLY_PRESSURE, 105e5)]), 0.0),
        "supply",
    );
    // A spool correction of 0.5 V is a valve that moves as if its command were 0.5 V higher:
    // the loop's integrator settles the command 0.5 V lower, the spool where it was.
    let spool = step_end(with(slot(Balance::Spool, 0.5)), 0.0);
    assert!(
        (spool[0] - nominal[0]).abs() < 5e-4,
        "{spool:?} {nominal:?}"
    );
    assert!(
        (spool[4] - (nominal[4] - 0.5)).abs() < 0.01,
        "{spool:?} {nominal:?}"
    );
    // A flow into A and out of B pushes the rod as a leak path would: the loop holds the
    // position with the spool off centre.
    let mut pair = slot(Balance::FlowA, 2e-6);
    let b = Balance::FlowB.slot_parameter(0);
    pair.extend([(b, Form::Constant.code() as f64), (b + 1, -2e-6)]);
    let flows = step_end(with(pair), 0.0);
    assert!(
        (flows[0] - nominal[0]).abs() < 5e-4,
        "{flows:?} {nominal:?}"
    );
    assert!(
        (flows[3] - nominal[3]).abs() > 1e-7,
        "{flows:?} {nominal:?}"
    );
}

fn standing_differential() -> Parameters {
    params(&[
        (param::CYLINDER_ROD_A, 0.0),
        (param::LOAD_INCLINATION, std::f64::consts::FRAC_PI_2),
        (param::LOAD_MASS, 100.0),
        (param::CONTROLLER_MODE, 0.0),
    ])
}

/// The fully open valve drives the rod at the speed the capacity formula says, each way: a
/// differential cylinder standing with 100 kg lifts slower than it lowers; the paper's rig is
/// symmetric.
#[test]
fn a_standing_differential_cylinder_lifts_slower_than_it_lowers() {
    let rig = hydrowave::model::Rig::new(standing_differential()).unwrap();
    let (up, down) = rig.velocity_capacities_m_s();
    let paper = hydrowave::model::Rig::new(Parameters::default()).unwrap();
    let (pu, pd) = paper.velocity_capacities_m_s();
    println!("capacity up {up:.4} m/s, down {down:.4} m/s; paper rig {pu:.4} / {pd:.4} m/s");
    assert!((pu - pd).abs() < 1e-12 && (pu - 0.19).abs() < 0.01);
    assert!(up < 0.13 && down > 0.15 && down > 1.2 * up, "{up} {down}");
    // Simulated: the valve fully open each way from mid-stroke, 0.5 s with no PTO.
    for (u, capacity) in [(10.0, up), (-10.0, down)] {
        let mut p = standing_differential();
        p.set(param::PTO_DAMPING, 0.0).unwrap();
        p.set(param::LOAD_VISCOUS_FRICTION, 0.0).unwrap();
        let mut s = sim(p);
        s.set_input(input::VALVE_COMMAND, u).unwrap();
        s.step_to(0.3).unwrap();
        let v = s.outputs()[output::VELOCITY].abs();
        println!("command {u} V: {v:.4} m/s (capacity {capacity:.4} m/s)");
        assert!(
            (v - capacity).abs() < 0.1 * capacity,
            "{v} against {capacity}"
        );
    }
}

/// The weight acts towards -y with m g sin(inclination): from the pressures the initial rule
/// gives, the standing rod starts at rest (only the centred valve's leakage lets it creep), where
/// from the default 50/50 bar it sags at once.
#[test]
fn the_holding_pressures_keep_a_standing_rod_at_rest() {
    let after = |p: Parameters| {
        let mut s = sim(p);
        s.step_to(0.05).unwrap();
        s.outputs()[output::POSITION]
    };
    let mut held = standing_differential();
    hydrowave::model::initial::hold_the_load_unless_stated(&mut held, false).unwrap();
    let y_held = after(held);
    let y_sag = after(standing_differential());
    println!("after 50 ms: held {y_held:e} m, from 50/50 bar {y_sag:e} m");
    assert!(y_held.abs() < 0.1 * y_sag.abs(), "{y_held} against {y_sag}");
    assert!(y_sag < -2e-4, "{y_sag}");
}

/// The outputs read without the right-hand side (a replay's rows, a getter asking for sensors
/// only) are bit for bit those of the full evaluation, with a pump supply whose pressure moves,
/// and every output left out is one `needs_evaluation` names.
#[test]
fn sensed_outputs_are_the_full_outputs_but_for_the_evaluated_ones() {
    use hydrowave::model::params::N_OUTPUTS;
    use hydrowave::simulator::needs_evaluation;
    let mut p = busy_params();
    p.set(param::SUPPLY_MODEL, 1.0).unwrap();
    let mut s = sim(p);
    for k in 1..=400 {
        s.step_to(k as f64 * 5e-3).unwrap();
        let (full, sensed) = (s.outputs(), s.sensed_outputs());
        for i in 0..N_OUTPUTS {
            if needs_evaluation(i) {
                assert_eq!(sensed[i], 0.0, "output {i}");
            } else {
                assert_eq!(sensed[i].to_bits(), full[i].to_bits(), "output {i}");
            }
        }
    }
    let s_out = s.outputs();
    assert!(s_out[output::FLOW_A] != 0.0 && s_out[output::PISTON_FORCE] != 0.0);
}
