//! Fitting a hypothesis by simulation error: a coarse scan for a start, then Levenberg-Marquardt
//! (the `levenberg-marquardt` crate) on noise-weighted residuals of every measured channel of
//! every recording, then a 95 % interval from the curvature of the fit. Bounded parameters are
//! reached through a tanh map, so the optimiser works unconstrained.
//!
//! Memory is bounded by design: a fit only simulates each recording's analysis window (at most
//! `MAX_ANALYSIS_ROWS` rows), and keeps `CACHED_RESIDUALS` residual vectors and two Jacobians of
//! that size, the optimiser's and the last one taken (26 MB each for a fit of a long log at
//! 1 kHz: 40 000 training rows, five channels).

use crate::diagnose::evidence::bar::{
    out_of_reach, promised_reduction, Bar, Pace, HOPELESS_FROM_JACOBIAN,
};
use crate::diagnose::evidence::hypothesis::Hypothesis;
use crate::diagnose::evidence::replay::{replay_along, replay_by, replay_within, Jacobians, Trace};
use crate::effects::{Effect, FitParameter, Scale};
use crate::model::Parameters;
use crate::recording::Recording;
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Owned};
use rayon::prelude::*;
use std::cell::{Cell, RefCell};
use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};

/// Channels compared with the model, when the recording has them.
pub const FIT_CHANNELS: [&str; 5] = [
    "position",
    "pressure_a",
    "pressure_b",
    "supply_pressure",
    "spool_feedback",
];

/// Rows of one recording that fits see (the first ones; at 1 kHz, 60 s). Longer recordings are
/// still replayed whole for the baseline and final figures, once each.
pub const MAX_ANALYSIS_ROWS: usize = 60_000;

/// A fit coordinate beyond this sits at its bound (tanh(4) = 0.9993).
const PINNED_THETA: f64 = 4.0;

/// Model-form tolerance of the intervals, noise units RMS: the replay is not the rig (nor the
/// generator of a synthetic recording: another integrator, another tolerance), so values that
/// change the prediction by less than this are not told apart, however long the recording.
const MODEL_FORM: f64 = 0.05;

/// Finite-difference step of the Jacobian in fit coordinates: wide enough that the adaptive
/// integrator's own error (relative 1e-4) does not drown the derivative.
const FD_STEP: f64 = 1e-2;

/// A Jacobian of this many columns or more takes its columns along the base's steps: replaying
/// the base again costs one replay, and a column taken along about half of one (0.45-0.51 on
/// tier 2 rec07; `cargo bench --bench speed`, "a fit's Jacobian"), so two would gain nothing.
const ALONG_FROM_COLUMNS: usize = 3;

/// Function evaluations per free coordinate (plus one) a descent may take: the crate's
/// patience.
const PATIENCE: usize = 12;

/// The damping a polishing step tries, in turn, relative to the curvature's diagonal: the
/// first is nearly Gauss-Newton, the last nearly a short gradient step.
const POLISH_DAMPING: [f64; 3] = [1e-3, 1e-1, 1e1];

/// A training span longer than `COARSE_FROM_S` is fitted coarse to fine: its first
/// `COARSE_SPAN_S` choose the start and carry the descent, the whole span finishes it (a
/// polishing step per fit; a descent for the carried model, `finished`). 8 s is four periods
/// of a 0.5 Hz test signal and many of the loop's time constants: a shared tier
/// recording (20 s of training rows) is descended on its first 8 s. Shorter logs (every
/// synthetic suite recording) are fitted on all their rows at once.
pub const COARSE_SPAN_S: f64 = 8.0;
pub const COARSE_FROM_S: f64 = 12.0;

/// How far a carried model's finishing descent goes (`finished`): from a coarse optimum a few
/// steps take the values where every row puts them, and a relative drop in cost below
/// `FINISH_FTOL` moves them by far less than their intervals.
const FINISH_PATIENCE: usize = 4;
const FINISH_FTOL: f64 = 1e-4;

/// Starts lie within tanh(2.5) = 0.987 of the range's middle-to-bound distance.
const START_THETA: f64 = 2.5;

/// How far beyond its residual's robust spread (and the noise) a sample is an outlier.
const OUTLIER_SPREAD: f64 = 8.0;

/// Block length of the autocorrelation estimate, s.
const BLOCK_S: f64 = 0.25;
/// Residual vectors a fit keeps by their coordinates: the descent asks again for points it has
/// simulated (the start the scan chose, the best point after a rejected step, the optimum for
/// the interval), and each was a simulation.
const CACHED_RESIDUALS: usize = 16;
/// The shortest span a first screen ranks by (`Rows::TrainStart`), s: several periods of the
/// slowest test signals a lab runs (0.1-0.5 Hz) and many of the loop's time constants.
pub const SCREEN_START_MIN_S: f64 = 5.0;

#[derive(Clone, Debug)]
pub struct Channel<'a> {
    pub name: &'static str,
    pub measured: &'a [f64],
    pub noise: f64,
}

/// One recording as the fits see it: its analysis window, split into training rows and
/// held-out rows (the last third of the window, contiguous).
#[derive(Clone, Debug)]
pub struct Part<'a> {
    pub rec: &'a Recording,
    pub window: usize,
    pub train: Range<usize>,
    /// The first training rows, which a first screen ranks by (`Rows::TrainStart`).
    pub train_start: Range<usize>,
    pub held: Range<usize>,
    pub channels: Vec<Channel<'a>>,
    pub block_rows: usize,
}

/// Every recording of the rig, with the parameters the sidecar declares uncertain (calibrated
/// inside every hypothesis).
#[derive(Clone, Debug)]
pub struct Dataset<'a> {
    pub parts: Vec<Part<'a>>,
    pub uncertain: Vec<FitParameter>,
    /// Where every fit starts the uncertain parameters: the middle of their ranges (a start at the
    /// nominal calibration would carry its bias, often a bound, into every hypothesis).
    pub uncertain_start: Vec<f64>,
    /// Where the calibration of the nominal model left them (empty until it ran): every later
    /// fit also starts there, so that a hypothesis that contains the nominal model starts no
    /// worse than the baseline it is measured from.
    pub calibrated: Vec<f64>,
    /// Set from another thread to stop: every later simulation is refused, so the stages run
    /// out quickly and the caller reports the cancellation.
    pub cancel: Option<&'a AtomicBool>,
    /// How the fits' replays get their integrator's Jacobian: afresh at every step, except on a
    /// coarse window (`coarse`), whose optimum only starts the descent on every row.
    pub jacobians: Jacobians,
    /// A training span longer than this is fitted coarse to fine (`COARSE_FROM_S`; infinite:
    /// every fit descends on all its rows).
    pub coarse_from_s: f64,
}

/// Adds a channel's sum of squares `s` over `n` rows to its entry of `per` (a channel recorded
/// in several parts has one entry).
fn add_to_channel(per: &mut Vec<(&'static str, f64, usize)>, name: &'static str, s: f64, n: usize) {
    match per.iter_mut().find(|x| x.0 == name) {
        Some(x) => {
            x.1 += s;
            x.2 += n;
        }
        None => per.push((name, s, n)),
    }
}

/// Which rows a score is taken over.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rows {
    Train,
    /// The first half of the training rows, or all of them where half would last under
    /// `SCREEN_START_MIN_S`.
    TrainStart,
    Held,
    Window,
}

