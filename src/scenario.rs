//! Scenario files for `hydrowave simulate`: parameters by canonical name, inputs, stop time;
//! run natively with the same simulator the FMU steps, sampled on a fixed output grid.

use crate::model::params::{Causality, N_INPUTS, VARIABLES};
use crate::model::{ModelError, Parameters};
use crate::simulator::{Demand, EventCounts, SimError, Simulator, DEFAULT_TOLERANCE};
use serde::Deserialize;
use std::collections::BTreeMap;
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
    /// A zero-order hold of values switched at times (a lift, a hold, a lowering): `values[k]`
    /// applies from `times[k]` on, `values[0]` before it too.
    Sequence {
        times: Vec<f64>,
        values: Vec<f64>,
    },
}

impl InputSpec {
    pub fn at(&self, t: f64) -> f64 {
        match *self {
            InputSpec::Constant { value } => value,
            InputSpec::Sequence {
                ref times,
                ref values,
            } => {
                let k = times.partition_point(|&tk| tk <= t + 1e-12);
                values[k.saturating_sub(1).min(values.len() - 1)]
            }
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

    /// What a sequence needs to mean one signal; the other kinds are always well formed.
    pub fn check(&self) -> Result<(), String> {
        let InputSpec::Sequence { times, values } = self else {
            return Ok(());
        };
        if times.is_empty() || times.len() != values.len() {
            return Err(format!(
                "a sequence needs as many values as times, at least one: {} times, {} values",
                times.len(),
                values.len()
            ));
        }
        if let Some(k) = (1..times.len()).find(|&k| times[k] <= times[k - 1]) {
            return Err(format!(
                "the times of a sequence must increase: times[{k}] = {} s follows {} s",
                times[k],
                times[k - 1]
            ));
        }
        if let Some(v) = times.iter().chain(values).find(|v| !v.is_finite()) {
            return Err(format!("a sequence holds {v}, which is not a number"));
        }
        Ok(())
    }
}

fn default_interval() -> f64 {
    1e-3
}

/// How the valve is driven: by `valve_command` (open loop) or by the PID controller following a
/// reference (closed loop). Every scenario says which, so that no input is silently ignored.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    OpenLoop,
    ClosedLoop,
}

/// Longest run `simulate` accepts, s of model time (a day; a full-scale three-hour sea at 1:5
/// is 4830 s).
pub const MAX_STOP_TIME_S: f64 = 86_400.0;
/// Above this the CSV a run would write is worth a warning, bytes.
pub const LARGE_OUTPUT_BYTES: f64 = 100e6;
/// Bytes of one CSV cell as `write_csv` prints it.
const CELL_BYTES: f64 = 20.0;

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    #[serde(default)]
    pub description: String,
    pub mode: Option<Mode>,
    pub stop_time: f64,
    #[serde(default = "default_interval")]
    pub output_interval: f64,
    pub tolerance: Option<f64>,
    #[serde(default)]
    pub parameters: BTreeMap<String, f64>,
    #[serde(default)]
    pub inputs: BTreeMap<String, InputSpec>,
    /// CSV with a `time` column and any of the input columns: `position_reference` is
    /// interpolated linearly between its rows, the others are held.
    pub input_csv: Option<PathBuf>,
    /// Where the scenario was read from, and its text (to point at lines in errors).
    #[serde(skip)]
    pub source: Option<(PathBuf, String)>,
}

#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    #[error("cannot read {path}: {1}", path = .0.display())]
    Read(PathBuf, String),
    #[error("{path}: {1}", path = .0.display())]
    Parse(PathBuf, String),
    #[error(transparent)]
    Model(ModelError),
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error("{0}")]
    Input(String),
    /// The caller asked the run to stop (a notebook's KeyboardInterrupt).
    #[error("the run was stopped at {0} s of model time")]
    Cancelled(f64),
    /// A problem with one entry of the file: file, line (1-based, 0 if unknown), message.
    #[error("{path}: {line}{2}", path = .0.display(), line = line_prefix(*.1))]
    At(PathBuf, usize, String),
}

fn line_prefix(line: usize) -> String {
    if line == 0 {
        String::new()
    } else {
        format!("line {line}: ")
    }
}

/// A sampled run: `time`, the inputs, then the outputs of model.md section 9.
#[derive(Clone, Debug, Default)]
pub struct Run {
    pub columns: Vec<&'static str>,
    /// One vector per column, in `columns` order (a column is what every reader takes whole).
    pub values: Vec<Vec<f64>>,
    /// What the reference asked of the rig, and how often it asked too much.
    pub events: EventCounts,
    pub demand: Demand,
    pub velocity_capacity_m_s: f64,
    pub half_stroke_m: f64,
    /// What the run chose that its scenario did not state, in words.
    pub notes: Vec<String>,
}

