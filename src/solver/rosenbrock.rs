//! Shampine and Reichelt's L-stable Rosenbrock pair (the `ode23s` method: order 2 with an
//! order-3 error estimate, one LU factorisation per step). "The MATLAB ODE Suite",
//! SIAM J. Sci. Comput. 18(1), 1997, section 3.
//!
//! One-step and L-stable, so restarting at every 1 ms controller sample costs nothing and the
//! fast modes (spool, oil column, end stops, friction regularisation) are damped, not resolved.
//!
//! The order-2 solution is a W-method: it keeps order 2 with any matrix in place of the
//! Jacobian (expand W^-1 = I + h d A + O(h^2): y1 = y0 + h f + h^2/2 J f + O(h^3) for every A),
//! so a Jacobian may be kept over several steps and intervals ([`Carried`]); only the
//! order-3 error estimate assumes the exact one, and a rejected step with an old Jacobian
//! takes a fresh one before it shrinks the step.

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
    /// LU factorisations of the iteration matrix.
    pub factorisations: u64,
}

impl SolverStats {
    pub fn add(&mut self, o: &SolverStats) {
        self.steps += o.steps;
        self.rejected += o.rejected;
        self.rhs_evaluations += o.rhs_evaluations;
        self.jacobians += o.jacobians;
        self.factorisations += o.factorisations;
    }
}

/// What the integrator carries from one interval to the next: the proposed step, and a
/// Jacobian kept between steps with the LU factorisation of the iteration matrix made from it
/// for one step size.
#[derive(Clone, Debug)]
pub struct Carried<const N: usize> {
    /// The next step to try, s, unless `growth` raises it ([`Carried::h_next`]).
    h_floor: f64,
    /// (step, error) of an interval's last step whose growth factor may raise the proposal
    /// above `h_floor`. Its cube root is taken when the value is asked for: the next interval
    /// is mostly no longer than the step, and then the proposal's exact size does not matter
    /// (`first_step`). That root was 3 % of a 1 ms co-simulation step.
    growth: Option<(f64, f64)>,
    /// The kept Jacobian; `None` evaluates one at the next step.
    pub jacobian: Option<SMatrix<f64, N, N>>,
    /// Accepted steps taken with it.
    pub age: u32,
    /// Accepted steps after which it is evaluated again (1: every step).
    pub max_age: u32,
    /// (step size, LU of I - h d J): derived from `jacobian`, so equality and saved states leave
    /// it out (rebuilding it gives the same numbers).
    factorised: Option<(f64, Lu<N>)>,
}

impl<const N: usize> Carried<N> {
    pub fn new(h_next: f64, max_age: u32) -> Self {
        Carried {
            h_floor: h_next,
            growth: None,
            jacobian: None,
            age: 0,
            max_age: max_age.max(1),
            factorised: None,
        }
    }

    /// A Jacobian evaluated at every step (the Rosenbrock method proper).
    pub fn every_step(h_next: f64) -> Self {
        Self::new(h_next, 1)
    }

    /// The next step to try, s.
    pub fn h_next(&self) -> f64 {
        match self.growth {
            None => self.h_floor,
            Some((hs, err)) => self.h_floor.max(hs * step_factor(err)),
        }
    }

    pub fn set_h_next(&mut self, h: f64) {
        self.h_floor = h;
        self.growth = None;
    }

    /// `h_next().max(1e-12).min(span)`, without the cube root where the proposal's growth
    /// certainly reaches `span` (`reaches`).
    fn first_step(&self, span: f64) -> f64 {
        let floor = self.h_floor.max(1e-12);
        match self.growth {
            Some((hs, err)) if floor < span => {
                if reaches(err, hs, span) {
                    span
                } else {
                    self.h_next().max(1e-12).min(span)
                }
            }
            _ => floor.min(span),
        }
    }