/// Modelled channels over each part's window.
pub type Prediction = Vec<Trace>;

/// Noise-weighted squared residuals: total and per channel name (mean over its rows).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Score {
    pub rss: f64,
    pub n: usize,
    /// (channel, mean squared residual in noise units, rows)
    pub per_channel: Vec<(&'static str, f64, usize)>,
}

impl Score {
    /// The largest per-channel RMS in noise units.
    pub fn max_ratio(&self) -> f64 {
        self.per_channel
            .iter()
            .map(|c| c.1.sqrt())
            .fold(0.0, f64::max)
    }

    /// The channel with the largest RMS in noise units, and that RMS.
    pub fn worst_channel(&self) -> (&'static str, f64) {
        self.per_channel
            .iter()
            .map(|c| (c.0, c.1.sqrt()))
            .fold(("position", 0.0), |a, b| if b.1 > a.1 { b } else { a })
    }

    pub fn channel_ms(&self, name: &str) -> f64 {
        self.per_channel
            .iter()
            .find(|c| c.0 == name)
            .map(|c| c.1)
            .unwrap_or(0.0)
    }
}

/// The end of the first rows of `rows` that lie within `span_s` of its first row's time.
fn end_within(time: &[f64], rows: Range<usize>, span_s: f64) -> usize {
    let t0 = time[rows.start];
    rows.start + time[rows].partition_point(|&t| t - t0 <= span_s)
}

fn part_rows(p: &Part, which: Rows) -> Range<usize> {
    match which {
        Rows::Train => p.train.clone(),
        Rows::TrainStart => p.train_start.clone(),
        Rows::Held => p.held.clone(),
        Rows::Window => 0..p.window,
    }
}

impl<'a> Dataset<'a> {
    pub fn new(recs: &'a [Recording]) -> Self {
        let parts = recs
            .iter()
            .map(|rec| {
                let window = rec.len().min(MAX_ANALYSIS_ROWS);
                let split = 2 * window / 3;
                let channels = FIT_CHANNELS
                    .iter()
                    .filter_map(|&c| {
                        rec.channel(c).map(|m| Channel {
                            name: c,
                            measured: m,
                            noise: rec.noise(c).max(1e-12),
                        })
                    })
                    .collect();
                let span = rec.time[window - 1] - rec.time[0];
                let block_rows = ((BLOCK_S / span * window as f64).round() as usize).max(8);
                let half = split / 2;
                // A long log's screen, like its coarse fits, sees its first `COARSE_SPAN_S`.
                let start_end = if rec.time[half] - rec.time[0] >= SCREEN_START_MIN_S {
                    half.min(end_within(&rec.time, 0..window, COARSE_SPAN_S))
                } else {
                    split
                };
                Part {
                    rec,
                    window,
                    train: 0..split,
                    train_start: 0..start_end,
                    held: split..window,
                    channels,
                    block_rows,
                }
            })
            .collect();
        let uncertain: Vec<FitParameter> =
            recs.first().map(uncertain_parameters).unwrap_or_default();
        let uncertain_start = uncertain.iter().map(|p| 0.5 * (p.lo + p.hi)).collect();
        Dataset {
            parts,
            uncertain,
            uncertain_start,
            calibrated: vec![],
            cancel: None,
            jacobians: Jacobians::EveryStep,
            coarse_from_s: COARSE_FROM_S,
        }
    }

