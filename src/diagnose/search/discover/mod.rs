//! Beyond the vocabulary: when neither an effect nor a stated value explains the residual, find
//! the form of what is missing among the terms of the correction library (`evidence::terms`), fit it
//! by simulation error over every measured channel (as an effect is fitted, never by
//! differentiating noisy signals), and keep the terms that pass an effect's evidence rules
//! (`evidence::compare`). Forward selection from the nominal model over the library's terms and the
//! vocabulary's effects alike, one member at a time, each convincing over the model it extends;
//! then drop-one over every member.
//!
//! spectrum (the frequencies the current model's residual shows) -> screen (one simulation per
//! library term: the Gauss-Newton drop of the training residual, first with the Jacobian kept
//! over the first half of a long log's training rows, then the `RESCREENED` best as the fits
//! replay, over all of them; then the drifting twins of the best) -> fit (the most promising
//! terms, and every effect not yet in, Levenberg-Marquardt over every channel) -> accept the one
//! with the lowest BIC that convinces -> again, up to `MAX_TERMS` terms -> drop-one.

mod spectrum;

use crate::diagnose::evidence::compare::{self, Comparison};
use crate::diagnose::evidence::fit::{fit, fit_below, Dataset, Fitted, ModelAt, Rows};
use crate::diagnose::evidence::hypothesis::Hypothesis;
use crate::diagnose::evidence::replay::Jacobians;
use crate::diagnose::evidence::terms::{self, coefficient_limit, typical_magnitude, TermForm};
use crate::effects::FitParameter;
use crate::model::correction::{Balance, Form};
use rayon::prelude::*;

/// Terms a discovery adds at most.
pub const MAX_TERMS: usize = 3;
/// Screened terms that get a full fit.
const FITTED: usize = 6;
/// Terms of the first screen (over the first training rows) screened again over all of them.
const RESCREENED: usize = 40;
/// Best-screened forms whose drifting twin is screened too.
const TWINS: usize = 8;
/// Drifting twins fitted at most, beside the `FITTED` best screened.
const FITTED_TWINS: usize = 2;
/// How much better than its steady form a drifting twin must screen to be fitted (what it
/// explains of the residual, or what it leaves, by this factor).
const TWIN_MARGIN: f64 = 1.2;
/// The screen's probe, a share of the term's coefficient limit.
const PROBE: f64 = 0.02;
/// A probe replayed alone (it could not be taken along its base's steps) may take this many
/// times its base's integrator steps per row: a probe is a small change of its base, and one
/// that makes the model unstable takes ever shorter steps until each row's own bound stops it
/// (the real fatigue rig's drifting velocity term in the force balance: 4 million steps, 4.7 s,
/// to fail at 35 s of 55, its base 11 steps per row).
const PROBE_WORK: f64 = 10.0;
/// Two terms whose effects on the training residual have a cosine beyond this act alike on
/// the recording: the data cannot give each its own coefficient, so they are one term.
pub const ALIKE: f64 = 0.98;

/// What discovery found: the final model (the vocabulary's effects that survive, with the
/// accepted terms), and the model each accepted term extended.
#[derive(Clone, Debug)]
pub struct Discovery {
    pub fit: Fitted,
    /// For each term of `fit`, `fit` without it (its share and held-out gain are taken against).
    pub without: Vec<(TermForm, Fitted)>,
    /// (kept, dropped): terms that acted alike on this recording, the simpler one kept.
    pub alike: Vec<(TermForm, TermForm)>,
    /// The largest |cosine| between two kept terms' effects on the training residual.
    pub largest_alikeness: Option<f64>,
}

impl Discovery {
    /// Each term with its slot's first parameter and what it does in words, from the fitted
    /// coefficient and frequency.
    pub fn described(&self) -> Vec<(TermForm, usize, String)> {
        let p = &self.fit.params;
        let scales = crate::model::correction::Scales::new(p);
        self.fit
            .hypothesis
            .term_slots()
            .into_iter()
            .map(|(t, slot)| {
                (
                    t,
                    slot,
                    terms::describe(&t, p.get(slot + 1), p.get(slot + 2), &scales),
                )
            })
            .collect()
    }
}

/// The hypothesis `base` with `extra` terms on top.
fn extended(base: &Hypothesis, extra: &[TermForm]) -> Hypothesis {
    let mut terms = base.terms().to_vec();
    terms.extend_from_slice(extra);
    Hypothesis::Discovered(base.effects().to_vec(), terms)
}

/// Values for `h`'s free parameters: `base`'s where it has the parameter, `extra`'s where given
/// (parameter index, value), 0 otherwise.
fn values_for(data: &Dataset, h: &Hypothesis, base: &Fitted, extra: &[(usize, f64)]) -> Vec<f64> {
    data.free(h)
        .iter()
        .map(|p| {
            base.value_of(p.index)
                .or_else(|| extra.iter().find(|e| e.0 == p.index).map(|e| e.1))
                .unwrap_or(0.0)
        })
        .collect()
}