    /// Forgets the kept Jacobian (the model changed under it).
    pub fn invalidate(&mut self) {
        self.jacobian = None;
        self.factorised = None;
        self.age = 0;
    }

    /// Copies `o` into `self` but for the factorisation, which the next step rebuilds from the
    /// same Jacobian: a step's rollback copy need not move it (a third of the copy).
    pub fn copy_unfactorised(&mut self, o: &Self) {
        self.h_floor = o.h_floor;
        self.growth = o.growth;
        self.jacobian = o.jacobian;
        self.age = o.age;
        self.max_age = o.max_age;
        self.factorised = None;
    }

    /// The kept Jacobian and its age as saved with a state; the factorisation is rebuilt.
    pub fn restore(&mut self, jacobian: Option<SMatrix<f64, N, N>>, age: u32) {
        self.jacobian = jacobian;
        self.age = age;
        self.factorised = None;
    }
}

impl<const N: usize> PartialEq for Carried<N> {
    fn eq(&self, o: &Self) -> bool {
        self.h_next() == o.h_next()
            && self.jacobian == o.jacobian
            && self.age == o.age
            && self.max_age == o.max_age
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
    /// Only ever between a replay's own trajectories ([`Rosenbrock23::follow`]): the caller
    /// integrates that one on its own instead, from `t` with steps of `h` (the leader's step
    /// that failed; the interval's span where the interval is not the leader's).
    #[error("a step taken along another trajectory failed this one's error test at t = {t} s")]
    NotFollowed { t: f64, h: f64 },
}

/// The accepted steps of one integration, each with the factorisation it was taken with,
/// for other trajectories to be taken along ([`Rosenbrock23::follow`]). The storage is kept
/// over `clear`: a replay logs every row's few steps into the same slots.
#[derive(Clone, Debug, Default)]
pub struct StepLog<const N: usize> {
    steps: Vec<(f64, Lu<N>)>,
    len: usize,
}

impl<const N: usize> StepLog<N> {
    pub fn clear(&mut self) {
        self.len = 0;
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Logs a step with its factorisation, the inverse formed: each step is solved with three
    /// times per follower, and a product with the inverse is about half a pair of sweeps.
    fn push(&mut self, h: f64, lu: &Lu<N>) {
        match self.steps.get_mut(self.len) {
            Some(slot) => {
                slot.0 = h;
                slot.1.clone_from(lu);
            }
            None => self.steps.push((h, lu.clone())),
        }
        self.steps[self.len].1.form_inverse();
        self.len += 1;
    }
}

/// One attempted step: the new state, f there, and the scaled error estimate.
struct Attempt<const N: usize> {
    x_new: [f64; N],
    f_new: [f64; N],
    err: f64,
}

/// Error-controlled integrator settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Rosenbrock23<const N: usize> {
    pub rtol: f64,
    pub atol: [f64; N],
    /// Work bound of one call to `integrate`.
    pub max_steps: u64,
}

/// The error a followed step may have ([`Rosenbrock23::follow`]): the order-3 estimate assumes
/// the exact Jacobian, and under the leader's it overstates a follower's error (trajectories of
/// a 0.5 % larger bore or bulk modulus failed a test of 1 on tier 2 rec07 while within 7e-8 m
/// of their own integration, a fortieth of the tolerance's position error); a step whose
/// matrix does not fit it at all, unstable under it, fails by orders of magnitude.
const FOLLOWED_ERROR_SLACK: f64 = 4.0;

/// The largest factor by which a step grows.
const MAX_GROWTH: f64 = 5.0;

/// The error below which the step grows by `MAX_GROWTH`: (0.8 / MAX_GROWTH)^3.
const GROWTH_LIMIT_ERR: f64 = 0.004_096;

/// Relative difference of step sizes under which an iteration matrix is reused.
const LU_STEP_SLACK: f64 = 1e-9;

/// 0.8 / cbrt(err) clamped to [0.1, MAX_GROWTH]; below GROWTH_LIMIT_ERR the clamp decides and
/// the cube root is not taken.
fn step_factor(err: f64) -> f64 {
    if err <= GROWTH_LIMIT_ERR {
        MAX_GROWTH
    } else {
        (0.8 / err.cbrt()).clamp(0.1, MAX_GROWTH)
    }
}

/// Whether `hs` times the step factor of `err` certainly reaches `span`, so that
/// `(h.max(hs * factor)).min(span)` is `span` for every h: span lies within MAX_GROWTH hs and
/// err below (0.8 hs / span)^3, both by a relative margin (1e-9) a million times the few
/// roundings on either side. (The clamp's floor only lifts the factor; a GROWTH_LIMIT_ERR
/// error has the factor MAX_GROWTH.)
fn reaches(err: f64, hs: f64, span: f64) -> bool {
    let q = 0.8 * hs / span;
    span <= hs * MAX_GROWTH * (1.0 - 1e-9) && err < q * q * q * (1.0 - 1e-9)
}

const D: f64 = 0.292_893_218_813_452_5; // 1 / (2 + sqrt 2)
const E32: f64 = 7.414_213_562_373_095; // 6 + sqrt 2

impl<const N: usize> Rosenbrock23<N> {
    /// Advances `x` from `t0` to `t1`. `h` is the first trial step on entry and the proposed
    /// next step on return. A Jacobian at every step.
    pub fn integrate<S: OdeSystem<N>>(
        &self,
        sys: &S,
        x: &mut [f64; N],
        t0: f64,
        t1: f64,
        h: &mut f64,
    ) -> Result<SolverStats, SolverError> {
        let mut carried = Carried::every_step(*h);
        let stats = self.integrate_with(sys, x, t0, t1, &mut carried);
        *h = carried.h_next();
        stats
    }

