//! The rig in time: continuous state, the discrete controller on its own sample grid, the
//! command history of the dead time, and the integrator restarted at every breakpoint.
//! Both the FMU and the native CLI step this; it knows nothing of FMI.

use crate::model::correction::{Balance, Memory, ALL_SLOTS};
use crate::model::params::{input, output, N_INPUTS, N_OUTPUTS};
use crate::model::valve::CommandDelay;
use crate::model::{
    controller::PidState, state, ControllerMode, Drive, DrivenRig, ModelError, Parameters, Rig,
    State, N_STATES,
};
use crate::solver::{Carried, Rosenbrock23, SolverError, SolverStats};
use std::cell::RefCell;

/// Default relative tolerance of the integrator when the importer gives none.
pub const DEFAULT_TOLERANCE: f64 = 1e-4;
/// A time within this of a controller sample is that sample (model.md section 10).
pub const SAMPLE_SNAP_S: f64 = 1e-9;
/// Work bound of one integration interval (at most one controller sample long).
const MAX_STEPS_PER_INTERVAL: u64 = 200_000;
/// Work bound of one `step_to`: this many integrator steps (accepted or rejected) plus
/// `WORK_PER_SAMPLE` per controller sample it spans. The nominal model needs 1 to 3 per sample;
/// a model made stiff beyond reason fails with `TooManySteps` instead of hanging the importer.
const WORK_BASE: u64 = 20_000;
const WORK_PER_SAMPLE: u64 = 2_000;

/// Accepted steps an iteration matrix's Jacobian is kept for (the solver's W-method property):
/// the valve's stiff modes change slowly over a few milliseconds; a rejected step takes a fresh
/// one at once.
pub const JACOBIAN_MAX_AGE: u32 = 10;

/// Position error the default tolerance keeps within, checked by tests/convergence.rs.
pub const STATED_POSITION_ERROR_M: f64 = 1e-6;

/// Typical magnitude of each state; absolute tolerance = rtol * scale. These are the nominal
/// values modelDescription.xml declares for the continuous states.
pub const STATE_SCALE: State = crate::model::params::STATE_NOMINALS;

mod exchange;
mod lockstep;
pub use exchange::DiscreteDrive;
pub use lockstep::Cohort;

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SimError {
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error(transparent)]
    Solver(SolverError),
    #[error("input '{name}' = {value} is not a finite number")]
    Input { name: &'static str, value: f64 },
    #[error("{0}")]
    Time(String),
}

/// How one smooth interval (between controller samples and breakpoints) is integrated.
pub trait IntervalIntegrator {
    fn integrate(
        &mut self,
        rig: &Rig,
        drive: Drive,
        solver: &Rosenbrock23<N_STATES>,
        x: &mut State,
        span: (f64, f64),
        carried: &mut Carried<N_STATES>,
    ) -> Result<SolverStats, SolverError>;
}

/// The rig's own equations: what the FMU, scenarios and replays integrate.
pub struct RigOnly;

impl IntervalIntegrator for RigOnly {
    fn integrate(
        &mut self,
        rig: &Rig,
        drive: Drive,
        solver: &Rosenbrock23<N_STATES>,
        x: &mut State,
        span: (f64, f64),
        carried: &mut Carried<N_STATES>,
    ) -> Result<SolverStats, SolverError> {
        solver.integrate_with(&DrivenRig { rig, drive }, x, span.0, span.1, carried)
    }
}

/// `q.ceil() as u64` for q >= 0 without the library call (x86-64's baseline has no rounding
/// instruction; the call was 1.5 % of a 1 ms co-simulation step).
fn ceil_count(q: f64) -> u64 {
    let whole = q as u64;
    whole + u64::from(q > whole as f64)
}

/// Events worth telling the user about, counted since the start.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EventCounts {
    pub cavitation_floor: u64,
    pub end_stop: u64,
    pub command_saturated: u64,
    /// Controller samples whose reference lies beyond the stroke.
    pub beyond_stroke: u64,
    /// Controller samples whose reference moves faster than valve and pump can follow.
    pub too_fast: u64,
}

