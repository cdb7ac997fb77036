//! One FMU instance: the FMI 2.0 co-simulation state machine, value references, start values
//! and the stepping of the simulator. Safe Rust; `ffi.rs` turns C calls into these methods.
//!
//! Refused calls (wrong state, bad arguments, values out of range) return an error and leave the
//! instance exactly as it was, so the importer may correct the call and continue.

use super::state::{decode, encode};
use crate::model::params::{
    check_value, variable_by_vr, Causality, VarKind, Variable, N_INPUTS, N_OUTPUTS,
};
use crate::model::{Parameters, Rig};
use crate::simulator::{EventCounts, SimError, Simulator, DEFAULT_TOLERANCE};

/// Which interface an instance was made for: fmi2Instantiate's fmuType, or which of
/// fmi3InstantiateCoSimulation and fmi3InstantiateModelExchange made it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    CoSimulation,
    ModelExchange,
    CoSimulation3,
    ModelExchange3,
}

impl Interface {
    pub fn is_model_exchange(self) -> bool {
        matches!(self, Interface::ModelExchange | Interface::ModelExchange3)
    }

    pub fn is_fmi3(self) -> bool {
        matches!(self, Interface::CoSimulation3 | Interface::ModelExchange3)
    }

    /// The standard's name of the interface and version, for messages.
    pub fn title(self) -> &'static str {
        match self {
            Interface::CoSimulation => "FMI 2.0 Co-Simulation",
            Interface::ModelExchange => "FMI 2.0 Model Exchange",
            Interface::CoSimulation3 => "FMI 3.0 Co-Simulation",
            Interface::ModelExchange3 => "FMI 3.0 Model Exchange",
        }
    }
}

/// The states of the FMI 2.0 state machines this FMU can be in: co-simulation (section 4.2.4)
/// steps, model exchange (section 3.2.3) switches between event and continuous-time mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    EventMode,
    ContinuousTimeMode,
}

impl Phase {
    pub fn name(self) -> &'static str {
        match self {
            Phase::Instantiated => "Instantiated",
            Phase::InitializationMode => "InitializationMode",
            Phase::StepComplete => "StepComplete",
            Phase::StepFailed => "StepFailed",
            Phase::Terminated => "Terminated",
            Phase::EventMode => "EventMode",
            Phase::ContinuousTimeMode => "ContinuousTimeMode",
        }
    }

    pub fn code(self) -> u8 {
        match self {
            Phase::Instantiated => 0,
            Phase::InitializationMode => 1,
            Phase::StepComplete => 2,
            Phase::StepFailed => 3,
            Phase::Terminated => 4,
            Phase::EventMode => 5,
            Phase::ContinuousTimeMode => 6,
        }
    }

    pub fn from_code(c: u8) -> Option<Phase> {
        Some(match c {
            0 => Phase::Instantiated,
            1 => Phase::InitializationMode,
            2 => Phase::StepComplete,
            3 => Phase::StepFailed,
            4 => Phase::Terminated,
            5 => Phase::EventMode,
            6 => Phase::ContinuousTimeMode,
            _ => return None,
        })
    }
}

/// Log categories of modelDescription.xml.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    Events,
    Warning,
    Error,
    Fatal,
    Solver,
    Calls,
}

/// The model description's log categories (generated from it by build.rs) with the kind of
/// message each carries; the array lengths make a category added to one and not the other a
/// compile error.
pub const CATEGORIES: [(&str, Category); 6] = {
    use crate::model::params::LOG_CATEGORIES as N;
    [
        (N[0], Category::Events),
        (N[1], Category::Warning),
        (N[2], Category::Error),
        (N[3], Category::Fatal),
        (N[4], Category::Solver),
        (N[5], Category::Calls),
    ]
};

impl Category {
    pub fn name(self) -> &'static str {
        CATEGORIES
            .iter()
            .find(|(_, c)| *c == self)
            .map(|(n, _)| *n)
            .unwrap_or("logAll")
    }
}

/// Outcome of a refused or partly failed call.
#[derive(Clone, Debug, PartialEq)]
pub struct FmiError {
    pub discard: bool,
    pub message: String,
}

