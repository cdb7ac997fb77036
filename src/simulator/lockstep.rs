//! Trajectories taken in step: a leading simulator logs every smooth interval it integrates
//! with the steps it accepted in it ([`Leading`]); another simulator, of other parameters, is
//! taken along those same steps ([`Following`]) as long as its intervals are the leader's
//! (the same controller samples and dead-time breakpoints), each step that passes its own
//! error test (the rest of an interval where one fails, with its own steps). A finite
//! difference of the two then measures the parameters' effect alone, without the step-size
//! sequence's noise, at the cost of the stages only. A [`Cohort`] runs a leader and its
//! followers together.

use super::{IntervalIntegrator, RigOnly, SimError, Simulator};
use crate::model::{Drive, DrivenRig, Rig, N_STATES};
use crate::solver::{Carried, Rosenbrock23, SolverError, SolverStats, StepLog};
use rayon::prelude::*;

/// Steps a leader logs (with their factorisations, a kilobyte and a half each) before its
/// followers take them ([`Cohort::run_rows`]): few enough for the log to stay in the core's
/// cache while each follower reads it. Counted in steps, not rows: a row of a 129 Hz log spans
/// several steps.
const STEPS_AHEAD: usize = 64;

/// What the leader integrated since the last `clear`: each interval's span and where its steps
/// end in `steps`.
#[derive(Clone, Debug, Default)]
struct Track {
    intervals: Vec<((f64, f64), usize)>,
    steps: StepLog<N_STATES>,
}

impl Track {
    fn clear(&mut self) {
        self.intervals.clear();
        self.steps.clear();
    }
}

/// Integrates as [`super::RigOnly`] does, logging into the track.
struct Leading<'a>(&'a mut Track);

impl IntervalIntegrator for Leading<'_> {
    fn integrate(
        &mut self,
        rig: &Rig,
        drive: Drive,
        solver: &Rosenbrock23<N_STATES>,
        x: &mut crate::model::State,
        span: (f64, f64),
        carried: &mut Carried<N_STATES>,
    ) -> Result<SolverStats, SolverError> {
        let sys = DrivenRig { rig, drive };
        let stats = solver.integrate_logged(&sys, x, span.0, span.1, carried, &mut self.0.steps);
        self.0.intervals.push((span, self.0.steps.len()));
        stats
    }
}

/// Takes the leader's steps, interval by interval, in the order it took them.
struct Following<'a> {
    track: &'a Track,
    next: usize,
}

impl<'a> Following<'a> {
    fn new(track: &'a Track) -> Self {
        Following { track, next: 0 }
    }
}

impl IntervalIntegrator for Following<'_> {
    /// `NotFollowed` where this interval is not the leader's next one (bit for bit): the
    /// follower's own timing differs, so it is integrated on its own. Where one of the leader's
    /// steps fails the follower's error test (its state is where the leader's iteration matrix
    /// does not fit it: friction breaking away at another instant), the follower integrates
    /// the rest of that interval with its own steps and follows again from the next one.
    fn integrate(
        &mut self,
        rig: &Rig,
        drive: Drive,
        solver: &Rosenbrock23<N_STATES>,
        x: &mut crate::model::State,
        span: (f64, f64),
        carried: &mut Carried<N_STATES>,
    ) -> Result<SolverStats, SolverError> {
        let same =
            |s: (f64, f64)| s.0.to_bits() == span.0.to_bits() && s.1.to_bits() == span.1.to_bits();
        let Some(&(_, end)) = self.track.intervals.get(self.next).filter(|i| same(i.0)) else {
            return Err(SolverError::NotFollowed {
                t: span.0,
                h: span.1 - span.0,
            });
        };
        let start = match self.next {
            0 => 0,
            i => self.track.intervals[i - 1].1,
        };
        self.next += 1;
        let sys = DrivenRig { rig, drive };
        match solver.follow(&sys, x, span.0, &self.track.steps, start..end) {
            Err(SolverError::NotFollowed { t, h }) => {
                // The leader's step there is what the follower's own steps start from.
                carried.set_h_next(h);
                solver.integrate_with(&sys, x, t, span.1, carried)
            }
            followed => followed,
        }
    }
}

/// `sim` advanced past row `k` of `n` to `time_of(k + 1)` with `with`; the last row stays.
fn step_row<I: IntervalIntegrator>(
    sim: &mut Simulator,
    k: usize,
    n: usize,
    time_of: &impl Fn(usize) -> f64,
    with: &mut I,
) -> Result<(), SimError> {
    match k + 1 < n {
        true => sim.step_to_with(time_of(k + 1), with),
        false => Ok(()),
    }
}

