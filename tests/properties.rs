//! Property tests of the model's invariants over random parameter sets inside the documented
//! ranges (modelDescription.xml): pressures never below the vapour floor, the rod inside the
//! stroke plus what the end stops let it penetrate, and each chamber's oil mass balanced.
use hydrowave::model::chamber::P_FLOOR_PA;
use hydrowave::model::consistency::{end_stop_swept_volume_m3, largest_load_mass_kg};
use hydrowave::model::params::{input, param, parameter_info, N_INPUTS, N_PARAMS};
use hydrowave::model::{state, Drive, Parameters, Rig, N_STATES};

use hydrowave::simulator::{Simulator, DEFAULT_TOLERANCE};
use hydrowave::solver::{OdeSystem, Rosenbrock23};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

/// The rig's states plus two mass quadratures.
const WITH_MASS: usize = N_STATES + 2;
/// Where the quadratures of chamber A and B sit.
const MASS_A: usize = N_STATES;
const MASS_B: usize = N_STATES + 1;

/// Selectors and options a random draw should not flip.
const KEEP: [usize; 7] = [
    param::CONTROLLER_MODE,
    param::REFERENCE_KIND,
    param::SUPPLY_MODEL,
    param::WAVE_COMPONENTS,
    param::WAVE_SEED,
    param::CONTROLLER_SAMPLE_TIME,
    param::FLUID_AIR_FRACTION,
];

/// A value inside [min, max]: log-uniform where the range spans decades above zero.
fn draw(index: usize, u: f64) -> f64 {
    let v = parameter_info(index);
    if v.min > 0.0 && v.max / v.min > 100.0 {
        (v.min.ln() + u * (v.max.ln() - v.min.ln())).exp()
    } else {
        v.min + u * (v.max - v.min)
    }
}

fn random_parameters(us: &[f64], mode: f64, supply: f64, air: f64) -> Option<Parameters> {
    let mut p = Parameters::default();
    for (i, &u) in us.iter().enumerate().take(N_PARAMS) {
        // The correction terms stay off: these are the properties of the physical model.
        let info = parameter_info(i);
        if !KEEP.contains(&i)
            && !info.name.starts_with("correction.")
            && info.kind == hydrowave::model::params::VarKind::Real
        {
            p.set(i, draw(i, u)).ok()?;
        }
    }
    p.set(param::CONTROLLER_MODE, mode).ok()?;
    p.set(param::SUPPLY_MODEL, supply).ok()?;
    p.set(param::FLUID_AIR_FRACTION, air).ok()?;
    p.set(param::REFERENCE_KIND, 1.0).ok()?;
    // Relations no single range expresses: draw these inside the others.
    for rod in [param::CYLINDER_ROD, param::CYLINDER_ROD_A] {
        p.set(rod, us[rod] * 0.9 * p.get(param::CYLINDER_BORE))
            .ok()?;
    }
    p.set(
        param::VALVE_OVERLAP,
        us[param::VALVE_OVERLAP] * 0.5 * p.get(param::VALVE_MAX_STROKE),
    )
    .ok()?;
    let tank = (us[param::SUPPLY_TANK_PRESSURE] * 0.5 * p.get(param::SUPPLY_PRESSURE)).min(1e6);
    p.set(param::SUPPLY_TANK_PRESSURE, tank).ok()?;
    // The initial position must lie in the stroke, the pressures at or above the floor.
    let half = p.get(param::CYLINDER_STROKE) / 2.0;
    p.set(param::INITIAL_POSITION, (us[0] - 0.5) * half).ok()?;
    p.set(param::REFERENCE_STEP_SIZE, (us[1] - 0.5) * 2.0 * half)
        .ok()?;
    p.set(param::REFERENCE_STEP_TIME, 0.01).ok()?;
    // The dead volume must hold the oil the piston sweeps into an end stop, and the supply the
    // load's weight (rules of check_consistency): lift a drawn volume that is too small, and
    // draw the mass below what the supply holds, inside their ranges.
    let swept = end_stop_swept_volume_m3(&p);
    if p.get(param::CYLINDER_DEAD_VOLUME) <= 2.0 * swept {
        p.set(param::CYLINDER_DEAD_VOLUME, swept * (4.0 + 2.0 * us[2]))
            .ok()?;
    }
    let heaviest = largest_load_mass_kg(&p).min(parameter_info(param::LOAD_MASS).max);
    if p.get(param::LOAD_MASS) > heaviest {
        p.set(param::LOAD_MASS, heaviest * us[param::LOAD_MASS].max(1e-6))
            .ok()?;
    }
    p.check_consistency().ok()?;
    Some(p)
}

