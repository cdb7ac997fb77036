//! The selection rules, all in this file, all relative to the measured noise (none of them knows
//! the answer). Every hypothesis is compared with the one it would replace by the same test:
//!
//! - **convincing** (challenger over incumbent): BIC on the training rows drops by more than
//!   `BIC_MARGIN`, the noise-weighted residual of the held-out rows drops by at least
//!   `HELDOUT_GAIN`, the challenger's prediction differs visibly from the incumbent's (by at least
//!   `SEPARATION` noise standard deviations RMS in some channel), and an effect's main parameter
//!   is not at the "absent" end of its range. The first effect must convince over the nominal
//!   model; a second effect must convince over the first *and* over its own single-effect model
//!   (drop-one: removing either member loses clearly).
//! - **improves**: the BIC margin and some held-out gain, without the rest; such an effect makes
//!   the verdict `inconclusive`, never `named`.
//! - **probabilities**: weights exp(-K sum_ch ms_ch - k/2 ln n_eff) over `none`, every effect
//!   hypothesis and `other`, where ms_ch is a channel's mean squared residual in noise units on
//!   the training rows, k the free parameters and n_eff the training rows over the residuals'
//!   autocorrelation time. K = min(n_eff / 2, ln(CLOSE_ODDS) / SEPARATION^2): the data's
//!   information, capped so that two hypotheses whose predictions differ by `SEPARATION` noise
//!   standard deviations are `CLOSE_ODDS`:1, not certainty (the models are never exact).
//!   `other` (outside the vocabulary, including a wrong stated value) reaches the best
//!   hypothesis's residual down to `OTHER_FLOOR` x noise per channel with `OTHER_EXTRA_K` more
//!   parameters.
//! - **close**: an alternative whose weight is within `CLOSE_ODDS` of the best, or that fits the
//!   held-out rows better than the best, or whose prediction differs from the best's by less
//!   than `SEPARATION`: then the verdict is `ambiguous`.
//! - **visible**: the nominal residual exceeds `NONE_RATIO` x noise in some channel;
//!   **unexplained** flag: the final model still leaves more than `UNEXPLAINED_RATIO` x noise.
//! - **a wrong stated value**: when a single stated parameter, refitted alone and moved by at
//!   least `WRONG_VALUE_CHANGE`, reaches the best effect's residual or is indistinguishable from
//!   it, the verdict is `unexplained` with that suspect first.

use super::fit::{Dataset, Fitted};
use super::select::Suspect;

pub const NONE_RATIO: f64 = 1.5;
pub const UNEXPLAINED_RATIO: f64 = 1.5;
pub const BIC_MARGIN: f64 = 10.0;
pub const HELDOUT_GAIN: f64 = 0.2;
pub const SEPARATION: f64 = 0.5;
pub const CLOSE_ODDS: f64 = 20.0;
pub const OTHER_FLOOR: f64 = 1.2;
pub const OTHER_EXTRA_K: usize = 4;
/// The smallest relative change of a stated value that makes it a suspected mistake.
pub const WRONG_VALUE_CHANGE: f64 = 0.1;
/// Suspects listed in the report: those explaining at least this share of the nominal excess.
pub const SUSPECT_LISTED_PERCENT: f64 = 10.0;

/// How a challenger compares with an incumbent on the data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Comparison {
    pub bic_drop: f64,
    pub heldout_gain: f64,
    /// RMS difference of the two predictions, noise units, worst channel.
    pub contribution: f64,
    pub absent: bool,
}

impl Comparison {
    pub fn of(data: &Dataset, challenger: &Fitted, incumbent: &Fitted) -> Self {
        Comparison {
            bic_drop: incumbent.bic - challenger.bic,
            heldout_gain: 1.0 - challenger.held.rss / incumbent.held.rss.max(1e-300),
            contribution: data.difference(&challenger.prediction, &incumbent.prediction),
            absent: challenger.at_absent_bound(),
        }
    }

    pub fn improves(&self) -> bool {
        !self.absent && self.bic_drop > BIC_MARGIN && self.heldout_gain > 0.0
    }

    pub fn convincing(&self) -> bool {
        self.improves() && self.heldout_gain >= HELDOUT_GAIN && self.contribution >= SEPARATION
    }
}