    /// The same analysis of `recs` (the same recordings with other stated values): the
    /// calibration's start, the cancel flag and the replays' settings carried over.
    pub fn of_same<'b>(&self, recs: &'b [Recording]) -> Dataset<'b>
    where
        'a: 'b,
    {
        Dataset {
            calibrated: self.calibrated.clone(),
            cancel: self.cancel,
            jacobians: self.jacobians,
            coarse_from_s: self.coarse_from_s,
            ..Dataset::new(recs)
        }
    }

    /// Whether a training span lasts longer than `coarse_from_s`: the data is fitted coarse to
    /// fine (`coarse`).
    pub fn fitted_coarse(&self) -> bool {
        self.parts.iter().any(|p| {
            p.train
                .end
                .checked_sub(1)
                .map_or(0.0, |last| p.rec.time[last] - p.rec.time[p.train.start])
                > self.coarse_from_s
        })
    }

    /// The same data with each training span cut to its first `COARSE_SPAN_S` and replayed with
    /// kept Jacobians, when one lasts longer than `coarse_from_s` (else None: the data is fitted
    /// as it is).
    pub fn coarse(&self) -> Option<Dataset<'a>> {
        if !self.fitted_coarse() {
            return None;
        }
        let mut coarse = self.clone();
        coarse.jacobians = Jacobians::Kept;
        for p in &mut coarse.parts {
            let end = end_within(&p.rec.time, p.train.clone(), COARSE_SPAN_S);
            p.train = p.train.start..end.max(p.train.start + 1);
        }
        Some(coarse)
    }

    /// The same data with only the uncertain parameters at the positions `keep` accepts (the
    /// others held at their stated values).
    pub fn keeping_uncertain(&self, keep: impl Fn(usize) -> bool) -> Dataset<'a> {
        let pick = |v: &[f64]| -> Vec<f64> {
            v.iter()
                .enumerate()
                .filter(|(i, _)| keep(*i))
                .map(|(_, &x)| x)
                .collect()
        };
        Dataset {
            uncertain: (0..self.uncertain.len())
                .filter(|&i| keep(i))
                .map(|i| self.uncertain[i])
                .collect(),
            uncertain_start: pick(&self.uncertain_start),
            calibrated: pick(&self.calibrated),
            ..self.clone()
        }
    }

    /// Whether the caller asked to stop.
    pub fn cancelled(&self) -> bool {
        self.cancel.is_some_and(|c| c.load(Ordering::Relaxed))
    }

    /// Indices of the uncertain parameters.
    pub fn uncertain_indices(&self) -> Vec<usize> {
        self.uncertain.iter().map(|p| p.index).collect()
    }

    /// The free parameters of `h`: its own, then the uncertain nominal ones.
    pub fn free(&self, h: &Hypothesis) -> Vec<FitParameter> {
        let mut free = h.free(&self.parts[0].rec.params);
        free.extend(self.uncertain.iter().copied());
        free
    }

    /// The vocabulary's effects a hypothesis can add: those whose parameters the sidecar has not
    /// all declared uncertain (a declared one is calibrated in every hypothesis already, the
    /// nominal model included, so the effect would add nothing to it).
    pub fn open_effects(&self) -> Vec<Effect> {
        let declared = self.uncertain_indices();
        crate::effects::ALL
            .iter()
            .copied()
            .filter(|e| !e.parameters().iter().all(|p| declared.contains(&p.index)))
            .collect()
    }

    /// Simulates each part's window with `h` at `values`; None if a parameter set is refused or
    /// the model fails.
    pub fn predict(
        &self,
        h: &Hypothesis,
        free: &[FitParameter],
        values: &[f64],
    ) -> Option<Prediction> {
        self.predict_rows(h, free, values, Rows::Window)
    }

    /// As `predict`, simulating only as far as `which` rows reach (a fit needs the training
    /// rows only: a third less integration per iteration).
    pub fn predict_rows(
        &self,
        h: &Hypothesis,
        free: &[FitParameter],
        values: &[f64],
        which: Rows,
    ) -> Option<Prediction> {
        let m = ModelAt {
            hypothesis: h,
            free,
            values,
        };
        self.predict_rows_by(m, which, self.jacobians, None)
    }

    /// `predict_rows` replayed with `jacobians`; where `work` is given, part i's replay refused
    /// beyond `work[i]` integrator steps (`replay::replay_within`).
    fn predict_rows_by(
        &self,
        m: ModelAt,
        which: Rows,
        jacobians: Jacobians,
        work: Option<&[u64]>,
    ) -> Option<Prediction> {
        if self.cancelled() {
            return None;
        }
        self.parts
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let params = m.parameters(&p.rec.params)?;
                let rows = part_rows(p, which).end;
                match work {
                    None => replay_by(p.rec, &params, rows, jacobians).ok(),
                    Some(w) => replay_within(p.rec, &params, rows, jacobians, *w.get(i)?).ok(),
                }
            })
            .collect()
    }

    /// The integrator steps each part's replay in `pred` took per row it replayed, times `ratio`,
    /// over `which` rows: the work bound of a replay that is to be a small change of it (none
    /// where `pred` does not say its work).
    pub fn work_bound(&self, pred: &Prediction, which: Rows, ratio: f64) -> Vec<u64> {
        self.parts
            .iter()
            .zip(pred)
            .map(|(p, trace)| {
                if trace.work == 0 {
                    return u64::MAX;
                }
                let per_row = trace.work as f64 / trace.position.len().max(1) as f64;
                (ratio * per_row * part_rows(p, which).end as f64).ceil() as u64
            })
            .collect()
    }

    /// `predict_rows` of `lead` and of each of `others` replayed with `jacobians`, the others'
    /// replays taken along the lead's integration steps (`replay::replay_along`): None where
    /// the lead fails, and an other None where it is refused or could not be taken along (the
    /// caller replays it alone).
    fn predict_along(
        &self,
        lead: ModelAt,
        others: &[ModelAt],
        which: Rows,
        jacobians: Jacobians,
    ) -> Option<(Prediction, Vec<Option<Prediction>>)> {
        if self.cancelled() {
            return None;
        }
        let mut leading = Vec::with_capacity(self.parts.len());
        let mut followed: Vec<Option<Prediction>> = vec![Some(vec![]); others.len()];
        for p in &self.parts {
            let params = lead.parameters(&p.rec.params)?;
            let other_params: Vec<Option<Parameters>> =
                others.iter().map(|m| m.parameters(&p.rec.params)).collect();
            let refused = other_params.iter().map(Option::is_none);
            let refs: Vec<&Parameters> = other_params.iter().flatten().collect();
            let rows = part_rows(p, which).end;
            let (trace, mut traces) = replay_along(p.rec, &params, &refs, rows, jacobians).ok()?;
            leading.push(trace);
            let mut along = traces.drain(..);
            for (slot, refused) in followed.iter_mut().zip(refused) {
                let trace = if refused {
                    None
                } else {
                    along.next().flatten()
                };
                match (slot.as_mut(), trace) {
                    (Some(pred), Some(tr)) => pred.push(tr),
                    _ => *slot = None,
                }
            }
        }
        Some((leading, followed))
    }

    /// `replayed_residuals` of `lead` and of each of `others`, the others taken along the
    /// lead's steps (`predict_along`); an other's None where it was not (replay it alone).
    pub fn replayed_residuals_along(
        &self,
        lead: ModelAt,
        others: &[ModelAt],
        which: Rows,
        jacobians: Jacobians,
    ) -> Option<ResidualsAlong> {
        let (leading, followed) = self.predict_along(lead, others, which, jacobians)?;
        let residuals = |p: &Prediction| self.residuals(Some(p), which);
        let followed = followed.iter().map(|p| p.as_ref().map(residuals)).collect();
        Some((residuals(&leading), followed))
    }

    /// The noise-normalised training residuals of `m` (a failed replay's are large).
    fn train_residuals(&self, m: ModelAt) -> DVector<f64> {
        let pred = self.predict_rows(m.hypothesis, m.free, m.values, Rows::Train);
        self.residuals(pred.as_ref(), Rows::Train)
    }

    /// The residuals over `which` rows of `h` at `values` replayed with `jacobians`: a screen
    /// differences two of these, a probe's and its base's replayed alike. None when the replay
    /// fails (a difference with a failed one measures nothing).
    pub fn replayed_residuals(
        &self,
        h: &Hypothesis,
        free: &[FitParameter],
        values: &[f64],
        which: Rows,
        jacobians: Jacobians,
    ) -> Option<DVector<f64>> {
        let m = ModelAt {
            hypothesis: h,
            free,
            values,
        };
        let pred = self.predict_rows_by(m, which, jacobians, None)?;
        Some(self.residuals(Some(&pred), which))
    }

    /// `replayed_residuals` of `m`, None where part i's replay takes more than `work[i]`
    /// integrator steps (`work_bound`).
    pub fn replayed_residuals_within(
        &self,
        m: ModelAt,
        which: Rows,
        jacobians: Jacobians,
        work: &[u64],
    ) -> Option<DVector<f64>> {
        let pred = self.predict_rows_by(m, which, jacobians, Some(work))?;
        Some(self.residuals(Some(&pred), which))
    }

    /// Noise-normalised residuals over `which` rows; a failed simulation gives large ones.
    pub fn residuals(&self, pred: Option<&Prediction>, which: Rows) -> DVector<f64> {
        let n: usize = self
            .parts
            .iter()
            .map(|p| part_rows(p, which).len() * p.channels.len())
            .sum();
        let Some(pred) = pred else {
            return DVector::from_element(n, 1e4);
        };
        let mut r = Vec::with_capacity(n);
        for (p, tr) in self.parts.iter().zip(pred) {
            for c in &p.channels {
                let model = tr.channel(c.name).expect("fit channels are traced");
                for k in part_rows(p, which) {
                    let d = (c.measured[k] - model[k]) / c.noise;
                    r.push(if d.is_finite() { d } else { 0.0 });
                }
            }
        }
        DVector::from_vec(r)
    }

    /// Rows of each part's window (per channel, in `parts` and `channels` order) where `pred`'s
    /// residual is an outlier against the residual's own robust spread: beyond `OUTLIER_SPREAD`
    /// robust standard deviations and the same many noise standard deviations. DAQ spikes the
    /// screen missed look like that; a missing effect, spread over many rows, does not.
    pub fn outliers(&self, pred: &Prediction) -> Vec<Vec<bool>> {
        let mut mask = vec![];
        for (p, tr) in self.parts.iter().zip(pred) {
            for c in &p.channels {
                let model = tr.channel(c.name).expect("fit channels are traced");
                let r: Vec<f64> = (0..p.window)
                    .map(|k| (c.measured[k] - model[k]) / c.noise)
                    .collect();
                let mut a: Vec<f64> = r
                    .iter()
                    .filter(|x| x.is_finite())
                    .map(|x| x.abs())
                    .collect();
                a.sort_by(|x, y| x.total_cmp(y));
                let spread = (1.4826 * a.get(a.len() / 2).copied().unwrap_or(1.0)).max(1.0);
                mask.push(
                    r.iter()
                        .map(|x| x.abs() > OUTLIER_SPREAD * spread)
                        .collect(),
                );
            }
        }
        mask
    }

    /// Per-channel mean squared residuals of `pred` over the windows, the rows of `mask` left
    /// out (as `outliers` gives it).
    pub fn masked_ms(&self, pred: &Prediction, mask: &[Vec<bool>]) -> Vec<(&'static str, f64)> {
        let mut per: Vec<(&'static str, f64, usize)> = vec![];
        let mut m = mask.iter();
        for (p, tr) in self.parts.iter().zip(pred) {
            for c in &p.channels {
                let out = m.next().map(|v| v.as_slice()).unwrap_or(&[]);
                let model = tr.channel(c.name).expect("fit channels are traced");
                let (mut s, mut n) = (0.0, 0usize);
                let rows = c.measured.iter().zip(model).take(p.window).enumerate();
                for (k, (y, m)) in rows {
                    let d = (y - m) / c.noise;
                    if d.is_finite() && !out.get(k).copied().unwrap_or(false) {
                        s += d * d;
                        n += 1;
                    }
                }
                add_to_channel(&mut per, c.name, s, n);
            }
        }
        per.into_iter()
            .map(|(name, s, n)| (name, s / n.max(1) as f64))
            .collect()
    }

    /// The score of a prediction over `which` rows (missing samples left out).
    pub fn score(&self, pred: &Prediction, which: Rows) -> Score {
        let mut per: Vec<(&'static str, f64, usize)> = vec![];
        for (p, tr) in self.parts.iter().zip(pred) {
            for c in &p.channels {
                let model = tr.channel(c.name).expect("fit channels are traced");
                let (mut s, mut n) = (0.0, 0usize);
                for k in part_rows(p, which) {
                    let d = (c.measured[k] - model[k]) / c.noise;
                    if d.is_finite() {
                        s += d * d;
                        n += 1;
                    }
                }
                add_to_channel(&mut per, c.name, s, n);
            }
        }
        let rss = per.iter().map(|x| x.1).sum();
        let n = per.iter().map(|x| x.2).sum();
        for x in per.iter_mut() {
            x.1 /= x.2.max(1) as f64;
        }
        Score {
            rss,
            n,
            per_channel: per,
        }
    }

    /// max over channels of the RMS difference of two predictions in noise units, over the
    /// windows: how visibly two hypotheses differ on this data.
    pub fn difference(&self, a: &Prediction, b: &Prediction) -> f64 {
        let mut worst: f64 = 0.0;
        for (p, (ta, tb)) in self.parts.iter().zip(a.iter().zip(b)) {
            for c in &p.channels {
                let (xa, xb) = (
                    ta.channel(c.name).expect("traced"),
                    tb.channel(c.name).expect("traced"),
                );
                let (mut s, mut n) = (0.0, 0usize);
                for k in 0..p.window {
                    if c.measured[k].is_finite() {
                        s += ((xa[k] - xb[k]) / c.noise).powi(2);
                        n += 1;
                    }
                }
                worst = worst.max((s / n.max(1) as f64).sqrt());
            }
        }
        worst
    }

    /// Variance inflation of a sum of residuals by their autocorrelation (batch means over
    /// blocks of `BLOCK_S`), the largest over channels, at least 1: n / tau rows carry
    /// independent information.
    pub fn autocorrelation_time(&self, residual: &DVector<f64>) -> f64 {
        let mut tau: f64 = 1.0;
        let mut offset = 0;
        for p in &self.parts {
            let rows = p.train.len();
            for _ in &p.channels {
                let r = &residual.as_slice()[offset..offset + rows];
                offset += rows;
                tau = tau.max(batch_inflation(r, p.block_rows));
            }
        }
        tau
    }

    /// Analysed rows (of all parts): what the probabilities are taken over.
    pub fn window_rows(&self) -> usize {
        self.parts.iter().map(|p| p.window).sum()
    }

    /// Training rows (of all parts), the count BIC is taken over.
    pub fn train_rows(&self) -> usize {
        self.parts.iter().map(|p| p.train.len()).sum()
    }
}

fn batch_inflation(r: &[f64], block: usize) -> f64 {
    let nb = r.len() / block;
    if nb < 4 {
        return 1.0;
    }
    let n = (nb * block) as f64;
    let mean = r[..nb * block].iter().sum::<f64>() / n;
    let var = r[..nb * block]
        .iter()
        .map(|x| (x - mean).powi(2))
        .sum::<f64>()
        / n;
    if var <= 0.0 {
        return 1.0;
    }
    let sums: Vec<f64> = r
        .chunks_exact(block)
        .map(|c| c.iter().map(|x| x - mean).sum::<f64>())
        .collect();
    let var_sums = sums.iter().map(|s| s * s).sum::<f64>() / nb as f64;
    (var_sums / (block as f64 * var)).max(1.0)
}

fn uncertain_parameters(rec: &Recording) -> Vec<FitParameter> {
    rec.uncertain
        .iter()
        .filter_map(|(name, lo, hi)| {
            let v = crate::model::params::variable_by_name(name)?;
            Some(FitParameter::new(v.index, *lo, *hi, Scale::Linear, &[]))
        })
        .collect()
}

/// The rig's parameters under `h` with its free parameters at `values`.
pub fn apply(
    h: &Hypothesis,
    free: &[FitParameter],
    values: &[f64],
    base: &Parameters,
) -> Option<Parameters> {
    let mut p = base.clone();
    h.enable(&mut p)?;
    for (fp, &v) in free.iter().zip(values) {
        let value = fp.parameter_value(&p, v);
        p.set(fp.index, value).ok()?;
    }
    p.check_consistency().ok()?;
    Some(p)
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

/// The residuals of a replay and, where taken along its steps, of each replay beside it.
pub type ResidualsAlong = (DVector<f64>, Vec<Option<DVector<f64>>>);

/// One model of a replay taken along another's: a hypothesis with its free parameters at values.
#[derive(Clone, Copy, Debug)]
pub struct ModelAt<'m> {
    pub hypothesis: &'m Hypothesis,
    pub free: &'m [FitParameter],
    pub values: &'m [f64],
}

impl ModelAt<'_> {
    /// The rig's parameters of this member on a recording stated as `base` (`apply`).
    fn parameters(&self, base: &Parameters) -> Option<Parameters> {
        apply(self.hypothesis, self.free, self.values, base)
    }
}

