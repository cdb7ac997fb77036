//! Packages `HydroWave.fmu`: modelDescription.xml (optionally with other start values), the
//! shared library under binaries/linux64 and documentation/index.html.

use crate::files::FileError;
use crate::model::params::{Causality, Variable, VARIABLES};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The FMU's interface: modelDescription/modelDescription.xml, the maintained source, with the
/// version of Cargo.toml (build.rs).
pub const MODEL_DESCRIPTION: &str = include_str!(concat!(env!("OUT_DIR"), "/modelDescription.xml"));

/// Platform folder of the FMI 2.0 standard for this build.
pub fn platform() -> &'static str {
    if cfg!(target_os = "linux") && cfg!(target_pointer_width = "64") {
        "linux64"
    } else if cfg!(target_os = "windows") {
        "win64"
    } else {
        "darwin64"
    }
}

fn library_file_name() -> &'static str {
    if cfg!(target_os = "windows") {
        "HydroWave.dll"
    } else if cfg!(target_os = "macos") {
        "HydroWave.dylib"
    } else {
        "HydroWave.so"
    }
}

/// The cdylib that cargo built beside the running executable.
pub fn default_library() -> Option<PathBuf> {
    let exe = std::env::current_exe().ok()?;
    let dir = exe.parent()?;
    let name = if cfg!(target_os = "windows") {
        "hydrowave.dll"
    } else if cfg!(target_os = "macos") {
        "libhydrowave.dylib"
    } else {
        "libhydrowave.so"
    };
    [dir.join(name), dir.join("..").join(name)]
        .into_iter()
        .find(|p| p.exists())
}

/// The parameter a `--start name=value` changes, once its name and value are checked.
pub fn start_parameter(name: &str, value: f64) -> Result<&'static Variable, FileError> {
    let v = VARIABLES
        .iter()
        .find(|v| v.name == name && v.causality == Causality::Parameter)
        .ok_or_else(|| {
            let hint = crate::model::params::did_you_mean(name, Causality::Parameter)
                .map(|s| format!(" (did you mean '{s}'?)"))
                .unwrap_or_default();
            FileError::Content(format!(
                "--start {name}=...: '{name}' is not a parameter of the FMU{hint}"
            ))
        })?;
    crate::model::params::check_value(v, value)
        .map_err(|e| FileError::Content(format!("--start {name}={value}: {e}")))?;
    Ok(v)
}

/// modelDescription.xml with the start values of some parameters replaced.
pub fn model_description_with_starts(starts: &[(String, f64)]) -> Result<String, FileError> {
    let mut xml = MODEL_DESCRIPTION.to_string();
    for (name, value) in starts {
        let v = start_parameter(name, *value)?;
        let broken =
            |what: &str| FileError::Content(format!("modelDescription.xml: {what} of '{name}'"));
        let key = format!("name=\"{name}\"");
        let at = xml.find(&key).ok_or_else(|| broken("no variable"))?;
        let start_at = at
            + xml[at..]
                .find("start=\"")
                .ok_or_else(|| broken("no start attribute"))?
            + 7;
        let end = start_at
            + xml[start_at..]
                .find('"')
                .ok_or_else(|| broken("an unterminated start attribute"))?;
        let text = match v.kind {
            crate::model::params::VarKind::Integer => format!("{}", *value as i64),
            crate::model::params::VarKind::Real => format!("{value:e}"),
        };
        xml.replace_range(start_at..end, &text);
    }
    Ok(xml)
}

