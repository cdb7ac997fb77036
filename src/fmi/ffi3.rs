//! The C boundary of FMI 3.0 (co-simulation and model exchange): the same component, panic
//! boundary, state table lookup and instance methods as FMI 2.0 (`ffi::boundary`), under the
//! 3.0 names and signatures. Float64 and Int32 carry the variables; the other types have none.

use super::ffi::{
    boundary, check_array, emit, free_component, get_numbers, new_component, no_variables_of_type,
    set_numbers, slice, states, str_arg, unsupported, Logger,
};
use super::instance::{Category, FmiError, Instance, Interface};
use super::types3::*;
use crate::model::params::{VarKind, GUID};
use std::ffi::c_char;
use std::panic::catch_unwind;

#[no_mangle]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// What both instantiate functions share: the token, the resources and the instance.
///
/// # Safety
/// Strings are null or NUL-terminated.
unsafe fn instantiate(
    function: &str,
    interface: Interface,
    (name, token, resources): (fmi3String, fmi3String, fmi3String),
    logging_on: bool,
    logger: Logger,
    refusal: Option<String>,
) -> fmi3Instance {
    let made = catch_unwind(|| {
        let name = str_arg(name);
        let refuse = |msg: String| {
            let who = name.as_deref().unwrap_or("HydroWave");
            emit(logger, who, Category::Error, &format!("{function}: {msg}"));
            std::ptr::null_mut()
        };
        let Some(name) = name.clone() else {
            return refuse("instanceName is null".into());
        };
        if let Some(why) = refusal {
            return refuse(why);
        }
        match str_arg(token) {
            Some(t) if t == GUID => {}
            Some(t) => {
                return refuse(format!(
                    "instantiationToken {t} does not match this FMU's {GUID}"
                ))
            }
            None => return refuse("instantiationToken is null".into()),
        }
        let dir = str_arg(resources).map(std::path::PathBuf::from);
        let start = match super::resources::start_values_in(dir.clone()) {
            Ok(p) => p,
            Err(e) => return refuse(format!("the FMU's start values are unusable: {e}")),
        };
        let place = dir.map(|d| d.display().to_string()).unwrap_or_default();
        let instance = Instance::new(&name, interface, &place, logging_on, start);
        new_component(instance, logger)
    });
    made.unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// Pointers as the FMI 3.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    instantiate(
        "fmi3InstantiateModelExchange",
        Interface::ModelExchange3,
        (instanceName, instantiationToken, resourcePath),
        loggingOn,
        Logger::Fmi3(logMessage, instanceEnvironment),
        None,
    )
}

/// # Safety
/// Pointers as the FMI 3.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    _earlyReturnAllowed: fmi3Boolean,
    _requiredIntermediateVariables: *const fmi3ValueReference,
    nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let refusal = if eventModeUsed {
        Some("eventModeUsed is true, but this FMU has no event mode in co-simulation (hasEventMode = false)".to_string())
    } else if nRequiredIntermediateVariables > 0 {
        Some(
            "intermediate variables were asked for, but providesIntermediateUpdate is false"
                .to_string(),
        )
    } else {
        None
    };
    instantiate(
        "fmi3InstantiateCoSimulation",
        Interface::CoSimulation3,
        (instanceName, instantiationToken, resourcePath),
        loggingOn,
        Logger::Fmi3(logMessage, instanceEnvironment),
        refusal,
    )
}

/// # Safety
/// Pointers as the FMI 3.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _clockUpdate: fmi3ClockUpdateCallback,
    _lockPreemption: fmi3LockPreemptionCallback,
    _unlockPreemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    let name = str_arg(instanceName).unwrap_or_else(|| "HydroWave".into());
    emit(
        Logger::Fmi3(logMessage, instanceEnvironment),
        &name,
        Category::Error,
        "fmi3InstantiateScheduledExecution: not supported: the model description offers co-simulation and model exchange only",
    );
    std::ptr::null_mut()
}

/// # Safety
/// `instance` is null or a live instance of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    free_component(instance)
}

/// # Safety
/// Pointers as the FMI 3.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    boundary(instance, "fmi3SetDebugLogging", |inst| {
        check_array(categories, nCategories, "categories")?;
        let names = slice(categories, nCategories)
            .iter()
            .map(|&p| str_arg(p).ok_or_else(|| FmiError::error("a category name is null")))
            .collect::<Result<Vec<_>, _>>()?;
        inst.set_debug_logging(loggingOn, &names)
    })
}

#[no_mangle]
pub extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    toleranceDefined: fmi3Boolean,
    tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status {
    boundary(instance, "fmi3EnterInitializationMode", |inst| {
        inst.setup_experiment(
            toleranceDefined.then_some(tolerance),
            startTime,
            stopTimeDefined.then_some(stopTime),
        )?;
        inst.enter_initialization_mode()
    })
}

#[no_mangle]
pub extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    boundary(instance, "fmi3ExitInitializationMode", |inst| {
        inst.exit_initialization_mode()
    })
}

#[no_mangle]
pub extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    boundary(instance, "fmi3Terminate", |inst| inst.terminate())
}

