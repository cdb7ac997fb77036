//! Speed of the FMU's simulator, single core: simulated seconds per wall second (real-time
//! factor) for the paper's scenarios at the default tolerance, driven exactly as an importer
//! drives the FMU (fmi2DoStep of 1 ms through the exported C functions).

#[path = "../tests/common/capi.rs"]
mod capi;

use hydrowave::fmi::ffi::*;
use hydrowave::fmi::types::*;
use hydrowave::model::params::variable_by_name;
use std::time::Instant;

/// Runs the FMU through the C API; returns (wall seconds, positions after every step).
fn run_fmu_tol(params: &[(&str, f64)], stop: f64, h: f64, tol: Option<f64>) -> (f64, Vec<f64>) {
    let wall = Instant::now();
    let mut y = [0.0];
    let mut trace = Vec::new();
    let c = capi::initialised("bench", params, tol);
    unsafe {
        let n = (stop / h).round() as usize;
        let vr = variable_by_name("position").unwrap().vr;
        for k in 0..n {
            assert_eq!(fmi2DoStep(c, k as f64 * h, h, 1), FMI2_OK);
            assert_eq!(fmi2GetReal(c, &vr, 1, y.as_mut_ptr()), FMI2_OK);
            trace.push(y[0]);
        }
        fmi2FreeInstance(c);
    }
    (wall.elapsed().as_secs_f64(), trace)
}

fn run_fmu(params: &[(&str, f64)], stop: f64, h: f64) -> (f64, f64) {
    let (w, t) = run_fmu_tol(params, stop, h, None);
    (w, t.last().copied().unwrap_or(0.0))
}

fn best_of<F: FnMut() -> (f64, f64)>(n: usize, mut f: F) -> (f64, f64) {
    (0..n)
        .map(|_| f())
        .fold((f64::INFINITY, 0.0), |a, b| if b.0 < a.0 { b } else { a })
}

/// The solver's work per controller sample of a native run (the FMU's own simulator, 1 ms steps).
fn work_per_sample(params: &[(&str, f64)], stop: f64) -> [f64; 5] {
    use hydrowave::model::{params::N_INPUTS, Parameters};
    use hydrowave::simulator::{Simulator, DEFAULT_TOLERANCE};
    let mut p = Parameters::default();
    for (name, v) in params {
        p.set_by_name(name, *v).expect("a bench parameter");
    }
    let mut sim = Simulator::new(p, [0.0; N_INPUTS], 0.0, DEFAULT_TOLERANCE).expect("a bench rig");
    let n = (stop / 1e-3).round() as u64;
    for k in 1..=n {
        sim.step_to(k as f64 * 1e-3).expect("a bench run");
    }
    let st = sim.s.stats;
    let per = |v: u64| v as f64 / n as f64;
    [
        per(st.steps),
        per(st.rejected),
        per(st.rhs_evaluations),
        per(st.jacobians),
        per(st.factorisations),
    ]
}

/// (name, parameters by name, stop time s).
type BenchScenario<'a> = (&'a str, &'a [(&'a str, f64)], f64);

fn print_work_per_sample(scenarios: &[BenchScenario]) {
    println!("solver work per 1 ms controller sample (default tolerance, native run)");
    println!(
        "{:<44} {:>7} {:>9} {:>8} {:>10} {:>6}",
        "scenario", "steps", "rejected", "rhs", "Jacobians", "LU"
    );
    for (name, p, stop) in scenarios {
        let w = work_per_sample(p, *stop);
        println!(
            "{name:<44} {:>7.3} {:>9.4} {:>8.3} {:>10.3} {:>6.3}",
            w[0], w[1], w[2], w[3], w[4]
        );
    }
}

