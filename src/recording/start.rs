//! Where a replay starts. A sidecar that states the initial values is taken at its word, the
//! rod at rest there. A log started mid-run states none: its first row says where the rod was
//! (and, where the chambers are measured, their pressures), and its first rows whether the rod
//! was already moving, which the replay then reproduces before its first row (`replay`).

use super::format::{POSITION, PRESSURE_A, PRESSURE_B};
use crate::model::{param, Parameters};
use std::collections::BTreeMap;

/// What the sidecar states of the initial values.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stated {
    pub position: bool,
    pub pressures: bool,
}

/// Where the recording starts, where the sidecar is silent.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Start {
    /// The initial values taken from the first row, in words (for the report); empty when the
    /// sidecar states them.
    pub from_first_row: Vec<String>,
    /// The rod's velocity at the first row, m/s, when the sidecar states no initial position
    /// and the first rows show the rod moving.
    pub moving_m_s: Option<f64>,
    /// In closed loop, what the rig's controller integral held at the first row beyond what a
    /// replay's lead-in builds, V: the history of its errors, which a log does not show. Zero
    /// until the diagnosis estimates it (`replay::fit_controller_integral`).
    pub controller_integral_v: f64,
}

/// Rows of the first this many seconds (at least 3) say whether the rod moves at the start: long
/// against the position noise's effect on a slope, short against a wave's period.
const MOTION_WINDOW_S: f64 = 0.02;
/// Slopes below this are a rod at rest, m/s (a creeping rod is at rest for a replay).
const LEAST_MOTION_M_S: f64 = 1e-3;

/// The initial values the sidecar does not state, taken from the first finite row of each
/// channel; then the pressures that hold the load where neither is stated nor measured.
pub fn start_from_first_row(
    params: &mut Parameters,
    stated: Stated,
    time: &[f64],
    channels: &BTreeMap<String, Vec<f64>>,
    position_noise_m: f64,
) -> Start {
    let first = |name: &str| {
        channels
            .get(name)
            .and_then(|c| c.iter().copied().find(|v| v.is_finite()))
    };
    let mut start = Start::default();
    if !stated.position {
        if let Some(y0) = first(POSITION) {
            params.set(param::INITIAL_POSITION, y0).ok();
            start
                .from_first_row
                .push(format!("position {:.2} mm", y0 * 1e3));
            start.moving_m_s = initial_velocity(time, &channels[POSITION], position_noise_m);
        }
    }
    let measured = first(PRESSURE_A).zip(first(PRESSURE_B));
    match measured {
        Some((p_a, p_b)) if !stated.pressures => {
            let set_a = params.set(param::INITIAL_PRESSURE_A, p_a).is_ok();
            let set_b = params.set(param::INITIAL_PRESSURE_B, p_b).is_ok();
            if set_a && set_b {
                start.from_first_row.push(format!(
                    "p_A {:.2} bar, p_B {:.2} bar",
                    p_a / 1e5,
                    p_b / 1e5
                ));
            }
        }
        _ => {
            crate::model::initial::hold_the_load_unless_stated(params, stated.pressures);
        }
    }
    start
}

/// The slope of a straight line through the first `MOTION_WINDOW_S` of positions, when it
/// stands clear of the noise (three standard errors) and of a creep.
fn initial_velocity(time: &[f64], position: &[f64], noise_m: f64) -> Option<f64> {
    let rows: Vec<(f64, f64)> = time
        .iter()
        .zip(position)
        .filter(|(t, y)| y.is_finite() && **t - time[0] <= MOTION_WINDOW_S)
        .map(|(&t, &y)| (t - time[0], y))
        .collect();
    let rows = if rows.len() >= 3 {
        rows
    } else {
        time.iter()
            .zip(position)
            .filter(|(_, y)| y.is_finite())
            .take(3)
            .map(|(&t, &y)| (t - time[0], y))
            .collect()
    };
    let n = rows.len() as f64;
    if n < 3.0 {
        return None;
    }
    let (mt, my) = rows
        .iter()
        .fold((0.0, 0.0), |a, r| (a.0 + r.0 / n, a.1 + r.1 / n));
    let stt: f64 = rows.iter().map(|r| (r.0 - mt).powi(2)).sum();
    let sty: f64 = rows.iter().map(|r| (r.0 - mt) * (r.1 - my)).sum();
    let slope = sty / stt.max(1e-300);
    let standard_error = noise_m / stt.max(1e-300).sqrt();
    (slope.abs() > (3.0 * standard_error).max(LEAST_MOTION_M_S)).then_some(slope)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn channels(y: Vec<f64>) -> BTreeMap<String, Vec<f64>> {
        BTreeMap::from([(POSITION.to_string(), y)])
    }

    #[test]
    fn a_log_started_mid_run_starts_where_its_first_row_is_and_moving() {
        let time: Vec<f64> = (0..50).map(|k| k as f64 * 0.01).collect();
        let y: Vec<f64> = time.iter().map(|t| 0.04 + 0.17 * t).collect();
        let mut p = Parameters::default();
        let s = start_from_first_row(&mut p, Stated::default(), &time, &channels(y), 1e-5);
        assert_eq!(p.get(param::INITIAL_POSITION), 0.04);
        let v = s.moving_m_s.expect("moving");
        assert!((v - 0.17).abs() < 1e-9, "{v}");
        assert_eq!(s.from_first_row, vec!["position 40.00 mm".to_string()]);
    }

    #[test]
    fn stated_values_and_a_rod_at_rest_are_left_as_they_are() {
        let time: Vec<f64> = (0..50).map(|k| k as f64 * 0.001).collect();
        let at_rest: Vec<f64> = time.iter().map(|t| 0.01 + 1e-4 * t).collect();
        let mut p = Parameters::default();
        let s = start_from_first_row(&mut p, Stated::default(), &time, &channels(at_rest), 1e-5);
        assert_eq!(s.moving_m_s, None);
        let mut q = Parameters::default();
        let stated = Stated {
            position: true,
            pressures: true,
        };
        let moving: Vec<f64> = time.iter().map(|t| 0.02 + 0.1 * t).collect();
        let s = start_from_first_row(&mut q, stated, &time, &channels(moving), 1e-5);
        assert_eq!(s, Start::default());
        assert_eq!(q, Parameters::default());
    }
}
