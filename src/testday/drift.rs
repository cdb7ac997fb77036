//! Which declared values move from run to run: each value's calibrations over the day, weighted
//! by their intervals, tested against one value for the whole day.

use super::{Calibration, Run};

/// The 95 % interval of a calibration spans this many standard deviations.
const CI95_SIGMAS: f64 = 2.0 * 1.959_964;

/// The standard normal quantile of the test: a value "moves" when one value for the whole day
/// is rejected at the 99.9 % level.
const MOVES_Z: f64 = 3.090_232;

/// One declared value over the day.
#[derive(Clone, Debug, PartialEq)]
pub struct Drift {
    pub name: String,
    pub unit: String,
    /// The runs it was calibrated in, of those not flagged (a flagged run's calibration shares
    /// the data with whatever the run found, so it does not set the trend).
    pub runs: usize,
    pub first: f64,
    pub last: f64,
    /// The weighted least-squares trend, per run of the day.
    pub change_per_run: f64,
    /// Chi-square of the calibrations about their weighted mean, and its degrees of freedom.
    pub chi2: f64,
    pub dof: usize,
    pub moves: bool,
}

/// The chi-square value a `dof`-degree variable exceeds with probability 0.1 % (Wilson and
/// Hilferty's cube-root normal approximation: 2 % high at 3 degrees, under 1 % from 10 up).
fn chi2_limit(dof: usize) -> f64 {
    let k = dof as f64;
    let a = 2.0 / (9.0 * k);
    k * (1.0 - a + MOVES_Z * a.sqrt()).powi(3)
}

/// Each declared value calibrated in three or more unflagged runs, in name order.
pub fn drift(runs: &[Run]) -> Vec<Drift> {
    super::declared_names(runs)
        .into_iter()
        .filter_map(|(name, unit)| {
            let points: Vec<(f64, f64, f64)> = runs
                .iter()
                .enumerate()
                .filter(|(_, r)| r.flag().is_none())
                .filter_map(|(k, r)| match r.calibration(&name)? {
                    Calibration::Value { value, lo, hi } => {
                        let sigma = ((hi - lo) / CI95_SIGMAS).max(1e-12 * value.abs());
                        Some((k as f64, *value, sigma))
                    }
                    _ => None,
                })
                .collect();
            trend(name, unit, &points)
        })
        .collect()
}

/// The trend of `points` (run, value, standard deviation), when there are three or more.
fn trend(name: String, unit: String, points: &[(f64, f64, f64)]) -> Option<Drift> {
    if points.len() < 3 || points.iter().any(|p| p.2.is_nan() || p.2 <= 0.0) {
        return None;
    }
    let w: Vec<f64> = points.iter().map(|p| 1.0 / (p.2 * p.2)).collect();
    let sw: f64 = w.iter().sum();
    let mean_of = |f: &dyn Fn(&(f64, f64, f64)) -> f64| {
        points.iter().zip(&w).map(|(p, wi)| wi * f(p)).sum::<f64>() / sw
    };
    let (mk, mv) = (mean_of(&|p| p.0), mean_of(&|p| p.1));
    let sxx = mean_of(&|p| (p.0 - mk).powi(2));
    let sxy = mean_of(&|p| (p.0 - mk) * (p.1 - mv));
    let chi2: f64 = points
        .iter()
        .zip(&w)
        .map(|(p, wi)| wi * (p.1 - mv).powi(2))
        .sum();
    let dof = points.len() - 1;
    Some(Drift {
        name,
        unit,
        runs: points.len(),
        first: points[0].1,
        last: points[points.len() - 1].1,
        change_per_run: if sxx > 0.0 { sxy / sxx } else { 0.0 },
        chi2,
        dof,
        moves: chi2 > chi2_limit(dof),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_limit_is_the_chi_square_quantile() {
        // Tabulated 99.9 % points of chi-square: 3 -> 16.27, 10 -> 29.59, 30 -> 59.70.
        for (dof, table, within) in [(3, 16.27, 0.02), (10, 29.59, 0.01), (30, 59.70, 0.003)] {
            let approx = chi2_limit(dof);
            assert!((approx / table - 1.0).abs() < within, "{dof}: {approx}");
        }
    }

    #[test]
    fn a_steady_value_does_not_move_and_a_ramp_does() {
        let steady: Vec<(f64, f64, f64)> = (0..8)
            .map(|k| (k as f64, 100.0 + if k % 2 == 0 { 1.0 } else { -1.0 }, 1.0))
            .collect();
        let d = trend("a".into(), "".into(), &steady).unwrap();
        assert!(!d.moves && d.change_per_run.abs() < 0.3, "{d:?}");
        let ramp: Vec<(f64, f64, f64)> = (0..8)
            .map(|k| (k as f64, 100.0 + 5.0 * k as f64, 1.0))
            .collect();
        let d = trend("a".into(), "".into(), &ramp).unwrap();
        assert!(d.moves && (d.change_per_run - 5.0).abs() < 1e-9, "{d:?}");
    }
}
