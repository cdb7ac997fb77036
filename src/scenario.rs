//! Scenario files for `hydrowave simulate`: parameters by canonical name, inputs, stop time;
//! run natively with the same simulator the FMU steps, sampled on a fixed output grid.

use crate::model::params::{Causality, N_INPUTS, VARIABLES};
use crate::model::{ModelError, Parameters};
use crate::simulator::{Demand, EventCounts, SimError, Simulator, DEFAULT_TOLERANCE};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

/// A time-varying input given in the scenario.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum InputSpec {
    Constant {
        value: f64,
    },
    Step {
        time: f64,
        before: f64,
        after: f64,
    },
    Sine {
        amplitude: f64,
        period: f64,
        #[serde(default)]
        offset: f64,
    },
}

impl InputSpec {
    pub fn at(&self, t: f64) -> f64 {
        match *self {
            InputSpec::Constant { value } => value,
            InputSpec::Step {
                time,
                before,
                after,
            } => {
                if t >= time - 1e-12 {
                    after
                } else {
                    before
                }
            }
            InputSpec::Sine {
                amplitude,
                period,
                offset,
            } => offset + amplitude * (2.0 * std::f64::consts::PI * t / period).sin(),
        }
    }
}

fn default_interval() -> f64 {
    1e-3
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    #[serde(default)]
    pub description: String,
    pub stop_time: f64,
    #[serde(default = "default_interval")]
    pub output_interval: f64,
    pub tolerance: Option<f64>,
    #[serde(default)]
    pub parameters: BTreeMap<String, f64>,
    #[serde(default)]
    pub inputs: BTreeMap<String, InputSpec>,
    /// CSV with a `time` column and any of the input columns, held between its rows.
    pub input_csv: Option<PathBuf>,
}

#[derive(Debug)]
pub enum ScenarioError {
    Read(PathBuf, String),
    Parse(PathBuf, String),
    Model(ModelError),
    Sim(SimError),
    Input(String),
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ScenarioError::Read(p, e) => write!(f, "cannot read {}: {e}", p.display()),
            ScenarioError::Parse(p, e) => write!(f, "{}: {e}", p.display()),
            ScenarioError::Model(e) => write!(f, "{e}"),
            ScenarioError::Sim(e) => write!(f, "{e}"),
            ScenarioError::Input(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for ScenarioError {}

/// A sampled run: `time`, the inputs, then the outputs of model.md section 9.
#[derive(Clone, Debug, Default)]
pub struct Run {
    pub columns: Vec<&'static str>,
    pub rows: Vec<Vec<f64>>,
    /// What the reference asked of the rig, and how often it asked too much.
    pub events: EventCounts,
    pub demand: Demand,
    pub velocity_capacity_m_s: f64,
    pub half_stroke_m: f64,
}

impl Run {
    pub fn col(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| *c == name)
    }

    pub fn series(&self, name: &str) -> Vec<f64> {
        match self.col(name) {
            Some(c) => self.rows.iter().map(|r| r[c]).collect(),
            None => vec![],
        }
    }

    pub fn write_csv(&self, path: &Path) -> Result<(), String> {
        let mut w = csv::Writer::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
        w.write_record(&self.columns).map_err(|e| e.to_string())?;
        for r in &self.rows {
            w.write_record(r.iter().map(|v| format!("{v:.12e}")))
                .map_err(|e| e.to_string())?;
        }
        w.flush().map_err(|e| e.to_string())
    }
}

/// A piecewise-constant input table read from CSV.
#[derive(Clone, Debug, Default)]
pub struct InputTable {
    pub time: Vec<f64>,
    pub columns: Vec<(usize, Vec<f64>)>,
}

impl InputTable {
    pub fn read(path: &Path) -> Result<Self, ScenarioError> {
        let mut rdr = csv::Reader::from_path(path)
            .map_err(|e| ScenarioError::Read(path.into(), e.to_string()))?;
        let headers: Vec<String> = rdr
            .headers()
            .map_err(|e| ScenarioError::Parse(path.into(), e.to_string()))?
            .iter()
            .map(|s| s.trim().to_string())
            .collect();
        let tcol = headers
            .iter()
            .position(|h| h == "time")
            .ok_or_else(|| ScenarioError::Parse(path.into(), "no 'time' column".into()))?;
        let input_cols: Vec<(usize, usize)> = headers
            .iter()
            .enumerate()
            .filter_map(|(i, h)| input_index(h).map(|k| (i, k)))
            .collect();
        if input_cols.is_empty() {
            return Err(ScenarioError::Parse(
                path.into(),
                "no input column (valve_command, position_reference, pto_force)".into(),
            ));
        }
        let mut t = InputTable {
            time: vec![],
            columns: input_cols.iter().map(|&(_, k)| (k, vec![])).collect(),
        };
        for (line, rec) in rdr.records().enumerate() {
            let rec = rec.map_err(|e| ScenarioError::Parse(path.into(), e.to_string()))?;
            let parse = |i: usize| -> Result<f64, ScenarioError> {
                let s = rec.get(i).unwrap_or("").trim();
                s.parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        ScenarioError::Parse(
                            path.into(),
                            format!(
                                "line {}, column '{}': '{s}' is not a finite number",
                                line + 2,
                                headers[i]
                            ),
                        )
                    })
            };
            let time = parse(tcol)?;
            if let Some(&last) = t.time.last() {
                if time <= last {
                    return Err(ScenarioError::Parse(
                        path.into(),
                        format!("line {}: time {time} does not increase", line + 2),
                    ));
                }
            }
            t.time.push(time);
            for (j, &(i, _)) in input_cols.iter().enumerate() {
                let v = parse(i)?;
                t.columns[j].1.push(v);
            }
        }
        Ok(t)
    }

    /// Zero-order hold: the value of the last row at or before `t`.
    pub fn at(&self, t: f64, out: &mut [f64; N_INPUTS]) {
        let k = self.time.partition_point(|&ti| ti <= t + 1e-12);
        if k == 0 {
            return;
        }
        for (idx, vals) in &self.columns {
            out[*idx] = vals[k - 1];
        }
    }
}

