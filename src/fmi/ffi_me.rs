//! The C boundary of FMI 2.0 Model Exchange: the same checks and panic boundary as the
//! co-simulation functions (`ffi::boundary`), each calling one [`Instance`] method.

use super::ffi::{boundary, check_array, slice};
use super::instance::FmiError;
use super::types::*;
use crate::model::N_STATES;

pub(super) fn flag(b: bool) -> fmi2Boolean {
    if b {
        FMI2_TRUE
    } else {
        FMI2_FALSE
    }
}

/// Checks an output array of `n` values, which must be exactly `want` long.
pub(super) fn out_array<'a>(
    p: *mut fmi2Real,
    n: usize,
    want: usize,
    what: &str,
) -> Result<&'a mut [f64], FmiError> {
    if n != want {
        return Err(FmiError::error(format!(
            "{what}: n = {n}, but this FMU has {want}"
        )));
    }
    check_array(p as *const fmi2Real, n, what)?;
    if n == 0 {
        return Ok(&mut []);
    }
    // SAFETY: non-null (checked) and, by the standard's contract, n writable values.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

#[no_mangle]
pub extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
    boundary(c, "fmi2EnterEventMode", |inst| inst.enter_event_mode())
}

/// # Safety
/// `eventInfo` points to an fmi2EventInfo the importer owns.
#[no_mangle]
pub unsafe extern "C" fn fmi2NewDiscreteStates(
    c: fmi2Component,
    eventInfo: *mut fmi2EventInfo,
) -> fmi2Status {
    boundary(c, "fmi2NewDiscreteStates", |inst| {
        if eventInfo.is_null() {
            return Err(FmiError::error("eventInfo is a null pointer"));
        }
        let next = inst.new_discrete_states()?;
        // SAFETY: non-null, the importer's struct.
        let info = unsafe { &mut *eventInfo };
        info.newDiscreteStatesNeeded = FMI2_FALSE;
        info.terminateSimulation = FMI2_FALSE;
        info.nominalsOfContinuousStatesChanged = FMI2_FALSE;
        info.valuesOfContinuousStatesChanged = FMI2_FALSE;
        info.nextEventTimeDefined = flag(next.is_some());
        info.nextEventTime = next.unwrap_or(0.0);
        Ok(())
    })
}

#[no_mangle]
pub extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
    boundary(c, "fmi2EnterContinuousTimeMode", |inst| {
        inst.enter_continuous_time_mode()
    })
}

/// # Safety
/// The two flags point to fmi2Booleans the importer owns.
#[no_mangle]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: fmi2Component,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    enterEventMode: *mut fmi2Boolean,
    terminateSimulation: *mut fmi2Boolean,
) -> fmi2Status {
    boundary(c, "fmi2CompletedIntegratorStep", |inst| {
        if enterEventMode.is_null() || terminateSimulation.is_null() {
            return Err(FmiError::error(
                "enterEventMode or terminateSimulation is a null pointer",
            ));
        }
        inst.completed_integrator_step()?;
        // SAFETY: both non-null, the importer's.
        unsafe {
            *enterEventMode = FMI2_FALSE;
            *terminateSimulation = FMI2_FALSE;
        }
        Ok(())
    })
}

#[no_mangle]
pub extern "C" fn fmi2SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    boundary(c, "fmi2SetTime", |inst| inst.set_time(time))
}

/// # Safety
/// `x` points to `nx` values.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetContinuousStates(
    c: fmi2Component,
    x: *const fmi2Real,
    nx: usize,
) -> fmi2Status {
    boundary(c, "fmi2SetContinuousStates", |inst| {
        check_array(x, nx, "x")?;
        inst.set_continuous_states(slice(x, nx))
    })
}

/// # Safety
/// `derivatives` points to `nx` writable values.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDerivatives(
    c: fmi2Component,
    derivatives: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    boundary(c, "fmi2GetDerivatives", |inst| {
        let out = out_array(derivatives, nx, N_STATES, "derivatives")?;
        out.copy_from_slice(&inst.derivatives()?);
        Ok(())
    })
}

/// # Safety
/// `eventIndicators` points to `ni` writable values.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetEventIndicators(
    c: fmi2Component,
    eventIndicators: *mut fmi2Real,
    ni: usize,
) -> fmi2Status {
    boundary(c, "fmi2GetEventIndicators", |_| {
        // numberOfEventIndicators = 0: only an empty request is right.
        out_array(eventIndicators, ni, 0, "eventIndicators").map(|_| ())
    })
}

/// # Safety
/// `x` points to `nx` writable values.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetContinuousStates(
    c: fmi2Component,
    x: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    boundary(c, "fmi2GetContinuousStates", |inst| {
        let out = out_array(x, nx, N_STATES, "x")?;
        out.copy_from_slice(&inst.continuous_states()?);
        Ok(())
    })
}

/// # Safety
/// `x_nominal` points to `nx` writable values.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
    c: fmi2Component,
    x_nominal: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    boundary(c, "fmi2GetNominalsOfContinuousStates", |_| {
        let out = out_array(x_nominal, nx, N_STATES, "x_nominal")?;
        out.copy_from_slice(&crate::model::params::STATE_NOMINALS);
        Ok(())
    })
}

/// # Safety
/// Arrays as the FMI 2.0 standard defines them.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    vUnknown_ref: *const fmi2ValueReference,
    nUnknown: usize,
    vKnown_ref: *const fmi2ValueReference,
    nKnown: usize,
    dvKnown: *const fmi2Real,
    dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    boundary(c, "fmi2GetDirectionalDerivative", |inst| {
        check_array(vUnknown_ref, nUnknown, "vUnknown_ref")?;
        check_array(vKnown_ref, nKnown, "vKnown_ref")?;
        check_array(dvKnown, nKnown, "dvKnown")?;
        let out = out_array(dvUnknown, nUnknown, nUnknown, "dvUnknown")?;
        let values = inst.directional_derivative(
            slice(vUnknown_ref, nUnknown),
            slice(vKnown_ref, nKnown),
            slice(dvKnown, nKnown),
        )?;
        out.copy_from_slice(&values);
        Ok(())
    })
}
