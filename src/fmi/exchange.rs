//! The Model Exchange side of an [`Instance`]: the importer sets time and continuous states and
//! reads derivatives; at each time event (a controller sample, a dead-time breakpoint) it lets
//! the simulator take what is due. A refused call leaves the instance as it was.

use super::instance::{FmiError, FmiResult, Instance, Phase};
use crate::model::params::{variable_by_vr, Causality, STATE_VRS};
use crate::model::{State, N_STATES};
use crate::simulator::Simulator;

/// What an event iteration tells the importer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EventUpdate {
    /// The next time event, if one comes before the stop time.
    pub next_event_time: Option<f64>,
    /// The right-hand side differs from the one of the continuous phase before this event (the
    /// command reaching the valve, the PTO force or a parameter changed): the importer must
    /// restart its integrator, which the FMI event flag valuesOfContinuousStatesChanged tells
    /// it. An integrator that keeps its history across such a jump drifts off.
    pub rhs_jumped: bool,
}

impl Instance {
    fn simulator(&self) -> FmiResult<&Simulator> {
        self.sim
            .as_ref()
            .ok_or_else(|| FmiError::error("not initialised"))
    }

    fn simulator_mut(&mut self) -> FmiResult<&mut Simulator> {
        self.sim
            .as_mut()
            .ok_or_else(|| FmiError::error("not initialised"))
    }

    pub fn enter_event_mode(&mut self) -> FmiResult<()> {
        self.phase = Phase::EventMode;
        Ok(())
    }

    /// Takes the controller sample due now, if any.
    pub fn new_discrete_states(&mut self) -> FmiResult<EventUpdate> {
        let before = self.simulator()?.s.events;
        let sim = self.simulator_mut()?;
        sim.take_due_sample();
        let (after, t, next) = (sim.s.events, sim.time(), sim.next_event_time());
        let drive = sim.discrete_drive();
        let rhs_jumped = self.continuous_drive.as_ref() != Some(&drive);
        self.last_successful_time = t;
        self.report_events(before, after, t);
        let stop = self.experiment.stop_time.unwrap_or(f64::INFINITY);
        Ok(EventUpdate {
            next_event_time: (next
                <= stop + super::instance::COMM_POINT_TOLERANCE * stop.abs().max(1.0))
            .then_some(next),
            rhs_jumped,
        })
    }

    pub fn enter_continuous_time_mode(&mut self) -> FmiResult<()> {
        self.continuous_drive = Some(self.simulator()?.discrete_drive());
        self.phase = Phase::ContinuousTimeMode;
        Ok(())
    }

    pub fn completed_integrator_step(&mut self) -> FmiResult<()> {
        let sim = self.simulator()?;
        let (before, was_at_floor, t) = (sim.s.events, sim.at_vapour_floor(), sim.time());
        let sim = self.simulator_mut()?;
        sim.completed_step(was_at_floor);
        let after = sim.s.events;
        self.last_successful_time = t;
        self.report_events(before, after, t);
        Ok(())
    }

    /// Sets the time; not before the last event (an integrator never goes back past one).
    pub fn set_time(&mut self, t: f64) -> FmiResult<()> {
        let since = self.last_successful_time;
        if !t.is_finite()
            || t < since - super::instance::COMM_POINT_TOLERANCE * since.abs().max(1.0)
        {
            return Err(FmiError::error(format!(
                "time = {t} s must be finite and not before the last event or accepted step at t = {since} s"
            )));
        }
        self.simulator_mut()?.set_time(t);
        Ok(())
    }

    pub fn set_continuous_states(&mut self, x: &[f64]) -> FmiResult<()> {
        let state: State = x.try_into().map_err(|_| {
            FmiError::error(format!("nx = {}, but this FMU has {N_STATES}", x.len()))
        })?;
        if let Some(i) = state.iter().position(|v| !v.is_finite()) {
            return Err(FmiError::error(format!(
                "x[{i}] ({}) = {} is not a finite number",
                crate::model::params::STATE_NAMES[i],
                state[i]
            )));
        }
        self.simulator_mut()?.set_state(&state);
        Ok(())
    }

    /// The continuous states now (before initialisation: the start state).
    pub fn continuous_states(&self) -> FmiResult<State> {
        self.on_simulator(|s| *s.state())
    }

    pub fn derivatives(&self) -> FmiResult<State> {
        self.on_simulator(Simulator::derivative_now)
    }

    /// J v for derivatives (or states) as unknowns and states as knowns, from the analytic
    /// Jacobian of the right-hand side.
    pub fn directional_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
    ) -> FmiResult<Vec<f64>> {
        let mut dx = [0.0; N_STATES];
        for (&vr, &s) in knowns.iter().zip(seed) {
            let j = STATE_VRS.iter().position(|&v| v == vr).ok_or_else(|| {
                FmiError::error(format!(
                    "known value reference {vr} is not a continuous state; directional derivatives are given with respect to the states ({STATE_VRS:?})"
                ))
            })?;
            dx[j] += s;
        }
        let jac = self.on_simulator(Simulator::jacobian_now)?;
        let jv = jac * nalgebra::SVector::<f64, N_STATES>::from(dx);
        unknowns
            .iter()
            .map(|&vr| {
                let v = variable_by_vr(vr);
                match v.map(|v| (v.causality, v.index)) {
                    Some((Causality::Derivative, i)) => Ok(jv[i]),
                    _ => match STATE_VRS.iter().position(|&s| s == vr) {
                        Some(i) => Ok(dx[i]),
                        None => Err(FmiError::error(format!(
                            "unknown value reference {vr} is neither a state derivative nor a state"
                        ))),
                    },
                }
            })
            .collect()
    }
}
