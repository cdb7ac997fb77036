//! A hypothesis is one explanation of a recording: the nominal model, effects of the vocabulary
//! added to it, one stated (sidecar) parameter that is simply wrong, or terms of the correction
//! library beyond the vocabulary. Each says which parameters a fit may move and how it changes
//! the rig's parameters.

use crate::diagnose::evidence::terms::{coefficient_limit, TermForm};
use crate::effects::{Effect, FitParameter, Scale};
use crate::model::correction::{Form, SLOTS};
use crate::model::params::{param, parameter_info};
use crate::model::Parameters;

#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Hypothesis {
    /// The nominal model (the sidecar's uncertain parameters are calibrated in every hypothesis).
    Nominal,
    /// Effects added, most important first.
    Effects(Vec<Effect>),
    /// A stated parameter (by index) whose value in the sidecar is wrong.
    Suspect(usize),
    /// A wrong stated parameter and, once it is corrected, effects on top.
    Corrected(usize, Vec<Effect>),
    /// Effects of the vocabulary (possibly none) with terms of the correction library on top.
    Discovered(Vec<Effect>, Vec<TermForm>),
}

/// Stated parameters a test log can get wrong, fitted one at a time as suspects. Left out: the
/// effects' own parameters (they are hypotheses), modes and switches, the generated references
/// and the initial state.
pub const SUSPECTS: [usize; 24] = [
    param::FLUID_DENSITY,
    param::FLUID_BULK_MODULUS,
    param::SUPPLY_PRESSURE,
    param::VALVE_GAIN,
    param::VALVE_OMEGA_N,
    param::VALVE_ZETA,
    param::VALVE_DISCHARGE_COEFFICIENT,
    param::VALVE_NOTCH_WIDTH,
    param::VALVE_RADIAL_CLEARANCE,
    param::CYLINDER_BORE,
    param::CYLINDER_ROD,
    param::CYLINDER_ROD_A,
    param::CYLINDER_DEAD_VOLUME,
    param::CYLINDER_EXTERNAL_LEAKAGE,
    param::LOAD_MASS,
    param::LOAD_INCLINATION,
    param::LOAD_VISCOUS_FRICTION,
    param::PTO_DAMPING,
    param::PTO_STIFFNESS,
    param::CONTROLLER_KP,
    param::CONTROLLER_KI,
    param::CONTROLLER_KD,
    param::CONTROLLER_FEEDFORWARD,
    param::CONTROLLER_DERIVATIVE_FILTER,
];

/// Hardware of other rigs a sidecar may be silent about (model.md section 12), suspected where
/// nothing else explains a recording: a pressure compensator on the valve (its margin fitted),
/// a counterbalance valve in the line that holds the load (its cracking pressure fitted; the
/// line is `counterbalance_line_for`). Each is a suspect only where the sidecar has no such part.
pub const HARDWARE_SUSPECTS: [usize; 2] = [
    param::VALVE_COMPENSATOR_MARGIN,
    param::COUNTERBALANCE_CRACKING_PRESSURE,
];

/// The line a counterbalance valve the sidecar does not state would sit in: the one whose
/// chamber holds the load's weight (chamber B pushes towards +y), line B on a horizontal rig.
pub fn counterbalance_line_for(stated: &Parameters) -> f64 {
    if stated.get(param::LOAD_INCLINATION) < 0.0 {
        1.0
    } else {
        2.0
    }
}

/// The hardware suspects of `stated`: the parts it lacks, not declared uncertain.
pub fn hardware_suspects(stated: &Parameters, uncertain: &[usize]) -> Vec<Hypothesis> {
    let absent = |i: usize| match i {
        param::VALVE_COMPENSATOR_MARGIN => stated.get(i) == 0.0,
        _ => stated.get(param::COUNTERBALANCE_LINE) == 0.0,
    };
    HARDWARE_SUSPECTS
        .iter()
        .copied()
        .filter(|&i| absent(i) && !uncertain.contains(&i))
        .map(Hypothesis::Suspect)
        .collect()
}

/// Where a hardware suspect's fit starts: a compensator of 10 bar, a valve cracking at half
/// the supply pressure.
pub fn hardware_start(index: usize, stated: &Parameters) -> f64 {
    match index {
        param::VALVE_COMPENSATOR_MARGIN => 10e5,
        _ => 0.5 * stated.get(param::SUPPLY_PRESSURE),
    }
}

/// How far from its stated value a suspect is searched: a factor each way.
pub const SUSPECT_FACTOR: f64 = 4.0;

