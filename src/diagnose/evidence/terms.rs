//! The library of candidate terms, built systematically from the model's own variables (never
//! from the test cases): for each balance equation of model.md (spool, flow into A, flow into B,
//! the rod's force, the supply) every shape of every variable, every magnitude shape of every
//! variable times the sign of each velocity (friction-like), a constant, a drift, a sinusoid at
//! each frequency the residual's spectrum shows, and each state's excess beyond a knee at every
//! tenth of its scale in the balance that drives that state (a saturation of a value or a rate:
//! the spool's position and velocity in the spool's, the chamber pressures in their flows', the
//! rod's velocity in the force's, the supply line's in the supply's). The drifting twin of a
//! form (its coefficient growing in time) is tried where the form itself screens well, and each
//! variable's own drifting twin in those balances (`search::discover`). The forms themselves, and how the
//! model computes them, are `model::correction`'s; this file says which to try, how far, and how
//! a hydraulic engineer would say what a fitted one does.

use crate::model::correction::{
    Balance, Form, Rate, Scales, Shape, Var, BALANCES, RATES, SHAPES, VARS,
};

/// How far a fit may move a sinusoid's frequency from its spectral peak, relative.
pub const FREQUENCY_SPAN: f64 = 0.05;

/// One term of the library: a form in a balance (and, for a sinusoid, its frequency).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct TermForm {
    pub balance: Balance,
    pub form: Form,
    /// For a sinusoid: its frequency in mHz (an integer, so that the term can be a key).
    pub frequency_mhz: u64,
    /// Whether its coefficient's range is the rig's reach in the balance rather than the
    /// balance's typical size (`coefficient_limit`).
    pub wide: bool,
}

impl TermForm {
    pub fn frequency_hz(&self) -> f64 {
        self.frequency_mhz as f64 * 1e-3
    }

    /// A term that is not a sinusoid, at the balance's typical range.
    pub fn steady(balance: Balance, form: Form) -> Self {
        TermForm {
            balance,
            form,
            frequency_mhz: 0,
            wide: false,
        }
    }

    /// Whether `other` is this term whatever the range of its coefficient.
    pub fn same_form(&self, other: &TermForm) -> bool {
        TermForm {
            wide: self.wide,
            ..*other
        } == *self
    }
}

/// The shapes a friction-like term takes of its magnitude.
const MAGNITUDES: [Shape; 4] = [
    Shape::Linear,
    Shape::Abs,
    Shape::PositivePart,
    Shape::NegativePart,
];

/// The size of a term of `balance` that the screen probes with: of the order of the balance's
/// own terms, where the one-step linearisation of the screen holds.
pub fn typical_magnitude(balance: Balance) -> f64 {
    match balance {
        Balance::Spool => 3.0,
        Balance::FlowA | Balance::FlowB => 1e-4,
        Balance::Force => 5000.0,
        Balance::Supply => 40e5,
    }
}

/// The largest coefficient a fit may give `term` on the rig `stated` (the range is symmetric):
/// the balance's typical size, and for a term that needed more (`wide`), what the rig itself
/// reaches in that balance (`Balance::rig_limit`); never more than the rig reaches. The
/// fits' coordinates stretch with the range, so a range wider than a term needs would move
/// every fit of the library: it is widened only where a coefficient ran into the typical one.
pub fn coefficient_limit(term: &TermForm, stated: &crate::model::Parameters) -> f64 {
    let rig = term.balance.rig_limit(stated);
    if term.wide {
        rig
    } else {
        typical_magnitude(term.balance).min(rig)
    }
}

/// `term` with the rig's range, if that is wider than the one it has.
pub fn widened(term: &TermForm, stated: &crate::model::Parameters) -> Option<TermForm> {
    let wide = TermForm {
        wide: true,
        ..*term
    };
    (coefficient_limit(&wide, stated) > coefficient_limit(term, stated)).then_some(wide)
}

/// The knees a saturation is tried at, in hundredths of its variable's scale.
const KNEES: [u8; 9] = [10, 20, 30, 40, 50, 60, 70, 80, 90];

/// The widths a play is tried at, in thousandths of its variable's scale (on the rod: 0.5 mm
/// to 16 mm).
const PLAY_WIDTHS: [u8; 6] = [2, 4, 8, 16, 32, 64];