/// A screened term: the predicted drop of the training residual and the start it suggests.
struct Screened {
    gain: f64,
    term: TermForm,
    start: Vec<f64>,
}

/// The coefficient's (and a sinusoid's phase's) parameter index of the last term of `h`.
fn last_term_parameters(data: &Dataset, h: &Hypothesis, base: &Fitted) -> Vec<usize> {
    data.free(h)
        .iter()
        .map(|p| p.index)
        .filter(|i| !base.free.iter().any(|q| q.index == *i))
        .collect()
}

/// How the screen measures: over which rows, replayed how, the residual a term is to explain
/// there (`r0`, the base's fit) and the base replayed as the probes are, which a probe's residual
/// is differenced with (`replayed`; None: replayed as the fits are, `r0` itself).
struct ScreenBase {
    rows: Rows,
    jacobians: Jacobians,
    r0: nalgebra::DVector<f64>,
    replayed: Option<nalgebra::DVector<f64>>,
    /// The work bound of each part's probe replayed alone (`PROBE_WORK`).
    work: Vec<u64>,
}

impl ScreenBase {
    /// Over every training row, replayed as the fits are: the base's own prediction.
    fn of(data: &Dataset, base: &Fitted) -> Self {
        ScreenBase {
            rows: Rows::Train,
            jacobians: Jacobians::EveryStep,
            r0: data.residuals(Some(&base.prediction), Rows::Train),
            replayed: None,
            work: data.work_bound(&base.prediction, Rows::Train, PROBE_WORK),
        }
    }

    /// The first screen's: over the first training rows, with the Jacobian kept
    /// (`Jacobians::Kept`, about 0.6 of the work of a replay). None when the base fails replayed
    /// so.
    fn first(data: &Dataset, base: &Fitted) -> Option<Self> {
        let (rows, jacobians) = (Rows::TrainStart, Jacobians::Kept);
        Some(ScreenBase {
            rows,
            jacobians,
            r0: data.residuals(Some(&base.prediction), rows),
            replayed: Some(data.replayed_residuals(
                &base.hypothesis,
                &base.free,
                &base.values,
                rows,
                jacobians,
            )?),
            work: data.work_bound(&base.prediction, rows, PROBE_WORK),
        })
    }

    /// The base's residual a probe's is differenced with.
    fn base_replayed(&self) -> &nalgebra::DVector<f64> {
        self.replayed.as_ref().unwrap_or(&self.r0)
    }
}

/// One term's screen: `term` added to `base` at a small coefficient (a sinusoid at phase 0 and
/// a quarter period, for amplitude and phase), with what its Gauss-Newton step needs.
struct Probes {
    term: TermForm,
    hypothesis: Hypothesis,
    free: Vec<FitParameter>,
    coef: usize,
    phase: Option<usize>,
    frequency: Option<(usize, f64)>,
    probe: f64,
    /// The free values of each probe replay: one, a sinusoid's two.
    values: Vec<Vec<f64>>,
}

impl Probes {
    fn of(data: &Dataset, base: &Fitted, term: TermForm) -> Option<Self> {
        let hypothesis = extended(&base.hypothesis, &[term]);
        let new = last_term_parameters(data, &hypothesis, base);
        // A sinusoid's frequency starts at its peak (`enable` set it) and its phase is screened.
        let (coef, phase) = (*new.first()?, new.get(2).copied());
        let frequency = new.get(1).map(|&i| (i, term.frequency_hz()));
        let probe = PROBE * typical_magnitude(term.balance);
        let at = |ph: f64| {
            let mut extra = vec![(coef, probe)];
            extra.extend(frequency);
            if let Some(i) = phase {
                extra.push((i, ph));
            }
            values_for(data, &hypothesis, base, &extra)
        };
        let mut values = vec![at(0.0)];
        if phase.is_some() {
            values.push(at(0.5 * std::f64::consts::PI));
        }
        Some(Probes {
            term,
            free: data.free(&hypothesis),
            hypothesis,
            coef,
            phase,
            frequency,
            probe,
            values,
        })
    }

    /// The term screened from its probes' residuals (in `values`' order): one Gauss-Newton step
    /// from coefficient 0. None where a probe's replay failed: its residual is no column of a
    /// Jacobian (a failed replay's residuals are one large constant, whose "drop" is the same
    /// for every failing term, and ranked them first).
    fn screened(
        &self,
        data: &Dataset,
        base: &Fitted,
        sb: &ScreenBase,
        residuals: &[Option<nalgebra::DVector<f64>>],
    ) -> Option<Screened> {
        let column = |k: usize| -> Option<nalgebra::DVector<f64>> {
            let r = residuals.get(k)?.as_ref()?;
            Some((r - sb.base_replayed()) / self.probe)
        };
        let (a, gain_s) = step(&column(0)?, &sb.r0);
        let (c, ph) = match self.phase {
            None => (a, None),
            Some(_) => {
                let (b, _) = step(&column(1)?, &sb.r0);
                ((a * a + b * b).sqrt(), Some(b.atan2(a)))
            }
        };
        let limit = 0.9 * coefficient_limit(&self.term, &data.parts[0].rec.params);
        let mut extra = vec![(self.coef, c.clamp(-limit, limit))];
        extra.extend(self.frequency);
        if let (Some(i), Some(p)) = (self.phase, ph) {
            extra.push((i, p));
        }
        let gain = gain_s.max(0.0);
        (gain.is_finite() && gain > 0.0).then(|| Screened {
            gain,
            term: self.term,
            start: values_for(data, &self.hypothesis, base, &extra),
        })
    }

