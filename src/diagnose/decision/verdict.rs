//! The decision: every hypothesis weighed with its standing, the probability space and the
//! verdict it gives (the space in `rules`, the verdict read from it here), the model the report's `final` is, the alternatives and
//! what separates them, the two hypotheses a next test must separate, and the sentence that
//! says why.

use crate::diagnose::decision::rules::{self, Candidate, Kind, Standing, Weight};
use crate::diagnose::evidence::compare::{self, Comparison};
use crate::diagnose::evidence::fit::{Dataset, Fitted};
use crate::diagnose::evidence::hypothesis::Hypothesis;
use crate::diagnose::search::select::{Structures, Suspect};
use crate::effects::Effect;
use crate::model::params::parameter_info;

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

/// An alternative to the answer, with what would tell them apart (None: `other`, which has no
/// fit of its own).
#[derive(Clone, Debug)]
pub struct Alternative {
    pub label: String,
    pub fit: Option<Fitted>,
    pub separated_by: String,
}

#[derive(Clone, Debug)]
pub struct Selection {
    pub verdict: Verdict,
    /// The hypothesis that leads, when it is effects of the vocabulary: the report's `final`.
    pub winner: Option<Fitted>,
    pub alternatives: Vec<Alternative>,
    /// The space, most probable first.
    pub probabilities: Vec<Weight>,
    /// The two hypotheses the next test must separate, when the data cannot.
    pub contest: Option<(Fitted, Fitted)>,
    /// One sentence: why this verdict.
    pub reason: String,
    /// When a stated value corrected with an effect on top leads: that fit.
    pub after_correction: Option<Fitted>,
}

/// Everything the verdict is decided from.
pub struct Evidence<'a> {
    pub data: &'a Dataset<'a>,
    pub nominal: &'a Fitted,
    pub singles: &'a [Fitted],
    pub structures: &'a Structures,
    pub suspects: &'a [Suspect],
    /// A suspect corrected with each effect on top (fitted when a stated value is in play).
    pub corrected: &'a [Fitted],
    /// What discovery found beyond the vocabulary, when it ran (from the nominal model and
    /// from the vocabulary's accepted structure).
    pub discovered: Vec<&'a Fitted>,
}

/// The label a discovered model is evidence for: the effects it keeps, or `other`.
pub fn refined_label(discovered: &Fitted) -> String {
    let effects = discovered.hypothesis.effects();
    if effects.is_empty() {
        "other".into()
    } else {
        Hypothesis::Effects(effects.to_vec()).label()
    }
}

/// The fitted sub-structure of one effect fewer with the lowest BIC: where an unsupported
/// combination's weight goes.
fn best_part(ev: &Evidence, f: &Fitted) -> String {
    let effects = f.hypothesis.effects();
    effects
        .iter()
        .filter_map(|drop| {
            let rest: Vec<Effect> = effects.iter().copied().filter(|e| e != drop).collect();
            ev.structures.find(ev.singles, &rest)
        })
        .min_by(|a, b| a.bic.total_cmp(&b.bic))
        .map(|p| p.label())
        .unwrap_or_else(|| "none".into())
}

/// Every hypothesis weighed, once each, with its standing (`rules`, module doc).
pub fn candidates<'a>(ev: &'a Evidence) -> Vec<Candidate<'a>> {
    let data = ev.data;
    let mut out = vec![Candidate {
        fit: ev.nominal,
        standing: Standing::Supported,
    }];
    for f in ev.singles {
        let c = Comparison::of(data, f, ev.nominal);
        let standing = if c.convincing() {
            Standing::Supported
        } else if c.improves() {
            Standing::Weak
        } else {
            Standing::CountsFor("none".into())
        };
        out.push(Candidate { fit: f, standing });
    }
    for f in ev.structures.chain.iter().skip(1) {
        out.push(Candidate {
            fit: f,
            standing: Standing::Supported,
        });
    }
    for f in &ev.structures.tried {
        if !out.iter().any(|c| c.fit.label() == f.label()) {
            out.push(Candidate {
                fit: f,
                standing: Standing::CountsFor(best_part(ev, f)),
            });
        }
    }
    for s in ev.suspects.iter().filter(|s| s.moved()) {
        out.push(Candidate {
            fit: &s.fit,
            standing: Standing::Supported,
        });
    }
    for f in ev.corrected {
        let alone = ev
            .suspects
            .iter()
            .find(|s| matches!(f.hypothesis, Hypothesis::Corrected(i, _) if i == s.index));
        let standing = match alone {
            Some(s) if !Comparison::of(data, f, &s.fit).convincing() => {
                Standing::CountsFor(s.fit.label())
            }
            _ => Standing::Supported,
        };
        out.push(Candidate { fit: f, standing });
    }
    for &f in &ev.discovered {
        out.push(Candidate {
            fit: f,
            standing: Standing::Refines(refined_label(f)),
        });
    }
    // A declared (uncertain) value at its bound is a finding about that value, said in the
    // report and never carried; the hypothesis keeps its weight. Its own parameters at a bound
    // (an effect's range, a suspect's search range) make it count for `other`, unless the
    // evidence does not support it over its part: then it counts for that part whatever its
    // added effect's values do, as the data does not need that effect (tier 2 rec04 of the
    // independent recordings: droop with a 71 N friction beside it, its static ratio at 4,
    // predicted what droop alone does, and took a ninth of the weight to `other`).
    let uncertain = data.uncertain_indices();
    for c in out
        .iter_mut()
        .filter(|c| !matches!(c.standing, Standing::CountsFor(_)))
    {
        let own = c
            .fit
            .bounds_reached(&uncertain)
            .into_iter()
            .find(|b| !uncertain.contains(&b.index));
        if let Some(b) = own {
            c.standing = Standing::AtBound(parameter_info(b.index).name.to_string());
        }
    }
    out
}

