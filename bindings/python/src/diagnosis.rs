//! The diagnosis of recordings (files or arrays), written as `hydrowave diagnose` writes it.

use crate::errors::{DiagnosisError, RecordingError};
use crate::{fmu, interrupt};
use hydrowave::diagnose::{diagnose_with, DiagnoseError};
use hydrowave::recording::Recording;
use numpy::PyReadonlyArray1;
use pyo3::prelude::*;
use std::path::{Path, PathBuf};

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(diagnose, m)?)?;
    m.add_function(wrap_pyfunction!(check_recording, m)?)?;
    m.add_function(wrap_pyfunction!(recording_channels, m)?)?;
    m.add_function(wrap_pyfunction!(validate, m)?)?;
    Ok(())
}

/// A recording in memory: its name, the sidecar's JSON and its columns in SI units.
type Frame<'py> = (String, String, Vec<(String, PyReadonlyArray1<'py, f64>)>);

fn read(item: &Bound<'_, PyAny>) -> PyResult<Recording> {
    let rec = if let Ok(path) = item.extract::<PathBuf>() {
        Recording::read(&path)
    } else {
        let (name, sidecar, columns): Frame = item.extract()?;
        let columns = columns
            .into_iter()
            .map(|(n, a)| (n, a.as_array().to_vec()))
            .collect();
        Recording::from_columns(&name, &sidecar, columns)
    };
    rec.map_err(|e| RecordingError::new_err(e.to_string()))
}

/// The channels a recording may have (other columns are ignored).
#[pyfunction]
fn recording_channels() -> Vec<&'static str> {
    hydrowave::recording::CHANNELS.to_vec()
}

/// Reads and checks one recording (a path, or (name, sidecar_json, columns)); returns its rows.
#[pyfunction]
fn check_recording(item: &Bound<'_, PyAny>) -> PyResult<usize> {
    Ok(read(item)?.len())
}

fn diagnosis_error(e: DiagnoseError) -> PyErr {
    match e {
        DiagnoseError::Recording(m) => RecordingError::new_err(m.to_string()),
        DiagnoseError::Cancelled => pyo3::exceptions::PyKeyboardInterrupt::new_err("cancelled"),
        other => DiagnosisError::new_err(other.to_string()),
    }
}

/// Diagnoses `recordings` (each a path or (name, sidecar_json, columns)) and writes report.json,
/// report.html, report.md, the plots, next_test.csv and the calibrated HydroWave.fmu into `out`.
/// `progress(percent, 100, line)` hears of each stage. Returns the headline the CLI prints and
/// the wall time, s.
#[pyfunction]
#[pyo3(signature = (recordings, out, progress=None))]
fn diagnose(
    py: Python<'_>,
    recordings: Vec<Bound<'_, PyAny>>,
    out: PathBuf,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<(String, f64)> {
    let recs = recordings.iter().map(read).collect::<PyResult<Vec<_>>>()?;
    let library = fmu::library(py)?;
    let wall = std::time::Instant::now();
    let d = interrupt::run(py, progress.as_ref(), |w| {
        let sink = |line: &str| {
            let done = hydrowave::diagnose::progress_percent(line).unwrap_or(0.0);
            w.tick(done, 100.0, line)
        };
        diagnose_with(&recs, &sink, Some(w.cancel))
    })?
    .map_err(diagnosis_error)?;
    let secs = wall.elapsed().as_secs_f64();
    write(&recs[0], &d, &out, &library, secs)?;
    Ok((hydrowave::diagnose::output::html::headline(&d), secs))
}

fn write(
    rec: &Recording,
    d: &hydrowave::diagnose::Diagnosis,
    out: &Path,
    library: &Path,
    secs: f64,
) -> PyResult<()> {
    hydrowave::diagnose::output::report::write(rec, d, out, library, secs)
        .map_err(|e| DiagnosisError::new_err(e.to_string()))
}

/// One row per (recording, measured channel): the noise, the RMS of measured minus model with the
/// stated values and with what the diagnosis in `diagnosis` learned, and what of each lies
/// beyond the noise (`hydrowave validate`).
type ValidationRow = (String, String, f64, f64, f64, f64, f64);

#[pyfunction]
fn validate(diagnosis: PathBuf, recordings: Vec<Bound<'_, PyAny>>) -> PyResult<Vec<ValidationRow>> {
    use hydrowave::diagnose::output::validate as v;
    let learned =
        v::read_learned(&diagnosis).map_err(|e| DiagnosisError::new_err(e.to_string()))?;
    let mut rows = vec![];
    for item in &recordings {
        let rec = read(item)?;
        let checked =
            v::validate(&rec, &learned).map_err(|e| DiagnosisError::new_err(e.to_string()))?;
        for c in &checked.channels {
            rows.push((
                checked.recording.clone(),
                c.channel.to_string(),
                c.noise,
                c.before_rms,
                c.after_rms,
                c.before_beyond_noise(),
                c.after_beyond_noise(),
            ));
        }
    }
    Ok(rows)
}