/// A fit's finite-difference Jacobian: its k columns replayed alone (k replays) against taken
/// along the base's steps (the base once more, then k followers), on a synthesized 30 s
/// closed-loop log at 1 kHz; `fit.rs` takes columns along from `ALONG_FROM_COLUMNS` on.
fn print_jacobian_columns() {
    use hydrowave::diagnose::evidence::replay::{replay, replay_along, Jacobians};
    use hydrowave::emulator::{synthesize, Excitation, Spec};
    let dir = std::env::temp_dir().join(format!("hydrowave-bench-along-{}", std::process::id()));
    let spec = Spec {
        name: "bench_along".into(),
        effects: vec![hydrowave::effects::Effect::CoulombFriction],
        magnitude: 1,
        excitation: Excitation::ClosedSteps,
        noise: 1,
        duration_s: 30.0,
        sample_rate_hz: 1000.0,
        seed: 36,
        ..Spec::plain()
    };
    let csv = synthesize(&spec, &dir).expect("a bench recording");
    let rec = hydrowave::recording::Recording::read(&csv).expect("its csv");
    let names = [
        "load.mass",
        "load.viscous_friction",
        "valve.omega_n",
        "valve.zeta",
        "cylinder.bore",
        "fluid.bulk_modulus",
        "supply.pressure",
        "pto.damping",
        "pto.stiffness",
    ];
    let others: Vec<_> = names
        .iter()
        .map(|n| {
            let mut p = rec.params.clone();
            let v = p.get_by_name(n).expect("a bench parameter");
            p.set_by_name(n, v * 1.005).expect("in range");
            p
        })
        .collect();
    let n = rec.len();
    let timed = |f: &dyn Fn()| {
        (0..5)
            .map(|_| {
                let t = Instant::now();
                f();
                t.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min)
    };
    println!("\na fit's Jacobian on a 30 s closed-loop log at 1 kHz: k columns replayed alone or taken along");
    println!(
        "{:>3} {:>12} {:>12} {:>10} {:>9}",
        "k", "alone [ms]", "along [ms]", "followed", "ratio"
    );
    for k in [3, 5, 9] {
        let refs: Vec<_> = others[..k].iter().collect();
        let alone = timed(&|| {
            for p in &refs {
                replay(&rec, p, n).expect("a bench replay");
            }
        });
        let along = timed(&|| {
            replay_along(&rec, &rec.params, &refs, n, Jacobians::EveryStep)
                .expect("a bench replay");
        });
        let (_, followed) = replay_along(&rec, &rec.params, &refs, n, Jacobians::EveryStep)
            .expect("a bench replay");
        let followed = followed.iter().flatten().count();
        println!(
            "{k:>3} {:>12.1} {:>12.1} {:>7}/{k:<2} {:>9.2}",
            alone * 1e3,
            along * 1e3,
            followed,
            along / alone
        );
    }
}

fn main() {
    print_jacobian_columns();
    let step: &[(&str, f64)] = &[("reference.kind", 1.0), ("initial.position", -0.185)];
    let default_sea: &[(&str, f64)] = &[("reference.kind", 3.0)];
    let jonswap: &[(&str, f64)] = &[
        ("reference.kind", 3.0),
        ("wave.height", 1.5),
        ("wave.period", 8.0),
    ];
    let scenarios: [BenchScenario; 4] = [
        ("default regular sea (H 0.8 m, T 8 s, 1:5)", &[][..], 30.0),
        ("closed-loop 0.37 m step", step, 4.0),
        (
            "default irregular sea (Hs 0.8 m, Tp 8 s, 1:5)",
            default_sea,
            600.0,
        ),
        ("JONSWAP sea (Hs 1.5 m, Tp 8 s, 1:5)", jonswap, 600.0),
    ];
    print_work_per_sample(&scenarios);
    println!();
    println!("real-time factor through the FMI C API, 1 ms communication steps, one core;");
    println!("position error: largest difference from the same FMU at tolerance 1e-10");
    println!(
        "{:<44} {:>8} {:>8} {:>9} {:>12} {:>13}",
        "scenario", "rtol", "sim [s]", "wall [s]", "real-time x", "pos. err [m]"
    );
    for (name, p, stop) in scenarios {
        let (_, tight) = run_fmu_tol(p, stop, 1e-3, Some(1e-10));
        for tol in [hydrowave::simulator::DEFAULT_TOLERANCE, 1e-6] {
            let mut trace = vec![];
            let wall = (0..3)
                .map(|_| {
                    let (w, t) = run_fmu_tol(p, stop, 1e-3, Some(tol));
                    trace = t;
                    w
                })
                .fold(f64::INFINITY, f64::min);
            let err = trace
                .iter()
                .zip(&tight)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            println!(
                "{name:<44} {tol:>8.0e} {stop:>8.1} {wall:>9.3} {:>12.0} {err:>13.2e}",
                stop / wall
            );
        }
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
