//! Which state of the FMI 2.0 co-simulation state machine (section 4.2.4) allows which call: one
//! table, read by the C boundary before every call and by the instance's own methods. A function
//! that is not listed is allowed in every state (fmi2Reset, fmi2SetDebugLogging, the FMU-state
//! functions) or is unsupported and refused everywhere.

use super::instance::{FmiError, FmiResult, Phase};
use Phase::*;

const GET: &[Phase] = &[InitializationMode, StepComplete, StepFailed, Terminated];
const SET: &[Phase] = &[Instantiated, InitializationMode, StepComplete];
const STATUS: &[Phase] = &[StepComplete, StepFailed, Terminated];

pub const CALLS: &[(&str, &[Phase])] = &[
    ("fmi2SetupExperiment", &[Instantiated]),
    ("fmi2EnterInitializationMode", &[Instantiated]),
    ("fmi2ExitInitializationMode", &[InitializationMode]),
    ("fmi2Terminate", &[StepComplete, StepFailed]),
    ("fmi2DoStep", &[StepComplete]),
    ("fmi2GetReal", GET),
    ("fmi2GetInteger", GET),
    ("fmi2GetBoolean", GET),
    ("fmi2GetString", GET),
    ("fmi2SetReal", SET),
    ("fmi2SetInteger", SET),
    ("fmi2SetBoolean", SET),
    ("fmi2SetString", SET),
    ("fmi2GetStatus", STATUS),
    ("fmi2GetRealStatus", STATUS),
    ("fmi2GetIntegerStatus", STATUS),
    ("fmi2GetBooleanStatus", STATUS),
    ("fmi2GetStringStatus", STATUS),
];

/// The states `function` is allowed in, if it is restricted.
pub fn allowed(function: &str) -> Option<&'static [Phase]> {
    CALLS.iter().find(|c| c.0 == function).map(|c| c.1)
}

/// Refuses `function` in `phase` when the table does, with a message naming both.
pub fn check(phase: Phase, function: &str) -> FmiResult<()> {
    match allowed(function) {
        Some(ok) if !ok.contains(&phase) => Err(FmiError::error(format!(
            "{function} is not allowed in state {}; allowed in: {}",
            phase.name(),
            ok.iter().map(|p| p.name()).collect::<Vec<_>>().join(", ")
        ))),
        _ => Ok(()),
    }
}
