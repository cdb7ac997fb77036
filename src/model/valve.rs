//! Valve spool (model.md section 1, paper eq. 1): command clamp, dead time, second-order spool.
//!
//! ```text
//! u_c = clamp(u, -command_limit, +command_limit)
//! u_d(t) = u_c(t - dead_time),   u_c(t < 0) = u_c(0)
//! dx_v/dt = w_v
//! dw_v/dt = omega_n^2 (k_s u_d - x_v) - 2 zeta omega_n w_v
//! x = clamp(x_v, -max_stroke, +max_stroke)      (opening seen by the orifices)
//! ```

use super::params::{param, Parameters};
use std::collections::VecDeque;

#[derive(Clone, Debug, PartialEq)]
pub struct Valve {
    pub gain_m_per_v: f64,
    pub omega_n: f64,
    pub zeta: f64,
    pub max_stroke_m: f64,
    pub command_limit_v: f64,
    pub dead_time_s: f64,
}

impl Valve {
    pub fn new(p: &Parameters) -> Self {
        Valve {
            gain_m_per_v: p.get(param::VALVE_GAIN),
            omega_n: p.get(param::VALVE_OMEGA_N),
            zeta: p.get(param::VALVE_ZETA),
            max_stroke_m: p.get(param::VALVE_MAX_STROKE),
            command_limit_v: p.get(param::VALVE_COMMAND_LIMIT),
            dead_time_s: p.get(param::VALVE_DEAD_TIME),
        }
    }

    pub fn clamp_command(&self, u: f64) -> f64 {
        u.clamp(-self.command_limit_v, self.command_limit_v)
    }

    /// Spool acceleration dw_v/dt for the delayed command `u_d`.
    pub fn spool_acceleration(&self, u_d: f64, x_v: f64, w_v: f64) -> f64 {
        let w = self.omega_n;
        w * w * (self.gain_m_per_v * u_d - x_v) - 2.0 * self.zeta * w * w_v
    }

    /// Opening used by the orifices; the mechanical stop limits the area, not the state.
    pub fn opening(&self, x_v: f64) -> f64 {
        x_v.clamp(-self.max_stroke_m, self.max_stroke_m)
    }

    /// The LVDT signal in volts.
    pub fn feedback_v(&self, x_v: f64) -> f64 {
        x_v / self.gain_m_per_v
    }
}

/// History of the clamped command, enough to evaluate `u_c(t - dead_time)`.
///
/// The command is piecewise constant (it changes only at controller samples or communication
/// points), so the history is a list of (time, value) changes; the delayed command changes at
/// `time + dead_time`, which the simulator makes an integration breakpoint.
#[derive(Debug, Default, PartialEq)]
pub struct CommandDelay {
    changes: VecDeque<(f64, f64)>,
}

impl Clone for CommandDelay {
    fn clone(&self) -> Self {
        CommandDelay {
            changes: self.changes.clone(),
        }
    }

    /// Reuses the allocation: the FMU saves the history at every step for a possible rollback.
    fn clone_from(&mut self, source: &Self) {
        // From the deque's two slices: a copy of each (its own clone_from goes element by
        // element).
        self.changes.clear();
        let (front, back) = source.changes.as_slices();
        self.changes.extend(front);
        self.changes.extend(back);
    }
}

impl CommandDelay {
    /// Starts the history with the command at t = 0 (which also holds for t < 0).
    pub fn start(u0: f64) -> Self {
        let mut changes = VecDeque::new();
        changes.push_back((f64::NEG_INFINITY, u0));
        CommandDelay { changes }
    }

    /// Records that the command becomes `u` at time `t` (t not before the last change).
    pub fn push(&mut self, t: f64, u: f64) {
        if let Some(&(_, last)) = self.changes.back() {
            if last == u {
                return;
            }
        }
        self.changes.push_back((t, u));
    }

    /// Records a controller sample's command at `t`, a breakpoint even when it repeats the last
    /// value: a closed loop's breakpoints are then its samples' alone, the same for every
    /// parameter set, and not also where its command saturated. A replay taken along another
    /// (`simulator::lockstep`) needs the leader's breakpoints: in tier 1 rec06 of the
    /// independent recordings (closed loop, 18.6 ms dead time) 588 of the 750 screen replays of
    /// the discovery from the dead time were dropped at a saturation and replayed alone; 24 now.
    pub fn push_sample(&mut self, t: f64, u: f64) {
        self.changes.push_back((t, u));
    }

    /// u_c(t - dead_time), dropping history that no later time can need.
    pub fn delayed(&mut self, t: f64, dead_time: f64) -> f64 {
        let t_seen = t - dead_time;
        while self.changes.len() > 1 && self.changes[1].0 <= t_seen + 1e-12 {
            self.changes.pop_front();
        }
        self.changes[0].1
    }

    /// u_c(t - dead_time) without dropping history, for a caller whose time may go back (a
    /// Model Exchange integrator within its step).
    pub fn value_at(&self, t: f64, dead_time: f64) -> f64 {
        let t_seen = t - dead_time;
        self.changes
            .iter()
            .take_while(|c| c.0 <= t_seen + 1e-12)
            .last()
            .or(self.changes.front())
            .map_or(0.0, |c| c.1)
    }

    /// The next time after `t` at which the delayed command changes.
    pub fn next_breakpoint(&self, t: f64, dead_time: f64) -> Option<f64> {
        self.changes
            .iter()
            .map(|&(tc, _)| tc + dead_time)
            .find(|&tb| tb > t + 1e-12)
    }

    pub fn entries(&self) -> impl Iterator<Item = &(f64, f64)> {
        self.changes.iter()
    }

    pub fn from_entries(entries: Vec<(f64, f64)>) -> Option<Self> {
        if entries.is_empty() {
            return None;
        }
        Some(CommandDelay {
            changes: entries.into(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::CommandDelay;

    #[test]
    fn a_repeated_sample_is_a_breakpoint_and_a_repeated_row_is_not() {
        let tau = 0.0186;
        let mut samples = CommandDelay::start(10.0);
        let mut rows = CommandDelay::start(10.0);
        for (k, u) in [10.0, 10.0, 9.5].into_iter().enumerate() {
            let t = 0.001 * (k + 1) as f64;
            samples.push_sample(t, u);
            rows.push(t, u);
        }
        let bp = |d: &CommandDelay| d.next_breakpoint(0.0, tau);
        assert!((bp(&samples).unwrap() - (0.001 + tau)).abs() < 1e-15);
        assert!((bp(&rows).unwrap() - (0.003 + tau)).abs() < 1e-15);
        // Both delay the same command.
        for t in [0.0, 0.0195, 0.0206, 0.0217, 0.03] {
            assert_eq!(samples.value_at(t, tau), rows.value_at(t, tau));
        }
    }
}
