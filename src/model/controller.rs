//! The PC + DAQ position loop (model.md section 7): a discrete PID with derivative filter,
//! velocity feed-forward, command clamp and conditional integration (anti-windup), zero-order
//! hold on the samples t_k = k Ts.
//!
//! ```text
//! e_k  = r_k - y(t_k)
//! D_k  = (T_f D_k-1 + k_d (e_k - e_k-1)) / (T_f + Ts)
//! u*_k = k_p e_k + I_k + D_k + k_ff rdot_k
//! u_k  = clamp(u*_k)
//! I_k+1 = I_k + k_i Ts e_k   only if |u*_k| <= command_limit
//! ```

use super::params::{param, Parameters};

#[derive(Clone, Debug, PartialEq)]
pub struct Pid {
    pub kp: f64,
    pub ki: f64,
    pub kd: f64,
    pub derivative_filter_s: f64,
    pub feedforward: f64,
    pub sample_time_s: f64,
    pub command_limit_v: f64,
}

/// What the controller remembers between samples.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PidState {
    pub integral: f64,
    pub derivative: f64,
    pub previous_error: f64,
    /// Reference at the previous sample, for the backward difference of an external reference.
    pub previous_reference: f64,
    /// Number of samples taken so far (the next sample is k = samples).
    pub samples: u64,
}

impl Pid {
    pub fn new(p: &Parameters) -> Self {
        Pid {
            kp: p.get(param::CONTROLLER_KP),
            ki: p.get(param::CONTROLLER_KI),
            kd: p.get(param::CONTROLLER_KD),
            derivative_filter_s: p.get(param::CONTROLLER_DERIVATIVE_FILTER),
            feedforward: p.get(param::CONTROLLER_FEEDFORWARD),
            sample_time_s: p.get(param::CONTROLLER_SAMPLE_TIME),
            command_limit_v: p.get(param::VALVE_COMMAND_LIMIT),
        }
    }

    /// Sample k: returns the command held on [t_k, t_k+1) and the state after the sample.
    pub fn sample(&self, s: &PidState, r: f64, rdot: f64, y: f64) -> (f64, PidState) {
        let e = r - y;
        let e_prev = if s.samples == 0 { e } else { s.previous_error };
        let d = (self.derivative_filter_s * s.derivative + self.kd * (e - e_prev))
            / (self.derivative_filter_s + self.sample_time_s);
        let u_star = self.kp * e + s.integral + d + self.feedforward * rdot;
        let u = u_star.clamp(-self.command_limit_v, self.command_limit_v);
        let integral = if u_star.abs() <= self.command_limit_v {
            s.integral + self.ki * self.sample_time_s * e
        } else {
            s.integral
        };
        let next = PidState {
            integral,
            derivative: d,
            previous_error: e,
            previous_reference: r,
            samples: s.samples + 1,
        };
        (u, next)
    }
}
