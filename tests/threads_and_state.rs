//! Several instances in several threads, and the serialized FMU state, through the C API.
mod common;

use hydrowave::fmi::ffi::*;
use hydrowave::fmi::types::*;
use hydrowave::model::params::variable_by_name;
use std::ptr::null_mut;

struct Fmu(fmi2Component);

impl Fmu {
    fn new(params: &[(&str, f64)]) -> Fmu {
        Fmu(common::capi::initialised("t", params, None))
    }

    fn run(&self, t0: f64, n: usize) -> Vec<[f64; 3]> {
        let vrs: Vec<u32> = ["position", "pressure_a", "command"]
            .iter()
            .map(|n| variable_by_name(n).unwrap().vr)
            .collect();
        let mut out = Vec::with_capacity(n);
        let mut v = [0.0; 3];
        for k in 0..n {
            unsafe {
                assert_eq!(fmi2DoStep(self.0, t0 + k as f64 * 1e-3, 1e-3, 1), FMI2_OK);
                assert_eq!(
                    fmi2GetReal(self.0, vrs.as_ptr(), 3, v.as_mut_ptr()),
                    FMI2_OK
                );
            }
            out.push(v);
        }
        out
    }

    fn serialize(&self) -> Vec<u8> {
        unsafe {
            let mut s: fmi2FMUstate = null_mut();
            assert_eq!(fmi2GetFMUstate(self.0, &mut s), FMI2_OK);
            let mut n = 0;
            assert_eq!(fmi2SerializedFMUstateSize(self.0, s, &mut n), FMI2_OK);
            let mut b = vec![0u8; n];
            assert_eq!(
                fmi2SerializeFMUstate(self.0, s, b.as_mut_ptr() as *mut fmi2Byte, n),
                FMI2_OK
            );
            assert_eq!(fmi2FreeFMUstate(self.0, &mut s), FMI2_OK);
            b
        }
    }

    fn deserialize(&self, bytes: &[u8]) -> fmi2Status {
        unsafe {
            let mut s: fmi2FMUstate = null_mut();
            let st = fmi2DeSerializeFMUstate(
                self.0,
                bytes.as_ptr() as *const fmi2Byte,
                bytes.len(),
                &mut s,
            );
            if st != FMI2_OK {
                return st;
            }
            let st = fmi2SetFMUstate(self.0, s);
            fmi2FreeFMUstate(self.0, &mut s);
            st
        }
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.0) }
    }
}

fn params_of(i: usize) -> Vec<(&'static str, f64)> {
    vec![
        ("pto.damping", 2000.0 + 1000.0 * i as f64),
        ("wave.height", 0.5 + 0.05 * i as f64),
    ]
}

#[test]
fn eight_threads_give_the_single_threaded_results() {
    const STEPS: usize = 100_000;
    let single: Vec<_> = (0..8)
        .map(|i| Fmu::new(&params_of(i)).run(0.0, STEPS))
        .collect();
    let handles: Vec<_> = (0..8)
        .map(|i| std::thread::spawn(move || Fmu::new(&params_of(i)).run(0.0, STEPS)))
        .collect();
    for (i, h) in handles.into_iter().enumerate() {
        let threaded = h.join().unwrap();
        assert!(
            threaded == single[i],
            "thread {i} differs from its single-threaded run"
        );
    }
    assert!(single[0] != single[1]);
}

#[test]
fn serialized_state_continues_bit_for_bit_in_a_new_instance() {
    let p = [
        ("reference.kind", 1.0),
        ("initial.position", -0.185),
        ("valve.dead_time", 0.0042),
    ];
    let a = Fmu::new(&p);
    a.run(0.0, 1234);
    let bytes = a.serialize();
    let cont_a = a.run(1.234, 2000);
    let b = Fmu::new(&[]);
    assert_eq!(b.deserialize(&bytes), FMI2_OK);
    assert!(b.run(1.234, 2000) == cont_a);
}

#[test]
fn every_corrupt_or_truncated_buffer_is_refused_and_changes_nothing() {
    let a = Fmu::new(&[]);
    a.run(0.0, 500);
    let good = a.serialize();
    let victim = Fmu::new(&[("pto.damping", 5000.0)]);
    victim.run(0.0, 100);
    let before = victim.serialize();
    for i in 0..good.len() {
        let mut bad = good.clone();
        bad[i] ^= 0x5A;
        assert_eq!(
            victim.deserialize(&bad),
            FMI2_ERROR,
            "flipped byte {i} accepted"
        );
    }
    for n in [0, 1, 8, 20, good.len() / 2, good.len() - 1] {
        assert_eq!(
            victim.deserialize(&good[..n]),
            FMI2_ERROR,
            "truncated to {n} bytes accepted"
        );
    }
    assert!(
        victim.serialize() == before,
        "a refused state changed the instance"
    );
}
