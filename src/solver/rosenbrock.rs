//! Shampine and Reichelt's L-stable Rosenbrock pair (the `ode23s` method: order 2 with an
//! order-3 error estimate, one LU factorisation per step). "The MATLAB ODE Suite",
//! SIAM J. Sci. Comput. 18(1), 1997, section 3.
//!
//! One-step and L-stable, so restarting at every 1 ms controller sample costs nothing and the
//! fast modes (spool, oil column, end stops, friction regularisation) are damped, not resolved.

use super::lu::Lu;
use super::OdeSystem;
use nalgebra::SMatrix;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SolverStats {
    /// Accepted steps.
    pub steps: u64,
    pub rejected: u64,
    /// Right-hand-side evaluations of the method itself (a finite-difference Jacobian's are not
    /// counted here).
    pub rhs_evaluations: u64,
    pub jacobians: u64,
}

impl SolverStats {
    pub fn add(&mut self, o: &SolverStats) {
        self.steps += o.steps;
        self.rejected += o.rejected;
        self.rhs_evaluations += o.rhs_evaluations;
        self.jacobians += o.jacobians;
    }
}

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SolverError {
    #[error("integrator step size fell to {h:e} s at t = {t} s: the model is too stiff or discontinuous there")]
    StepSizeTooSmall { t: f64, h: f64 },
    #[error("the integrator reached its work bound ({steps} more steps) near t = {t:.6} s: the model is too stiff or oscillates too fast for the tolerance; loosen the tolerance or check the parameters")]
    TooManySteps { t: f64, steps: u64 },
    #[error("the state became NaN or infinite at t = {t} s")]
    NonFinite { t: f64 },
    #[error("singular iteration matrix at t = {t} s")]
    SingularMatrix { t: f64 },
}

/// Error-controlled integrator settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Rosenbrock23<const N: usize> {
    pub rtol: f64,
    pub atol: [f64; N],
    /// Work bound of one call to `integrate`.
    pub max_steps: u64,
}

const D: f64 = 0.292_893_218_813_452_5; // 1 / (2 + sqrt 2)
const E32: f64 = 7.414_213_562_373_095; // 6 + sqrt 2

impl<const N: usize> Rosenbrock23<N> {
    /// Advances `x` from `t0` to `t1`. `h` is the first trial step on entry and the proposed
    /// next step on return.
    pub fn integrate<S: OdeSystem<N>>(
        &self,
        sys: &S,
        x: &mut [f64; N],
        t0: f64,
        t1: f64,
        h: &mut f64,
    ) -> Result<SolverStats, SolverError> {
        let mut st = SolverStats::default();
        let mut t = t0;
        let mut f0 = [0.0; N];
        sys.rhs(x, &mut f0);
        st.rhs_evaluations += 1;
        let scale = self.atol_scale();
        let mut jac = SMatrix::<f64, N, N>::zeros();
        let mut need_jacobian = true;
        let mut h_try = h.max(1e-12).min(t1 - t0);
        while t < t1 {
            if st.steps + st.rejected >= self.max_steps {
                return Err(SolverError::TooManySteps {
                    t,
                    steps: self.max_steps,
                });
            }
            let remaining = t1 - t;
            let last = h_try >= remaining * 0.999_999;
            let hs = if last { remaining } else { h_try };
            if need_jacobian {
                sys.jacobian(x, &f0, &scale, &mut jac);
                st.jacobians += 1;
                need_jacobian = false;
            }
            let mut w = [[0.0; N]; N];
            for (i, row) in w.iter_mut().enumerate() {
                for (j, wij) in row.iter_mut().enumerate() {
                    *wij = -hs * D * jac[(i, j)];
                }
                row[i] += 1.0;
            }
            let lu = Lu::new(w).ok_or(SolverError::SingularMatrix { t })?;
            let solve = |b: &[f64; N]| -> Result<[f64; N], SolverError> { Ok(lu.solve(b)) };
            let k1 = solve(&f0)?;
            let mut x_mid = [0.0; N];
            for i in 0..N {
                x_mid[i] = x[i] + 0.5 * hs * k1[i];
            }
            let mut f1 = [0.0; N];
            sys.rhs(&x_mid, &mut f1);
            let mut b = [0.0; N];
            for i in 0..N {
                b[i] = f1[i] - k1[i];
            }
            let mut k2 = solve(&b)?;
            let mut x_new = [0.0; N];
            for i in 0..N {
                k2[i] += k1[i];
                x_new[i] = x[i] + hs * k2[i];
            }
            let mut f2 = [0.0; N];
            sys.rhs(&x_new, &mut f2);
            for i in 0..N {
                b[i] = f2[i] - E32 * (k2[i] - f1[i]) - 2.0 * (k1[i] - f0[i]);
            }
            let k3 = solve(&b)?;
            st.rhs_evaluations += 2;
            let mut err = 0.0_f64;
            for i in 0..N {
                let e = hs / 6.0 * (k1[i] - 2.0 * k2[i] + k3[i]);
                let sc = self.atol[i] + self.rtol * x[i].abs().max(x_new[i].abs());
                err = err.max((e / sc).abs());
            }
            if !err.is_finite() || x_new.iter().chain(f2.iter()).any(|v| !v.is_finite()) {
                err = f64::INFINITY;
            }
            let factor = if err == 0.0 {
                5.0
            } else {
                (0.8 / err.cbrt()).clamp(0.1, 5.0)
            };
            if err <= 1.0 {
                st.steps += 1;
                t = if last { t1 } else { t + hs };
                *x = x_new;
                f0 = f2;
                if sys.project(x) {
                    sys.rhs(x, &mut f0);
                    st.rhs_evaluations += 1;
                }
                need_jacobian = true;
                // A step shortened to land on t1 says little about the next one.
                h_try = if last {
                    h_try.max(hs * factor)
                } else {
                    hs * factor
                };
            } else {
                st.rejected += 1;
                h_try = hs * factor.min(0.5);
                if h_try < 1e-14 * t.abs().max(1.0) {
                    return Err(if err.is_finite() {
                        SolverError::StepSizeTooSmall { t, h: h_try }
                    } else {
                        SolverError::NonFinite { t }
                    });
                }
            }
        }
        *h = h_try;
        Ok(st)
    }

    fn atol_scale(&self) -> [f64; N] {
        self.atol.map(|a| a / self.rtol.max(1e-300))
    }
}
