//! A rig recording (docs/diagnosis.md): `NAME.csv` with its sidecar `NAME.json`, checked on
//! the way in so that every error names the file, the line and the column. The format is
//! written here once: the emulator writes recordings through it and the diagnosis reads them
//! through it; `quality` and `regimes` say what a recording holds before any model sees it.

pub mod format;
pub mod quality;
pub mod regimes;
pub mod start;

pub use format::{Mode, Sensor, CHANNELS};
use format::{SidecarFile, FORMAT};
use start::{start_from_first_row, Start, Stated};

use crate::model::params::{variable_by_name, Causality};
use crate::model::{param, ModelError, Parameters};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A recording, read and checked.
#[derive(Clone, Debug)]
pub struct Recording {
    pub csv: PathBuf,
    pub description: String,
    pub mode: Mode,
    /// The rig's parameters: the model's defaults overridden by the sidecar.
    pub params: Parameters,
    /// Parameters the sidecar names as known only within a range.
    pub uncertain: Vec<(String, f64, f64)>,
    pub sensors: BTreeMap<String, Sensor>,
    pub time: Vec<f64>,
    /// Each channel present in the file; NaN marks an empty cell (a missing sample).
    pub channels: BTreeMap<String, Vec<f64>>,
    /// Where the replay starts where the sidecar states no initial values.
    pub start: Start,
}

/// A recording or sidecar that cannot be read as one: the message names file, line, column.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct RecordingError(pub String);

fn err<T>(msg: String) -> Result<T, RecordingError> {
    Err(RecordingError(msg))
}

impl Recording {
    /// Whether the sidecar puts this pressure sensor at the valve's port, not at the chamber.
    pub fn sensed_at_port(&self, name: &str) -> bool {
        self.sensors.get(name).and_then(|s| s.at) == Some(format::SensorAt::Port)
    }

    /// The CSV's file name, as reports name the recording.
    pub fn file_name(&self) -> String {
        self.csv
            .file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    }

    pub fn channel(&self, name: &str) -> Option<&[f64]> {
        self.channels.get(name).map(|v| v.as_slice())
    }

    pub fn len(&self) -> usize {
        self.time.len()
    }

    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// The measurement noise of a channel: the sidecar's, else estimated from the data
    /// (second differences of a smooth signal are mostly noise: std(d2) = sqrt(6) sigma),
    /// never below the quantisation step / sqrt(12).
    pub fn noise(&self, name: &str) -> f64 {
        let s = self.sensors.get(name).cloned().unwrap_or_default();
        let quant = s.resolution.map(|r| r / 12f64.sqrt()).unwrap_or(0.0);
        if let Some(n) = s.noise_std {
            return (n * n + quant * quant).sqrt();
        }
        let Some(x) = self.channel(name) else {
            return quant;
        };
        let d2: Vec<f64> = x
            .windows(3)
            .map(|w| w[0] - 2.0 * w[1] + w[2])
            .filter(|v| v.is_finite())
            .collect();
        if d2.is_empty() {
            return quant;
        }
        let mut abs: Vec<f64> = d2.iter().map(|v| v.abs()).collect();
        abs.sort_by(f64::total_cmp);
        // The median absolute deviation is robust to the motion's own curvature at steps.
        let mad = abs[abs.len() / 2] / 0.6745;
        (mad / 6f64.sqrt()).max(quant)
    }

    /// Reads `NAME.csv` and its sidecar `NAME.json`.
    pub fn read(csv: &Path) -> Result<Recording, RecordingError> {
        if !csv.is_file() {
            return err(format!(
                "{}: no such recording (a CSV file with its sidecar NAME.json beside it)",
                csv.display()
            ));
        }
        let sidecar_path = csv.with_extension("json");
        let text = std::fs::read_to_string(&sidecar_path).map_err(|e| {
            RecordingError(format!(
                "{}: cannot read the sidecar: {e}",
                sidecar_path.display()
            ))
        })?;
        let side = Sidecar::parse(&text, &sidecar_path.display().to_string())?;
        let (headers, columns) = read_columns(csv)?;
        let origin = Origin {
            name: csv.display().to_string(),
            headers: headers.clone(),
        };
        Recording::assemble(csv, side, &origin, &headers, columns)
    }

