//! The probability space over every hypothesis weighed, relative to the measured noise (none of
//! the rules knows the answer). Which structures the evidence accepts is decided in
//! `evidence::compare`; the verdict read from this space in `verdict`.
//!
//! **Probabilities** (one space over every hypothesis weighed: `none`, each effect and fitted
//! combination, each suspect stated value `stated:NAME`, a stated value corrected with an effect
//! on top, and `other`). A hypothesis h with per-channel mean squared residuals ms_h,c (noise
//! units, over every analysed row: the fit's training rows and its held-out rows; samples that
//! are outliers against the best hypothesis's own residual, spikes the screen missed, left out
//! of every hypothesis alike) and k_h free parameters has the log-weight
//!
//! ```text
//! L_h = -K sum_c ms_h,c - k_h PENALTY,      K = min(n_eff / 2, ln(CLOSE_ODDS) / SEPARATION^2)
//! ```
//!
//! n_eff being the rows over the residuals' autocorrelation time. K caps the information of the
//! data so that two hypotheses whose residuals differ by `SEPARATION` noise standard deviations
//! are `CLOSE_ODDS`:1, not certainty (the models are never exact), and the penalty per parameter
//! is a constant: neither grows with the length of the recording. Two hypotheses whose
//! predictions differ by less than they could be told apart by are no further apart than that:
//! a hypothesis predicting within D (noise units RMS, worst channel) of the best one keeps at
//! least `L_best - ln(CLOSE_ODDS) (D / SEPARATION)^2`.
//!
//! `other` is what no hypothesis tried explains: one more part, not tried, on top of the best
//! model that keeps no effect of the vocabulary (the nominal model, or terms the discovery
//! found), reaching that model's residual down to the model-form tolerance in every channel,
//! with `OTHER_EXTRA_K` more parameters. The
//! tolerance is relative to the gap, taken from the data: the noise and `OTHER_FLOOR` x noise
//! RMS, or `FORM_SHARE` of the nominal model's excess mean square in that channel, whichever is
//! more. It grows only with what the best model leaves relative to what it explains: a model
//! that brings the position to the noise and leaves 2x the noise in the spool feedback, where
//! the nominal model left 100x, is not beaten by `other`.
//!
//! **Partly this effect**: when the best model of all is a structure of the vocabulary that the
//! evidence accepts, one more part on top of *it* is a statement about that structure (its
//! effects are there, and something else as well: the verdict names them and says what is still
//! missing), so that stand-in raises the structure's own weight, not `other`'s (discovered terms
//! on top of accepted effects likewise: through `refine`, less the search). `other` then has to
//! explain the whole gap from the nominal model (or from discovered terms alone) by itself.
//!
//! Four standings move a hypothesis's weight: a single effect that does not even improve the fit
//! (or that its fit switched off) counts for `none`; a combination that the evidence does not
//! accept counts for its best sub-structure (the data do not support its extra effect); a
//! hypothesis
//! whose fit ends at the bound of a declared range counts for `other` (the range or the model is
//! wrong); and a discovered model (terms of the correction library on top of the effects it
//! keeps) is evidence for those effects, or for `other` when it keeps none: it raises that
//! label's log-weight to its own, less `TERM_SEARCH_PENALTY` per term.
//!
//! **Verdict** (a function of the space alone, `verdict::verdict`): the most probable hypothesis leads;
//! another is *close* when its probability is within `CLOSE_ODDS` of the leader's.
//! `none` leads: `none` (or `inconclusive` if an effect is close). `other` or a `stated:` value
//! leads: `unexplained`. Effects lead: `named`, unless another hypothesis is close (`ambiguous`;
//! `inconclusive` when the close one is `none`) or the leader is a weak single effect
//! (`inconclusive`).
//!
//! **A wrong stated value** is a hypothesis like any other; only a value refitted at least
//! `WRONG_VALUE_CHANGE` away from the stated one enters the space (a few percent on a dimension
//! is a tolerance, and it can mimic almost anything small).

use crate::diagnose::evidence::compare::{SEPARATION, UNEXPLAINED_RATIO};
use crate::diagnose::evidence::fit::{Dataset, Fitted};