/// One fit problem: a hypothesis and its free coordinates.
struct Problem<'a> {
    data: &'a Dataset<'a>,
    hypothesis: &'a Hypothesis,
    free: &'a [FitParameter],
    theta: DVector<f64>,
    cache: RefCell<Vec<(DVector<f64>, DVector<f64>)>>,
    simulations: RefCell<usize>,
    ceiling: Option<f64>,
    /// The last Jacobian the descent took, and where: the interval's, when it ended there.
    last_jacobian: RefCell<Option<(DVector<f64>, DMatrix<f64>)>>,
    jacobians: Cell<usize>,
    given_up: Cell<bool>,
    pace: Cell<Pace>,
}

impl<'a> Problem<'a> {
    fn new(
        data: &'a Dataset<'a>,
        hypothesis: &'a Hypothesis,
        free: &'a [FitParameter],
        start: &[f64],
    ) -> Self {
        let theta = DVector::from_iterator(
            free.len(),
            // A start at a bound would have no slope to leave it by.
            free.iter()
                .zip(start)
                .map(|(p, &v)| to_theta(p, v).clamp(-START_THETA, START_THETA)),
        );
        Problem {
            data,
            hypothesis,
            free,
            theta,
            cache: RefCell::new(Vec::new()),
            simulations: RefCell::new(0),
            ceiling: None,
            last_jacobian: RefCell::new(None),
            jacobians: Cell::new(0),
            given_up: Cell::new(false),
            pace: Cell::new(Pace::default()),
        }
    }

