//! Solver comparison: the embedded Rosenbrock (ode23s pair, finite-difference Jacobian) against
//! diffsol's ESDIRK34, TR-BDF2 and BDF on the same right-hand side, on the default regular sea.
//! Each solver replays the reference run's command sequence (F3.csv, one value per 1 ms sample)
//! open loop and stops at every sample, where the command jumps; the position is compared with
//! the reference trajectory. Run with `scripts/bench` (cargo bench --features bench-diffsol).

use diffsol::{NalgebraLU, NalgebraMat, OdeBuilder, OdeSolverMethod};
use hydrowave::model::{state, Drive, DrivenRig, Rig, N_STATES};
use hydrowave::simulator::STATE_SCALE;
use hydrowave::solver::OdeSystem;

mod common;
use common::{load_f3, max_err, open_loop_params, ours, time};

#[derive(Clone, Copy)]
enum Method {
    Esdirk34,
    TrBdf2,
    Bdf,
}

fn diffsol_run(cmd: &[f64], tol: f64, method: Method) -> Vec<f64> {
    let rig = Rig::new(open_loop_params()).unwrap();
    let x0 = rig.initial_state();
    let cmd_at = |t: f64| cmd[((t / 1e-3 + 1e-9).floor() as usize).min(cmd.len() - 1)];
    let rhs = |x: &[f64], _p: &[f64], t: f64, y: &mut [f64]| {
        let sys = DrivenRig {
            rig: &rig,
            drive: Drive {
                command_v: cmd_at(t),
                pto_force_n: 0.0,
                ..Drive::default()
            },
        };
        let mut xa = [0.0; N_STATES];
        xa.copy_from_slice(x);
        let mut d = [0.0; N_STATES];
        sys.rhs(&xa, &mut d);
        y.copy_from_slice(&d);
    };
    // J v by a directional difference of the same right-hand side.
    let jac = |x: &[f64], _p: &[f64], t: f64, v: &[f64], y: &mut [f64]| {
        let sys = DrivenRig {
            rig: &rig,
            drive: Drive {
                command_v: cmd_at(t),
                pto_force_n: 0.0,
                ..Drive::default()
            },
        };
        let nv = v
            .iter()
            .zip(STATE_SCALE)
            .map(|(a, s)| (a / s).powi(2))
            .sum::<f64>()
            .sqrt();
        if nv == 0.0 {
            y.fill(0.0);
            return;
        }
        let eps = f64::EPSILON.sqrt() / nv;
        let (mut xa, mut xb) = ([0.0; N_STATES], [0.0; N_STATES]);
        for i in 0..N_STATES {
            xa[i] = x[i];
            xb[i] = x[i] + eps * v[i];
        }
        let (mut fa, mut fb) = ([0.0; N_STATES], [0.0; N_STATES]);
        sys.rhs(&xa, &mut fa);
        sys.rhs(&xb, &mut fb);
        for i in 0..N_STATES {
            y[i] = (fb[i] - fa[i]) / eps;
        }
    };
    let problem = OdeBuilder::<NalgebraMat<f64>>::new()
        .rtol(tol)
        .atol(STATE_SCALE.map(|s| s * tol))
        .h0(1e-5)
        .rhs_implicit(rhs, jac)
        .init(move |_p, _t, y| y.copy_from_slice(&x0), N_STATES)
        .build()
        .unwrap();
    let mut pos = Vec::with_capacity(cmd.len());
    macro_rules! drive {
        ($solver:expr) => {{
            let mut s = $solver;
            s.config_mut().maximum_number_timesteps = usize::MAX;
            pos.push(s.state().y[state::POSITION]);
            for k in 1..cmd.len() {
                let t_stop = k as f64 * 1e-3;
                s.set_stop_time(t_stop).unwrap();
                loop {
                    match s.step().unwrap() {
                        diffsol::OdeSolverStopReason::TstopReached => break,
                        _ => {}
                    }
                }
                pos.push(s.state().y[state::POSITION]);
            }
        }};
    }
    match method {
        Method::Esdirk34 => drive!(problem.esdirk34::<NalgebraLU<f64>>().unwrap()),
        Method::TrBdf2 => drive!(problem.tr_bdf2::<NalgebraLU<f64>>().unwrap()),
        Method::Bdf => drive!(problem.bdf::<NalgebraLU<f64>>().unwrap()),
    }
    pos
}

fn main() {
    let (cmd, reference) = load_f3();
    let sim_s = (cmd.len() - 1) as f64 * 1e-3;
    println!("solver comparison: {sim_s} s regular sea, open-loop replay of F3's commands, stop at every 1 ms sample");
    println!(
        "{:<34} {:>8} {:>10} {:>14}",
        "solver", "rtol", "wall [s]", "max |dy| [m]"
    );
    for tol in [1e-4, 1e-6, 1e-8] {
        let (w, p) = time(|| ours(&cmd, tol));
        println!(
            "{:<34} {:>8.0e} {:>10.3} {:>14.3e}",
            "hydrowave Rosenbrock23 (ode23s)",
            tol,
            w,
            max_err(&p, &reference)
        );
        for (name, m) in [
            ("diffsol esdirk34", Method::Esdirk34),
            ("diffsol tr_bdf2", Method::TrBdf2),
            ("diffsol bdf", Method::Bdf),
        ] {
            let (w, p) = time(|| diffsol_run(&cmd, tol, m));
            println!(
                "{:<34} {:>8.0e} {:>10.3} {:>14.3e}",
                name,
                tol,
                w,
                max_err(&p, &reference)
            );
        }
    }
}
