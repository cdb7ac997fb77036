//! Physics the emulated rig has and the workflow's model does not share exactly: LuGre (bristle)
//! friction, and physics outside the diagnosis's vocabulary (`Hidden`), integrated beside the
//! rig's own equations through the simulator's interval hook, so that the controller timing,
//! dead time and inputs stay the simulator's.

use crate::model::{state, Drive, DrivenRig, Rig, State, N_STATES};
use crate::simulator::IntervalIntegrator;
use crate::solver::{Carried, OdeSystem, Rosenbrock23, SolverError, SolverStats};
use std::f64::consts::PI;

/// The hidden states after the rig's own: the LuGre bristle deflection, then the load's
/// position and velocity behind a play.
const BRISTLE: usize = N_STATES;
const LOAD_POSITION: usize = N_STATES + 1;
const LOAD_VELOCITY: usize = N_STATES + 2;
/// How many states a system with the bristle has, and one with the load as well.
const WITH_BRISTLE: usize = N_STATES + 1;
const WITH_LOAD: usize = N_STATES + 3;

/// LuGre friction: bristle stiffness, micro-damping, and the Stribeck curve g(v) it settles to.
#[derive(Clone, Copy, Debug)]
pub struct LuGre {
    pub sigma0: f64,
    pub sigma1: f64,
    pub coulomb: f64,
    pub stiction: f64,
    pub stribeck_velocity: f64,
}

impl LuGre {
    fn g(&self, v: f64) -> f64 {
        self.coulomb
            + (self.stiction - self.coulomb) * (-(v / self.stribeck_velocity).powi(2)).exp()
    }
}

/// Physics outside the diagnosis's vocabulary, for the recordings that test what it cannot name.
/// Each has a form of its own, not one of the correction library's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Hidden {
    /// The solenoid's magnetic hysteresis: the spool follows the command through a play of this
    /// width, V.
    ValveHysteresis { width_v: f64 },
    /// A seal that drags more the further the rod extends above mid-stroke: `extra_n` more at
    /// `at_m`, growing as the 1.5 power of the extension.
    PositionSeal { extra_n: f64, at_m: f64 },
    /// Turbulent leakage out of chamber A past a worn rod seal, Q = c sqrt(p_A), m3/(s sqrt(Pa)).
    TurbulentLeakA { coefficient: f64 },
    /// The P->B metering edge passes this share less than its geometry says (worn).
    WornEdgePb { loss: f64 },
    /// A relief valve hunting: the pressure at the valve's P port oscillates, Pa and Hz.
    SupplyOscillation {
        amplitude_pa: f64,
        frequency_hz: f64,
    },
    /// The valve's null drifting as it warms up, V/s.
    NullDrift { v_per_s: f64 },
    /// A cylinder mounted vertically: the load's weight pulls the rod towards -y, N.
    Weight { force_n: f64 },
    /// The chamber-A pressure transducer reads this factor high (its calibration is off): the
    /// rig is the nominal one, only what the recording says of p_A is wrong.
    PressureSensorGain { gain: f64 },
    /// The solenoid's coil warming up: its resistance rises and the valve's gain falls by this
    /// share every 10 s of the test (a coefficient that changes during the test).
    CoilWarming { loss_per_10s: f64 },
    /// A relief valve on chamber A that cracks at `crack_pa` and passes `conductance` m3/(s Pa)
    /// above it (a value that saturates: p_A is held near the crack pressure).
    ReliefA { crack_pa: f64, conductance: f64 },
    /// A damper in the load that engages only above `knee_m_s` of rod speed, with `damping`
    /// N s/m beyond it (a rate that saturates: the rod's speed is held back above the knee).
    SpeedDamper { knee_m_s: f64, damping: f64 },
    /// Play between the rod and the load: the PTO (its damper, spring and co-simulated force)
    /// acts on `load_kg` of the rig's moving mass, coupled to the rod through a clearance of
    /// `gap_m` (a clevis pin's), with a stiff contact at either side. The rod carries the rest
    /// of the mass alone across the gap at each reversal.
    RodLoadPlay { gap_m: f64, load_kg: f64 },
    /// Another rig's valve: a pressure compensator ahead of each inlet edge (P->A, P->B) holds
    /// the pressure drop across it at `margin_pa`, so that the flow follows the spool whatever
    /// the load (a load-sensing valve). The model's own component (model.md 12.2), which the
    /// sidecar does not state.
    PressureCompensated { margin_pa: f64 },
    /// Another rig's line: a counterbalance valve in line B lets oil out of chamber B only once
    /// p_B plus `pilot_ratio` times p_A passes `crack_pa`, oil in freely through its check valve.
    /// The model's own component (model.md 12.3), which the sidecar does not state.
    CounterbalanceB { crack_pa: f64, pilot_ratio: f64 },
    /// A valve whose pilot stage cannot move the spool faster than `max_m_s`: the spool's rate
    /// saturates (smoothly) on every large step, where the vocabulary's valve only lags.
    SpoolRateLimit { max_m_s: f64 },
    /// A gas accumulator on the pump's line, `gas_m3` of gas precharged to `precharge_pa`
    /// (isothermal): above the precharge the line is far softer than its oil alone, so a pump
    /// that cannot keep up droops slowly and recovers slowly.
    SupplyAccumulator { gas_m3: f64, precharge_pa: f64 },
    /// The oil warming during the test: the viscous friction changes by `n_s_m_per_10s` every
    /// 10 s from its stated value (a coefficient that drifts, not one wrong value).
    DriftingViscous { n_s_m_per_10s: f64 },
}

