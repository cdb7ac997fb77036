//! The simulator as FMI Model Exchange drives it: the importer's integrator owns time and the
//! continuous state between events; the simulator keeps what is discrete (the controller's
//! samples, the held command, the dead time's history) and says when the next event is.
//!
//! Controller samples are time events: at t_k the importer stops, enters event mode, and
//! `take_due_sample` computes u_k from y(t_k), exactly as co-simulation does. With a dead time,
//! each delayed command change is a time event as well. The vapour floor and the end stops need
//! no state events: the equations clamp a floored pressure (it may rise, not fall) and the
//! end-stop force grows from zero with the penetration, so the right-hand side has kinks but no
//! jumps in the states; the importer's error control resolves them as co-simulation's does.

use super::{Simulator, SAMPLE_SNAP_S};
use crate::model::params::input;
use crate::model::{Drive, Parameters, State, N_STATES};

/// A state Jacobian, d(dx/dt)/dx.
pub type StateJacobian = nalgebra::SMatrix<f64, N_STATES, N_STATES>;

/// What the right-hand side depends on besides time and the continuous state. In model
/// exchange only events change it, and where it jumps an importer's integrator must restart.
#[derive(Clone, Debug, PartialEq)]
pub struct DiscreteDrive {
    drive: Drive,
    params: Parameters,
}

impl Simulator {
    /// The importer's time (any instant after the last event; between events it may go back
    /// and forth within an integrator step).
    pub fn set_time(&mut self, t: f64) {
        self.s.time = t;
    }

    /// The importer's continuous state.
    pub fn set_state(&mut self, x: &State) {
        self.s.x = *x;
    }

    /// What drives the equations now: the (delayed) held command and the PTO force input.
    fn drive_now(&self) -> Drive {
        Drive {
            command_v: self
                .s
                .delay
                .value_at(self.s.time, self.rig.valve.dead_time_s),
            pto_force_n: self.s.inputs[input::PTO_FORCE],
            time_s: self.last_sample_time(),
            memory: self.s.memory,
        }
    }

    /// The drive and the parameters the right-hand side uses now.
    pub fn discrete_drive(&self) -> DiscreteDrive {
        let mut drive = self.drive_now();
        if !self.rig.corrections.depend_on_time() {
            // The sample time moves at every sample, but only time-dependent terms see it.
            drive.time_s = 0.0;
        }
        DiscreteDrive {
            drive,
            params: self.rig.params.clone(),
        }
    }

    /// dx/dt at the current time and state.
    pub fn derivative_now(&self) -> State {
        self.rig.evaluate(&self.s.x, &self.drive_now()).derivative
    }

    /// d(dx/dt)/dx at the current time and state (the model's analytic Jacobian).
    pub fn jacobian_now(&self) -> StateJacobian {
        let f = self.derivative_now();
        let mut jac = StateJacobian::zeros();
        self.rig
            .jacobian(&self.s.x, &f, &self.drive_now(), &mut jac);
        jac
    }

    /// Takes the controller sample due now, if one is: the command it computes is applied from
    /// now on. Returns whether a sample was taken.
    pub fn take_due_sample(&mut self) -> bool {
        if !self.sample_due() {
            return false;
        }
        self.s.time = self.sample_instant(self.s.pid.samples);
        // Time only moves on from an event: history before the dead time is no longer needed.
        self.s
            .delay
            .delayed(self.s.time, self.rig.valve.dead_time_s);
        let sample = self.command_at_sample();
        self.apply_command(sample);
        self.advance_memory();
        true
    }

    /// The next time event after now: the next controller sample, or sooner the instant a
    /// delayed command change reaches the valve.
    pub fn next_event_time(&self) -> f64 {
        let mut next = self.sample_instant(self.s.pid.samples);
        let dead_time = self.rig.valve.dead_time_s;
        if dead_time > 0.0 {
            if let Some(tb) = self.s.delay.next_breakpoint(self.s.time, dead_time) {
                if tb > self.s.time + SAMPLE_SNAP_S {
                    next = next.min(tb);
                }
            }
        }
        next
    }

    /// Bookkeeping after an accepted integrator step: end-stop and vapour-floor contacts.
    pub fn completed_step(&mut self, was_at_floor: bool) {
        self.count_contacts(was_at_floor);
    }

    /// Whether a chamber (or the pump line) sits at the vapour floor.
    pub fn at_vapour_floor(&self) -> bool {
        self.at_floor()
    }
}