impl FmiError {
    pub fn error(message: impl Into<String>) -> Self {
        FmiError {
            discard: false,
            message: message.into(),
        }
    }
}

pub type FmiResult<T> = Result<T, FmiError>;

/// What the experiment set-up gave.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Experiment {
    pub tolerance: Option<f64>,
    pub start_time: f64,
    pub stop_time: Option<f64>,
}

impl Default for Experiment {
    fn default() -> Self {
        Experiment {
            tolerance: None,
            start_time: 0.0,
            stop_time: None,
        }
    }
}

/// Everything a get/set FMU state must carry.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    pub phase: Phase,
    pub params: Parameters,
    pub inputs: [f64; N_INPUTS],
    pub experiment: Experiment,
    pub sim: Option<crate::simulator::SimState>,
    pub last_successful_time: f64,
}

pub struct Instance {
    pub name: String,
    pub interface: Interface,
    pub resource_location: String,
    pub phase: Phase,
    pub params: Parameters,
    /// The FMU's start values (the defaults, or those its resources carry).
    pub start: Parameters,
    pub inputs: [f64; N_INPUTS],
    pub experiment: Experiment,
    pub sim: Option<Simulator>,
    pub last_successful_time: f64,
    /// Categories switched on by fmi2SetDebugLogging (errors are always reported).
    pub enabled: Vec<Category>,
    pub logging_on: bool,
    /// Messages for the logger, drained by the C boundary after each call.
    pub pending_log: Vec<(Category, String)>,
    /// Scratch copy of the simulator state at the start of a step.
    rollback: Option<crate::simulator::SimState>,
    /// Inputs already warned about as ignored by the mode (warned once each).
    warned_ignored: [bool; N_INPUTS],
    /// Model exchange: what drove the right-hand side in the last continuous-time phase, to
    /// tell the importer when an event makes it jump (none yet: the first event restarts).
    pub(super) continuous_drive: Option<crate::simulator::DiscreteDrive>,
    /// The state table's recent answers for this instance (`calls::RecentlyAllowed`).
    allowed: super::calls::RecentlyAllowed,
}

pub(super) const COMM_POINT_TOLERANCE: f64 = 1e-9;

/// Value reference of FMI 3.0's independent variable `time` (no 2.0 variable uses it).
pub const TIME_VR: u32 = 0;

impl Instance {
    pub fn new(
        name: &str,
        interface: Interface,
        resource_location: &str,
        logging_on: bool,
        start: Parameters,
    ) -> Self {
        Instance {
            name: name.to_string(),
            interface,
            resource_location: resource_location.to_string(),
            phase: Phase::Instantiated,
            params: start.clone(),
            start,
            inputs: [0.0; N_INPUTS],
            experiment: Experiment::default(),
            sim: None,
            last_successful_time: 0.0,
            enabled: if logging_on {
                CATEGORIES.iter().map(|c| c.1).collect()
            } else {
                vec![]
            },
            logging_on,
            pending_log: vec![],
            rollback: None,
            warned_ignored: [false; N_INPUTS],
            continuous_drive: None,
            allowed: Default::default(),
        }
    }

    /// Warns once per input when a non-zero value is set that the current mode ignores.
    fn warn_ignored_inputs(&mut self) {
        for i in 0..N_INPUTS {
            if self.inputs[i] == 0.0 || self.warned_ignored[i] {
                continue;
            }
            if let Some(why) = crate::model::ignored_input(&self.params, i) {
                self.warned_ignored[i] = true;
                let name = crate::model::params::VARIABLES
                    .iter()
                    .find(|v| v.causality == Causality::Input && v.index == i)
                    .map(|v| v.name)
                    .unwrap_or("input");
                let msg = format!("{name} = {} is ignored: {why}", self.inputs[i]);
                // Said even with debug logging off: the standard's logger is for calls that do
                // not behave as the caller meant, and this one does nothing.
                self.pending_log.push((Category::Warning, msg));
            }
        }
    }

    pub fn log(&mut self, cat: Category, msg: impl Into<String>) {
        if self.logs(cat) {
            self.pending_log.push((cat, msg.into()));
        }
    }

