//! Speed of the FMU's simulator, single core: simulated seconds per wall second (real-time
//! factor) for the paper's scenarios at the default tolerance, driven exactly as an importer
//! drives the FMU (fmi2DoStep of 1 ms through the exported C functions).

use hydrowave::fmi::ffi::*;
use hydrowave::fmi::types::*;
use hydrowave::model::params::{variable_by_name, GUID};
use std::ffi::CString;
use std::ptr::{null, null_mut};
use std::time::Instant;

fn run_fmu(params: &[(&str, f64)], stop: f64, h: f64) -> (f64, f64) {
    let name = CString::new("bench").unwrap();
    let guid = CString::new(GUID).unwrap();
    let cb = fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: null_mut(),
    };
    let wall = Instant::now();
    let mut y = [0.0];
    unsafe {
        let c = fmi2Instantiate(
            name.as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            null(),
            &cb,
            0,
            0,
        );
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), FMI2_OK);
        assert_eq!(fmi2EnterInitializationMode(c), FMI2_OK);
        for (n, v) in params {
            let var = variable_by_name(n).unwrap();
            let st = if var.kind == hydrowave::model::params::VarKind::Integer {
                fmi2SetInteger(c, &var.vr, 1, &(*v as i32))
            } else {
                fmi2SetReal(c, &var.vr, 1, v)
            };
            assert_eq!(st, FMI2_OK);
        }
        assert_eq!(fmi2ExitInitializationMode(c), FMI2_OK);
        let n = (stop / h).round() as usize;
        let vr = variable_by_name("position").unwrap().vr;
        for k in 0..n {
            assert_eq!(fmi2DoStep(c, k as f64 * h, h, 1), FMI2_OK);
            assert_eq!(fmi2GetReal(c, &vr, 1, y.as_mut_ptr()), FMI2_OK);
        }
        fmi2FreeInstance(c);
    }
    (wall.elapsed().as_secs_f64(), y[0])
}

fn best_of<F: FnMut() -> (f64, f64)>(n: usize, mut f: F) -> (f64, f64) {
    (0..n)
        .map(|_| f())
        .fold((f64::INFINITY, 0.0), |a, b| if b.0 < a.0 { b } else { a })
}

fn main() {
    println!("real-time factor through the FMI C API, 1 ms communication steps, default tolerance, one core");
    println!(
        "{:<40} {:>10} {:>10} {:>14}",
        "scenario", "sim [s]", "wall [s]", "real-time x"
    );
    let step: &[(&str, f64)] = &[("reference.kind", 1.0), ("initial.position", -0.185)];
    let jonswap: &[(&str, f64)] = &[
        ("reference.kind", 3.0),
        ("wave.height", 1.5),
        ("wave.period", 8.0),
    ];
    for (name, p, stop) in [
        ("default regular sea (H 0.8 m, T 8 s, 1:5)", &[][..], 30.0),
        ("closed-loop 0.37 m step", step, 4.0),
        ("JONSWAP sea (Hs 1.5 m, Tp 8 s, 1:5)", jonswap, 120.0),
    ] {
        let (wall, _) = best_of(3, || run_fmu(p, stop, 1e-3));
        println!("{name:<40} {stop:>10.1} {wall:>10.3} {:>14.0}", stop / wall);
    }
    println!("\ncost of one fmi2DoStep against the communication step (default regular sea, 10 s)");
    println!(
        "{:>12} {:>16} {:>14}",
        "step [ms]", "us per DoStep", "real-time x"
    );
    for h in [1e-4, 1e-3, 1e-2, 1e-1] {
        let (wall, _) = best_of(3, || run_fmu(&[], 10.0, h));
        let n = (10.0 / h).round();
        println!(
            "{:>12.1} {:>16.2} {:>14.0}",
            h * 1e3,
            1e6 * wall / n,
            10.0 / wall
        );
    }
}
