//! What each part of a final model is worth on the rows no fit saw: per measured channel, the
//! held-out RMS (noise units) of the model with the part and without it. The parts are the
//! effects of the vocabulary it names, the terms it carries from beyond the vocabulary, and the
//! calibration of the declared values (the model replayed with them at their stated values).

use crate::diagnose::evidence::fit::{self, Dataset, Fitted, Rows, Score};
use crate::diagnose::evidence::hypothesis::Hypothesis;
use crate::diagnose::evidence::terms::{form_name, TermForm};
use crate::effects::Effect;
use rayon::prelude::*;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PartKind {
    Effect,
    Term,
    Calibration,
}

impl PartKind {
    pub fn name(self) -> &'static str {
        match self {
            PartKind::Effect => "effect",
            PartKind::Term => "term",
            PartKind::Calibration => "calibration",
        }
    }
}

/// One part: per measured channel, held-out RMS over noise with it and without it.
#[derive(Clone, Debug, PartialEq)]
pub struct PartGain {
    pub part: String,
    pub kind: PartKind,
    pub channels: Vec<(&'static str, f64, f64)>,
}

impl PartGain {
    fn of(part: String, kind: PartKind, with: &Score, without: &Score) -> PartGain {
        let channels = with
            .per_channel
            .iter()
            .map(|&(c, ms, _)| (c, ms.sqrt(), without.channel_ms(c).sqrt()))
            .collect();
        PartGain {
            part,
            kind,
            channels,
        }
    }
}

/// `h` without effect `e` (the nominal model when nothing else is left); None for a hypothesis
/// that holds no effects.
fn without_effect(h: &Hypothesis, e: Effect) -> Option<Hypothesis> {
    let rest = |v: &[Effect]| -> Vec<Effect> { v.iter().copied().filter(|&x| x != e).collect() };
    Some(match h {
        Hypothesis::Effects(v) if v.len() == 1 => Hypothesis::Nominal,
        Hypothesis::Effects(v) => Hypothesis::Effects(rest(v)),
        Hypothesis::Corrected(i, v) if v.len() == 1 => Hypothesis::Suspect(*i),
        Hypothesis::Corrected(i, v) => Hypothesis::Corrected(*i, rest(v)),
        Hypothesis::Discovered(v, t) => Hypothesis::Discovered(rest(v), t.clone()),
        _ => return None,
    })
}

/// The fit of `h`: from `pool` when a stage fitted it, else fitted here from `f`'s values for
/// the parameters the two share (the check of a kept part by taking it out).
fn fit_of(data: &Dataset, h: &Hypothesis, f: &Fitted, pool: &[&Fitted]) -> Option<Fitted> {
    if let Some(found) = pool.iter().find(|x| &x.hypothesis == h) {
        return Some((*found).clone());
    }
    let start: Option<Vec<f64>> = data.free(h).iter().map(|p| f.value_of(p.index)).collect();
    fit::fit(data, h, &start.into_iter().collect::<Vec<_>>())
}

/// Every part of `f` (module doc). `terms_without` holds `f` without each of its terms, as the
/// discovery fitted them; `pool` every fit the stages made.
pub fn gains(
    data: &Dataset,
    f: &Fitted,
    pool: &[&Fitted],
    terms_without: &[(TermForm, Fitted)],
) -> Vec<PartGain> {
    // Each effect's structure without it is its own fit: they run side by side, collected in
    // the effects' order (the same report with any number of threads).
    let mut out: Vec<PartGain> = f
        .hypothesis
        .effects()
        .par_iter()
        .filter_map(|&e| {
            let w = fit_of(data, &without_effect(&f.hypothesis, e)?, f, pool)?;
            Some(PartGain::of(
                e.name().into(),
                PartKind::Effect,
                &f.held,
                &w.held,
            ))
        })
        .collect();
    for (t, w) in terms_without {
        let name = format!("{}:{}", t.balance.name(), form_name(t));
        out.push(PartGain::of(name, PartKind::Term, &f.held, &w.held));
    }
    if let Some(stated) = with_stated_declared(data, f) {
        let name = "calibrated declared values".to_string();
        out.push(PartGain::of(name, PartKind::Calibration, &f.held, &stated));
    }
    out
}

/// The held-out score of `f` replayed with its declared values at the stated ones; None when it
/// calibrates none.
fn with_stated_declared(data: &Dataset, f: &Fitted) -> Option<Score> {
    let declared = data.uncertain_indices();
    if !f.free.iter().any(|p| declared.contains(&p.index)) {
        return None;
    }
    let stated = &data.parts[0].rec.params;
    let values: Vec<f64> = f
        .free
        .iter()
        .zip(&f.values)
        .map(|(p, &v)| {
            if declared.contains(&p.index) {
                stated.get(p.index)
            } else {
                v
            }
        })
        .collect();
    let pred = data.predict(&f.hypothesis, &f.free, &values)?;
    Some(data.score(&pred, Rows::Held))
}