    /// This descent with `bar`'s training cost on its own rows as its ceiling.
    fn below(mut self, bar: Option<Bar>) -> Self {
        self.ceiling = bar.map(|b| {
            let against = self.data.residuals(Some(b.against), Rows::Train);
            b.ratio * against.norm_squared()
        });
        self
    }

    /// Whether the descent goes on from `theta`, where its Jacobian is `j` (`evidence::bar`):
    /// not once its pace ends it, nor once its bar is out of reach (then `given_up` is set).
    fn goes_on(&self, theta: &DVector<f64>, j: &DMatrix<f64>) -> bool {
        self.jacobians.set(self.jacobians.get() + 1);
        let r = self.residuals_at(theta);
        let (cost, promised) = (r.norm_squared(), promised_reduction(j, &r));
        let hopeless = self.ceiling.is_some_and(|c| {
            self.jacobians.get() >= HOPELESS_FROM_JACOBIAN && out_of_reach(c, cost, promised)
        });
        self.given_up.set(hopeless);
        let pace = self.pace.get().next(cost, promised, r.len());
        self.pace.set(pace);
        !hopeless && !pace.ends()
    }

    /// The Jacobian at `theta`: the descent's last, when taken there.
    fn jacobian_kept(&self, theta: &DVector<f64>) -> DMatrix<f64> {
        match &*self.last_jacobian.borrow() {
            Some((at, j)) if at == theta => j.clone(),
            _ => self.jacobian_at(theta),
        }
    }

    fn values_at(&self, theta: &DVector<f64>) -> Vec<f64> {
        self.free
            .iter()
            .zip(theta.iter())
            .map(|(p, &t)| to_value(p, t))
            .collect()
    }

    fn cached(&self, theta: &DVector<f64>) -> Option<DVector<f64>> {
        let cache = self.cache.borrow();
        cache
            .iter()
            .find(|(t, _)| t == theta)
            .map(|(_, r)| r.clone())
    }

    fn residuals_at(&self, theta: &DVector<f64>) -> DVector<f64> {
        if let Some(r) = self.cached(theta) {
            return r;
        }
        let r = self
            .data
            .train_residuals(self.model_at(&self.values_at(theta)));
        self.remember(theta, &r);
        r
    }

    /// Counts a replay at `theta` with residuals `r`, kept for the descent's next asks.
    fn remember(&self, theta: &DVector<f64>, r: &DVector<f64>) {
        *self.simulations.borrow_mut() += 1;
        let mut cache = self.cache.borrow_mut();
        if cache.len() == CACHED_RESIDUALS {
            cache.remove(0);
        }
        cache.push((theta.clone(), r.clone()));
    }

    fn model_at<'v>(&'v self, values: &'v [f64]) -> ModelAt<'v> {
        ModelAt {
            hypothesis: self.hypothesis,
            free: self.free,
            values,
        }
    }

    fn cost(&self) -> f64 {
        self.residuals_at(&self.theta).norm_squared()
    }

    /// Forward differences, each coordinate's replay taken along the base's integration steps
    /// where there are enough of them to pay for replaying the base once more
    /// (`ALONG_FROM_COLUMNS`); the columns that could not be taken along are replayed alone,
    /// side by side.
    fn jacobian_at(&self, theta: &DVector<f64>) -> DMatrix<f64> {
        let steps: Vec<(DVector<f64>, f64)> = (0..theta.len())
            .map(|c| {
                let mut t = theta.clone();
                let h = FD_STEP * (1.0 + t[c].abs());
                t[c] += h;
                (t, h)
            })
            .collect();
        let along = (theta.len() >= ALONG_FROM_COLUMNS)
            .then(|| self.residuals_along(theta, &steps))
            .flatten();
        let (r0, mut followed) = match along {
            Some((r0, followed)) => (r0, followed),
            None => (self.residuals_at(theta), vec![None; steps.len()]),
        };
        for (c, (t, _)) in steps.iter().enumerate() {
            if followed[c].is_none() {
                followed[c] = self.cached(t);
            }
        }
        let alone: Vec<(usize, Vec<f64>)> = (0..steps.len())
            .filter(|&c| followed[c].is_none())
            .map(|c| (c, self.values_at(&steps[c].0)))
            .collect();
        let (data, hypothesis, free) = (self.data, self.hypothesis, self.free);
        let replayed: Vec<DVector<f64>> = alone
            .par_iter()
            .map(|(_, values)| {
                data.train_residuals(ModelAt {
                    hypothesis,
                    free,
                    values,
                })
            })
            .collect();
        for ((c, _), r) in alone.iter().zip(replayed) {
            self.remember(&steps[*c].0, &r);
            followed[*c] = Some(r);
        }
        let mut j = DMatrix::zeros(r0.len(), theta.len());
        for (c, r) in followed.iter().enumerate() {
            if let Some(r) = r {
                j.set_column(c, &((r - &r0) / steps[c].1));
            }
        }
        j
    }

    /// The residuals at `theta` and, where taken along its steps, at each of `steps`' points:
    /// in `cohorts()` groups side by side, each led by its own replay of `theta` (a follower's
    /// replay is its own whichever group it is in, so the split changes no number).
    fn residuals_along(
        &self,
        theta: &DVector<f64>,
        steps: &[(DVector<f64>, f64)],
    ) -> Option<ResidualsAlong> {
        let values: Vec<Vec<f64>> = steps.iter().map(|(t, _)| self.values_at(t)).collect();
        let at = self.values_at(theta);
        let others: Vec<ModelAt> = values.iter().map(|v| self.model_at(v)).collect();
        let per_group = others.len().div_ceil(cohorts());
        let (data, lead) = (self.data, self.model_at(&at));
        let groups: Vec<Option<ResidualsAlong>> = others
            .par_chunks(per_group.max(1))
            .map(|group| data.replayed_residuals_along(lead, group, Rows::Train, data.jacobians))
            .collect();
        let mut r0 = None;
        let mut followed = Vec::with_capacity(others.len());
        for g in groups {
            let (lead, mut group) = g?;
            r0.get_or_insert(lead);
            followed.append(&mut group);
        }
        *self.simulations.borrow_mut() += 1 + followed.iter().flatten().count();
        Some((r0?, followed))
    }
}

