//! The diagnosis workflow (`hydrowave diagnose`): replay rig recordings through the nominal
//! model, say where they disagree, name the missing physical effect from the vocabulary (or say
//! why it cannot), fit it with intervals, and show the gap shrink.
//!
//! The pipeline is a sequence of named stages, each a function with typed input and output:
//! screen (data quality) -> calibrate (the nominal model) -> fit hypotheses (every effect) ->
//! suspects (every stated parameter alone) -> structures (effects added one at a time, up to
//! three) -> corrected (a suspect with an effect on top, when a stated value is in play) ->
//! decide (the probability space, the verdict, alternatives) -> next test (when the data cannot
//! decide) -> correct (the final model over every row) -> localise (regime windows).
//!
//! Layers, each importing only those below it (`tests/layers.rs` holds it): the recording
//! ([`crate::recording`]: format, reading, checks, quality, regimes; the emulator writes through
//! it) and the effect vocabulary ([`crate::effects`]) under everything; [`evidence`] (replays,
//! fits, hypotheses, correction terms, the selection rules that compare two fits); [`search`]
//! (which structures are fitted: effects, stated values, discovered terms); [`decision`] (the
//! probability space, the verdict, the next test); this pipeline; [`output`] (report files and
//! page), which reads a finished diagnosis and decides nothing. Each rule is written once: the
//! selection rules in `evidence::compare`, the probabilities in `decision::rules`.

pub mod decision;
pub mod evidence;
pub mod output;
pub mod search;

use crate::effects::{self, Effect};
use crate::recording::quality::{self, DataQuality};
use crate::recording::regimes;
use crate::recording::Recording;
use decision::next_test::NextTest;
use decision::verdict::{Evidence, Selection, Verdict};
use decision::{next_test, rules, verdict};
use evidence::compare;
use evidence::fit::{self, fit, Dataset, Fitted};
use evidence::hypothesis::Hypothesis;
use evidence::replay::{replay, Trace};
use evidence::unseen::Validation;
use search::discover;
use search::select::{self, Structures, Suspect};
use std::sync::Mutex;
use std::time::Instant;

pub use evidence::compare::{BIC_MARGIN, HELDOUT_GAIN, NONE_RATIO, SEPARATION, UNEXPLAINED_RATIO};

/// Position agreement over a set of rows.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Metrics {
    pub position_rms: f64,
    pub fit_percent: f64,
}

pub fn metrics(measured: &[f64], model: &[f64], rows: std::ops::Range<usize>) -> Metrics {
    let (mut n, mut sum) = (0usize, 0.0);
    for k in rows.clone().filter(|&k| measured[k].is_finite()) {
        n += 1;
        sum += measured[k];
    }
    if n == 0 {
        return Metrics::default();
    }
    let mean = sum / n as f64;
    let (mut err, mut spread) = (0.0, 0.0);
    for k in rows.filter(|&k| measured[k].is_finite()) {
        err += (measured[k] - model[k]).powi(2);
        spread += (measured[k] - mean).powi(2);
    }
    Metrics {
        position_rms: (err / n as f64).sqrt(),
        fit_percent: 100.0 * (1.0 - (err / spread.max(1e-300)).sqrt()),
    }
}

