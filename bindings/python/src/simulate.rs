//! The model's variables and one simulation, as `hydrowave simulate` runs it.

use crate::errors::{ParameterError, ScenarioError};
use crate::interrupt;
use hydrowave::model::params::{Causality, Parameters, VARIABLES};
use hydrowave::scenario::{InputTable, Scenario, ScenarioError as CoreError};
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::collections::BTreeMap;

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(variables, m)?)?;
    m.add_function(wrap_pyfunction!(check_parameters, m)?)?;
    m.add_function(wrap_pyfunction!(units, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    Ok(())
}

fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::State => "state",
        Causality::Derivative => "derivative",
    }
}

/// Every variable of the model: name, causality, unit, start, min, max, description.
#[pyfunction]
fn variables(py: Python<'_>) -> PyResult<Vec<Bound<'_, PyDict>>> {
    VARIABLES
        .iter()
        .filter(|v| !matches!(v.causality, Causality::State | Causality::Derivative))
        .map(|v| {
            let d = PyDict::new(py);
            d.set_item("name", v.name)?;
            d.set_item("causality", causality(v.causality))?;
            d.set_item("unit", v.unit)?;
            d.set_item("start", v.start)?;
            d.set_item("min", v.min)?;
            d.set_item("max", v.max)?;
            d.set_item("description", v.description)?;
            Ok(d)
        })
        .collect()
}

/// The unit of each named variable (`time` is in s); "" for a name the model does not have.
#[pyfunction]
fn units(names: Vec<String>) -> Vec<&'static str> {
    names
        .iter()
        .map(|n| match n.as_str() {
            "time" => "s",
            n => hydrowave::model::params::variable_by_name(n).map_or("", |v| v.unit),
        })
        .collect()
}

/// Checks parameter values by canonical name as the FMU would (name, range, consistency).
#[pyfunction]
fn check_parameters(parameters: BTreeMap<String, f64>) -> PyResult<()> {
    check(&parameters)
}

fn check(parameters: &BTreeMap<String, f64>) -> PyResult<()> {
    let mut p = Parameters::default();
    for (k, &v) in parameters {
        p.set_by_name(k, v)
            .map_err(|e| ParameterError::new_err(e.to_string()))?;
    }
    p.check_consistency()
        .map_err(|e| ParameterError::new_err(e.to_string()))
}

fn scenario_error(e: CoreError) -> PyErr {
    match e {
        CoreError::Model(m) => ParameterError::new_err(m.to_string()),
        CoreError::Cancelled(_) => pyo3::exceptions::PyKeyboardInterrupt::new_err(e.to_string()),
        other => ScenarioError::new_err(other.to_string()),
    }
}

/// Runs the scenario given as JSON (the fields of a scenario file) with an optional input table
/// (`time` and named input columns); returns (column names, one array per column, summary
/// lines, warnings). `progress(done_s, stop_s, name)` hears of the simulated time.
#[pyfunction]
#[pyo3(signature = (scenario_json, table_time=None, table_columns=vec![], progress=None))]
#[allow(clippy::type_complexity)]
fn simulate<'py>(
    py: Python<'py>,
    scenario_json: &str,
    table_time: Option<PyReadonlyArray1<'py, f64>>,
    table_columns: Vec<(String, PyReadonlyArray1<'py, f64>)>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<(
    Vec<String>,
    Vec<Bound<'py, PyArray1<f64>>>,
    Vec<String>,
    Vec<String>,
)> {
    let sc: Scenario = serde_json::from_str(scenario_json)
        .map_err(|e| ScenarioError::new_err(format!("the scenario: {e}")))?;
    let table = match table_time {
        Some(t) => Some(
            InputTable::from_columns(
                t.as_array().to_vec(),
                table_columns
                    .iter()
                    .map(|(n, a)| (n.clone(), a.as_array().to_vec()))
                    .collect(),
            )
            .map_err(scenario_error)?,
        ),
        None => None,
    };
    // A reference's parameters join the rig's here: a value out of range is a parameter's error.
    check(&sc.parameters)?;
    let params = sc.parameters().map_err(scenario_error)?;
    let stop = sc.stop_time;
    let run = interrupt::run(py, progress.as_ref(), |w| {
        sc.run_with(table.as_ref(), |t| {
            w.tick(t, stop, "simulated");
            !w.cancelled()
        })
    })?
    .map_err(scenario_error)?;
    let s = hydrowave::summary::summarize(&run, &params);
    let lines = hydrowave::summary::lines(&s, &run, &params);
    let warnings = hydrowave::summary::warnings(&s, &run, &params);
    let columns = run.columns.iter().map(|c| c.to_string()).collect();
    // Each column's buffer moves into its array: no copy, no fresh pages to fault in.
    let arrays = run
        .values
        .into_iter()
        .map(|v| PyArray1::from_vec(py, v))
        .collect();
    Ok((columns, arrays, lines, warnings))
}
