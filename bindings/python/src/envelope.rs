//! Campaigns from Python: all runs here in parallel (rayon, as the CLI), or one run by index
//! for a Dask worker.

use crate::errors::CampaignError;
use crate::interrupt;
use hydrowave::envelope::Campaign;
use pyo3::prelude::*;

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(campaign_plan, m)?)?;
    m.add_function(wrap_pyfunction!(campaign_run, m)?)?;
    m.add_function(wrap_pyfunction!(campaign_local, m)?)?;
    Ok(())
}

fn campaign(text: &str, origin: &str, json: bool) -> PyResult<Campaign> {
    Campaign::from_text(text, origin, json).map_err(|e| CampaignError::new_err(e.to_string()))
}

/// The checked campaign's results header and number of runs.
#[pyfunction]
fn campaign_plan(text: &str, origin: &str, json: bool) -> PyResult<(Vec<String>, usize)> {
    let c = campaign(text, origin, json)?;
    Ok((c.header(), c.runs().len()))
}

/// Run `index` of the campaign: its results row as CSV text (what a Dask worker hands back).
#[pyfunction]
fn campaign_run(
    py: Python<'_>,
    text: &str,
    origin: &str,
    json: bool,
    index: usize,
) -> PyResult<String> {
    let c = campaign(text, origin, json)?;
    py.detach(|| hydrowave::envelope::run_one(&c, index))
        .map(|(row, _)| row)
        .map_err(|e| CampaignError::new_err(e.to_string()))
}

/// Every run on this machine's cores: (header, rows as text). `progress(done, total, "runs")`.
#[pyfunction]
#[pyo3(signature = (text, origin, json, progress=None))]
fn campaign_local(
    py: Python<'_>,
    text: &str,
    origin: &str,
    json: bool,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<(Vec<String>, Vec<Vec<String>>)> {
    let c = campaign(text, origin, json)?;
    let table = interrupt::run(py, progress.as_ref(), |w| {
        let tick = |done: usize, total: usize| w.tick(done as f64, total as f64, "runs");
        hydrowave::envelope::run_in_memory(&c, &tick, w.cancel)
    })?;
    table.ok_or_else(|| pyo3::exceptions::PyKeyboardInterrupt::new_err("campaign cancelled"))
}