    /// Whether a message of `cat` would be kept: asked before formatting one in a step's hot
    /// path (a saturated command formats its event message at every step otherwise).
    pub fn logs(&self, cat: Category) -> bool {
        matches!(cat, Category::Error | Category::Fatal) || self.enabled.contains(&cat)
    }

    /// Refuses `function` unless the state table of this instance's interface (`calls.rs`)
    /// allows it in the current state. The C boundary asks before every call.
    pub fn require(&mut self, function: &'static str) -> FmiResult<()> {
        self.allowed.check(self.interface, self.phase, function)
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> FmiResult<()> {
        let mut chosen = vec![];
        for c in categories {
            match CATEGORIES.iter().find(|(n, _)| n == c) {
                Some((_, cat)) => chosen.push(*cat),
                None => {
                    return Err(FmiError::error(format!(
                        "unknown log category '{c}'; known: {}",
                        CATEGORIES.map(|c| c.0).join(", ")
                    )))
                }
            }
        }
        if categories.is_empty() {
            chosen = CATEGORIES.iter().map(|c| c.1).collect();
        }
        self.logging_on = on;
        for c in chosen {
            self.enabled.retain(|e| *e != c);
            if on {
                self.enabled.push(c);
            }
        }
        Ok(())
    }

    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> FmiResult<()> {
        if let Some(t) = tolerance {
            if !(t > 0.0 && t < 1.0) {
                return Err(FmiError::error(format!(
                    "tolerance = {t} must be in (0, 1)"
                )));
            }
        }
        if !start.is_finite() {
            return Err(FmiError::error(format!(
                "startTime = {start} is not finite"
            )));
        }
        if let Some(s) = stop {
            if !(s.is_finite() && s >= start) {
                return Err(FmiError::error(format!(
                    "stopTime = {s} must be finite and not before startTime = {start}"
                )));
            }
        }
        self.experiment = Experiment {
            tolerance,
            start_time: start,
            stop_time: stop,
        };
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> FmiResult<()> {
        self.phase = Phase::InitializationMode;
        Ok(())
    }

    pub(super) fn fresh_simulator(&self) -> FmiResult<Simulator> {
        Simulator::new(
            self.params.clone(),
            self.inputs,
            self.experiment.start_time,
            self.experiment.tolerance.unwrap_or(DEFAULT_TOLERANCE),
        )
        .map_err(|e| FmiError::error(format!("initialisation failed: {e}")))
    }

    pub fn exit_initialization_mode(&mut self) -> FmiResult<()> {
        let sim = self.fresh_simulator()?;
        self.last_successful_time = sim.time();
        self.sim = Some(sim);
        self.phase = if self.interface.is_model_exchange() {
            Phase::EventMode
        } else {
            Phase::StepComplete
        };
        Ok(())
    }

    pub fn terminate(&mut self) -> FmiResult<()> {
        self.phase = Phase::Terminated;
        Ok(())
    }

    pub fn reset(&mut self) {
        let fresh = Instance::new(
            &self.name,
            self.interface,
            &self.resource_location,
            self.logging_on,
            self.start.clone(),
        );
        let enabled = std::mem::take(&mut self.enabled);
        let log = std::mem::take(&mut self.pending_log);
        *self = Instance {
            enabled,
            pending_log: log,
            ..fresh
        };
    }

    fn lookup(&self, vr: u32, kind: VarKind, function: &str) -> FmiResult<&'static Variable> {
        match variable_by_vr(vr) {
            Some(v) if v.kind == kind => Ok(v),
            Some(v) => Err(FmiError::error(format!(
                "{function}: value reference {vr} is '{}', a {:?} variable",
                v.name, v.kind
            ))),
            None => Err(FmiError::error(format!(
                "{function}: unknown value reference {vr}"
            ))),
        }
    }

    /// `f` of the running simulator, or before initialisation of one built from the start
    /// values (what the getters report then).
    pub(super) fn on_simulator<T>(&self, f: impl FnOnce(&Simulator) -> T) -> FmiResult<T> {
        match &self.sim {
            Some(s) => Ok(f(s)),
            None => Ok(f(&self.fresh_simulator()?)),
        }
    }

    /// Outputs at the current time (computed once per get call).
    fn outputs(&self) -> FmiResult<[f64; N_OUTPUTS]> {
        self.on_simulator(Simulator::outputs)
    }

    fn current_params(&self) -> &Parameters {
        self.sim
            .as_ref()
            .map(|s| &s.rig.params)
            .unwrap_or(&self.params)
    }

    /// Whether `vr` is FMI 3.0's independent variable `time` (the 2.0 interface has none).
    fn is_time(&self, vr: u32, kind: VarKind) -> bool {
        vr == TIME_VR && kind == VarKind::Real && self.interface.is_fmi3()
    }

    /// The current time: the simulator's, or before initialisation the start time.
    fn time_now(&self) -> f64 {
        self.sim
            .as_ref()
            .map_or(self.experiment.start_time, Simulator::time)
    }

    /// Hands each requested value to `put(i, value)`, after every reference was checked (a
    /// refused call writes nothing). No allocation: importers call this after every step.
    pub fn get_values(
        &self,
        vrs: &[u32],
        kind: VarKind,
        function: &str,
        mut put: impl FnMut(usize, f64),
    ) -> FmiResult<()> {
        let (mut any_output, mut any_evaluated, mut any_state) = (false, false, false);
        for &vr in vrs.iter().filter(|&&vr| !self.is_time(vr, kind)) {
            let v = self.lookup(vr, kind, function)?;
            match v.causality {
                Causality::Output => {
                    any_output = true;
                    any_evaluated |= crate::simulator::needs_evaluation(v.index);
                }
                Causality::State | Causality::Derivative => any_state = true,
                _ => {}
            }
        }
        let outputs = match (any_output, any_evaluated) {
            (false, _) => None,
            (true, false) => Some(self.on_simulator(Simulator::sensed_outputs)?),
            (true, true) => Some(self.outputs()?),
        };
        let states = if any_state {
            Some(self.states_and_derivatives()?)
        } else {
            None
        };
        for (i, &vr) in vrs.iter().enumerate() {
            if self.is_time(vr, kind) {
                put(i, self.time_now());
                continue;
            }
            let v = self.lookup(vr, kind, function)?;
            put(
                i,
                match v.causality {
                    Causality::Parameter => self.current_params().get(v.index),
                    Causality::Input => self.inputs[v.index],
                    Causality::Output => outputs.map(|o| o[v.index]).unwrap_or(0.0),
                    Causality::State => states.map(|s| s.0[v.index]).unwrap_or(0.0),
                    Causality::Derivative => states.map(|s| s.1[v.index]).unwrap_or(0.0),
                },
            );
        }
        Ok(())
    }

    /// The continuous state and its derivative now (before initialisation: those of the start).
    fn states_and_derivatives(&self) -> FmiResult<(crate::model::State, crate::model::State)> {
        self.on_simulator(|s| (*s.state(), s.derivative_now()))
    }

    /// Sets values atomically: every value is checked before any is stored.
    pub fn set_values(
        &mut self,
        vrs: &[u32],
        values: &[f64],
        kind: VarKind,
        function: &str,
    ) -> FmiResult<()> {
        let running = self.sim.is_some();
        let continuous_time = self.phase == Phase::ContinuousTimeMode;
        let mut params = self.params.clone();
        let mut inputs = self.inputs;
        let mut rig: Option<Rig> = self.sim.as_ref().map(|s| s.rig.clone());
        for (&vr, &value) in vrs.iter().zip(values) {
            if self.is_time(vr, kind) {
                return Err(FmiError::error(format!(
                    "{function}: 'time' is the independent variable: fmi3DoStep (co-simulation) and fmi3SetTime (model exchange) move it"
                )));
            }
            let v = self.lookup(vr, kind, function)?;
            match v.causality {
                Causality::Output | Causality::State | Causality::Derivative => {
                    return Err(FmiError::error(format!(
                        "{function}: '{}' is computed by the FMU and cannot be set{}",
                        v.name,
                        if v.causality == Causality::Output {
                            ""
                        } else {
                            " (continuous states: fmi2SetContinuousStates)"
                        }
                    )))
                }
                Causality::Input => {
                    check_value(v, value)
                        .map_err(|e| FmiError::error(format!("{function}: input {e}")))?;
                    inputs[v.index] = value;
                }
                Causality::Parameter if continuous_time => {
                    return Err(FmiError::error(format!(
                        "{function}: '{}' is a parameter; in Continuous-Time Mode only inputs can be set (tunable parameters in Event Mode)",
                        v.name
                    )))
                }
                Causality::Parameter => {
                    if running {
                        let r = rig
                            .as_mut()
                            .ok_or_else(|| FmiError::error("no simulator"))?;
                        r.set_tunable(v.index, value)
                            .map_err(|e| FmiError::error(format!("{function}: {e}")))?;
                    }
                    params
                        .set(v.index, value)
                        .map_err(|e| FmiError::error(format!("{function}: {e}")))?;
                }
            }
        }
        self.params = params;
        self.inputs = inputs;
        self.warn_ignored_inputs();
        if let (Some(sim), Some(r)) = (self.sim.as_mut(), rig) {
            sim.rig = r;
            for (i, &u) in inputs.iter().enumerate() {
                // Values were checked above, so this cannot fail.
                let _ = sim.set_input(i, u);
            }
        }
        Ok(())
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> FmiResult<()> {
        let sim = self
            .sim
            .as_mut()
            .ok_or_else(|| FmiError::error("not initialised"))?;
        if !(h.is_finite() && h > 0.0) {
            return Err(FmiError::error(format!(
                "communicationStepSize = {h} must be positive and finite"
            )));
        }
        let now = sim.time();
        if !t.is_finite() || (t - now).abs() > COMM_POINT_TOLERANCE * now.abs().max(1.0) {
            return Err(FmiError::error(format!(
                "currentCommunicationPoint = {t} s but the FMU is at t = {now} s"
            )));
        }
        let t_end = t + h;
        if let Some(stop) = self.experiment.stop_time {
            if t_end > stop + COMM_POINT_TOLERANCE * stop.abs().max(1.0) {
                return Err(FmiError::error(format!(
                    "step to t = {t_end} s goes past stopTime = {stop} s"
                )));
            }
        }
        let before_events = sim.s.events;
        // The state to roll back to, copied into a kept buffer (no allocation per step).
        match self.rollback.as_mut() {
            Some(r) => sim.s.copy_into(r),
            None => self.rollback = Some(sim.s.clone()),
        }
        match sim.step_to(t_end) {
            Ok(()) => {
                self.last_successful_time = t_end;
                let after = sim.s.events;
                let stats = sim.s.stats;
                self.report_events(before_events, after, t_end);
                if self.enabled.contains(&Category::Solver) {
                    self.log(
                        Category::Solver,
                        format!(
                            "t = {t_end} s: {} steps, {} rejected in total",
                            stats.steps, stats.rejected
                        ),
                    );
                }
                Ok(())
            }
            Err(e) => {
                if let Some(r) = &self.rollback {
                    r.copy_into(&mut sim.s);
                }
                self.last_successful_time = t;
                let discard = matches!(e, SimError::Solver(_));
                self.phase = self.phase_after_failed_step(discard);
                Err(FmiError {
                    discard,
                    message: format!("from t = {t} s: {e}; state kept at t = {t} s"),
                })
            }
        }
    }

    /// FMI 2.0 goes to its StepFailed state. FMI 3.0 has none: a discarded step leaves the FMU
    /// in Step Mode as it was before the call (the state is rolled back), and an error ends in
    /// Terminated (section 3.2, super state FMU State Setable).
    fn phase_after_failed_step(&self, discard: bool) -> Phase {
        match (self.interface.is_fmi3(), discard) {
            (false, _) => Phase::StepFailed,
            (true, true) => Phase::StepComplete,
            (true, false) => Phase::Terminated,
        }
    }

    pub(super) fn report_events(&mut self, before: EventCounts, after: EventCounts, t: f64) {
        let events = self.logs(Category::Events);
        if events && after.cavitation_floor > before.cavitation_floor {
            self.log(
                Category::Events,
                format!(
                    "t = {t:.3} s: a chamber pressure reached the vapour floor (-0.99 bar gauge)"
                ),
            );
        }
        if events && after.end_stop > before.end_stop {
            self.log(
                Category::Events,
                format!("t = {t:.3} s: the piston is on an end stop"),
            );
        }
        let warn = crossed_decade(before.too_fast, after.too_fast)
            || crossed_decade(before.beyond_stroke, after.beyond_stroke);
        // The capacity takes a square root and a few divisions: only for a warning.
        let cap = self.sim.as_ref().filter(|_| warn).map(|s| {
            (
                s.rig.velocity_capacity_m_s(),
                s.rig.chambers.half_stroke_m,
                s.s.demand,
            )
        });
        if let Some((v_cap, half, demand)) = cap {
            if crossed_decade(before.too_fast, after.too_fast) {
                self.log(Category::Warning, format!(
                    "t = {t} s: the reference asks for up to {:.3} m/s, more than the {v_cap:.3} m/s valve and pump can deliver ({} samples so far); the rig cannot follow it there",
                    demand.max_speed_m_s, after.too_fast
                ));
            }
            if crossed_decade(before.beyond_stroke, after.beyond_stroke) {
                self.log(Category::Warning, format!(
                    "t = {t} s: the reference reaches {:.3} m, beyond the stroke of +-{half:.3} m ({} samples so far); lower wave.height or raise wave.scale",
                    demand.max_excursion_m, after.beyond_stroke
                ));
            }
        }
        if events && after.command_saturated > before.command_saturated {
            self.log(
                Category::Events,
                format!("t = {t:.3} s: the controller command is saturated at the valve's limit"),
            );
        }
    }

    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            phase: self.phase,
            params: self.params.clone(),
            inputs: self.inputs,
            experiment: self.experiment,
            sim: self.sim.as_ref().map(|s| s.s.clone()),
            last_successful_time: self.last_successful_time,
        }
    }

