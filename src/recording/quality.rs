//! Data quality: the faults of a data acquisition that are not effects of the rig (spec: outlier
//! spikes, dropouts, jittered sample times). They are found and set aside before anything is
//! fitted, and counted in the report's `data_quality`, so that none of them can become an effect.

use crate::recording::Recording;

/// Measured channels screened for outliers (inputs are what the rig was told, never cleaned).
pub const MEASURED: [&str; 5] = [
    "position",
    "pressure_a",
    "pressure_b",
    "supply_pressure",
    "spool_feedback",
];

/// Half-width of the Hampel window, samples.
const HAMPEL_HALF: usize = 5;
/// A sample is an outlier when it is this many local robust deviations from its neighbours' median
const HAMPEL_SIGMAS: f64 = 6.0;
/// ... and this many sensor noise standard deviations (so that plain noise is never flagged).
const NOISE_SIGMAS: f64 = 8.0;
/// Consecutive missing position samples (or a time step this many median intervals long) that
/// make a gap.
const GAP_SAMPLES: usize = 3;

#[derive(Clone, Debug, Default, PartialEq)]
pub struct DataQuality {
    pub rows: usize,
    /// Empty cells of the channels the workflow reads.
    pub missing: usize,
    /// Outlier samples set aside, per channel.
    pub outliers: Vec<(&'static str, usize)>,
    /// Stretches [t_start, t_end] without a position sample, s from the first row.
    pub gaps: Vec<(f64, f64)>,
    /// 1 / median sample interval.
    pub rate_hz: f64,
    /// RMS deviation of the sample intervals from their median, s.
    pub time_jitter_s: f64,
    /// The initial values taken from the first row (the sidecar stated none), in words.
    pub start_from_first_row: Vec<String>,
    /// The first seconds of a closed-loop log started in motion, left out of every comparison:
    /// the rig's controller there still remembers a history the log does not show.
    pub left_out_at_start_s: f64,
}

impl DataQuality {
    pub fn outlier_count(&self) -> usize {
        self.outliers.iter().map(|o| o.1).sum()
    }
}

pub fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Hampel filter around a local robust line: each sample is compared with the Theil-Sen line
/// through its neighbours (itself excluded), against the neighbours' own spread about that line.
/// The line follows the rod's motion, so a spike shows during motion too; a step or a fast
/// transient spreads the neighbours, so it is never taken for a spike.
pub fn hampel_outliers(x: &[f64], noise: f64) -> Vec<usize> {
    let n = x.len();
    let mut out = vec![];
    let mut pts: Vec<(f64, f64)> = Vec::with_capacity(2 * HAMPEL_HALF);
    let mut work: Vec<f64> = Vec::with_capacity(HAMPEL_HALF * HAMPEL_HALF * 2);
    for k in 0..n {
        if !x[k].is_finite() {
            continue;
        }
        pts.clear();
        let (a, b) = (k.saturating_sub(HAMPEL_HALF), (k + HAMPEL_HALF + 1).min(n));
        pts.extend(
            (a..b)
                .filter(|&j| j != k && x[j].is_finite())
                .map(|j| (j as f64 - k as f64, x[j])),
        );
        if pts.len() < 4 {
            continue;
        }
        work.clear();
        for i in 0..pts.len() {
            for j in i + 1..pts.len() {
                work.push((pts[j].1 - pts[i].1) / (pts[j].0 - pts[i].0));
            }
        }
        let slope = median(&mut work);
        work.clear();
        work.extend(pts.iter().map(|p| p.1 - slope * p.0));
        let level = median(&mut work);
        work.clear();
        work.extend(pts.iter().map(|p| (p.1 - level - slope * p.0).abs()));
        let spread = 1.4826 * median(&mut work);
        let dev = (x[k] - level).abs();
        if dev > HAMPEL_SIGMAS * spread && dev > NOISE_SIGMAS * noise {
            out.push(k);
        }
    }
    out
}

/// 1 / the median sample interval of `time`.
pub fn rate_hz(time: &[f64]) -> f64 {
    1.0 / sample_intervals(time).0
}

fn sample_intervals(time: &[f64]) -> (f64, f64) {
    let mut dt: Vec<f64> = time.windows(2).map(|w| w[1] - w[0]).collect();
    let med = median(&mut dt.clone());
    let jitter = (dt.iter_mut().map(|d| (*d - med).powi(2)).sum::<f64>() / dt.len() as f64).sqrt();
    (med, jitter)
}

fn gaps(rec: &Recording, dt: f64) -> Vec<(f64, f64)> {
    let t0 = rec.time[0];
    let pos = rec.channel("position").unwrap_or(&[]);
    let mut gaps = vec![];
    let mut k = 0;
    while k < pos.len() {
        if pos[k].is_finite() {
            if k > 0 && rec.time[k] - rec.time[k - 1] > GAP_SAMPLES as f64 * dt {
                gaps.push((rec.time[k - 1] - t0, rec.time[k] - t0));
            }
            k += 1;
            continue;
        }
        let start = k;
        while k < pos.len() && !pos[k].is_finite() {
            k += 1;
        }
        if k - start >= GAP_SAMPLES {
            let end = rec.time[k.min(pos.len() - 1)];
            gaps.push((rec.time[start] - t0, end - t0));
        }
    }
    gaps
}

/// Sets aside the outliers of each measured channel of `rec`, found in `signal(name)` (the
/// channel itself, or its residual against a model), and counts them in `outliers`.
pub fn set_aside(
    rec: &mut Recording,
    channels: &[&'static str],
    signal: &dyn Fn(&str, &[f64]) -> Vec<f64>,
    outliers: &mut Vec<(&'static str, usize)>,
) {
    for &name in channels {
        let noise = rec.noise(name);
        let Some(x) = rec.channels.get_mut(name) else {
            continue;
        };
        let found = hampel_outliers(&signal(name, x), noise);
        for &k in &found {
            x[k] = f64::NAN;
        }
        match outliers.iter_mut().find(|o| o.0 == name) {
            Some(o) => o.1 += found.len(),
            None if !found.is_empty() => outliers.push((name, found.len())),
            None => {}
        }
    }
}

/// Screens `rec` before any model sees it: counts, gaps, rate, jitter, and the position's
/// outliers (a smooth signal: its spikes show on the raw data). The other channels, whose real
/// transients are fast, are screened on their residual against the nominal model
/// (`set_aside` with the residual), once it is known.
pub fn screen(rec: &mut Recording) -> DataQuality {
    let missing = rec
        .channels
        .values()
        .map(|c| c.iter().filter(|v| !v.is_finite()).count())
        .sum();
    let mut outliers = vec![];
    set_aside(rec, &["position"], &|_, x| x.to_vec(), &mut outliers);
    let (dt, jitter) = sample_intervals(&rec.time);
    DataQuality {
        rows: rec.len(),
        missing,
        outliers,
        gaps: gaps(rec, dt),
        rate_hz: 1.0 / dt,
        time_jitter_s: jitter,
        start_from_first_row: vec![],
        left_out_at_start_s: 0.0,
    }
}

/// Empties the measured channels' cells of the first `seconds` (a start the replay cannot
/// reproduce), as missing samples are: every comparison leaves them out alike.
pub fn leave_out_start(rec: &mut Recording, seconds: f64) {
    let t0 = rec.time[0];
    let rows = rec.time.iter().take_while(|t| **t - t0 < seconds).count();
    for name in MEASURED {
        if let Some(c) = rec.channels.get_mut(name) {
            c[..rows].iter_mut().for_each(|v| *v = f64::NAN);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spikes_are_found_during_motion_and_steps_are_not() {
        // A step, a ramp (motion) and quasi-random noise of about 4e-3.
        let mut x: Vec<f64> = (0..600)
            .map(|k| {
                let base = if k < 200 { 0.0 } else { 1.0 }
                    + if k >= 400 {
                        0.05 * (k - 400) as f64
                    } else {
                        0.0
                    };
                base + 1e-3 * ((k * 7919) % 13) as f64
            })
            .collect();
        x[50] += 0.5;
        x[300] -= 0.4;
        x[500] += 0.2;
        assert_eq!(hampel_outliers(&x, 4e-3), vec![50, 300, 500]);
    }
}