    /// A recording from columns already in memory (a notebook's DataFrame), in SI units, with the
    /// sidecar's JSON text: the same checks as a file's, rows counted from 0. `name` stands for
    /// the file in messages and in the report.
    pub fn from_columns(
        name: &str,
        sidecar_json: &str,
        columns: Vec<(String, Vec<f64>)>,
    ) -> Result<Recording, RecordingError> {
        let side = Sidecar::parse(sidecar_json, &format!("{name}: the sidecar"))?;
        let headers: Vec<String> = columns.iter().map(|c| c.0.clone()).collect();
        let columns: Vec<Vec<f64>> = columns.into_iter().map(|c| c.1).collect();
        if let Some(k) = columns.iter().position(|c| c.len() != columns[0].len()) {
            return err(format!(
                "{name}: column '{}' has {} rows, '{}' has {}",
                headers[k],
                columns[k].len(),
                headers[0],
                columns[0].len()
            ));
        }
        let origin = Origin {
            name: name.to_string(),
            headers: vec![],
        };
        Recording::assemble(Path::new(name), side, &origin, &headers, columns)
    }

    /// The checked recording from its sidecar and its columns (as the file's header names them).
    fn assemble(
        csv: &Path,
        side: Sidecar,
        origin: &Origin,
        headers: &[String],
        columns: Vec<Vec<f64>>,
    ) -> Result<Recording, RecordingError> {
        let col = |name: &str| headers.iter().position(|h| h == name);
        let mode_name = side.mode.name();
        let required = [format::TIME, format::POSITION, side.mode.drive_channel()];
        for r in required {
            if col(r).is_none() {
                return err(format!(
                    "{}required column '{r}' is missing ({mode_name} recording); columns: {}{}",
                    origin.header(),
                    headers.join(", "),
                    crate::model::params::separator_hint(headers)
                ));
            }
        }
        let mut channels: BTreeMap<String, Vec<f64>> = BTreeMap::new();
        for (i, values) in columns.into_iter().enumerate() {
            if CHANNELS.contains(&headers[i].as_str()) && !channels.contains_key(&headers[i]) {
                channels.insert(headers[i].clone(), values);
            }
        }
        check_units(origin, &side.params, &channels)?;
        let time = channels.remove("time").unwrap_or_default();
        if time.len() < 10 {
            return err(format!(
                "{}: {} data rows; a recording needs at least 10",
                origin.name,
                time.len()
            ));
        }
        let mut rec = Recording {
            csv: csv.to_path_buf(),
            description: side.description,
            mode: side.mode,
            params: side.params,
            uncertain: side.uncertain,
            sensors: side.sensors,
            time,
            channels,
            start: Start::default(),
        };
        // Only a log that does not say where the rod starts needs the noise (to tell a moving
        // start from a still one); estimating it sorts the whole position channel.
        let noise = if side.stated.position {
            0.0
        } else {
            rec.noise(format::POSITION)
        };
        let mut params = rec.params.clone();
        rec.start = start_from_first_row(&mut params, side.stated, &rec.time, &rec.channels, noise);
        params.check_consistency().map_err(|e| {
            RecordingError(format!(
                "{}: the initial values from the first row ({}): {e}",
                origin.name,
                rec.start.from_first_row.join(", ")
            ))
        })?;
        rec.params = params;
        Ok(rec)
    }
}

/// Where the rows of a recording come from, for messages: a file's lines and numbered columns,
/// or a frame's rows and named columns.
struct Origin {
    name: String,
    /// The file's header (its columns are numbered from 1 in messages); empty for a frame.
    headers: Vec<String>,
}

impl Origin {
    fn at(&self, row: usize, column: &str) -> String {
        match self.headers.iter().position(|h| h == column) {
            Some(i) => format!(
                "{}: line {}, column {} ('{column}')",
                self.name,
                row + 2,
                i + 1
            ),
            None => format!("{}: row {row}, column '{column}'", self.name),
        }
    }

    /// Where a problem with the columns themselves is: the file's first line.
    fn header(&self) -> String {
        if self.headers.is_empty() {
            format!("{}: ", self.name)
        } else {
            format!("{}: line 1: ", self.name)
        }
    }
}

/// Below this, a supply or chamber pressure column is not in pascals: 0.1 bar would be no rig.
const LEAST_PRESSURE_PA: f64 = 1e4;