fn run(
    p: Parameters,
    tol: f64,
    commands: &[f64],
    dt: f64,
    steps_per_command: usize,
    mut check: impl FnMut(&Simulator),
) {
    let mut s = Simulator::new(p, [0.0; N_INPUTS], 0.0, tol).unwrap();
    let mut k = 0;
    for &u in commands {
        s.set_input(input::VALVE_COMMAND, u).unwrap();
        for _ in 0..steps_per_command {
            k += 1;
            // A solver failure is a value, not a panic; the state it leaves stays checkable.
            if s.step_to(k as f64 * dt).is_err() {
                check(&s);
                return;
            }
            check(&s);
        }
    }
}

proptest! {
    // A fixed seed: every run draws the same parameter sets (set PROPTEST_RNG_SEED to explore).
    #![proptest_config(ProptestConfig { cases: 48, rng_seed: RngSeed::Fixed(20_261_213), .. ProptestConfig::default() })]

    #[test]
    fn pressures_stay_above_the_floor_and_the_rod_inside_the_stroke(
        us in prop::collection::vec(0.0..1.0f64, N_PARAMS),
        commands in prop::collection::vec(-12.0..12.0f64, 10),
        mode in 0u8..2, supply in 0u8..2, air in prop::sample::select(vec![0.0, 0.005, 0.05]),
    ) {
        let p = random_parameters(&us, mode as f64, supply as f64, air);
        prop_assume!(p.is_some());
        let p = p.unwrap();
        let rig = hydrowave::model::Rig::new(p.clone()).unwrap();
        let (a_p, k, m) = (rig.chambers.larger_area_m2(), rig.rod.stop_stiffness, rig.rod.mass_kg);
        let half = rig.chambers.half_stroke_m;
        // The largest force the oil can exert, and the speed the valve allows: the stop's static
        // deflection under that force plus the dynamic overshoot of that speed into it.
        let p_max = p.get(param::SUPPLY_PRESSURE).max(p.get(param::INITIAL_PRESSURE_A)).max(p.get(param::INITIAL_PRESSURE_B)) * 1.2 + 1e6;
        let f_max = a_p * (p_max - P_FLOOR_PA) + rig.rod.weight_n.abs();
        let v_max = 4.0 * rig.velocity_capacity_m_s().max(1.0);
        let penetration = 2.0 * f_max / k + v_max * (m / k).sqrt();
        let mut worst_p = f64::INFINITY;
        let mut worst_y = 0.0_f64;
        run(p, DEFAULT_TOLERANCE, &commands, 1e-3, 20, |s| {
            let x = s.state();
            worst_p = worst_p.min(x[state::PRESSURE_A]).min(x[state::PRESSURE_B]);
            worst_y = worst_y.max(x[state::POSITION].abs());
        });
        prop_assert!(worst_p >= P_FLOOR_PA, "pressure {} below the floor", worst_p);
        prop_assert!(worst_y <= half + penetration, "rod at {} m, stroke +-{} m, allowed penetration {} m", worst_y, half, penetration);
    }

    #[test]
    fn each_chamber_balances_its_oil_mass(
        us in prop::collection::vec(0.0..1.0f64, N_PARAMS),
        commands in prop::collection::vec(-10.0..10.0f64, 8),
    ) {
        let p = random_parameters(&us, 0.0, 0.0, 0.0);
        prop_assume!(p.is_some());
        let rig = Rig::new(p.unwrap()).unwrap();
        let beta = rig.fluid.bulk_modulus_pa;
        // The rig's states plus the two mass inflows, integrated by the same error-controlled
        // solver: the balance then tests the equations, free of any quadrature of samples.
        let mut x = [0.0; WITH_MASS];
        x[..N_STATES].copy_from_slice(&rig.initial_state());
        let mass = |x: &[f64; WITH_MASS]| {
            let (va, vb) = rig.chambers.volumes(x[state::POSITION]);
            (va * (x[state::PRESSURE_A] / beta).exp(), vb * (x[state::PRESSURE_B] / beta).exp())
        };
        let m0 = mass(&x);
        let solver = Rosenbrock23::<WITH_MASS> { rtol: 1e-9, atol: [1e-12, 1e-9, 1e-2, 1e-2, 1e-10, 1e-9, 1e-2, 1e-2, 1e-12, 1e-15, 1e-15], max_steps: 2_000_000 };
        let mut h = 1e-6;
        let floored = std::cell::Cell::new(false);
        for (k, &u) in commands.iter().enumerate() {
            let drive = Drive { command_v: rig.valve.clamp_command(u), ..Drive::default() };
            let sys = WithMass { rig: &rig, drive, beta, floored: &floored };
            let r = solver.integrate(&sys, &mut x, k as f64 * 0.01, (k + 1) as f64 * 0.01, &mut h);
            prop_assume!(r.is_ok());
        }
        // Vaporisation below the floor is outside the liquid mass balance.
        prop_assume!(!floored.get());
        let m1 = mass(&x);
        let (ea, eb) = ((m1.0 - m0.0) - x[MASS_A], (m1.1 - m0.1) - x[MASS_B]);
        // What the pressure tolerance (1e-2 Pa) leaves unresolved in the mass, with margin.
        let resolution = 1e3 * (m0.0 + m0.1) * 1e-2 / beta;
        let allowed = 1e-5 * ((m1.0 - m0.0).abs() + (m1.1 - m0.1).abs() + x[MASS_A].abs() + x[MASS_B].abs()) + resolution;
        prop_assert!(ea.abs() < allowed && eb.abs() < allowed, "mass error A {} B {}, allowed {}; final state {:?}; {:?}", ea, eb, allowed, x, [param::FLUID_BULK_MODULUS, param::CYLINDER_DEAD_VOLUME, param::CYLINDER_BORE, param::CYLINDER_STROKE, param::LOAD_MASS, param::CYLINDER_END_STOP_STIFFNESS, param::SUPPLY_PRESSURE, param::INITIAL_PRESSURE_A, param::INITIAL_PRESSURE_B].map(|i| (parameter_info(i).name, rig.params.get(i))));
    }
}

/// The rig plus two quadrature states: d/dt of the oil mass (per rho0) entering each chamber.
struct WithMass<'a> {
    rig: &'a Rig,
    drive: Drive,
    beta: f64,
    /// Set when the right-hand side saw a pressure on the vapour floor.
    floored: &'a std::cell::Cell<bool>,
}

impl OdeSystem<WITH_MASS> for WithMass<'_> {
    fn rhs(&self, x: &[f64; WITH_MASS], dx: &mut [f64; WITH_MASS]) {
        let mut s = [0.0; N_STATES];
        s.copy_from_slice(&x[..N_STATES]);
        let e = self.rig.evaluate(&s, &self.drive);
        if s[state::PRESSURE_A] <= P_FLOOR_PA || s[state::PRESSURE_B] <= P_FLOOR_PA {
            self.floored.set(true);
        }
        dx[..N_STATES].copy_from_slice(&e.derivative);
        dx[MASS_A] = (x[state::PRESSURE_A] / self.beta).exp()
            * (e.flows.q_a() + e.internal_leak - e.external_leak_a);
        dx[MASS_B] = (x[state::PRESSURE_B] / self.beta).exp()
            * (e.flows.q_b() - e.internal_leak - e.external_leak_b);
    }
}
