//! Which state of which FMI state machine allows which call: one table per interface, read by
//! the C boundary before every call. Co-simulation follows FMI 2.0 section 4.2.4, model exchange
//! section 3.2.3. A function that a table does not list is allowed in every state of that
//! interface (fmi2Reset, fmi2SetDebugLogging, the FMU-state functions); a function that belongs
//! to the other interface is refused with the reason.

use super::instance::{FmiError, FmiResult, Interface, Phase};
use Phase::*;

/// A function and the states it is allowed in.
type Row = (&'static str, &'static [Phase]);

const CS_GET: &[Phase] = &[InitializationMode, StepComplete, StepFailed, Terminated];
const CS_SET: &[Phase] = &[Instantiated, InitializationMode, StepComplete];
const CS_STATUS: &[Phase] = &[StepComplete, StepFailed, Terminated];

/// FMI 2.0 co-simulation.
pub const CO_SIMULATION: &[Row] = &[
    ("fmi2SetupExperiment", &[Instantiated]),
    ("fmi2EnterInitializationMode", &[Instantiated]),
    ("fmi2ExitInitializationMode", &[InitializationMode]),
    ("fmi2Terminate", &[StepComplete, StepFailed]),
    ("fmi2DoStep", &[StepComplete]),
    ("fmi2GetReal", CS_GET),
    ("fmi2GetInteger", CS_GET),
    ("fmi2GetBoolean", CS_GET),
    ("fmi2GetString", CS_GET),
    ("fmi2SetReal", CS_SET),
    ("fmi2SetInteger", CS_SET),
    ("fmi2SetBoolean", CS_SET),
    ("fmi2SetString", CS_SET),
    ("fmi2GetStatus", CS_STATUS),
    ("fmi2GetRealStatus", CS_STATUS),
    ("fmi2GetIntegerStatus", CS_STATUS),
    ("fmi2GetBooleanStatus", CS_STATUS),
    ("fmi2GetStringStatus", CS_STATUS),
];

const ME_GET: &[Phase] = &[
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    Terminated,
];
const ME_RUNNING: &[Phase] = &[EventMode, ContinuousTimeMode];

/// FMI 2.0 model exchange.
pub const MODEL_EXCHANGE: &[Row] = &[
    ("fmi2SetupExperiment", &[Instantiated]),
    ("fmi2EnterInitializationMode", &[Instantiated]),
    ("fmi2ExitInitializationMode", &[InitializationMode]),
    ("fmi2Terminate", ME_RUNNING),
    ("fmi2GetReal", ME_GET),
    ("fmi2GetInteger", ME_GET),
    ("fmi2GetBoolean", ME_GET),
    ("fmi2GetString", ME_GET),
    (
        "fmi2SetReal",
        &[
            Instantiated,
            InitializationMode,
            EventMode,
            ContinuousTimeMode,
        ],
    ),
    (
        "fmi2SetInteger",
        &[Instantiated, InitializationMode, EventMode],
    ),
    (
        "fmi2SetBoolean",
        &[Instantiated, InitializationMode, EventMode],
    ),
    (
        "fmi2SetString",
        &[Instantiated, InitializationMode, EventMode],
    ),
    ("fmi2GetDirectionalDerivative", ME_GET),
    ("fmi2EnterEventMode", ME_RUNNING),
    ("fmi2NewDiscreteStates", &[EventMode]),
    ("fmi2EnterContinuousTimeMode", &[EventMode]),
    ("fmi2CompletedIntegratorStep", &[ContinuousTimeMode]),
    ("fmi2SetTime", ME_RUNNING),
    ("fmi2SetContinuousStates", &[ContinuousTimeMode]),
    ("fmi2GetDerivatives", ME_GET),
    ("fmi2GetEventIndicators", ME_GET),
    ("fmi2GetContinuousStates", ME_GET),
    (
        "fmi2GetNominalsOfContinuousStates",
        &[
            Instantiated,
            InitializationMode,
            EventMode,
            ContinuousTimeMode,
            Terminated,
        ],
    ),
];

/// Functions of one interface only, refused by the other whatever its state.
const CO_SIMULATION_ONLY: &[&str] = &[
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

pub fn table(interface: Interface) -> &'static [Row] {
    match interface {
        Interface::CoSimulation => CO_SIMULATION,
        Interface::ModelExchange => MODEL_EXCHANGE,
    }
}

/// The states `function` is allowed in, if it is restricted for `interface`.
pub fn allowed(interface: Interface, function: &str) -> Option<&'static [Phase]> {
    table(interface)
        .iter()
        .find(|c| c.0 == function)
        .map(|c| c.1)
}

/// Whether `function` belongs to the other interface than `interface`.
pub fn foreign(interface: Interface, function: &str) -> bool {
    let me_only = MODEL_EXCHANGE.iter().any(|r| r.0 == function)
        && !CO_SIMULATION.iter().any(|r| r.0 == function)
        || function == "fmi2GetDirectionalDerivative";
    match interface {
        Interface::CoSimulation => me_only,
        Interface::ModelExchange => CO_SIMULATION_ONLY.contains(&function),
    }
}

/// Refuses `function` in `phase` when `interface`'s table does, with a message naming both.
pub fn check(interface: Interface, phase: Phase, function: &str) -> FmiResult<()> {
    if foreign(interface, function) {
        let (this, other) = match interface {
            Interface::CoSimulation => ("Co-Simulation", "Model Exchange"),
            Interface::ModelExchange => ("Model Exchange", "Co-Simulation"),
        };
        return Err(FmiError::error(format!(
            "{function} is a {other} function; this instance was made for {this}"
        )));
    }
    match allowed(interface, function) {
        Some(ok) if !ok.contains(&phase) => Err(FmiError::error(format!(
            "{function} is not allowed in state {}; allowed in: {}",
            phase.name(),
            ok.iter().map(|p| p.name()).collect::<Vec<_>>().join(", ")
        ))),
        _ => Ok(()),
    }
}