    fn model_at(&self, k: usize) -> ModelAt<'_> {
        ModelAt {
            hypothesis: &self.hypothesis,
            free: &self.free,
            values: &self.values[k],
        }
    }
}

/// Probe replays one replay of the base leads (`Dataset::replayed_residuals_along`): each keeps
/// its trace of the screened rows until all are done, and the base is replayed once per this
/// many, a sixteenth of a replay per probe. A fixed number, so that which probes share a
/// leader, and with it every result, does not depend on the number of threads.
const PROBES_PER_LEAD: usize = 16;

/// Each of `terms` screened over `sb`'s rows (None: not screened), in `terms`' order. The probe
/// replays are taken along the base's replay: they differ from it by their term alone, at
/// about half the cost of a replay made alone; one that cannot be taken along is made alone,
/// within `PROBE_WORK` of its base's work.
fn screen_each(
    data: &Dataset,
    base: &Fitted,
    sb: &ScreenBase,
    terms: &[TermForm],
) -> Vec<Option<Screened>> {
    let probes: Vec<Option<Probes>> = terms.iter().map(|&t| Probes::of(data, base, t)).collect();
    let replays: Vec<(usize, usize)> = probes
        .iter()
        .enumerate()
        .filter_map(|(i, p)| Some((i, p.as_ref()?)))
        .flat_map(|(i, p)| (0..p.values.len()).map(move |k| (i, k)))
        .collect();
    let lead = ModelAt {
        hypothesis: &base.hypothesis,
        free: &base.free,
        values: &base.values,
    };
    let residuals: Vec<Option<nalgebra::DVector<f64>>> = replays
        .par_chunks(PROBES_PER_LEAD)
        .flat_map_iter(|chunk| {
            let members: Vec<ModelAt> = chunk
                .iter()
                .filter_map(|&(i, k)| Some(probes[i].as_ref()?.model_at(k)))
                .collect();
            let along = data.replayed_residuals_along(lead, &members, sb.rows, sb.jacobians);
            let mut followed = along.map_or_else(|| vec![None; members.len()], |a| a.1);
            let alone =
                |m: &ModelAt| data.replayed_residuals_within(*m, sb.rows, sb.jacobians, &sb.work);
            for (slot, m) in followed.iter_mut().zip(&members) {
                if slot.is_none() {
                    *slot = alone(m);
                }
            }
            followed
        })
        .collect();
    let mut at = 0;
    probes
        .iter()
        .map(|p| {
            let p = p.as_ref()?;
            let own = &residuals[at..at + p.values.len()];
            at += p.values.len();
            p.screened(data, base, sb, own)
        })
        .collect()
}

/// The Gauss-Newton coefficient and the residual drop it predicts along `j`.
fn step(j: &nalgebra::DVector<f64>, r0: &nalgebra::DVector<f64>) -> (f64, f64) {
    let (jr, jj) = (j.dot(r0), j.norm_squared());
    if jj.is_nan() || jj <= 0.0 {
        return (0.0, 0.0);
    }
    (-jr / jj, jr * jr / jj)
}

/// Every library term not yet in `base` whose balance has a free slot.
fn open_terms(data: &Dataset, base: &Fitted) -> Vec<TermForm> {
    let rec = data.parts[0].rec;
    let supply_varies = rec.params.get(crate::model::param::SUPPLY_MODEL) != 0.0;
    let freqs = spectrum::peaks(data, base);
    let have = base.hypothesis.terms();
    terms::library(supply_varies, &freqs)
        .into_iter()
        .filter(|t| !have.contains(t))
        .filter(|t| {
            have.iter().filter(|h| h.balance == t.balance).count() < crate::model::correction::SLOTS
        })
        .collect()
}