/// The error of the diagnosis layer.
#[derive(Debug, thiserror::Error)]
pub enum DiagnoseError {
    /// A recording or sidecar that cannot be read as one: the message names file, line, column.
    #[error(transparent)]
    Recording(#[from] crate::recording::RecordingError),
    /// The model refuses the recording's parameters or cannot replay it.
    #[error("{0}")]
    Model(String),
    #[error(transparent)]
    File(#[from] crate::files::FileError),
    /// The caller set the cancel flag; nothing was concluded.
    #[error("diagnosis cancelled")]
    Cancelled,
}

/// A window where the nominal model stands out.
#[derive(Clone, Debug, PartialEq)]
pub struct Standout {
    pub t_start: f64,
    pub t_end: f64,
    pub regime: &'static str,
    pub position_rms: f64,
}

/// One recording's agreement before and after.
#[derive(Clone, Debug)]
pub struct RecordingResult {
    pub name: String,
    pub rows: usize,
    pub quality: DataQuality,
    pub baseline: Metrics,
    pub final_metrics: Metrics,
}

#[derive(Clone, Debug)]
pub struct Diagnosis {
    /// The first recording's name (the report's `recording`).
    pub recording: String,
    pub recordings: Vec<RecordingResult>,
    pub train: std::ops::Range<usize>,
    pub heldout_rows: std::ops::Range<usize>,
    pub position_noise: f64,
    /// The nominal model with the uncertain parameters calibrated.
    pub nominal_fit: Fitted,
    pub singles: Vec<Fitted>,
    /// The effects added one at a time (the accepted chain) and every combination tried.
    pub structures: Structures,
    pub suspects: Vec<Suspect>,
    /// The first suspect corrected with each effect on top, when a stated value was in play.
    pub corrected_fits: Vec<Fitted>,
    /// The discovery the final model is, when it is one.
    pub discovery: Option<discover::Discovery>,
    pub selection: Selection,
    pub named: Vec<Effect>,
    /// The final model: the winner of a named or ambiguous verdict, else the nominal one.
    pub final_fit: Fitted,
    pub baseline: Metrics,
    pub final_metrics: Metrics,
    /// The nominal residual, worst channel, in noise units.
    pub noise_ratio: f64,
    pub unexplained: bool,
    /// What the final model leaves: worst channel, noise units RMS.
    pub still_missing: (&'static str, f64),
    /// The declared values the data pushed to a bound of their range or left undetermined, held
    /// at the stated value in the baseline, the final model and the FMU.
    pub held_at_stated: Held,
    /// Each recording predicted by the final structure fitted on the others (with two or more).
    pub leave_one_out: Vec<Validation>,
    /// What each part of the final model is worth on the held-out rows, per channel.
    pub parts: Vec<evidence::parts::PartGain>,
    /// What the recordings say by themselves, before any fit.
    pub findings: Vec<evidence::findings::Finding>,
    pub windows: Vec<Standout>,
    pub regimes_before: Vec<(&'static str, f64, usize)>,
    pub regimes_after: Vec<(&'static str, f64, usize)>,
    pub nominal: Trace,
    pub corrected: Trace,
    pub next_test: Option<NextTest>,
    pub simulations: usize,
}

impl Diagnosis {
    /// The discovery, when the final model is the one it found (its terms are in the FMU).
    pub fn carried_discovery(&self) -> Option<&discover::Discovery> {
        self.discovery
            .as_ref()
            .filter(|x| x.fit.hypothesis == self.final_fit.hypothesis)
    }

    /// Every recording diagnosed together, by name: what a report is titled with.
    pub fn title(&self) -> String {
        self.recordings
            .iter()
            .map(|r| r.name.as_str())
            .collect::<Vec<_>>()
            .join(" + ")
    }

    /// What the headline figures (`baseline`, `final_metrics`) are of, said where several
    /// recordings were diagnosed: the first one's.
    pub fn figures_of(&self) -> &'static str {
        if self.recordings.len() > 1 {
            " of the first recording"
        } else {
            ""
        }
    }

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

    pub fn verdict(&self) -> Verdict {
        self.selection.verdict
    }

    /// The parameters the sidecar declared uncertain (calibrated in every hypothesis).
    pub fn uncertain_indices(&self) -> Vec<usize> {
        self.nominal_fit.free.iter().map(|p| p.index).collect()
    }

    /// The final model's parameters that ended at a bound (they get no interval).
    pub fn bounds_reached(&self) -> Vec<fit::BoundReached> {
        self.final_fit.bounds_reached(&self.uncertain_indices())
    }

    /// Whether the corrected FMU differs from the nominal one (effects, discovered terms or
    /// calibrated values).
    pub fn changes_model(&self) -> bool {
        self.final_fit.hypothesis != self.nominal_fit.hypothesis
            || !self.nominal_fit.free.is_empty()
    }
}

/// Progress as lines a log can keep: the stage, the share done, the time spent and left.
pub struct Progress<'a> {
    sink: &'a (dyn Fn(&str) + Sync),
    start: Instant,
    done: Mutex<f64>,
}

/// Expected share of the work of each stage (they add up to 100).
const WORK: [(&str, f64); 11] = [
    ("screen", 1.0),
    ("calibrate", 3.0),
    ("fit effects", 32.0),
    ("suspects", 16.0),
    ("structures", 22.0),
    ("corrected", 6.0),
    ("discover", 10.0),
    ("next test", 2.0),
    ("leave one out", 2.0),
    ("correct", 6.0),
    ("localise", 2.0),
];

impl<'a> Progress<'a> {
    pub fn new(sink: &'a (dyn Fn(&str) + Sync)) -> Self {
        Progress {
            sink,
            start: Instant::now(),
            done: Mutex::new(0.0),
        }
    }

    fn weight(stage: &str) -> f64 {
        WORK.iter()
            .find(|w| w.0 == stage)
            .map(|w| w.1)
            .unwrap_or(0.0)
    }

    /// Adds `share` of `stage`'s work as done and reports `what`.
    pub fn advance(&self, stage: &str, share: f64, what: &str) {
        let done = {
            let mut d = self.done.lock().unwrap_or_else(|e| e.into_inner());
            *d = (*d + share * Self::weight(stage)).min(100.0);
            *d
        };
        let spent = self.start.elapsed().as_secs_f64();
        let left = if done > 0.5 {
            spent * (100.0 - done) / done
        } else {
            f64::NAN
        };
        (self.sink)(&format!(
            "diagnose: {stage}: {what} ({done:.0} % after {spent:.1} s, about {left:.0} s left)"
        ));
    }
}

/// The share done, %, that a line of `Progress` states (for a caller that draws its own bar).
pub fn progress_percent(line: &str) -> Option<f64> {
    let (_, tail) = line.rsplit_once(" (")?;
    tail.split_once(" % after")?.0.parse().ok()
}

/// Stage 1: data quality of every recording, outliers set aside: the position's on the raw
/// data, every channel's on its residual against the nominal model.
fn screen(recs: &mut [Recording]) -> Vec<DataQuality> {
    let mut found: Vec<DataQuality> = recs.iter_mut().map(quality::screen).collect();
    for (rec, q) in recs.iter_mut().zip(found.iter_mut()) {
        q.start_from_first_row = rec.start.from_first_row.clone();
        let params = rec.params.clone();
        if let Some(window) = evidence::replay::settle_moving_start(rec, &params) {
            q.left_out_at_start_s = window;
        }
    }
    for (rec, q) in recs.iter_mut().zip(found.iter_mut()) {
        let Ok(nominal) = replay(rec, &rec.params, rec.len()) else {
            continue;
        };
        let residual = |name: &str, x: &[f64]| -> Vec<f64> {
            let model = nominal.channel(name).unwrap_or(&[]);
            x.iter().zip(model).map(|(a, b)| a - b).collect()
        };
        quality::set_aside(rec, &quality::MEASURED, &residual, &mut q.outliers);
    }
    found
}

/// Stage 2: the nominal model, the sidecar's uncertain parameters calibrated.
fn calibrate(data: &Dataset) -> Result<Fitted, DiagnoseError> {
    let mids = data.uncertain_start.clone();
    let lows = data
        .uncertain
        .iter()
        .map(|p| p.lo + 0.1 * (p.hi - p.lo))
        .collect();
    let highs = data
        .uncertain
        .iter()
        .map(|p| p.lo + 0.9 * (p.hi - p.lo))
        .collect();
    let starts = if data.uncertain.is_empty() {
        vec![]
    } else {
        vec![mids, lows, highs]
    };
    fit(data, &Hypothesis::Nominal, &starts).ok_or_else(|| {
        DiagnoseError::Model(
            "the nominal model cannot replay the recording (the sidecar's parameters are refused or the model fails)".into(),
        )
    })
}

/// Stage: the final model over every row of each recording.
fn correct(
    recs: &[Recording],
    quality: Vec<DataQuality>,
    nominal: &Fitted,
    final_fit: &Fitted,
) -> Result<(Vec<RecordingResult>, Trace, Trace), DiagnoseError> {
    let mut results = vec![];
    let mut traces = None;
    for (rec, q) in recs.iter().zip(quality) {
        let run = |f: &Fitted| {
            let p = fit::apply(&f.hypothesis, &f.free, &f.values, &rec.params)
                .ok_or_else(|| DiagnoseError::Model("the fitted parameters are refused".into()))?;
            replay(rec, &p, rec.len()).map_err(|e| {
                DiagnoseError::Model(format!(
                    "the model cannot replay {}: {e}",
                    rec.csv.display()
                ))
            })
        };
        let before = run(nominal)?;
        let after = if final_fit.hypothesis == nominal.hypothesis {
            before.clone()
        } else {
            run(final_fit)?
        };
        let measured = rec.channel("position").unwrap_or(&[]);
        results.push(RecordingResult {
            name: rec.file_name(),
            rows: rec.len(),
            quality: q,
            baseline: metrics(measured, &before.position, 0..rec.len()),
            final_metrics: metrics(measured, &after.position, 0..rec.len()),
        });
        if traces.is_none() {
            traces = Some((before, after));
        }
    }
    let (before, after) = traces.ok_or_else(|| DiagnoseError::Model("no recording".into()))?;
    Ok((results, before, after))
}

/// Stage: the windows where the nominal model stands out, worst first, and RMS by regime.
type Localised = (
    Vec<Standout>,
    Vec<(&'static str, f64, usize)>,
    Vec<(&'static str, f64, usize)>,
);

fn localise(rec: &Recording, nominal: &Trace, corrected: &Trace, v_cap: f64) -> Localised {
    let measured = rec.channel("position").unwrap_or(&[]);
    let noise = rec.noise("position");
    let windows = regimes::tag(rec, v_cap);
    let residual = |m: &Trace| -> Vec<f64> {
        measured
            .iter()
            .zip(&m.position)
            .map(|(a, b)| a - b)
            .collect()
    };
    let (before, after) = (residual(nominal), residual(corrected));
    let mut standout: Vec<Standout> = windows
        .iter()
        .filter_map(|w| {
            let seg: Vec<f64> = before[w.start..w.end]
                .iter()
                .copied()
                .filter(|e| e.is_finite())
                .collect();
            let rms = (seg.iter().map(|e| e * e).sum::<f64>() / seg.len().max(1) as f64).sqrt();
            (rms > 2.0 * noise).then(|| Standout {
                t_start: rec.time[w.start] - rec.time[0],
                t_end: rec.time[w.end - 1] - rec.time[0],
                regime: w.regime,
                position_rms: rms,
            })
        })
        .collect();
    standout.sort_by(|a, b| b.position_rms.total_cmp(&a.position_rms));
    standout.truncate(12);
    (
        standout,
        regimes::rms_by_regime(&windows, &before),
        regimes::rms_by_regime(&windows, &after),
    )
}

/// Stage: a stated value in play (its fit is the most probable hypothesis tried, or close to it)
/// corrected, with each effect on top.
fn fit_corrected(data: &Dataset, ev: &Evidence) -> Vec<Fitted> {
    let space = rules::probabilities(data, &verdict::candidates(ev));
    let tried: Vec<&rules::Weight> = space
        .iter()
        .filter(|w| w.kind != rules::Kind::Other)
        .collect();
    let in_play = |label: &str| {
        let lead = tried.first().map_or(0.0, |w| w.probability);
        tried
            .iter()
            .find(|w| w.label == label)
            .is_some_and(|w| w.probability * rules::CLOSE_ODDS >= lead)
    };
    match ev.suspects.iter().find(|s| s.moved()) {
        Some(s) if in_play(&s.fit.label()) && compare::leaves_residual(&s.fit) => {
            select::fit_corrected(data, s)
        }
        _ => vec![],
    }
}

/// Stage: the hardware of other rigs the sidecar lacks (a compensator, a counterbalance valve),
/// fitted as suspects only when `other` leads or the leading effects leave a residual (nothing
/// of the vocabulary and no stated value explains the whole recording), so that a recording
/// something else explains is not touched.
fn hardware_stage(
    data: &Dataset,
    nominal: &Fitted,
    first: &verdict::Selection,
    visible: bool,
) -> Vec<select::Suspect> {
    let other_leads = first
        .probabilities
        .first()
        .is_some_and(|w| w.kind == rules::Kind::Other);
    let partly = first.winner.as_ref().is_some_and(compare::leaves_residual);
    if visible && (other_leads || partly) {
        select::fit_hardware_suspects(data, nominal)
    } else {
        vec![]
    }
}

/// Stage: beyond the vocabulary, when `other` leads or the leading effects leave a residual
/// (not while a stated value leads: that is checked on the rig first). Discovery runs from the
/// nominal model (terms and effects compete from the start) and from the vocabulary's accepted
/// structure (terms refine it); the space weighs both.
fn discover_stage(
    data: &Dataset,
    ev: &Evidence,
    sel: &Selection,
    progress: &Progress,
) -> Vec<discover::Discovery> {
    let Some(lead) = sel.probabilities.first() else {
        return vec![];
    };
    let missing = match lead.kind {
        rules::Kind::Other => true,
        rules::Kind::Effects => sel.winner.as_ref().is_some_and(compare::leaves_residual),
        _ => false,
    };
    if !missing || !compare::visible(ev.nominal) {
        progress.advance("discover", 1.0, "not needed");
        return vec![];
    }
    let mut starts = vec![ev.nominal];
    starts.extend(ev.structures.accepted());
    let found = discover::discover_from(data, &starts, ev.nominal, ev.singles, &|what| {
        progress.advance("discover", 0.1, what)
    });
    progress.advance(
        "discover",
        0.0,
        &format!("{} discovered model(s)", found.len()),
    );
    found
}

/// The final model: a discovered one when what it is evidence for leads (the lowest BIC of
/// those that predict no measured channel's held-out rows worse than the nominal model), else
/// the leading effects, else the nominal model.
fn final_model(
    sel: &Selection,
    discoveries: &[discover::Discovery],
    nominal: &Fitted,
) -> (Fitted, Option<discover::Discovery>) {
    let lead = sel.probabilities.first().map(|w| w.label.as_str());
    let used = discoveries
        .iter()
        .filter(|d| lead == Some(verdict::refined_label(&d.fit).as_str()))
        .filter(|d| compare::never_worse(&d.fit, nominal))
        .min_by(|a, b| a.fit.bic.total_cmp(&b.fit.bic));
    match used {
        Some(d) => (d.fit.clone(), Some(d.clone())),
        None => (sel.winner.clone().unwrap_or_else(|| nominal.clone()), None),
    }
}

/// The declared (uncertain) values a fit cannot carry, held at the stated value instead: those
/// the data pushed to a bound of their range (the range, or the model, is off) and those it
/// leaves undetermined (any value in the range fits about as well).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Held {
    pub at_bound: Vec<fit::BoundReached>,
    pub undetermined: Vec<Undetermined>,
}

/// A declared value the data leaves undetermined, with its declared range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Undetermined {
    pub index: usize,
    pub range: (f64, f64),
}

impl Held {
    fn of(data: &Dataset, f: &Fitted) -> Held {
        let uncertain = data.uncertain_indices();
        let at_bound: Vec<fit::BoundReached> = f
            .bounds_reached(&uncertain)
            .into_iter()
            .filter(|b| uncertain.contains(&b.index))
            .collect();
        let undetermined = data
            .uncertain
            .iter()
            .filter(|p| !at_bound.iter().any(|b| b.index == p.index) && f.undetermined(p.index))
            .map(|p| Undetermined {
                index: p.index,
                range: (p.lo, p.hi),
            })
            .collect();
        Held {
            at_bound,
            undetermined,
        }
    }

    pub fn contains(&self, index: usize) -> bool {
        self.at_bound.iter().any(|b| b.index == index)
            || self.undetermined.iter().any(|u| u.index == index)
    }

    pub fn is_empty(&self) -> bool {
        self.at_bound.is_empty() && self.undetermined.is_empty()
    }

    fn and(mut self, more: Held) -> Held {
        self.at_bound.extend(more.at_bound);
        self.undetermined.extend(more.undetermined);
        self
    }
}

/// `f` refitted with every declared value it cannot carry (`Held`) held at the stated value, so
/// that the model reported is the model carried into the FMU and calibrated.json. The refit
/// keeps `f`'s structure and starts from its values, and from `baseline`'s declared values with
/// `f`'s own (a structure that holds the baseline must not end worse than it for want of a
/// start); a value the refit pushes to a bound, or leaves undetermined, is held in turn.
fn without_unsettled_values(data: &Dataset, f: Fitted, baseline: &Fitted) -> (Fitted, Held) {
    let held = Held::of(data, &f);
    if held.is_empty() {
        return (f, held);
    }
    let rest = hold_declared(data.clone(), &held);
    let free = rest.free(&f.hypothesis);
    let from_f: Option<Vec<f64>> = free.iter().map(|p| f.value_of(p.index)).collect();
    let from_baseline: Option<Vec<f64>> = free
        .iter()
        .map(|p| baseline.value_of(p.index).or_else(|| f.value_of(p.index)))
        .collect();
    let starts: Vec<Vec<f64>> = [from_f, from_baseline].into_iter().flatten().collect();
    match fit::fit(&rest, &f.hypothesis, &starts) {
        Some(r) => {
            let (r, more) = without_unsettled_values(&rest, r, baseline);
            (r, held.and(more))
        }
        None => (f, Held::default()),
    }
}

/// `data` with the declared values of `held` no longer uncertain (held at the stated value).
fn hold_declared<'a>(data: Dataset<'a>, held: &Held) -> Dataset<'a> {
    if held.is_empty() {
        return data;
    }
    data.keeping_uncertain(|i| !held.contains(data.uncertain[i].index))
}

/// The model the final one is measured from in the report (position RMS before -> after, the
/// regimes, the plots): the nominal structure with the declared values the final model holds at
/// the stated value held too, so that both are the same rig but for what the diagnosis added.
/// The hypotheses' fits keep every declared value free: a value the nominal calibration cannot
/// settle may settle once the missing effect is in.
fn baseline(data: &Dataset, nominal: &Fitted, final_fit: &Fitted, held: &Held) -> Fitted {
    if final_fit.hypothesis == nominal.hypothesis {
        return final_fit.clone();
    }
    if held.is_empty() {
        return nominal.clone();
    }
    let rest = hold_declared(data.clone(), held);
    let start: Vec<f64> = nominal
        .free
        .iter()
        .zip(&nominal.values)
        .filter(|(p, _)| !held.contains(p.index))
        .map(|(_, &v)| v)
        .collect();
    fit::fit(&rest, &nominal.hypothesis, &[start]).unwrap_or_else(|| nominal.clone())
}

/// The final model as it is carried, the declared values it holds, and the baseline it is
/// measured from.
struct Settled {
    final_fit: Fitted,
    held: Held,
    baseline: Fitted,
}

/// Stage: the final model with the declared values it cannot settle held (and the rest
/// refitted), and its baseline. A discovery whose refit leaves a term the data no longer
/// supports (its interval contains zero) or that predicts a held-out channel worse than its
/// baseline is not carried: `None` comes back for it.
fn settle(
    data: &Dataset,
    nominal: &Fitted,
    final_fit: Fitted,
    discovery: Option<discover::Discovery>,
) -> (Settled, Option<discover::Discovery>) {
    let held_first = Held::of(data, &final_fit);
    let first_baseline = baseline(data, nominal, &final_fit, &held_first);
    let (final_fit, held) = without_unsettled_values(data, final_fit, &first_baseline);
    let baseline_fit = if held == held_first && final_fit.hypothesis != nominal.hypothesis {
        first_baseline
    } else {
        baseline(data, nominal, &final_fit, &held)
    };
    // The carried model and the one it is measured from, both descended on every row alike,
    // unless that leaves a declared value it carries at a bound or undetermined.
    let rest = hold_declared(data.clone(), &held);
    let finish = |f: Fitted| {
        fit::finished(&rest, &f)
            .filter(|d| Held::of(&rest, d).is_empty())
            .unwrap_or(f)
    };
    // Side by side: each descent's Jacobian then leads its columns in one group, not two.
    let (final_fit, baseline_fit) = if final_fit.hypothesis == nominal.hypothesis {
        let f = finish(final_fit);
        (f.clone(), f)
    } else {
        rayon::join(|| finish(final_fit), || finish(baseline_fit))
    };
    let unsupported = final_fit
        .hypothesis
        .term_slots()
        .iter()
        .any(|&(_, slot)| final_fit.interval_contains_zero(slot + 1));
    let kept = discovery.filter(|_| {
        held.is_empty() || (!unsupported && compare::never_worse(&final_fit, &baseline_fit))
    });
    let settled = Settled {
        final_fit,
        held,
        baseline: baseline_fit,
    };
    (settled, kept)
}

/// Stage: what each part of the final model is worth on the held-out rows (`evidence::parts`),
/// each part taken out of the final model as it is carried: with declared values held, the
/// structures without a part are fitted with them held too, not taken from the stages' fits
/// (but for the baseline, fitted so: a single effect's structure without it).
fn part_gains(
    data: &Dataset,
    settled: &Settled,
    pool: &[&Fitted],
    discovery: Option<&discover::Discovery>,
) -> Vec<evidence::parts::PartGain> {
    let Settled {
        final_fit,
        held,
        baseline,
    } = settled;
    let carried = discovery.filter(|x| x.fit.hypothesis == final_fit.hypothesis);
    let terms_without = carried.map(|x| x.without.as_slice()).unwrap_or(&[]);
    if held.is_empty() {
        return evidence::parts::gains(data, final_fit, pool, terms_without);
    }
    let rest = hold_declared(data.clone(), held);
    evidence::parts::gains(&rest, final_fit, &[baseline], &[])
}

/// Stage: leave one recording out. With several recordings, each is predicted from its own
/// inputs by the final structure refitted on the others (declared values held as the final
/// model holds them, the fit started from its values), against its stated values: what the
/// calibration is worth on a run it did not see. Empty with one recording, or when the final
/// model changes nothing.
fn leave_one_out(recs: &[Recording], final_fit: &Fitted) -> Vec<Validation> {
    use rayon::prelude::*;
    if recs.len() < 2 || final_fit.free.is_empty() {
        return vec![];
    }
    (0..recs.len())
        .into_par_iter()
        .filter_map(|left| {
            let others: Vec<Recording> = (0..recs.len())
                .filter(|&i| i != left)
                .map(|i| recs[i].clone())
                .collect();
            let all = Dataset::new(&others);
            let kept = |index: usize| final_fit.free.iter().any(|p| p.index == index);
            let rest = all.keeping_uncertain(|i| kept(all.uncertain[i].index));
            let h = &final_fit.hypothesis;
            let start: Vec<f64> = rest
                .free(h)
                .iter()
                .map(
                    |p| match final_fit.free.iter().position(|q| q.index == p.index) {
                        Some(k) => final_fit.values[k],
                        None => 0.5 * (p.lo + p.hi),
                    },
                )
                .collect();
            let refit = fit::fit(&rest, h, &[start])?;
            let uncertain = rest.uncertain_indices();
            let undetermined = |i: usize| uncertain.contains(&i) && refit.undetermined(i);
            let learned = evidence::unseen::changed(&refit.params, &others[0].params, undetermined);
            evidence::unseen::validate(&recs[left], &learned).ok()
        })
        .collect()
}

/// The simulations every stage ran.
fn simulations(parts: &[&Fitted]) -> usize {
    parts.iter().map(|f| f.simulations).sum()
}

/// Runs the whole workflow on one or more recordings of the same rig (fitted jointly).
pub fn diagnose(
    recs: &[Recording],
    sink: &(dyn Fn(&str) + Sync),
) -> Result<Diagnosis, DiagnoseError> {
    diagnose_with(recs, sink, None)
}

/// As `diagnose`, stopping with `DiagnoseError::Cancelled` soon after `cancel` is set (a
/// notebook's KeyboardInterrupt): the fits then refuse every simulation and run out.
pub fn diagnose_with(
    recs: &[Recording],
    sink: &(dyn Fn(&str) + Sync),
    cancel: Option<&std::sync::atomic::AtomicBool>,
) -> Result<Diagnosis, DiagnoseError> {
    let cancelled = || cancel.is_some_and(|c| c.load(std::sync::atomic::Ordering::Relaxed));
    let result = diagnose_stages(recs, sink, cancel);
    if cancelled() {
        return Err(DiagnoseError::Cancelled);
    }
    result
}

fn diagnose_stages(
    recs: &[Recording],
    sink: &(dyn Fn(&str) + Sync),
    cancel: Option<&std::sync::atomic::AtomicBool>,
) -> Result<Diagnosis, DiagnoseError> {
    let progress = Progress::new(sink);
    let mut recs = recs.to_vec();
    if recs.is_empty() {
        return Err(DiagnoseError::Model("no recording to diagnose".into()));
    }
    let quality = screen(&mut recs);
    let findings = evidence::findings::findings(&recs);
    progress.advance(
        "screen",
        1.0,
        &format!("{} recording(s) screened", recs.len()),
    );
    let mut data = Dataset::new(&recs);
    data.cancel = cancel;
    let nominal = calibrate(&data)?;
    data.calibrated = nominal.values.clone();
    progress.advance("calibrate", 1.0, "nominal model replayed");
    let n_effects = effects::ALL.len() as f64;
    let mut singles = select::fit_singles(&data, &|name| {
        progress.advance("fit effects", 1.0 / n_effects, name)
    });
    // Friction on bristles where they convince: every later fit sees them as stated values.
    // A trial the bristles lose is kept only for the simulation count.
    let (bristle_recs, rejected_trial) =
        match search::form::bristle_friction(&recs, &data, &singles) {
            Some(search::form::BristleTrial { fit, recs: Some(r) }) => {
                singles.retain(|f| f.hypothesis != fit.hypothesis);
                singles.push(fit);
                singles.sort_by(|a, b| a.bic.total_cmp(&b.bic));
                progress.advance("fit effects", 0.0, "coulomb_friction on bristles");
                (Some(r), None)
            }
            trial => (None, trial.map(|t| t.fit)),
        };
    let (recs, data): (&[Recording], Dataset) = match &bristle_recs {
        Some(on_bristles) => (on_bristles, data.of_same(on_bristles)),
        None => (&recs, data),
    };
    let visible = compare::visible(&nominal);
    let suspects = if visible {
        select::fit_suspects(&data, &nominal)
    } else {
        vec![]
    };
    progress.advance(
        "suspects",
        1.0,
        &format!("{} stated values fitted", suspects.len()),
    );
    let structures = select::search_structure(&data, &nominal, &singles, &|name| {
        progress.advance("structures", 0.1, name)
    });
    let (all_suspects, decisive): (Vec<select::Suspect>, Vec<select::Suspect>);
    let mut evidence = Evidence {
        data: &data,
        nominal: &nominal,
        singles: &singles,
        structures: &structures,
        suspects: &suspects,
        corrected: &[],
        discovered: vec![],
    };
    let corrected = fit_corrected(&data, &evidence);
    progress.advance("corrected", 1.0, "stated values corrected");
    evidence.corrected = &corrected;
    let mut first_selection = verdict::decide(&evidence);
    // Hardware that explains the recording to within the noise enters the verdict; one that
    // explains part of it is listed among the suspects and leaves the rest to discovery.
    let hardware = hardware_stage(&data, &nominal, &first_selection, visible);
    let whole = |s: &&select::Suspect| !compare::leaves_residual(&s.fit);
    decisive = suspects
        .iter()
        .chain(hardware.iter().filter(whole))
        .cloned()
        .collect();
    if decisive.len() > suspects.len() {
        evidence.suspects = &decisive;
        first_selection = verdict::decide(&evidence);
    }
    all_suspects = suspects.iter().cloned().chain(hardware).collect();
    let discoveries = discover_stage(&data, &evidence, &first_selection, &progress);
    evidence.discovered = discoveries.iter().map(|d| &d.fit).collect();
    let selection = verdict::decide(&evidence);
    let next_test = selection
        .contest
        .as_ref()
        .and_then(|(a, b)| next_test::design(&recs[0], a, b));
    progress.advance(
        "next test",
        1.0,
        if next_test.is_some() {
            "designed"
        } else {
            "not needed"
        },
    );
    let (final_fit, discovery) = final_model(&selection, &discoveries, &nominal);
    let (mut settled, discovery) = settle(&data, &nominal, final_fit, discovery);
    if discovery.is_none() && !settled.final_fit.hypothesis.terms().is_empty() {
        // The discovery fell; what is left is the vocabulary's winner or the nominal model.
        let fallback = selection.winner.clone().unwrap_or_else(|| nominal.clone());
        settled = settle(&data, &nominal, fallback, None).0;
    }
    // The fits of structures (where a part's check finds its structure without the part), then
    // with the suspects every fit the stages made (what the simulations are counted over).
    let mut fitted: Vec<&Fitted> = vec![&nominal];
    fitted.extend(singles.iter().chain(&structures.tried).chain(&corrected));
    fitted.extend(discoveries.iter().map(|d| &d.fit));
    let parts = part_gains(&data, &settled, &fitted, discovery.as_ref());
    let Settled {
        final_fit,
        held: held_at_stated,
        baseline: baseline_fit,
    } = settled;
    let selection = selection.with_final(&final_fit);
    fitted.extend(all_suspects.iter().map(|s| &s.fit));
    fitted.extend(rejected_trial.as_ref());
    let leave_one_out = leave_one_out(recs, &final_fit);
    progress.advance(
        "leave one out",
        1.0,
        if leave_one_out.is_empty() {
            "not needed (one recording, or nothing learned)"
        } else {
            "each recording predicted from the others"
        },
    );
    let (recordings, nominal_trace, corrected_trace) =
        correct(recs, quality, &baseline_fit, &final_fit)?;
    progress.advance("correct", 1.0, "final model replayed over every row");
    let v_cap = crate::model::Rig::new(recs[0].params.clone())
        .map(|r| r.velocity_capacity_m_s())
        .unwrap_or(0.2);
    let (windows, regimes_before, regimes_after) =
        localise(&recs[0], &nominal_trace, &corrected_trace, v_cap);
    progress.advance("localise", 1.0, "regimes tagged");
    Ok(Diagnosis {
        recording: recs[0].file_name(),
        train: data.parts[0].train.clone(),
        heldout_rows: data.parts[0].held.clone(),
        position_noise: recs[0].noise("position"),
        baseline: recordings[0].baseline,
        final_metrics: recordings[0].final_metrics,
        noise_ratio: nominal.window.max_ratio(),
        unexplained: visible && compare::leaves_residual(&final_fit),
        still_missing: final_fit.window.worst_channel(),
        held_at_stated,
        leave_one_out,
        parts,
        named: final_fit.hypothesis.effects().to_vec(),
        simulations: simulations(&fitted),
        recordings,
        nominal_fit: nominal,
        singles,
        structures,
        suspects: all_suspects,
        corrected_fits: corrected,
        discovery,
        selection,
        final_fit,
        findings,
        windows,
        regimes_before,
        regimes_after,
        nominal: nominal_trace,
        corrected: corrected_trace,
        next_test,
    })
}
