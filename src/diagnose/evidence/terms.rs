//! The library of candidate terms, built systematically from the model's own variables (never
//! from the test cases): for each balance equation of model.md (spool, flow into A, flow into B,
//! the rod's force, the supply) every shape of every variable, every magnitude shape of every
//! variable times the sign of each velocity (friction-like), a constant, a drift, and a
//! sinusoid at each frequency the residual's spectrum shows. The forms themselves, and how the
//! model computes them, are `model::correction`'s; this file says which to try, how far, and how
//! a hydraulic engineer would say what a fitted one does.

use crate::model::correction::{Balance, Form, Rate, Shape, Var, BALANCES, RATES, SHAPES, VARS};

/// How far a fit may move a sinusoid's frequency from its spectral peak, relative.
pub const FREQUENCY_SPAN: f64 = 0.05;

/// One term of the library: a form in a balance (and, for a sinusoid, its frequency).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct TermForm {
    pub balance: Balance,
    pub form: Form,
    /// For a sinusoid: its frequency in mHz (an integer, so that the term can be a key).
    pub frequency_mhz: u64,
}

impl TermForm {
    pub fn frequency_hz(&self) -> f64 {
        self.frequency_mhz as f64 * 1e-3
    }
}

/// The shapes a friction-like term takes of its magnitude.
const MAGNITUDES: [Shape; 4] = [
    Shape::Linear,
    Shape::Abs,
    Shape::PositivePart,
    Shape::NegativePart,
];

/// The largest coefficient a fit may give a term of `balance` (the search range is symmetric):
/// of the order of the balance's own terms.
pub fn coefficient_limit(balance: Balance) -> f64 {
    match balance {
        Balance::Spool => 3.0,
        Balance::FlowA | Balance::FlowB => 1e-4,
        Balance::Force => 5000.0,
        Balance::Supply => 40e5,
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
        out.extend(forms.iter().map(|&form| TermForm {
            balance,
            form,
            frequency_mhz: 0,
        }));
        for &f in frequencies_hz {
            out.push(TermForm {
                balance,
                form: Form::Periodic,
                frequency_mhz: (f * 1e3).round() as u64,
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
    }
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
        Form::Constant | Form::Drift | Form::Periodic => String::new(),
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
/// (`coefficient` in the balance's unit, at the form's reference scale), and how it varies
/// (`frequency_hz`, the fitted one, for a sinusoid).
pub fn describe(t: &TermForm, coefficient: f64, frequency_hz: f64) -> String {
    let (what, amount) = subject(t.balance, coefficient);
    let (_, size) = subject(t.balance, coefficient.abs());
    match t.form {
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
