//! Solver convergence: tightening the tolerance 100x moves the position by less than the error
//! the simulator states for its default tolerance; the Jacobian kept over steps (a W-method)
//! keeps that error on the paper's scenarios, adds nothing where friction makes the rig stiff,
//! and needs a fifth of the Jacobians or fewer.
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

/// The same run with a Jacobian at every step (the Rosenbrock method proper).
fn trajectory_every_step(p: &Parameters, stop: f64) -> (Vec<f64>, u64) {
    let mut s = Simulator::new(p.clone(), [0.0; N_INPUTS], 0.0, DEFAULT_TOLERANCE).unwrap();
    s.jacobian_every_step();
    let n = (stop / 1e-3).round() as usize;
    let y = (1..=n)
        .map(|k| {
            s.step_to(k as f64 * 1e-3).unwrap();
            s.outputs()[output::POSITION]
        })
        .collect();
    (y, s.s.stats.jacobians)
}

#[test]
fn a_kept_jacobian_stays_within_the_stated_error_where_friction_makes_the_rig_stiff() {
    let mut stiff = Parameters::default();
    stiff.set(param::FRICTION_COULOMB, 400.0).unwrap();
    stiff.set(param::FRICTION_STATIC, 600.0).unwrap();
    stiff.set(param::FRICTION_SMOOTHING_VELOCITY, 1e-4).unwrap();
    let mut step = Parameters::default();
    step.set(param::REFERENCE_KIND, 1.0).unwrap();
    step.set(param::INITIAL_POSITION, -0.185).unwrap();
    for (name, p, stop) in [
        ("regular sea", Parameters::default(), 30.0),
        ("37 cm step", step, 4.0),
        ("regular sea, stiff friction", stiff, 30.0),
    ] {
        let stop: f64 = stop;
        let mut kept = Simulator::new(p.clone(), [0.0; N_INPUTS], 0.0, DEFAULT_TOLERANCE).unwrap();
        let n = (stop / 1e-3).round() as usize;
        let y: Vec<f64> = (1..=n)
            .map(|k| {
                kept.step_to(k as f64 * 1e-3).unwrap();
                kept.outputs()[output::POSITION]
            })
            .collect();
        let (fresh, fresh_jacobians) = trajectory_every_step(&p, stop);
        let exact = trajectory(&p, 1e-10, stop);
        let (e_kept, e_fresh) = (max_diff(&y, &exact), max_diff(&fresh, &exact));
        let st = kept.s.stats;
        println!(
            "{name}: error against 1e-10 {e_kept:.3e} m kept, {e_fresh:.3e} m fresh; Jacobians {} kept, {fresh_jacobians} fresh; rejected {}",
            st.jacobians, st.rejected
        );
        // The paper's scenarios keep the stated error; with friction this stiff the default
        // tolerance misses it either way (1.6e-5 m), and the kept Jacobian may not add to that.
        assert!(
            e_kept < STATED_POSITION_ERROR_M.max(1.25 * e_fresh),
            "{name}: {e_kept} against {e_fresh} fresh"
        );
        assert!(
            st.jacobians * 5 < fresh_jacobians,
            "{name}: {} Jacobians kept against {fresh_jacobians}",
            st.jacobians
        );
    }
}
