//! The fitting stages of the selection: every single effect, the stated parameters as suspects,
//! the structure search (effects added one at a time, up to `compare::MAX_EFFECTS`), and a wrong
//! stated value corrected with an effect on top; each by the selection rules of `evidence::compare`.

use crate::diagnose::evidence::compare::{self, Comparison};
use crate::diagnose::evidence::fit::{fit, Dataset, Fitted, Rows};
use crate::diagnose::evidence::hypothesis::{
    hardware_start, hardware_suspects, suspect_range, suspects, Hypothesis, HARDWARE_SUSPECTS,
};
use crate::effects::Effect;
use crate::effects::Scale;
use crate::model::Parameters;
use crate::recording::Mode;
use rayon::prelude::*;

/// How many suspects, after a two-point screen, get a full fit.
const SUSPECTS_FITTED: usize = 5;
/// The screen's relative probe step.
const SUSPECT_PROBE: f64 = 0.05;

/// A stated parameter that alone would explain part of the nominal residual.
#[derive(Clone, Debug)]
pub struct Suspect {
    pub fit: Fitted,
    pub index: usize,
    pub stated: f64,
    pub would_be: f64,
    pub explains_percent: f64,
}

impl Suspect {
    /// Parameter `index` stated in `stated`, fitted alone as `f`, against the `nominal` model.
    fn of(index: usize, stated: &Parameters, nominal: &Fitted, f: Fitted) -> Suspect {
        Suspect {
            stated: stated.get(index),
            would_be: f.params.get(index),
            explains_percent: compare::explains_percent(nominal, &f),
            index,
            fit: f,
        }
    }

    /// Whether its value moved far enough from the stated one to be a mistake in the test log:
    /// by `WRONG_VALUE_CHANGE` of itself, or of its range where that is linear (a stated zero).
    /// A ratio counts with its whole 95 % interval beyond the tolerance: a value refitted just
    /// across it is as likely within, and which side a few tenths of a percent fall on is the
    /// fit's noise (tier 2 rec08: fluid.density at 1.0998 and 1.1009 times the stated one, from
    /// the same data fitted coarse to fine or not).
    pub fn moved(&self) -> bool {
        // Hardware the sidecar lacks is suspected only where it is absent: its presence is
        // the change, whatever value it is fitted at.
        if HARDWARE_SUSPECTS.contains(&self.index) {
            return true;
        }
        let (lo, hi, scale) = suspect_range(self.index, &self.fit.params);
        match scale {
            Scale::Log => {
                let shift = |v: f64| (v / self.stated).ln();
                let (a, b) = self.interval();
                let inner = if shift(self.would_be) > 0.0 {
                    shift(a)
                } else {
                    -shift(b)
                };
                inner >= compare::WRONG_VALUE_CHANGE.ln_1p()
            }
            // The geometry a stated zero gets wrong (a rod through chamber A, the inclination)
            // is fitted near its physical end, where the linearised interval is one-sided and
            // spans the range (differential_declared_double_rod: cylinder.rod_a at 7e-5 m,
            // "95 %" up to 0.035 m, where the stated model misses by 1650 noise units): the
            // value alone tells.
            Scale::Linear => {
                (self.would_be - self.stated).abs() >= compare::WRONG_VALUE_CHANGE * (hi - lo) / 2.0
            }
        }
    }

    /// The 95 % interval of its value (containing it), or the value alone where it is pinned
    /// at its search range's end (a one-sided curvature, whose interval spans the range).
    fn interval(&self) -> (f64, f64) {
        let k = self.fit.free.iter().position(|p| p.index == self.index);
        match k {
            Some(k) if !self.fit.at_either_bound(self.index) => {
                let (a, b) = self.fit.ci95[k];
                (a.min(self.would_be), b.max(self.would_be))
            }
            _ => (self.would_be, self.would_be),
        }
    }
}