/// The drifting twins of the `TWINS` best-screened forms that have one, not yet in `base`, and
/// of every variable itself in their balances, are screened; returns how many, and the
/// `FITTED_TWINS` best of those that screen better than their steady form by `TWIN_MARGIN` (in
/// what they explain of the training residual, or in what they leave of it): a
/// coefficient that changes during the test shows first as its form at the mean value, and a
/// twin that does no better than its form is that form extrapolated (fitted beside the steady
/// forms, never instead of them).
fn drifting_twins(
    data: &Dataset,
    base: &Fitted,
    sb: &ScreenBase,
    screened: &[Screened],
) -> (usize, Vec<Screened>) {
    let twin_of = |t: &TermForm| {
        let twin = TermForm {
            form: t.form.drifting()?,
            ..*t
        };
        (!base.hypothesis.terms().contains(&twin)).then_some(twin)
    };
    let mut pairs: Vec<(TermForm, f64)> = screened
        .iter()
        .filter_map(|s| Some((twin_of(&s.term)?, s.gain)))
        .take(TWINS)
        .collect();
    // A gain that changes in time (a coil or the oil warming) is each variable itself drifting,
    // in the balances the best forms are in: screened whether or not its steady form ranks.
    let balances: std::collections::BTreeSet<Balance> =
        pairs.iter().map(|(t, _)| t.balance).collect();
    let steady_forms: Vec<TermForm> = balances
        .iter()
        .flat_map(|&balance| {
            crate::model::correction::VARS.map(|v| {
                TermForm::steady(
                    balance,
                    Form::Unary(v, crate::model::correction::Shape::Linear),
                )
            })
        })
        .collect();
    // A steady form the library's first screen left out is screened here, over the same rows.
    let unscreened: Vec<TermForm> = steady_forms
        .iter()
        .filter(|t| {
            let known =
                screened.iter().any(|s| s.term == **t) || base.hypothesis.terms().contains(t);
            !known && twin_of(t).is_some()
        })
        .copied()
        .collect();
    let more = screen_terms(data, base, sb, &unscreened);
    let steady_gain = |t: &TermForm| {
        screened
            .iter()
            .chain(&more)
            .find(|s| s.term == *t)
            .map_or(0.0, |s| s.gain)
    };
    for steady in steady_forms {
        if let Some(twin) = twin_of(&steady).filter(|t| pairs.iter().all(|p| p.0 != *t)) {
            pairs.push((twin, steady_gain(&steady)));
        }
    }
    // Better by the margin in what it explains or in what it leaves: a steady form that takes
    // most of a drifting coefficient's residual (its mean value) leaves the drift to the twin.
    let total = sb.r0.norm_squared();
    let better = |twin: f64, steady: f64| {
        twin > TWIN_MARGIN * steady || total - steady > TWIN_MARGIN * (total - twin)
    };
    let twin_terms: Vec<TermForm> = pairs.iter().map(|p| p.0).collect();
    let mut twins: Vec<Screened> = screen_each(data, base, sb, &twin_terms)
        .into_iter()
        .zip(&pairs)
        .filter_map(|(s, &(_, steady))| s.filter(|s| better(s.gain, steady)))
        .collect();
    twins.sort_by(|a, b| b.gain.total_cmp(&a.gain));
    twins.truncate(FITTED_TWINS);
    (pairs.len(), twins)
}

/// The forms beside `form` on a finer grid than the library's: a saturation's knees within a
/// tenth of its scale either way in hundredths (a knee a hundredth off already moves a state that
/// lives near it, a pressure held at its standing value), a play's widths between its grid
/// neighbours in quarter octaves (the library's widths double).
fn finer(form: Form) -> Vec<Form> {
    match form {
        Form::Beyond(v, knee) => (knee.saturating_sub(9).max(1)..=(knee + 9).min(99))
            .filter(|&k| k != knee)
            .map(|k| Form::Beyond(v, k))
            .collect(),
        Form::Play(v, w) | Form::Slack(v, w) => {
            let mut widths: Vec<u8> = (-3..=3)
                .map(|k| (f64::from(w) * 2f64.powf(f64::from(k) / 4.0)).round())
                .filter(|&x| (1.0..=99.0).contains(&x))
                .map(|x| x as u8)
                .filter(|&x| x != w)
                .collect();
            widths.dedup();
            let same = |x: u8| match form {
                Form::Play(..) => Form::Play(v, x),
                _ => Form::Slack(v, x),
            };
            widths.into_iter().map(same).collect()
        }
        _ => vec![],
    }
}

/// Each saturation among `screened` at the knee on the finer grid (`finer`) that screens best;
/// a play both at its library width and at its best finer one. A play's screen is a
/// linearisation that favours the clearance itself, where the rig's contact adds its own
/// compliance to it: both are fitted.
fn refine_steps(
    data: &Dataset,
    base: &Fitted,
    sb: &ScreenBase,
    screened: Vec<Screened>,
) -> Vec<Screened> {
    let refine = |s: Screened| -> Vec<Screened> {
        let forms: Vec<TermForm> = finer(s.term.form)
            .into_iter()
            .map(|form| TermForm { form, ..s.term })
            .collect();
        let best = screen_each(data, base, sb, &forms)
            .into_iter()
            .flatten()
            .max_by(|a, b| a.gain.total_cmp(&b.gain));
        match best {
            Some(b) if b.gain > s.gain => match s.term.form {
                Form::Beyond(..) => vec![b],
                _ => vec![s, b],
            },
            _ => vec![s],
        }
    };
    let mut out: Vec<Screened> = vec![];
    for s in screened.into_iter().flat_map(refine) {
        if !out.iter().any(|o| o.term == s.term) {
            out.push(s);
        }
    }
    out
}