/// A label as a sentence reads it: a stated value corrected said so ("stated:valve.radial_clearance+
/// entrained_air" is "valve.radial_clearance corrected + entrained_air").
pub fn readable_label(label: &str) -> String {
    label
        .split('+')
        .map(|part| match part.strip_prefix("stated:") {
            Some(name) => format!("{name} corrected"),
            None => part.to_string(),
        })
        .collect::<Vec<_>>()
        .join(" + ")
}

impl Hypothesis {
    /// The name used in reports and probabilities: effect names joined by '+', "none", or
    /// `"stated:<parameter>"`.
    pub fn label(&self) -> String {
        match self {
            Hypothesis::Nominal => "none".into(),
            Hypothesis::Effects(e) => e.iter().map(|e| e.name()).collect::<Vec<_>>().join("+"),
            Hypothesis::Suspect(i) => format!("stated:{}", parameter_info(*i).name),
            Hypothesis::Corrected(i, e) => format!(
                "stated:{}+{}",
                parameter_info(*i).name,
                Hypothesis::Effects(e.clone()).label()
            ),
            Hypothesis::Discovered(e, t) => {
                let mut parts: Vec<String> = e.iter().map(|e| e.name().to_string()).collect();
                parts.extend(t.iter().map(|t| {
                    format!(
                        "{}:{}",
                        t.balance.name(),
                        crate::diagnose::evidence::terms::form_name(t)
                    )
                }));
                parts.join("+")
            }
        }
    }

    pub fn effects(&self) -> &[Effect] {
        match self {
            Hypothesis::Effects(e) | Hypothesis::Corrected(_, e) | Hypothesis::Discovered(e, _) => {
                e
            }
            _ => &[],
        }
    }

    /// Each correction term with the index of its slot's first parameter (`correction.*_form`;
    /// the coefficient, frequency and phase follow).
    pub fn term_slots(&self) -> Vec<(TermForm, usize)> {
        let terms = self.terms();
        terms
            .iter()
            .zip(term_slots(terms))
            .map(|(t, slot)| (*t, t.balance.slot_parameter(slot.min(SLOTS - 1))))
            .collect()
    }

    /// The correction terms a discovered hypothesis adds.
    pub fn terms(&self) -> &[TermForm] {
        match self {
            Hypothesis::Discovered(_, t) => t,
            _ => &[],
        }
    }

    /// The parameters its fit moves (before the sidecar's uncertain ones), given the stated values.
    pub fn free(&self, stated: &Parameters) -> Vec<FitParameter> {
        match self {
            Hypothesis::Nominal => vec![],
            Hypothesis::Effects(e) => e.iter().flat_map(|e| e.parameters_on(stated)).collect(),
            Hypothesis::Suspect(i) => vec![suspect_parameter(*i, stated)],
            Hypothesis::Corrected(i, e) => {
                let mut free = vec![suspect_parameter(*i, stated)];
                free.extend(e.iter().flat_map(|e| e.parameters_on(stated)));
                free
            }
            Hypothesis::Discovered(e, terms) => {
                let mut free: Vec<FitParameter> =
                    e.iter().flat_map(|e| e.parameters_on(stated)).collect();
                for (t, slot) in terms.iter().zip(term_slots(terms)) {
                    let i = t.balance.slot_parameter(slot);
                    let c = coefficient_limit(t, stated);
                    free.push(FitParameter::new(i + 1, -c, c, Scale::Linear, &[]));
                    if t.form == Form::Periodic {
                        let pi = std::f64::consts::PI;
                        let (f, span) = (
                            t.frequency_hz(),
                            crate::diagnose::evidence::terms::FREQUENCY_SPAN,
                        );
                        free.push(FitParameter::new(
                            i + 2,
                            f * (1.0 - span),
                            f * (1.0 + span),
                            Scale::Linear,
                            &[],
                        ));
                        free.push(FitParameter::new(i + 3, -pi, pi, Scale::Linear, &[]));
                    }
                }
                free
            }
        }
    }

    /// Switches the structure on (the pump model for droop, the correction terms' forms) before
    /// values are set.
    pub fn enable(&self, p: &mut Parameters) -> Option<()> {
        if let Hypothesis::Suspect(param::COUNTERBALANCE_CRACKING_PRESSURE) = self {
            if p.get(param::COUNTERBALANCE_LINE) == 0.0 {
                p.set(param::COUNTERBALANCE_LINE, counterbalance_line_for(p))
                    .ok()?;
            }
        }
        for e in self.effects() {
            e.enable(p).ok()?;
        }
        let terms = self.terms();
        for (t, slot) in terms.iter().zip(term_slots(terms)) {
            if slot >= SLOTS {
                return None;
            }
            let i = t.balance.slot_parameter(slot);
            p.set(i, t.form.code() as f64).ok()?;
            p.set(i + 2, t.frequency_hz()).ok()?;
        }
        Some(())
    }

