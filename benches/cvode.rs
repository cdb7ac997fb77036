//! SUNDIALS CVODE (BDF, dense direct solver) as a peer of the embedded Rosenbrock solver: the same
//! right-hand side and the same analytic Jacobian, on the open-loop replay of the reference run's
//! commands. CVODE is reinitialised at every 1 ms sample, where the command jumps, as it must be
//! inside an FMU's doStep; our solver restarts there too. Side by side in one run, so that the
//! margin between them is watched: `scripts/bench` (cargo bench --features bench-cvode).

use hydrowave::model::{state, Drive, DrivenRig, Rig, N_STATES};
use hydrowave::simulator::STATE_SCALE;
use hydrowave::solver::OdeSystem;
use std::os::raw::{c_int, c_void};
use sundials_sys as sd;

mod common;
use common::{load_f3, max_err, open_loop_params, ours, time};

/// What the callbacks see: the rig and the command held over the current sample.
struct User {
    rig: Rig,
    command_v: f64,
}

impl User {
    fn system(&self) -> DrivenRig<'_> {
        DrivenRig {
            rig: &self.rig,
            drive: Drive {
                command_v: self.command_v,
                pto_force_n: 0.0,
                ..Drive::default()
            },
        }
    }
}

fn read(v: sd::N_Vector) -> [f64; N_STATES] {
    let mut x = [0.0; N_STATES];
    // SAFETY: every vector here is a serial N_Vector of length N_STATES.
    let p = unsafe { sd::N_VGetArrayPointer(v) };
    for (i, xi) in x.iter_mut().enumerate() {
        *xi = unsafe { *p.add(i) };
    }
    x
}

fn write(v: sd::N_Vector, x: &[f64; N_STATES]) {
    let p = unsafe { sd::N_VGetArrayPointer(v) };
    for (i, xi) in x.iter().enumerate() {
        unsafe { *p.add(i) = *xi };
    }
}

unsafe extern "C" fn rhs(_t: f64, y: sd::N_Vector, ydot: sd::N_Vector, user: *mut c_void) -> c_int {
    let u = unsafe { &*(user as *const User) };
    let mut d = [0.0; N_STATES];
    u.system().rhs(&read(y), &mut d);
    write(ydot, &d);
    0
}

unsafe extern "C" fn jac(
    _t: f64,
    y: sd::N_Vector,
    fy: sd::N_Vector,
    m: sd::SUNMatrix,
    user: *mut c_void,
    _t1: sd::N_Vector,
    _t2: sd::N_Vector,
    _t3: sd::N_Vector,
) -> c_int {
    let u = unsafe { &*(user as *const User) };
    let mut j = nalgebra::SMatrix::<f64, N_STATES, N_STATES>::zeros();
    u.system()
        .jacobian(&read(y), &read(fy), &STATE_SCALE, &mut j);
    for c in 0..N_STATES {
        // SUNDIALS dense matrices are column-major.
        let col = unsafe { sd::SUNDenseMatrix_Column(m, c as i64) };
        for r in 0..N_STATES {
            unsafe { *col.add(r) = j[(r, c)] };
        }
    }
    0
}

fn check(what: &str, flag: c_int) {
    assert!(flag >= 0, "CVODE {what} returned {flag}");
}

/// CVODE over the replay; `reinit` restarts it at every sample (as an FMU must, the command
/// jumps there), otherwise it only stops there and keeps its history across the jump.
fn cvode(cmd: &[f64], tol: f64, reinit: bool) -> Vec<f64> {
    let mut user = Box::new(User {
        rig: Rig::new(open_loop_params()).expect("default parameters"),
        command_v: cmd[0],
    });
    let x0 = user.rig.initial_state();
    let mut pos = Vec::with_capacity(cmd.len());
    pos.push(x0[state::POSITION]);
    unsafe {
        let mut ctx: sd::SUNContext = std::ptr::null_mut();
        check(
            "SUNContext_Create",
            sd::SUNContext_Create(std::ptr::null_mut(), &mut ctx),
        );
        let n = N_STATES as i64;
        let y = sd::N_VNew_Serial(n, ctx);
        let atol = sd::N_VNew_Serial(n, ctx);
        write(y, &x0);
        write(atol, &STATE_SCALE.map(|s| s * tol));
        let mem = sd::CVodeCreate(sd::CV_BDF, ctx);
        check("CVodeInit", sd::CVodeInit(mem, Some(rhs), 0.0, y));
        check("CVodeSVtolerances", sd::CVodeSVtolerances(mem, tol, atol));
        let a = sd::SUNDenseMatrix(n, n, ctx);
        let ls = sd::SUNLinSol_Dense(y, a, ctx);
        check("CVodeSetLinearSolver", sd::CVodeSetLinearSolver(mem, ls, a));
        check("CVodeSetJacFn", sd::CVodeSetJacFn(mem, Some(jac)));
        check("CVodeSetMaxNumSteps", sd::CVodeSetMaxNumSteps(mem, 100_000));
        let user_ptr: *mut User = &mut *user;
        check(
            "CVodeSetUserData",
            sd::CVodeSetUserData(mem, user_ptr as *mut c_void),
        );
        let mut t = 0.0;
        for k in 1..cmd.len() {
            let t_stop = k as f64 * 1e-3;
            (*user_ptr).command_v = cmd[k - 1];
            if reinit {
                check("CVodeReInit", sd::CVodeReInit(mem, t, y));
            }
            check("CVodeSetStopTime", sd::CVodeSetStopTime(mem, t_stop));
            check("CVode", sd::CVode(mem, t_stop, y, &mut t, sd::CV_NORMAL));
            pos.push(read(y)[state::POSITION]);
        }
        let mut mem = mem;
        sd::CVodeFree(&mut mem);
        sd::SUNLinSolFree(ls);
        sd::SUNMatDestroy(a);
        sd::N_VDestroy(y);
        sd::N_VDestroy(atol);
        sd::SUNContext_Free(&mut ctx);
    }
    pos
}

fn main() {
    let (cmd, reference) = load_f3();
    let sim_s = (cmd.len() - 1) as f64 * 1e-3;
    let fine = ours(&cmd, 1e-10);
    println!("CVODE peer: {sim_s} s regular sea, open-loop replay of F3's commands, reinitialised at every 1 ms sample");
    println!(
        "{:<34} {:>8} {:>10} {:>16} {:>16}",
        "solver", "rtol", "wall [s]", "vs F3 max [m]", "vs 1e-10 max [m]"
    );
    for tol in [1e-4, 1e-5, 1e-6, 1e-7, 1e-8] {
        let rows: [(&str, &dyn Fn() -> Vec<f64>); 3] = [
            ("hydrowave Rosenbrock23 (ode23s)", &|| ours(&cmd, tol)),
            ("CVODE BDF dense, reinit per sample", &|| {
                cvode(&cmd, tol, true)
            }),
            ("CVODE BDF dense, history kept", &|| cvode(&cmd, tol, false)),
        ];
        for (name, run) in rows {
            let (w, p) = time(run);
            println!(
                "{:<34} {:>8.0e} {:>10.3} {:>16.3e} {:>16.3e}",
                name,
                tol,
                w,
                max_err(&p, &reference),
                max_err(&p, &fine)
            );
        }
    }
}