/// Whether the nominal model's residual stands above the noise.
pub fn visible(nominal: &Fitted) -> bool {
    nominal.window.max_ratio() > NONE_RATIO
}

/// Whether a model still leaves a residual above the noise.
pub fn leaves_residual(f: &Fitted) -> bool {
    f.window.max_ratio() > UNEXPLAINED_RATIO
}

/// Share of the nominal model's excess residual (above the noise floor) that `f` removes, %.
pub fn explains_percent(nominal: &Fitted, f: &Fitted) -> f64 {
    let floor = nominal.train.n as f64;
    let excess = (nominal.train.rss - floor).max(1e-300);
    (100.0 * (nominal.train.rss - f.train.rss) / excess).clamp(0.0, 100.0)
}

/// The weights of the hypotheses and of `other`, per the module doc: (label, probability,
/// log-weight). Comparisons use the log-weights, which never underflow.
pub fn probabilities(data: &Dataset, fits: &[&Fitted]) -> Vec<Weight> {
    let Some(best) = fits.iter().min_by(|a, b| a.bic.total_cmp(&b.bic)) else {
        return vec![];
    };
    let n_eff = (data.train_rows() as f64 / best.tau).max(2.0);
    let k_sep = CLOSE_ODDS.ln() / (SEPARATION * SEPARATION);
    let big_k = (0.5 * n_eff).min(k_sep);
    let log_w = |ms_sum: f64, k: usize| -big_k * ms_sum - 0.5 * k as f64 * n_eff.ln();
    let mut logs: Vec<(String, f64)> = fits
        .iter()
        .map(|f| {
            let ms: f64 = f.train.per_channel.iter().map(|c| c.1).sum();
            (f.label(), log_w(ms, f.k))
        })
        .collect();
    let floor = OTHER_FLOOR * OTHER_FLOOR;
    let ms_other: f64 = best.train.per_channel.iter().map(|c| c.1.min(floor)).sum();
    logs.push(("other".into(), log_w(ms_other, best.k + OTHER_EXTRA_K)));
    let top = logs.iter().map(|l| l.1).fold(f64::NEG_INFINITY, f64::max);
    let total: f64 = logs.iter().map(|l| (l.1 - top).exp()).sum();
    logs.into_iter()
        .map(|(label, l)| Weight {
            probability: (l - top).exp() / total,
            log_weight: l,
            label,
        })
        .collect()
}

/// A hypothesis's posterior weight.
#[derive(Clone, Debug, PartialEq)]
pub struct Weight {
    pub label: String,
    pub probability: f64,
    pub log_weight: f64,
}

fn find<'a>(w: &'a [Weight], label: &str) -> Option<&'a Weight> {
    w.iter().find(|x| x.label == label)
}

pub fn probability_of(w: &[Weight], label: &str) -> f64 {
    find(w, label).map(|x| x.probability).unwrap_or(0.0)
}

/// Whether `alt` comes close to `best` on this data (per the module doc).
pub fn close(data: &Dataset, w: &[Weight], alt: &Fitted, best: &Fitted) -> bool {
    let la = find(w, &alt.label()).map(|x| x.log_weight);
    let lb = find(w, &best.label()).map(|x| x.log_weight);
    let by_weight = matches!((la, lb), (Some(a), Some(b)) if a + CLOSE_ODDS.ln() >= b);
    // The held-out rows ranking the alternative first contradict the training rows' verdict.
    let by_heldout = alt.held.rss < best.held.rss;
    by_weight || by_heldout || data.difference(&alt.prediction, &best.prediction) < SEPARATION
}

/// Whether a suspect (a stated value refitted alone) explains the data as well as `best`. Only
/// a value at least `WRONG_VALUE_CHANGE` away from the stated one counts as a mistake in the test
/// log: a few percent on a dimension is a tolerance, and it can mimic almost anything small.
pub fn suspect_rivals(data: &Dataset, suspect: &Suspect, best: &Fitted) -> bool {
    let moved = (suspect.would_be / suspect.stated).ln().abs() >= WRONG_VALUE_CHANGE.ln_1p();
    moved
        && (suspect.fit.train.rss <= best.train.rss
            || data.difference(&suspect.fit.prediction, &best.prediction) < SEPARATION)
}
