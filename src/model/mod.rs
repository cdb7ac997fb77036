//! The valve-cylinder model of `docs/model.md`, plain safe Rust: parameters, components, the
//! state layout, the right-hand side and the outputs. It knows nothing of FMI or of the solver.

pub mod chamber;
pub mod consistency;
pub mod controller;
pub mod correction;
pub mod counterbalance;
pub mod initial;
pub mod jacobian;
pub mod orifice;
pub mod params;
pub mod rod;
pub mod supply;
pub mod valve;
pub mod waves;

use chamber::{floor_rate, floored, Chambers, Fluid, P_FLOOR_PA};
use controller::Pid;
use correction::{Balance, Corrections};
use counterbalance::{Counterbalance, Line};
use orifice::{Orifices, ValveFlows};
pub use params::{param, ModelError, Parameters};
use rod::{Pto, Rod};
use supply::{Supply, SupplyModel};
use valve::Valve;
use waves::Reference;

/// Continuous state layout.
pub mod state {
    pub const SPOOL_POSITION: usize = 0;
    pub const SPOOL_VELOCITY: usize = 1;
    pub const PRESSURE_A: usize = 2;
    pub const PRESSURE_B: usize = 3;
    pub const POSITION: usize = 4;
    pub const VELOCITY: usize = 5;
    /// A state only with `supply.model = 1`; constant otherwise.
    pub const SUPPLY_PRESSURE: usize = 6;
    /// The counterbalance line's pressure p_L: a state only with `counterbalance.line` 1 or
    /// 2; constant otherwise.
    pub const LINE_PRESSURE: usize = 7;
    /// The friction's bristle deflection z: a state only with `friction.bristle_compliance`
    /// above 0 (and friction on); constant otherwise.
    pub const BRISTLE_DEFLECTION: usize = 8;
}
/// The parameters of the hardware other rigs have (model.md section 12: a datasheet valve, a
/// compensator, a float centre, a counterbalance valve), each off at its default.
pub const HARDWARE_OF_OTHER_RIGS: [usize; 10] = [
    param::VALVE_RATED_FLOW,
    param::VALVE_RATED_PRESSURE_DROP,
    param::VALVE_COMPENSATOR_MARGIN,
    param::VALVE_FLOAT_CENTRE_AREA,
    param::COUNTERBALANCE_LINE,
    param::COUNTERBALANCE_CRACKING_PRESSURE,
    param::COUNTERBALANCE_PILOT_RATIO,
    param::COUNTERBALANCE_OPENING_RANGE,
    param::COUNTERBALANCE_AREA,
    param::COUNTERBALANCE_VOLUME,
];

pub const N_STATES: usize = 9;
pub type State = [f64; N_STATES];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ControllerMode {
    OpenLoop,
    ClosedLoop,
}

/// Why input `index` (`params::input::*`) has no effect under `p`, if it has none: the one rule
/// behind the scenario's error and the FMU's warning.
pub fn ignored_input(p: &Parameters, index: usize) -> Option<&'static str> {
    use params::input;
    let closed = p.get(param::CONTROLLER_MODE) != 0.0;
    let generated = p.get(param::REFERENCE_KIND) != 0.0;
    match index {
        input::VALVE_COMMAND if closed => Some(
            "the controller is in closed loop (controller.mode = 1) and computes the command itself; set controller.mode = 0 (open loop) to drive the valve",
        ),
        input::POSITION_REFERENCE if !closed => Some(
            "the controller is in open loop (controller.mode = 0): valve_command drives the valve; set controller.mode = 1 to follow a reference",
        ),
        input::POSITION_REFERENCE if generated => Some(
            "reference.kind is not 0: the reference is generated (1 step, 2 regular wave, 3 irregular sea); set reference.kind = 0 to follow this input",
        ),
        _ => None,
    }
}

/// What drives the continuous dynamics between two breakpoints.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Drive {
    /// The delayed, clamped command u_d, V.
    pub command_v: f64,
    /// The co-simulated PTO force, N.
    pub pto_force_n: f64,
    /// The time of the last controller sample, s: what time-dependent correction terms see.
    pub time_s: f64,
    /// Where each correction term's play stands since the last controller sample.
    pub memory: correction::Memory,
}

