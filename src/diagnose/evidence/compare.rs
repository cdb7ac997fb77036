//! The selection rules: how a challenger compares with the structure it would replace, relative
//! to the measured noise (none of them knows the answer). The search accepts a structure by
//! them; the decision weighs what it accepted (`decision::rules`).
//!
//! **Accepted structures.** Every hypothesis is compared with the one it
//! would replace by the same test, *convincing*: BIC on the training rows drops by more than
//! `BIC_MARGIN`, the noise-weighted residual of the held-out rows drops by at least
//! `HELDOUT_GAIN`, the challenger's prediction differs visibly from the incumbent's (by at least
//! `SEPARATION` noise standard deviations RMS in some channel), no measured channel's held-out
//! residual grows beyond what the noise allows (`never_worse`: no channel is bought with
//! another), and an effect's main parameter is not at the "absent" end of its range. The first effect must convince over the nominal model;
//! each further effect (up to `MAX_EFFECTS`) over the structure it extends *and* over every
//! structure that lacks one of its members (drop-one). A single effect that only *improves*
//! (the BIC margin and some held-out gain, without the rest) stays weak.
//!
//! **Visible**: the nominal residual exceeds `NONE_RATIO` x noise in some channel; **still
//! missing**: the final model leaves more than `UNEXPLAINED_RATIO` x noise.

use super::bar::{ratio_of_bic, Bar};
use super::fit::{Dataset, Fitted};

pub const NONE_RATIO: f64 = 1.5;
pub const UNEXPLAINED_RATIO: f64 = 1.5;
pub const BIC_MARGIN: f64 = 10.0;
pub const HELDOUT_GAIN: f64 = 0.2;
/// Scatters of a held-out mean square that a channel may lose and still count as no worse.
pub const HELD_SLACK: f64 = 3.0;
pub const SEPARATION: f64 = 0.5;
/// The share of `HELDOUT_GAIN` a challenger must still be able to gain on the training rows
/// for its fit to be finished (`bar_over`). A loose necessary condition of convincing, not the
/// rule: the held-out rows are others, and a drifting effect gains more late than early.
pub const TRAINING_SHARE_OF_GAIN: f64 = 0.25;
/// Effects a structure may hold.
pub const MAX_EFFECTS: usize = 3;
/// The smallest relative change of a stated value that makes it a suspected mistake.
pub const WRONG_VALUE_CHANGE: f64 = 0.1;

/// How a challenger compares with an incumbent on the data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Comparison {
    pub bic_drop: f64,
    pub heldout_gain: f64,
    /// RMS difference of the two predictions, noise units, worst channel.
    pub contribution: f64,
    pub absent: bool,
    /// Whether it predicts the held-out rows no worse in any channel (`never_worse`).
    pub never_worse: bool,
}

impl Comparison {
    pub fn of(data: &Dataset, challenger: &Fitted, incumbent: &Fitted) -> Self {
        Comparison {
            bic_drop: incumbent.bic - challenger.bic,
            heldout_gain: 1.0 - challenger.held.rss / incumbent.held.rss.max(1e-300),
            contribution: data.difference(&challenger.prediction, &incumbent.prediction),
            absent: challenger.at_absent_bound(),
            never_worse: never_worse(challenger, incumbent),
        }
    }

    pub fn improves(&self) -> bool {
        !self.absent && self.bic_drop > BIC_MARGIN && self.heldout_gain > 0.0
    }

    /// Improves, by enough on the held-out rows and visibly, and buys no channel with another.
    pub fn convincing(&self) -> bool {
        self.improves()
            && self.heldout_gain >= HELDOUT_GAIN
            && self.contribution >= SEPARATION
            && self.never_worse
    }
}

/// What a challenger to `incumbent` with `k` free values must be able to reach for its fit to be
/// finished: a BIC `BIC_MARGIN` below the incumbent's and below `best` (a challenger in hand
/// that convinces), and `TRAINING_SHARE_OF_GAIN` of `HELDOUT_GAIN` off its training residual.
pub fn bar_over(incumbent: &Fitted, k: usize, best: f64) -> Bar<'_> {
    let bic = (incumbent.bic - BIC_MARGIN).min(best);
    let by_bic = ratio_of_bic(bic, k, incumbent.bic, incumbent.k, incumbent.train.n);
    Bar {
        against: &incumbent.prediction,
        ratio: by_bic.min(1.0 - TRAINING_SHARE_OF_GAIN * HELDOUT_GAIN),
    }
}

/// Whether `challenger` predicts the held-out rows at least as well as `incumbent` in every
/// measured channel, within what the noise allows: a mean square over n rows with
/// autocorrelation time tau scatters by sqrt(2 tau / n) of itself, and `HELD_SLACK` of those
/// (against at least the noise) are not a loss.
pub fn never_worse(challenger: &Fitted, incumbent: &Fitted) -> bool {
    let tau = challenger.tau.max(incumbent.tau).max(1.0);
    challenger.held.per_channel.iter().all(|&(name, ms, n)| {
        let before = incumbent.held.channel_ms(name);
        let scatter = (2.0 * tau / (n.max(1) as f64)).sqrt() * before.max(1.0);
        ms <= before + HELD_SLACK * scatter
    })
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
