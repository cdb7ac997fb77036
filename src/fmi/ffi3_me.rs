//! The C boundary of FMI 3.0 model exchange: the 2.0 model-exchange methods of [`Instance`]
//! under the 3.0 names and signatures.

use super::ffi::{boundary, check_array, slice};
use super::ffi_me::out_array;
use super::instance::FmiError;
use super::types3::*;
use crate::model::N_STATES;

#[no_mangle]
pub extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
    boundary(instance, "fmi3EnterEventMode", |inst| {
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
        let next = inst.new_discrete_states()?;
        // SAFETY: all checked non-null.
        unsafe {
            for p in &flags[..4] {
                **p = false;
            }
            *nextEventTimeDefined = next.is_some();
            *nextEventTime = next.unwrap_or(0.0);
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
        if enterEventMode.is_null() || terminateSimulation.is_null() {
            return Err(FmiError::error(
                "enterEventMode or terminateSimulation is a null pointer",
            ));
        }
        inst.completed_integrator_step()?;
        // SAFETY: both checked non-null.
        unsafe {
            *enterEventMode = false;
            *terminateSimulation = false;
        }
        Ok(())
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
        check_array(continuousStates, nContinuousStates, "continuousStates")?;
        inst.set_continuous_states(slice(continuousStates, nContinuousStates))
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
        let out = out_array(derivatives, nContinuousStates, N_STATES, "derivatives")?;
        out.copy_from_slice(&inst.derivatives()?);
        Ok(())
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
        out_array(eventIndicators, nEventIndicators, 0, "eventIndicators").map(|_| ())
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
        let out = out_array(
            continuousStates,
            nContinuousStates,
            N_STATES,
            "continuousStates",
        )?;
        out.copy_from_slice(&inst.continuous_states()?);
        Ok(())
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
        let out = out_array(nominals, nContinuousStates, N_STATES, "nominals")?;
        out.copy_from_slice(&crate::model::params::STATE_NOMINALS);
        Ok(())
    })
}

/// # Safety
/// `n` is the importer's (checked non-null).
unsafe fn count(instance: fmi3Instance, function: &str, n: *mut usize, value: usize) -> fmi3Status {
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
        check_array(unknowns, nUnknowns, "unknowns")?;
        check_array(knowns, nKnowns, "knowns")?;
        check_array(seed, nSeed, "seed")?;
        let out = out_array(sensitivity, nSensitivity, nUnknowns, "sensitivity")?;
        let values = inst.directional_derivative(
            slice(unknowns, nUnknowns),
            slice(knowns, nKnowns),
            slice(seed, nSeed),
        )?;
        out.copy_from_slice(&values);
        Ok(())
    })
}