/// Simulators run together: the leader integrates on its own; each follower, of other
/// parameters, is taken along the leader's steps ([`Following`]) and dropped where it cannot
/// be (its own timing differs, or its own integration fails): the caller then runs it alone.
pub struct Cohort {
    leader: Simulator,
    followers: Vec<Option<Simulator>>,
    track: Track,
}

impl Cohort {
    pub fn new(leader: Simulator, followers: Vec<Option<Simulator>>) -> Self {
        Cohort {
            leader,
            followers,
            track: Track::default(),
        }
    }

    /// Whether simulator `i` (the leader's 0) is still in: the leader always is.
    pub fn is_in(&self, i: usize) -> bool {
        i == 0 || self.followers.get(i - 1).is_some_and(Option::is_some)
    }

    /// Applies `f` to every simulator still in, with its index (the leader's 0): the leader's
    /// error is the replay's, a follower's drops that follower.
    pub fn each(
        &mut self,
        mut f: impl FnMut(usize, &mut Simulator) -> Result<(), SimError>,
    ) -> Result<(), SimError> {
        f(0, &mut self.leader)?;
        for (i, slot) in self.followers.iter_mut().enumerate() {
            if slot.as_mut().is_some_and(|sim| f(i + 1, sim).is_err()) {
                *slot = None;
            }
        }
        Ok(())
    }

    /// For each row `k` of `0..n`: `visit` each simulator still in with its own state (`states`,
    /// the leader's first) and advance it to `time_of(k + 1)` (`Simulator::step_to`), but the
    /// last row. The leader runs ahead by `STEPS_AHEAD` steps, logging; then each follower
    /// takes those rows along the log, side by side (rayon): a follower's arithmetic is the
    /// same whatever runs beside it, so the traces do not depend on the number of threads. The
    /// leader's error is the replay's; a follower's drops that follower.
    pub fn run_rows<S: Send>(
        &mut self,
        n: usize,
        states: &mut [S],
        time_of: impl Fn(usize) -> f64 + Sync,
        visit: impl Fn(&mut S, usize, &mut Simulator) -> Result<(), SimError> + Sync,
    ) -> Result<(), SimError> {
        let (lead_state, follower_states) = states
            .split_first_mut()
            .expect("a state for the leader at least");
        let mut k0 = 0;
        while k0 < n {
            let rows = k0..self.lead(k0, n, lead_state, &time_of, &visit)?;
            let track = &self.track;
            self.followers
                .par_iter_mut()
                .zip(follower_states.par_iter_mut())
                .with_max_len(1)
                .for_each(|(slot, state)| {
                    let Some(sim) = slot.as_mut() else { return };
                    let mut following = Following::new(track);
                    let followed = rows.clone().try_for_each(|k| {
                        visit(state, k, sim)?;
                        step_row(sim, k, n, &time_of, &mut following)
                    });
                    if followed.is_err() {
                        *slot = None;
                    }
                });
            k0 = rows.end;
        }
        Ok(())
    }

    /// The leader's part of `run_rows` from row `k0`: rows visited and stepped, logged, until the
    /// log holds `STEPS_AHEAD` steps (to the last row where no follower is in); the row it
    /// stopped before.
    fn lead<S>(
        &mut self,
        k0: usize,
        n: usize,
        state: &mut S,
        time_of: &impl Fn(usize) -> f64,
        visit: &impl Fn(&mut S, usize, &mut Simulator) -> Result<(), SimError>,
    ) -> Result<usize, SimError> {
        self.track.clear();
        let alone = self.followers.iter().all(Option::is_none);
        let mut k = k0;
        while k < n && (alone || self.track.steps.len() < STEPS_AHEAD) {
            visit(state, k, &mut self.leader)?;
            match alone {
                true => step_row(&mut self.leader, k, n, time_of, &mut RigOnly)?,
                false => step_row(
                    &mut self.leader,
                    k,
                    n,
                    time_of,
                    &mut Leading(&mut self.track),
                )?,
            }
            k += 1;
        }
        Ok(k)
    }

    /// Advances every simulator still in to `t` (`Simulator::step_to`).
    pub fn step_to(&mut self, t: f64) -> Result<(), SimError> {
        if self.followers.iter().all(Option::is_none) {
            return self.leader.step_to(t);
        }
        self.track.clear();
        self.leader.step_to_with(t, &mut Leading(&mut self.track))?;
        for slot in &mut self.followers {
            let followed = slot
                .as_mut()
                .map(|sim| sim.step_to_with(t, &mut Following::new(&self.track)));
            if matches!(followed, Some(Err(_))) {
                *slot = None;
            }
        }
        Ok(())
    }
}