/// The forms with memory each balance is tried with: in the force's, the rod's rate while
/// inside a play of its position (a clevis with clearance and the PTO behind it: across the
/// gap the rod does not feel what the load does). A play's deflection itself is not searched:
/// on the rod position it is Dahl's friction law and took an independent friction recording
/// from the vocabulary's Coulomb friction; a solenoid's hysteresis is found by the terms in
/// the sign of the spool's velocity.
fn with_memory(balance: Balance) -> Vec<Form> {
    match balance {
        Balance::Force => PLAY_WIDTHS.map(|w| Form::Slack(Var::Position, w)).to_vec(),
        _ => vec![],
    }
}

/// The states whose saturation the balance that drives them can hold.
fn saturable(balance: Balance) -> &'static [Var] {
    match balance {
        Balance::Spool => &[Var::SpoolPosition, Var::SpoolVelocity],
        Balance::FlowA => &[Var::PressureA],
        Balance::FlowB => &[Var::PressureB],
        Balance::Force => &[Var::Velocity],
        Balance::Supply => &[Var::SupplyPressure],
    }
}

/// Every term of the library for a rig whose supply line pressure `supply_varies` (a constant
/// variable would only repeat the constant term), with sinusoids at `frequencies_hz`.
pub fn library(supply_varies: bool, frequencies_hz: &[f64]) -> Vec<TermForm> {
    let vars: Vec<Var> = VARS
        .iter()
        .copied()
        .filter(|&v| supply_varies || v != Var::SupplyPressure)
        .collect();
    let mut forms = vec![Form::Constant, Form::Drift];
    for &v in &vars {
        forms.extend(SHAPES.iter().map(|&s| Form::Unary(v, s)));
        for r in RATES {
            forms.extend(MAGNITUDES.iter().map(|&s| Form::Signed(v, s, r)));
        }
    }
    let mut out = vec![];
    for balance in BALANCES {
        out.extend(forms.iter().map(|&form| TermForm::steady(balance, form)));
        for &v in saturable(balance) {
            if v == Var::SupplyPressure && !supply_varies {
                continue;
            }
            out.extend(
                KNEES
                    .iter()
                    .map(|&k| TermForm::steady(balance, Form::Beyond(v, k))),
            );
        }
        out.extend(
            with_memory(balance)
                .into_iter()
                .map(|form| TermForm::steady(balance, form)),
        );
        for &f in frequencies_hz {
            out.push(TermForm {
                balance,
                form: Form::Periodic,
                frequency_mhz: (f * 1e3).round() as u64,
                wide: false,
            });
        }
    }
    out
}

/// The library term's name in the report (`form`): snake case, balance apart.
pub fn form_name(t: &TermForm) -> String {
    let var = |v: Var| format!("{v:?}").to_lowercase();
    let shape = |s: Shape| match s {
        Shape::Linear => "linear",
        Shape::Abs => "magnitude",
        Shape::SignedSquare => "signed_square",
        Shape::SignedRoot => "signed_root",
        Shape::Sign => "sign",
        Shape::PositivePart => "positive_part",
        Shape::NegativePart => "negative_part",
    };
    let rate = |r: Rate| match r {
        Rate::Velocity => "rod_velocity",
        Rate::SpoolVelocity => "spool_velocity",
    };
    match t.form {
        Form::Constant => "constant".into(),
        Form::Drift => "drift".into(),
        Form::Periodic => format!("periodic_{:.2}_hz", t.frequency_hz()),
        Form::Unary(v, s) => format!("{}_of_{}", shape(s), var(v)),
        Form::Signed(v, s, r) => format!("{}_of_{}_times_sign_of_{}", shape(s), var(v), rate(r)),
        Form::Drifting(..) => format!("drifting_{}", form_name(&steady(t))),
        Form::Beyond(v, k) => format!("excess_of_{}_beyond_0.{k:02}", var(v)),
        Form::Play(v, w) => format!("play_of_{}_0.{w:03}", var(v)),
        Form::Slack(v, w) => format!("rate_inside_play_of_{}_0.{w:03}", var(v)),
    }
}

/// The term a drifting one is the growing twin of (any other, itself).
fn steady(t: &TermForm) -> TermForm {
    TermForm {
        form: t.form.steady(),
        ..*t
    }
}

