//! The stiff integrator. It knows nothing of hydraulics: it advances any [`OdeSystem`] over an
//! interval on which the right-hand side is smooth (the simulator restarts it at every
//! controller sample and input breakpoint).

mod lu;
mod rosenbrock;

pub use rosenbrock::{Carried, Rosenbrock23, SolverError, SolverStats, StepLog};

use nalgebra::SMatrix;

/// An autonomous ODE system dx/dt = f(x) of dimension `N`.
pub trait OdeSystem<const N: usize> {
    fn rhs(&self, x: &[f64; N], dx: &mut [f64; N]);

    /// df/dx. The default is a forward difference; systems override it with the analytic one.
    fn jacobian(
        &self,
        x: &[f64; N],
        f0: &[f64; N],
        scale: &[f64; N],
        jac: &mut SMatrix<f64, N, N>,
    ) {
        let mut xp = *x;
        let mut fp = [0.0; N];
        for j in 0..N {
            let dx = f64::EPSILON.sqrt() * x[j].abs().max(scale[j]);
            xp[j] = x[j] + dx;
            self.rhs(&xp, &mut fp);
            for i in 0..N {
                jac[(i, j)] = (fp[i] - f0[i]) / dx;
            }
            xp[j] = x[j];
        }
    }

    /// Puts an accepted state back inside the model's domain (e.g. a pressure floor); returns
    /// whether anything changed.
    fn project(&self, _x: &mut [f64; N]) -> bool {
        false
    }
}