pub const CLOSE_ODDS: f64 = 20.0;
/// What `other` reaches in each channel, noise units RMS: the noise and the model-form
/// tolerance, the level at which a residual is called still missing.
pub const OTHER_FLOOR: f64 = UNEXPLAINED_RATIO;
pub const OTHER_EXTRA_K: usize = 4;
/// The model-form tolerance relative to the gap: the share of the nominal model's excess mean
/// square in a channel that a model may leave there and still count as explaining it.
pub const FORM_SHARE: f64 = 0.1;
/// Log-weight per free parameter.
pub const PENALTY: f64 = 1.5;
/// Log-weight per discovered term for the search among the library's terms: picking the best of
/// some 700 is worth about ln 700 of chance fit.
pub const TERM_SEARCH_PENALTY: f64 = 6.5;

/// What kind of answer a hypothesis is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    None,
    Effects,
    Stated,
    Other,
}

impl Kind {
    /// The kind of a report label: "none", "other", "stated:..." or effect names.
    pub fn of_label(label: &str) -> Kind {
        match label {
            "none" => Kind::None,
            "other" => Kind::Other,
            l if l.starts_with("stated:") => Kind::Stated,
            _ => Kind::Effects,
        }
    }
}

/// Where the evidence puts a hypothesis (module doc).
#[derive(Clone, Debug, PartialEq)]
pub enum Standing {
    /// Passes the evidence rules (or needs none: `none`, a stated value).
    Supported,
    /// A single effect that improves the fit without convincing.
    Weak,
    /// A combination the evidence does not accept: its weight counts for this label.
    CountsFor(String),
    /// Its fit ended at the bound of this parameter's range: its weight counts for `other`.
    AtBound(String),
    /// A discovered model (terms of the correction library on top): evidence for this label (the
    /// effects it keeps, or `other`), whose weight it raises to its own if that is higher, less
    /// `TERM_SEARCH_PENALTY` per term.
    Refines(String),
}

/// A hypothesis offered to the space.
pub struct Candidate<'a> {
    pub fit: &'a Fitted,
    pub standing: Standing,
}

/// A hypothesis's posterior weight.
#[derive(Clone, Debug, PartialEq)]
pub struct Weight {
    pub label: String,
    pub kind: Kind,
    /// After the standings moved weight: what the report shows and the verdict reads.
    pub probability: f64,
    /// Before: the hypothesis's own evidence.
    pub log_weight: f64,
    pub standing: Standing,
}

fn log_weight(big_k: f64, ms_sum: f64, k: usize) -> f64 {
    -big_k * ms_sum - PENALTY * k as f64
}

/// The probability space over `candidates` and `other` (module doc), most probable first.
pub fn probabilities(data: &Dataset, candidates: &[Candidate]) -> Vec<Weight> {
    let raw = |f: &Fitted| -> f64 { f.window.per_channel.iter().map(|c| c.1).sum() };
    let Some(best_index) = (0..candidates.len())
        .min_by(|&a, &b| raw(candidates[a].fit).total_cmp(&raw(candidates[b].fit)))
    else {
        return vec![];
    };
    let best = candidates[best_index].fit;
    // Spikes the screen missed weigh on every hypothesis alike: left out of all of them.
    let mask = data.outliers(&best.prediction);
    let ms = |f: &Fitted| data.masked_ms(&f.prediction, &mask);
    let sum = |m: &[(&str, f64)]| m.iter().map(|c| c.1).sum::<f64>();
    let n_eff = (data.window_rows() as f64 / best.tau).max(2.0);
    let big_k = (0.5 * n_eff).min(CLOSE_ODDS.ln() / (SEPARATION * SEPARATION));
    let ms_best = ms(best);
    let l_best = log_weight(big_k, sum(&ms_best), best.k);
    let mut weights: Vec<Weight> = candidates
        .iter()
        .map(|c| {
            let own = log_weight(big_k, sum(&ms(c.fit)), c.fit.k);
            let d = data.difference(&c.fit.prediction, &best.prediction) / SEPARATION;
            Weight {
                label: c.fit.label(),
                kind: Kind::of_label(&c.fit.label()),
                probability: 0.0,
                log_weight: own.max(l_best - CLOSE_ODDS.ln() * d * d),
                standing: c.standing.clone(),
            }
        })
        .collect();
    let ms_nominal = candidates
        .iter()
        .find(|c| c.fit.hypothesis == crate::diagnose::evidence::hypothesis::Hypothesis::Nominal)
        .map(|c| ms(c.fit))
        .unwrap_or_else(|| ms_best.clone());
    let one_more_part = |base: &Fitted| {
        let ms_part: f64 = ms(base)
            .iter()
            .zip(&ms_nominal)
            .map(|(b, nominal)| b.1.min(other_reach(nominal.1)))
            .sum();
        log_weight(big_k, ms_part, base.k + OTHER_EXTRA_K)
    };
    let other_base = if keeps_accepted_effects(&candidates[best_index]) {
        let w = &mut weights[best_index];
        w.log_weight = w.log_weight.max(one_more_part(best));
        candidates
            .iter()
            .filter(|c| keeps_no_effect(c))
            .map(|c| c.fit)
            .min_by(|a, b| raw(a).total_cmp(&raw(b)))
            .unwrap_or(best)
    } else {
        best
    };
    weights.push(Weight {
        label: "other".into(),
        kind: Kind::Other,
        probability: 0.0,
        log_weight: one_more_part(other_base),
        standing: Standing::Supported,
    });
    refine(&mut weights, candidates);
    normalise(&mut weights);
    weights
}