impl Run {
    pub fn col(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| *c == name)
    }

    pub fn series(&self, name: &str) -> Vec<f64> {
        self.column(name).to_vec()
    }

    /// Column `name`; empty when the run has none.
    pub fn column(&self, name: &str) -> &[f64] {
        self.col(name).map_or(&[], |c| &self.values[c])
    }

    /// Output rows.
    pub fn len(&self) -> usize {
        self.values.first().map_or(0, Vec::len)
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Writes the run as CSV from the column buffers: each value in its shortest form that reads
    /// back to the same f64 (lossless); blocks of rows formatted on every core, written in order.
    pub fn write_csv(&self, path: &Path) -> Result<(), crate::files::FileError> {
        use crate::files::FileError;
        use rayon::prelude::*;
        use std::io::Write;
        const ROWS_PER_BLOCK: usize = 8192;
        const BLOCKS_AT_ONCE: usize = 16;
        let file = std::fs::File::create(path).map_err(FileError::io(path))?;
        let mut w = std::io::BufWriter::with_capacity(1 << 20, file);
        writeln!(w, "{}", self.columns.join(",")).map_err(FileError::io(path))?;
        let starts: Vec<usize> = (0..self.len()).step_by(ROWS_PER_BLOCK).collect();
        // One set of block buffers for the whole file: fresh ones per group had the kernel
        // clear every page of the 180 MB a 600 s run writes.
        let mut blocks = vec![String::new(); BLOCKS_AT_ONCE];
        for group in starts.chunks(BLOCKS_AT_ONCE) {
            blocks.par_iter_mut().zip(group).for_each(|(text, &first)| {
                self.csv_rows(first..(first + ROWS_PER_BLOCK).min(self.len()), text)
            });
            for block in &blocks[..group.len()] {
                w.write_all(block.as_bytes()).map_err(FileError::io(path))?;
            }
        }
        w.flush().map_err(FileError::io(path))
    }

    /// Writes the run as Parquet: the CSV's columns as DOUBLE, straight from the column buffers.
    pub fn write_parquet(&self, path: &Path) -> Result<(), crate::files::FileError> {
        crate::parquet_columns::write(path, &self.columns, &self.values)
    }

    /// The CSV text of `rows`, in place of what `text` held.
    fn csv_rows(&self, rows: std::ops::Range<usize>, text: &mut String) {
        text.clear();
        text.reserve(rows.len() * self.values.len() * 20);
        let mut numbers = zmij::Buffer::new();
        for k in rows {
            for (c, column) in self.values.iter().enumerate() {
                if c > 0 {
                    text.push(',');
                }
                text.push_str(finite_or_nan(&mut numbers, column[k]));
            }
            text.push('\n');
        }
    }
}