/// Everything the right-hand side computes, for the outputs and the balances.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Evaluation {
    pub p_s: f64,
    pub p_t: f64,
    pub p_a: f64,
    pub p_b: f64,
    /// The pressures at the valve's ports (floored): a chamber's, or its counterbalance line's.
    pub port_a: f64,
    pub port_b: f64,
    pub flows: ValveFlows,
    /// What the counterbalance valve passes towards its chamber (0 without one).
    pub counterbalance_flow: f64,
    pub internal_leak: f64,
    pub external_leak_a: f64,
    pub external_leak_b: f64,
    pub volume_a: f64,
    pub volume_b: f64,
    pub beta_a: f64,
    pub beta_b: f64,
    pub piston_force: f64,
    pub pto_load: f64,
    pub friction: f64,
    pub end_stop: f64,
    pub derivative: State,
}

/// The flows into the chambers and the counterbalance line's pressure rate.
struct Inflows {
    a: f64,
    b: f64,
    counterbalance: f64,
    line_rate: f64,
}

/// The configured rig: every component with its constants precomputed.
#[derive(Clone, Debug, PartialEq)]
pub struct Rig {
    pub params: Parameters,
    pub valve: Valve,
    pub orifices: Orifices,
    pub fluid: Fluid,
    pub chambers: Chambers,
    pub rod: Rod,
    pub pto: Pto,
    pub supply: Supply,
    pub pid: Pid,
    pub reference: Reference,
    pub mode: ControllerMode,
    pub corrections: Corrections,
    pub counterbalance: Option<Counterbalance>,
    /// `velocity_capacities_m_s`, derived once per parameter set (every controller sample
    /// asks it).
    capacities_m_s: (f64, f64),
}

impl Rig {
    pub fn new(params: Parameters) -> Result<Self, ModelError> {
        params.check_consistency()?;
        let mut rig = Rig {
            valve: Valve::new(&params),
            orifices: Orifices::new(&params),
            fluid: Fluid::new(&params),
            chambers: Chambers::new(&params),
            rod: Rod::new(&params),
            pto: Pto::new(&params),
            supply: Supply::new(&params),
            pid: Pid::new(&params),
            reference: Reference::new(&params),
            corrections: Corrections::new(&params)?,
            counterbalance: Counterbalance::new(&params),
            mode: if params.get(param::CONTROLLER_MODE) == 1.0 {
                ControllerMode::ClosedLoop
            } else {
                ControllerMode::OpenLoop
            },
            params,
            capacities_m_s: (0.0, 0.0),
        };
        rig.capacities_m_s = rig.capacities_from_parameters();
        Ok(rig)
    }

    /// Changes a tunable parameter; the rig is unchanged on error.
    pub fn set_tunable(&mut self, index: usize, value: f64) -> Result<(), ModelError> {
        let info = params::parameter_info(index);
        // Which parameters are tunable is the model description's `variability="tunable"`.
        if !info.tunable {
            let tunable: Vec<&str> = params::VARIABLES
                .iter()
                .filter(|v| v.tunable)
                .map(|v| v.name)
                .collect();
            return Err(ModelError::Inconsistent(format!(
                "parameter '{}' is fixed after initialisation; only {} may change during a run",
                info.name,
                tunable.join(", ")
            )));
        }
        let mut p = self.params.clone();
        p.set(index, value)?;
        p.check_consistency()?;
        *self = Rig {
            params: p.clone(),
            pid: Pid::new(&p),
            pto: Pto::new(&p),
            supply: Supply::new(&p),
            ..self.clone()
        };
        self.capacities_m_s = self.capacities_from_parameters();
        Ok(())
    }

    /// The state at t = 0 (model.md section 8).
    pub fn initial_state(&self) -> State {
        let p = &self.params;
        let mut x = [0.0; N_STATES];
        x[state::POSITION] = p.get(param::INITIAL_POSITION);
        x[state::PRESSURE_A] = p.get(param::INITIAL_PRESSURE_A);
        x[state::PRESSURE_B] = p.get(param::INITIAL_PRESSURE_B);
        x[state::SUPPLY_PRESSURE] = self.supply.pressure_pa;
        // The line starts at its chamber's pressure (model.md 12.3).
        x[state::LINE_PRESSURE] = match self.counterbalance_line() {
            Some(Line::A) => x[state::PRESSURE_A],
            Some(Line::B) => x[state::PRESSURE_B],
            None => 0.0,
        };
        x
    }

    /// The line that has a counterbalance valve, if any.
    pub fn counterbalance_line(&self) -> Option<Line> {
        self.counterbalance.as_ref().map(|c| c.line)
    }

    /// The state pressures at the valve's A and B ports (not floored): the counterbalance
    /// line's on its line, the chamber's on a line without one (`port_pressure_a`, `_b`).
    pub fn port_pressures(&self, x: &State) -> (f64, f64) {
        let line = x[state::LINE_PRESSURE];
        match self.counterbalance_line() {
            Some(Line::A) => (line, x[state::PRESSURE_B]),
            Some(Line::B) => (x[state::PRESSURE_A], line),
            None => (x[state::PRESSURE_A], x[state::PRESSURE_B]),
        }
    }

