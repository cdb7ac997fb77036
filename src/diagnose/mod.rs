//! The diagnosis workflow (`hydrowave diagnose`): replay a rig recording through the nominal
//! model, localise where they disagree, name the missing physical effect from the vocabulary of
//! spec/measurement.md, fit it, and show the gap shrink.
//!
//! Decision rules, all relative to the measured noise (none of them knows the answer):
//! - `none` when the nominal model's residual, over every measured channel in units of that
//!   channel's noise, is below `NONE_RATIO`;
//! - a candidate is named when it lowers BIC by more than `BIC_MARGIN` on the training rows
//!   *and* lowers the noise-weighted residual of the held-out rows (the last third, not random
//!   samples) by at least `HELDOUT_GAIN`, and its main parameter is not at the "absent" end of
//!   its range; a second effect must add the same again on top of the first;
//! - `unexplained` when the final model still leaves more than `UNEXPLAINED_RATIO` x the noise.

pub mod effects;
pub mod fit;
pub mod recording;
pub mod regimes;
pub mod replay;
pub mod report;
pub mod synth;

use effects::{Effect, FitParameter, Scale, ALL};
use fit::{fit, Objective};
use rayon::prelude::*;
use recording::Recording;
use replay::{replay, Trace};

pub const NONE_RATIO: f64 = 1.5;
pub const UNEXPLAINED_RATIO: f64 = 1.5;
pub const BIC_MARGIN: f64 = 10.0;
pub const HELDOUT_GAIN: f64 = 0.2;

/// Position agreement over a set of rows.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Metrics {
    pub position_rms: f64,
    pub fit_percent: f64,
}

pub fn metrics(measured: &[f64], model: &[f64], rows: std::ops::Range<usize>) -> Metrics {
    let pairs: Vec<(f64, f64)> = rows
        .filter(|&k| measured[k].is_finite())
        .map(|k| (measured[k], model[k]))
        .collect();
    if pairs.is_empty() {
        return Metrics::default();
    }
    let n = pairs.len() as f64;
    let mean = pairs.iter().map(|p| p.0).sum::<f64>() / n;
    let err = pairs.iter().map(|p| (p.0 - p.1).powi(2)).sum::<f64>();
    let spread = pairs.iter().map(|p| (p.0 - mean).powi(2)).sum::<f64>();
    Metrics {
        position_rms: (err / n).sqrt(),
        fit_percent: 100.0 * (1.0 - (err / spread.max(1e-300)).sqrt()),
    }
}

