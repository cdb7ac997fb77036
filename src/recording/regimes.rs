//! Regime tagging: windows of the recording labelled by what the rig was doing, so that a
//! residual can be localised ("at velocity reversals", "at step onsets") before it is named.

use crate::recording::{Mode, Recording};

pub const REGIMES: [&str; 7] = [
    "velocity_reversal",
    "spool_centre",
    "high_flow",
    "steady_load",
    "pressure_transient",
    "step_onset",
    "other",
];

/// Window length, s.
pub const WINDOW_S: f64 = 0.25;

#[derive(Clone, Debug, PartialEq)]
pub struct Window {
    pub start: usize,
    pub end: usize,
    pub regime: &'static str,
}

/// Smoothed time derivative (central difference over +-half samples).
pub fn derivative(t: &[f64], x: &[f64], half: usize) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|k| {
            let (a, b) = (k.saturating_sub(half), (k + half).min(n - 1));
            let d = (x[b] - x[a]) / (t[b] - t[a]).max(1e-12);
            if d.is_finite() {
                d
            } else {
                0.0
            }
        })
        .collect()
}

/// Cuts the recording into windows and labels each by its dominant regime.
pub fn tag(rec: &Recording, velocity_capacity: f64) -> Vec<Window> {
    let t = &rec.time;
    let n = t.len();
    let dt = (t[n - 1] - t[0]) / (n - 1) as f64;
    let half = ((0.01 / dt).round() as usize).max(1);
    let pos = rec.channel("position").unwrap_or(&[]);
    let v = derivative(t, pos, half);
    let v_noise = rec.noise("position") / (half as f64 * dt) * 2f64.sqrt();
    let per = ((WINDOW_S / dt).round() as usize).max(4);
    let drive = match rec.mode {
        Mode::OpenLoop => rec.channel("valve_command"),
        Mode::ClosedLoop => rec.channel("position_reference"),
    };
    let jump = match rec.mode {
        Mode::OpenLoop => 0.5,
        Mode::ClosedLoop => 0.005,
    };
    let dp: Option<Vec<f64>> = rec
        .channel("pressure_a")
        .zip(rec.channel("pressure_b"))
        .map(|(a, b)| {
            let diff: Vec<f64> = a.iter().zip(b).map(|(x, y)| y - x).collect();
            derivative(t, &diff, half)
        });
    let mut windows = vec![];
    let mut start = 0;
    while start + per / 2 < n {
        let end = (start + per).min(n);
        let seg = start..end;
        let vmax = seg.clone().map(|k| v[k].abs()).fold(0.0, f64::max);
        let vmean = seg.clone().map(|k| v[k].abs()).sum::<f64>() / seg.len() as f64;
        let reversal =
            seg.clone().skip(1).any(|k| {
                v[k - 1].signum() != v[k].signum() && v[k - 1].abs().max(v[k].abs()) > 0.0
            }) && vmax > 5.0 * v_noise;
        let onset =
            drive.is_some_and(|d| seg.clone().skip(1).any(|k| (d[k] - d[k - 1]).abs() > jump));
        let centre = rec.mode == Mode::OpenLoop
            && drive
                .is_some_and(|d| seg.clone().filter(|&k| d[k].abs() < 0.5).count() * 2 > seg.len());
        let transient = dp.as_ref().is_some_and(|d| {
            let m = seg.clone().map(|k| d[k].abs()).fold(0.0, f64::max);
            m > 200e5 // bar per second, as Pa/s
        });
        let regime = if onset {
            "step_onset"
        } else if reversal {
            "velocity_reversal"
        } else if centre {
            "spool_centre"
        } else if vmean > 0.5 * velocity_capacity {
            "high_flow"
        } else if transient {
            "pressure_transient"
        } else if vmax < 5.0 * v_noise {
            "steady_load"
        } else {
            "other"
        };
        windows.push(Window { start, end, regime });
        start = end;
    }
    windows
}

/// RMS of `residual` over each regime (NaN-free rows only).
pub fn rms_by_regime(windows: &[Window], residual: &[f64]) -> Vec<(&'static str, f64, usize)> {
    REGIMES
        .iter()
        .filter_map(|&r| {
            let (mut s, mut n) = (0.0, 0usize);
            for w in windows.iter().filter(|w| w.regime == r) {
                for &e in &residual[w.start..w.end] {
                    if e.is_finite() {
                        s += e * e;
                        n += 1;
                    }
                }
            }
            (n > 0).then(|| (r, (s / n as f64).sqrt(), n))
        })
        .collect()
}
