//! Several instances in several threads, and the serialized FMU state, through the C API.
mod common;

use hydrowave::fmi::ffi::*;
use hydrowave::fmi::ffi_me::*;
use hydrowave::fmi::types::*;
use hydrowave::model::params::variable_by_name;
use hydrowave::model::N_STATES;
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
        serialize(self.0)
    }

    fn deserialize(&self, bytes: &[u8]) -> fmi2Status {
        deserialize(self.0, bytes)
    }
}

/// The FMU state of component `c`, serialized.
fn serialize(c: fmi2Component) -> Vec<u8> {
    unsafe {
        let mut s: fmi2FMUstate = null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut s), FMI2_OK);
        let mut n = 0;
        assert_eq!(fmi2SerializedFMUstateSize(c, s, &mut n), FMI2_OK);
        let mut b = vec![0u8; n];
        assert_eq!(
            fmi2SerializeFMUstate(c, s, b.as_mut_ptr() as *mut fmi2Byte, n),
            FMI2_OK
        );
        assert_eq!(fmi2FreeFMUstate(c, &mut s), FMI2_OK);
        b
    }
}

/// Restores `bytes` into component `c`.
fn deserialize(c: fmi2Component, bytes: &[u8]) -> fmi2Status {
    unsafe {
        let mut s: fmi2FMUstate = null_mut();
        let st = fmi2DeSerializeFMUstate(c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut s);
        if st != FMI2_OK {
            return st;
        }
        let st = fmi2SetFMUstate(c, s);
        fmi2FreeFMUstate(c, &mut s);
        st
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.0) }
    }
}

/// A model-exchange instance integrated by a fixed-step midpoint rule through the C API, as a
/// simple importer would; events at every time event the FMU announces.
struct Me {
    c: fmi2Component,
    t: f64,
    next_event: f64,
}

impl Me {
    fn new(params: &[(&str, f64)]) -> Me {
        let c = common::capi::initialised_as("me", FMI2_MODEL_EXCHANGE, params, None);
        let mut me = Me {
            c,
            t: 0.0,
            next_event: 0.0,
        };
        me.event();
        me
    }

    fn event(&mut self) {
        let mut info = fmi2EventInfo {
            newDiscreteStatesNeeded: 0,
            terminateSimulation: 0,
            nominalsOfContinuousStatesChanged: 0,
            valuesOfContinuousStatesChanged: 0,
            nextEventTimeDefined: 0,
            nextEventTime: 0.0,
        };
        unsafe {
            assert_eq!(fmi2NewDiscreteStates(self.c, &mut info), FMI2_OK);
            assert_eq!(fmi2EnterContinuousTimeMode(self.c), FMI2_OK);
        }
        assert_eq!(info.nextEventTimeDefined, FMI2_TRUE);
        self.next_event = info.nextEventTime;
    }

    fn derivatives(&self, t: f64, x: &[f64; N_STATES]) -> [f64; N_STATES] {
        let mut d = [0.0; N_STATES];
        unsafe {
            assert_eq!(fmi2SetTime(self.c, t), FMI2_OK);
            assert_eq!(
                fmi2SetContinuousStates(self.c, x.as_ptr(), N_STATES),
                FMI2_OK
            );
            assert_eq!(
                fmi2GetDerivatives(self.c, d.as_mut_ptr(), N_STATES),
                FMI2_OK
            );
        }
        d
    }

    /// Runs to `t_end` at steps of at most `h`; returns the position at each event.
    fn run(&mut self, t_end: f64, h: f64) -> Vec<f64> {
        let mut x = [0.0; N_STATES];
        let mut positions = vec![];
        unsafe {
            assert_eq!(
                fmi2GetContinuousStates(self.c, x.as_mut_ptr(), N_STATES),
                FMI2_OK
            )
        };
        while self.t < t_end - 1e-12 {
            let t1 = (self.t + h).min(self.next_event).min(t_end);
            let dt = t1 - self.t;
            let k1 = self.derivatives(self.t, &x);
            let mid: [f64; N_STATES] = std::array::from_fn(|i| x[i] + 0.5 * dt * k1[i]);
            let k2 = self.derivatives(self.t + 0.5 * dt, &mid);
            x = std::array::from_fn(|i| x[i] + dt * k2[i]);
            self.t = t1;
            let (mut enter, mut stop) = (0, 0);
            unsafe {
                assert_eq!(fmi2SetTime(self.c, t1), FMI2_OK);
                assert_eq!(
                    fmi2SetContinuousStates(self.c, x.as_ptr(), N_STATES),
                    FMI2_OK
                );
                assert_eq!(
                    fmi2CompletedIntegratorStep(self.c, 1, &mut enter, &mut stop),
                    FMI2_OK
                );
            }
            if (t1 - self.next_event).abs() < 1e-12 {
                assert_eq!(fmi2EnterEventMode(self.c), FMI2_OK);
                self.event();
                positions.push(x[4]);
            }
        }
        positions
    }
}

