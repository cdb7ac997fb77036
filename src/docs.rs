//! The parameter table of docs/parameters.md, generated from the variable table (itself made
//! from modelDescription/modelDescription.xml), so that the docs cannot drift from the FMU:
//! a test compares the file with this output.

use crate::model::params::{Causality, VarKind, Variable, VARIABLES};

fn number(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if (1e-3..1e5).contains(&v.abs()) {
        format!("{}", (v * 1e6).round() / 1e6)
    } else {
        format!("{v:e}")
    }
}

fn kind(v: &Variable) -> &'static str {
    match (v.kind, v.tunable) {
        (VarKind::Integer, _) => "integer",
        (_, true) => "tunable",
        _ => "",
    }
}

/// docs/parameters.md for `vars`.
pub fn parameters_markdown(vars: &[Variable]) -> String {
    let mut s = format!(
        "# Parameters, inputs and outputs\n\n\
         HydroWave {}. Generated from `modelDescription/modelDescription.xml` by `hydrowave parameters --out docs/parameters.md`;\n\
         a test fails when this file and the model description differ. Units are SI, pressures gauge.\n\
         *tunable* parameters may change during a run (FMU: in step mode; the others only before initialisation).\n\n\
         ## Parameters\n\n| name | unit | default | min | max | | meaning |\n|---|---|---|---|---|---|---|\n",
        env!("CARGO_PKG_VERSION")
    );
    for v in vars.iter().filter(|v| v.causality == Causality::Parameter) {
        s.push_str(&format!(
            "| `{}` | {} | {} | {} | {} | {} | {} |\n",
            v.name,
            v.unit,
            number(v.start),
            number(v.min),
            number(v.max),
            kind(v),
            v.description
        ));
    }
    for (title, c) in [("Inputs", Causality::Input), ("Outputs", Causality::Output)] {
        s.push_str(&format!(
            "\n## {title}\n\n| name | unit | meaning |\n|---|---|---|\n"
        ));
        for v in vars.iter().filter(|v| v.causality == c) {
            s.push_str(&format!(
                "| `{}` | {} | {} |\n",
                v.name, v.unit, v.description
            ));
        }
    }
    s
}

/// The form codes of the correction terms (`correction.*_form`), from the model's library.
pub fn correction_forms_markdown() -> String {
    use crate::model::correction::{Form, Rate, Shape, Var, RATES, SHAPES, VARS};
    let mut s = String::from(
        "\n## Correction forms\n\n\
         A `correction.<balance>_<slot>_form` code says which dimensionless form phi its coefficient \
         multiplies (0 = off; docs/diagnosis.md, \"Beyond the vocabulary\"). \
         Codes 1, 2, 3: a constant, a drift t / 10 s, and sin(2 pi f t + phase) with the slot's frequency \
         and phase. Code 100 + 10 var + shape: shape(var). Code 1000 + 100 rate + 10 var + shape: \
         shape(var) times the sign of the rate (a friction-like term). \
         Code 3000 + 100 var + knee (1 to 99): sign(z) max(|z| - knee / 100, 0), the excess of z \
         beyond a knee in hundredths of its scale (with a coefficient against it, a saturation). \
         Code 4000 + the code of a 100 or 1000 form: that form times t / 10 s (a coefficient that \
         grows in time). Code 6000 + 100 var + width (1 to 99): the deflection through a play \
         (backlash) of that width in thousandths of z's scale, clamp((z - m) / r, -1, 1) with r half \
         the width and m where the play stands, moved at each controller sample to stay within r of \
         z (a hysteresis loop; a load behind a clearance). Code 7000 + 100 var + width, var 0 or 7: \
         the rate of z (spool or rod velocity over its scale) times (1 - d^8) with d that \
         deflection, the rate while inside the play (what a load behind the clearance does not feel). \
         The play's position is part of the FMU state.\n\n| var | z |\n|---|---|\n",
    );
    for (i, v) in VARS.iter().enumerate() {
        s.push_str(&format!("| {i} | {} |\n", Var::symbol(*v)));
    }
    s.push_str("\n| shape | of z |\n|---|---|\n");
    for (i, sh) in SHAPES.iter().enumerate() {
        // A bar inside a table cell must be escaped.
        s.push_str(&format!(
            "| {i} | {} |\n",
            Shape::formula(*sh).replace('|', "\\|")
        ));
    }
    s.push_str("\n| rate | sign of |\n|---|---|\n");
    for (i, r) in RATES.iter().enumerate() {
        let what = match r {
            Rate::Velocity => "the rod velocity v (tanh over friction.smoothing_velocity)",
            Rate::SpoolVelocity => "the spool velocity w_v",
        };
        s.push_str(&format!("| {i} | {what} |\n"));
    }
    let example = Form::Signed(Var::Position, Shape::PositivePart, Rate::Velocity).code();
    s.push_str(&format!(
        "\nFor example {example} is max(y / (L/2), 0) sign(v): a drag that grows from mid-stroke to the top; \
         {} is the excess of p_A / p_S0 beyond 0.6 (a relief valve's flow, with a negative coefficient); \
         {} is the valve command's gain changing in time.\n",
        Form::Beyond(Var::PressureA, 60).code(),
        Form::Drifting(Var::Command, Shape::Linear, None).code()
    ));
    s
}

/// docs/parameters.md for this build's model description.
pub fn parameters() -> String {
    parameters_markdown(VARIABLES) + &correction_forms_markdown()
}
