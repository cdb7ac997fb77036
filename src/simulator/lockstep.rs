//! Trajectories taken in step: a leading simulator logs every smooth interval it integrates
//! with the steps it accepted in it ([`Leading`]); another simulator, of other parameters, is
//! taken along those same steps ([`Following`]) as long as its intervals are the leader's
//! (the same controller samples and dead-time breakpoints), each step that passes its own
//! error test (the rest of an interval where one fails, with its own steps). A finite
//! difference of the two then measures the parameters' effect alone, without the step-size
//! sequence's noise, at the cost of the stages only. A [`Cohort`] runs a leader and its
//! followers together.

use super::{IntervalIntegrator, SimError, Simulator};
use crate::model::{Drive, DrivenRig, Rig, N_STATES};
use crate::solver::{Carried, Rosenbrock23, SolverError, SolverStats, StepLog};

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
        let Some(&(leader_span, end)) = self.track.intervals.get(self.next) else {
            return Err(SolverError::NotFollowed {
                t: span.0,
                h: span.1 - span.0,
            });
        };
        if !same(leader_span) {
            return Err(SolverError::NotFollowed {
                t: span.0,
                h: span.1 - span.0,
            });
        }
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
