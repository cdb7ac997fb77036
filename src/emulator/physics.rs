//! Physics the emulated rig has and the workflow's model does not share exactly: LuGre (bristle)
//! friction, integrated beside the rig's own equations through the simulator's interval hook, so
//! that the controller timing, dead time and inputs stay the simulator's.

use crate::model::{state, Drive, DrivenRig, Rig, State, N_STATES};
use crate::simulator::IntervalIntegrator;
use crate::solver::{OdeSystem, Rosenbrock23, SolverError, SolverStats};

/// LuGre friction: bristle stiffness, micro-damping, and the Stribeck curve g(v) it settles to.
#[derive(Clone, Copy, Debug)]
pub struct LuGre {
    pub sigma0: f64,
    pub sigma1: f64,
    pub coulomb: f64,
    pub stiction: f64,
    pub stribeck_velocity: f64,
}

impl LuGre {
    fn g(&self, v: f64) -> f64 {
        self.coulomb
            + (self.stiction - self.coulomb) * (-(v / self.stribeck_velocity).powi(2)).exp()
    }
}

/// Rig plus the LuGre bristle state (index 7), friction off in the rig itself.
struct WithLuGre<'a> {
    inner: DrivenRig<'a>,
    lugre: LuGre,
}

impl OdeSystem<8> for WithLuGre<'_> {
    fn rhs(&self, x: &[f64; 8], dx: &mut [f64; 8]) {
        let mut s: State = [0.0; N_STATES];
        s.copy_from_slice(&x[..N_STATES]);
        let mut d = [0.0; N_STATES];
        self.inner.rhs(&s, &mut d);
        let v = x[state::VELOCITY];
        let l = &self.lugre;
        let dz = v - l.sigma0 * v.abs() * x[7] / l.g(v);
        let f = l.sigma0 * x[7] + l.sigma1 * dz;
        d[state::VELOCITY] -= f / self.inner.rig.rod.mass_kg;
        dx[..N_STATES].copy_from_slice(&d);
        dx[7] = dz;
    }

    fn project(&self, x: &mut [f64; 8]) -> bool {
        let mut s: State = [0.0; N_STATES];
        s.copy_from_slice(&x[..N_STATES]);
        let changed = self.inner.rig.project_to_floor(&mut s);
        x[..N_STATES].copy_from_slice(&s);
        changed
    }
}

/// The simulator's intervals integrated with the LuGre bristle state beside the rig's: the
/// controller timing, dead time and inputs stay the simulator's own.
pub(super) struct LuGreIntervals {
    pub(super) lugre: LuGre,
    pub(super) bristle: f64,
}

impl IntervalIntegrator for LuGreIntervals {
    fn integrate(
        &mut self,
        rig: &Rig,
        drive: Drive,
        solver: &Rosenbrock23<N_STATES>,
        x: &mut State,
        span: (f64, f64),
        h: &mut f64,
    ) -> Result<SolverStats, SolverError> {
        let mut atol = [1e-10; 8];
        atol[..N_STATES].copy_from_slice(&solver.atol);
        let solver8 = Rosenbrock23::<8> {
            rtol: solver.rtol,
            atol,
            max_steps: solver.max_steps,
        };
        let mut x8 = [0.0; 8];
        x8[..N_STATES].copy_from_slice(x);
        x8[7] = self.bristle;
        let sys = WithLuGre {
            inner: DrivenRig { rig, drive },
            lugre: self.lugre,
        };
        let stats = solver8.integrate(&sys, &mut x8, span.0, span.1, h)?;
        x.copy_from_slice(&x8[..N_STATES]);
        self.bristle = x8[7];
        Ok(stats)
    }
}