    /// `integrate` from `reuse.h_next()`, with the Jacobian kept in `reuse` while it holds
    /// (module doc).
    pub fn integrate_with<S: OdeSystem<N>>(
        &self,
        sys: &S,
        x: &mut [f64; N],
        t0: f64,
        t1: f64,
        reuse: &mut Carried<N>,
    ) -> Result<SolverStats, SolverError> {
        self.integrate_observed(sys, x, t0, t1, reuse, |_, _| {})
    }

    /// `integrate_with`, appending every accepted step to `log`.
    pub fn integrate_logged<S: OdeSystem<N>>(
        &self,
        sys: &S,
        x: &mut [f64; N],
        t0: f64,
        t1: f64,
        reuse: &mut Carried<N>,
        log: &mut StepLog<N>,
    ) -> Result<SolverStats, SolverError> {
        self.integrate_observed(sys, x, t0, t1, reuse, |h, lu| log.push(h, lu))
    }

    /// Takes `x` from `t0` along the steps `log.range` of another integration: the same step
    /// sizes and iteration matrices, so that a trajectory of perturbed parameters differs from
    /// the logged one by the perturbation alone, not by another step-size sequence (internal
    /// numerical differentiation: Bock, "Numerical treatment of inverse problems in chemical
    /// reaction kinetics", Springer Series in Chemical Physics 18, 1981). Each step keeps
    /// this system's own error test (the matrix may be any, the method being a W-method, but
    /// the step must still be accurate for this system); one that fails it ends the follow
    /// with `NotFollowed`, and the caller integrates on its own. No Jacobian, no
    /// factorisation and no rejected step: the cost is the stages'.
    pub fn follow<S: OdeSystem<N>>(
        &self,
        sys: &S,
        x: &mut [f64; N],
        t0: f64,
        log: &StepLog<N>,
        range: std::ops::Range<usize>,
    ) -> Result<SolverStats, SolverError> {
        let mut st = SolverStats::default();
        let mut f0 = [0.0; N];
        sys.rhs(x, &mut f0);
        st.rhs_evaluations += 1;
        let mut t = t0;
        for (hs, lu) in &log.steps[range.start..range.end.min(log.len)] {
            let Attempt { x_new, f_new, err } = self.attempt(sys, x, &f0, *hs, lu);
            st.rhs_evaluations += 2;
            // `attempt` makes a non-finite error infinite, so no NaN passes.
            if err > FOLLOWED_ERROR_SLACK {
                return Err(SolverError::NotFollowed { t, h: *hs });
            }
            st.steps += 1;
            t += hs;
            *x = x_new;
            f0 = f_new;
            if sys.project(x) {
                sys.rhs(x, &mut f0);
                st.rhs_evaluations += 1;
            }
        }
        Ok(st)
    }