impl Hidden {
    /// Its name in a recording's name.
    pub fn name(self) -> &'static str {
        match self {
            Hidden::ValveHysteresis { .. } => "valve_hysteresis",
            Hidden::PositionSeal { .. } => "position_seal",
            Hidden::TurbulentLeakA { .. } => "turbulent_leak_a",
            Hidden::WornEdgePb { .. } => "worn_edge_pb",
            Hidden::SupplyOscillation { .. } => "supply_oscillation",
            Hidden::NullDrift { .. } => "null_drift",
            Hidden::Weight { .. } => "vertical_weight",
            Hidden::PressureSensorGain { .. } => "pressure_a_sensor_gain",
            Hidden::CoilWarming { .. } => "coil_warming",
            Hidden::RodLoadPlay { .. } => "rod_load_play",
            Hidden::ReliefA { .. } => "relief_valve_a",
            Hidden::SpeedDamper { .. } => "speed_damper",
            Hidden::PressureCompensated { .. } => "pressure_compensated_valve",
            Hidden::CounterbalanceB { .. } => "counterbalance_valve_b",
            Hidden::SpoolRateLimit { .. } => "spool_rate_limit",
            Hidden::SupplyAccumulator { .. } => "supply_accumulator",
            Hidden::DriftingViscous { .. } => "drifting_viscous_friction",
        }
    }

    /// The balance of model.md its physics enters (spec: measurement.md, "Version 3"); none
    /// for a sensor's error, which is in no balance of the rig.
    pub fn balance(self) -> Option<crate::model::correction::Balance> {
        use crate::model::correction::Balance;
        match self {
            Hidden::ValveHysteresis { .. }
            | Hidden::NullDrift { .. }
            | Hidden::CoilWarming { .. }
            | Hidden::SpoolRateLimit { .. } => Some(Balance::Spool),
            Hidden::PositionSeal { .. }
            | Hidden::Weight { .. }
            | Hidden::SpeedDamper { .. }
            | Hidden::RodLoadPlay { .. }
            | Hidden::DriftingViscous { .. } => Some(Balance::Force),
            Hidden::TurbulentLeakA { .. } | Hidden::ReliefA { .. } => Some(Balance::FlowA),
            Hidden::WornEdgePb { .. } => Some(Balance::FlowB),
            Hidden::SupplyOscillation { .. } | Hidden::SupplyAccumulator { .. } => {
                Some(Balance::Supply)
            }
            Hidden::PressureSensorGain { .. } => None,
            Hidden::PressureCompensated { .. } => Some(Balance::FlowA),
            Hidden::CounterbalanceB { .. } => Some(Balance::FlowB),
        }
    }

    /// Whether it is another rig's hardware rather than a missing effect of this one: the
    /// diagnosis must end honestly on it (never worse, nothing at a bound, no vocabulary name),
    /// and a discovered term is welcome but not owed.
    pub fn foreign_hardware(self) -> bool {
        matches!(
            self,
            Hidden::PressureCompensated { .. } | Hidden::CounterbalanceB { .. }
        )
    }

    /// The true values of the model's parameters that make another rig's hardware (empty for
    /// physics the model does not have): the truth sets them, the sidecar leaves them out.
    pub fn hardware(self) -> Vec<(usize, f64)> {
        use crate::model::params::param;
        match self {
            Hidden::PressureCompensated { margin_pa } => {
                vec![(param::VALVE_COMPENSATOR_MARGIN, margin_pa)]
            }
            Hidden::CounterbalanceB {
                crack_pa,
                pilot_ratio,
            } => vec![
                (param::COUNTERBALANCE_LINE, 2.0),
                (param::COUNTERBALANCE_CRACKING_PRESSURE, crack_pa),
                (param::COUNTERBALANCE_PILOT_RATIO, pilot_ratio),
            ],
            _ => vec![],
        }
    }

    /// The factor by which the chamber-A transducer reads the true pressure.
    pub fn pressure_a_gain(self) -> f64 {
        match self {
            Hidden::PressureSensorGain { gain } => gain,
            _ => 1.0,
        }
    }

    /// What it adds to the pressure at the valve's P port at time t (what the sensor reads).
    pub fn supply_offset(self, t: f64) -> f64 {
        match self {
            Hidden::SupplyOscillation {
                amplitude_pa,
                frequency_hz,
            } => amplitude_pa * (2.0 * PI * frequency_hz * t).sin(),
            _ => 0.0,
        }
    }
}

