//! The analytic Jacobian df/dx of the right-hand side in `mod.rs`, term by term from the same
//! component equations. `tests` below checks it against finite differences.

use super::chamber::P_FLOOR_PA;
use super::correction::Balance;
use super::counterbalance::Line;
use super::orifice::ValveFlows;
use super::supply::SupplyModel;
use super::{state::*, Drive, Rig, State, N_STATES};
use nalgebra::SMatrix;

pub type Jacobian = SMatrix<f64, N_STATES, N_STATES>;

/// Adds `factor` times `gradient` to row `row`.
fn add_row(jac: &mut Jacobian, row: usize, factor: f64, gradient: &State) {
    for (c, g) in gradient.iter().enumerate() {
        jac[(row, c)] += factor * g;
    }
}

/// How the flow into one chamber (or into a counterbalance line) moves with the states: by the
/// spool, by its own pressure, by the other chamber's, by the counterbalance line's, and the
/// factor of d p_S / dx.
#[derive(Clone, Copy, Default)]
struct InflowSlopes {
    spool: f64,
    own: f64,
    other: f64,
    line: f64,
    supply: f64,
}

/// A valve port's net flow, Q_P - Q_T - Q_F: its slopes by the spool and by the port's
/// pressure; its supply edge's by p_S and by the spool.
#[derive(Clone, Copy)]
struct PortSlopes {
    spool: f64,
    port: f64,
    supply: f64,
    supply_spool: f64,
}

impl PortSlopes {
    fn into_chamber(self) -> InflowSlopes {
        InflowSlopes {
            spool: self.spool,
            own: self.port,
            supply: self.supply,
            ..InflowSlopes::default()
        }
    }
}

/// The valve's flows and the slopes of its two port flows.
struct ValveSlopes {
    flows: ValveFlows,
    a: PortSlopes,
    b: PortSlopes,
}

impl Rig {
    /// The valve's edge flows at spool position `xv` under the supply `p_s` and the (floored)
    /// port pressures, and how each port's net flow moves.
    fn valve_slopes(&self, xv: f64, p_s: f64, port_a: f64, port_b: f64) -> ValveSlopes {
        let o = &self.orifices;
        let p_t = self.supply.tank_pressure_pa;
        let x_open = self.valve.opening(xv);
        let dx = if xv.abs() < self.valve.max_stroke_m {
            1.0
        } else {
            0.0
        };
        let (s_pos, s_neg) = (x_open - o.overlap_m, -x_open - o.overlap_m);
        let (a_pos, a_neg) = (o.area(s_pos), o.area(s_neg));
        let da_pos = o.area_slope(s_pos) * dx;
        let da_neg = -o.area_slope(s_neg) * dx;
        let ([dp_pa, dp_pb], [c_a, c_b]) = o.supply_drops(p_s, port_a, port_b);
        let (dp_at, dp_bt) = (port_a - p_t, port_b - p_t);
        let edges = o.edge_slopes([a_neg, a_pos, a_pos, a_neg], [dp_pa, dp_at, dp_pb, dp_bt]);
        let [q_pa, q_at, q_pb, q_bt] = edges.flow;
        let [mut g_pa, g_at, mut g_pb, g_bt] = edges.per_drop;
        if o.compensator_margin_pa.is_some() {
            g_pa *= c_a;
            g_pb *= c_b;
        }
        let [per_a_pa, per_a_at, per_a_pb, per_a_bt] = edges.per_area;
        // The float centre's edges to tank (nothing with a closed centre).
        let (a_f, da_f) = o.float_area(x_open);
        let ((q_fa, per_a_fa, g_fa), (q_fb, per_a_fb, g_fb)) = if a_f > 0.0 {
            (o.flow_slopes(a_f, dp_at), o.flow_slopes(a_f, dp_bt))
        } else {
            ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
        };
        let port =
            |q_p_dx: f64, q_t_dx: f64, q_f_dx: f64, g_p: f64, g_t: f64, g_f: f64| PortSlopes {
                spool: q_p_dx - q_t_dx - q_f_dx,
                port: -g_p - g_t - g_f,
                supply: g_p,
                supply_spool: q_p_dx,
            };
        ValveSlopes {
            flows: ValveFlows {
                q_pa,
                q_at,
                q_pb,
                q_bt,
                q_fa,
                q_fb,
            },
            a: port(
                per_a_pa * da_neg,
                per_a_at * da_pos,
                per_a_fa * da_f * dx,
                g_pa,
                g_at,
                g_fa,
            ),
            b: port(
                per_a_pb * da_pos,
                per_a_bt * da_neg,
                per_a_fb * da_f * dx,
                g_pb,
                g_bt,
                g_fb,
            ),
        }
    }