fn input_index(name: &str) -> Option<usize> {
    VARIABLES
        .iter()
        .find(|v| v.causality == Causality::Input && v.name == name)
        .map(|v| v.index)
}

impl Scenario {
    pub fn from_file(path: &Path) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| ScenarioError::Read(path.into(), e.to_string()))?;
        let mut s: Scenario =
            toml::from_str(&text).map_err(|e| ScenarioError::Parse(path.into(), e.to_string()))?;
        if let Some(p) = &s.input_csv {
            if p.is_relative() {
                s.input_csv = Some(path.parent().unwrap_or(Path::new(".")).join(p));
            }
        }
        Ok(s)
    }

    pub fn parameters(&self) -> Result<Parameters, ScenarioError> {
        let mut p = Parameters::default();
        for (k, &v) in &self.parameters {
            p.set_by_name(k, v).map_err(ScenarioError::Model)?;
        }
        p.check_consistency().map_err(ScenarioError::Model)?;
        Ok(p)
    }

    fn inputs_at(
        &self,
        t: f64,
        table: Option<&InputTable>,
    ) -> Result<[f64; N_INPUTS], ScenarioError> {
        let mut u = [0.0; N_INPUTS];
        if let Some(tab) = table {
            tab.at(t, &mut u);
        }
        for (name, spec) in &self.inputs {
            let i = input_index(name).ok_or_else(|| {
                ScenarioError::Input(format!("unknown input '{name}'; inputs are valve_command, position_reference, pto_force"))
            })?;
            u[i] = spec.at(t);
        }
        Ok(u)
    }

    /// What a generated reference will ask of the rig over the run, before running it:
    /// (largest excursion, largest speed, the rig's speed capacity, half stroke).
    pub fn demand(&self) -> Result<Option<(Demand, f64, f64)>, ScenarioError> {
        let rig = crate::model::Rig::new(self.parameters()?).map_err(ScenarioError::Model)?;
        if rig.mode != crate::model::ControllerMode::ClosedLoop {
            return Ok(None);
        }
        let ts = rig.pid.sample_time_s;
        let n = (self.stop_time / ts).floor() as usize;
        let mut d = Demand::default();
        for k in 0..=n {
            match rig.reference.value_and_rate(k as f64 * ts) {
                Some((r, rdot)) => {
                    d.max_excursion_m = d.max_excursion_m.max(r.abs());
                    d.max_speed_m_s = d.max_speed_m_s.max(rdot.abs());
                }
                None => return Ok(None),
            }
        }
        Ok(Some((
            d,
            rig.velocity_capacity_m_s(),
            rig.chambers.half_stroke_m,
        )))
    }

    /// Runs the scenario; `progress` is told the simulated time now and then.
    pub fn run(&self, mut progress: impl FnMut(f64)) -> Result<Run, ScenarioError> {
        if !(self.stop_time > 0.0 && self.stop_time.is_finite()) {
            return Err(ScenarioError::Input(format!(
                "stop_time = {} must be positive",
                self.stop_time
            )));
        }
        if !(self.output_interval > 0.0 && self.output_interval <= self.stop_time) {
            return Err(ScenarioError::Input(format!(
                "output_interval = {} must be positive and at most stop_time",
                self.output_interval
            )));
        }
        let params = self.parameters()?;
        let table = match &self.input_csv {
            Some(p) => Some(InputTable::read(p)?),
            None => None,
        };
        let mut sim = Simulator::new(
            params,
            self.inputs_at(0.0, table.as_ref())?,
            0.0,
            self.tolerance.unwrap_or(DEFAULT_TOLERANCE),
        )
        .map_err(ScenarioError::Sim)?;
        let mut columns: Vec<&'static str> = vec!["time"];
        let inputs: Vec<_> = VARIABLES
            .iter()
            .filter(|v| v.causality == Causality::Input)
            .collect();
        let outputs: Vec<_> = VARIABLES
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .collect();
        columns.extend(inputs.iter().map(|v| v.name));
        columns.extend(outputs.iter().map(|v| v.name));
        let n = (self.stop_time / self.output_interval).round() as usize;
        let mut rows = Vec::with_capacity(n + 1);
        for k in 0..=n {
            let t = k as f64 * self.output_interval;
            let u = self.inputs_at(t, table.as_ref())?;
            for (i, &v) in u.iter().enumerate() {
                sim.set_input(i, v).map_err(ScenarioError::Sim)?;
            }
            let o = sim.outputs();
            let mut row = Vec::with_capacity(columns.len());
            row.push(t);
            row.extend(inputs.iter().map(|v| u[v.index]));
            row.extend(outputs.iter().map(|v| o[v.index]));
            rows.push(row);
            if k < n {
                sim.step_to((k + 1) as f64 * self.output_interval)
                    .map_err(ScenarioError::Sim)?;
            }
            if k % 1000 == 0 {
                progress(t);
            }
        }
        Ok(Run {
            columns,
            rows,
            events: sim.s.events,
            demand: sim.s.demand,
            velocity_capacity_m_s: sim.rig.velocity_capacity_m_s(),
            half_stroke_m: sim.rig.chambers.half_stroke_m,
        })
    }
}