/// The stated values that a recorded channel measures: the channel, not a fit, says what they
/// are.
const RECORDED_AS: [(usize, &str); 1] = [(
    crate::model::params::param::SUPPLY_PRESSURE,
    crate::recording::format::SUPPLY_PRESSURE,
)];

/// Suspects listed in the report: those explaining at least this share of the nominal excess.
pub const SUSPECT_LISTED_PERCENT: f64 = 10.0;

/// A change below this share (of the value, or of half a linear range) is no change: such a
/// suspect "would be" its stated value, and what it explains is the calibration's.
const NO_CHANGE: f64 = 0.01;

impl Suspect {
    /// Whether the report lists it: it explains a share worth checking, with a value other than
    /// the stated one (hardware the sidecar lacks is a change by being there).
    pub fn listed(&self) -> bool {
        if self.explains_percent < SUSPECT_LISTED_PERCENT {
            return false;
        }
        if HARDWARE_SUSPECTS.contains(&self.index) {
            return true;
        }
        let (lo, hi, scale) = suspect_range(self.index, &self.fit.params);
        match scale {
            Scale::Log => (self.would_be / self.stated).ln().abs() >= NO_CHANGE,
            Scale::Linear => (self.would_be - self.stated).abs() >= NO_CHANGE * (hi - lo) / 2.0,
        }
    }
}

/// Whether a recorded channel of the same quantity contradicts the suspect's value: it lies
/// outside what the channel reads, widened by three noise standard deviations, on some
/// recording.
fn overruled(data: &Dataset, index: usize, would_be: f64) -> bool {
    let Some(&(_, channel)) = RECORDED_AS.iter().find(|r| r.0 == index) else {
        return false;
    };
    data.parts.iter().any(|part| {
        let Some(x) = part.rec.channel(channel) else {
            return false;
        };
        let finite = x.iter().copied().filter(|v| v.is_finite());
        let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        let margin = 3.0 * part.rec.noise(channel);
        lo <= hi && (would_be < lo - margin || would_be > hi + margin)
    })
}

/// The screen's probe of a suspect and the value `step` probe-widths from the stated one,
/// within its search range.
fn probe(index: usize, stated: &Parameters) -> impl Fn(f64) -> f64 {
    let (lo, hi, scale) = suspect_range(index, stated);
    let s = stated.get(index);
    let width = match scale {
        Scale::Log => s,
        Scale::Linear => (hi - lo) / 2.0,
    };
    move |step: f64| (s + step * SUSPECT_PROBE * width).clamp(lo, hi)
}

/// Fits every effect of the vocabulary alone, in parallel; `progress` hears of each.
pub fn fit_singles(data: &Dataset, progress: &(dyn Fn(&str) + Sync)) -> Vec<Fitted> {
    let mut fits: Vec<Fitted> = data
        .open_effects()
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
            let at = probe(*i, &rec.params);
            let mut v = vec![at(1.0)];
            v.extend(&calibrated);
            let free = data.free(h);
            let pred = data.predict_rows(h, &free, &v, Rows::Train);
            let r = data.residuals(pred.as_ref(), Rows::Train);
            let j = (r - &r0) / SUSPECT_PROBE;
            let (jr, jj) = (j.dot(&r0), j.norm_squared());
            if jj.is_nan() || jj <= 0.0 {
                return None;
            }
            let step = (-jr / jj).clamp(-0.75, 3.0) / SUSPECT_PROBE;
            Some((jr * jr / jj, h.clone(), at(step)))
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
            if overruled(data, index, f.params.get(index)) {
                return None;
            }
            Some(Suspect::of(index, &rec.params, nominal, f))
        })
        .collect();
    out.sort_by(|a, b| a.fit.train.rss.total_cmp(&b.fit.train.rss));
    out
}

