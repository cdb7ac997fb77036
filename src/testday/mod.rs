//! A test day (`hydrowave testday`): a folder of recordings of one rig, each diagnosed on its
//! own, and one table of what every run calibrated, with which values move from run to run (the
//! first step of condition monitoring) and which runs a diagnosis flagged.
//!
//! The stages: `recordings` (the folder's runs, in name order) -> `diagnose_run` (one run, its
//! report folder `OUT/NAME/`, as `hydrowave diagnose` writes it; local runs in parallel, a Dask
//! worker one by index) -> `read_run` (a run's row, from its report.json alone, so the table is
//! the same wherever the runs were diagnosed) -> `drift` (each declared value's trend) ->
//! `table` (OUT/testday.csv, drift.csv, testday.md).

pub mod drift;
pub mod table;

use crate::diagnose::{self, DiagnoseError};
use crate::files::FileError;
use crate::recording::Recording;
use serde_json::Value;
use std::path::{Path, PathBuf};

pub use drift::{drift, Drift};

/// What one run's diagnosis says of a declared value.
#[derive(Clone, Debug, PartialEq)]
pub enum Calibration {
    /// Calibrated, with its 95 % interval.
    Value { value: f64, lo: f64, hi: f64 },
    /// The data leaves it undetermined; held at the stated value.
    Undetermined { held_at: f64 },
    /// The data pushed it to a bound of its range; held at the stated value.
    AtBound { held_at: f64, bound: String },
}

/// One run of the day, as its report.json tells it.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    pub recording: String,
    pub verdict: String,
    pub named: Vec<String>,
    pub reason: String,
    pub baseline_rms_m: f64,
    pub final_rms_m: f64,
    /// Each declared value: name, unit, what the run made of it.
    pub declared: Vec<(String, String, Calibration)>,
}

impl Run {
    /// Why the run stands out from the day, if it does: its diagnosis found something the
    /// calibrated rig does not explain (an effect named, an ambiguity, a residual).
    pub fn flag(&self) -> Option<String> {
        match self.verdict.as_str() {
            "none" => None,
            "named" => Some(format!("named {}", self.named.join(", "))),
            other => Some(other.to_string()),
        }
    }

    pub fn calibration(&self, name: &str) -> Option<&Calibration> {
        self.declared
            .iter()
            .find(|(n, _, _)| n == name)
            .map(|(_, _, c)| c)
    }
}

#[derive(Debug, thiserror::Error)]
pub enum TestDayError {
    #[error(transparent)]
    File(#[from] FileError),
    #[error("{0}: {1}")]
    Diagnose(String, DiagnoseError),
    #[error("{0}")]
    Content(String),
}

/// The day's recordings: every `*.csv` in `dir` with its sidecar beside it, in name order (the
/// order of the day when the names carry the run number).
pub fn recordings(dir: &Path) -> Result<Vec<PathBuf>, TestDayError> {
    let entries = std::fs::read_dir(dir).map_err(FileError::io(dir))?;
    let mut csvs: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "csv"))
        .filter(|p| p.with_extension("json").exists())
        .collect();
    csvs.sort();
    if csvs.is_empty() {
        return Err(TestDayError::Content(format!(
            "{}: no recording (NAME.csv with NAME.json beside it) to diagnose",
            dir.display()
        )));
    }
    Ok(csvs)
}

/// Run `index` of the day in `dir` (from 0, in name order), or why there is none.
pub fn run_of(dir: &Path, csvs: &[PathBuf], index: usize) -> Result<PathBuf, TestDayError> {
    csvs.get(index).cloned().ok_or_else(|| {
        TestDayError::Content(format!(
            "run {index}: {} holds runs 0 to {}",
            dir.display(),
            csvs.len().saturating_sub(1)
        ))
    })
}

/// Where run `csv`'s report folder goes in `out`.
pub fn run_dir(out: &Path, csv: &Path) -> PathBuf {
    let stem = csv.file_stem().unwrap_or_default().to_string_lossy();
    out.join(stem.as_ref())
}

/// Diagnoses one run and writes its report folder (report.json, report.html, the FMU ...).
pub fn diagnose_run(csv: &Path, out: &Path, library: &Path) -> Result<(), TestDayError> {
    let wall = std::time::Instant::now();
    let rec = Recording::read(csv).map_err(|e| TestDayError::Diagnose(name_of(csv), e.into()))?;
    let quiet = |_: &str| {};
    let d = diagnose::diagnose(std::slice::from_ref(&rec), &quiet)
        .map_err(|e| TestDayError::Diagnose(name_of(csv), e))?;
    let secs = wall.elapsed().as_secs_f64();
    diagnose::output::report::write(&rec, &d, &run_dir(out, csv), library, secs)?;
    Ok(())
}

