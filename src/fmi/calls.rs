//! Which state of which FMI state machine allows which call, read by the C boundary before every
//! call. FMI 2.0 gives a table of functions against states: co-simulation follows section 4.2.4
//! of its standard, model exchange section 3.2.3, one row per restricted function (a function
//! the table does not list is allowed in every state: reset, debug logging, the FMU-state
//! functions). FMI 3.0 describes its state machine state by state, and so does [`STATES_3`].
//! A function of the other interface, or of the other FMI version, is refused with the reason.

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

/// Every `fmi3Get{VariableType}` and `fmi3Set{VariableType}` of the standard.
const GET_3: &[&str] = &[
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
];
const SET_3: &[&str] = &[
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
];
/// In Continuous-Time Mode only continuous inputs and states may be set, and only floating-point
/// variables can be continuous.
const SET_CONTINUOUS_3: &[&str] = &["fmi3SetFloat32", "fmi3SetFloat64"];
const DERIVATIVES_3: &[&str] = &["fmi3GetDirectionalDerivative", "fmi3GetAdjointDerivative"];
const DEPENDENCIES_3: &[&str] = &[
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
];
/// The calls of super state Initialized (every state between fmi3ExitInitializationMode and
/// fmi3Terminate).
const INITIALIZED_3: &[&str] = &["fmi3GetNominalsOfContinuousStates", "fmi3Terminate"];

/// FMI 3.0, state by state: the standard's "Allowed Function Calls" of each state this FMU can
/// be in (section 3.2, common states; 3.3.1, Continuous-Time Mode; 4.3.1, Step Mode), with the
/// calls of the super states it lies in. The calls of super state FMU State Setable (debug
/// logging, reset, free, the FMU-state functions) are allowed in every state and listed nowhere.
/// One table serves both interfaces: their states differ (Step Mode is co-simulation's,
/// Event and Continuous-Time Mode model exchange's), and each interface refuses the other's
/// functions (`foreign`). Step Mode is `StepComplete`; the FMU has no Configuration,
/// Reconfiguration, Intermediate Update or (in co-simulation) Event Mode.
pub const STATES_3: &[(Phase, &[&[&str]])] = &[
    (
        Instantiated,
        &[
            GET_3,
            SET_3,
            &[
                "fmi3EnterConfigurationMode",
                "fmi3GetNumberOfContinuousStates",
                "fmi3GetNumberOfEventIndicators",
                "fmi3EnterInitializationMode",
            ],
        ],
    ),
    (
        InitializationMode,
        &[
            GET_3,
            SET_3,
            DERIVATIVES_3,
            &[
                "fmi3GetContinuousStateDerivatives",
                "fmi3GetContinuousStates",
                "fmi3GetNominalsOfContinuousStates",
                "fmi3GetEventIndicators",
                "fmi3GetShiftDecimal",
                "fmi3GetShiftFraction",
                "fmi3GetIntervalDecimal",
                "fmi3GetIntervalFraction",
                "fmi3SetIntervalDecimal",
                "fmi3SetIntervalFraction",
                "fmi3ExitInitializationMode",
            ],
        ],
    ),
    (
        EventMode,
        &[
            INITIALIZED_3,
            GET_3,
            SET_3,
            DERIVATIVES_3,
            &[
                "fmi3SetClock",
                "fmi3GetClock",
                "fmi3GetIntervalDecimal",
                "fmi3GetIntervalFraction",
                "fmi3GetContinuousStates",
                "fmi3GetContinuousStateDerivatives",
                "fmi3GetEventIndicators",
                "fmi3GetNumberOfContinuousStates",
                "fmi3GetNumberOfEventIndicators",
                "fmi3UpdateDiscreteStates",
                "fmi3EnterConfigurationMode",
                "fmi3EnterContinuousTimeMode",
                "fmi3EnterStepMode",
            ],
        ],
    ),
    (
        ContinuousTimeMode,
        &[
            INITIALIZED_3,
            GET_3,
            SET_CONTINUOUS_3,
            DERIVATIVES_3,
            DEPENDENCIES_3,
            &[
                "fmi3SetTime",
                "fmi3SetContinuousStates",
                "fmi3GetContinuousStates",
                "fmi3GetContinuousStateDerivatives",
                "fmi3GetEventIndicators",
                "fmi3CompletedIntegratorStep",
                "fmi3EnterEventMode",
            ],
        ],
    ),
    (
        StepComplete,
        &[
            INITIALIZED_3,
            GET_3,
            SET_3,
            DERIVATIVES_3,
            DEPENDENCIES_3,
            &[
                "fmi3GetOutputDerivatives",
                "fmi3DoStep",
                "fmi3EnterEventMode",
                "fmi3EnterConfigurationMode",
            ],
        ],
    ),
    (
        Terminated,
        &[
            GET_3,
            DERIVATIVES_3,
            &[
                "fmi3GetContinuousStateDerivatives",
                "fmi3GetContinuousStates",
                "fmi3GetNominalsOfContinuousStates",
                "fmi3GetEventIndicators",
                "fmi3GetOutputDerivatives",
            ],
        ],
    ),
];