/// How many groups a Jacobian's columns taken along are split into: two where the fit runs
/// on the diagnosis's own thread (a stage of one fit, the settling of the final model: the
/// other core would idle), one inside a parallel stage, whose other fits keep the cores busy
/// and where a second group's leader would only be a replay more.
fn cohorts() -> usize {
    if rayon::current_thread_index().is_none() {
        2
    } else {
        1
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
        let j = self.jacobian_at(&self.theta);
        *self.last_jacobian.borrow_mut() = Some((self.theta.clone(), j.clone()));
        self.goes_on(&self.theta, &j).then_some(j)
    }
}

/// A fitted hypothesis with its evidence on the data.
#[derive(Clone, Debug)]
pub struct Fitted {
    pub hypothesis: Hypothesis,
    pub free: Vec<FitParameter>,
    /// Coordinate values of `free` (a ratio for ratio parameters).
    pub values: Vec<f64>,
    /// 95 % interval of each coordinate.
    pub ci95: Vec<(f64, f64)>,
    /// Parameter values of the rig (first recording), for reports and the corrected FMU.
    pub params: Parameters,
    pub train: Score,
    pub held: Score,
    pub window: Score,
    pub bic: f64,
    pub k: usize,
    /// Autocorrelation time of its training residuals (variance inflation, >= 1).
    pub tau: f64,
    pub prediction: Prediction,
    pub simulations: usize,
}

/// A fitted parameter that ended at the edge of its range.
#[derive(Clone, Debug, PartialEq)]
pub struct BoundReached {
    pub index: usize,
    pub lower: bool,
    /// The range of the parameter's value.
    pub range: (f64, f64),
}

impl Fitted {
    pub fn label(&self) -> String {
        self.hypothesis.label()
    }

    /// The fitted value of free parameter `index`, if it is one of this fit's.
    pub fn value_of(&self, index: usize) -> Option<f64> {
        let k = self.free.iter().position(|p| p.index == index)?;
        Some(self.values[k])
    }

    /// The effect's main parameter came out at the "absent" end of its range (within a factor 2
    /// of a log range's end or 2 % of a linear one): the fit switched it off.
    pub fn at_absent_bound(&self) -> bool {
        let Some(last) = self.hypothesis.effects().last() else {
            return false;
        };
        let main = last.parameters_on(&self.params)[0];
        let v = self.params.get(main.index);
        match (main.scale, last.absent_at_high()) {
            (Scale::Log, false) => v < 2.0 * main.lo,
            (Scale::Log, true) => v > 0.5 * main.hi,
            (Scale::Linear, false) => v < main.lo + 0.02 * (main.hi - main.lo),
            (Scale::Linear, true) => v > main.hi - 0.02 * (main.hi - main.lo),
        }
    }

    /// Whether the fitted parameter `index` ended at either end of its range.
    pub fn at_either_bound(&self, index: usize) -> bool {
        self.free
            .iter()
            .zip(&self.values)
            .any(|(p, &v)| p.index == index && to_theta(p, v).abs() > PINNED_THETA)
    }

    /// Whether the 95 % interval of the fitted parameter `index` reaches an end of its range:
    /// the data cannot tell its value from that end (a value near it, whose interval the
    /// range cuts off).
    pub fn interval_reaches_an_end(&self, index: usize) -> bool {
        self.free.iter().zip(&self.ci95).any(|(p, &(lo, hi))| {
            let margin = 1e-3 * (p.hi - p.lo);
            p.index == index && p.ratio_to.is_none() && (lo <= p.lo + margin || hi >= p.hi - margin)
        })
    }

    /// Whether the data leaves the free parameter `index` undetermined: its 95 % interval
    /// covers `UNDETERMINED_SHARE` of its range or more (in the range's own scale), so any
    /// value in the range fits about as well and none is a calibration.
    pub fn undetermined(&self, index: usize) -> bool {
        self.free.iter().zip(&self.ci95).any(|(p, &(lo, hi))| {
            let share = |v: f64| match p.scale {
                Scale::Linear => (v - p.lo) / (p.hi - p.lo),
                Scale::Log => (v.ln() - p.lo.ln()) / (p.hi.ln() - p.lo.ln()),
            };
            p.index == index && share(hi) - share(lo) >= UNDETERMINED_SHARE
        })
    }

    /// Whether the 95 % interval of the fitted parameter `index` contains zero: the data cannot
    /// tell the term it scales from no term at all.
    pub fn interval_contains_zero(&self, index: usize) -> bool {
        self.parameter_values()
            .iter()
            .any(|&(i, _, (lo, hi))| i == index && lo <= 0.0 && hi >= 0.0)
    }

    /// Whether effect `e`'s main parameter ended at the end of its range where the effect is
    /// absent: the fit took the effect away.
    fn fitted_away(&self, e: Effect) -> bool {
        let main = e.parameters()[0].index;
        self.free.iter().zip(&self.values).any(|(p, &v)| {
            let theta = to_theta(p, v);
            let absent = if e.absent_at_high() {
                theta > 0.0
            } else {
                theta < 0.0
            };
            p.index == main && theta.abs() > PINNED_THETA && absent
        })
    }

    /// The free parameters at a bound the data, not the physics, set: a declared value or a
    /// suspect's at either end, an effect's own at the end where the effect is strongest (its
    /// other end is the effect switched off, and a ratio's lower end is a physical limit), but
    /// not the shape of an effect the fit took away (`fitted_away`): on tier 1 rec06 of the
    /// independent recordings (a dead time alone) the pair with Coulomb friction ended at 1 N
    /// with its static ratio at the top, which made the pair count for `other`.
    pub fn bounds_reached(&self, uncertain: &[usize]) -> Vec<BoundReached> {
        let suspect = match self.hypothesis {
            Hypothesis::Suspect(i) | Hypothesis::Corrected(i, _) => Some(i),
            _ => None,
        };
        let effects = self.hypothesis.effects();
        let away: Vec<Effect> = effects
            .iter()
            .copied()
            .filter(|&e| self.fitted_away(e))
            .collect();
        let shape_of_away = |i: usize| {
            away.iter()
                .any(|e| e.parameters()[1..].iter().any(|q| q.index == i))
        };
        self.free
            .iter()
            .zip(&self.values)
            .filter_map(|(p, &v)| {
                let theta = to_theta(p, v);
                if theta.abs() <= PINNED_THETA {
                    return None;
                }
                let lower = theta < 0.0;
                let either = uncertain.contains(&p.index) || suspect == Some(p.index);
                let strong_end_is_low = effects
                    .iter()
                    .any(|e| e.absent_at_high() && e.parameters()[0].index == p.index);
                let counts = either || (lower == strong_end_is_low && !shape_of_away(p.index));
                let scale = p.parameter_value(&self.params, 1.0);
                let range = match p.ratio_to {
                    Some(_) => (p.lo * scale, p.hi * scale),
                    None => (p.lo, p.hi),
                };
                counts.then_some(BoundReached {
                    index: p.index,
                    lower,
                    range,
                })
            })
            .collect()
    }

