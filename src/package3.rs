//! The FMI 3.0 model description of `HydroWave3.fmu`, derived from the 2.0 one (the maintained
//! source): the same variables, value references, units, ranges and start values as Float64 and
//! Int32, the same units, log categories and default experiment, and the 3.0 model structure.

use crate::files::FileError;
use crate::fmi::instance::TIME_VR;
use crate::model::params::{
    Causality, VarKind, Variable, DERIVATIVE_VRS, GUID, OUTPUT_DEPENDENCIES, STATE_NOMINALS,
    STATE_VRS, VARIABLES,
};
use crate::package::{escape, start_parameter, MODEL_DESCRIPTION};
use std::fmt::Write as _;

/// Platform folder of the FMI 3.0 standard for this build.
pub fn platform() -> &'static str {
    let arch = if cfg!(target_arch = "aarch64") {
        "aarch64"
    } else {
        "x86_64"
    };
    let os = if cfg!(target_os = "windows") {
        "windows"
    } else if cfg!(target_os = "macos") {
        "darwin"
    } else {
        "linux"
    };
    match (arch, os) {
        ("aarch64", "darwin") => "aarch64-darwin",
        ("aarch64", _) => "aarch64-linux",
        (_, "windows") => "x86_64-windows",
        (_, "darwin") => "x86_64-darwin",
        _ => "x86_64-linux",
    }
}

/// The 2.0 description's text between `<open` and `</close>` (both included).
fn block(xml: &str, open: &str, close: &str) -> Result<String, FileError> {
    let broken = || FileError::Content(format!("modelDescription.xml has no {open} block"));
    let a = xml.find(open).ok_or_else(broken)?;
    let b = a + xml[a..].find(close).ok_or_else(broken)? + close.len();
    Ok(xml[a..b].to_string())
}

/// An attribute of the 2.0 root element.
fn root_attribute(name: &str) -> String {
    let key = format!(" {name}=\"");
    let root = MODEL_DESCRIPTION
        .find("<fmiModelDescription")
        .map_or("", |i| &MODEL_DESCRIPTION[i..]);
    root.find(&key)
        .and_then(|i| {
            let rest = &root[i + key.len()..];
            rest.find('"').map(|j| rest[..j].to_string())
        })
        .unwrap_or_default()
}

/// The start value of each variable after `starts` (checked by `start_parameter`).
fn start_of(v: &Variable, starts: &[(String, f64)]) -> f64 {
    starts
        .iter()
        .find(|(n, _)| n == v.name)
        .map_or(v.start, |(_, x)| *x)
}

fn number(v: &Variable, x: f64) -> String {
    match v.kind {
        VarKind::Integer => format!("{}", x as i64),
        VarKind::Real => format!("{x:?}"),
    }
}

/// One `<Float64 .../>` or `<Int32 .../>` element.
fn variable(v: &Variable, starts: &[(String, f64)]) -> String {
    let (element, causality, variability) = match (v.kind, v.causality) {
        (kind, Causality::Parameter) => (
            kind,
            "parameter",
            if v.tunable { "tunable" } else { "fixed" },
        ),
        (kind, Causality::Input) => (
            kind,
            "input",
            if kind == VarKind::Integer {
                "discrete"
            } else {
                "continuous"
            },
        ),
        (kind, Causality::Output) => (kind, "output", "continuous"),
        (kind, Causality::State | Causality::Derivative) => (kind, "local", "continuous"),
    };
    let tag = match element {
        VarKind::Real => "Float64",
        VarKind::Integer => "Int32",
    };
    let mut a = format!(
        "<{tag} name=\"{}\" valueReference=\"{}\" causality=\"{causality}\" variability=\"{variability}\"",
        v.name, v.vr
    );
    let given = matches!(v.causality, Causality::Parameter | Causality::Input);
    if !given {
        let _ = write!(a, " initial=\"calculated\"");
    }
    let _ = write!(a, " description=\"{}\"", escape(v.description));
    if element == VarKind::Real && !v.unit.is_empty() {
        let _ = write!(a, " unit=\"{}\"", v.unit);
    }
    if given {
        for (name, x) in [("min", v.min), ("max", v.max)] {
            if x.is_finite() {
                let _ = write!(a, " {name}=\"{}\"", number(v, x));
            }
        }
        let _ = write!(a, " start=\"{}\"", number(v, start_of(v, starts)));
    }
    if let Some(k) = STATE_VRS.iter().position(|&s| s == v.vr) {
        let _ = write!(a, " nominal=\"{:?}\"", STATE_NOMINALS[k]);
    }
    if v.causality == Causality::Derivative {
        let _ = write!(a, " derivative=\"{}\"", STATE_VRS[v.index]);
    }
    a + "/>"
}