impl EventCounts {
    /// Samples at which the rig could not follow its reference.
    pub fn unfollowable(&self) -> u64 {
        self.beyond_stroke + self.too_fast
    }
}

/// The largest demands the reference made, for the warnings.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Demand {
    pub max_excursion_m: f64,
    pub max_speed_m_s: f64,
}

/// One controller sample: the command it applies, the controller state after it, and the
/// reference (r, dr/dt) it followed (closed loop).
#[derive(Clone, Copy, Debug)]
struct Sample {
    command: f64,
    pid: PidState,
    reference: Option<(f64, f64)>,
}

/// Everything that evolves in time; copying it is a complete FMU state.
#[derive(Clone, Debug, PartialEq)]
pub struct SimState {
    pub time: f64,
    pub start_time: f64,
    pub x: State,
    pub pid: PidState,
    /// Clamped command u_c held on the current sample interval.
    pub command: f64,
    pub delay: CommandDelay,
    pub inputs: [f64; N_INPUTS],
    /// The proposed next step and the Jacobian the integrator keeps between steps (part of the
    /// state: a restored state continues with the same ones, so its numbers are those of the
    /// run it was taken from).
    pub carried: Carried<N_STATES>,
    /// Where each correction term's play stands (moved at controller samples).
    pub memory: Memory,
    pub stats: SolverStats,
    pub events: EventCounts,
    pub demand: Demand,
}

