//! The C boundary called as C would call it, with null and bad pointers: every refusal is a
//! status, never a crash, and the instance stays usable.
mod common;

use hydrowave::fmi::ffi::*;
use hydrowave::fmi::ffi_me::*;
use hydrowave::fmi::types::*;
use hydrowave::model::params::GUID;
use std::ffi::CString;
use std::ptr::{null, null_mut};

fn instantiate() -> fmi2Component {
    common::capi::instantiate("t")
}

#[test]
fn null_component_is_refused_by_every_function() {
    let c = null_mut();
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), FMI2_ERROR);
        assert_eq!(fmi2EnterInitializationMode(c), FMI2_ERROR);
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 1), FMI2_ERROR);
        assert_eq!(fmi2GetReal(c, null(), 0, null_mut()), FMI2_ERROR);
        assert_eq!(fmi2Reset(c), FMI2_ERROR);
        fmi2FreeInstance(c);
    }
}

#[test]
fn bad_instantiation_returns_null() {
    let name = CString::new("t").unwrap();
    let wrong = CString::new("{not-the-guid}").unwrap();
    let guid = CString::new(GUID).unwrap();
    // (name, type, GUID): a null name, a wrong GUID, an unknown fmuType, a null GUID.
    let cases = [
        (null(), FMI2_CO_SIMULATION, guid.as_ptr()),
        (name.as_ptr(), FMI2_MODEL_EXCHANGE, wrong.as_ptr()),
        (name.as_ptr(), 2, guid.as_ptr()),
        (name.as_ptr(), FMI2_CO_SIMULATION, null()),
    ];
    for (n, kind, g) in cases {
        let c = unsafe { fmi2Instantiate(n, kind, g, null(), null(), 0, 0) };
        assert!(c.is_null());
    }
}

#[test]
fn null_arrays_and_huge_counts_are_refused_and_the_instance_goes_on() {
    let c = instantiate();
    assert!(!c.is_null());
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 1, 1e-6, 0.0, 0, 0.0), FMI2_OK);
        assert_eq!(fmi2EnterInitializationMode(c), FMI2_OK);
        assert_eq!(fmi2ExitInitializationMode(c), FMI2_OK);
        let vr = [201u32];
        let mut y = [0.0f64];
        assert_eq!(fmi2GetReal(c, null(), 1, y.as_mut_ptr()), FMI2_ERROR);
        assert_eq!(fmi2GetReal(c, vr.as_ptr(), 1, null_mut()), FMI2_ERROR);
        assert_eq!(
            fmi2GetReal(c, vr.as_ptr(), usize::MAX, y.as_mut_ptr()),
            FMI2_ERROR
        );
        assert_eq!(fmi2GetReal(c, null(), 0, null_mut()), FMI2_OK);
        assert_eq!(fmi2SetReal(c, vr.as_ptr(), 1, [1.0].as_ptr()), FMI2_ERROR); // an output
        let mut state: fmi2FMUstate = null_mut();
        assert_eq!(fmi2GetFMUstate(c, null_mut()), FMI2_ERROR);
        assert_eq!(fmi2SetFMUstate(c, null_mut()), FMI2_ERROR);
        assert_eq!(fmi2GetFMUstate(c, &mut state), FMI2_OK);
        let mut size = 0usize;
        assert_eq!(fmi2SerializedFMUstateSize(c, state, &mut size), FMI2_OK);
        let mut small = vec![0 as fmi2Byte; size - 1];
        assert_eq!(
            fmi2SerializeFMUstate(c, state, small.as_mut_ptr(), small.len()),
            FMI2_ERROR
        );
        let mut bytes = vec![0 as fmi2Byte; size];
        assert_eq!(
            fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size),
            FMI2_OK
        );
        let mut back: fmi2FMUstate = null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(c, bytes.as_ptr(), size - 8, &mut back),
            FMI2_ERROR
        );
        assert!(back.is_null());
        assert_eq!(
            fmi2DeSerializeFMUstate(c, bytes.as_ptr(), size, &mut back),
            FMI2_OK
        );
        assert_eq!(fmi2SetFMUstate(c, back), FMI2_OK);
        assert_eq!(fmi2FreeFMUstate(c, &mut state), FMI2_OK);
        assert!(state.is_null());
        assert_eq!(fmi2FreeFMUstate(c, &mut state), FMI2_OK); // freeing a null state is allowed
        assert_eq!(fmi2FreeFMUstate(c, &mut back), FMI2_OK);
        assert_eq!(fmi2EnterEventMode(c), FMI2_ERROR);
        assert_eq!(fmi2GetDerivatives(c, null_mut(), 0), FMI2_ERROR);
        assert_eq!(fmi2CancelStep(c), FMI2_ERROR);
        assert_eq!(fmi2DoStep(c, 0.0, f64::NAN, 1), FMI2_ERROR);
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 1), FMI2_OK);
        assert_eq!(fmi2GetReal(c, vr.as_ptr(), 1, y.as_mut_ptr()), FMI2_OK);
        assert!(y[0].is_finite());
        let mut last = 0.0;
        assert_eq!(
            fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, &mut last),
            FMI2_OK
        );
        assert_eq!(last, 1e-3);
        assert_eq!(fmi2Terminate(c), FMI2_OK);
        assert_eq!(fmi2Reset(c), FMI2_OK);
        assert_eq!(fmi2EnterInitializationMode(c), FMI2_OK);
        fmi2FreeInstance(c);
    }
}

#[test]
fn version_and_platform() {
    let v = unsafe { std::ffi::CStr::from_ptr(fmi2GetVersion()) };
    let p = unsafe { std::ffi::CStr::from_ptr(fmi2GetTypesPlatform()) };
    assert_eq!(v.to_str().unwrap(), "2.0");
    assert_eq!(p.to_str().unwrap(), "default");
}