impl Drop for Me {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) }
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
    // On a regular wave, with correction terms that have memory (a play on the command, the rate
    // inside a play of the rod): where the plays stand is part of the state.
    let p = [
        ("reference.kind", 2.0),
        ("initial.position", -0.185),
        ("valve.dead_time", 0.0042),
        ("correction.spool_1_form", 6240.0),
        ("correction.spool_1_coefficient", -0.2),
        ("correction.force_1_form", 7716.0),
        ("correction.force_1_coefficient", 800.0),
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

#[test]
fn model_exchange_instances_in_four_threads_give_the_single_threaded_results() {
    let run = |i: usize| Me::new(&params_of(i)).run(0.5, 1e-5);
    let single: Vec<_> = (0..4).map(run).collect();
    let handles: Vec<_> = (0..4).map(|i| std::thread::spawn(move || run(i))).collect();
    for (i, h) in handles.into_iter().enumerate() {
        assert!(
            h.join().unwrap() == single[i],
            "model-exchange thread {i} differs"
        );
    }
    assert_eq!(single[0].len(), 500);
}

#[test]
fn a_model_exchange_state_continues_bit_for_bit_and_stays_with_its_interface() {
    let p = [("reference.kind", 3.0), ("valve.dead_time", 0.0042)];
    let mut a = Me::new(&p);
    a.run(0.2345, 1e-5);
    let bytes = serialize(a.c);
    let (t, next) = (a.t, a.next_event);
    let cont = a.run(0.4, 1e-5);
    let mut b = Me::new(&[]);
    assert_eq!(deserialize(b.c, &bytes), FMI2_OK);
    (b.t, b.next_event) = (t, next);
    assert!(b.run(0.4, 1e-5) == cont);
    // A co-simulation state does not fit a model-exchange instance, nor the other way round.
    let cs = Fmu::new(&[]);
    cs.run(0.0, 10);
    assert_eq!(deserialize(b.c, &cs.serialize()), FMI2_ERROR);
    assert_eq!(cs.deserialize(&bytes), FMI2_ERROR);
}

/// An FMI 3.0 co-simulation instance through the C API.
struct Fmu3(hydrowave::fmi::types3::fmi3Instance);

impl Fmu3 {
    fn new(params: &[(&str, f64)]) -> Fmu3 {
        use hydrowave::fmi::ffi3::*;
        let (name, token) = (
            c"t3",
            std::ffi::CString::new(hydrowave::model::params::GUID).unwrap(),
        );
        let c = unsafe {
            fmi3InstantiateCoSimulation(
                name.as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                false,
                false,
                false,
                false,
                std::ptr::null(),
                0,
                null_mut(),
                None,
                None,
            )
        };
        assert!(!c.is_null());
        unsafe {
            assert_eq!(
                fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
                0
            );
            for (n, v) in params {
                let var = variable_by_name(n).unwrap();
                assert_eq!(fmi3SetFloat64(c, &var.vr, 1, v, 1), 0, "{n}");
            }
            assert_eq!(fmi3ExitInitializationMode(c), 0);
        }
        Fmu3(c)
    }

    fn run(&self, t0: f64, n: usize) -> Vec<f64> {
        use hydrowave::fmi::ffi3::*;
        let vr = variable_by_name("position").unwrap().vr;
        let (mut a, mut b, mut e, mut last, mut y) = (false, false, false, 0.0, 0.0);
        (0..n)
            .map(|k| unsafe {
                let t = t0 + k as f64 * 1e-3;
                assert_eq!(
                    fmi3DoStep(self.0, t, 1e-3, true, &mut a, &mut b, &mut e, &mut last),
                    0
                );
                assert_eq!(fmi3GetFloat64(self.0, &vr, 1, &mut y, 1), 0);
                y
            })
            .collect()
    }
}

impl Drop for Fmu3 {
    fn drop(&mut self) {
        unsafe { hydrowave::fmi::ffi3::fmi3FreeInstance(self.0) }
    }
}

#[test]
fn fmi3_instances_in_four_threads_match_their_fmi2_twins() {
    let handles: Vec<_> = (0..4)
        .map(|i| std::thread::spawn(move || Fmu3::new(&params_of(i)).run(0.0, 20_000)))
        .collect();
    for (i, h) in handles.into_iter().enumerate() {
        let fmi2: Vec<f64> = Fmu::new(&params_of(i))
            .run(0.0, 20_000)
            .iter()
            .map(|r| r[0])
            .collect();
        assert!(
            h.join().unwrap() == fmi2,
            "FMI 3.0 thread {i} differs from FMI 2.0"
        );
    }
}

#[test]
fn an_fmi3_state_continues_bit_for_bit_in_a_new_instance() {
    use hydrowave::fmi::ffi3::*;
    let a = Fmu3::new(&[("valve.dead_time", 0.0042)]);
    a.run(0.0, 777);
    let mut s: *mut std::ffi::c_void = null_mut();
    let mut bytes = vec![];
    unsafe {
        assert_eq!(fmi3GetFMUState(a.0, &mut s), 0);
        let mut n = 0;
        assert_eq!(fmi3SerializedFMUStateSize(a.0, s, &mut n), 0);
        bytes.resize(n, 0u8);
        assert_eq!(fmi3SerializeFMUState(a.0, s, bytes.as_mut_ptr(), n), 0);
        assert_eq!(fmi3FreeFMUState(a.0, &mut s), 0);
    }
    let cont = a.run(0.777, 1000);
    let b = Fmu3::new(&[]);
    unsafe {
        assert_eq!(
            fmi3DeserializeFMUState(b.0, bytes.as_ptr(), bytes.len(), &mut s),
            0
        );
        assert_eq!(fmi3SetFMUState(b.0, s), 0);
        assert_eq!(fmi3FreeFMUState(b.0, &mut s), 0);
    }
    assert!(b.run(0.777, 1000) == cont);
}