/// The verdict and what goes with it.
pub fn decide(ev: &Evidence) -> Selection {
    let cands = candidates(ev);
    let space = rules::probabilities(ev.data, &cands);
    let verdict = verdict(&space);
    let fit_of = |label: &str| {
        cands
            .iter()
            .find(|c| c.fit.label() == label)
            .map(|c| c.fit.clone())
    };
    let lead = &space[0];
    let winner = (lead.kind == Kind::Effects)
        .then(|| fit_of(&lead.label))
        .flatten();
    let lead_fit = fit_of(&lead.label);
    let alternatives: Vec<Alternative> = space[1..]
        .iter()
        .filter(|w| rules::close_to_leader(&space, w) && w.probability > 0.0)
        .map(|w| Alternative {
            label: w.label.clone(),
            separated_by: separation(lead_fit.as_ref(), fit_of(&w.label).as_ref()),
            fit: fit_of(&w.label),
        })
        .collect();
    let contest = match (&lead_fit, alternatives.iter().find_map(|a| a.fit.clone())) {
        (Some(a), Some(b)) if verdict != Verdict::Named && verdict != Verdict::None => {
            Some((a.clone(), b))
        }
        _ => None,
    };
    let after_correction = lead_fit
        .clone()
        .filter(|f| matches!(f.hypothesis, Hypothesis::Corrected(..)));
    Selection {
        reason: reason(ev, verdict, &space, winner.as_ref()),
        verdict,
        winner,
        alternatives,
        probabilities: space,
        contest,
        after_correction,
    }
}

fn separation(lead: Option<&Fitted>, alt: Option<&Fitted>) -> String {
    match (lead, alt) {
        (Some(a), Some(b)) => a.hypothesis.separated_from(&b.hypothesis),
        _ => "nothing of the vocabulary: a test that excites what the best model leaves (the discovered terms say where)".into(),
    }
}

/// What the final model still leaves, said in the sentence when it is visible.
pub fn still_missing_clause(f: &Fitted) -> String {
    let (channel, ratio) = f.window.worst_channel();
    if ratio > compare::UNEXPLAINED_RATIO {
        format!(
            "; something is still missing: the final model leaves {ratio:.1} x noise in {channel}"
        )
    } else {
        String::new()
    }
}

/// The sentence of a `named` verdict: the leader, and what `carried` (the model the report
/// carries: the winner, or the winner with discovered terms) still leaves.
fn named_reason(lead: &Weight, carried: Option<&Fitted>) -> String {
    format!(
        "{} (p = {:.2}) explains the disagreement and no other hypothesis comes close{}",
        lead.label,
        lead.probability,
        carried.map(still_missing_clause).unwrap_or_default()
    )
}

impl Selection {
    /// Says what the final model still leaves, once it is known (discovered terms on top of the
    /// winner leave less than the winner alone).
    pub fn with_final(mut self, final_fit: &Fitted) -> Selection {
        if self.verdict == Verdict::Named {
            if let Some(lead) = self.probabilities.first() {
                self.reason = named_reason(lead, Some(final_fit));
            }
        }
        self
    }
}