/// The variable's value at `share` of its reference scale, in engineering units.
fn at_scale(v: Var, share: f64, scales: &Scales) -> String {
    let unit = match v {
        Var::SpoolPosition | Var::Position => "m",
        Var::SpoolVelocity | Var::Velocity => "m/s",
        Var::Command => "V",
        _ => "Pa",
    };
    crate::units::engineering(share * scales.of(v), unit)
}

/// The variable in words.
fn var_words(v: Var) -> &'static str {
    match v {
        Var::SpoolPosition => "the spool position",
        Var::SpoolVelocity => "the spool velocity",
        Var::Command => "the valve command",
        Var::PressureA => "the pressure in chamber A",
        Var::PressureB => "the pressure in chamber B",
        Var::LoadPressure => "the load pressure p_B - p_A",
        Var::SupplyPressure => "the supply line pressure",
        Var::Position => "the rod position",
        Var::Velocity => "the rod velocity",
    }
}

/// How the form varies, in words.
fn form_words(t: &TermForm) -> String {
    let shape = |s: Shape, v: Var| match s {
        Shape::Linear => format!("in proportion to {}", var_words(v)),
        Shape::Abs => format!("in proportion to the magnitude of {}", var_words(v)),
        Shape::SignedSquare => format!("with the square of {}, in its sign", var_words(v)),
        Shape::SignedRoot => format!(
            "with the square root of {}, in its sign (as a turbulent flow does)",
            var_words(v)
        ),
        Shape::Sign => format!(
            "by the same amount whatever {} is, in its sign",
            var_words(v)
        ),
        Shape::PositivePart => format!(
            "only while {} is positive, in proportion to it",
            var_words(v)
        ),
        Shape::NegativePart => format!(
            "only while {} is negative, in proportion to it",
            var_words(v)
        ),
    };
    match t.form {
        Form::Constant
        | Form::Drift
        | Form::Periodic
        | Form::Beyond(..)
        | Form::Play(..)
        | Form::Slack(..) => String::new(),
        Form::Drifting(..) => form_words(&steady(t)),
        Form::Unary(v, s) => shape(s, v),
        Form::Signed(v, s, r) => format!(
            "{}, and in the direction of {} (a friction-like term)",
            shape(s, v),
            match r {
                Rate::Velocity => "the rod's motion",
                Rate::SpoolVelocity => "the spool's motion",
            }
        ),
    }
}

/// What a term acts on, in words, and its coefficient in engineering units (signed).
fn subject(balance: Balance, c: f64) -> (&'static str, String) {
    use crate::units::engineering;
    match balance {
        Balance::Spool => ("the valve's effective command", engineering(c, "V")),
        Balance::FlowA => ("the flow into chamber A", engineering(c * 60e3, "L/min")),
        Balance::FlowB => ("the flow into chamber B", engineering(c * 60e3, "L/min")),
        Balance::Force => ("the force on the rod (towards +y)", engineering(c, "N")),
        Balance::Supply => ("the pressure at the valve's P port", engineering(c, "Pa")),
    }
}

