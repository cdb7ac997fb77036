//! Reads `modelDescription/modelDescription.xml`, the one source of truth for the FMU's
//! variables, and generates the Rust variable table; runs cbindgen on the FMI boundary so that
//! the exported C header is always the one the code implies.

use serde::Deserialize;
use std::fmt::Write as _;
use std::path::PathBuf;

#[derive(Deserialize)]
struct Fmd {
    #[serde(rename = "@guid")]
    guid: String,
    #[serde(rename = "LogCategories")]
    log_categories: LogCategories,
    #[serde(rename = "ModelVariables")]
    model_variables: ModelVariables,
    #[serde(rename = "ModelStructure")]
    model_structure: ModelStructure,
}

#[derive(Deserialize)]
struct ModelStructure {
    #[serde(rename = "Outputs")]
    outputs: Unknowns,
}

#[derive(Deserialize)]
struct Unknowns {
    #[serde(rename = "Unknown", default)]
    unknowns: Vec<Unknown>,
}

/// One output of the model structure: its 1-based index and those of the inputs and states it
/// depends on directly (a space-separated list; declared for every output).
#[derive(Deserialize)]
struct Unknown {
    #[serde(rename = "@index")]
    index: usize,
    #[serde(rename = "@dependencies")]
    dependencies: Option<String>,
}

#[derive(Deserialize)]
struct LogCategories {
    #[serde(rename = "Category", default)]
    categories: Vec<Category>,
}

#[derive(Deserialize)]
struct Category {
    #[serde(rename = "@name")]
    name: String,
}

#[derive(Deserialize)]
struct ModelVariables {
    #[serde(rename = "ScalarVariable", default)]
    vars: Vec<ScalarVariable>,
}

#[derive(Deserialize)]
struct ScalarVariable {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@valueReference")]
    vr: u32,
    #[serde(rename = "@causality")]
    causality: String,
    #[serde(rename = "@variability")]
    variability: String,
    #[serde(rename = "@description", default)]
    description: String,
    #[serde(rename = "Real")]
    real: Option<TypeAttrs>,
    #[serde(rename = "Integer")]
    integer: Option<TypeAttrs>,
}

#[derive(Deserialize, Clone)]
struct TypeAttrs {
    #[serde(rename = "@unit")]
    unit: Option<String>,
    #[serde(rename = "@start")]
    start: Option<f64>,
    #[serde(rename = "@min")]
    min: Option<f64>,
    #[serde(rename = "@max")]
    max: Option<f64>,
    #[serde(rename = "@nominal")]
    nominal: Option<f64>,
    /// 1-based index of the variable this one is the time derivative of.
    #[serde(rename = "@derivative")]
    derivative: Option<usize>,
}

fn const_name(name: &str) -> String {
    name.replace('.', "_").to_uppercase()
}

fn lit(x: f64) -> String {
    if x.is_infinite() {
        if x > 0.0 {
            "f64::INFINITY".into()
        } else {
            "f64::NEG_INFINITY".into()
        }
    } else if x.abs() == std::f64::consts::FRAC_PI_2 {
        // The model description's +-pi/2 (load.inclination), as the constant it is.
        format!(
            "{}std::f64::consts::FRAC_PI_2",
            if x < 0.0 { "-" } else { "" }
        )
    } else {
        format!("{x:?}_f64")
    }
}

/// The model description with Cargo.toml's version in place of its placeholder.
fn with_version(xml: &str) -> String {
    const PLACEHOLDER: &str = "version=\"CARGO_PKG_VERSION\"";
    assert!(
        xml.contains(PLACEHOLDER),
        "modelDescription.xml must say {PLACEHOLDER}: its version comes from Cargo.toml"
    );
    let version = std::env::var("CARGO_PKG_VERSION").expect("cargo sets CARGO_PKG_VERSION");
    xml.replacen(PLACEHOLDER, &format!("version=\"{version}\""), 1)
}