/// Text made safe for XML and HTML, in elements and in attribute values.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// documentation/index.html: what the model is and every variable with its unit.
pub fn documentation_html() -> String {
    let mut rows = String::new();
    for v in VARIABLES {
        let kind = match v.causality {
            Causality::Parameter => {
                if v.tunable {
                    "tunable parameter"
                } else {
                    "parameter"
                }
            }
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::State => "continuous state",
            Causality::Derivative => "state derivative",
        };
        let computed = !matches!(v.causality, Causality::Parameter | Causality::Input);
        let range = if computed {
            String::new()
        } else {
            format!("{} .. {}", v.min, v.max)
        };
        let start = if computed {
            String::new()
        } else {
            format!("{}", v.start)
        };
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{kind}</td><td>{}</td><td>{start}</td><td>{range}</td><td>{}</td></tr>\n",
            v.name,
            escape(v.unit),
            escape(v.description)
        ));
    }
    format!(
        r#"<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>HydroWave FMU</title>
<style>body{{font-family:sans-serif;max-width:60em;margin:2em auto}}td,th{{border-bottom:1px solid #ccc;padding:2px 6px}}</style></head>
<body>
<h1>HydroWave: electro-hydraulic wave simulator</h1>
<p>An FMI model (2.0 in HydroWave.fmu, 3.0 in HydroWave3.fmu; co-simulation and model exchange) of the wave-energy test rig of Gomaa, Aly and Mahmoud (Helwan University,
"Development and testing of electro-hydraulic wave energy simulator"): a Bosch Rexroth 4WRPEH6 proportional
valve drives a 50/30 mm double-rod cylinder (50 cm stroke) loaded by a PTO damper and spring; a discrete PID
position loop (1 ms) makes the rod follow a step, a regular wave or an irregular JONSWAP sea (Froude-scaled),
or an external reference. Inputs: <code>valve_command</code> (open loop), <code>position_reference</code>
(external reference), <code>pto_force</code> (a co-simulated PTO's load force).</p>
<p>Equations: spool second-order dynamics with command clamp and dead time; notch-and-chamfer orifice areas with
overlap and leak area; regularised turbulent orifice flow; chamber pressures with leakage and entrained-air bulk
modulus; rod motion with viscous, Stribeck and end-stop forces; ideal or pump + relief supply. Every effect is
off at its nominal parameter value. An embedded L-stable Rosenbrock integrator (error-controlled; tolerance from
the experiment set-up, default 1e-4) restarts at every controller sample in co-simulation; in model exchange
the importer integrates the seven continuous states and every controller sample is a time event.</p>
<h2>What it reproduces from the paper</h2>
<ul>
<li>Valve step 0 to 5 V: 0-90 % rise 4 ms, overshoot 15 % (paper Fig. 18-19).</li>
<li>Throttling area versus spool displacement, eq. 9-11 (Fig. 20), with the chamfer term continuous at 0.4 mm.</li>
<li>The 37 cm closed-loop step (Fig. 22) and regular-wave tracking below 2.25 % of the amplitude.</li>
</ul>
<p>Run <code>hydrowave check</code> for the numbers.</p>
<h2>Variables</h2>
<table><tr><th>name</th><th>kind</th><th>unit</th><th>start</th><th>range</th><th>description</th></tr>
{rows}</table>
</body></html>
"#
    )
}

/// Writes the FMU archive to `out`.
pub fn write_fmu(out: &Path, library: &Path, starts: &[(String, f64)]) -> Result<(), FileError> {
    let lib = std::fs::read(library).map_err(FileError::io(library))?;
    let xml = model_description_with_starts(starts)?;
    let binary = format!("binaries/{}/{}", platform(), library_file_name());
    write_archive(out, &fmu_files(xml, binary, lib, starts)?)
}

/// Writes the FMI 3.0 archive (`HydroWave3.fmu`) to `out`: the same library, the 3.0 model
/// description derived from the 2.0 one.
pub fn write_fmu3(out: &Path, library: &Path, starts: &[(String, f64)]) -> Result<(), FileError> {
    let lib = std::fs::read(library).map_err(FileError::io(library))?;
    let xml = crate::package3::model_description(starts)?;
    let binary = format!(
        "binaries/{}/{}",
        crate::package3::platform(),
        library_file_name()
    );
    write_archive(out, &fmu_files(xml, binary, lib, starts)?)
}

/// The files of an FMU: model description, library, start values (if any), documentation.
fn fmu_files(
    xml: String,
    binary: String,
    lib: Vec<u8>,
    starts: &[(String, f64)],
) -> Result<Vec<(String, Vec<u8>)>, FileError> {
    let mut files = vec![
        ("modelDescription.xml".to_string(), xml.into_bytes()),
        (binary, lib),
    ];
    if !starts.is_empty() {
        let map: std::collections::BTreeMap<&str, f64> =
            starts.iter().map(|(k, v)| (k.as_str(), *v)).collect();
        let json = serde_json::to_string_pretty(&map)
            .map_err(|err| FileError::Content(format!("start values: {err}")))?;
        let name = format!("resources/{}", crate::fmi::resources::START_VALUES);
        files.push((name, json.into_bytes()));
    }
    files.push((
        "documentation/index.html".to_string(),
        documentation_html().into_bytes(),
    ));
    Ok(files)
}

/// Writes a zip archive of `files` to `out`, atomically (a partial archive never stays).
fn write_archive(out: &Path, files: &[(String, Vec<u8>)]) -> Result<(), FileError> {
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        crate::files::create_dir(dir)?;
    }
    let tmp = out.with_extension("fmu.partial");
    let result = (|| -> Result<(), FileError> {
        let file = std::fs::File::create(&tmp).map_err(FileError::io(&tmp))?;
        let mut zip = zip::ZipWriter::new(file);
        let opts = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated);
        let e = |source: zip::result::ZipError| FileError::Zip {
            path: tmp.clone(),
            source,
        };
        for (name, bytes) in files {
            zip.start_file(name.as_str(), opts).map_err(e)?;
            zip.write_all(bytes).map_err(|source| FileError::Io {
                path: tmp.clone(),
                source,
            })?;
        }
        zip.finish().map_err(e)?;
        Ok(())
    })();
    match result {
        Ok(()) => std::fs::rename(&tmp, out).map_err(FileError::io(out)),
        Err(e) => {
            // The partial archive is ours; failing to remove it must not hide the first error.
            std::fs::remove_file(&tmp).ok();
            Err(e)
        }
    }
}