/// Each of `terms` screened over `sb`'s rows, best first.
fn screen_terms(
    data: &Dataset,
    base: &Fitted,
    sb: &ScreenBase,
    terms: &[TermForm],
) -> Vec<Screened> {
    let mut screened: Vec<Screened> = screen_each(data, base, sb, terms)
        .into_iter()
        .flatten()
        .collect();
    screened.sort_by(|a, b| b.gain.total_cmp(&a.gain));
    screened
}

/// The library's open terms, first screened cheaply (`ScreenBase::first`), and the
/// `RESCREENED` best of those again as the fits see them (`all`), best first; how many were
/// screened.
fn screen_library(data: &Dataset, base: &Fitted, all: &ScreenBase) -> (usize, Vec<Screened>) {
    let terms = open_terms(data, base);
    let first = ScreenBase::first(data, base);
    let best: Vec<TermForm> = screen_terms(data, base, first.as_ref().unwrap_or(all), &terms)
        .into_iter()
        .take(RESCREENED)
        .map(|s| s.term)
        .collect();
    (terms.len(), screen_terms(data, base, all, &best))
}

/// The best member to add to `base`: the library's terms screened, the most promising fitted,
/// and every effect of the vocabulary not yet in; the one with the lowest BIC among those that
/// convince over `base`. A candidate that cannot reach the bar of being chosen
/// (`compare::bar_over` `base` and the best effect fitted before) is given up on the way: it
/// could only have lost.
fn next_member(
    data: &Dataset,
    base: &Fitted,
    singles: &[Fitted],
    progress: &(dyn Fn(&str) + Sync),
) -> Option<Fitted> {
    let sb = ScreenBase::of(data, base);
    let (library_screened, mut screened) = if base.hypothesis.terms().len() < MAX_TERMS {
        screen_library(data, base, &sb)
    } else {
        (0, vec![])
    };
    let (twins_screened, twins) = drifting_twins(data, base, &sb, &screened);
    progress(&format!(
        "{} library terms screened",
        library_screened + twins_screened
    ));
    screened.truncate(FITTED);
    let mut screened = refine_steps(data, base, &sb, screened);
    screened.extend(twins);
    let mut tries: Vec<(Hypothesis, Vec<f64>)> = screened
        .into_iter()
        .map(|s| (extended(&base.hypothesis, &[s.term]), s.start))
        .collect();
    let (fitted, mut effects) = effect_tries(data, base, singles);
    tries.append(&mut effects);
    let to_beat = bic_to_beat(data, base, &fitted);
    let mut fits: Vec<Fitted> = tries
        .par_iter()
        .filter_map(|(h, start)| {
            let bar = compare::bar_over(base, data.free(h).len(), to_beat);
            fit_below(data, h, std::slice::from_ref(start), Some(bar))
        })
        .collect();
    fits.extend(fitted);
    fits.into_iter()
        .filter(|f| Comparison::of(data, f, base).convincing())
        .min_by(|a, b| a.bic.total_cmp(&b.bic))
}

/// The BIC a new member must end below to be chosen: the best of `fitted` that convinces over
/// `base` (the lowest BIC is chosen); infinite when none does.
fn bic_to_beat(data: &Dataset, base: &Fitted, fitted: &[Fitted]) -> f64 {
    fitted
        .iter()
        .filter(|f| Comparison::of(data, f, base).convincing())
        .map(|f| f.bic)
        .fold(f64::INFINITY, f64::min)
}

/// Each effect of the vocabulary not yet in `base` added to it, to be fitted from `base`'s
/// values; where `base` is the nominal model, the vocabulary's own fit of the effect alone
/// (`singles`) instead: the same structure from the same calibration, fitted already.
fn effect_tries(
    data: &Dataset,
    base: &Fitted,
    singles: &[Fitted],
) -> (Vec<Fitted>, Vec<(Hypothesis, Vec<f64>)>) {
    let have = base.hypothesis.effects();
    let (mut fitted, mut tries) = (vec![], vec![]);
    if have.len() >= compare::MAX_EFFECTS {
        return (fitted, tries);
    }
    let from_nominal = have.is_empty() && base.hypothesis.terms().is_empty();
    for e in data.open_effects().iter().filter(|e| !have.contains(e)) {
        let mut effects = have.to_vec();
        effects.push(*e);
        let alone = Hypothesis::Effects(effects.clone());
        let h = Hypothesis::Discovered(effects, base.hypothesis.terms().to_vec());
        match singles
            .iter()
            .find(|f| from_nominal && f.hypothesis == alone)
        {
            Some(f) => fitted.push(Fitted {
                hypothesis: h,
                ..f.clone()
            }),
            None => {
                let start = values_for(data, &h, base, &[]);
                tries.push((h, start));
            }
        }
    }
    (fitted, tries)
}