    /// (parameter index, value, ci95 of the value) of every free parameter.
    pub fn parameter_values(&self) -> Vec<(usize, f64, (f64, f64))> {
        self.free
            .iter()
            .zip(self.values.iter().zip(&self.ci95))
            .map(|(fp, (&v, &(lo, hi)))| {
                let scale = fp.parameter_value(&self.params, 1.0);
                match fp.ratio_to {
                    Some(_) => (fp.index, v * scale, (lo * scale, hi * scale)),
                    None => (fp.index, v, (lo, hi)),
                }
            })
            .collect()
    }
}

fn bic(rss: f64, n: usize, k: usize) -> f64 {
    let n = n as f64;
    n * (rss / n).max(1e-300).ln() + k as f64 * n.ln()
}

/// The start points: column i of the scan takes each parameter's i-th point (or its current
/// value), with the uncertain parameters at the middle of their ranges and, once the nominal
/// model is calibrated, again at its values; plus the caller's.
fn start_points(
    data: &Dataset,
    free: &[FitParameter],
    base: &Parameters,
    extra: &[Vec<f64>],
) -> Vec<Vec<f64>> {
    let n_scan = free.iter().map(|p| p.scan.len()).max().unwrap_or(1).max(1);
    let mut sets = vec![&data.uncertain_start];
    if !data.calibrated.is_empty() && !data.uncertain.is_empty() {
        sets.push(&data.calibrated);
    }
    let start_of = |p: &FitParameter, set: &[f64]| {
        match data.uncertain.iter().position(|u| u.index == p.index) {
            Some(u) => set[u],
            // Inside the range, away from the bounds where the tanh map has no slope.
            None => p.coordinate_of(base).clamp(p.lo, p.hi),
        }
    };
    let mut starts: Vec<Vec<f64>> = sets
        .iter()
        .flat_map(|set| {
            (0..n_scan).map(move |i| {
                free.iter()
                    .map(|p| match p.scan.len() {
                        0 => start_of(p, set),
                        m => p.scan[i.min(m - 1)],
                    })
                    .collect()
            })
        })
        .collect();
    starts.extend(extra.iter().cloned());
    starts
}

/// The share of its range a 95 % interval covers when the data cannot determine a value.
pub const UNDETERMINED_SHARE: f64 = 0.9;

/// How the intervals are made (said in the report; `intervals` below).
pub const INTERVAL_METHOD: &str = "curvature of the fit (Gauss-Newton J^T J at the optimum), scaled by the residual variance times the residuals' autocorrelation time plus a model-form tolerance of 0.05 noise standard deviations per row, mapped through the bounded fit coordinates";

/// 95 % intervals from the curvature J^T J at the optimum, scaled by the residual variance and
/// the residuals' autocorrelation time, mapped through the tanh coordinates (so they stay
/// inside the search range).
fn intervals(prob: &Problem, rss: f64, tau: f64) -> Vec<(f64, f64)> {
    let theta = prob.params();
    let j = prob.jacobian_kept(&theta);
    let m = j.nrows() as f64;
    let k = j.ncols();
    let s2 = rss / (m - k as f64).max(1.0);
    let jtj = j.transpose() * &j;
    // A coordinate pinned at its bound has no curvature to speak of: it is left out of the joint
    // inverse (which it would make singular) and gets its own one-sided curvature.
    let active: Vec<usize> = (0..k).filter(|&i| theta[i].abs() < PINNED_THETA).collect();
    let sub = DMatrix::from_fn(active.len(), active.len(), |a, b| {
        jtj[(active[a], active[b])]
    });
    let cov_sub = sub.try_inverse();
    let variance = |i: usize| -> f64 {
        let joint = active
            .iter()
            .position(|&a| a == i)
            .and_then(|a| cov_sub.as_ref().map(|c| c[(a, a)]));
        joint.unwrap_or(1.0 / jtj[(i, i)].max(1e-300))
    };
    prob.free
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let sd = (variance(i).max(0.0) * (s2 * tau + MODEL_FORM * MODEL_FORM * m))
                .sqrt()
                .min(50.0);
            let (a, b) = (
                to_value(p, theta[i] - 1.96 * sd),
                to_value(p, theta[i] + 1.96 * sd),
            );
            (a.min(b), a.max(b))
        })
        .collect()
}

fn minimize(prob: Problem) -> Problem {
    LevenbergMarquardt::new()
        .with_patience(PATIENCE)
        .with_xtol(1e-5)
        .with_ftol(1e-6)
        .minimize(prob)
        .0
}

/// Fits `h` on the training rows: scan, Levenberg-Marquardt, interval, evidence. A long
/// training span is fitted coarse to fine: scan and descent on its first `COARSE_SPAN_S`, then
/// one polishing step on all of it from there (`Dataset::coarse`, `polish`; `finished` takes
/// the carried model further).
pub fn fit(data: &Dataset, h: &Hypothesis, extra_starts: &[Vec<f64>]) -> Option<Fitted> {
    fit_below(data, h, extra_starts, None)
}

/// `fit`, given up (None) as soon as its descent cannot end below `bar` (`evidence::bar`).
pub fn fit_below(
    data: &Dataset,
    h: &Hypothesis,
    extra_starts: &[Vec<f64>],
    bar: Option<Bar>,
) -> Option<Fitted> {
    let free = data.free(h);
    let base = data.parts[0].rec.params.clone();
    // A pair starts where its first member's fit ended: no scan.
    let starts = if h.effects().len() > 1 && !extra_starts.is_empty() {
        extra_starts.to_vec()
    } else {
        start_points(data, &free, &base, extra_starts)
    };
    let (prob, sims) = match data.coarse() {
        Some(coarse) => {
            let (rough, coarse_sims) = descend(&coarse, h, &free, &starts, bar)?;
            let start = rough.values_at(&rough.params());
            let rough_sims = coarse_sims + *rough.simulations.borrow();
            (polish(data, h, &free, &start), rough_sims)
        }
        None => descend(data, h, &free, &starts, bar)?,
    };
    evidence_of(data, h, &free, prob, sims)
}

/// `f`, fitted coarse to fine on `data`, descended on every training row from where it ended:
/// the model a diagnosis carries. One polishing step ranks hypotheses well (each a step from
/// its optimum alike) but can leave the carried values short of theirs (tier 2 rec07, friction
/// and dead time: position RMS 0.245 mm after the polish, 0.210 mm finished, 0.201 mm fitted
/// on every row from the start).
/// None where `data` is fitted whole, or where the descent ends no lower.
pub fn finished(data: &Dataset, f: &Fitted) -> Option<Fitted> {
    let whole = Dataset {
        coarse_from_s: f64::INFINITY,
        ..data.clone()
    };
    let free = whole.free(&f.hypothesis);
    if !data.fitted_coarse() || f.free.is_empty() || free != f.free {
        return None;
    }
    let prob = LevenbergMarquardt::new()
        .with_patience(FINISH_PATIENCE)
        .with_xtol(1e-4)
        .with_ftol(FINISH_FTOL)
        .minimize(Problem::new(&whole, &f.hypothesis, &free, &f.values))
        .0;
    let d = evidence_of(&whole, &f.hypothesis, &free, prob, f.simulations)?;
    (d.train.rss < f.train.rss).then_some(d)
}