    /// `integrate_with`, telling `accepted` each accepted step's size and the factorisation it
    /// was taken with.
    fn integrate_observed<S: OdeSystem<N>>(
        &self,
        sys: &S,
        x: &mut [f64; N],
        t0: f64,
        t1: f64,
        reuse: &mut Carried<N>,
        mut accepted: impl FnMut(f64, &Lu<N>),
    ) -> Result<SolverStats, SolverError> {
        let mut st = SolverStats::default();
        let mut t = t0;
        let mut f0 = [0.0; N];
        sys.rhs(x, &mut f0);
        st.rhs_evaluations += 1;
        let mut h_try = reuse.first_step(t1 - t0);
        let mut growth = None;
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
            let lu = self
                .iteration_matrix(sys, x, &f0, hs, reuse, &mut st)
                .ok_or(SolverError::SingularMatrix { t })?;
            let Attempt { x_new, f_new, err } = self.attempt(sys, x, &f0, hs, lu);
            st.rhs_evaluations += 2;
            if err <= 1.0 {
                accepted(hs, lu);
                st.steps += 1;
                t = if last { t1 } else { t + hs };
                *x = x_new;
                f0 = f_new;
                if sys.project(x) {
                    sys.rhs(x, &mut f0);
                    st.rhs_evaluations += 1;
                }
                reuse.age += 1;
                // A step shortened to land on t1 says little about the next one: it may only
                // raise the proposal (not beyond MAX_GROWTH hs), and its factor is left to
                // `Carried::h_next`.
                if !last {
                    h_try = hs * step_factor(err);
                } else if h_try < hs * MAX_GROWTH {
                    growth = Some((hs, err));
                }
            } else if reuse.age > 0 {
                // An old Jacobian may be why: retry the same step with a fresh one first.
                st.rejected += 1;
                reuse.age = reuse.max_age;
            } else {
                st.rejected += 1;
                h_try = hs * step_factor(err).min(0.5);
                if h_try < 1e-14 * t.abs().max(1.0) {
                    return Err(if err.is_finite() {
                        SolverError::StepSizeTooSmall { t, h: h_try }
                    } else {
                        SolverError::NonFinite { t }
                    });
                }
            }
        }
        reuse.h_floor = h_try;
        reuse.growth = growth;
        Ok(st)
    }

