//! Which state of which FMI state machine allows which call: one table per interface, read by
//! the C boundary before every call. FMI 2.0 co-simulation follows section 4.2.4 of its
//! standard, model exchange section 3.2.3; FMI 3.0 its sections 4.2 (model exchange) and 4.3
//! (co-simulation, without event mode). A function that a table does not list is allowed in
//! every state of that interface (reset, debug logging, the FMU-state functions); a function of
//! the other interface, or of the other FMI version, is refused with the reason.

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

/// FMI 3.0 co-simulation (Step Mode is `StepComplete`; no event mode: hasEventMode is false).
pub const CO_SIMULATION_3: &[Row] = &[
    ("fmi3EnterInitializationMode", &[Instantiated]),
    ("fmi3ExitInitializationMode", &[InitializationMode]),
    ("fmi3Terminate", &[StepComplete, StepFailed]),
    ("fmi3DoStep", &[StepComplete]),
    ("fmi3GetFloat64", CS_GET),
    ("fmi3GetInt32", CS_GET),
    ("fmi3SetFloat64", CS_SET),
    ("fmi3SetInt32", CS_SET),
];

/// FMI 3.0 model exchange.
pub const MODEL_EXCHANGE_3: &[Row] = &[
    ("fmi3EnterInitializationMode", &[Instantiated]),
    ("fmi3ExitInitializationMode", &[InitializationMode]),
    ("fmi3Terminate", ME_RUNNING),
    ("fmi3GetFloat64", ME_GET),
    ("fmi3GetInt32", ME_GET),
    (
        "fmi3SetFloat64",
        &[
            Instantiated,
            InitializationMode,
            EventMode,
            ContinuousTimeMode,
        ],
    ),
    (
        "fmi3SetInt32",
        &[Instantiated, InitializationMode, EventMode],
    ),
    ("fmi3GetDirectionalDerivative", ME_GET),
    ("fmi3EnterEventMode", &[ContinuousTimeMode]),
    ("fmi3UpdateDiscreteStates", &[EventMode]),
    ("fmi3EnterContinuousTimeMode", &[EventMode]),
    ("fmi3CompletedIntegratorStep", &[ContinuousTimeMode]),
    ("fmi3SetTime", ME_RUNNING),
    ("fmi3SetContinuousStates", &[ContinuousTimeMode]),
    ("fmi3GetContinuousStateDerivatives", ME_GET),
    ("fmi3GetEventIndicators", ME_GET),
    ("fmi3GetContinuousStates", ME_GET),
    (
        "fmi3GetNominalsOfContinuousStates",
        &[
            Instantiated,
            InitializationMode,
            EventMode,
            ContinuousTimeMode,
            Terminated,
        ],
    ),
];

/// Functions of co-simulation only (FMI 2.0), refused by model exchange whatever its state.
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

/// Functions of model exchange only (FMI 2.0); the directional derivative too, as
/// co-simulation declares providesDirectionalDerivative false.
const MODEL_EXCHANGE_ONLY: &[&str] = &[
    "fmi2GetDirectionalDerivative",
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
];

const CO_SIMULATION_3_ONLY: &[&str] = &["fmi3DoStep"];

const MODEL_EXCHANGE_3_ONLY: &[&str] = &[
    "fmi3GetDirectionalDerivative",
    "fmi3EnterEventMode",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
];

pub fn table(interface: Interface) -> &'static [Row] {
    match interface {
        Interface::CoSimulation => CO_SIMULATION,
        Interface::ModelExchange => MODEL_EXCHANGE,
        Interface::CoSimulation3 => CO_SIMULATION_3,
        Interface::ModelExchange3 => MODEL_EXCHANGE_3,
    }
}

/// The states `function` is allowed in, if it is restricted for `interface`.
pub fn allowed(interface: Interface, function: &str) -> Option<&'static [Phase]> {
    table(interface)
        .iter()
        .find(|c| c.0 == function)
        .map(|c| c.1)
}

/// Why `function` is refused by `interface` whatever its state, if it is.
pub fn foreign(interface: Interface, function: &str) -> Option<String> {
    let fmi3 = matches!(
        interface,
        Interface::CoSimulation3 | Interface::ModelExchange3
    );
    if function.starts_with("fmi3") != fmi3 {
        return Some(format!(
            "{function} is of the other FMI version; this instance was made for {}",
            interface.title()
        ));
    }
    let other_only = match interface {
        Interface::CoSimulation => MODEL_EXCHANGE_ONLY,
        Interface::ModelExchange => CO_SIMULATION_ONLY,
        Interface::CoSimulation3 => MODEL_EXCHANGE_3_ONLY,
        Interface::ModelExchange3 => CO_SIMULATION_3_ONLY,
    };
    other_only.contains(&function).then(|| {
        format!(
            "{function} belongs to the other interface; this instance was made for {}",
            interface.title()
        )
    })
}

/// Refuses `function` in `phase` when `interface`'s table does, with a message naming both.
pub fn check(interface: Interface, phase: Phase, function: &str) -> FmiResult<()> {
    if let Some(why) = foreign(interface, function) {
        return Err(FmiError::error(why));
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