#[no_mangle]
pub extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    boundary(instance, "fmi3Reset", |inst| {
        inst.reset();
        Ok(())
    })
}

/// Checks that an FMI 3.0 value array holds one value per reference (every variable here is
/// a scalar).
fn scalars(nvr: usize, n_values: usize) -> Result<(), FmiError> {
    if n_values != nvr {
        return Err(FmiError::error(format!(
            "nValues = {n_values}, but the {nvr} variables asked for are scalars"
        )));
    }
    Ok(())
}

/// # Safety
/// Arrays as the FMI 3.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    if let Err(e) = scalars(nValueReferences, nValues) {
        return boundary(instance, "fmi3GetFloat64", |_| Err(e));
    }
    let f = |v: f64| v;
    get_numbers(
        instance,
        "fmi3GetFloat64",
        valueReferences,
        nValueReferences,
        values,
        VarKind::Real,
        f,
    )
}

/// # Safety
/// Arrays as the FMI 3.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Int32,
    nValues: usize,
) -> fmi3Status {
    if let Err(e) = scalars(nValueReferences, nValues) {
        return boundary(instance, "fmi3GetInt32", |_| Err(e));
    }
    get_numbers(
        instance,
        "fmi3GetInt32",
        valueReferences,
        nValueReferences,
        values,
        VarKind::Integer,
        |v| v as i32,
    )
}

/// # Safety
/// Arrays as the FMI 3.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    if let Err(e) = scalars(nValueReferences, nValues) {
        return boundary(instance, "fmi3SetFloat64", |_| Err(e));
    }
    set_numbers(
        instance,
        "fmi3SetFloat64",
        valueReferences,
        nValueReferences,
        values,
        VarKind::Real,
        |v| v,
    )
}

/// # Safety
/// Arrays as the FMI 3.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Int32,
    nValues: usize,
) -> fmi3Status {
    if let Err(e) = scalars(nValueReferences, nValues) {
        return boundary(instance, "fmi3SetInt32", |_| Err(e));
    }
    set_numbers(
        instance,
        "fmi3SetInt32",
        valueReferences,
        nValueReferences,
        values,
        VarKind::Integer,
        |v| v as f64,
    )
}

/// Getters and setters of the types this FMU has no variables of: an empty request is fine,
/// any reference is unknown.
macro_rules! no_variables {
    ($($name:ident($values:ty)),* $(,)?) => {$(
        /// # Safety
        /// Arrays as the FMI 3.0 standard defines them.
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            _values: $values,
            _nValues: usize,
        ) -> fmi3Status {
            boundary(instance, stringify!($name), |inst| {
                no_variables_of_type(inst, stringify!($name), valueReferences, nValueReferences)
            })
        }
    )*};
}

no_variables!(
    fmi3GetFloat32(*mut fmi3Float32),
    fmi3GetInt8(*mut fmi3Int8),
    fmi3GetUInt8(*mut fmi3UInt8),
    fmi3GetInt16(*mut fmi3Int16),
    fmi3GetUInt16(*mut fmi3UInt16),
    fmi3GetUInt32(*mut fmi3UInt32),
    fmi3GetInt64(*mut fmi3Int64),
    fmi3GetUInt64(*mut fmi3UInt64),
    fmi3GetBoolean(*mut fmi3Boolean),
    fmi3GetString(*mut fmi3String),
    fmi3SetFloat32(*const fmi3Float32),
    fmi3SetInt8(*const fmi3Int8),
    fmi3SetUInt8(*const fmi3UInt8),
    fmi3SetInt16(*const fmi3Int16),
    fmi3SetUInt16(*const fmi3UInt16),
    fmi3SetUInt32(*const fmi3UInt32),
    fmi3SetInt64(*const fmi3Int64),
    fmi3SetUInt64(*const fmi3UInt64),
    fmi3SetBoolean(*const fmi3Boolean),
    fmi3SetString(*const fmi3String),
);

/// # Safety
/// Arrays as the FMI 3.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _valueSizes: *mut usize,
    _values: *mut fmi3Binary,
    _nValues: usize,
) -> fmi3Status {
    boundary(instance, "fmi3GetBinary", |inst| {
        no_variables_of_type(inst, "fmi3GetBinary", valueReferences, nValueReferences)
    })
}

/// # Safety
/// Arrays as the FMI 3.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _valueSizes: *const usize,
    _values: *const fmi3Binary,
    _nValues: usize,
) -> fmi3Status {
    boundary(instance, "fmi3SetBinary", |inst| {
        no_variables_of_type(inst, "fmi3SetBinary", valueReferences, nValueReferences)
    })
}

/// # Safety
/// Pointers as the FMI 3.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    boundary(instance, "fmi3GetFMUState", |inst| {
        states::get(inst, FMUState)
    })
}

/// # Safety
/// Pointers as the FMI 3.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
) -> fmi3Status {
    boundary(instance, "fmi3SetFMUState", |inst| {
        states::set(inst, FMUState)
    })
}

/// # Safety
/// Pointers as the FMI 3.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    boundary(instance, "fmi3FreeFMUState", |_| states::free(FMUState))
}

