//! The C boundary of FMI 2.0 Model Exchange: the same checks and panic boundary as the
//! co-simulation functions (`ffi::boundary`), each calling one [`Instance`] method.

use super::ffi::{boundary, check_array, slice};
use super::instance::FmiError;
use super::types::*;
use crate::model::N_STATES;

fn flag(b: bool) -> fmi2Boolean {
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

/// What the model-exchange functions of both FMI versions do with their arrays, once.
pub(super) mod shared {
    use super::*;
    use crate::fmi::instance::{FmiResult, Instance};

    /// # Safety
    /// `x` points to `n` values.
    pub unsafe fn set_states(inst: &mut Instance, x: *const f64, n: usize) -> FmiResult<()> {
        check_array(x, n, "x")?;
        inst.set_continuous_states(slice(x, n))
    }

    /// # Safety
    /// `out` points to `n` writable values.
    pub unsafe fn derivatives(inst: &Instance, out: *mut f64, n: usize) -> FmiResult<()> {
        out_array(out, n, N_STATES, "derivatives")?.copy_from_slice(&inst.derivatives()?);
        Ok(())
    }

    /// # Safety
    /// `out` points to `n` writable values.
    pub unsafe fn states(inst: &Instance, out: *mut f64, n: usize) -> FmiResult<()> {
        out_array(out, n, N_STATES, "x")?.copy_from_slice(&inst.continuous_states()?);
        Ok(())
    }

    /// # Safety
    /// `out` points to `n` writable values.
    pub unsafe fn nominals(out: *mut f64, n: usize) -> FmiResult<()> {
        out_array(out, n, N_STATES, "nominals")?
            .copy_from_slice(&crate::model::params::STATE_NOMINALS);
        Ok(())
    }

    /// numberOfEventIndicators = 0: only an empty request is right.
    pub fn event_indicators(out: *mut f64, n: usize) -> FmiResult<()> {
        out_array(out, n, 0, "eventIndicators").map(|_| ())
    }

    /// # Safety
    /// The two flags are null or the importer's.
    pub unsafe fn completed_step<B: From<bool>>(
        inst: &mut Instance,
        enter_event_mode: *mut B,
        terminate: *mut B,
    ) -> FmiResult<()> {
        if enter_event_mode.is_null() || terminate.is_null() {
            return Err(FmiError::error(
                "enterEventMode or terminateSimulation is a null pointer",
            ));
        }
        inst.completed_integrator_step()?;
        *enter_event_mode = B::from(false);
        *terminate = B::from(false);
        Ok(())
    }

    /// J v into `out` (`n_out` long, one per unknown).
    ///
    /// # Safety
    /// Arrays of the given lengths.
    pub unsafe fn directional(
        inst: &Instance,
        (unknowns, n_unknowns): (*const u32, usize),
        (knowns, n_knowns): (*const u32, usize),
        seed: *const f64,
        (out, n_out): (*mut f64, usize),
    ) -> FmiResult<()> {
        check_array(unknowns, n_unknowns, "unknowns")?;
        check_array(knowns, n_knowns, "knowns")?;
        check_array(seed, n_knowns, "seed")?;
        let out = out_array(out, n_out, n_unknowns, "sensitivity")?;
        let values = inst.directional_derivative(
            slice(unknowns, n_unknowns),
            slice(knowns, n_knowns),
            slice(seed, n_knowns),
        )?;
        out.copy_from_slice(&values);
        Ok(())
    }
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
        let update = inst.new_discrete_states()?;
        // SAFETY: non-null, the importer's struct.
        let info = unsafe { &mut *eventInfo };
        info.newDiscreteStatesNeeded = FMI2_FALSE;
        info.terminateSimulation = FMI2_FALSE;
        info.nominalsOfContinuousStatesChanged = FMI2_FALSE;
        // The states keep their values, but the right-hand side jumped: the flag is what makes
        // an importer restart its integrator.
        info.valuesOfContinuousStatesChanged = flag(update.rhs_jumped);
        info.nextEventTimeDefined = flag(update.next_event_time.is_some());
        info.nextEventTime = update.next_event_time.unwrap_or(0.0);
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
        shared::completed_step(inst, enterEventMode, terminateSimulation)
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
        shared::set_states(inst, x, nx)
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
        shared::derivatives(inst, derivatives, nx)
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
        shared::event_indicators(eventIndicators, ni)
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
        shared::states(inst, x, nx)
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
        shared::nominals(x_nominal, nx)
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
        shared::directional(
            inst,
            (vUnknown_ref, nUnknown),
            (vKnown_ref, nKnown),
            dvKnown,
            (dvUnknown, nUnknown),
        )
    })
}