/// The best of `starts` (and the midpoints to its neighbours), descended from: the problem at
/// its optimum and the simulations it took.
fn descend<'a>(
    data: &'a Dataset<'a>,
    h: &'a Hypothesis,
    free: &'a [FitParameter],
    starts: &[Vec<f64>],
    bar: Option<Bar>,
) -> Option<(Problem<'a>, usize)> {
    // Each point's cost is one replay of its own: side by side, the same numbers in any order;
    // with the simulations they took.
    let costs_of = |points: &[Vec<f64>]| -> (Vec<f64>, usize) {
        let scanned: Vec<(f64, usize)> = points
            .par_iter()
            .map(|s| {
                let prob = Problem::new(data, h, free, s);
                let cost = prob.cost();
                let sims = *prob.simulations.borrow();
                (cost, sims)
            })
            .collect();
        (
            scanned.iter().map(|c| c.0).collect(),
            scanned.iter().map(|c| c.1).sum(),
        )
    };
    let (costs, mut sims) = costs_of(starts);
    // Refine around the best scan column: the midpoints (in fit coordinates) to its neighbours,
    // so that a plateau between scan points (a dead band wider than every command) is not
    // where the descent starts.
    let i_best = (0..costs.len()).min_by(|&a, &b| costs[a].total_cmp(&costs[b]))?;
    let mids: Vec<Vec<f64>> = [i_best.wrapping_sub(1), i_best + 1]
        .iter()
        .filter_map(|&j| starts.get(j))
        .map(|other| {
            free.iter()
                .zip(starts[i_best].iter().zip(other))
                .map(|(p, (&a, &b))| to_value(p, 0.5 * (to_theta(p, a) + to_theta(p, b))))
                .collect()
        })
        .collect();
    let (mid_costs, mid_sims) = costs_of(&mids);
    sims += mid_sims;
    let mut best = (costs[i_best], starts[i_best].clone());
    for (mid, c) in mids.into_iter().zip(mid_costs) {
        if c < best.0 {
            best = (c, mid);
        }
    }
    let mut prob = Problem::new(data, h, free, &best.1).below(bar);
    if free.is_empty() {
        return Some((prob, sims));
    }
    prob = minimize(prob);
    if prob.given_up.get() {
        return None;
    }
    // A coordinate that ran into its bound may have been led there by the others' start: one
    // more descent with it brought back inside, kept if it ends lower. A coordinate alone
    // has no others; its scan already started it across its range.
    let theta = prob.params();
    if theta.len() > 1 && theta.iter().any(|t| t.abs() > PINNED_THETA) {
        let again: Vec<f64> = free
            .iter()
            .zip(theta.iter())
            .map(|(p, &t)| to_value(p, if t.abs() > PINNED_THETA { 0.0 } else { t }))
            .collect();
        let mut retry = minimize(Problem::new(data, h, free, &again).below(bar));
        if !retry.given_up.get() && retry.cost() < prob.cost() {
            std::mem::swap(&mut prob, &mut retry);
        }
        sims += *retry.simulations.borrow();
    }
    Some((prob, sims))
}

/// A coarse optimum finished on every training row: one damped Gauss-Newton step, kept where
/// it lowers the cost. From a coarse optimum the rest of a descent mostly moves the values by
/// less than their intervals, at many Jacobians of the whole span; this takes one (which the
/// interval then reuses when the step is refused), enough to rank the hypotheses, each a step
/// from its optimum alike. The model carried is descended further (`finished`).
fn polish<'a>(
    data: &'a Dataset<'a>,
    h: &'a Hypothesis,
    free: &'a [FitParameter],
    start: &[f64],
) -> Problem<'a> {
    let mut prob = Problem::new(data, h, free, start);
    let theta = prob.params();
    let r = prob.residuals_at(&theta);
    let j = prob.jacobian_at(&theta);
    let (jtj, gradient) = (j.tr_mul(&j), j.tr_mul(&r));
    *prob.last_jacobian.borrow_mut() = Some((theta.clone(), j));
    let cost = r.norm_squared();
    for damping in POLISH_DAMPING {
        let mut a = jtj.clone();
        for i in 0..a.nrows() {
            a[(i, i)] += damping * jtj[(i, i)].max(1e-12);
        }
        let Some(step) = a.cholesky().map(|c| c.solve(&-&gradient)) else {
            continue;
        };
        let next = &theta + step;
        if prob.residuals_at(&next).norm_squared() < cost {
            prob.theta = next;
            break;
        }
    }
    prob
}

/// The fitted hypothesis at `prob`'s optimum: interval, scores, prediction over the windows.
fn evidence_of(
    data: &Dataset,
    h: &Hypothesis,
    free: &[FitParameter],
    prob: Problem,
    mut sims: usize,
) -> Option<Fitted> {
    let base = &data.parts[0].rec.params;
    let theta = prob.params();
    let values = prob.values_at(&theta);
    let residual = prob.residuals_at(&theta);
    let tau = data.autocorrelation_time(&residual);
    let rss = residual.norm_squared();
    let ci95 = if free.is_empty() {
        vec![]
    } else {
        intervals(&prob, rss, tau)
    };
    sims += *prob.simulations.borrow();
    let prediction = data.predict(h, free, &values)?;
    let params = apply(h, free, &values, base)?;
    let train = data.score(&prediction, Rows::Train);
    Some(Fitted {
        hypothesis: h.clone(),
        bic: bic(train.rss, train.n, free.len()),
        k: free.len(),
        held: data.score(&prediction, Rows::Held),
        window: data.score(&prediction, Rows::Window),
        train,
        free: free.to_vec(),
        values,
        ci95,
        params,
        tau,
        prediction,
        simulations: sims + 1,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::param;

    /// Coulomb friction fitted at `coulomb_theta`, its static ratio at `ratio_theta`.
    fn friction_at(coulomb_theta: f64, ratio_theta: f64) -> Fitted {
        let free = Effect::CoulombFriction.parameters();
        let values = vec![
            to_value(&free[0], coulomb_theta),
            to_value(&free[1], ratio_theta),
        ];
        Fitted {
            hypothesis: Hypothesis::Effects(vec![Effect::CoulombFriction]),
            ci95: values.iter().map(|&v| (v, v)).collect(),
            free,
            values,
            params: Parameters::default(),
            train: Score::default(),
            held: Score::default(),
            window: Score::default(),
            bic: 0.0,
            k: 2,
            tau: 1.0,
            prediction: Prediction::default(),
            simulations: 0,
        }
    }

    #[test]
    fn the_shape_of_an_effect_fitted_away_reaches_no_bound() {
        let top = 0.9999 * PINNED_THETA.max(5.0);
        let reached =
            |f: &Fitted| -> Vec<usize> { f.bounds_reached(&[]).iter().map(|b| b.index).collect() };
        // Friction at 1 N (its absent end) with the static ratio at 4: nothing to report.
        assert!(reached(&friction_at(-top, top)).is_empty());
        // Friction inside its range with the ratio at 4: the ratio's strong end counts.
        assert_eq!(reached(&friction_at(0.0, top)), [param::FRICTION_STATIC]);
        // Friction at its strong end counts, whatever the ratio.
        assert_eq!(reached(&friction_at(top, 0.0)), [param::FRICTION_COULOMB]);
    }
}
