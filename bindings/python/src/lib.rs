//! `hydrowave._core`: the HydroWave core for Python. Every function here converts arguments,
//! runs the same Rust function the CLI runs (off the GIL, interruptible) and converts the result;
//! the Python package `hydrowave` builds the user-facing objects on top.

mod diagnosis;
mod envelope;
mod errors;
mod fmu;
mod interrupt;
mod simulate;
mod synth;
mod testday;

use pyo3::prelude::*;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    simulate::register(m)?;
    diagnosis::register(m)?;
    envelope::register(m)?;
    fmu::register(m)?;
    synth::register(m)?;
    testday::register(m)?;
    Ok(())
}
