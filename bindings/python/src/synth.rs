//! The rig emulator's recordings (hidden effects, the test suite's data), as `hydrowave synth`
//! writes them: to try the diagnosis, and to play a next test on the same hidden rig.

use crate::errors::RecordingError;
use hydrowave::emulator::{
    foreign_suite, mixed_suite, outside_suite, suite, synthesize as write, test_day, trust_suite,
    InputSignal, Spec,
};
use pyo3::prelude::*;
use std::path::PathBuf;

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(synthetic_names, m)?)?;
    m.add_function(wrap_pyfunction!(synthesize, m)?)?;
    Ok(())
}

fn every(duration: f64) -> Vec<Spec> {
    let mut specs = suite(duration);
    specs.extend(trust_suite(duration));
    specs.extend(outside_suite(duration));
    specs.extend(foreign_suite(duration));
    specs.extend(mixed_suite(duration));
    specs.extend(test_day(duration));
    specs
}

/// The names of every synthetic recording.
#[pyfunction]
fn synthetic_names() -> Vec<String> {
    every(8.0).into_iter().map(|s| s.name).collect()
}

/// Writes recording `name` (`duration` s) into `out`; with `input_csv` (a next_test.csv) the
/// same hidden rig plays that input instead, as round `round`. Returns the CSV's path.
#[pyfunction]
#[pyo3(signature = (name, out, duration=8.0, input_csv=None, round=1))]
fn synthesize(
    py: Python<'_>,
    name: &str,
    out: PathBuf,
    duration: f64,
    input_csv: Option<PathBuf>,
    round: u64,
) -> PyResult<PathBuf> {
    let fail = |m: String| RecordingError::new_err(m);
    let mut spec = every(duration)
        .into_iter()
        .find(|s| s.name == name)
        .ok_or_else(|| {
            fail(format!(
                "no synthetic recording is called '{name}'; hydrowave.synthetic_names() lists them"
            ))
        })?;
    if let Some(csv) = input_csv {
        let input = InputSignal::read(&csv).map_err(|e| fail(e.to_string()))?;
        let suffix = if round <= 1 {
            "next".to_string()
        } else {
            format!("next{round}")
        };
        spec = spec.playing(&format!("{name}_{suffix}"), input, round);
    }
    py.detach(|| write(&spec, &out))
        .map_err(|e| fail(e.to_string()))
}
