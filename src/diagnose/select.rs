//! The fitting and selection stages: every single effect, the stated parameters as suspects,
//! pairs on top of the best effect, and the verdict, each by the rules of `rules.rs`.

use super::effects::{Effect, ALL};
use super::fit::{fit, Dataset, Fitted, Rows};
use super::hypothesis::{suspects, Hypothesis};
use super::recording::Mode;
use super::rules::{self, Comparison};
use rayon::prelude::*;

/// How many second effects are tried on top of the first: the best of the single fits.
pub const PAIR_PARTNERS: usize = 3;
/// How many suspects, after a two-point screen, get a full fit.
const SUSPECTS_FITTED: usize = 5;
/// The screen's relative probe step.
const SUSPECT_PROBE: f64 = 0.05;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    Named,
    Ambiguous,
    Inconclusive,
    Unexplained,
    None,
}

impl Verdict {
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Named => "named",
            Verdict::Ambiguous => "ambiguous",
            Verdict::Inconclusive => "inconclusive",
            Verdict::Unexplained => "unexplained",
            Verdict::None => "none",
        }
    }
}

/// An alternative to the answer, with what would tell them apart.
#[derive(Clone, Debug)]
pub struct Alternative {
    pub fit: Fitted,
    pub separated_by: String,
}

/// A stated parameter that alone would explain part of the nominal residual.
#[derive(Clone, Debug)]
pub struct Suspect {
    pub fit: Fitted,
    pub index: usize,
    pub stated: f64,
    pub would_be: f64,
    pub explains_percent: f64,
}

#[derive(Clone, Debug)]
pub struct Selection {
    pub verdict: Verdict,
    /// The model the report's `final` is: the named effects (or, when ambiguous, the best).
    pub winner: Option<Fitted>,
    pub alternatives: Vec<Alternative>,
    pub probabilities: Vec<rules::Weight>,
    /// The two hypotheses the next test must separate, when the data cannot.
    pub contest: Option<(Fitted, Fitted)>,
    /// One sentence: why this verdict.
    pub reason: String,
    /// When a wrong stated value is the answer: what explains the rest once it is corrected.
    pub after_correction: Option<Fitted>,
}

/// Fits every effect of the vocabulary alone, in parallel; `progress` hears of each.
pub fn fit_singles(data: &Dataset, progress: &(dyn Fn(&str) + Sync)) -> Vec<Fitted> {
    let mut fits: Vec<Fitted> = ALL
        .par_iter()
        .filter_map(|&e| {
            let f = fit(data, &Hypothesis::Effects(vec![e]), &[]);
            progress(e.name());
            f
        })
        .collect();
    fits.sort_by(|a, b| a.bic.total_cmp(&b.bic));
    fits
}

/// Screens every stated parameter by a Gauss-Newton step from its stated value (one simulation
/// each: the predicted drop of the residual), then fits the most promising alone from that step.
pub fn fit_suspects(data: &Dataset, nominal: &Fitted) -> Vec<Suspect> {
    let rec = data.parts[0].rec;
    let closed = rec.mode == Mode::ClosedLoop;
    let calibrated: Vec<f64> = nominal.values.clone();
    let r0 = data.residuals(Some(&nominal.prediction), Rows::Train);
    let candidates = suspects(&rec.params, &data.uncertain_indices(), closed);
    let mut screened: Vec<(f64, Hypothesis, f64)> = candidates
        .par_iter()
        .filter_map(|h| {
            let Hypothesis::Suspect(i) = h else {
                return None;
            };
            let stated = rec.params.get(*i);
            let mut v = vec![stated * (1.0 + SUSPECT_PROBE)];
            v.extend(&calibrated);
            let free = data.free(h);
            let pred = data.predict_rows(h, &free, &v, Rows::Train);
            let r = data.residuals(pred.as_ref(), Rows::Train);
            let j = (r - &r0) / SUSPECT_PROBE;
            let (jr, jj) = (j.dot(&r0), j.norm_squared());
            if jj.is_nan() || jj <= 0.0 {
                return None;
            }
            let step = (-jr / jj).clamp(-0.75, 3.0);
            Some((jr * jr / jj, h.clone(), stated * (1.0 + step)))
        })
        .collect();
    screened.sort_by(|a, b| b.0.total_cmp(&a.0));
    screened.truncate(SUSPECTS_FITTED);
    let mut out: Vec<Suspect> = screened
        .par_iter()
        .filter_map(|(_, h, start)| {
            let mut s = vec![*start];
            s.extend(&calibrated);
            let f = fit(data, h, &[s])?;
            let Hypothesis::Suspect(index) = *h else {
                return None;
            };
            Some(Suspect {
                stated: rec.params.get(index),
                would_be: f.params.get(index),
                explains_percent: rules::explains_percent(nominal, &f),
                index,
                fit: f,
            })
        })
        .collect();
    out.sort_by(|a, b| a.fit.train.rss.total_cmp(&b.fit.train.rss));
    out
}