    /// The LU of W = I - h d J for step `hs`: the kept Jacobian while it is young enough (else
    /// a fresh one), its factorisation while made for this step size (else a new one); None
    /// when W is singular.
    fn iteration_matrix<'r, S: OdeSystem<N>>(
        &self,
        sys: &S,
        x: &[f64; N],
        f0: &[f64; N],
        hs: f64,
        reuse: &'r mut Carried<N>,
        st: &mut SolverStats,
    ) -> Option<&'r Lu<N>> {
        // In place, in `reuse`: a Jacobian and a factorisation are kilobytes to move.
        if reuse.jacobian.is_none() || reuse.age >= reuse.max_age {
            let j = reuse.jacobian.insert(SMatrix::<f64, N, N>::zeros());
            sys.jacobian(x, f0, &self.atol_scale(), j);
            st.jacobians += 1;
            reuse.age = 0;
            reuse.factorised = None;
        }
        let jac = reuse.jacobian.as_ref()?;
        // A matrix made for a step within rounding of this one is a W for this one (any
        // matrix is, module doc); the sample intervals differ only in their last bits.
        let stale = reuse
            .factorised
            .as_ref()
            .is_none_or(|f| (f.0 - hs).abs() > LU_STEP_SLACK * hs);
        if stale {
            let (h, lu) = reuse
                .factorised
                .get_or_insert_with(|| (hs, Lu::unfactorised()));
            *h = hs;
            let fill = |w: &mut [[f64; N]; N]| {
                for (i, row) in w.iter_mut().enumerate() {
                    for (j, wij) in row.iter_mut().enumerate() {
                        *wij = -hs * D * jac[(i, j)];
                    }
                    row[i] += 1.0;
                }
            };
            // A Jacobian kept over steps is solved with many times: form the inverse.
            if !lu.factorise_from(fill, reuse.max_age > 1) {
                reuse.factorised = None;
                return None;
            }
            st.factorisations += 1;
        }
        reuse.factorised.as_ref().map(|f| &f.1)
    }

    /// One step of the pair from `x` (f0 = f(x)) with the factorised `lu`: the order-2 state,
    /// f there (the next step's first stage), and the order-3 error estimate against the
    /// tolerance (infinite where anything is not finite).
    fn attempt<S: OdeSystem<N>>(
        &self,
        sys: &S,
        x: &[f64; N],
        f0: &[f64; N],
        hs: f64,
        lu: &Lu<N>,
    ) -> Attempt<N> {
        let k1 = lu.solve(f0);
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
        let mut k2 = lu.solve(&b);
        let mut x_new = [0.0; N];
        for i in 0..N {
            k2[i] += k1[i];
            x_new[i] = x[i] + hs * k2[i];
        }
        let mut f_new = [0.0; N];
        sys.rhs(&x_new, &mut f_new);
        for i in 0..N {
            b[i] = f_new[i] - E32 * (k2[i] - f1[i]) - 2.0 * (k1[i] - f0[i]);
        }
        let k3 = lu.solve(&b);
        let mut err = 0.0_f64;
        for i in 0..N {
            let e = hs / 6.0 * (k1[i] - 2.0 * k2[i] + k3[i]);
            let sc = self.atol[i] + self.rtol * x[i].abs().max(x_new[i].abs());
            err = err.max((e / sc).abs());
        }
        if !err.is_finite() || x_new.iter().chain(f_new.iter()).any(|v| !v.is_finite()) {
            err = f64::INFINITY;
        }
        Attempt { x_new, f_new, err }
    }

    fn atol_scale(&self) -> [f64; N] {
        self.atol.map(|a| a / self.rtol.max(1e-300))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// Where `first_step` skips the cube root, it is the proposal's `max(1e-12).min(span)`
    /// bit for bit: over random last steps and spans, densely where the growth crosses the
    /// span.
    #[test]
    fn a_deferred_cube_root_gives_the_first_step_bit_for_bit() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(32);
        let mut deferred = 0;
        for _ in 0..2_000_000 {
            let hs = 10f64.powf(rng.gen_range(-6.0..-2.0));
            let span = hs * rng.gen_range(0.05..6.0);
            let q = 0.8 * hs / span;
            let err = if rng.gen_bool(0.5) {
                rng.gen_range(0.0..=1.0)
            } else {
                (q * q * q * (1.0 + rng.gen_range(-1e-8..1e-8))).min(1.0)
            };
            let mut c = Carried::<1>::every_step(hs * rng.gen_range(0.999_999..1.0));
            c.growth = Some((hs, err));
            let exact = c.h_next().max(1e-12).min(span);
            deferred += usize::from(reaches(err, hs, span));
            assert_eq!(
                c.first_step(span).to_bits(),
                exact.to_bits(),
                "{err} {hs} {span}"
            );
        }
        assert!(deferred > 300_000, "{deferred}");
    }
}