/// The oil line's share of the supply's capacitance with a gas accumulator beside it: the
/// gas (isothermal, V p = V0 p0) takes dV/dp = V0 p0 / p^2 once the pressure is above its
/// precharge, smoothly engaged over 1 bar.
fn line_share(rig: &Rig, s: &State, gas_m3: f64, precharge_pa: f64) -> f64 {
    let p = s[state::SUPPLY_PRESSURE].max(1e5);
    let line = rig.supply.line_volume_m3 / rig.supply.bulk_modulus_pa;
    let engaged = 0.5 * (1.0 + ((p - precharge_pa) / 1e5).tanh());
    let gas = engaged * gas_m3 * precharge_pa / (p * p);
    line / (line + gas)
}

/// max(x, 0), rounded over a width whose square is `width_sq` (in x's unit squared): how a
/// valve or a damper engages, smoothly enough for the implicit integrator.
fn smooth_positive_part(x: f64, width_sq: f64) -> f64 {
    0.5 * (x + (x * x + width_sq).sqrt())
}

/// The contact of a rod and a load across a clearance: stiff enough that the load follows
/// within a few micrometres once engaged, damped near critically for a 10 kg load.
const CONTACT_STIFFNESS_N_M: f64 = 5e6;
const CONTACT_DAMPING_N_S_M: f64 = 7e3;

/// The force the rod passes the load through a clearance of half-width `r`, at the rod's lead
/// `lead` over the load and the two's relative speed `closing` (both rod minus load): a spring
/// beyond either side, its damper acting as far as the contact is engaged, rounded over 2 um.
fn contact_force(lead: f64, closing: f64, r: f64) -> f64 {
    let w_sq = 4e-12;
    let push = smooth_positive_part(lead - r, w_sq) - smooth_positive_part(-lead - r, w_sq);
    let engaged = 0.5
        * (2.0 + (lead - r) / ((lead - r).powi(2) + w_sq).sqrt()
            - (lead + r) / ((lead + r).powi(2) + w_sq).sqrt());
    CONTACT_STIFFNESS_N_M * push + CONTACT_DAMPING_N_S_M * closing * engaged
}

/// Rig plus the LuGre bristle state (after the rig's own) and, with a play between rod and
/// load, the load's position and velocity (the two after it), friction off in the rig itself, and
/// the hidden physics that enter the equations.
struct WithHidden<'a> {
    inner: DrivenRig<'a>,
    lugre: Option<LuGre>,
    hidden: &'a [Hidden],
    /// The start of the interval, s (what a drifting coefficient has drifted by).
    t: f64,
}