/// The sentence of the verdict, from the space (so that the two never disagree).
fn reason(ev: &Evidence, verdict: Verdict, space: &[Weight], winner: Option<&Fitted>) -> String {
    let lead = &space[0];
    let p = |w: &Weight| format!("{} (p = {:.2})", w.label, w.probability);
    let second = space.get(1);
    match verdict {
        Verdict::Named => named_reason(lead, winner),
        Verdict::Ambiguous => format!(
            "{} and {} both explain this recording: odds of {:.0}:1 are within the {:.0}:1 this data must give to tell two hypotheses apart",
            p(lead),
            second.map(p).unwrap_or_default(),
            second.map_or(1.0, |w| lead.probability / w.probability.max(1e-300)),
            rules::CLOSE_ODDS
        ),
        Verdict::Inconclusive => match lead.kind {
            Kind::None => format!(
                "the nominal model is the most probable, but {} comes close: the data cannot tell whether it is there",
                second.map(p).unwrap_or_default()
            ),
            _ => format!(
                "{} improves the fit, but too little against the noise or not on the held-out rows to name it",
                p(lead)
            ),
        },
        Verdict::Unexplained if lead.kind == Kind::Stated => {
            let name = lead
                .label
                .trim_start_matches("stated:")
                .split('+')
                .next()
                .unwrap_or("");
            let rest = lead.label.split_once('+').map(|(_, e)| e);
            if let Some(part) = hardware_part(name) {
                return format!(
                    "the sidecar states no {part}, yet one explains the recording better than any effect (p = {:.2}): if the rig has one, state it ({name}) and its other values",
                    lead.probability
                );
            }
            format!(
                "the stated value of {name} explains the recording better than any effect ({}): check it before adding an effect{}",
                p(lead),
                rest.map(|e| format!("; with it corrected, {e} explains the rest"))
                    .unwrap_or_default()
            )
        }
        Verdict::Unexplained => unexplained_reason(ev, space),
        Verdict::None => "the nominal model agrees with the recording to within the noise".into(),
    }
}

/// The hardware a hardware suspect's parameter stands for (None for a stated value).
fn hardware_part(name: &str) -> Option<&'static str> {
    let index = crate::model::params::variable_by_name(name)?.index;
    match index {
        crate::model::params::param::VALVE_COMPENSATOR_MARGIN => {
            Some("pressure compensator on the valve")
        }
        crate::model::params::param::COUNTERBALANCE_CRACKING_PRESSURE => {
            Some("counterbalance valve")
        }
        _ => None,
    }
}

fn unexplained_reason(ev: &Evidence, space: &[Weight]) -> String {
    // The closest is the best-scoring hypothesis of its own standing: a combination the
    // evidence did not accept counts for a smaller one and is never the one named here.
    let best = space
        .iter()
        .filter(|w| w.kind != Kind::Other && w.log_weight.is_finite())
        .filter(|w| !matches!(w.standing, Standing::CountsFor(_)))
        .max_by(|a, b| a.log_weight.total_cmp(&b.log_weight))
        .map(|w| w.label.clone())
        .unwrap_or_else(|| "none".into());
    let said = crate::diagnose::evidence::hypothesis::readable_label(&best);
    let bound = space.iter().find_map(|w| match &w.standing {
        Standing::AtBound(name) if w.label == best => Some(name.clone()),
        _ => None,
    });
    let leaves = ev
        .singles
        .iter()
        .chain(&ev.structures.tried)
        .chain(ev.suspects.iter().map(|s| &s.fit))
        .chain(ev.corrected)
        .chain(std::iter::once(ev.nominal))
        .find(|f| f.label() == best)
        .map(|f| {
            let (c, r) = f.window.worst_channel();
            format!(", still leaves {r:.1} x noise in {c}")
        })
        .unwrap_or_default();
    let declared = |name: &str| {
        ev.data
            .parts
            .iter()
            .any(|p| p.rec.uncertain.iter().any(|(n, _, _)| n == name))
    };
    let why = match bound {
        Some(name) if declared(&name) => format!(
            "; {name} ends at the bound of its declared range: the range or the model is wrong"
        ),
        Some(name) => format!(
            "; {name} ends at the bound of the range the effect allows it: the effect in that form is not what is missing"
        ),
        None => String::new(),
    };
    format!(
        "no hypothesis of the vocabulary accounts for the residual (other p = {:.2}): the closest, {said}{leaves}{why}",
        rules::probability_of(space, "other")
    )
}

/// The verdict: a function of the space alone (`rules`' module doc). `space` is most probable first.
pub fn verdict(space: &[Weight]) -> Verdict {
    let Some(lead) = space.first() else {
        return Verdict::None;
    };
    let close: Vec<&Weight> = space[1..]
        .iter()
        .filter(|w| rules::close_to_leader(space, w))
        .collect();
    match lead.kind {
        Kind::Other | Kind::Stated => Verdict::Unexplained,
        Kind::None if close.iter().any(|w| w.kind == Kind::Effects) => Verdict::Inconclusive,
        Kind::None => Verdict::None,
        Kind::Effects if lead.standing == Standing::Weak => Verdict::Inconclusive,
        Kind::Effects => match close.first() {
            None => Verdict::Named,
            Some(w) if w.kind == Kind::None => Verdict::Inconclusive,
            Some(_) => Verdict::Ambiguous,
        },
    }
}