/// The checks of the values whatever their source: time present and increasing, positions within
/// the stroke (metres from mid-stroke), pressures in pascals.
fn check_units(
    origin: &Origin,
    params: &Parameters,
    channels: &BTreeMap<String, Vec<f64>>,
) -> Result<(), RecordingError> {
    let time = &channels["time"];
    for (k, w) in time.windows(2).enumerate() {
        if w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater) {
            return err(format!(
                "{}: {} s does not increase (previous {} s)",
                origin.at(k + 1, "time"),
                w[1],
                w[0]
            ));
        }
    }
    if let Some(k) = time.iter().position(|t| !t.is_finite()) {
        return err(format!("{}: empty or not a number", origin.at(k, "time")));
    }
    let half = params.get(param::CYLINDER_STROKE) / 2.0;
    for name in ["position", "position_reference"] {
        let Some(values) = channels.get(name) else {
            continue;
        };
        if let Some(k) = values.iter().position(|v| v.abs() > half * 1.05) {
            return err(format!(
                "{}: {} m is beyond the stroke +-{half} m: positions must be in metres from mid-stroke",
                origin.at(k, name),
                values[k]
            ));
        }
    }
    for name in ["pressure_a", "pressure_b", "supply_pressure"] {
        let Some(values) = channels.get(name) else {
            continue;
        };
        let largest = values
            .iter()
            .filter(|v| v.is_finite())
            .fold(0.0f64, |m, v| m.max(v.abs()));
        if largest > 0.0 && largest < LEAST_PRESSURE_PA {
            return err(format!(
                "{}: column '{name}': its largest value is {largest}, a pressure in bar (or MPa), not in Pa: pressures must be in pascals (bar x 1e5)",
                origin.name
            ));
        }
    }
    Ok(())
}

/// The sidecar, read and checked: the rig's parameters, what is uncertain, the sensors.
struct Sidecar {
    description: String,
    mode: Mode,
    params: Parameters,
    stated: Stated,
    uncertain: Vec<(String, f64, f64)>,
    sensors: BTreeMap<String, Sensor>,
}

impl Sidecar {
    /// `origin` names the sidecar in messages (its path, or what stands for it).
    fn parse(text: &str, origin: &str) -> Result<Sidecar, RecordingError> {
        let side: SidecarFile = serde_json::from_str(text).map_err(|e| {
            RecordingError(format!(
                "{origin}: line {}, column {}: {e}",
                e.line(),
                e.column()
            ))
        })?;
        if side.format != FORMAT {
            return err(format!(
                "{origin}: format is '{}', expected '{FORMAT}'",
                side.format
            ));
        }
        let Some(mode) = Mode::from_name(&side.mode) else {
            return err(format!(
                "{origin}: mode '{}' is neither {} nor {}",
                side.mode,
                Mode::OpenLoop.name(),
                Mode::ClosedLoop.name()
            ));
        };
        let line_of = |key: &str| {
            text.lines()
                .position(|l| l.contains(&format!("\"{key}\"")))
                .map(|i| format!("line {}: ", i + 1))
                .unwrap_or_default()
        };
        let params = sidecar_parameters(&side, mode, origin, &line_of)?;
        let uncertain = uncertain_ranges(&side, origin, &line_of)?;
        uncertain_on_the_rig(&params, &uncertain, origin, &line_of)?;
        for (k, sensor) in &side.sensors {
            if !CHANNELS.contains(&k.as_str()) {
                return err(format!("{origin}: unknown sensor '{k}'"));
            }
            let pressure = [format::PRESSURE_A, format::PRESSURE_B].contains(&k.as_str());
            if sensor.at.is_some() && !pressure {
                return err(format!(
                    "{origin}: {}sensor '{k}' has \"at\", which only pressure_a and pressure_b take (\"chamber\" or \"port\")",
                    line_of(k)
                ));
            }
        }
        let said = |k: &str| {
            side.initial.contains_key(k) || side.parameters.contains_key(&format!("initial.{k}"))
        };
        let stated = Stated {
            position: said(format::POSITION),
            pressures: said(format::PRESSURE_A) || said(format::PRESSURE_B),
        };
        Ok(Sidecar {
            description: side.description,
            mode,
            params,
            stated,
            uncertain,
            sensors: side.sensors,
        })
    }
}

/// The model's defaults overridden by the sidecar's parameters and initial values, the mode set.
fn sidecar_parameters(
    side: &SidecarFile,
    mode: Mode,
    origin: &str,
    line_of: &dyn Fn(&str) -> String,
) -> Result<Parameters, RecordingError> {
    let side_err = |e: ModelError| RecordingError(format!("{origin}: {e}"));
    let mut params = Parameters::default();
    for (k, &v) in &side.parameters {
        params
            .set_by_name(k, v)
            .map_err(|e| RecordingError(format!("{origin}: {}{e}", line_of(k))))?;
    }
    for (k, &v) in &side.initial {
        let name = format!("initial.{k}");
        if variable_by_name(&name).is_none() {
            return err(format!(
                "{origin}: unknown initial value '{k}' (known: position, pressure_a, pressure_b)"
            ));
        }
        params.set_by_name(&name, v).map_err(side_err)?;
    }
    let closed = mode == Mode::ClosedLoop;
    params
        .set(param::CONTROLLER_MODE, if closed { 1.0 } else { 0.0 })
        .map_err(side_err)?;
    if closed {
        params.set(param::REFERENCE_KIND, 0.0).map_err(side_err)?;
    }
    params.check_consistency().map_err(side_err)?;
    Ok(params)
}

