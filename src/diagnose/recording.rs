//! A rig recording (docs/diagnosis.md): `NAME.csv` with its sidecar `NAME.json`, checked on
//! the way in so that every error names the file, the line and the column.

use crate::model::params::{variable_by_name, Causality};
use crate::model::{param, ModelError, Parameters};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Channels the workflow reads; other columns are ignored.
pub const CHANNELS: [&str; 9] = [
    "time",
    "position",
    "valve_command",
    "position_reference",
    "spool_feedback",
    "pressure_a",
    "pressure_b",
    "supply_pressure",
    "pto_force",
];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    OpenLoop,
    ClosedLoop,
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sensor {
    pub noise_std: Option<f64>,
    pub resolution: Option<f64>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SidecarFile {
    format: String,
    #[serde(default)]
    description: String,
    mode: String,
    #[serde(default)]
    parameters: BTreeMap<String, f64>,
    #[serde(default)]
    initial: BTreeMap<String, f64>,
    #[serde(default)]
    uncertain: BTreeMap<String, [f64; 2]>,
    #[serde(default)]
    sensors: BTreeMap<String, Sensor>,
}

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
}

/// Recording errors are diagnosis errors: one type, one message that names file, line, column.
pub use super::DiagnoseError as RecordingError;

fn err<T>(msg: String) -> Result<T, RecordingError> {
    Err(RecordingError::Recording(msg))
}

impl Recording {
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

