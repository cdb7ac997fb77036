//! A test day (`hydrowave testday`): its runs, one run diagnosed (what a Dask worker does) and
//! the day's tables, written as the CLI writes them.

use crate::errors::DiagnosisError;
use crate::fmu;
use hydrowave::testday as day;
use pyo3::prelude::*;
use std::path::PathBuf;

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(testday_recordings, m)?)?;
    m.add_function(wrap_pyfunction!(testday_missing, m)?)?;
    m.add_function(wrap_pyfunction!(testday_run, m)?)?;
    m.add_function(wrap_pyfunction!(testday_tables, m)?)?;
    Ok(())
}

fn error(e: day::TestDayError) -> PyErr {
    DiagnosisError::new_err(e.to_string())
}

/// The day's recordings in `dir`, in name order.
#[pyfunction]
fn testday_recordings(dir: PathBuf) -> PyResult<Vec<PathBuf>> {
    day::recordings(&dir).map_err(error)
}

/// The indices of the runs whose report folder `out` lacks.
#[pyfunction]
fn testday_missing(dir: PathBuf, out: PathBuf) -> PyResult<Vec<usize>> {
    Ok(day::missing(&day::recordings(&dir).map_err(error)?, &out))
}

/// Diagnoses run `index` of `dir` into `out`/NAME/; returns its name.
#[pyfunction]
fn testday_run(py: Python<'_>, dir: PathBuf, out: PathBuf, index: usize) -> PyResult<String> {
    let csvs = day::recordings(&dir).map_err(error)?;
    let csv = day::run_of(&dir, &csvs, index).map_err(error)?;
    let library = fmu::library(py)?;
    py.detach(|| day::diagnose_run(&csv, &out, &library))
        .map_err(error)?;
    Ok(day::run_dir(&out, &csv).display().to_string())
}

/// Writes testday.csv, drift.csv and testday.md into `out` from its run folders; returns the
/// markdown.
#[pyfunction]
fn testday_tables(dir: PathBuf, out: PathBuf) -> PyResult<String> {
    let csvs = day::recordings(&dir).map_err(error)?;
    let (runs, drifts) = day::collect(&csvs, &out).map_err(error)?;
    day::table::write(&out, &runs, &drifts).map_err(|e| DiagnosisError::new_err(e.to_string()))?;
    Ok(day::table::markdown(&runs, &drifts))
}
