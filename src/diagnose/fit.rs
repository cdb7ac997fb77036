//! Fitting parameters by simulation error: a coarse scan for a start, then Levenberg-Marquardt
//! (the `levenberg-marquardt` crate) on noise-weighted residuals of every measured channel.
//! Bounded parameters are reached through a tanh map, so the optimiser works unconstrained.

use super::effects::{FitParameter, Scale};
use super::recording::Recording;
use super::replay::{replay, Trace};
use crate::model::Parameters;
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Owned};
use std::cell::RefCell;

/// Channels compared with the model, when the recording has them.
pub const FIT_CHANNELS: [&str; 4] = ["position", "pressure_a", "pressure_b", "supply_pressure"];

/// What the residual is computed over.
#[derive(Clone, Debug)]
pub struct Objective<'a> {
    pub rec: &'a Recording,
    /// Rows that count (the training segment).
    pub rows: std::ops::Range<usize>,
    /// (channel, measured, noise) of each compared channel.
    pub channels: Vec<(&'static str, &'a [f64], f64)>,
}

impl<'a> Objective<'a> {
    pub fn new(rec: &'a Recording, rows: std::ops::Range<usize>) -> Self {
        let channels = FIT_CHANNELS
            .iter()
            .filter_map(|&c| rec.channel(c).map(|m| (c, m, rec.noise(c).max(1e-12))))
            .collect();
        Objective {
            rec,
            rows,
            channels,
        }
    }

    /// Noise-normalised residuals; a failed simulation gives large ones (the optimiser backs off).
    pub fn residuals(&self, trace: Option<&Trace>) -> DVector<f64> {
        let n = self.rows.len() * self.channels.len();
        let Some(tr) = trace else {
            return DVector::from_element(n, 1e4);
        };
        let mut r = Vec::with_capacity(n);
        for &(c, meas, sigma) in &self.channels {
            let model = tr.channel(c).expect("fit channels are traced");
            for k in self.rows.clone() {
                let d = meas[k] - model[k];
                r.push(if d.is_finite() { d / sigma } else { 0.0 });
            }
        }
        DVector::from_vec(r)
    }
}

/// A parameter value from the optimiser's coordinate.
pub fn to_value(p: &FitParameter, theta: f64) -> f64 {
    let u = 0.5 * (1.0 + theta.tanh());
    match p.scale {
        Scale::Linear => p.lo + u * (p.hi - p.lo),
        Scale::Log => (p.lo.ln() + u * (p.hi.ln() - p.lo.ln())).exp(),
    }
}

/// The optimiser's coordinate of a value (inside the range).
pub fn to_theta(p: &FitParameter, value: f64) -> f64 {
    let u = match p.scale {
        Scale::Linear => (value - p.lo) / (p.hi - p.lo),
        Scale::Log => (value.ln() - p.lo.ln()) / (p.hi.ln() - p.lo.ln()),
    };
    let u = u.clamp(1e-6, 1.0 - 1e-6);
    (2.0 * u - 1.0).atanh()
}

/// One fit problem: the base parameters and which of them are free.
pub struct Problem<'a> {
    pub objective: &'a Objective<'a>,
    pub base: Parameters,
    pub free: Vec<FitParameter>,
    theta: DVector<f64>,
    cache: RefCell<Option<(DVector<f64>, DVector<f64>)>>,
    pub simulations: RefCell<usize>,
}

impl<'a> Problem<'a> {
    pub fn new(
        objective: &'a Objective<'a>,
        base: Parameters,
        free: Vec<FitParameter>,
        start: &[f64],
    ) -> Self {
        let theta = DVector::from_iterator(
            free.len(),
            free.iter().zip(start).map(|(p, &v)| to_theta(p, v)),
        );
        Problem {
            objective,
            base,
            free,
            theta,
            cache: RefCell::new(None),
            simulations: RefCell::new(0),
        }
    }