    /// The fastest the rod can move towards +y and towards -y: the fully open valve, its two
    /// metering edges in series with the piston areas they feed and drain, against the load's
    /// weight and no other load, or what the pump delivers, whichever is less. About 0.19 m/s
    /// both ways for the default 12 L/min spool at 100 bar (0.32 m/s for the pump); a
    /// differential cylinder retracts faster than it extends, a standing one lifts slower.
    pub fn velocity_capacities_m_s(&self) -> (f64, f64) {
        self.capacities_m_s
    }

    fn capacities_from_parameters(&self) -> (f64, f64) {
        let o = &self.orifices;
        let dp = self.supply.pressure_pa - self.supply.tank_pressure_pa;
        // Turbulent edges: Q = k sqrt(dp); with Q_in = A_in v and Q_out = A_out v, the force
        // balance A_in p_in - A_out p_out = F gives v^2 = (A_in dp - F) k^2 / (A_in^3 + A_out^3).
        let k2 = o.full_open_flow(self.valve.max_stroke_m, dp).powi(2) / dp;
        let (a_a, a_b) = (self.chambers.area_a_m2, self.chambers.area_b_m2);
        let weight = self.rod.weight_n;
        let one_way = |a_in: f64, a_out: f64, force: f64| {
            let valve = ((a_in * dp - force).max(0.0) * k2 / (a_in.powi(3) + a_out.powi(3))).sqrt();
            valve.min(self.supply.pump_flow_m3s / a_in)
        };
        (one_way(a_b, a_a, weight), one_way(a_a, a_b, -weight))
    }

    /// The slower of the two directions of `velocity_capacities_m_s`.
    pub fn velocity_capacity_m_s(&self) -> f64 {
        let (up, down) = self.velocity_capacities_m_s();
        up.min(down)
    }

    /// Whether a reference moving at `rdot` asks more than the rig can give in that direction.
    pub fn too_fast(&self, rdot: f64) -> bool {
        let (up, down) = self.velocity_capacities_m_s();
        rdot > up || -rdot > down
    }

    /// Supply pressure as the equations see it.
    pub fn supply_pressure(&self, x: &State) -> f64 {
        match self.supply.model {
            SupplyModel::Ideal => self.supply.pressure_pa,
            SupplyModel::Pump => floored(x[state::SUPPLY_PRESSURE]),
        }
    }

    /// Evaluates every equation at state `x`. Inlined: the right-hand side keeps only the
    /// derivative, and a call moved the whole evaluation through memory (5 % of a step).
    #[inline]
    pub fn evaluate(&self, x: &State, drive: &Drive) -> Evaluation {
        use state::*;
        let corr = self.corrections.values(x, drive);
        let p_line = self.supply_pressure(x);
        let p_s = p_line + corr.of(Balance::Supply);
        let p_t = self.supply.tank_pressure_pa;
        let p_a = floored(x[PRESSURE_A]);
        let p_b = floored(x[PRESSURE_B]);
        let (y, v) = (x[POSITION], x[VELOCITY]);
        let opening = self.valve.opening(x[SPOOL_POSITION]);
        let (port_a, port_b) = self.port_pressures(x);
        let (port_a, port_b) = (floored(port_a), floored(port_b));
        let flows = self.orifices.valve_flows(opening, p_s, p_t, port_a, port_b);
        let inflow = self.chamber_inflows(x, &flows, (p_a, p_b), (port_a, port_b));
        let ch = &self.chambers;
        let (volume_a, volume_b) = ch.volumes(y);
        let internal_leak = ch.internal_leak(p_a, p_b);
        let (external_leak_a, external_leak_b) = (ch.external_leak(p_a), ch.external_leak(p_b));
        let (beta_a, beta_b) = (
            self.fluid.effective_bulk_modulus(p_a),
            self.fluid.effective_bulk_modulus(p_b),
        );
        let piston_force = ch.piston_force(p_a, p_b);
        let pto_load = self.pto.load(y, v, drive.pto_force_n);
        let (friction, bristle_rate) = self.rod.friction(v, x[BRISTLE_DEFLECTION]);
        let end_stop = self.rod.end_stop(y, v);

        let mut dx = [0.0; N_STATES];
        dx[LINE_PRESSURE] = inflow.line_rate;
        dx[BRISTLE_DEFLECTION] = bristle_rate;
        dx[SPOOL_POSITION] = x[SPOOL_VELOCITY];
        dx[SPOOL_VELOCITY] = self.valve.spool_acceleration(
            drive.command_v + corr.of(Balance::Spool),
            x[SPOOL_POSITION],
            x[SPOOL_VELOCITY],
        );
        let net_a =
            inflow.a + ch.area_a_m2 * v + internal_leak - external_leak_a + corr.of(Balance::FlowA);
        let net_b =
            inflow.b - ch.area_b_m2 * v - internal_leak - external_leak_b + corr.of(Balance::FlowB);
        let dpa = beta_a / volume_a * net_a;
        let dpb = beta_b / volume_b * net_b;
        dx[PRESSURE_A] = floor_rate(x[PRESSURE_A], dpa);
        dx[PRESSURE_B] = floor_rate(x[PRESSURE_B], dpb);
        dx[POSITION] = v;
        dx[VELOCITY] = (piston_force
            - self.rod.viscous_friction * v
            - friction
            - pto_load
            - self.rod.weight_n
            - end_stop
            + corr.of(Balance::Force))
            / self.rod.mass_kg;
        let dps = self.supply.pressure_rate(p_line, flows.q_pa + flows.q_pb);
        dx[SUPPLY_PRESSURE] = match self.supply.model {
            SupplyModel::Ideal => 0.0,
            SupplyModel::Pump => floor_rate(x[SUPPLY_PRESSURE], dps),
        };
        Evaluation {
            p_s,
            p_t,
            p_a,
            p_b,
            port_a,
            port_b,
            flows,
            counterbalance_flow: inflow.counterbalance,
            internal_leak,
            external_leak_a,
            external_leak_b,
            volume_a,
            volume_b,
            beta_a,
            beta_b,
            piston_force,
            pto_load,
            friction,
            end_stop,
            derivative: dx,
        }
    }