/// The calls of super state FMU State Setable: allowed whatever the state.
const ANY_STATE_3: &[&str] = &[
    "fmi3SetDebugLogging",
    "fmi3Reset",
    "fmi3FreeInstance",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
];

fn allowed_in_3(phase: Phase, function: &str) -> bool {
    STATES_3
        .iter()
        .filter(|(p, _)| *p == phase)
        .flat_map(|(_, lists)| lists.iter())
        .any(|list| list.contains(&function))
}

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

/// The states an instance of `interface` can be in.
pub fn phases(interface: Interface) -> &'static [Phase] {
    match interface {
        Interface::CoSimulation => &[
            Instantiated,
            InitializationMode,
            StepComplete,
            StepFailed,
            Terminated,
        ],
        Interface::CoSimulation3 => &[Instantiated, InitializationMode, StepComplete, Terminated],
        Interface::ModelExchange | Interface::ModelExchange3 => &[
            Instantiated,
            InitializationMode,
            EventMode,
            ContinuousTimeMode,
            Terminated,
        ],
    }
}

/// The FMI 2.0 table of `interface` (FMI 3.0 has its own, by state).
fn table_2(interface: Interface) -> &'static [Row] {
    match interface {
        Interface::CoSimulation => CO_SIMULATION,
        _ => MODEL_EXCHANGE,
    }
}

/// The states of `interface` that `function` is allowed in, if the state machine restricts it
/// (None: allowed in every state). An FMI 3.0 function that no state of this interface lists is
/// a feature the FMU does not offer: the function itself says so, whatever the state.
pub fn allowed(interface: Interface, function: &str) -> Option<Vec<Phase>> {
    if !interface.is_fmi3() {
        return table_2(interface)
            .iter()
            .find(|c| c.0 == function)
            .map(|c| c.1.to_vec());
    }
    if ANY_STATE_3.contains(&function) {
        return None;
    }
    let ok: Vec<Phase> = phases(interface)
        .iter()
        .copied()
        .filter(|&p| allowed_in_3(p, function))
        .collect();
    (!ok.is_empty()).then_some(ok)
}

/// Why `function` is refused by `interface` whatever its state, if it is.
pub fn foreign(interface: Interface, function: &str) -> Option<String> {
    if function.starts_with("fmi3") != interface.is_fmi3() {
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

/// Refuses `function` in `phase` when `interface`'s state machine does, with a message naming
/// both.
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

/// A call as [`check`] judges it: the interface, its state and the function.
type Call = (Interface, Phase, &'static str);

/// The last few calls [`check`] allowed for one instance. An importer repeats
/// a handful of calls per step (fmi2DoStep, fmi2GetReal, fmi2SetReal); looking each up in the
/// tables, by string, took about 5 % of a 1 ms co-simulation step. A function name is a
/// `'static` literal of the C boundary, so the same address and length is the same name.
#[derive(Debug, Default)]
pub struct RecentlyAllowed {
    recent: [Option<Call>; 4],
    next: usize,
}

impl RecentlyAllowed {
    /// [`check`], answered from the recent calls when it allowed this one before.
    pub fn check(
        &mut self,
        interface: Interface,
        phase: Phase,
        function: &'static str,
    ) -> FmiResult<()> {
        let seen = |e: &Option<Call>| {
            e.is_some_and(|(i, p, f)| i == interface && p == phase && std::ptr::eq(f, function))
        };
        if self.recent.iter().any(seen) {
            return Ok(());
        }
        check(interface, phase, function)?;
        let slot = self.next % self.recent.len();
        self.recent[slot] = Some((interface, phase, function));
        self.next = slot + 1;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A call allowed once is answered from the recent calls, but only in the state and
    /// interface it was allowed in: the same function where the table refuses it is still
    /// refused, with the table's message, however often it was allowed before.
    #[test]
    fn recent_answers_are_per_state() {
        let mut recent = RecentlyAllowed::default();
        let cs = Interface::CoSimulation;
        for _ in 0..3 {
            assert!(recent.check(cs, StepComplete, "fmi2DoStep").is_ok());
            assert!(recent.check(cs, StepComplete, "fmi2GetReal").is_ok());
        }
        let refused = recent.check(cs, Instantiated, "fmi2DoStep").unwrap_err();
        assert_eq!(
            refused.message,
            check(cs, Instantiated, "fmi2DoStep").unwrap_err().message
        );
        for f in [
            "fmi2SetReal",
            "fmi2GetInteger",
            "fmi2SetInteger",
            "fmi2GetString",
        ] {
            assert!(recent.check(cs, StepComplete, f).is_ok());
        }
        assert!(recent.check(cs, Instantiated, "fmi2DoStep").is_err());
        assert!(recent
            .check(Interface::ModelExchange, StepComplete, "fmi2DoStep")
            .is_err());
    }
}