impl SimState {
    /// Copies this state into `dst`, reusing `dst`'s allocations; the integrator's
    /// factorisation is left behind (the next step rebuilds it from the kept Jacobian).
    pub fn copy_into(&self, dst: &mut SimState) {
        let SimState {
            time,
            start_time,
            x,
            pid,
            command,
            delay,
            inputs,
            carried,
            memory,
            stats,
            events,
            demand,
        } = self;
        dst.time = *time;
        dst.start_time = *start_time;
        dst.x = *x;
        dst.pid = *pid;
        dst.command = *command;
        dst.delay.clone_from(delay);
        dst.inputs = *inputs;
        dst.carried.copy_unfactorised(carried);
        dst.memory = *memory;
        dst.stats = *stats;
        dst.events = *events;
        dst.demand = *demand;
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Simulator {
    pub rig: Rig,
    pub solver: Rosenbrock23<N_STATES>,
    pub s: SimState,
    /// Reference values of one chunk of controller samples; derived data, a pure function of the
    /// sample index, so it never needs saving with the state.
    reference_cache: RefCell<Option<ReferenceChunk>>,
    /// Integrator steps (accepted and rejected, since it started) beyond which this simulator
    /// refuses to step (`limit_work`); None: only the work bound of each `step_to`.
    work_limit: Option<u64>,
}

/// (chunk index, (r, dr/dt) of each of its samples).
type ReferenceChunk = (u64, Vec<(f64, f64)>);

/// Controller samples per chunk of the reference cache.
const REFERENCE_CHUNK: u64 = crate::model::waves::SAMPLE_CHUNK as u64;

impl Simulator {
    /// Builds the rig, sets the initial state and takes controller sample 0 with `inputs`.
    pub fn new(
        params: Parameters,
        inputs: [f64; N_INPUTS],
        start_time: f64,
        tolerance: f64,
    ) -> Result<Self, SimError> {
        check_inputs(&inputs)?;
        if !(tolerance > 0.0 && tolerance < 1.0) {
            return Err(SimError::Time(format!(
                "tolerance = {tolerance} must be in (0, 1)"
            )));
        }
        let rig = Rig::new(params)?;
        let x = rig.initial_state();
        let mut atol = [0.0; N_STATES];
        for i in 0..N_STATES {
            atol[i] = tolerance * STATE_SCALE[i];
        }
        let solver = Rosenbrock23 {
            rtol: tolerance,
            atol,
            max_steps: MAX_STEPS_PER_INTERVAL,
        };
        let mut sim = Simulator {
            solver,
            s: SimState {
                time: start_time,
                start_time,
                x,
                pid: PidState::default(),
                command: 0.0,
                delay: CommandDelay::start(0.0),
                inputs,
                carried: Carried::new(1e-5, JACOBIAN_MAX_AGE),
                memory: [0.0; ALL_SLOTS],
                stats: SolverStats::default(),
                events: EventCounts::default(),
                demand: Demand::default(),
            },
            rig,
            reference_cache: RefCell::new(None),
            work_limit: None,
        };
        let sample = sim.command_at_sample();
        sim.apply_command(sample);
        sim.s.delay = CommandDelay::start(sample.command);
        sim.s.memory = sim.rig.corrections.initial_memory(&sim.s.x, sample.command);
        Ok(sim)
    }

    pub fn time(&self) -> f64 {
        self.s.time
    }

    pub fn state(&self) -> &State {
        &self.s.x
    }

    pub fn sample_time(&self) -> f64 {
        self.rig.pid.sample_time_s
    }

    fn sample_instant(&self, k: u64) -> f64 {
        self.s.start_time + k as f64 * self.sample_time()
    }

    /// The time of the last controller sample taken (the start time before any).
    pub fn last_sample_time(&self) -> f64 {
        self.sample_instant(self.s.pid.samples.saturating_sub(1))
    }

    /// Whether the next controller sample falls on the current time.
    fn sample_due(&self) -> bool {
        (self.s.time - self.sample_instant(self.s.pid.samples)).abs() <= SAMPLE_SNAP_S
    }

    pub fn set_input(&mut self, index: usize, value: f64) -> Result<(), SimError> {
        if !value.is_finite() {
            return Err(SimError::Input {
                name: input_name(index),
                value,
            });
        }
        self.s.inputs[index] = value;
        Ok(())
    }

    /// A fresh Jacobian at every step instead of one kept for `JACOBIAN_MAX_AGE` steps. The
    /// diagnosis's replays and the emulator's recordings use it: two borderline cases of the
    /// trust suite change verdict under the kept Jacobian's 3e-7 m difference, so the diagnosis
    /// keeps the integrator its decisions were validated on until it is robust to that.
    pub fn jacobian_every_step(&mut self) {
        self.s.carried = Carried::every_step(self.s.carried.h_next());
    }

    /// Puts the rod at `position_m`, everything else as it is (a replay that ran on ahead of a
    /// log's first row to reach the motion there, moved back to where the log says the rod was).
    /// In closed loop the controller's integral takes up the change of the error, so that the
    /// command, and with it the motion, goes on as it was.
    pub fn move_rod_to(&mut self, position_m: f64) {
        let moved = position_m - self.s.x[crate::model::state::POSITION];
        self.s.x[crate::model::state::POSITION] = position_m;
        // A play on the rod position goes with it, so that its deflection stays what it was.
        self.s.memory = self.rig.corrections.moved_memory(&self.s.memory, moved);
        if self.rig.mode == ControllerMode::ClosedLoop {
            self.s.pid.integral += self.rig.pid.kp * moved;
            self.s.pid.previous_error -= moved;
        }
        self.s.carried.invalidate();
    }

    /// Adds `volts` to the controller's integral (a replay starting a mid-run log's closed loop
    /// with the integral the rig's controller had built, which the log does not show).
    pub fn add_to_controller_integral(&mut self, volts: f64) {
        self.s.pid.integral += volts;
    }

    pub fn set_tunable(&mut self, index: usize, value: f64) -> Result<(), SimError> {
        self.rig.set_tunable(index, value)?;
        self.s.carried.invalidate();
        Ok(())
    }

    /// (r, rdot) of a generated reference at controller sample `k`, through the chunk cache.
    fn reference_at_sample(&self, k: u64) -> Option<(f64, f64)> {
        let chunk = k / REFERENCE_CHUNK;
        let mut cache = self.reference_cache.borrow_mut();
        if cache.as_ref().map(|c| c.0) != Some(chunk) {
            let first = chunk * REFERENCE_CHUNK;
            let values = self.rig.reference.samples(
                self.sample_instant(first),
                self.sample_time(),
                REFERENCE_CHUNK as usize,
            )?;
            *cache = Some((chunk, values));
        }
        cache
            .as_ref()
            .map(|c| c.1[(k - chunk * REFERENCE_CHUNK) as usize])
    }

    /// (r, rdot) at the current time; at a due sample k = pid.samples, the sample's values.
    fn reference_now(&self) -> (f64, f64) {
        let generated = if self.sample_due() {
            self.reference_at_sample(self.s.pid.samples)
        } else {
            self.rig.reference.value_and_rate(self.s.time)
        };
        match generated {
            Some(rr) => rr,
            None => {
                let r = self.s.inputs[input::POSITION_REFERENCE];
                let rdot = if self.s.pid.samples == 0 {
                    0.0
                } else {
                    (r - self.s.pid.previous_reference) / self.sample_time()
                };
                (r, rdot)
            }
        }
    }

    /// The command the sample due now would apply, and the controller state after it.
    fn command_at_sample(&self) -> Sample {
        match self.rig.mode {
            ControllerMode::OpenLoop => Sample {
                command: self
                    .rig
                    .valve
                    .clamp_command(self.s.inputs[input::VALVE_COMMAND]),
                pid: PidState {
                    samples: self.s.pid.samples + 1,
                    ..self.s.pid
                },
                reference: None,
            },
            ControllerMode::ClosedLoop => {
                let (r, rdot) = self.reference_now();
                let (command, pid) =
                    self.rig
                        .pid
                        .sample(&self.s.pid, r, rdot, self.s.x[state::POSITION]);
                Sample {
                    command,
                    pid,
                    reference: Some((r, rdot)),
                }
            }
        }
    }

    /// Moves the correction terms' plays with the state and command of the sample just taken:
    /// at controller samples only, so that every interface moves them at the same instants.
    fn advance_memory(&mut self) {
        if self.rig.corrections.have_memory() {
            let drive = Drive {
                command_v: self
                    .s
                    .delay
                    .value_at(self.s.time, self.rig.valve.dead_time_s),
                memory: self.s.memory,
                ..Drive::default()
            };
            self.s.memory = self.rig.corrections.advance_memory(&self.s.x, &drive);
        }
    }

    fn apply_command(&mut self, sample: Sample) {
        let ev = &mut self.s.events;
        if let Some((r, rdot)) = sample.reference {
            if sample.command.abs() >= self.rig.valve.command_limit_v {
                ev.command_saturated += 1;
            }
            if r.abs() > self.rig.chambers.half_stroke_m {
                ev.beyond_stroke += 1;
            }
            if self.rig.too_fast(rdot) {
                ev.too_fast += 1;
            }
            let d = &mut self.s.demand;
            d.max_excursion_m = d.max_excursion_m.max(r.abs());
            d.max_speed_m_s = d.max_speed_m_s.max(rdot.abs());
        }
        self.s.command = sample.command;
        self.s.pid = sample.pid;
        self.s.delay.push_sample(self.s.time, sample.command);
    }

    /// Makes the open-loop valve command act from now on, between controller samples: what a
    /// recording's row means (its DAQ output changes there, measurement.md). The FMU never calls
    /// this: there the rig's DAQ acts at its own samples, whatever the communication step.
    pub fn latch_valve_command_now(&mut self) {
        if self.rig.mode == ControllerMode::OpenLoop && !self.sample_due() {
            let u = self
                .rig
                .valve
                .clamp_command(self.s.inputs[input::VALVE_COMMAND]);
            self.s.command = u;
            self.s.delay.push(self.s.time, u);
        }
    }

    /// Refuses (`TooManySteps`) every step once the integrator has taken `steps` in all since
    /// this simulator started, accepted and rejected: for a replay that is to be a small change
    /// of one whose work is known, and that has become something else (a probe that made the
    /// model unstable takes ever shorter steps until each `step_to`'s own bound stops it).
    pub fn limit_work(&mut self, steps: u64) {
        self.work_limit = Some(steps);
    }

    /// Integrator steps taken since this simulator started, accepted and rejected.
    pub fn work_done(&self) -> u64 {
        self.s.stats.steps + self.s.stats.rejected
    }

    /// Advances to `t_end`, taking every controller sample on the way. On error the simulator
    /// is left at the last instant it reached, which `time()` reports.
    pub fn step_to(&mut self, t_end: f64) -> Result<(), SimError> {
        self.step_to_with(t_end, &mut RigOnly)
    }

    /// `step_to` with the smooth intervals integrated by `interval` (the same controller
    /// samples, dead-time breakpoints and work bound: one timing for every caller).
    pub fn step_to_with<I: IntervalIntegrator>(
        &mut self,
        t_end: f64,
        interval: &mut I,
    ) -> Result<(), SimError> {
        if !(t_end.is_finite() && t_end >= self.s.time) {
            return Err(SimError::Time(format!(
                "cannot step from t = {} s to t = {t_end} s",
                self.s.time
            )));
        }
        let samples = ceil_count((t_end - self.s.time) / self.sample_time()) + 1;
        let mut budget = WORK_BASE.saturating_add(WORK_PER_SAMPLE.saturating_mul(samples));
        if let Some(limit) = self.work_limit {
            budget = budget.min(limit.saturating_sub(self.work_done()));
        }
        while self.s.time < t_end - SAMPLE_SNAP_S {
            if self.sample_due() {
                let sample = self.command_at_sample();
                self.apply_command(sample);
                self.advance_memory();
            }
            let next_sample = self.sample_instant(self.s.pid.samples);
            let dead_time = self.rig.valve.dead_time_s;
            let mut t_b = t_end.min(next_sample);
            if dead_time > 0.0 {
                if let Some(tb) = self.s.delay.next_breakpoint(self.s.time, dead_time) {
                    t_b = t_b.min(tb);
                }
            }
            let snapped_to_sample = (t_b - next_sample).abs() <= SAMPLE_SNAP_S;
            if snapped_to_sample {
                t_b = next_sample;
            }
            if (t_b - t_end).abs() <= SAMPLE_SNAP_S {
                t_b = t_end;
            }
            let drive = Drive {
                command_v: self.s.delay.delayed(self.s.time, dead_time),
                pto_force_n: self.s.inputs[input::PTO_FORCE],
                time_s: self.last_sample_time(),
                memory: self.s.memory,
            };
            let was_at_floor = self.at_floor();
            let solver = Rosenbrock23 {
                max_steps: budget.min(self.solver.max_steps),
                ..self.solver.clone()
            };
            let span = (self.s.time, t_b);
            let stats = interval
                .integrate(
                    &self.rig,
                    drive,
                    &solver,
                    &mut self.s.x,
                    span,
                    &mut self.s.carried,
                )
                .map_err(SimError::Solver)?;
            budget = budget.saturating_sub(stats.steps + stats.rejected);
            self.s.stats.add(&stats);
            self.s.time = t_b;
            self.count_contacts(was_at_floor);
        }
        self.s.time = t_end;
        Ok(())
    }

    /// Counts a new vapour-floor contact and an end-stop contact after an interval or step.
    fn count_contacts(&mut self, was_at_floor: bool) {
        if !was_at_floor && self.at_floor() {
            self.s.events.cavitation_floor += 1;
        }
        if self.s.x[state::POSITION].abs() > self.rig.chambers.half_stroke_m {
            self.s.events.end_stop += 1;
        }
    }

    fn at_floor(&self) -> bool {
        use crate::model::chamber::P_FLOOR_PA;
        let x = &self.s.x;
        x[state::PRESSURE_A] <= P_FLOOR_PA
            || x[state::PRESSURE_B] <= P_FLOOR_PA
            || (self.rig.counterbalance.is_some() && x[state::LINE_PRESSURE] <= P_FLOOR_PA)
    }

    /// The outputs of model.md section 9 at the current time. `command`, `reference` and
    /// `tracking_error` are those of the last controller sample taken (what it applied, the
    /// reference it followed, the error r - y it saw), never a preview of one due now: a sample at t_k is taken when the simulation goes on from t_k, with the inputs
    /// set for it, so at t_k they say what the valve was given over the interval that ended
    /// there (at t = 0, sample 0's), and no input set afterwards changes them.
    pub fn outputs(&self) -> [f64; N_OUTPUTS] {
        let x = &self.s.x;
        let ev = self.rig.evaluate(x, &self.output_drive());
        let mut o = self.state_outputs(ev.p_s);
        o[output::FLOW_A] = ev.flows.q_a();
        o[output::FLOW_B] = ev.flows.q_b();
        o[output::PISTON_FORCE] = ev.piston_force;
        o[output::PTO_POWER] = ev.pto_load * x[state::VELOCITY];
        o[output::HYDRAULIC_POWER] = ev.p_s * (ev.flows.q_pa + ev.flows.q_pb);
        o
    }

    /// The outputs a rig's sensors record, as `outputs` gives them, without the valve flows,
    /// forces and powers (left 0; [`needs_evaluation`]): no right-hand side is evaluated. A
    /// replay takes them at every row, where the whole evaluation was a tenth of its time.
    pub fn sensed_outputs(&self) -> [f64; N_OUTPUTS] {
        let x = &self.s.x;
        let corrections = self.rig.corrections.values(x, &self.output_drive());
        self.state_outputs(self.rig.supply_pressure(x) + corrections.of(Balance::Supply))
    }

    /// What the outputs' right-hand side is evaluated under: the last sample's command.
    fn output_drive(&self) -> Drive {
        Drive {
            command_v: self.s.command,
            pto_force_n: self.s.inputs[input::PTO_FORCE],
            time_s: self.last_sample_time(),
            memory: self.s.memory,
        }
    }

    /// The outputs read off the state and the controller, with the supply pressure `p_s`
    /// the valve sees.
    fn state_outputs(&self, p_s: f64) -> [f64; N_OUTPUTS] {
        let x = &self.s.x;
        let mut o = [0.0; N_OUTPUTS];
        o[output::POSITION] = x[state::POSITION];
        o[output::VELOCITY] = x[state::VELOCITY];
        o[output::SPOOL_POSITION] = x[state::SPOOL_POSITION];
        o[output::SPOOL_FEEDBACK] = self.rig.valve.feedback_v(x[state::SPOOL_POSITION]);
        o[output::PRESSURE_A] = x[state::PRESSURE_A];
        o[output::PRESSURE_B] = x[state::PRESSURE_B];
        (o[output::PORT_PRESSURE_A], o[output::PORT_PRESSURE_B]) = self.rig.port_pressures(x);
        o[output::SUPPLY_PRESSURE] = p_s;
        o[output::COMMAND] = self.s.command;
        if self.rig.mode == ControllerMode::ClosedLoop {
            o[output::REFERENCE] = self.s.pid.previous_reference;
            o[output::TRACKING_ERROR] = self.s.pid.previous_error;
        }
        o
    }
}

/// Whether output `index` comes from the right-hand side's evaluation (a valve flow, the piston
/// force, a power), which [`Simulator::sensed_outputs`] leaves out.
pub fn needs_evaluation(index: usize) -> bool {
    [
        output::FLOW_A,
        output::FLOW_B,
        output::PISTON_FORCE,
        output::PTO_POWER,
        output::HYDRAULIC_POWER,
    ]
    .contains(&index)
}

/// The canonical name of input `index`.
pub fn input_name(index: usize) -> &'static str {
    use crate::model::params::{Causality, VARIABLES};
    VARIABLES
        .iter()
        .find(|v| v.causality == Causality::Input && v.index == index)
        .map(|v| v.name)
        .unwrap_or("input")
}

fn check_inputs(inputs: &[f64; N_INPUTS]) -> Result<(), SimError> {
    for (i, &v) in inputs.iter().enumerate() {
        if !v.is_finite() {
            return Err(SimError::Input {
                name: input_name(i),
                value: v,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    /// `ceil_count` is `ceil` on whole numbers, just above and below them, and across the
    /// sample counts a 1 ms step meets (q up to ten million samples).
    #[test]
    fn ceil_count_is_ceil() {
        for q in [
            0.0,
            1e-300,
            0.5,
            1.0,
            1.0 + f64::EPSILON,
            2.0 - 1e-15,
            1e7,
            1e7 + 0.5,
        ] {
            assert_eq!(super::ceil_count(q), q.ceil() as u64, "{q}");
        }
        for k in 0..100_000u64 {
            let q = k as f64 * 0.013_7;
            assert_eq!(super::ceil_count(q), q.ceil() as u64, "{q}");
        }
    }
}