/// The outputs' direct dependencies, by value reference, for the FMI 3.0 description.
fn write_dependencies(out: &mut String, unknowns: &[Unknown], vars: &[ScalarVariable]) {
    let rows: Vec<String> = unknowns
        .iter()
        .map(|u| {
            let deps = u.dependencies.as_deref().unwrap_or_else(|| {
                panic!("output index {} must declare its dependencies", u.index)
            });
            let vrs: Vec<String> = deps
                .split_whitespace()
                .map(|d| {
                    vars[d.parse::<usize>().expect("an index") - 1]
                        .vr
                        .to_string()
                })
                .collect();
            format!("({}, &[{}])", vars[u.index - 1].vr, vrs.join(", "))
        })
        .collect();
    writeln!(
        out,
        "/// Each output's value reference and those of the inputs and states it depends on directly.\npub const OUTPUT_DEPENDENCIES: [(u32, &[u32]); {}] = [{}];",
        rows.len(),
        rows.join(", ")
    )
    .unwrap();
}

fn main() {
    println!("cargo:rerun-if-changed=modelDescription/modelDescription.xml");
    println!("cargo:rerun-if-changed=src/fmi/ffi.rs");
    println!("cargo:rerun-if-changed=src/fmi/ffi_me.rs");
    println!("cargo:rerun-if-changed=src/fmi/types.rs");
    println!("cargo:rerun-if-changed=cbindgen.toml");
    println!("cargo:rerun-if-changed=cbindgen3.toml");
    println!("cargo:rerun-if-changed=src/fmi/types3.rs");
    println!("cargo:rerun-if-changed=src/fmi/ffi3.rs");
    println!("cargo:rerun-if-changed=src/fmi/ffi3_me.rs");
    let xml = std::fs::read_to_string("modelDescription/modelDescription.xml")
        .expect("modelDescription/modelDescription.xml must exist");
    let fmd: Fmd = quick_xml::de::from_str(&xml).expect("modelDescription.xml does not parse");

    let mut out = String::new();
    writeln!(
        out,
        "/// GUID of modelDescription.xml, checked by fmi2Instantiate."
    )
    .unwrap();
    writeln!(out, "pub const GUID: &str = {:?};", fmd.guid).unwrap();
    let mut table = String::new();
    let (mut params, mut inputs, mut outputs) = (String::new(), String::new(), String::new());
    let (mut np, mut ni, mut no) = (0usize, 0usize, 0usize);
    let vars = &fmd.model_variables.vars;
    let attrs = |v: &ScalarVariable| match (&v.real, &v.integer) {
        (Some(t), None) => ("VarKind::Real", t.clone()),
        (None, Some(t)) => ("VarKind::Integer", t.clone()),
        _ => panic!("variable {} must be Real or Integer", v.name),
    };
    // The continuous states, in the order of their derivatives (the Model Exchange state vector).
    let states: Vec<usize> = vars
        .iter()
        .filter_map(|v| attrs(v).1.derivative.map(|d| d - 1))
        .collect();
    for v in vars {
        // FMI 3.0's independent variable `time` takes value reference 0 in HydroWave3.fmu.
        assert!(v.vr != 0, "{}: value reference 0 is FMI 3.0's time", v.name);
        let (kind, t) = attrs(v);
        let state_index = states.iter().position(|&s| vars[s].name == v.name);
        let (causality, index) = match (v.causality.as_str(), t.derivative, state_index) {
            (_, Some(d), _) => {
                let k = states.iter().position(|&s| s == d - 1).unwrap();
                ("Causality::Derivative", k)
            }
            ("parameter", ..) => {
                writeln!(
                    params,
                    "    pub const {}: usize = {np};",
                    const_name(&v.name)
                )
                .unwrap();
                np += 1;
                ("Causality::Parameter", np - 1)
            }
            ("input", ..) => {
                writeln!(
                    inputs,
                    "    pub const {}: usize = {ni};",
                    const_name(&v.name)
                )
                .unwrap();
                ni += 1;
                ("Causality::Input", ni - 1)
            }
            ("output", ..) => {
                writeln!(
                    outputs,
                    "    pub const {}: usize = {no};",
                    const_name(&v.name)
                )
                .unwrap();
                no += 1;
                ("Causality::Output", no - 1)
            }
            ("local", None, Some(k)) => ("Causality::State", k),
            (other, ..) => panic!("unsupported causality {other} of {}", v.name),
        };
        writeln!(
            table,
            "    Variable {{ name: {:?}, vr: {}, kind: {kind}, causality: {causality}, index: {index}, tunable: {}, start: {}, min: {}, max: {}, unit: {:?}, description: {:?} }},",
            v.name,
            v.vr,
            v.variability == "tunable",
            lit(t.start.unwrap_or(0.0)),
            lit(t.min.unwrap_or(f64::NEG_INFINITY)),
            lit(t.max.unwrap_or(f64::INFINITY)),
            t.unit.clone().unwrap_or_default(),
            v.description
        )
        .unwrap();
    }
    let list =
        |f: &dyn Fn(usize) -> String| states.iter().map(|&s| f(s)).collect::<Vec<_>>().join(", ");
    writeln!(
        out,
        "/// The continuous states (Model Exchange), in the order of their derivatives: value references,\n/// nominal values, and the value references of their derivatives.\npub const STATE_VRS: [u32; {n}] = [{}];\npub const STATE_NOMINALS: [f64; {n}] = [{}];\npub const DERIVATIVE_VRS: [u32; {n}] = [{}];\npub const STATE_NAMES: [&str; {n}] = [{}];",
        list(&|s| vars[s].vr.to_string()),
        list(&|s| lit(attrs(&vars[s]).1.nominal.unwrap_or(1.0))),
        vars.iter().filter(|v| attrs(v).1.derivative.is_some()).map(|v| v.vr.to_string()).collect::<Vec<_>>().join(", "),
        list(&|s| format!("{:?}", vars[s].name)),
        n = states.len()
    )
    .unwrap();
    let cats: Vec<String> = fmd
        .log_categories
        .categories
        .iter()
        .map(|c| format!("{:?}", c.name))
        .collect();
    writeln!(
        out,
        "/// The log categories of modelDescription.xml, in its order.\npub const LOG_CATEGORIES: [&str; {}] = [{}];",
        cats.len(),
        cats.join(", ")
    )
    .unwrap();
    write_dependencies(&mut out, &fmd.model_structure.outputs.unknowns, vars);
    writeln!(out, "pub const N_PARAMS: usize = {np};").unwrap();
    writeln!(out, "pub const N_INPUTS: usize = {ni};").unwrap();
    writeln!(out, "pub const N_OUTPUTS: usize = {no};").unwrap();
    writeln!(
        out,
        "/// Every variable of modelDescription.xml, in its order."
    )
    .unwrap();
    writeln!(out, "pub static VARIABLES: &[Variable] = &[\n{table}];").unwrap();
    writeln!(
        out,
        "/// Index of each parameter in `Parameters`.\npub mod param {{\n{params}}}"
    )
    .unwrap();
    writeln!(
        out,
        "/// Index of each input.\npub mod input {{\n{inputs}}}"
    )
    .unwrap();
    writeln!(
        out,
        "/// Index of each output.\npub mod output {{\n{outputs}}}"
    )
    .unwrap();

    let out_dir = PathBuf::from(std::env::var("OUT_DIR").unwrap());
    std::fs::write(out_dir.join("variables.rs"), out).unwrap();
    std::fs::write(out_dir.join("modelDescription.xml"), with_version(&xml)).unwrap();

    let header = out_dir.join("HydroWave_fmi2.h");
    let config = cbindgen::Config::from_file("cbindgen.toml").expect("cbindgen.toml");
    cbindgen::Builder::new()
        .with_config(config)
        .with_src("src/fmi/types.rs")
        .with_src("src/fmi/ffi.rs")
        .with_src("src/fmi/ffi_me.rs")
        .generate()
        .expect("cbindgen could not read the FMI boundary")
        .write_to_file(&header);
    println!("cargo:rustc-env=HYDROWAVE_FMI2_HEADER={}", header.display());

    let header3 = out_dir.join("HydroWave_fmi3.h");
    let config3 = cbindgen::Config::from_file("cbindgen3.toml").expect("cbindgen3.toml");
    cbindgen::Builder::new()
        .with_config(config3)
        .with_src("src/fmi/types3.rs")
        .with_src("src/fmi/ffi3.rs")
        .with_src("src/fmi/ffi3_me.rs")
        .generate()
        .expect("cbindgen could not read the FMI 3.0 boundary")
        .write_to_file(&header3);
    println!(
        "cargo:rustc-env=HYDROWAVE_FMI3_HEADER={}",
        header3.display()
    );
}