/// Every uncertain range's ends are values of this rig: a range whose end the rig refuses (a
/// mass its supply cannot hold, a dead volume its bore outgrows) would be cut short in every fit
/// without a word, so it is refused here with the rig fact that limits it.
fn uncertain_on_the_rig(
    params: &Parameters,
    uncertain: &[(String, f64, f64)],
    origin: &str,
    line_of: &dyn Fn(&str) -> String,
) -> Result<(), RecordingError> {
    for (k, lo, hi) in uncertain {
        for end in [*lo, *hi] {
            let mut p = params.clone();
            let refused = p.set_by_name(k, end).and_then(|_| p.check_consistency());
            if let Err(e) = refused {
                return err(format!(
                    "{origin}: {}uncertain range [{lo}, {hi}] of '{k}' reaches {end}, which this rig refuses: {e}",
                    line_of(k)
                ));
            }
        }
    }
    Ok(())
}

/// The sidecar's uncertain ranges, each a parameter's and inside its declared range.
fn uncertain_ranges(
    side: &SidecarFile,
    origin: &str,
    line_of: &dyn Fn(&str) -> String,
) -> Result<Vec<(String, f64, f64)>, RecordingError> {
    let mut uncertain = vec![];
    for (k, &[lo, hi]) in &side.uncertain {
        match variable_by_name(k) {
            Some(v) if v.causality == Causality::Parameter => {
                if !(lo <= hi && lo >= v.min && hi <= v.max) {
                    return err(format!(
                        "{origin}: uncertain range [{lo}, {hi}] of '{k}' is empty or outside [{}, {}]",
                        v.min, v.max
                    ));
                }
                uncertain.push((k.clone(), lo, hi));
            }
            _ => {
                return err(format!(
                    "{origin}: {}unknown parameter '{k}' in 'uncertain'{}",
                    line_of(k),
                    crate::model::params::did_you_mean(k, Causality::Parameter)
                        .map(|s| format!(" (did you mean '{s}'?)"))
                        .unwrap_or_default()
                ))
            }
        }
    }
    Ok(uncertain)
}

/// The CSV's header and its columns of interest (others empty), every cell a finite number or
/// empty (NaN: a missing sample), with the line and column of the first that is not.
fn read_columns(csv: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), RecordingError> {
    let file = csv.display();
    let mut rdr = csv::ReaderBuilder::new()
        .flexible(false)
        .from_path(csv)
        .map_err(|e| RecordingError(format!("{file}: cannot read: {e}")))?;
    let headers: Vec<String> = rdr
        .headers()
        .map_err(|e| RecordingError(format!("{file}: line 1: {e}")))?
        .iter()
        .map(|h| h.trim().to_string())
        .collect();
    if headers.iter().all(|h| h.is_empty()) {
        return err(format!("{file}: the file is empty (no header line)"));
    }
    let wanted: Vec<bool> = headers
        .iter()
        .map(|h| CHANNELS.contains(&h.as_str()))
        .collect();
    let mut columns: Vec<Vec<f64>> = vec![vec![]; headers.len()];
    for (row, rec) in rdr.records().enumerate() {
        let line = row + 2;
        let rec = rec.map_err(|e| RecordingError(format!("{file}: line {line}: {e}")))?;
        for (i, column) in columns.iter_mut().enumerate().filter(|(i, _)| wanted[*i]) {
            let cell = rec.get(i).unwrap_or("").trim();
            let name = &headers[i];
            let value = if cell.is_empty() {
                if name == "time" {
                    return err(format!(
                        "{file}: line {line}, column {} ('time'): empty time",
                        i + 1
                    ));
                }
                f64::NAN
            } else {
                match cell.parse::<f64>() {
                    Ok(v) if v.is_finite() => v,
                    _ => {
                        return err(format!(
                            "{file}: line {line}, column {} ('{name}'): '{cell}' is not a finite number",
                            i + 1
                        ))
                    }
                }
            };
            column.push(value);
        }
    }
    Ok((headers, columns))
}
