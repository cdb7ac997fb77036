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

/// docs/parameters.md for this build's model description.
pub fn parameters() -> String {
    parameters_markdown(VARIABLES)
}