impl WithHidden<'_> {
    /// What the hidden physics add to dx/dt at `s`.
    fn add_hidden(&self, s: &State, d: &mut State) {
        let rig = self.inner.rig;
        let ev = rig.evaluate(s, &self.inner.drive);
        for h in self.hidden {
            match *h {
                Hidden::PositionSeal { extra_n, at_m } => {
                    let up = (s[state::POSITION].max(0.0) / at_m).powf(1.5);
                    let sign = (s[state::VELOCITY] / rig.rod.smoothing_velocity).tanh();
                    d[state::VELOCITY] -= extra_n * up * sign / rig.rod.mass_kg;
                }
                Hidden::TurbulentLeakA { coefficient } => {
                    let p = ev.p_a.max(0.0);
                    let q = coefficient * p / (p * p + 1e8).powf(0.25);
                    d[state::PRESSURE_A] -= ev.beta_a / ev.volume_a * q;
                }
                Hidden::ReliefA {
                    crack_pa,
                    conductance,
                } => {
                    // Its opening smoothed over 0.1 bar, as a real poppet's is.
                    let q = conductance * smooth_positive_part(ev.p_a - crack_pa, 1e8);
                    d[state::PRESSURE_A] -= ev.beta_a / ev.volume_a * q;
                }
                Hidden::SpeedDamper { knee_m_s, damping } => {
                    let v = s[state::VELOCITY];
                    let excess = smooth_positive_part(v - knee_m_s, 1e-8)
                        - smooth_positive_part(-v - knee_m_s, 1e-8);
                    d[state::VELOCITY] -= damping * excess / rig.rod.mass_kg;
                }
                Hidden::WornEdgePb { loss } => {
                    d[state::PRESSURE_B] -= ev.beta_b / ev.volume_b * loss * ev.flows.q_pb;
                }
                Hidden::SpoolRateLimit { max_m_s } => {
                    let v = s[state::SPOOL_VELOCITY];
                    d[state::SPOOL_POSITION] = max_m_s * (v / max_m_s).tanh();
                }
                Hidden::SupplyAccumulator {
                    gas_m3,
                    precharge_pa,
                } => d[state::SUPPLY_PRESSURE] *= line_share(rig, s, gas_m3, precharge_pa),
                Hidden::DriftingViscous { n_s_m_per_10s } => {
                    let extra = n_s_m_per_10s * self.t / 10.0;
                    d[state::VELOCITY] -= extra * s[state::VELOCITY] / rig.rod.mass_kg;
                }
                _ => {}
            }
        }
    }
}

impl WithHidden<'_> {
    /// The rod's and the load's accelerations with the PTO behind a clearance: the rig's own
    /// dv/dt (`rod_rate`, with the whole mass and the PTO on the rod) taken apart.
    fn play(&self, x: &[f64], rod_rate: f64, dx: &mut [f64]) -> Option<f64> {
        let (gap_m, load_kg) = self.hidden.iter().find_map(|h| match *h {
            Hidden::RodLoadPlay { gap_m, load_kg } => Some((gap_m, load_kg)),
            _ => None,
        })?;
        let rig = self.inner.rig;
        let (y, v, y_l, v_l) = (
            x[state::POSITION],
            x[state::VELOCITY],
            x[LOAD_POSITION],
            x[LOAD_VELOCITY],
        );
        let pto = |y: f64, v: f64| rig.pto.load(y, v, self.inner.drive.pto_force_n);
        let f_c = contact_force(y - y_l, v - v_l, 0.5 * gap_m);
        let m = rig.rod.mass_kg;
        dx[LOAD_POSITION] = v_l;
        dx[LOAD_VELOCITY] = (f_c - pto(y_l, v_l)) / load_kg;
        Some((m * rod_rate + pto(y, v) - f_c) / (m - load_kg))
    }
}

impl<const N: usize> OdeSystem<N> for WithHidden<'_> {
    fn rhs(&self, x: &[f64; N], dx: &mut [f64; N]) {
        let mut s: State = [0.0; N_STATES];
        s.copy_from_slice(&x[..N_STATES]);
        let mut d = [0.0; N_STATES];
        self.inner.rhs(&s, &mut d);
        dx[BRISTLE] = 0.0;
        if let Some(l) = &self.lugre {
            let v = x[state::VELOCITY];
            let dz = v - l.sigma0 * v.abs() * x[BRISTLE] / l.g(v);
            let f = l.sigma0 * x[BRISTLE] + l.sigma1 * dz;
            d[state::VELOCITY] -= f / self.inner.rig.rod.mass_kg;
            dx[BRISTLE] = dz;
        }
        if !self.hidden.is_empty() {
            self.add_hidden(&s, &mut d);
        }
        if N > WITH_BRISTLE {
            if let Some(rate) = self.play(x, d[state::VELOCITY], dx) {
                d[state::VELOCITY] = rate;
            }
        }
        dx[..N_STATES].copy_from_slice(&d);
    }

    fn project(&self, x: &mut [f64; N]) -> bool {
        let mut s: State = [0.0; N_STATES];
        s.copy_from_slice(&x[..N_STATES]);
        let changed = self.inner.rig.project_to_floor(&mut s);
        x[..N_STATES].copy_from_slice(&s);
        changed
    }
}

