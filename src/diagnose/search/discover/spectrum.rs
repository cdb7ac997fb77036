//! The frequencies the residual's spectrum shows: sharp peaks of the periodogram of the current
//! model's residual, where the sinusoids of the library are tried (and their frequency refined
//! by the fit, within `terms::FREQUENCY_SPAN`). A peak where the drive itself (the valve command,
//! or the position reference in closed loop) has one is left out: a residual at the drive's own
//! frequency is the rig answering its input other than the model does (any missing effect does
//! that), and a sinusoid there would stand in for whatever that is rather than find a
//! disturbance of its own.

use crate::diagnose::evidence::fit::{Dataset, Fitted};

/// Frequencies tried, log-spaced.
const GRID: usize = 400;
/// A peak stands this far above the spectrum around it.
const PROMINENCE: f64 = 10.0;
/// Peaks kept at most.
const PEAKS: usize = 2;

/// The periodogram of `r` at times `t` (missing samples left out) at frequency `f`.
fn power(t: &[f64], r: &[f64], f: f64) -> f64 {
    let w = 2.0 * std::f64::consts::PI * f;
    let (mut c, mut s) = (0.0, 0.0);
    for (ti, ri) in t.iter().zip(r) {
        if ri.is_finite() {
            c += ri * (w * ti).cos();
            s += ri * (w * ti).sin();
        }
    }
    c * c + s * s
}

/// The sharpest peaks of the residual of `base` on the first recording, in Hz: the
/// periodograms of every measured channel's residual in noise units, summed.
pub fn peaks(data: &Dataset, base: &Fitted) -> Vec<f64> {
    let part = &data.parts[0];
    let rows = 0..part.window;
    let t0 = part.rec.time[0];
    let t: Vec<f64> = part.rec.time[rows.clone()].iter().map(|x| x - t0).collect();
    let residuals: Vec<Vec<f64>> = part
        .channels
        .iter()
        .filter_map(|c| {
            let model = base.prediction[0].channel(c.name)?;
            Some(
                rows.clone()
                    .map(|k| (c.measured[k] - model[k]) / c.noise)
                    .collect(),
            )
        })
        .collect();
    let span = t.last().copied().unwrap_or(1.0).max(1e-3);
    let rate = t.len() as f64 / span;
    let (lo, hi) = (2.0 / span, (0.25 * rate).min(50.0));
    if hi <= lo {
        return vec![];
    }
    let freqs: Vec<f64> = (0..GRID)
        .map(|i| lo * (hi / lo).powf(i as f64 / (GRID - 1) as f64))
        .collect();
    let p: Vec<f64> = freqs
        .iter()
        .map(|&f| residuals.iter().map(|r| power(&t, r, f)).sum())
        .collect();
    let drive_power: Option<Vec<f64>> =
        part.rec
            .channels
            .get(part.rec.mode.drive_channel())
            .map(|d| {
                let mean = d[rows.clone()]
                    .iter()
                    .filter(|x| x.is_finite())
                    .sum::<f64>()
                    / rows.len().max(1) as f64;
                let centred: Vec<f64> = d[rows.clone()].iter().map(|x| x - mean).collect();
                freqs.iter().map(|&f| power(&t, &centred, f)).collect()
            });
    let drive_peaks: Vec<usize> = drive_power
        .map(|d| {
            (1..GRID - 1)
                .filter(|&j| prominent(&d, &freqs, j).is_some())
                .collect()
        })
        .unwrap_or_default();
    // Within two grid points of a drive's peak.
    let at_drive = |i: usize| drive_peaks.iter().any(|&j| j + 2 >= i && j <= i + 2);
    let mut found: Vec<(f64, f64)> = (1..GRID - 1)
        .filter(|&i| !at_drive(i))
        .filter_map(|i| prominent(&p, &freqs, i))
        .collect();
    found.sort_by(|a, b| b.0.total_cmp(&a.0));
    found.into_iter().take(PEAKS).map(|x| x.1).collect()
}

/// (power, frequency) of `p` at grid point `i` when it is a local maximum standing
/// `PROMINENCE` above the spectrum around it (within 1.5x, outside 5 %).
fn prominent(p: &[f64], freqs: &[f64], i: usize) -> Option<(f64, f64)> {
    if i == 0 || i + 1 >= p.len() || p[i] < p[i - 1] || p[i] < p[i + 1] {
        return None;
    }
    let f = freqs[i];
    let around: Vec<f64> = (0..p.len())
        .filter(|&j| {
            let ratio = freqs[j] / f;
            (1.0 / 1.5..1.5).contains(&ratio) && !(0.95..1.05).contains(&ratio)
        })
        .map(|j| p[j])
        .collect();
    let mean = around.iter().sum::<f64>() / around.len().max(1) as f64;
    (p[i] > PROMINENCE * mean).then_some((p[i], f))
}