#[derive(Clone, Debug)]
pub struct Candidate {
    pub effects: Vec<Effect>,
    pub values: Vec<(&'static str, f64)>,
    /// The sidecar's uncertain nominal parameters, refitted together with the effect.
    pub calibrated: Vec<(&'static str, f64)>,
    /// Whether the effect's main parameter came out at the "absent" end of its range.
    pub at_absent_bound: bool,
    pub position_rms: f64,
    pub heldout: Metrics,
    /// Noise-weighted residual sum of squares of every channel over the held-out rows.
    pub heldout_cost: f64,
    pub bic: f64,
    pub simulations: usize,
}

impl Candidate {
    pub fn name(&self) -> String {
        self.effects
            .iter()
            .map(|e| e.name())
            .collect::<Vec<_>>()
            .join("+")
    }
}

#[derive(Clone, Debug)]
pub struct Diagnosis {
    pub recording: String,
    pub rows: usize,
    pub train: std::ops::Range<usize>,
    pub heldout_rows: std::ops::Range<usize>,
    pub position_noise: f64,
    pub calibrated: Vec<(String, f64)>,
    pub baseline: Metrics,
    pub baseline_heldout: Metrics,
    pub baseline_bic: f64,
    /// The nominal model's residual over every measured channel, in units of each one's noise.
    pub noise_ratio: f64,
    pub final_metrics: Metrics,
    pub named: Vec<Effect>,
    pub fitted: Vec<(&'static str, f64)>,
    pub candidates: Vec<Candidate>,
    pub unexplained: bool,
    pub confusable: Vec<(Effect, Effect, &'static str)>,
    pub windows: Vec<(f64, f64, &'static str, f64)>,
    pub regimes_before: Vec<(&'static str, f64, usize)>,
    pub regimes_after: Vec<(&'static str, f64, usize)>,
    pub nominal: Trace,
    pub corrected: Trace,
    pub final_params: crate::model::Parameters,
    pub simulations: usize,
}

impl Diagnosis {
    /// The named effects, most important first, or "none".
    pub fn named_label(&self) -> String {
        if self.named.is_empty() {
            "none".to_string()
        } else {
            self.named
                .iter()
                .map(|e| e.name())
                .collect::<Vec<_>>()
                .join(", ")
        }
    }
}

#[derive(Debug)]
pub struct DiagnoseError(pub String);

impl std::fmt::Display for DiagnoseError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.0)
    }
}

impl std::error::Error for DiagnoseError {}

fn bic(rss: f64, n: usize, k: usize) -> f64 {
    let n = n as f64;
    n * (rss / n).max(1e-300).ln() + k as f64 * n.ln()
}

fn uncertain_parameters(rec: &Recording) -> Vec<FitParameter> {
    rec.uncertain
        .iter()
        .filter_map(|(name, lo, hi)| {
            let v = crate::model::params::variable_by_name(name)?;
            Some(FitParameter {
                index: v.index,
                lo: *lo,
                hi: *hi,
                scale: Scale::Linear,
                scan: &[],
            })
        })
        .collect()
}

/// Runs the whole workflow on a recording; `progress` is told each finished fit.
pub fn diagnose(
    rec: &Recording,
    progress: &(dyn Fn(&str) + Sync),
) -> Result<Diagnosis, DiagnoseError> {
    let n = rec.len();
    let train = 0..(2 * n / 3);
    let held = (2 * n / 3)..n;
    let measured = rec
        .channel("position")
        .expect("position is a required channel");
    let objective = Objective::new(rec, train.clone());
    let n_res = train.len() * objective.channels.len();
    let sim_err = |e: crate::simulator::SimError| {
        DiagnoseError(format!(
            "the nominal model cannot replay the recording: {e}"
        ))
    };

    // 1. Baseline: the nominal model, with the sidecar's uncertain parameters calibrated.
    let uncertain = uncertain_parameters(rec);
    let mut simulations = 0;
    let (base_params, calibrated) = if uncertain.is_empty() {
        (rec.params.clone(), vec![])
    } else {
        let mids: Vec<f64> = uncertain.iter().map(|p| 0.5 * (p.lo + p.hi)).collect();
        let lows: Vec<f64> = uncertain
            .iter()
            .map(|p| p.lo + 0.1 * (p.hi - p.lo))
            .collect();
        let highs: Vec<f64> = uncertain
            .iter()
            .map(|p| p.lo + 0.9 * (p.hi - p.lo))
            .collect();
        let f = fit(&objective, &rec.params, &uncertain, &[mids, lows, highs]);
        simulations += f.simulations;
        let cal = uncertain
            .iter()
            .zip(&f.values)
            .map(|(p, &v)| {
                (
                    crate::model::params::parameter_info(p.index)
                        .name
                        .to_string(),
                    v,
                )
            })
            .collect();
        (f.params, cal)
    };
    progress("baseline");
    let nominal = replay(rec, &base_params).map_err(sim_err)?;
    simulations += 1;
    let baseline = metrics(measured, &nominal.position, 0..n);
    let baseline_heldout = metrics(measured, &nominal.position, held.clone());
    let baseline_rss = objective.residuals(Some(&nominal)).norm_squared();
    let baseline_bic = bic(baseline_rss, n_res, uncertain.len());
    let held_objective = Objective::new(rec, held.clone());
    let baseline_heldout_cost = held_objective.residuals(Some(&nominal)).norm_squared();
    let noise = rec.noise("position");
    let v_cap = crate::model::Rig::new(base_params.clone())
        .map(|r| r.velocity_capacity_m_s())
        .unwrap_or(0.2);
    let windows = regimes::tag(rec, v_cap);
    let residual_before: Vec<f64> = measured
        .iter()
        .zip(&nominal.position)
        .map(|(m, s)| m - s)
        .collect();

    // 2. Every hypothesis, fitted in parallel: its parameters plus the freed nominal ones.
    let fit_candidate =
        |effects: &[Effect], start: &crate::model::Parameters| -> Option<Candidate> {
            let mut base = start.clone();
            let mut free = vec![];
            for e in effects {
                e.enable(&mut base).ok()?;
                free.extend(e.parameters());
            }
            free.extend(uncertain.iter().copied());
            // A pair starts from the first effect's fitted values (carried in `start`).
            let extra = if effects.len() > 1 {
                let first: Vec<usize> = effects[0].parameters().iter().map(|p| p.index).collect();
                vec![free
                    .iter()
                    .map(|p| {
                        if first.contains(&p.index) || p.scan.is_empty() {
                            start.get(p.index)
                        } else {
                            p.scan[p.scan.len() / 2]
                        }
                    })
                    .collect()]
            } else {
                vec![]
            };
            let f = fit(&objective, &base, &free, &extra);
            let trace = replay(rec, &f.params).ok()?;
            let k = free.len();
            let is_uncertain = |p: &FitParameter| uncertain.iter().any(|u| u.index == p.index);
            let name = |p: &FitParameter| crate::model::params::parameter_info(p.index).name;
            let values = free
                .iter()
                .zip(&f.values)
                .filter(|(p, _)| !is_uncertain(p))
                .map(|(p, &v)| (name(p), v))
                .collect();
            let calibrated = free
                .iter()
                .zip(&f.values)
                .filter(|(p, _)| is_uncertain(p))
                .map(|(p, &v)| (name(p), v))
                .collect();
            // The last effect's main parameter (its first) within a factor 2 of the range's low end
            // (or 2 % of a linear range) means the fit switched it off.
            let last = effects[effects.len() - 1].parameters()[0];
            let v_last = f.params.get(last.index);
            let at_absent_bound = match last.scale {
                Scale::Log => v_last < 2.0 * last.lo,
                Scale::Linear => v_last < last.lo + 0.02 * (last.hi - last.lo),
            };
            progress(
                &effects
                    .iter()
                    .map(|e| e.name())
                    .collect::<Vec<_>>()
                    .join("+"),
            );
            Some(Candidate {
                effects: effects.to_vec(),
                values,
                calibrated,
                at_absent_bound,
                position_rms: metrics(measured, &trace.position, 0..n).position_rms,
                heldout: metrics(measured, &trace.position, held.clone()),
                heldout_cost: held_objective.residuals(Some(&trace)).norm_squared(),
                bic: bic(f.rss, n_res, k),
                simulations: f.simulations + 1,
            })
        };
    let mut candidates: Vec<Candidate> = ALL
        .par_iter()
        .filter_map(|&e| fit_candidate(&[e], &base_params))
        .collect();
    simulations += candidates.iter().map(|c| c.simulations).sum::<usize>();
    candidates.sort_by(|a, b| a.bic.total_cmp(&b.bic));

    // 3. Name: the best candidate must beat the nominal model on BIC and on the held-out rows.
    let convincing = |c: &Candidate, than_bic: f64, than_heldout: f64| {
        !c.at_absent_bound
            && c.bic < than_bic - BIC_MARGIN
            && c.heldout_cost < (1.0 - HELDOUT_GAIN) * than_heldout
    };
    let mut named: Vec<Effect> = vec![];
    let mut best: Option<Candidate> = None;
    // Visible: the nominal model's residual, over every measured channel in units of its noise.
    let noise_ratio = (baseline_rss / n_res.max(1) as f64).sqrt();
    let visible = noise_ratio > NONE_RATIO;
    if visible {
        if let Some(c) = candidates
            .iter()
            .find(|c| convincing(c, baseline_bic, baseline_heldout_cost))
        {
            named = c.effects.clone();
            best = Some(c.clone());
        }
    }
    // A second effect, when the first leaves structure: refit both together.
    if let Some(first) = best.clone() {
        if first.position_rms > UNEXPLAINED_RATIO * noise {
            let mut start = base_params.clone();
            for &(name, v) in &first.values {
                let _ = start.set_by_name(name, v);
            }
            let _ = first.effects[0].enable(&mut start);
            let pairs: Vec<Candidate> = ALL
                .par_iter()
                .filter(|&&e| e != first.effects[0])
                .filter_map(|&e| fit_candidate(&[first.effects[0], e], &start))
                .collect();
            simulations += pairs.iter().map(|c| c.simulations).sum::<usize>();
            if let Some(c) = pairs
                .iter()
                .filter(|c| {
                    !c.at_absent_bound
                        && c.bic < first.bic - BIC_MARGIN
                        && c.heldout_cost < 0.9 * first.heldout_cost
                })
                .min_by(|a, b| a.bic.total_cmp(&b.bic))
            {
                // The single effect that won on BIC stays first: it explains the most.
                let order = c.effects.clone();
                named = order;
                best = Some(c.clone());
            }
            candidates.extend(pairs);
        }
    }

    // 4. Confusable pairs: another single effect that explains nearly as much.
    let mut confusable = vec![];
    if let Some(b) = &best {
        let gain = baseline_bic - b.bic;
        for c in candidates
            .iter()
            .filter(|c| c.effects.len() == 1 && c.effects[0] != b.effects[0])
        {
            if baseline_bic - c.bic > 0.5 * gain {
                if let Some(hint) = b.effects[0].confusable_with(c.effects[0]) {
                    confusable.push((b.effects[0], c.effects[0], hint));
                }
            }
        }
    }

    // 5. The corrected model over the whole recording.
    let mut final_params = base_params.clone();
    let mut fitted = vec![];
    if let Some(b) = &best {
        for e in &b.effects {
            e.enable(&mut final_params)
                .map_err(|e| DiagnoseError(e.to_string()))?;
        }
        for &(name, v) in &b.values {
            final_params
                .set_by_name(name, v)
                .map_err(|e| DiagnoseError(e.to_string()))?;
            fitted.push((name, v));
        }
        for &(name, v) in &b.calibrated {
            final_params
                .set_by_name(name, v)
                .map_err(|e| DiagnoseError(e.to_string()))?;
        }
        if b.effects.contains(&Effect::SupplyPressureDroop) {
            fitted.push(("supply.model", 1.0));
        }
    }
    let corrected = if best.is_some() {
        replay(rec, &final_params).map_err(sim_err)?
    } else {
        nominal.clone()
    };
    let final_metrics = metrics(measured, &corrected.position, 0..n);
    let residual_after: Vec<f64> = measured
        .iter()
        .zip(&corrected.position)
        .map(|(m, s)| m - s)
        .collect();
    let final_rss = Objective::new(rec, 0..n)
        .residuals(Some(&corrected))
        .norm_squared();
    let unexplained =
        visible && (final_rss / (n * objective.channels.len()) as f64).sqrt() > UNEXPLAINED_RATIO;
    let calibrated = match &best {
        Some(b) if !b.calibrated.is_empty() => b
            .calibrated
            .iter()
            .map(|(k, v)| (k.to_string(), *v))
            .collect(),
        _ => calibrated,
    };

    // 6. Where the nominal model stands out, worst first.
    let mut standout: Vec<(f64, f64, &'static str, f64)> = windows
        .iter()
        .filter_map(|w| {
            let seg: Vec<f64> = residual_before[w.start..w.end]
                .iter()
                .copied()
                .filter(|e| e.is_finite())
                .collect();
            let rms = (seg.iter().map(|e| e * e).sum::<f64>() / seg.len().max(1) as f64).sqrt();
            (rms > 2.0 * noise).then(|| {
                (
                    rec.time[w.start] - rec.time[0],
                    rec.time[w.end - 1] - rec.time[0],
                    w.regime,
                    rms,
                )
            })
        })
        .collect();
    standout.sort_by(|a, b| b.3.total_cmp(&a.3));
    standout.truncate(12);

    Ok(Diagnosis {
        recording: rec
            .csv
            .file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default(),
        rows: n,
        train,
        heldout_rows: held,
        position_noise: noise,
        calibrated,
        baseline,
        baseline_heldout,
        baseline_bic,
        noise_ratio,
        final_metrics,
        named,
        fitted,
        candidates,
        unexplained,
        confusable,
        windows: standout,
        regimes_before: regimes::rms_by_regime(&windows, &residual_before),
        regimes_after: regimes::rms_by_regime(&windows, &residual_after),
        nominal,
        corrected,
        final_params,
        simulations,
    })
}
