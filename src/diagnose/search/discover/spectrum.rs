//! The frequencies the residual's spectrum shows: sharp peaks of the periodogram of the current
//! model's residual, where the sinusoids of the library are tried (and their frequency refined
//! by the fit, within `terms::FREQUENCY_SPAN`). A peak where the drive itself (the valve command,
//! or the position reference in closed loop) has one is left out: a residual at the drive's own
//! frequency is the rig answering its input other than the model does (any missing effect does
//! that), and a sinusoid there would stand in for whatever that is rather than find a
//! disturbance of its own.

use crate::diagnose::evidence::fit::{Dataset, Fitted};
use rayon::prelude::*;

/// Frequencies tried, log-spaced.
const GRID: usize = 400;
/// A peak stands this far above the spectrum around it.
const PROMINENCE: f64 = 10.0;
/// Peaks kept at most.
const PEAKS: usize = 2;

/// The periodogram of each of `series` at times `t` (missing samples left out) at frequency
/// `f`: the phase at each time taken once for all of them (taken series by series, the sines
/// and cosines were a tenth of a diagnosis that discovers).
fn powers(t: &[f64], series: &[&[f64]], f: f64) -> Vec<f64> {
    let w = 2.0 * std::f64::consts::PI * f;
    let (mut c, mut s) = (vec![0.0; series.len()], vec![0.0; series.len()]);
    for (k, ti) in t.iter().enumerate() {
        let (sin, cos) = (w * ti).sin_cos();
        for ((r, cj), sj) in series.iter().zip(&mut c).zip(&mut s) {
            let ri = r[k];
            if ri.is_finite() {
                *cj += ri * cos;
                *sj += ri * sin;
            }
        }
    }
    c.iter().zip(&s).map(|(c, s)| c * c + s * s).collect()
}

/// At each of `freqs`, the periodograms of `residuals` summed and, apart, that of `drive`.
fn periodograms(
    t: &[f64],
    residuals: &[Vec<f64>],
    drive: Option<&[f64]>,
    freqs: &[f64],
) -> (Vec<f64>, Option<Vec<f64>>) {
    let mut series: Vec<&[f64]> = residuals.iter().map(Vec::as_slice).collect();
    series.extend(drive);
    let n = residuals.len();
    let each: Vec<Vec<f64>> = freqs.par_iter().map(|&f| powers(t, &series, f)).collect();
    let summed = each.iter().map(|p| p[..n].iter().sum()).collect();
    (summed, drive.map(|_| each.iter().map(|p| p[n]).collect()))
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
    let centred: Option<Vec<f64>> = part
        .rec
        .channels
        .get(part.rec.mode.drive_channel())
        .map(|d| {
            let mean = d[rows.clone()]
                .iter()
                .filter(|x| x.is_finite())
                .sum::<f64>()
                / rows.len().max(1) as f64;
            d[rows.clone()].iter().map(|x| x - mean).collect()
        });
    let (p, drive_power) = periodograms(&t, &residuals, centred.as_deref(), &freqs);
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

#[cfg(test)]
mod tests {
    use super::*;

    /// One series' periodogram, written out directly from its definition.
    fn direct(t: &[f64], r: &[f64], f: f64) -> f64 {
        let w = 2.0 * std::f64::consts::PI * f;
        let c: f64 = t
            .iter()
            .zip(r)
            .filter(|(_, r)| r.is_finite())
            .fold(0.0, |c, (t, r)| c + r * (w * t).cos());
        let s: f64 = t
            .iter()
            .zip(r)
            .filter(|(_, r)| r.is_finite())
            .fold(0.0, |s, (t, r)| s + r * (w * t).sin());
        c * c + s * s
    }

    /// Taken together, each series' periodogram is its own, bit for bit, missing samples left
    /// out; a 3 Hz sinusoid's power stands at 3 Hz, not at 2 or 4 Hz.
    #[test]
    fn series_taken_together_are_each_their_own_periodogram() {
        let t: Vec<f64> = (0..2000)
            .map(|k| k as f64 * 1e-3 * (1.0 + 1e-4 * (k % 7) as f64))
            .collect();
        let tone: Vec<f64> = t
            .iter()
            .map(|&x| (2.0 * std::f64::consts::PI * 3.0 * x).sin())
            .collect();
        let mut holed: Vec<f64> = t.iter().map(|&x| (17.0 * x).cos() + 0.3 * x).collect();
        holed[5] = f64::NAN;
        holed[700] = f64::NAN;
        let residuals = vec![tone.clone(), holed.clone()];
        let freqs = [2.0, 3.0, 4.0, 2.7];
        let (summed, drive) = periodograms(&t, &residuals, Some(&holed), &freqs);
        let drive = drive.expect("a drive was given");
        for (i, &f) in freqs.iter().enumerate() {
            let own = [direct(&t, &tone, f), direct(&t, &holed, f)];
            assert_eq!(
                summed[i].to_bits(),
                own.iter().sum::<f64>().to_bits(),
                "{f} Hz"
            );
            assert_eq!(drive[i].to_bits(), own[1].to_bits(), "{f} Hz");
        }
        let tone_alone = periodograms(&t, &[tone], None, &freqs).0;
        assert!(
            tone_alone[1] > 100.0 * tone_alone[0].max(tone_alone[2]),
            "{tone_alone:?}"
        );
    }
}