/// What a fitted term does, in a hydraulic engineer's words: what it acts on, by how much
/// (`coefficient` in the balance's unit, at the form's reference scale of `scales`), and how it
/// varies (`frequency_hz`, the fitted one, for a sinusoid).
pub fn describe(t: &TermForm, coefficient: f64, frequency_hz: f64, scales: &Scales) -> String {
    let (what, amount) = subject(t.balance, coefficient);
    let (_, size) = subject(t.balance, coefficient.abs());
    match t.form {
        Form::Drifting(..) => format!(
            "{what} is offset by {amount} at full scale 10 s into the test, growing from nothing \
             at its start (a coefficient that changes in time, as when the oil or a coil warms), {}",
            form_words(t)
        ),
        Form::Beyond(v, _) => {
            let knee = t.form.knee().unwrap_or(0.0);
            let limit = if coefficient < 0.0 {
                "a saturation: the term holds it back"
            } else {
                "the term pushes it further"
            };
            let beyond = match v {
                Var::PressureA | Var::PressureB | Var::LoadPressure | Var::SupplyPressure => {
                    format!("above {}", at_scale(v, knee, scales))
                }
                _ => format!("beyond \u{b1}{}", at_scale(v, knee, scales)),
            };
            format!(
                "{beyond}, {} offsets {what} by {amount} per {} of excess ({limit})",
                var_words(v),
                at_scale(v, 1.0, scales)
            )
        }
        Form::Play(v, w) => format!(
            "{what} is offset by up to {amount}, through a play of {} in {}: after {} turns \
             the offset changes sign over that much travel, then holds (a hysteresis loop, or \
             a load behind a clearance)",
            at_scale(v, f64::from(w) / 1000.0, scales),
            var_words(v),
            var_words(v)
        ),
        Form::Slack(v, w) => format!(
            "while {} is inside a play of {} after turning (what is behind the clearance left \
             behind), {what} is offset by {amount} per {} of its rate",
            var_words(v),
            at_scale(v, f64::from(w) / 1000.0, scales),
            at_scale(v.rate().unwrap_or(Var::Velocity), 1.0, scales)
        ),
        Form::Constant => format!("{what} is offset by {amount}, at all times"),
        Form::Drift => format!("{what} drifts by {amount} every 10 s"),
        Form::Periodic => format!("{what} oscillates by \u{b1}{size} at {frequency_hz:.2} Hz"),
        Form::Signed(_, _, Rate::Velocity) if t.balance == Balance::Force && coefficient < 0.0 => {
            format!(
                "the rod is dragged by {size} more at full scale, {}",
                form_words(t)
            )
        }
        _ => format!(
            "{what} is offset by {amount} at full scale, {}",
            form_words(t)
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saturations_sit_in_the_balance_that_drives_their_state_and_names_are_unique() {
        let lib = library(false, &[2.5]);
        let beyond: Vec<&TermForm> = lib
            .iter()
            .filter(|t| matches!(t.form, Form::Beyond(..)))
            .collect();
        // Spool position and velocity, p_A, p_B, the rod's velocity; no supply line when fixed.
        assert_eq!(beyond.len(), 5 * KNEES.len());
        for t in &beyond {
            let Form::Beyond(v, _) = t.form else {
                unreachable!()
            };
            assert!(saturable(t.balance).contains(&v), "{t:?}");
        }
        let mut names: Vec<String> = lib
            .iter()
            .map(|t| format!("{} {}", t.balance.name(), form_name(t)))
            .collect();
        let n = names.len();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), n, "two library terms share a report name");
        assert_eq!(
            library(true, &[]).len() - library(false, &[]).len(),
            // The supply line's own forms in every balance, and its saturation.
            5 * (SHAPES.len() + RATES.len() * MAGNITUDES.len()) + KNEES.len()
        );
    }

    #[test]
    fn the_rate_inside_a_play_sits_on_the_rod_and_says_its_width_in_units() {
        let lib = library(false, &[]);
        let plays: Vec<&TermForm> = lib.iter().filter(|t| t.form.play().is_some()).collect();
        assert_eq!(plays.len(), PLAY_WIDTHS.len());
        for t in plays {
            match (t.balance, t.form) {
                (Balance::Force, Form::Slack(Var::Position, _)) => {}
                other => panic!("{other:?} is not where a play acts"),
            }
        }
        let scales = Scales::new(&crate::model::Parameters::default());
        let gap = TermForm::steady(Balance::Force, Form::Slack(Var::Position, 16));
        let words = describe(&gap, 2705.0, 0.0, &scales);
        assert!(
            words.contains("play of 4.00 mm") && words.contains("per 100 mm/s"),
            "{words}"
        );
        assert_eq!(form_name(&gap), "rate_inside_play_of_position_0.016");
    }

    #[test]
    fn a_saturation_and_a_drift_say_what_they_do_in_units() {
        let p = crate::model::params::Parameters::default();
        let scales = Scales::new(&p);
        let relief = TermForm::steady(Balance::FlowA, Form::Beyond(Var::PressureA, 51));
        let words = describe(&relief, -1e-4, 0.0, &scales);
        assert!(words.starts_with("above 51"), "{words}");
        assert!(words.contains("holds it back"), "{words}");
        assert!(words.contains("per 100 bar of excess"), "{words}");
        let warming = TermForm::steady(
            Balance::Spool,
            Form::Drifting(Var::Command, Shape::Linear, None),
        );
        let words = describe(&warming, -0.5, 0.0, &scales);
        assert!(words.contains("10 s into the test"), "{words}");
        assert!(words.contains("valve command"), "{words}");
        assert_eq!(form_name(&warming), "drifting_linear_of_command");
        assert_eq!(form_name(&relief), "excess_of_pressurea_beyond_0.51");
    }
}