/// The model structure: outputs, state derivatives in state order, and the initial unknowns.
fn model_structure() -> String {
    let mut s = String::from("  <ModelStructure>\n");
    for (vr, deps) in OUTPUT_DEPENDENCIES {
        let deps: Vec<String> = deps.iter().map(u32::to_string).collect();
        let _ = writeln!(
            s,
            "    <Output valueReference=\"{vr}\" dependencies=\"{}\"/>",
            deps.join(" ")
        );
    }
    for vr in DERIVATIVE_VRS {
        let _ = writeln!(
            s,
            "    <ContinuousStateDerivative valueReference=\"{vr}\"/>"
        );
    }
    for v in VARIABLES.iter().filter(|v| {
        matches!(
            v.causality,
            Causality::Output | Causality::State | Causality::Derivative
        )
    }) {
        let _ = writeln!(s, "    <InitialUnknown valueReference=\"{}\"/>", v.vr);
    }
    s + "  </ModelStructure>\n"
}

/// modelDescription.xml of HydroWave3.fmu, with `starts` as start values.
pub fn model_description(starts: &[(String, f64)]) -> Result<String, FileError> {
    for (name, value) in starts {
        start_parameter(name, *value)?;
    }
    let xml = MODEL_DESCRIPTION;
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        out,
        "<fmiModelDescription fmiVersion=\"3.0\" modelName=\"HydroWave\" instantiationToken=\"{GUID}\"\n  description=\"{}\"\n  author=\"{}\" version=\"{}\" generationTool=\"HydroWave\" variableNamingConvention=\"structured\">",
        root_attribute("description"),
        root_attribute("author"),
        env!("CARGO_PKG_VERSION")
    );
    out.push_str("  <ModelExchange modelIdentifier=\"HydroWave\" canGetAndSetFMUState=\"true\" canSerializeFMUState=\"true\" providesDirectionalDerivatives=\"true\" needsCompletedIntegratorStep=\"false\"/>\n");
    out.push_str("  <CoSimulation modelIdentifier=\"HydroWave\" canGetAndSetFMUState=\"true\" canSerializeFMUState=\"true\" canHandleVariableCommunicationStepSize=\"true\" hasEventMode=\"false\" maxOutputDerivativeOrder=\"0\"/>\n");
    for (open, close) in [
        ("<UnitDefinitions>", "</UnitDefinitions>"),
        ("<LogCategories>", "</LogCategories>"),
        ("<DefaultExperiment", "/>"),
    ] {
        let _ = writeln!(out, "  {}", block(xml, open, close)?);
    }
    let _ = writeln!(
        out,
        "  <ModelVariables>\n    <Float64 name=\"time\" valueReference=\"{TIME_VR}\" causality=\"independent\" variability=\"continuous\" description=\"Simulation time\" unit=\"s\"/>"
    );
    for v in VARIABLES {
        let _ = writeln!(out, "    {}", variable(v, starts));
    }
    out.push_str("  </ModelVariables>\n");
    out.push_str(&model_structure());
    out.push_str("</fmiModelDescription>\n");
    Ok(out)
}