/// Pairs of the first effect with the `PAIR_PARTNERS` next-best single effects (by BIC), started
/// from the first's fitted values.
pub fn fit_pairs(
    data: &Dataset,
    first: &Fitted,
    singles: &[Fitted],
    progress: &(dyn Fn(&str) + Sync),
) -> Vec<Fitted> {
    let Some(&lead) = first.hypothesis.effects().first() else {
        return vec![];
    };
    let partners: Vec<Effect> = singles
        .iter()
        .filter_map(|f| f.hypothesis.effects().first().copied())
        .filter(|&e| e != lead)
        .take(PAIR_PARTNERS)
        .collect();
    partners
        .par_iter()
        .filter_map(|&e| {
            let h = Hypothesis::Effects(vec![lead, e]);
            let free = data.free(&h);
            let n_lead = lead.parameters().len();
            let start: Vec<f64> = free
                .iter()
                .enumerate()
                .map(|(i, p)| {
                    if i < n_lead {
                        first.values[i]
                    } else if let Some(u) = first.free.iter().position(|q| q.index == p.index) {
                        first.values[u]
                    } else {
                        p.scan.get(p.scan.len() / 2).copied().unwrap_or(p.lo)
                    }
                })
                .collect();
            let f = fit(data, &h, &[start]);
            progress(&h.label());
            f
        })
        .collect()
}

/// The first effect: the best single effect (by BIC) that convinces over the nominal model.
pub fn first_effect<'a>(
    data: &Dataset,
    nominal: &Fitted,
    singles: &'a [Fitted],
) -> Option<&'a Fitted> {
    singles
        .iter()
        .filter(|f| Comparison::of(data, f, nominal).convincing())
        .min_by(|a, b| a.bic.total_cmp(&b.bic))
}

/// The single effect fitted for `e`.
fn single(singles: &[Fitted], e: Effect) -> Option<&Fitted> {
    singles.iter().find(|f| f.hypothesis.effects() == [e])
}

/// The best pair that convinces over the first effect and over its other member alone.
pub fn accepted_pair(
    data: &Dataset,
    first: &Fitted,
    singles: &[Fitted],
    pairs: &[Fitted],
) -> Option<Fitted> {
    pairs
        .iter()
        .filter(|p| Comparison::of(data, p, first).convincing())
        .filter(|p| {
            let other = p.hypothesis.effects()[1];
            single(singles, other).is_some_and(|s| Comparison::of(data, p, s).convincing())
        })
        .min_by(|a, b| a.bic.total_cmp(&b.bic))
        .cloned()
}

fn alternatives_to(
    data: &Dataset,
    probs: &[rules::Weight],
    winner: &Fitted,
    pool: &[&Fitted],
) -> Vec<Alternative> {
    let mut alts: Vec<Alternative> = pool
        .iter()
        .filter(|f| f.hypothesis != winner.hypothesis)
        // Its own members were beaten by the drop-one test; pairs holding it failed the pair rule.
        .filter(|f| {
            !winner.hypothesis.contains(&f.hypothesis) && !f.hypothesis.contains(&winner.hypothesis)
        })
        .filter(|f| !f.at_absent_bound() && rules::close(data, probs, f, winner))
        .map(|f| Alternative {
            separated_by: winner.hypothesis.separated_from(&f.hypothesis),
            fit: (*f).clone(),
        })
        .collect();
    alts.sort_by(|a, b| {
        rules::probability_of(probs, &b.fit.label())
            .total_cmp(&rules::probability_of(probs, &a.fit.label()))
    });
    alts
}

/// Everything the verdict is decided from.
pub struct Evidence<'a> {
    pub data: &'a Dataset<'a>,
    pub nominal: &'a Fitted,
    pub singles: &'a [Fitted],
    pub pairs: &'a [Fitted],
    pub suspects: &'a [Suspect],
}