fn name_of(csv: &Path) -> String {
    csv.file_name().unwrap_or_default().to_string_lossy().into()
}

/// The runs of `csvs` whose report folder `out` lacks (a day started again runs only those).
pub fn missing(csvs: &[PathBuf], out: &Path) -> Vec<usize> {
    (0..csvs.len())
        .filter(|&i| !run_dir(out, &csvs[i]).join("report.json").exists())
        .collect()
}

/// Diagnoses every run `out` lacks, two at a time on this machine (each diagnosis is parallel
/// inside too); `done` hears of each run as it finishes. Returns the runs that failed, with why.
pub fn diagnose_missing(
    csvs: &[PathBuf],
    out: &Path,
    library: &Path,
    done: &(dyn Fn(&Path) + Sync),
) -> Vec<(PathBuf, String)> {
    use rayon::prelude::*;
    missing(csvs, out)
        .into_par_iter()
        .filter_map(|i| {
            let result = diagnose_run(&csvs[i], out, library);
            done(&csvs[i]);
            result.err().map(|e| (csvs[i].clone(), e.to_string()))
        })
        .collect()
}

/// One run's row, read from its report folder.
pub fn read_run(dir: &Path) -> Result<Run, TestDayError> {
    let path = dir.join("report.json");
    let text = std::fs::read_to_string(&path).map_err(FileError::io(&path))?;
    let r: Value = serde_json::from_str(&text)
        .map_err(|e| TestDayError::Content(format!("{}: {e}", path.display())))?;
    let s = |v: &Value| v.as_str().unwrap_or("").to_string();
    let rms = |k: &str| r[k]["position_rms"].as_f64().unwrap_or(f64::NAN);
    Ok(Run {
        recording: s(&r["recording"]),
        verdict: s(&r["verdict"]),
        named: r["named_effects"]
            .as_array()
            .into_iter()
            .flatten()
            .map(s)
            .collect(),
        reason: s(&r["reason"]),
        baseline_rms_m: rms("baseline"),
        final_rms_m: rms("final"),
        declared: declared_of(&r),
    })
}

/// Every declared value of a report: calibrated (with its interval), undetermined, or at a bound.
fn declared_of(r: &Value) -> Vec<(String, String, Calibration)> {
    let mut out = vec![];
    let unit = |name: &str| {
        crate::model::params::variable_by_name(name)
            .map(|v| v.unit.to_string())
            .unwrap_or_default()
    };
    for (name, v) in r["calibrated_parameters"].as_object().into_iter().flatten() {
        let ci = &r["parameter_uncertainty"][name]["ci95"];
        let value = v.as_f64().unwrap_or(f64::NAN);
        let end = |k: usize| ci[k].as_f64().unwrap_or(value);
        let c = Calibration::Value {
            value,
            lo: end(0),
            hi: end(1),
        };
        out.push((name.clone(), unit(name), c));
    }
    for held in r["undetermined_parameters"]
        .as_array()
        .into_iter()
        .flatten()
    {
        let name = held["name"].as_str().unwrap_or("").to_string();
        let held_at = held["held_at"].as_f64().unwrap_or(f64::NAN);
        out.push((
            name.clone(),
            unit(&name),
            Calibration::Undetermined { held_at },
        ));
    }
    for held in r["declared_values_at_bound"]
        .as_array()
        .into_iter()
        .flatten()
    {
        let name = held["name"].as_str().unwrap_or("").to_string();
        let c = Calibration::AtBound {
            held_at: held["held_at"].as_f64().unwrap_or(f64::NAN),
            bound: held["bound"].as_str().unwrap_or("").to_string(),
        };
        out.push((name.clone(), unit(&name), c));
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

/// The declared values of the day (name, unit), in name order.
pub fn declared_names(runs: &[Run]) -> Vec<(String, String)> {
    let mut names: Vec<(String, String)> = runs
        .iter()
        .flat_map(|r| r.declared.iter().map(|(n, u, _)| (n.clone(), u.clone())))
        .collect();
    names.sort();
    names.dedup();
    names
}

/// The day: every run's row in the order of `csvs`, and each declared value's drift.
pub fn collect(csvs: &[PathBuf], out: &Path) -> Result<(Vec<Run>, Vec<Drift>), TestDayError> {
    let runs = csvs
        .iter()
        .map(|c| read_run(&run_dir(out, c)))
        .collect::<Result<Vec<_>, _>>()?;
    let drifts = drift(&runs);
    Ok((runs, drifts))
}
