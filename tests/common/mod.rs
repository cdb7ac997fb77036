//! Helpers shared by the integration tests: the independent reference trajectories of
//! `../shared/reference/` and a native run of the simulator at 1 ms communication steps.
#![allow(dead_code)]

pub mod capi;

use hydrowave::model::params::{Causality, N_INPUTS, N_OUTPUTS};
use hydrowave::model::Parameters;
use hydrowave::simulator::Simulator;
use std::collections::HashMap;
use std::path::PathBuf;

pub fn reference_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/reference")
}

pub struct Reference {
    pub params: Parameters,
    pub stop_time: f64,
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Reference {
    pub fn load(name: &str) -> Reference {
        let dir = reference_dir();
        let json: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.join(format!("{name}.json"))).unwrap(),
        )
        .unwrap();
        let mut params = Parameters::default();
        for (k, v) in json["parameters"].as_object().unwrap() {
            params.set_by_name(k, v.as_f64().unwrap()).unwrap();
        }
        let mut rdr = csv::Reader::from_path(dir.join(format!("{name}.csv"))).unwrap();
        let columns: Vec<String> = rdr
            .headers()
            .unwrap()
            .iter()
            .map(|s| s.to_string())
            .collect();
        let rows = rdr
            .records()
            .map(|r| {
                r.unwrap()
                    .iter()
                    .map(|s| s.parse::<f64>().unwrap())
                    .collect()
            })
            .collect();
        Reference {
            params,
            stop_time: json["stop_time"].as_f64().unwrap(),
            columns,
            rows,
        }
    }

    pub fn col(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }
}

/// The reference's input columns (`valve_command`, `pto_force`, ...): (input index, column).
pub fn input_columns(r: &Reference) -> Vec<(usize, usize)> {
    hydrowave::model::params::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Input)
        .filter_map(|v| r.col(v.name).map(|c| (v.index, c)))
        .collect()
}

/// Runs the native simulator over the reference's rows; returns one output row per sample.
pub fn run_native(r: &Reference, tolerance: f64) -> Vec<[f64; N_OUTPUTS]> {
    let columns = input_columns(r);
    let mut inputs = [0.0; N_INPUTS];
    for &(i, c) in &columns {
        inputs[i] = r.rows[0][c];
    }
    let mut sim = Simulator::new(r.params.clone(), inputs, 0.0, tolerance).unwrap();
    let mut out = Vec::with_capacity(r.rows.len());
    for (k, row) in r.rows.iter().enumerate() {
        for &(i, c) in &columns {
            sim.set_input(i, row[c]).unwrap();
        }
        out.push(sim.outputs());
        if k + 1 < r.rows.len() {
            sim.step_to(r.rows[k + 1][0]).unwrap();
        }
    }
    out
}

/// The outputs that describe the last controller sample taken (`command`, `reference`,
/// `tracking_error`): at row k they are the sample of row k-1 (the interval that ended at t_k),
/// where the reference trajectories print the sample taken at t_k.
pub const SAMPLE_OUTPUTS: [&str; 3] = ["command", "reference", "tracking_error"];

/// What the project's output `name` should read at row `k` of reference `r`.
pub fn expected(r: &Reference, name: &str, k: usize) -> Option<f64> {
    let c = r.col(name)?;
    if !SAMPLE_OUTPUTS.contains(&name) {
        return Some(r.rows[k][c]);
    }
    Some(r.rows[k.saturating_sub(1)][c])
}

/// Largest |native - reference| of each output column the reference has.
pub fn worst_deviation(r: &Reference, out: &[[f64; N_OUTPUTS]]) -> HashMap<String, (f64, f64)> {
    let mut worst = HashMap::new();
    for v in hydrowave::model::params::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output)
    {
        if r.col(v.name).is_none() {
            continue;
        }
        let mut w = (0.0_f64, 0.0);
        for (k, o) in out.iter().enumerate() {
            let d = (o[v.index] - expected(r, v.name, k).unwrap()).abs();
            if d > w.0 {
                w = (d, r.rows[k][0]);
            }
        }
        worst.insert(v.name.to_string(), w);
    }
    worst
}