/// Fits the hardware the sidecar lacks (a compensator, a counterbalance valve), each from a
/// typical value, and keeps those that convince over the nominal model: asked only where
/// nothing of the vocabulary and no stated value explains the recording.
pub fn fit_hardware_suspects(data: &Dataset, nominal: &Fitted) -> Vec<Suspect> {
    let rec = data.parts[0].rec;
    let candidates = hardware_suspects(&rec.params, &data.uncertain_indices());
    let mut out: Vec<Suspect> = candidates
        .par_iter()
        .filter_map(|h| {
            let Hypothesis::Suspect(index) = *h else {
                return None;
            };
            let mut start = vec![hardware_start(index, &rec.params)];
            start.extend(&nominal.values);
            let f = fit(data, h, &[start])?;
            Comparison::of(data, &f, nominal)
                .convincing()
                .then(|| Suspect::of(index, &rec.params, nominal, f))
        })
        .collect();
    out.sort_by(|a, b| a.fit.train.rss.total_cmp(&b.fit.train.rss));
    out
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

/// Fits `effects` starting from `from`'s fitted values (where it has the parameter) and the
/// middle of each new parameter's scan.
fn fit_from(data: &Dataset, effects: Vec<Effect>, from: &[&Fitted]) -> Option<Fitted> {
    let h = Hypothesis::Effects(effects);
    let free = data.free(&h);
    let start: Vec<f64> = free
        .iter()
        .map(|p| {
            from.iter()
                .find_map(|f| {
                    f.free
                        .iter()
                        .position(|q| q.index == p.index)
                        .map(|u| f.values[u])
                })
                .unwrap_or_else(|| p.scan.get(p.scan.len() / 2).copied().unwrap_or(p.lo))
        })
        .collect();
    fit(data, &h, &[start])
}

/// The structures the search fitted: the accepted chain (first effect, then each structure with
/// one more), and every combination tried on the way.
#[derive(Clone, Debug, Default)]
pub struct Structures {
    pub chain: Vec<Fitted>,
    pub tried: Vec<Fitted>,
}

impl Structures {
    /// The accepted structure with the most effects, if any.
    pub fn accepted(&self) -> Option<&Fitted> {
        self.chain.last()
    }

    /// A fitted structure of exactly these effects (in any order).
    pub fn find(&self, singles: &[Fitted], effects: &[Effect]) -> Option<Fitted> {
        singles
            .iter()
            .chain(&self.chain)
            .chain(&self.tried)
            .find(|f| same_effects(f.hypothesis.effects(), effects))
            .cloned()
    }
}

fn same_effects(a: &[Effect], b: &[Effect]) -> bool {
    a.len() == b.len() && a.iter().all(|e| b.contains(e))
}

/// Adds effects one at a time: each structure of one more effect must convince over the one it
/// extends and over every structure that lacks one of its members (drop-one); up to
/// `compare::MAX_EFFECTS`, while the current structure still leaves a residual.
pub fn search_structure(
    data: &Dataset,
    nominal: &Fitted,
    singles: &[Fitted],
    progress: &(dyn Fn(&str) + Sync),
) -> Structures {
    let mut s = Structures::default();
    let Some(first) = first_effect(data, nominal, singles) else {
        return s;
    };
    s.chain.push(first.clone());
    while s.chain.len() < compare::MAX_EFFECTS {
        let current = s.chain[s.chain.len() - 1].clone();
        if !compare::leaves_residual(&current) {
            break;
        }
        let tried = extend(data, &current, singles, progress);
        s.tried.extend(tried.iter().cloned());
        let mut accepted: Option<Fitted> = None;
        for c in tried {
            let better = accepted.as_ref().is_none_or(|a| c.bic < a.bic);
            if better
                && Comparison::of(data, &c, &current).convincing()
                && survives_drop_one(data, &c, singles, &mut s)
            {
                accepted = Some(c);
            }
        }
        match accepted {
            Some(a) => s.chain.push(a),
            None => break,
        }
    }
    s
}

/// `current` with each single effect it lacks, fitted from `current`'s values and the single's
/// (every one: a single effect's own BIC says little of what it adds on top of another).
fn extend(
    data: &Dataset,
    current: &Fitted,
    singles: &[Fitted],
    progress: &(dyn Fn(&str) + Sync),
) -> Vec<Fitted> {
    let have = current.hypothesis.effects().to_vec();
    let partners: Vec<&Fitted> = singles
        .iter()
        .filter(|f| {
            f.hypothesis
                .effects()
                .first()
                .is_some_and(|e| !have.contains(e))
        })
        .collect();
    partners
        .par_iter()
        .filter_map(|single| {
            let mut effects = have.clone();
            effects.extend(single.hypothesis.effects());
            let f = fit_from(data, effects, &[current, single]);
            if let Some(f) = &f {
                progress(&f.label());
            }
            f
        })
        .collect()
}

/// Whether `candidate` convinces over every structure that lacks one of its members, fitting
/// those not fitted yet (they join `s.tried`).
fn survives_drop_one(
    data: &Dataset,
    candidate: &Fitted,
    singles: &[Fitted],
    s: &mut Structures,
) -> bool {
    let effects = candidate.hypothesis.effects();
    effects.iter().all(|drop| {
        let rest: Vec<Effect> = effects.iter().copied().filter(|e| e != drop).collect();
        let fitted = s.find(singles, &rest).or_else(|| {
            let f = fit_from(data, rest, &[candidate])?;
            s.tried.push(f.clone());
            Some(f)
        });
        fitted.is_some_and(|f| Comparison::of(data, candidate, &f).convincing())
    })
}

/// With `suspect` corrected, each effect on top, fitted from where the suspect's own fit left
/// it: the hypotheses "stated:NAME+effect".
pub fn fit_corrected(data: &Dataset, suspect: &Suspect) -> Vec<Fitted> {
    let s = suspect;
    data.open_effects()
        .par_iter()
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
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::params::param::FLUID_DENSITY;

    /// fluid.density refitted at `ratio` times its stated value, its 95 % interval `half` of
    /// that value either way (cut to the search range, as the fit's is).
    fn density_at(ratio: f64, half: f64) -> Suspect {
        let stated = Parameters::default();
        let s = stated.get(FLUID_DENSITY);
        let (lo, hi, _) = suspect_range(FLUID_DENSITY, &stated);
        let v = s * ratio;
        let mut params = stated.clone();
        params.set(FLUID_DENSITY, v).unwrap();
        let hypothesis = Hypothesis::Suspect(FLUID_DENSITY);
        let fit = Fitted {
            free: hypothesis.free(&stated),
            hypothesis,
            values: vec![v],
            ci95: vec![((v * (1.0 - half)).max(lo), (v * (1.0 + half)).min(hi))],
            params,
            train: Default::default(),
            held: Default::default(),
            window: Default::default(),
            bic: 0.0,
            k: 1,
            tau: 1.0,
            prediction: vec![],
            simulations: 1,
        };
        Suspect {
            fit,
            index: FLUID_DENSITY,
            stated: s,
            would_be: v,
            explains_percent: 99.5,
        }
    }

    #[test]
    fn a_ratio_is_a_wrong_stated_value_only_with_its_whole_interval_beyond_the_tolerance() {
        // Tier 2 rec08's density, fitted coarse to fine and not: both within the tolerance.
        assert!(!density_at(1.1009, 0.01).moved());
        assert!(!density_at(1.0998, 0.01).moved());
        assert!(!density_at(1.15, 0.06).moved());
        assert!(!density_at(1.0 / 1.15, 0.06).moved());
        assert!(!density_at(1.05, 0.0).moved());
        // Clear of it, either way.
        assert!(density_at(1.15, 0.03).moved());
        assert!(density_at(1.0 / 1.15, 0.03).moved());
        assert!(density_at(0.6, 0.2).moved());
        // At its search range's end the interval is one-sided and spans the range: the value
        // alone tells.
        let stated = Parameters::default();
        let (_, hi, _) = suspect_range(FLUID_DENSITY, &stated);
        assert!(density_at(hi / stated.get(FLUID_DENSITY), 0.9).moved());
    }
}