    /// Fills `jac` with df/dx at `x` under `drive`; `f` is the right-hand side there (for the
    /// floor clamps). The command and the PTO force enter f additively, so df/dx depends on the
    /// drive only through the correction terms.
    pub fn jacobian(&self, x: &State, f: &State, drive: &Drive, jac: &mut Jacobian) {
        *jac = Jacobian::zeros();
        let (ch, rod) = (&self.chambers, &self.rod);
        let (a_a, a_b) = (ch.area_a_m2, ch.area_b_m2);
        let pump = self.supply.model == SupplyModel::Pump;
        // A floored pressure is constant for the equations that use it.
        let live = |i: usize| x[i] > P_FLOOR_PA;
        let (pa_live, pb_live) = (live(PRESSURE_A), live(PRESSURE_B));
        let ps_live = pump && live(SUPPLY_PRESSURE);
        let line_live = self.counterbalance.is_some() && live(LINE_PRESSURE);
        let corr = self.corrections.amounts(x, drive);
        let p_line = self.supply_pressure(x);
        let p_s = p_line + corr.of(Balance::Supply);
        // d p_S / dx as the valve sees it: the pump line's state and the supply corrections.
        let mut dps = *corr.gradient_of(Balance::Supply);
        if ps_live {
            dps[SUPPLY_PRESSURE] += 1.0;
        }
        let p_a = x[PRESSURE_A].max(P_FLOOR_PA);
        let p_b = x[PRESSURE_B].max(P_FLOOR_PA);
        let (y, v) = (x[POSITION], x[VELOCITY]);

        // Spool.
        let w = self.valve.omega_n;
        jac[(SPOOL_POSITION, SPOOL_VELOCITY)] = 1.0;
        jac[(SPOOL_VELOCITY, SPOOL_POSITION)] = -w * w;
        jac[(SPOOL_VELOCITY, SPOOL_VELOCITY)] = -2.0 * self.valve.zeta * w;
        let spool_gain = w * w * self.valve.gain_m_per_v;
        add_row(
            jac,
            SPOOL_VELOCITY,
            spool_gain,
            corr.gradient_of(Balance::Spool),
        );

        let (port_a, port_b) = self.port_pressures(x);
        let (port_a, port_b) = (port_a.max(P_FLOOR_PA), port_b.max(P_FLOOR_PA));
        let valve = self.valve_slopes(x[SPOOL_POSITION], p_s, port_a, port_b);
        let flows = valve.flows;
        // Which state each port's pressure is, and what flows into each chamber.
        let (mut col_a, mut col_b) = (PRESSURE_A, PRESSURE_B);
        let (mut in_a, mut in_b) = (valve.a.into_chamber(), valve.b.into_chamber());
        let (mut q_in_a, mut q_in_b) = (flows.q_a(), flows.q_b());
        if let Some(cb) = &self.counterbalance {
            let p_l = x[LINE_PRESSURE].max(P_FLOOR_PA);
            let (port, chamber, pilot) = match cb.line {
                Line::A => (valve.a, p_a, port_b),
                Line::B => (valve.b, p_b, port_a),
            };
            let q = cb.flow(&self.orifices, p_l, chamber, pilot);
            let through = InflowSlopes {
                own: q.per_chamber,
                other: q.per_pilot,
                line: q.per_line,
                ..InflowSlopes::default()
            };
            match cb.line {
                Line::A => (col_a, in_a, q_in_a) = (LINE_PRESSURE, through, q.flow),
                Line::B => (col_b, in_b, q_in_b) = (LINE_PRESSURE, through, q.flow),
            }
            let (own, other) = match cb.line {
                Line::A => (PRESSURE_A, PRESSURE_B),
                Line::B => (PRESSURE_B, PRESSURE_A),
            };
            if !(x[LINE_PRESSURE] <= P_FLOOR_PA && f[LINE_PRESSURE] == 0.0) {
                let k = cb.stiffness_pa_per_m3();
                jac[(LINE_PRESSURE, SPOOL_POSITION)] = k * port.spool;
                if line_live {
                    jac[(LINE_PRESSURE, LINE_PRESSURE)] = k * (port.port - q.per_line);
                }
                if live(own) {
                    jac[(LINE_PRESSURE, own)] = -k * q.per_chamber;
                }
                if live(other) {
                    jac[(LINE_PRESSURE, other)] = -k * q.per_pilot;
                }
                add_row(jac, LINE_PRESSURE, k * port.supply, &dps);
            }
        }

        // Chambers.
        let (va, vb) = ch.volumes(y);
        let (ba, bb) = (
            self.fluid.effective_bulk_modulus(p_a),
            self.fluid.effective_bulk_modulus(p_b),
        );
        let (gi, ge) = (ch.internal_leakage, ch.external_leakage);
        let n_a = q_in_a + a_a * v + gi * (p_b - p_a) - ge * p_a + corr.of(Balance::FlowA);
        let n_b = q_in_b - a_b * v - gi * (p_b - p_a) - ge * p_b + corr.of(Balance::FlowB);
        let (ka, kb) = (ba / va, bb / vb);
        let row_a_active = !(x[PRESSURE_A] <= P_FLOOR_PA && f[PRESSURE_A] == 0.0);
        let row_b_active = !(x[PRESSURE_B] <= P_FLOOR_PA && f[PRESSURE_B] == 0.0);
        if row_a_active {
            jac[(PRESSURE_A, SPOOL_POSITION)] = ka * in_a.spool;
            if pa_live {
                jac[(PRESSURE_A, PRESSURE_A)] = ka * (in_a.own - gi - ge)
                    + n_a / va * self.fluid.effective_bulk_modulus_slope(p_a);
            }
            if pb_live {
                jac[(PRESSURE_A, PRESSURE_B)] = ka * (gi + in_a.other);
            }
            if line_live {
                jac[(PRESSURE_A, LINE_PRESSURE)] = ka * in_a.line;
            }
            jac[(PRESSURE_A, POSITION)] = n_a * ba * a_a / (va * va);
            jac[(PRESSURE_A, VELOCITY)] = ka * a_a;
            add_row(jac, PRESSURE_A, ka * in_a.supply, &dps);
            add_row(jac, PRESSURE_A, ka, corr.gradient_of(Balance::FlowA));
        }
        if row_b_active {
            jac[(PRESSURE_B, SPOOL_POSITION)] = kb * in_b.spool;
            if pb_live {
                jac[(PRESSURE_B, PRESSURE_B)] = kb * (in_b.own - gi - ge)
                    + n_b / vb * self.fluid.effective_bulk_modulus_slope(p_b);
            }
            if pa_live {
                jac[(PRESSURE_B, PRESSURE_A)] = kb * (gi + in_b.other);
            }
            if line_live {
                jac[(PRESSURE_B, LINE_PRESSURE)] = kb * in_b.line;
            }
            jac[(PRESSURE_B, POSITION)] = -n_b * bb * a_b / (vb * vb);
            jac[(PRESSURE_B, VELOCITY)] = -kb * a_b;
            add_row(jac, PRESSURE_B, kb * in_b.supply, &dps);
            add_row(jac, PRESSURE_B, kb, corr.gradient_of(Balance::FlowB));
        }

        // Rod.
        let m = rod.mass_kg;
        jac[(POSITION, VELOCITY)] = 1.0;
        let (stop_dy, stop_dv) = rod.end_stop_slopes(y, v);
        if pa_live {
            jac[(VELOCITY, PRESSURE_A)] = -a_a / m;
        }
        if pb_live {
            jac[(VELOCITY, PRESSURE_B)] = a_b / m;
        }
        jac[(VELOCITY, POSITION)] = (-self.pto.stiffness - stop_dy) / m;
        let [df_dv, df_dz, dz_dv, dz_dz] = rod.friction_slopes(v, x[BRISTLE_DEFLECTION]);
        jac[(VELOCITY, VELOCITY)] =
            (-rod.viscous_friction - df_dv - self.pto.damping - stop_dv) / m;
        if rod.has_bristles() {
            jac[(VELOCITY, BRISTLE_DEFLECTION)] = -df_dz / m;
            jac[(BRISTLE_DEFLECTION, VELOCITY)] = dz_dv;
            jac[(BRISTLE_DEFLECTION, BRISTLE_DEFLECTION)] = dz_dz;
        }
        add_row(jac, VELOCITY, 1.0 / m, corr.gradient_of(Balance::Force));

        // Pump supply: it feeds the supply edges, whose drops see the ports' pressures.
        if pump && !(x[SUPPLY_PRESSURE] <= P_FLOOR_PA && f[SUPPLY_PRESSURE] == 0.0) {
            let k = self.supply.bulk_modulus_pa / self.supply.line_volume_m3;
            let (sa, sb) = (valve.a.supply, valve.b.supply);
            jac[(SUPPLY_PRESSURE, SPOOL_POSITION)] =
                -k * (valve.a.supply_spool + valve.b.supply_spool);
            add_row(jac, SUPPLY_PRESSURE, -k * (sa + sb), &dps);
            if ps_live {
                jac[(SUPPLY_PRESSURE, SUPPLY_PRESSURE)] -= k * self.supply.relief_slope(p_line);
            }
            if live(col_a) {
                jac[(SUPPLY_PRESSURE, col_a)] = k * sa;
            }
            if live(col_b) {
                jac[(SUPPLY_PRESSURE, col_b)] = k * sb;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::params::param;
    use crate::model::Drive;
    use crate::model::Parameters;
    use crate::solver::OdeSystem;

    fn rig(pairs: &[(usize, f64)]) -> Rig {
        let mut p = Parameters::default();
        for &(i, v) in pairs {
            p.set(i, v).unwrap();
        }
        Rig::new(p).unwrap()
    }

    /// Model.md section 12's hardware on a pump: a counterbalance valve in `line` (1 A, 2 B)
    /// whose pilot cracks within the test states' pressures.
    fn other_hardware(line: f64) -> Rig {
        rig(&[
            (param::SUPPLY_MODEL, 1.0),
            (param::VALVE_RATED_FLOW, 6.667e-4),
            (param::VALVE_COMPENSATOR_MARGIN, 10e5),
            (param::VALVE_FLOAT_CENTRE_AREA, 1e-5),
            (param::VALVE_OVERLAP, 2e-5),
            (param::COUNTERBALANCE_LINE, line),
            (param::COUNTERBALANCE_CRACKING_PRESSURE, 200e5),
            (param::COUNTERBALANCE_PILOT_RATIO, 3.0),
        ])
    }

    /// A rig with a correction term in every balance (both slots), ideal or pump supply; `late`
    /// puts the drifting and saturation forms in them.
    fn corrected(pump: bool, late: bool) -> Rig {
        use crate::model::correction::{Form, Rate, Shape, Var};
        let later = [
            Form::Beyond(Var::SpoolVelocity, 30),
            Form::Drifting(Var::Command, Shape::Linear, None),
            Form::Beyond(Var::PressureA, 60),
            Form::Drifting(Var::PressureA, Shape::SignedRoot, None),
            Form::Drifting(Var::PressureB, Shape::Abs, Some(Rate::SpoolVelocity)),
            Form::Beyond(Var::PressureB, 45),
            Form::Beyond(Var::Velocity, 12),
            Form::Drifting(Var::Velocity, Shape::Sign, Some(Rate::Velocity)),
            Form::Beyond(Var::SupplyPressure, 90),
            Form::Drifting(Var::Position, Shape::PositivePart, None),
        ];
        let earlier = [
            Form::Signed(Var::Position, Shape::PositivePart, Rate::Velocity),
            Form::Unary(Var::PressureA, Shape::SignedRoot),
            Form::Unary(Var::LoadPressure, Shape::SignedSquare),
            Form::Signed(Var::PressureB, Shape::Abs, Rate::SpoolVelocity),
            Form::Unary(Var::SpoolPosition, Shape::Sign),
            Form::Periodic,
            Form::Unary(Var::Velocity, Shape::NegativePart),
            Form::Drift,
            Form::Unary(Var::SupplyPressure, Shape::Linear),
            Form::Unary(Var::Command, Shape::Linear),
        ];
        corrected_with(pump, if late { later } else { earlier })
    }

    /// A play in every balance, most of them inside it at the first test state under
    /// `PLAY_DRIVE` (the others against a side, where the slope is nil).
    fn with_plays() -> Rig {
        use crate::model::correction::{Form, Var};
        corrected_with(
            false,
            [
                Form::Play(Var::Command, 40),
                Form::Slack(Var::SpoolPosition, 90),
                Form::Play(Var::PressureA, 30),
                Form::Play(Var::SpoolPosition, 50),
                Form::Play(Var::PressureB, 20),
                Form::Play(Var::LoadPressure, 70),
                Form::Play(Var::Position, 8),
                Form::Slack(Var::Position, 8),
                Form::Play(Var::Velocity, 40),
                Form::Slack(Var::Position, 3),
            ],
        )
    }

    /// Where the plays of `with_plays` stand: near the first test state's values.
    fn play_drive() -> Drive {
        let mut memory = [0.0; crate::model::correction::ALL_SLOTS];
        memory[..8].copy_from_slice(&[0.29, 0.15, 0.51, 0.2, 0.469, -0.045, 0.201, 0.199]);
        memory[8] = 0.2;
        memory[9] = 0.2008;
        Drive {
            command_v: 3.0,
            pto_force_n: 50.0,
            time_s: 0.37,
            memory,
        }
    }

    fn corrected_with(pump: bool, forms: [crate::model::correction::Form; 10]) -> Rig {
        use crate::model::correction::{Balance, BALANCES};
        let size = |b: Balance| match b {
            Balance::Spool => 0.2,
            Balance::FlowA | Balance::FlowB => 2e-6,
            Balance::Force => 150.0,
            Balance::Supply => 3e5,
        };
        let mut pairs = vec![(param::SUPPLY_MODEL, if pump { 1.0 } else { 0.0 })];
        for (k, b) in BALANCES.iter().enumerate() {
            for slot in 0..2 {
                let i = b.slot_parameter(slot);
                pairs.push((i, forms[2 * k + slot].code() as f64));
                pairs.push((i + 1, size(*b) * if slot == 0 { 1.0 } else { -0.7 }));
                pairs.push((i + 2, 13.0));
                pairs.push((i + 3, 0.4));
            }
        }
        rig(&pairs)
    }

    /// Central differences with steps scaled to each state.
    fn numeric(rig: &Rig, x: &State, drive: &Drive) -> Jacobian {
        let scale = [1e-3, 1.0, 1e7, 1e7, 0.1, 0.1, 1e7, 1e7, 1e-4];
        let mut j = Jacobian::zeros();
        for c in 0..N_STATES {
            let h = 1e-7 * scale[c];
            let (mut xp, mut xm) = (*x, *x);
            xp[c] += h;
            xm[c] -= h;
            let fp = rig.evaluate(&xp, drive).derivative;
            let fm = rig.evaluate(&xm, drive).derivative;
            for r in 0..N_STATES {
                j[(r, c)] = (fp[r] - fm[r]) / (2.0 * h);
            }
        }
        j
    }

    #[test]
    fn analytic_jacobian_matches_finite_differences() {
        let cases = [
            rig(&[]),
            rig(&[
                (param::FLUID_AIR_FRACTION, 0.02),
                (param::FRICTION_COULOMB, 120.0),
                (param::FRICTION_STATIC, 200.0),
            ]),
            rig(&[
                (param::SUPPLY_MODEL, 1.0),
                (param::VALVE_OVERLAP, 5e-5),
                (param::CYLINDER_EXTERNAL_LEAKAGE, 1e-12),
            ]),
            rig(&[(param::PTO_STIFFNESS, 3e4), (param::PTO_DAMPING, 5e3)]),
            // Friction on bristles (LuGre): the deflection is a state.
            rig(&[
                (param::FRICTION_COULOMB, 150.0),
                (param::FRICTION_STATIC, 220.0),
                (param::FRICTION_BRISTLE_COMPLIANCE, 2e-6),
                (param::FRICTION_BRISTLE_DAMPING, 1500.0),
            ]),
            // A differential cylinder standing with +y up: two areas and the weight.
            rig(&[
                (param::CYLINDER_ROD_A, 0.0),
                (param::LOAD_INCLINATION, std::f64::consts::FRAC_PI_2),
                (param::LOAD_MASS, 100.0),
            ]),
            // Other rigs' valves (model.md 12): a datasheet valve, compensated, with a float
            // centre, on a pump, and a counterbalance valve in either line.
            other_hardware(1.0),
            other_hardware(2.0),
            corrected(false, false),
            corrected(true, false),
            corrected(false, true),
            corrected(true, true),
            with_plays(),
        ];
        let states: [State; 6] = [
            [2e-4, 0.03, 52e5, 47e5, 0.05, 0.02, 100e5, 49e5, 1e-4],
            [-7e-4, -0.1, 30e5, 71e5, -0.1, -0.004, 99e5, 30e5, -2.5e-4],
            [0.6e-3, 0.0, 12e5, 88e5, 0.2, 0.15, 97e5, 90e5, 3e-4],
            [-0.3e-3, 0.2, 65e5, 33e5, 0.2501, 0.01, 101e5, 66e5, -1e-4],
            // Inside the float centre, the check valve of either line cracking.
            [4e-5, 0.01, 40e5, 60e5, 0.0, 0.03, 95e5, 62e5, 0.0],
            [-6e-5, -0.01, 40e5, 60e5, 0.0, -0.03, 96e5, 42.1e5, 2e-4],
        ];
        let plain = Drive {
            memory: [0.0; crate::model::correction::ALL_SLOTS],
            ..play_drive()
        };
        for (n, r) in cases.iter().enumerate() {
            let drive = if n + 1 == cases.len() {
                play_drive()
            } else {
                plain
            };
            for x in &states {
                let f = r.evaluate(x, &drive).derivative;
                let mut ja = Jacobian::zeros();
                r.jacobian(x, &f, &drive, &mut ja);
                let jn = numeric(r, x, &drive);
                for i in 0..N_STATES {
                    for k in 0..N_STATES {
                        let (a, n) = (ja[(i, k)], jn[(i, k)]);
                        let tol = 1e-5 * n.abs().max(a.abs())
                            + 1e-9 * (0..N_STATES).map(|c| jn[(i, c)].abs()).fold(0.0, f64::max);
                        assert!(
                            (a - n).abs() <= tol,
                            "d f{i} / d x{k}: analytic {a:e}, numeric {n:e} at {x:?}"
                        );
                    }
                }
                // The solver's interface gives the same matrix.
                let sys = crate::model::DrivenRig { rig: r, drive };
                let mut js = Jacobian::zeros();
                sys.jacobian(x, &f, &[1.0; N_STATES], &mut js);
                assert_eq!(js, ja);
            }
        }
    }
}