/// The verdict, by the rules of `rules.rs`.
pub fn decide(ev: &Evidence) -> Selection {
    let data = ev.data;
    let mut pool: Vec<&Fitted> = vec![ev.nominal];
    pool.extend(ev.singles.iter());
    pool.extend(ev.pairs.iter());
    let probabilities = rules::probabilities(data, &pool);
    let visible = rules::visible(ev.nominal);
    let best_single = first_effect(data, ev.nominal, ev.singles);
    let improving: Vec<&Fitted> = ev
        .singles
        .iter()
        .filter(|f| Comparison::of(data, f, ev.nominal).improves())
        .collect();
    let sel = |verdict, winner: Option<Fitted>, alternatives, contest, reason: String| Selection {
        verdict,
        winner,
        alternatives,
        probabilities: probabilities.clone(),
        contest,
        reason,
        after_correction: None,
    };
    let Some(first) = best_single else {
        let top_suspect = ev.suspects.first().filter(|s| s.explains_percent >= 50.0);
        if let (true, Some(s)) = (visible, top_suspect) {
            let contest = improving.first().map(|f| ((*f).clone(), s.fit.clone()));
            return sel(Verdict::Unexplained, None, vec![], contest, format!(
                "no effect of the vocabulary accounts for the residual; the stated value of {} would explain {:.0} % of it",
                crate::model::params::parameter_info(s.index).name, s.explains_percent));
        }
        if let Some(&f) = improving.first() {
            let alts = improving
                .iter()
                .map(|f| Alternative {
                    separated_by: f.hypothesis.separated_from(&Hypothesis::Nominal),
                    fit: (*f).clone(),
                })
                .collect();
            return sel(Verdict::Inconclusive, None, alts, Some((f.clone(), ev.nominal.clone())), format!(
                "{} improves the fit, but too little against the noise or not on the held-out rows to name it",
                f.label()));
        }
        return if visible {
            sel(Verdict::Unexplained, None, vec![], None,
                "the residual stands above the noise and no effect of the vocabulary accounts for it".into())
        } else {
            sel(
                Verdict::None,
                None,
                vec![],
                None,
                "the nominal model agrees with the recording to within the noise".into(),
            )
        };
    };
    let winner = accepted_pair(data, first, ev.singles, ev.pairs).unwrap_or_else(|| first.clone());
    let alternatives = alternatives_to(data, &probabilities, &winner, &pool[1..]);
    if let Some(s) = ev
        .suspects
        .first()
        .filter(|s| rules::suspect_rivals(data, s, &winner))
    {
        // The effects stay on the table, with what tells them apart; the next test separates the
        // two best effects when there are two (a stated value is checked on the rig itself).
        let contest = match alternatives.first() {
            Some(a) => (winner.clone(), a.fit.clone()),
            None => (winner.clone(), s.fit.clone()),
        };
        let mut alts = vec![Alternative {
            separated_by: s.fit.hypothesis.separated_from(&winner.hypothesis),
            fit: winner.clone(),
        }];
        alts.extend(alternatives);
        let reason = format!(
            "the stated value of {} alone explains the recording as well as {}: check it before adding an effect",
            crate::model::params::parameter_info(s.index).name,
            winner.label()
        );
        return sel(Verdict::Unexplained, None, alts, Some(contest), reason);
    }
    if let Some(a) = alternatives.first() {
        let contest = Some((winner.clone(), a.fit.clone()));
        let reason = format!(
            "{} and {} explain this recording about equally well",
            winner.label(),
            a.fit.label()
        );
        return sel(
            Verdict::Ambiguous,
            Some(winner),
            alternatives,
            contest,
            reason,
        );
    }
    let reason = format!(
        "{} explains the disagreement and no other hypothesis comes close",
        winner.label()
    );
    sel(Verdict::Named, Some(winner), vec![], None, reason)
}

/// With the first suspect corrected, the effect that explains what is left (convincing over the
/// suspect alone), if any: fitted only when the verdict blames a stated value.
pub fn after_correction(data: &Dataset, sel: &Selection, suspects: &[Suspect]) -> Option<Fitted> {
    let s = suspects.first()?;
    if sel.verdict != Verdict::Unexplained || !rules::leaves_residual(&s.fit) {
        return None;
    }
    ALL.par_iter()
        .filter_map(|&e| {
            let h = Hypothesis::Corrected(s.index, vec![e]);
            let free = data.free(&h);
            // The scan of the effect, with the suspect where its own fit left it.
            let extra: Vec<Vec<f64>> = e.parameters()[0]
                .scan
                .iter()
                .map(|&main| {
                    free.iter()
                        .enumerate()
                        .map(|(i, p)| match i {
                            0 => s.fit.values[0],
                            1 => main,
                            _ => match data.uncertain.iter().position(|u| u.index == p.index) {
                                Some(u) => data.uncertain_start[u],
                                None => p.scan.first().copied().unwrap_or(p.lo),
                            },
                        })
                        .collect()
                })
                .collect();
            fit(data, &h, &extra)
        })
        .filter(|f| Comparison::of(data, f, &s.fit).convincing())
        .min_by(|a, b| a.bic.total_cmp(&b.bic))
}