/// `f` without its member `drop` (an effect or a term), refitted from `f`'s values.
fn without(data: &Dataset, f: &Fitted, drop: Member) -> Option<Fitted> {
    let h = match drop {
        Member::Effect(e) => Hypothesis::Discovered(
            f.hypothesis
                .effects()
                .iter()
                .copied()
                .filter(|x| *x != e)
                .collect(),
            f.hypothesis.terms().to_vec(),
        ),
        Member::Term(t) => Hypothesis::Discovered(
            f.hypothesis.effects().to_vec(),
            f.hypothesis
                .terms()
                .iter()
                .copied()
                .filter(|x| *x != t)
                .collect(),
        ),
    };
    if h.terms().is_empty() && h.effects().is_empty() {
        return None;
    }
    let start = values_for(data, &h, f, &[]);
    fit(data, &h, &[start])
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Member {
    Effect(crate::effects::Effect),
    Term(TermForm),
}

fn members(f: &Fitted) -> Vec<Member> {
    let mut m: Vec<Member> = f
        .hypothesis
        .effects()
        .iter()
        .map(|&e| Member::Effect(e))
        .collect();
    m.extend(f.hypothesis.terms().iter().map(|&t| Member::Term(t)));
    m
}

/// Drops, one at a time, a member the rest of the model does as well without: `f` must convince
/// over the model lacking it.
fn drop_one(data: &Dataset, mut f: Fitted) -> Fitted {
    loop {
        // Every member's refit side by side; the first in order that `f` does not convince over.
        let rests: Vec<Option<Fitted>> = members(&f)
            .par_iter()
            .map(|&m| without(data, &f, m))
            .collect();
        let weak = rests
            .into_iter()
            .flatten()
            .find(|rest| !Comparison::of(data, &f, rest).convincing());
        match weak {
            Some(rest) if !rest.hypothesis.terms().is_empty() => f = rest,
            _ => return f,
        }
    }
}

/// Discovery from each of `starts` in turn (the nominal model, the vocabulary's accepted
/// structure): the discoveries that found terms, in the order of their starts. `singles`: the
/// vocabulary's fits of each effect alone. A start that an earlier discovery passed through (the
/// nominal model's first member is often the accepted effect, fitted alike) would walk that
/// discovery's path from there on: its result is that discovery's, taken, not searched again.
pub fn discover_from(
    data: &Dataset,
    starts: &[&Fitted],
    nominal: &Fitted,
    singles: &[Fitted],
    progress: &(dyn Fn(&str) + Sync),
) -> Vec<Discovery> {
    let mut walks: Vec<(Vec<Fitted>, Option<Discovery>)> = vec![];
    let mut found = vec![];
    for &start in starts {
        let earlier = walks
            .iter()
            .find(|(path, _)| path.iter().any(|f| same_model(f, start)));
        let result = match earlier {
            Some((_, result)) => result.clone(),
            None => {
                let path = walk(data, start, singles, progress);
                let result = path.last().and_then(|end| finish(data, end, nominal));
                walks.push((path, result.clone()));
                result
            }
        };
        found.extend(result);
    }
    found
}

/// Whether two fits are one model at the same values, whatever kind of hypothesis names it
/// (the effects alone, or the same effects with no term): discovery goes on from either alike.
fn same_model(a: &Fitted, b: &Fitted) -> bool {
    let parts = |h: &Hypothesis| match h {
        Hypothesis::Effects(_) | Hypothesis::Discovered(..) => {
            Some((h.effects().to_vec(), h.terms().to_vec()))
        }
        _ => None,
    };
    let same_values = a.values.len() == b.values.len()
        && a.values
            .iter()
            .zip(&b.values)
            .all(|(x, y)| x.to_bits() == y.to_bits());
    let of_a = parts(&a.hypothesis);
    of_a.is_some() && of_a == parts(&b.hypothesis) && a.free == b.free && same_values
}

/// The models discovery passes through from `start`, one member added at a time while a
/// residual remains: `start` first, where it ended last.
fn walk(
    data: &Dataset,
    start: &Fitted,
    singles: &[Fitted],
    progress: &(dyn Fn(&str) + Sync),
) -> Vec<Fitted> {
    let mut path = vec![start.clone()];
    loop {
        let current = &path[path.len() - 1];
        if !compare::leaves_residual(current) {
            return path;
        }
        let Some(f) = next_member(data, current, singles, progress) else {
            return path;
        };
        progress(&f.label());
        path.push(f);
    }
}

/// A discovery's end (`current`) made its result: its weak members dropped, its terms at a
/// bound and the alike ones resolved; None when no term of the library is left.
fn finish(data: &Dataset, current: &Fitted, nominal: &Fitted) -> Option<Discovery> {
    let base = nominal;
    if current.hypothesis.terms().is_empty() {
        return None;
    }
    let current = current.clone();
    // The one kept of two alike terms is refitted alone and may then end at its bound.
    let fit = without_terms_at_bound(data, drop_one(data, current), base)?;
    let (fit, alike, largest_alikeness) = one_of_alike(data, fit);
    let fit = without_terms_at_bound(data, fit, base)?;
    let alike = kept_alike(&fit, alike);
    let without: Vec<(TermForm, Fitted)> = fit
        .hypothesis
        .terms()
        .par_iter()
        .map(|&t| {
            let rest = without(data, &fit, Member::Term(t)).unwrap_or_else(|| base.clone());
            (t, rest)
        })
        .collect();
    Some(Discovery {
        fit,
        without,
        alike,
        largest_alikeness,
    })
}

/// `f` without the terms whose coefficient ended at the limit of its range (or whose interval
/// reaches it), and then those whose interval contains zero, refitted: a term at its limit says the form is not what is missing (or not
/// alone), and is never carried. A term
/// at the balance's typical size is first fitted again with the rig's reach as its range, and
/// kept if it then convinces over the model without it. None when no term is left.
fn without_terms_at_bound(data: &Dataset, mut f: Fitted, nominal: &Fitted) -> Option<Fitted> {
    loop {
        let slots = f.hypothesis.term_slots();
        if let Some(&(t, _)) = slots
            .iter()
            .find(|(_, slot)| f.at_either_bound(slot + 1) || f.interval_reaches_an_end(slot + 1))
        {
            f = match with_wider_range(data, &f, t, nominal) {
                Some(wide) => wide,
                None => without(data, &f, Member::Term(t))?,
            };
            continue;
        }
        // Inside its range, a coefficient whose interval contains zero is no term the data
        // supports. (At a bound its interval says nothing yet: the wider range decides.)
        let Some(&(t, _)) = slots
            .iter()
            .find(|(_, slot)| f.interval_contains_zero(slot + 1))
        else {
            break;
        };
        f = without(data, &f, Member::Term(t))?;
    }
    (!f.hypothesis.terms().is_empty()).then_some(f)
}

/// The pairs of `alike` whose kept term `f` still carries, that term as `f` carries it (its
/// range may have widened since).
fn kept_alike(f: &Fitted, alike: Vec<(TermForm, TermForm)>) -> Vec<(TermForm, TermForm)> {
    alike
        .into_iter()
        .filter_map(|(kept, dropped)| {
            let now = f.hypothesis.terms().iter().find(|t| t.same_form(&kept))?;
            Some((*now, dropped))
        })
        .collect()
}

/// `f` with term `t`'s range widened to the rig's reach and refitted from `f`'s values, if that
/// range is wider and the refit convinces over the model without `t` (`nominal` when `t` is
/// all there is).
fn with_wider_range(data: &Dataset, f: &Fitted, t: TermForm, nominal: &Fitted) -> Option<Fitted> {
    let wide = terms::widened(&t, &data.parts[0].rec.params)?;
    let swapped: Vec<TermForm> = f
        .hypothesis
        .terms()
        .iter()
        .map(|&x| if x == t { wide } else { x })
        .collect();
    let h = Hypothesis::Discovered(f.hypothesis.effects().to_vec(), swapped);
    let start = values_for(data, &h, f, &[]);
    let refit = fit(data, &h, &[start])?;
    let rest = without(data, f, Member::Term(t)).unwrap_or_else(|| nominal.clone());
    Comparison::of(data, &refit, &rest)
        .convincing()
        .then_some(refit)
}

/// How the training residual moves per unit of each term's coefficient at `f`'s values (one
/// simulation per term): the columns of the fit's Jacobian that belong to the terms.
fn term_columns(data: &Dataset, f: &Fitted) -> Vec<(TermForm, nalgebra::DVector<f64>)> {
    let r0 = data.residuals(Some(&f.prediction), Rows::Train);
    let free = data.free(&f.hypothesis);
    let base = values_for(data, &f.hypothesis, f, &[]);
    f.hypothesis
        .term_slots()
        .into_par_iter()
        .filter_map(|(t, slot)| {
            let u = free.iter().position(|p| p.index == slot + 1)?;
            let delta = PROBE * typical_magnitude(t.balance);
            let mut v = base.clone();
            v[u] += delta;
            Some((
                t,
                residual_column(data, &f.hypothesis, &free, &v, &r0, delta)?,
            ))
        })
        .collect()
}

/// How the training residual moves per unit of a coefficient that `v` holds `delta` beyond the
/// values `r0` was predicted at (one simulation): a column of the fit's Jacobian. The screen
/// takes it for a term not yet fitted, the alikeness test for the terms fitted.
fn residual_column(
    data: &Dataset,
    h: &Hypothesis,
    free: &[FitParameter],
    v: &[f64],
    r0: &nalgebra::DVector<f64>,
    delta: f64,
) -> Option<nalgebra::DVector<f64>> {
    let pred = data.predict_rows(h, free, v, Rows::Train)?;
    Some((data.residuals(Some(&pred), Rows::Train) - r0) / delta)
}

/// The two terms of `columns` that act most alike, and their |cosine|.
fn most_alike(columns: &[(TermForm, nalgebra::DVector<f64>)]) -> Option<(TermForm, TermForm, f64)> {
    let mut best: Option<(TermForm, TermForm, f64)> = None;
    for (i, (a, ca)) in columns.iter().enumerate() {
        for (b, cb) in &columns[i + 1..] {
            let cos = (ca.dot(cb) / (ca.norm() * cb.norm()).max(1e-300)).abs();
            if best.is_none_or(|x| cos > x.2) {
                best = Some((*a, *b, cos));
            }
        }
    }
    best
}

/// One term, once: while two terms of `f` act alike on this recording (`ALIKE`), the less simple
/// one (later in the library's order of forms) is dropped and the rest refitted.
fn one_of_alike(data: &Dataset, mut f: Fitted) -> (Fitted, Vec<(TermForm, TermForm)>, Option<f64>) {
    let mut alike = vec![];
    loop {
        let pair = most_alike(&term_columns(data, &f));
        let Some((a, b, cos)) = pair.filter(|p| p.2 > ALIKE) else {
            return (f, alike, pair.map(|p| p.2));
        };
        let (keep, drop) = if a.form <= b.form { (a, b) } else { (b, a) };
        match without(data, &f, Member::Term(drop)) {
            Some(rest) => {
                alike.push((keep, drop));
                f = rest;
            }
            None => return (f, alike, Some(cos)),
        }
    }
}

/// The balance's name of every term of a discovery, for messages.
pub fn balances(d: &Discovery) -> Vec<Balance> {
    d.fit.hypothesis.terms().iter().map(|t| t.balance).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::correction::{Form, Rate, Shape, Var};
    use nalgebra::DVector;

    fn term(form: Form) -> TermForm {
        TermForm::steady(Balance::Force, form)
    }

    fn fitted(hypothesis: Hypothesis, values: Vec<f64>) -> Fitted {
        let free = crate::effects::Effect::ValveDeadTime.parameters();
        Fitted {
            hypothesis,
            free,
            ci95: vec![],
            params: crate::model::Parameters::default(),
            train: Default::default(),
            held: Default::default(),
            window: Default::default(),
            bic: 0.0,
            k: values.len(),
            values,
            tau: 1.0,
            prediction: vec![],
            simulations: 7,
        }
    }

    /// Discovery goes on alike from an effect's fit and from the same fit named as a discovered
    /// model without terms; any other value, effect, term or kind of hypothesis is another
    /// start, searched on its own.
    #[test]
    fn a_start_is_an_earlier_walk_s_model_only_at_the_same_values_bit_for_bit() {
        use crate::effects::Effect::{SpoolOverlap, ValveDeadTime};
        let accepted = fitted(Hypothesis::Effects(vec![ValveDeadTime]), vec![0.018]);
        let walked = fitted(
            Hypothesis::Discovered(vec![ValveDeadTime], vec![]),
            vec![0.018],
        );
        assert!(same_model(&walked, &accepted));
        let nudged = fitted(
            Hypothesis::Discovered(vec![ValveDeadTime], vec![]),
            vec![0.018f64.next_up()],
        );
        assert!(!same_model(&nudged, &accepted));
        let other_effect = fitted(Hypothesis::Effects(vec![SpoolOverlap]), vec![0.018]);
        assert!(!same_model(&other_effect, &accepted));
        let with_term = fitted(
            Hypothesis::Discovered(vec![ValveDeadTime], vec![term(Form::Constant)]),
            vec![0.018],
        );
        assert!(!same_model(&with_term, &accepted));
        let corrected = fitted(Hypothesis::Corrected(0, vec![ValveDeadTime]), vec![0.018]);
        assert!(!same_model(&corrected, &accepted) && !same_model(&corrected, &corrected));
    }

    #[test]
    fn terms_that_move_the_residual_alike_are_found_whatever_their_scale_or_sign() {
        let constant = term(Form::Constant);
        let signed = term(Form::Signed(Var::Command, Shape::Linear, Rate::Velocity));
        let drift = term(Form::Drift);
        let a = DVector::from_vec(vec![1.0, 2.0, 3.0, 4.0]);
        let columns = vec![
            (constant, a.clone()),
            (signed, &a * -250.0),
            (drift, DVector::from_vec(vec![4.0, -3.0, 2.0, -1.0])),
        ];
        let (x, y, cos) = most_alike(&columns).unwrap();
        assert_eq!((x, y), (constant, signed));
        assert!((cos - 1.0).abs() < 1e-12 && cos > ALIKE);
        let apart = most_alike(&[columns[0].clone(), columns[2].clone()]).unwrap();
        assert!(apart.2 < 0.5, "{}", apart.2);
        assert!(
            constant.form < signed.form,
            "the constant is the simpler form"
        );
    }
}