    /// Restores a snapshot; the instance is unchanged if it does not fit this FMU.
    pub fn restore(&mut self, snap: &Snapshot) -> FmiResult<()> {
        let belongs = match snap.phase {
            Phase::StepComplete | Phase::StepFailed => !self.interface.is_model_exchange(),
            Phase::EventMode | Phase::ContinuousTimeMode => self.interface.is_model_exchange(),
            _ => true,
        };
        if !belongs {
            return Err(FmiError::error(format!(
                "the FMU state was taken in state {} of the other interface; this instance is {}",
                snap.phase.name(),
                self.interface.title()
            )));
        }
        let sim = match &snap.sim {
            None => None,
            Some(s) => {
                let mut sim = Simulator::new(
                    snap.params.clone(),
                    snap.inputs,
                    s.start_time,
                    snap.experiment.tolerance.unwrap_or(DEFAULT_TOLERANCE),
                )
                .map_err(|e| FmiError::error(format!("the FMU state does not fit: {e}")))?;
                sim.s = s.clone();
                Some(sim)
            }
        };
        self.phase = snap.phase;
        self.params = snap.params.clone();
        self.inputs = snap.inputs;
        self.experiment = snap.experiment;
        self.sim = sim;
        self.last_successful_time = snap.last_successful_time;
        self.continuous_drive = None;
        Ok(())
    }

    pub fn serialize(&self) -> Vec<u8> {
        encode(&self.snapshot())
    }

    pub fn deserialize(&mut self, bytes: &[u8]) -> FmiResult<()> {
        let snap = decode(bytes).map_err(|e| FmiError::error(e.0))?;
        self.restore(&snap)
    }
}

/// Warn at the 1st, 10th, 100th, ... occurrence: enough to be told, never a flood.
fn crossed_decade(before: u64, after: u64) -> bool {
    let mut d = 1;
    while d <= after {
        if before < d {
            return true;
        }
        d *= 10;
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_generated_log_category_carries_its_kind_of_message() {
        let expect = [
            ("logEvents", Category::Events),
            ("logStatusWarning", Category::Warning),
            ("logStatusError", Category::Error),
            ("logStatusFatal", Category::Fatal),
            ("logSolver", Category::Solver),
            ("logCalls", Category::Calls),
        ];
        assert_eq!(CATEGORIES, expect);
    }
}