    pub fn read(csv: &Path) -> Result<Recording, RecordingError> {
        let sidecar_path = csv.with_extension("json");
        let text = std::fs::read_to_string(&sidecar_path).map_err(|e| {
            RecordingError::Recording(format!(
                "{}: cannot read the sidecar: {e}",
                sidecar_path.display()
            ))
        })?;
        let side: SidecarFile = serde_json::from_str(&text).map_err(|e| {
            RecordingError::Recording(format!(
                "{}: line {}, column {}: {e}",
                sidecar_path.display(),
                e.line(),
                e.column()
            ))
        })?;
        if side.format != "hydrowave-recording/1" {
            return err(format!(
                "{}: format is '{}', expected 'hydrowave-recording/1'",
                sidecar_path.display(),
                side.format
            ));
        }
        let mode = match side.mode.as_str() {
            "open_loop" => Mode::OpenLoop,
            "closed_loop" => Mode::ClosedLoop,
            m => {
                return err(format!(
                    "{}: mode '{m}' is neither open_loop nor closed_loop",
                    sidecar_path.display()
                ))
            }
        };
        let side_err =
            |e: ModelError| RecordingError::Recording(format!("{}: {e}", sidecar_path.display()));
        let line_of = |key: &str| {
            text.lines()
                .position(|l| l.contains(&format!("\"{key}\"")))
                .map(|i| format!("line {}: ", i + 1))
                .unwrap_or_default()
        };
        let mut params = Parameters::default();
        for (k, &v) in &side.parameters {
            params.set_by_name(k, v).map_err(|e| {
                RecordingError::Recording(format!("{}: {}{e}", sidecar_path.display(), line_of(k)))
            })?;
        }
        for (k, &v) in &side.initial {
            let name = format!("initial.{k}");
            if variable_by_name(&name).is_none() {
                return err(format!(
                    "{}: unknown initial value '{k}' (known: position, pressure_a, pressure_b)",
                    sidecar_path.display()
                ));
            }
            params.set_by_name(&name, v).map_err(side_err)?;
        }
        params
            .set(
                param::CONTROLLER_MODE,
                if mode == Mode::ClosedLoop { 1.0 } else { 0.0 },
            )
            .map_err(side_err)?;
        if mode == Mode::ClosedLoop {
            params.set(param::REFERENCE_KIND, 0.0).map_err(side_err)?;
        }
        params.check_consistency().map_err(side_err)?;
        let mut uncertain = vec![];
        for (k, &[lo, hi]) in &side.uncertain {
            match variable_by_name(k) {
                Some(v) if v.causality == Causality::Parameter => {
                    if !(lo <= hi && lo >= v.min && hi <= v.max) {
                        return err(format!(
                            "{}: uncertain range [{lo}, {hi}] of '{k}' is empty or outside [{}, {}]",
                            sidecar_path.display(),
                            v.min,
                            v.max
                        ));
                    }
                    uncertain.push((k.clone(), lo, hi));
                }
                _ => {
                    return err(format!(
                        "{}: {}unknown parameter '{k}' in 'uncertain'{}",
                        sidecar_path.display(),
                        line_of(k),
                        crate::model::params::did_you_mean(k, Causality::Parameter)
                            .map(|s| format!(" (did you mean '{s}'?)"))
                            .unwrap_or_default()
                    ))
                }
            }
        }
        for k in side.sensors.keys() {
            if !CHANNELS.contains(&k.as_str()) {
                return err(format!("{}: unknown sensor '{k}'", sidecar_path.display()));
            }
        }

        let file = csv.display();
        let mut rdr = csv::ReaderBuilder::new()
            .flexible(false)
            .from_path(csv)
            .map_err(|e| RecordingError::Recording(format!("{file}: cannot read: {e}")))?;
        let headers: Vec<String> = rdr
            .headers()
            .map_err(|e| RecordingError::Recording(format!("{file}: line 1: {e}")))?
            .iter()
            .map(|h| h.trim().to_string())
            .collect();
        if headers.iter().all(|h| h.is_empty()) {
            return err(format!("{file}: the file is empty (no header line)"));
        }
        let col = |name: &str| headers.iter().position(|h| h == name);
        let mut required = vec!["time", "position"];
        required.push(if mode == Mode::OpenLoop {
            "valve_command"
        } else {
            "position_reference"
        });
        for r in &required {
            if col(r).is_none() {
                return err(format!(
                    "{file}: line 1: required column '{r}' is missing ({} recording); columns: {}{}",
                    side.mode,
                    headers.join(", "),
                    crate::model::params::separator_hint(&headers)
                ));
            }
        }
        let present: Vec<(usize, &str)> = CHANNELS
            .iter()
            .filter_map(|c| col(c).map(|i| (i, *c)))
            .collect();
        let mut channels: BTreeMap<String, Vec<f64>> = present
            .iter()
            .map(|(_, c)| (c.to_string(), vec![]))
            .collect();
        let half = params.get(param::CYLINDER_STROKE) / 2.0;
        for (row, rec) in rdr.records().enumerate() {
            let line = row + 2;
            let rec =
                rec.map_err(|e| RecordingError::Recording(format!("{file}: line {line}: {e}")))?;
            for &(i, name) in &present {
                let cell = rec.get(i).unwrap_or("").trim();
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
                if name == "time" {
                    if let Some(&last) = channels["time"].last() {
                        if value <= last {
                            return err(format!(
                                "{file}: line {line}, column {} ('time'): {value} s does not increase (previous {last} s)",
                                i + 1
                            ));
                        }
                    }
                }
                if (name == "position" || name == "position_reference") && value.abs() > half * 1.05
                {
                    return err(format!(
                        "{file}: line {line}, column {} ('{name}'): {value} m is beyond the stroke +-{half} m: positions must be in metres from mid-stroke",
                        i + 1
                    ));
                }
                channels.get_mut(name).expect("channel present").push(value);
            }
        }
        let time = channels.remove("time").unwrap_or_default();
        if time.len() < 10 {
            return err(format!(
                "{file}: {} data rows; a recording needs at least 10",
                time.len()
            ));
        }
        Ok(Recording {
            csv: csv.to_path_buf(),
            description: side.description,
            mode,
            params,
            uncertain,
            sensors: side.sensors,
            time,
            channels,
        })
    }
}