    pub fn parameters_at(&self, theta: &DVector<f64>) -> Option<Parameters> {
        let mut p = self.base.clone();
        for (fp, &t) in self.free.iter().zip(theta.iter()) {
            p.set(fp.index, to_value(fp, t)).ok()?;
        }
        p.check_consistency().ok()?;
        Some(p)
    }

    pub fn values(&self) -> Vec<f64> {
        self.free
            .iter()
            .zip(self.theta.iter())
            .map(|(p, &t)| to_value(p, t))
            .collect()
    }

    fn residuals_at(&self, theta: &DVector<f64>) -> DVector<f64> {
        if let Some((t, r)) = self.cache.borrow().as_ref() {
            if t == theta {
                return r.clone();
            }
        }
        *self.simulations.borrow_mut() += 1;
        let trace = self
            .parameters_at(theta)
            .and_then(|p| replay(self.objective.rec, &p).ok());
        let r = self.objective.residuals(trace.as_ref());
        *self.cache.borrow_mut() = Some((theta.clone(), r.clone()));
        r
    }

    pub fn cost(&self) -> f64 {
        self.residuals_at(&self.theta).norm_squared()
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.theta = x.clone();
    }

    fn params(&self) -> DVector<f64> {
        self.theta.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        Some(self.residuals_at(&self.theta))
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let r0 = self.residuals_at(&self.theta);
        let mut j = DMatrix::zeros(r0.len(), self.theta.len());
        for c in 0..self.theta.len() {
            let mut t = self.theta.clone();
            let h = 1e-3 * (1.0 + t[c].abs());
            t[c] += h;
            let r = self.residuals_at(&t);
            j.set_column(c, &((r - &r0) / h));
        }
        // Leave the cache on the current point for the next residuals() call.
        let _ = self.residuals_at(&self.theta);
        Some(j)
    }
}

/// The fitted values, the weighted residual sum of squares and the simulations it took.
#[derive(Clone, Debug)]
pub struct FitResult {
    pub values: Vec<f64>,
    pub params: Parameters,
    pub rss: f64,
    pub simulations: usize,
}

/// Scans the start points (column-wise across the free parameters), then refines with LM.
pub fn fit(
    objective: &Objective,
    base: &Parameters,
    free: &[FitParameter],
    extra_starts: &[Vec<f64>],
) -> FitResult {
    // Column i of the scan: each parameter's i-th start point (its base value if it has none).
    let n_scan = free.iter().map(|p| p.scan.len()).max().unwrap_or(1).max(1);
    let mut starts: Vec<Vec<f64>> = (0..n_scan)
        .map(|i| {
            free.iter()
                .map(|p| match p.scan.len() {
                    0 => base.get(p.index).clamp(p.lo, p.hi),
                    m => p.scan[i.min(m - 1)],
                })
                .collect()
        })
        .collect();
    starts.extend(extra_starts.iter().cloned());
    let mut sims = 0;
    let mut best: Option<(f64, Vec<f64>)> = None;
    for s in &starts {
        let prob = Problem::new(objective, base.clone(), free.to_vec(), s);
        let c = prob.cost();
        sims += *prob.simulations.borrow();
        if best.as_ref().is_none_or(|b| c < b.0) {
            best = Some((c, s.clone()));
        }
    }
    let start = best.map(|b| b.1).unwrap_or_default();
    let prob = Problem::new(objective, base.clone(), free.to_vec(), &start);
    let (prob, _report) = LevenbergMarquardt::new()
        .with_patience(12)
        .with_xtol(1e-6)
        .with_ftol(1e-8)
        .minimize(prob);
    sims += *prob.simulations.borrow();
    let values = prob.values();
    let rss = prob.cost();
    let params = prob
        .parameters_at(&prob.params())
        .unwrap_or_else(|| base.clone());
    FitResult {
        values,
        params,
        rss,
        simulations: sims,
    }
}