/// The simulator's intervals integrated with the LuGre bristle state and the hidden physics
/// beside the rig's: the controller timing, dead time and inputs stay the simulator's own.
pub(super) struct HiddenIntervals {
    pub(super) lugre: Option<LuGre>,
    pub(super) bristle: f64,
    pub(super) hidden: Vec<Hidden>,
    /// The output of the hysteresis play: the command the spool follows.
    pub(super) played_v: Option<f64>,
    /// The load's position and velocity behind a play between rod and load.
    pub(super) load: Option<(f64, f64)>,
}

impl HiddenIntervals {
    /// The drive after the hidden physics that act on it (hysteresis, drift, weight).
    fn drive(&mut self, drive: Drive, t: f64) -> Drive {
        let mut d = drive;
        for h in &self.hidden {
            match *h {
                Hidden::ValveHysteresis { width_v } => {
                    let half = 0.5 * width_v;
                    let out = self.played_v.get_or_insert(d.command_v);
                    *out = out.clamp(d.command_v - half, d.command_v + half);
                    d.command_v = *out;
                }
                Hidden::NullDrift { v_per_s } => d.command_v += v_per_s * t,
                Hidden::CoilWarming { loss_per_10s } => {
                    d.command_v *= 1.0 - loss_per_10s * t / 10.0;
                }
                Hidden::Weight { force_n } => d.pto_force_n += force_n,
                _ => {}
            }
        }
        d
    }

    /// The rig with the supply as the hidden physics leave it at time t.
    fn rig_at(&self, rig: &Rig, t: f64) -> Option<Rig> {
        let offset: f64 = self.hidden.iter().map(|h| h.supply_offset(t)).sum();
        (offset != 0.0).then(|| {
            let mut r = rig.clone();
            r.supply.pressure_pa += offset;
            r
        })
    }
}

impl HiddenIntervals {
    /// One interval of the rig with its hidden states, N of them in all (`WITH_BRISTLE`: the
    /// bristle; `WITH_LOAD`: the load behind a play as well).
    fn integrate_n<const N: usize>(
        &mut self,
        rig: &Rig,
        drive: Drive,
        solver: &Rosenbrock23<N_STATES>,
        x: &mut State,
        span: (f64, f64),
        h_next: &mut f64,
    ) -> Result<SolverStats, SolverError> {
        let mut atol = [1e-10; N];
        atol[..N_STATES].copy_from_slice(&solver.atol);
        let mut xn = [0.0; N];
        xn[..N_STATES].copy_from_slice(x);
        xn[BRISTLE] = self.bristle;
        if N > WITH_BRISTLE {
            atol[LOAD_POSITION] = solver.atol[state::POSITION];
            atol[LOAD_VELOCITY] = solver.atol[state::VELOCITY];
            let (y, v) = *self
                .load
                .get_or_insert((x[state::POSITION], x[state::VELOCITY]));
            xn[LOAD_POSITION] = y;
            xn[LOAD_VELOCITY] = v;
        }
        let solver_n = Rosenbrock23::<N> {
            rtol: solver.rtol,
            atol,
            max_steps: solver.max_steps,
        };
        let drive = self.drive(drive, span.0);
        let shifted = self.rig_at(rig, 0.5 * (span.0 + span.1));
        let sys = WithHidden {
            inner: DrivenRig {
                rig: shifted.as_ref().unwrap_or(rig),
                drive,
            },
            lugre: self.lugre,
            hidden: &self.hidden,
            t: span.0,
        };
        let stats = solver_n.integrate(&sys, &mut xn, span.0, span.1, h_next)?;
        x.copy_from_slice(&xn[..N_STATES]);
        self.bristle = xn[BRISTLE];
        if N > WITH_BRISTLE {
            self.load = Some((xn[LOAD_POSITION], xn[LOAD_VELOCITY]));
        }
        Ok(stats)
    }
}

impl IntervalIntegrator for HiddenIntervals {
    fn integrate(
        &mut self,
        rig: &Rig,
        drive: Drive,
        solver: &Rosenbrock23<N_STATES>,
        x: &mut State,
        span: (f64, f64),
        // The hidden states make their own system: a Jacobian at every step, as recorded.
        carried: &mut Carried<N_STATES>,
    ) -> Result<SolverStats, SolverError> {
        let mut h = carried.h_next();
        let stats = if self
            .hidden
            .iter()
            .any(|h| matches!(h, Hidden::RodLoadPlay { .. }))
        {
            self.integrate_n::<WITH_LOAD>(rig, drive, solver, x, span, &mut h)
        } else {
            self.integrate_n::<WITH_BRISTLE>(rig, drive, solver, x, span, &mut h)
        };
        carried.set_h_next(h);
        stats
    }
}