    /// What flows into each chamber: the valve's port flow, or on a counterbalance valve's line
    /// what that valve passes, with the line pressure's rate (model.md 12.3). `chambers` and
    /// `ports` are floored pressures.
    #[inline]
    fn chamber_inflows(
        &self,
        x: &State,
        flows: &ValveFlows,
        chambers: (f64, f64),
        ports: (f64, f64),
    ) -> Inflows {
        let (q_a, q_b) = (flows.q_a(), flows.q_b());
        let Some(cb) = &self.counterbalance else {
            return Inflows {
                a: q_a,
                b: q_b,
                counterbalance: 0.0,
                line_rate: 0.0,
            };
        };
        let (port_flow, chamber, pilot) = match cb.line {
            Line::A => (q_a, chambers.0, ports.1),
            Line::B => (q_b, chambers.1, ports.0),
        };
        let p_line = floored(x[state::LINE_PRESSURE]);
        let q_cb = cb.flow(&self.orifices, p_line, chamber, pilot).flow;
        let line_rate = floor_rate(
            x[state::LINE_PRESSURE],
            cb.stiffness_pa_per_m3() * (port_flow - q_cb),
        );
        let (a, b) = match cb.line {
            Line::A => (q_cb, q_b),
            Line::B => (q_a, q_cb),
        };
        Inflows {
            a,
            b,
            counterbalance: q_cb,
            line_rate,
        }
    }

    /// Pressure states below the vapour floor are lifted back onto it; returns whether any was.
    pub fn project_to_floor(&self, x: &mut State) -> bool {
        let mut changed = false;
        let pump = self.supply.model == SupplyModel::Pump;
        let line = self.counterbalance.is_some();
        for i in [
            state::PRESSURE_A,
            state::PRESSURE_B,
            state::SUPPLY_PRESSURE,
            state::LINE_PRESSURE,
        ] {
            let is_state = match i {
                state::SUPPLY_PRESSURE => pump,
                state::LINE_PRESSURE => line,
                _ => true,
            };
            if is_state && x[i] < P_FLOOR_PA {
                x[i] = P_FLOOR_PA;
                changed = true;
            }
        }
        changed
    }
}

/// The rig with one drive, as the integrator sees it.
pub struct DrivenRig<'a> {
    pub rig: &'a Rig,
    pub drive: Drive,
}

impl crate::solver::OdeSystem<N_STATES> for DrivenRig<'_> {
    fn rhs(&self, x: &State, dx: &mut State) {
        *dx = self.rig.evaluate(x, &self.drive).derivative;
    }

    fn jacobian(
        &self,
        x: &State,
        f0: &State,
        _scale: &State,
        jac: &mut nalgebra::SMatrix<f64, N_STATES, N_STATES>,
    ) {
        self.rig.jacobian(x, f0, &self.drive, jac);
    }

    fn project(&self, x: &mut State) -> bool {
        self.rig.project_to_floor(x)
    }
}