/// Figures of merit of a run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Summary {
    pub duration_s: f64,
    /// Statistics after the wave ramp (closed loop).
    pub tracking_rms_m: f64,
    pub tracking_max_m: f64,
    pub reference_amplitude_m: f64,
    pub pto_mean_power_w: f64,
    pub hydraulic_mean_power_w: f64,
    pub peak_command_v: f64,
    pub min_pressure_pa: f64,
    pub max_pressure_pa: f64,
    /// Controller samples at which the reference was beyond the stroke or too fast.
    pub unfollowable_samples: u64,
}

/// Summarises `run` from time `t_from` on (e.g. after the wave ramp).
pub fn summarize(run: &Run, t_from: f64) -> Summary {
    let t = run.series("time");
    let idx: Vec<usize> = (0..t.len()).filter(|&i| t[i] >= t_from - 1e-12).collect();
    let get = |name: &str| run.series(name);
    let (e, r, pto, hyd, cmd, pa, pb) = (
        get("tracking_error"),
        get("reference"),
        get("pto_power"),
        get("hydraulic_power"),
        get("command"),
        get("pressure_a"),
        get("pressure_b"),
    );
    let n = idx.len().max(1) as f64;
    let mean = |v: &Vec<f64>| idx.iter().map(|&i| v[i]).sum::<f64>() / n;
    Summary {
        duration_s: t.last().copied().unwrap_or(0.0),
        tracking_rms_m: (idx.iter().map(|&i| e[i] * e[i]).sum::<f64>() / n).sqrt(),
        tracking_max_m: idx.iter().map(|&i| e[i].abs()).fold(0.0, f64::max),
        reference_amplitude_m: idx.iter().map(|&i| r[i].abs()).fold(0.0, f64::max),
        pto_mean_power_w: mean(&pto),
        hydraulic_mean_power_w: mean(&hyd),
        peak_command_v: cmd.iter().map(|v| v.abs()).fold(0.0, f64::max),
        min_pressure_pa: pa
            .iter()
            .chain(pb.iter())
            .copied()
            .fold(f64::INFINITY, f64::min),
        max_pressure_pa: pa
            .iter()
            .chain(pb.iter())
            .copied()
            .fold(f64::NEG_INFINITY, f64::max),
        unfollowable_samples: run.events.unfollowable(),
    }
}
