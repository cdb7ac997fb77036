//! The test signals an engineer would play for each effect: open-loop pulses, triangles, small
//! commands around centre; closed-loop reference steps and multisines.

use super::spec::Excitation;
use std::f64::consts::PI;

/// The drive signal (V open loop, m closed loop) at time t.
pub(super) fn drive_signal(ex: Excitation, t: f64, levels: &[f64], phases: &[f64]) -> f64 {
    match ex {
        Excitation::OpenSteps => {
            let k = (t / 0.3).floor() as usize;
            let a = levels[(k / 4) % levels.len()];
            [a, 0.0, -a, 0.0][k % 4]
        }
        Excitation::OpenTriangle => {
            let ph = (t / 2.0).fract();
            5.0 * if ph < 0.25 {
                4.0 * ph
            } else if ph < 0.75 {
                2.0 - 4.0 * ph
            } else {
                4.0 * ph - 4.0
            }
        }
        Excitation::OpenCentre => {
            let ph = t.fract();
            let tri = if ph < 0.25 {
                4.0 * ph
            } else if ph < 0.75 {
                2.0 - 4.0 * ph
            } else {
                4.0 * ph - 4.0
            };
            let k = (t / 0.25).floor() as usize;
            tri + [0.6, 0.0, -0.6, 0.0][k % 4] * (1.0 - (t / 4.0).floor() % 2.0)
        }
        Excitation::ClosedSteps => {
            levels[((t / 1.0).floor() as usize) % levels.len()] * (t >= 0.2) as u8 as f64
        }
        Excitation::ClosedMultisine => {
            let f = [0.2, 0.45, 0.9, 1.7];
            let a = [0.05, 0.025, 0.012, 0.006];
            let ramp = (t / 1.0).min(1.0);
            ramp * (0..4)
                .map(|i| a[i] * (2.0 * PI * f[i] * t + phases[i]).sin())
                .sum::<f64>()
        }
    }
}