/// `v` as zmij writes it (the shortest form that reads back the same f64, as ryu's, but
/// faster); a non-finite value as Rust prints it (NaN, inf), which CSV readers take.
fn finite_or_nan(numbers: &mut zmij::Buffer, v: f64) -> &str {
    if v.is_finite() {
        numbers.format_finite(v)
    } else if v.is_nan() {
        "NaN"
    } else if v > 0.0 {
        "inf"
    } else {
        "-inf"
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
        let tcol = headers.iter().position(|h| h == "time").ok_or_else(|| {
            ScenarioError::Parse(
                path.into(),
                format!(
                    "line 1: no 'time' column{}",
                    crate::model::params::separator_hint(&headers)
                ),
            )
        })?;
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

    /// A table from columns in memory (a notebook's arrays): `time` strictly increasing, each
    /// column an input by name, as long as `time`, every value finite.
    pub fn from_columns(
        time: Vec<f64>,
        columns: Vec<(String, Vec<f64>)>,
    ) -> Result<Self, ScenarioError> {
        let bad = |m: String| Err(ScenarioError::Input(m));
        if let Some(k) = time
            .windows(2)
            .position(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
        {
            return bad(format!(
                "input times must increase: time[{}] = {} follows time[{k}] = {}",
                k + 1,
                time[k + 1],
                time[k]
            ));
        }
        let mut table = InputTable {
            time,
            columns: vec![],
        };
        for (name, values) in columns {
            let Some(index) = input_index(&name) else {
                return bad(format!("unknown input '{name}'; inputs are valve_command, position_reference, pto_force"));
            };
            if values.len() != table.time.len() {
                return bad(format!(
                    "input '{name}' has {} values for {} times",
                    values.len(),
                    table.time.len()
                ));
            }
            if let Some(k) = values.iter().position(|v| !v.is_finite()) {
                return bad(format!("input '{name}': value {k} is not a finite number"));
            }
            table.columns.push((index, values));
        }
        Ok(table)
    }

    /// The inputs at `t`: a position reference interpolated linearly between rows (a
    /// reference sampled coarser than the controller would otherwise be a staircase that asks
    /// for infinite speed at every step), the valve command and load held, as a DAQ holds them.
    pub fn at(&self, t: f64, out: &mut [f64; N_INPUTS]) {
        let k = self.time.partition_point(|&ti| ti <= t + 1e-12);
        if k == 0 {
            return;
        }
        for (idx, vals) in &self.columns {
            out[*idx] =
                if *idx == crate::model::params::input::POSITION_REFERENCE && k < self.time.len() {
                    let (t0, t1) = (self.time[k - 1], self.time[k]);
                    vals[k - 1] + (vals[k] - vals[k - 1]) * ((t - t0) / (t1 - t0)).clamp(0.0, 1.0)
                } else {
                    vals[k - 1]
                };
        }
    }
}

use crate::simulator::input_name;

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
        s.source = Some((path.to_path_buf(), text));
        if let Some(p) = &s.input_csv {
            if p.is_relative() {
                s.input_csv = Some(path.parent().unwrap_or(Path::new(".")).join(p));
            }
        }
        Ok(s)
    }

    /// An error about `key`, at the line of the file that names it.
    fn at(&self, key: &str, message: String) -> ScenarioError {
        match &self.source {
            Some((path, text)) => {
                let line = text
                    .lines()
                    .position(|l| {
                        l.contains(&format!("\"{key}\"")) || l.trim_start().starts_with(key)
                    })
                    .map(|i| i + 1)
                    .unwrap_or(0);
                ScenarioError::At(path.clone(), line, message)
            }
            None => ScenarioError::Input(message),
        }
    }

    /// The index of input `name`, or an error at its line with the name it probably meant.
    fn input(&self, name: &str) -> Result<usize, ScenarioError> {
        input_index(name).ok_or_else(|| {
            let hint = crate::model::params::did_you_mean(name, Causality::Input)
                .map(|s| format!(" (did you mean '{s}'?)"))
                .unwrap_or_default();
            self.at(name, format!("unknown input '{name}'{hint}; inputs are valve_command, position_reference, pto_force"))
        })
    }

    /// The mode, which every scenario must state.
    pub fn mode(&self) -> Result<Mode, ScenarioError> {
        self.mode.ok_or_else(|| {
            self.at(
                "stop_time",
                "say how the valve is driven: mode = \"open_loop\" (valve_command) or mode = \"closed_loop\" (the PID follows a reference)".into(),
            )
        })
    }

    pub fn parameters(&self) -> Result<Parameters, ScenarioError> {
        Ok(self.configured()?.0)
    }

    /// The parameters, and what they hold that the scenario did not state (the initial
    /// pressures that hold the load), in words for the summary.
    pub fn configured(&self) -> Result<(Parameters, Vec<String>), ScenarioError> {
        let mode = self.mode()?;
        let mut p = Parameters::default();
        let wanted = if mode == Mode::ClosedLoop { 1.0 } else { 0.0 };
        p.set(crate::model::param::CONTROLLER_MODE, wanted)
            .map_err(ScenarioError::Model)?;
        for (k, &v) in &self.parameters {
            if k == "controller.mode" && v != wanted {
                return Err(self.at(k, format!("controller.mode = {v} contradicts mode = {mode:?}; leave controller.mode out (mode sets it)")));
            }
            p.set_by_name(k, v).map_err(|e| self.at(k, e.to_string()))?;
        }
        let stated = ["initial.pressure_a", "initial.pressure_b"]
            .iter()
            .any(|k| self.parameters.contains_key(*k));
        let notes = crate::model::initial::hold_the_load_unless_stated(&mut p, stated);
        p.check_consistency().map_err(ScenarioError::Model)?;
        Ok((p, notes.into_iter().collect()))
    }

    /// Refuses inputs the mode ignores (a valve command in closed loop, a reference in open loop
    /// or beside a generated one): the one rule is `model::ignored_input`.
    pub fn check_inputs(&self, table: Option<&InputTable>) -> Result<(), ScenarioError> {
        let p = self.parameters()?;
        let mut given: Vec<(String, usize)> = vec![];
        for (name, spec) in &self.inputs {
            let i = self.input(name)?;
            spec.check()
                .map_err(|e| self.at(name, format!("input '{name}': {e}")))?;
            given.push((name.clone(), i));
        }
        if let Some(t) = table {
            given.extend(
                t.columns
                    .iter()
                    .map(|(i, _)| (input_name(*i).to_string(), *i)),
            );
        }
        for (name, i) in given {
            if let Some(why) = crate::model::ignored_input(&p, i) {
                return Err(self.at(&name, format!("input '{name}' would be ignored: {why}")));
            }
        }
        Ok(())
    }

    /// Size of the CSV a run writes, bytes (an estimate).
    pub fn output_bytes(&self) -> f64 {
        let rows = self.stop_time / self.output_interval + 1.0;
        let columns = 1 + VARIABLES
            .iter()
            .filter(|v| matches!(v.causality, Causality::Input | Causality::Output))
            .count();
        rows * columns as f64 * CELL_BYTES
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
            let i = self.input(name)?;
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
        let Some((max_excursion_m, max_speed_m_s)) = rig.reference.largest_over_samples(ts, n + 1)
        else {
            return Ok(None);
        };
        let d = Demand {
            max_excursion_m,
            max_speed_m_s,
        };
        Ok(Some((
            d,
            rig.velocity_capacity_m_s(),
            rig.chambers.half_stroke_m,
        )))
    }

    /// Runs the scenario; `progress` is told the simulated time now and then.
    pub fn run(&self, mut progress: impl FnMut(f64)) -> Result<Run, ScenarioError> {
        let table = match &self.input_csv {
            Some(p) => Some(InputTable::read(p)?),
            None => None,
        };
        self.run_with(table.as_ref(), |t| {
            progress(t);
            true
        })
    }

    /// Runs the scenario with `table` as its input table (read from `input_csv`, or built in
    /// memory); `progress` is told the simulated time now and then and stops the run by
    /// answering false.
    pub fn run_with(
        &self,
        table: Option<&InputTable>,
        mut progress: impl FnMut(f64) -> bool,
    ) -> Result<Run, ScenarioError> {
        if !(self.stop_time > 0.0 && self.stop_time <= MAX_STOP_TIME_S) {
            return Err(self.at("stop_time", format!(
                "stop_time = {} s must be positive and at most {MAX_STOP_TIME_S} s (a day of model time); split longer campaigns into runs",
                self.stop_time
            )));
        }
        if !(self.output_interval > 0.0 && self.output_interval <= self.stop_time) {
            return Err(ScenarioError::Input(format!(
                "output_interval = {} must be positive and at most stop_time",
                self.output_interval
            )));
        }
        let (params, notes) = self.configured()?;
        self.check_inputs(table)?;
        let mut sim = Simulator::new(
            params,
            self.inputs_at(0.0, table)?,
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
        let mut values = vec![Vec::with_capacity(n + 1); columns.len()];
        for k in 0..=n {
            let t = k as f64 * self.output_interval;
            let u = self.inputs_at(t, table)?;
            for (i, &v) in u.iter().enumerate() {
                sim.set_input(i, v).map_err(ScenarioError::Sim)?;
            }
            let o = sim.outputs();
            let row = std::iter::once(t)
                .chain(inputs.iter().map(|v| u[v.index]))
                .chain(outputs.iter().map(|v| o[v.index]));
            for (column, v) in values.iter_mut().zip(row) {
                column.push(v);
            }
            if k < n {
                // Inputs are set at every controller sample, whatever the output interval: a
                // coarser grid would hold an interpolated reference as a staircase.
                let (t0, t1) = (t, (k + 1) as f64 * self.output_interval);
                let sub = ((t1 - t0) / sim.sample_time()).round().max(1.0) as usize;
                for j in 1..=sub {
                    let tj = t0 + (t1 - t0) * j as f64 / sub as f64;
                    sim.step_to(tj).map_err(ScenarioError::Sim)?;
                    if j < sub {
                        let u = self.inputs_at(tj, table)?;
                        for (i, &v) in u.iter().enumerate() {
                            sim.set_input(i, v).map_err(ScenarioError::Sim)?;
                        }
                    }
                }
            }
            if k % 1000 == 0 && !progress(t) {
                return Err(ScenarioError::Cancelled(t));
            }
        }
        Ok(Run {
            columns,
            values,
            events: sim.s.events,
            demand: sim.s.demand,
            velocity_capacity_m_s: sim.rig.velocity_capacity_m_s(),
            half_stroke_m: sim.rig.chambers.half_stroke_m,
            notes,
        })
    }
}
