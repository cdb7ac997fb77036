//! The C boundary of FMI 3.0 model exchange: the 2.0 model-exchange methods of [`Instance`]
//! under the 3.0 names and signatures.

use super::ffi::boundary;
use super::ffi_me::shared;
use super::instance::FmiError;
use super::types3::*;
use crate::model::N_STATES;

#[no_mangle]
pub extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
    boundary(instance, "fmi3EnterEventMode", |inst| {
        if !inst.interface.is_model_exchange() {
            return Err(FmiError::error(
                "not supported: co-simulation has no event mode here (hasEventMode = false, so eventModeUsed is false)",
            ));
        }
        inst.enter_event_mode()
    })
}

/// # Safety
/// The six pointers are the importer's (each checked non-null).
#[no_mangle]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    instance: fmi3Instance,
    discreteStatesNeedUpdate: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
    valuesOfContinuousStatesChanged: *mut fmi3Boolean,
    nextEventTimeDefined: *mut fmi3Boolean,
    nextEventTime: *mut fmi3Float64,
) -> fmi3Status {
    boundary(instance, "fmi3UpdateDiscreteStates", |inst| {
        let flags = [
            discreteStatesNeedUpdate,
            terminateSimulation,
            nominalsOfContinuousStatesChanged,
            valuesOfContinuousStatesChanged,
            nextEventTimeDefined,
        ];
        if flags.iter().any(|p| p.is_null()) || nextEventTime.is_null() {
            return Err(FmiError::error("an output pointer is null"));
        }
        let update = inst.new_discrete_states()?;
        // SAFETY: all checked non-null.
        unsafe {
            for p in &flags[..3] {
                **p = false;
            }
            // As in FMI 2.0: the flag that makes an importer restart its integrator.
            *valuesOfContinuousStatesChanged = update.rhs_jumped;
            *nextEventTimeDefined = update.next_event_time.is_some();
            *nextEventTime = update.next_event_time.unwrap_or(0.0);
        }
        Ok(())
    })
}

#[no_mangle]
pub extern "C" fn fmi3EnterContinuousTimeMode(instance: fmi3Instance) -> fmi3Status {
    boundary(instance, "fmi3EnterContinuousTimeMode", |inst| {
        inst.enter_continuous_time_mode()
    })
}

/// # Safety
/// The two flags are the importer's (checked non-null).
#[no_mangle]
pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
    instance: fmi3Instance,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    enterEventMode: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
) -> fmi3Status {
    boundary(instance, "fmi3CompletedIntegratorStep", |inst| {
        shared::completed_step(inst, enterEventMode, terminateSimulation)
    })
}

#[no_mangle]
pub extern "C" fn fmi3SetTime(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status {
    boundary(instance, "fmi3SetTime", |inst| inst.set_time(time))
}

/// # Safety
/// `continuousStates` points to `nContinuousStates` values.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetContinuousStates(
    instance: fmi3Instance,
    continuousStates: *const fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    boundary(instance, "fmi3SetContinuousStates", |inst| {
        shared::set_states(inst, continuousStates, nContinuousStates)
    })
}

/// # Safety
/// `derivatives` points to `nContinuousStates` writable values.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
    instance: fmi3Instance,
    derivatives: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    boundary(instance, "fmi3GetContinuousStateDerivatives", |inst| {
        shared::derivatives(inst, derivatives, nContinuousStates)
    })
}

/// # Safety
/// `eventIndicators` points to `nEventIndicators` writable values.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetEventIndicators(
    instance: fmi3Instance,
    eventIndicators: *mut fmi3Float64,
    nEventIndicators: usize,
) -> fmi3Status {
    boundary(instance, "fmi3GetEventIndicators", |_| {
        shared::event_indicators(eventIndicators, nEventIndicators)
    })
}

/// # Safety
/// `continuousStates` points to `nContinuousStates` writable values.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetContinuousStates(
    instance: fmi3Instance,
    continuousStates: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    boundary(instance, "fmi3GetContinuousStates", |inst| {
        shared::states(inst, continuousStates, nContinuousStates)
    })
}

/// # Safety
/// `nominals` points to `nContinuousStates` writable values.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
    instance: fmi3Instance,
    nominals: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    boundary(instance, "fmi3GetNominalsOfContinuousStates", |_| {
        shared::nominals(nominals, nContinuousStates)
    })
}

/// # Safety
/// `n` is the importer's (checked non-null).
unsafe fn count(
    instance: fmi3Instance,
    function: &'static str,
    n: *mut usize,
    value: usize,
) -> fmi3Status {
    boundary(instance, function, |_| {
        if n.is_null() {
            return Err(FmiError::error("the count pointer is null"));
        }
        // SAFETY: checked non-null.
        unsafe { *n = value };
        Ok(())
    })
}

/// # Safety
/// `nEventIndicators` is the importer's.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
    instance: fmi3Instance,
    nEventIndicators: *mut usize,
) -> fmi3Status {
    count(
        instance,
        "fmi3GetNumberOfEventIndicators",
        nEventIndicators,
        0,
    )
}

/// # Safety
/// `nContinuousStates` is the importer's.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
    instance: fmi3Instance,
    nContinuousStates: *mut usize,
) -> fmi3Status {
    count(
        instance,
        "fmi3GetNumberOfContinuousStates",
        nContinuousStates,
        N_STATES,
    )
}

/// # Safety
/// Arrays as the FMI 3.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    nUnknowns: usize,
    knowns: *const fmi3ValueReference,
    nKnowns: usize,
    seed: *const fmi3Float64,
    nSeed: usize,
    sensitivity: *mut fmi3Float64,
    nSensitivity: usize,
) -> fmi3Status {
    boundary(instance, "fmi3GetDirectionalDerivative", |inst| {
        if nSeed != nKnowns {
            return Err(FmiError::error(format!(
                "nSeed = {nSeed} but nKnowns = {nKnowns}"
            )));
        }
        shared::directional(
            inst,
            (unknowns, nUnknowns),
            (knowns, nKnowns),
            seed,
            (sensitivity, nSensitivity),
        )
    })
}
