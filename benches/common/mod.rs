//! What the solver benches share: the open-loop replay of the reference run's commands (F3.csv,
//! one value per 1 ms sample), our own solver on it, the error measure and the timer.
#![allow(dead_code)]

use hydrowave::model::params::{input, param, N_INPUTS};
use hydrowave::model::{state, Parameters};
use hydrowave::simulator::Simulator;
use std::time::Instant;

pub fn load_f3() -> (Vec<f64>, Vec<f64>) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/reference/F3.csv");
    let mut r = csv::Reader::from_path(path).expect("../shared/reference/F3.csv");
    let h = r.headers().unwrap().clone();
    let ci = h.iter().position(|c| c == "command").unwrap();
    let pi = h.iter().position(|c| c == "position").unwrap();
    let (mut cmd, mut pos) = (vec![], vec![]);
    for rec in r.records() {
        let rec = rec.unwrap();
        cmd.push(rec[ci].parse::<f64>().unwrap());
        pos.push(rec[pi].parse::<f64>().unwrap());
    }
    (cmd, pos)
}

pub fn open_loop_params() -> Parameters {
    let mut p = Parameters::default();
    p.set(param::CONTROLLER_MODE, 0.0).unwrap();
    p
}

pub fn max_err(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

pub fn ours(cmd: &[f64], tol: f64) -> Vec<f64> {
    let mut s = Simulator::new(open_loop_params(), [0.0; N_INPUTS], 0.0, tol).unwrap();
    let mut pos = Vec::with_capacity(cmd.len());
    for (k, &u) in cmd.iter().enumerate() {
        s.set_input(input::VALVE_COMMAND, u).unwrap();
        pos.push(s.state()[state::POSITION]);
        if k + 1 < cmd.len() {
            s.step_to((k + 1) as f64 * 1e-3).unwrap();
        }
    }
    pos
}

pub fn time<F: FnMut() -> Vec<f64>>(mut f: F) -> (f64, Vec<f64>) {
    let mut best = f64::INFINITY;
    let mut out = vec![];
    for _ in 0..3 {
        let t = Instant::now();
        out = f();
        best = best.min(t.elapsed().as_secs_f64());
    }
    (best, out)
}
