//! FMU packaging from Python: the FMU's shared library is embedded in the extension (see
//! build.rs), written once per process to a private file that the packagers read.

use crate::errors::FmuError;
use pyo3::prelude::*;
use std::collections::BTreeMap;
use std::hash::{Hash, Hasher};
use std::path::PathBuf;
use std::sync::OnceLock;

static LIBRARY: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/fmu_library"));

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(write_fmu, m)?)?;
    Ok(())
}

/// The embedded library as a file, shared by every process of this build: named by a hash of
/// its bytes and written atomically, so that a stale or half-written copy is never read.
pub fn library(_py: Python<'_>) -> PyResult<PathBuf> {
    static PATH: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    PATH.get_or_init(write_library)
        .clone()
        .map_err(|e| FmuError::new_err(format!("cannot write the FMU library: {e}")))
}

fn write_library() -> Result<PathBuf, String> {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    LIBRARY.hash(&mut h);
    let file = std::env::temp_dir().join(format!(
        "hydrowave-{}-{:016x}.{}",
        env!("CARGO_PKG_VERSION"),
        h.finish(),
        std::env::consts::DLL_EXTENSION
    ));
    let same = std::fs::metadata(&file).is_ok_and(|m| m.len() == LIBRARY.len() as u64);
    if !same {
        let scratch = file.with_extension(format!("partial-{}", std::process::id()));
        std::fs::write(&scratch, LIBRARY).map_err(|e| format!("{}: {e}", scratch.display()))?;
        std::fs::rename(&scratch, &file).map_err(|e| format!("{}: {e}", file.display()))?;
    }
    Ok(file)
}

/// Packages the FMI 2.0 (`version` 2) or 3.0 (`version` 3) FMU at `out` with `start` values by
/// canonical parameter name.
#[pyfunction]
#[pyo3(signature = (out, version=2, start=BTreeMap::new()))]
fn write_fmu(
    py: Python<'_>,
    out: PathBuf,
    version: u8,
    start: BTreeMap<String, f64>,
) -> PyResult<()> {
    let library = library(py)?;
    let starts: Vec<(String, f64)> = start.into_iter().collect();
    let result = match version {
        2 => hydrowave::package::write_fmu(&out, &library, &starts),
        3 => hydrowave::package::write_fmu3(&out, &library, &starts),
        v => {
            return Err(FmuError::new_err(format!(
                "FMI version {v}: HydroWave packages 2 and 3"
            )))
        }
    };
    result.map_err(|e| FmuError::new_err(e.to_string()))
}
