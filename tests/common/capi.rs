//! Driving the FMU through its exported C functions, as an importer does (tests and benches).
#![allow(dead_code)]

use hydrowave::fmi::ffi::*;
use hydrowave::fmi::types::*;
use hydrowave::model::params::{variable_by_name, VarKind, GUID};
use std::ffi::CString;
use std::ptr::{null, null_mut};

/// A co-simulation instance with no logger, freshly instantiated.
pub fn instantiate(name: &str) -> fmi2Component {
    instantiate_as(name, FMI2_CO_SIMULATION)
}

/// An instance of `fmu_type` (co-simulation or model exchange) with no logger.
pub fn instantiate_as(name: &str, fmu_type: fmi2Type) -> fmi2Component {
    let name = CString::new(name).unwrap();
    let guid = CString::new(GUID).unwrap();
    let cb = fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: null_mut(),
    };
    // SAFETY: valid strings and callbacks; the FMU copies what it keeps.
    unsafe { fmi2Instantiate(name.as_ptr(), fmu_type, guid.as_ptr(), null(), &cb, 0, 0) }
}

/// An instance set up with `tol` (or the default), with `params` set by name, initialised.
pub fn initialised(name: &str, params: &[(&str, f64)], tol: Option<f64>) -> fmi2Component {
    initialised_as(name, FMI2_CO_SIMULATION, params, tol)
}

/// `initialised` for an instance of `fmu_type`.
pub fn initialised_as(
    name: &str,
    fmu_type: fmi2Type,
    params: &[(&str, f64)],
    tol: Option<f64>,
) -> fmi2Component {
    let c = instantiate_as(name, fmu_type);
    assert!(!c.is_null());
    unsafe {
        assert_eq!(
            fmi2SetupExperiment(c, tol.is_some() as i32, tol.unwrap_or(0.0), 0.0, 0, 0.0),
            FMI2_OK
        );
        assert_eq!(fmi2EnterInitializationMode(c), FMI2_OK);
        for (n, v) in params {
            let var = variable_by_name(n).unwrap();
            let st = if var.kind == VarKind::Integer {
                fmi2SetInteger(c, &var.vr, 1, &(*v as i32))
            } else {
                fmi2SetReal(c, &var.vr, 1, v)
            };
            assert_eq!(st, FMI2_OK, "{n}");
        }
        assert_eq!(fmi2ExitInitializationMode(c), FMI2_OK);
    }
    c
}