    /// Whether `self` holds every effect of `other` (a pair contains its members).
    pub fn contains(&self, other: &Hypothesis) -> bool {
        !other.effects().is_empty() && other.effects().iter().all(|e| self.effects().contains(e))
    }

    /// What would tell this hypothesis from `other` (every pair of the vocabulary has a rule).
    pub fn separated_from(&self, other: &Hypothesis) -> String {
        match (self, other) {
            (Hypothesis::Suspect(i), _)
            | (_, Hypothesis::Suspect(i))
            | (Hypothesis::Corrected(i, _), _)
            | (_, Hypothesis::Corrected(i, _)) => format!(
                "measure {} on the rig (a wrong value in the test log is not an effect); the next test shows which",
                parameter_info(*i).name
            ),
            (Hypothesis::Nominal, h) | (h, Hypothesis::Nominal) => match h.effects().first() {
                Some(e) => format!("a longer or stronger test of {}: {}", e.name(), e.signature()),
                None => "nothing: the same hypothesis".into(),
            },
            (a, b) => {
                let (ea, eb) = (a.effects(), b.effects());
                let only_a: Vec<Effect> = ea.iter().copied().filter(|e| !eb.contains(e)).collect();
                let only_b: Vec<Effect> = eb.iter().copied().filter(|e| !ea.contains(e)).collect();
                match (only_a.first(), only_b.first()) {
                    (Some(x), Some(y)) => x.separated_from(*y).to_string(),
                    (Some(x), None) | (None, Some(x)) => x.signature().to_string(),
                    (None, None) => "nothing: the same hypothesis".into(),
                }
            }
        }
    }
}

/// The slot each term takes in its balance: the first free one, in order (at most `SLOTS` terms
/// per balance: a further one gets `SLOTS`, and the hypothesis does not apply).
fn term_slots(terms: &[TermForm]) -> Vec<usize> {
    terms
        .iter()
        .enumerate()
        .map(|(k, t)| {
            terms[..k]
                .iter()
                .filter(|o| o.balance == t.balance)
                .count()
                .min(SLOTS)
        })
        .collect()
}

/// The search range of a stated value suspected wrong: a factor `SUSPECT_FACTOR` each way, or,
/// for the geometry a stated value of zero can get wrong (a rod through chamber A, the
/// inclination), the whole physical range on a linear scale: a differential cylinder declared
/// double-rod has its true `cylinder.rod_a` at 0, no factor away from 0.03.
pub fn suspect_range(index: usize, stated: &Parameters) -> (f64, f64, Scale) {
    let v = parameter_info(index);
    let s = stated.get(index);
    match index {
        param::CYLINDER_ROD | param::CYLINDER_ROD_A => {
            (0.0, 0.95 * stated.get(param::CYLINDER_BORE), Scale::Linear)
        }
        param::LOAD_INCLINATION => (v.min, v.max, Scale::Linear),
        // Hardware the sidecar lacks: the margins of load-sensing valves; the cracking
        // pressures the supply can open (chamber plus pilot ratio times the other, both at most
        // the supply pressure).
        param::VALVE_COMPENSATOR_MARGIN => (2e5, 40e5, Scale::Linear),
        param::COUNTERBALANCE_CRACKING_PRESSURE => {
            let p_s = stated.get(param::SUPPLY_PRESSURE);
            let ratio = stated.get(param::COUNTERBALANCE_PILOT_RATIO);
            (0.05 * p_s, 0.9 * (1.0 + ratio) * p_s, Scale::Linear)
        }
        _ => (
            (s / SUSPECT_FACTOR).max(v.min),
            (s * SUSPECT_FACTOR).min(v.max),
            Scale::Log,
        ),
    }
}

fn suspect_parameter(index: usize, stated: &Parameters) -> FitParameter {
    let (lo, hi, scale) = suspect_range(index, stated);
    FitParameter::new(index, lo, hi, scale, &[])
}

/// The stated parameters worth suspecting in `stated`: non-zero, not declared uncertain, and
/// (in open loop) not the controller's.
pub fn suspects(stated: &Parameters, uncertain: &[usize], closed_loop: bool) -> Vec<Hypothesis> {
    SUSPECTS
        .iter()
        .copied()
        .filter(|&i| {
            let linear = suspect_range(i, stated).2 == Scale::Linear;
            (linear || stated.get(i) > 0.0) && !uncertain.contains(&i)
        })
        .filter(|&i| closed_loop || !parameter_info(i).name.starts_with("controller."))
        .map(Hypothesis::Suspect)
        .collect()
}