/// # Safety
/// Pointers as the FMI 3.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    boundary(instance, "fmi3SerializedFMUStateSize", |_| {
        states::size(FMUState, size)
    })
}

/// # Safety
/// Pointers as the FMI 3.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    boundary(instance, "fmi3SerializeFMUState", |_| {
        states::serialize(FMUState, serializedState, size)
    })
}

/// # Safety
/// Pointers as the FMI 3.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    boundary(instance, "fmi3DeserializeFMUState", |_| {
        states::deserialize(serializedState, size, FMUState)
    })
}

/// # Safety
/// Pointers as the FMI 3.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    boundary(instance, "fmi3DoStep", |inst| {
        if eventHandlingNeeded.is_null()
            || terminateSimulation.is_null()
            || earlyReturn.is_null()
            || lastSuccessfulTime.is_null()
        {
            return Err(FmiError::error(
                "eventHandlingNeeded, terminateSimulation, earlyReturn or lastSuccessfulTime is a null pointer",
            ));
        }
        let result = inst.do_step(currentCommunicationPoint, communicationStepSize);
        // SAFETY: all four checked non-null; the importer's.
        unsafe {
            *eventHandlingNeeded = false;
            *terminateSimulation = false;
            *earlyReturn = false;
            *lastSuccessfulTime = inst.last_successful_time;
        }
        result
    })
}

/// The functions of FMI 3.0 features the model description does not offer: each logs why
/// and returns fmi3Error.
macro_rules! not_offered {
    ($($name:ident($($arg:ident: $ty:ty),*) => $why:expr;)*) => {$(
        #[no_mangle]
        pub extern "C" fn $name(instance: fmi3Instance, $($arg: $ty),*) -> fmi3Status {
            $(let _ = $arg;)*
            unsupported(instance, stringify!($name), $why)
        }
    )*};
}

const NO_CLOCKS: &str = "this FMU has no clocks";

not_offered! {
    fmi3GetClock(vr: *const fmi3ValueReference, nvr: usize, values: *mut fmi3Clock) => NO_CLOCKS;
    fmi3SetClock(vr: *const fmi3ValueReference, nvr: usize, values: *const fmi3Clock) => NO_CLOCKS;
    fmi3GetIntervalDecimal(vr: *const fmi3ValueReference, nvr: usize, intervals: *mut fmi3Float64, qualifiers: *mut fmi3IntervalQualifier) => NO_CLOCKS;
    fmi3GetIntervalFraction(vr: *const fmi3ValueReference, nvr: usize, counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64, qualifiers: *mut fmi3IntervalQualifier) => NO_CLOCKS;
    fmi3GetShiftDecimal(vr: *const fmi3ValueReference, nvr: usize, shifts: *mut fmi3Float64) => NO_CLOCKS;
    fmi3GetShiftFraction(vr: *const fmi3ValueReference, nvr: usize, counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64) => NO_CLOCKS;
    fmi3SetIntervalDecimal(vr: *const fmi3ValueReference, nvr: usize, intervals: *const fmi3Float64) => NO_CLOCKS;
    fmi3SetIntervalFraction(vr: *const fmi3ValueReference, nvr: usize, counters: *const fmi3UInt64, resolutions: *const fmi3UInt64) => NO_CLOCKS;
    fmi3SetShiftDecimal(vr: *const fmi3ValueReference, nvr: usize, shifts: *const fmi3Float64) => NO_CLOCKS;
    fmi3SetShiftFraction(vr: *const fmi3ValueReference, nvr: usize, counters: *const fmi3UInt64, resolutions: *const fmi3UInt64) => NO_CLOCKS;
    fmi3ActivateModelPartition(clock: fmi3ValueReference, activation_time: fmi3Float64) => "scheduled execution is not offered";
    fmi3EnterConfigurationMode() => "this FMU has no structural parameters";
    fmi3ExitConfigurationMode() => "this FMU has no structural parameters";
    fmi3EvaluateDiscreteStates() => "providesEvaluateDiscreteStates is false";
    fmi3EnterStepMode() => "co-simulation has no event mode here (hasEventMode = false): it is in step mode after initialisation";
    fmi3GetOutputDerivatives(vr: *const fmi3ValueReference, nvr: usize, orders: *const fmi3Int32, values: *mut fmi3Float64, n_values: usize) => "maxOutputDerivativeOrder is 0";
    fmi3GetAdjointDerivative(unknowns: *const fmi3ValueReference, n_unknowns: usize, knowns: *const fmi3ValueReference, n_knowns: usize, seed: *const fmi3Float64, n_seed: usize, sensitivity: *mut fmi3Float64, n_sensitivity: usize) => "providesAdjointDerivatives is false";
    fmi3GetNumberOfVariableDependencies(vr: fmi3ValueReference, n: *mut usize) => "the dependencies are in modelDescription.xml (providesPerElementDependencies is false)";
    fmi3GetVariableDependencies(dependent: fmi3ValueReference, element_of_dependent: *mut usize, independents: *mut fmi3ValueReference, element_of_independents: *mut usize, kinds: *mut fmi3DependencyKind, n: usize) => "the dependencies are in modelDescription.xml (providesPerElementDependencies is false)";
}