/// Whether a candidate is a structure of the vocabulary the evidence accepts, or discovered
/// terms on top of one (which `refine` credits to those effects).
fn keeps_accepted_effects(c: &Candidate) -> bool {
    // A discovered model that keeps effects refines their label (`verdict::refined_label`).
    let effects = !c.fit.hypothesis.effects().is_empty();
    match &c.standing {
        Standing::Supported => effects && Kind::of_label(&c.fit.label()) == Kind::Effects,
        Standing::Refines(_) => effects,
        _ => false,
    }
}

/// Whether a candidate keeps no effect of the vocabulary: the nominal model, or discovered terms
/// alone (what `other` may build on when the best model is a structure of the vocabulary).
fn keeps_no_effect(c: &Candidate) -> bool {
    c.fit.hypothesis.effects().is_empty()
        && matches!(Kind::of_label(&c.fit.label()), Kind::None | Kind::Effects)
}

/// The mean square (noise units) `other` reaches in a channel where the nominal model leaves
/// `nominal_ms`: the noise and the absolute model-form floor, or what is left when a model
/// explains all but `FORM_SHARE` of the nominal model's excess there, whichever is more. A
/// model that explains most of a channel's gap is not beaten there by what it leaves: every real
/// rig leaves a few times its noise somewhere, the more the larger the gap.
fn other_reach(nominal_ms: f64) -> f64 {
    (OTHER_FLOOR * OTHER_FLOOR).max(1.0 + FORM_SHARE * (nominal_ms - 1.0))
}

/// Raises each label a discovered model refines to the discovered model's weight (less the
/// search), which itself keeps none.
fn refine(weights: &mut [Weight], candidates: &[Candidate]) {
    for (i, c) in candidates.iter().enumerate() {
        let Standing::Refines(target) = &c.standing else {
            continue;
        };
        let own =
            weights[i].log_weight - TERM_SEARCH_PENALTY * c.fit.hypothesis.terms().len() as f64;
        if let Some(t) = weights.iter_mut().find(|w| &w.label == target) {
            t.log_weight = t.log_weight.max(own);
        }
        weights[i].log_weight = f64::NEG_INFINITY;
    }
}

/// Probabilities from the log-weights, with the standings' weight moved, most probable first.
fn normalise(w: &mut [Weight]) {
    let top = w
        .iter()
        .map(|x| x.log_weight)
        .fold(f64::NEG_INFINITY, f64::max);
    let own: Vec<f64> = w.iter().map(|x| (x.log_weight - top).exp()).collect();
    let total: f64 = own.iter().sum();
    for x in w.iter_mut() {
        x.probability = 0.0;
    }
    for (i, p) in own.iter().enumerate() {
        let to = match &w[i].standing {
            Standing::CountsFor(label) => w.iter().position(|x| &x.label == label),
            Standing::AtBound(_) => w.iter().position(|x| x.kind == Kind::Other),
            _ => None,
        }
        .unwrap_or(i);
        w[to].probability += p / total;
    }
    w.sort_by(|a, b| b.probability.total_cmp(&a.probability));
}

pub fn probability_of(w: &[Weight], label: &str) -> f64 {
    w.iter()
        .find(|x| x.label == label)
        .map(|x| x.probability)
        .unwrap_or(0.0)
}

/// Whether `alt` is close to the leader of `space` (within `CLOSE_ODDS`).
pub fn close_to_leader(space: &[Weight], alt: &Weight) -> bool {
    space
        .first()
        .is_some_and(|lead| alt.probability * CLOSE_ODDS >= lead.probability)
}
