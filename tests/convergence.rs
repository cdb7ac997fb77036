//! Solver convergence: tightening the tolerance 100x moves the position by less than the error
//! the simulator states for its default tolerance.
use hydrowave::model::params::{output, param, N_INPUTS};
use hydrowave::model::Parameters;
use hydrowave::simulator::{Simulator, DEFAULT_TOLERANCE, STATED_POSITION_ERROR_M};

fn trajectory(p: &Parameters, tol: f64, stop: f64) -> Vec<f64> {
    let mut s = Simulator::new(p.clone(), [0.0; N_INPUTS], 0.0, tol).unwrap();
    let n = (stop / 1e-3).round() as usize;
    (1..=n)
        .map(|k| {
            s.step_to(k as f64 * 1e-3).unwrap();
            s.outputs()[output::POSITION]
        })
        .collect()
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn tightening_the_tolerance_changes_position_less_than_the_stated_error() {
    let regular = Parameters::default();
    let mut step = Parameters::default();
    step.set(param::REFERENCE_KIND, 1.0).unwrap();
    step.set(param::INITIAL_POSITION, -0.185).unwrap();
    for (name, p, stop) in [("regular sea", regular, 30.0), ("37 cm step", step, 4.0)] {
        let default = trajectory(&p, DEFAULT_TOLERANCE, stop);
        let tight = trajectory(&p, DEFAULT_TOLERANCE / 100.0, stop);
        let tighter = trajectory(&p, DEFAULT_TOLERANCE / 10_000.0, stop);
        let exact = trajectory(&p, 1e-10, stop);
        let change = max_diff(&default, &tight);
        let (e0, e1, e2) = (
            max_diff(&default, &exact),
            max_diff(&tight, &exact),
            max_diff(&tighter, &exact),
        );
        println!(
            "{name}: tolerance {DEFAULT_TOLERANCE:e} -> /100 moves position by {change:.3e} m; error against 1e-10: {e0:.3e} m at the default, {e1:.3e} m at /100, {e2:.3e} m at /10000"
        );
        assert!(change < STATED_POSITION_ERROR_M, "{change}");
        assert!(e0 < STATED_POSITION_ERROR_M, "{e0}");
        // The method converges: tighter tolerances never do worse, and /10000 does better.
        assert!(e1 <= e0 * 1.01 && e2 < e0, "{e0} {e1} {e2}");
    }
}
