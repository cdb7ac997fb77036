//! The recording format (docs/diagnosis.md), written once: the sidecar's tag and fields, the
//! channel names and the two modes. `Recording::read` checks a file against it; the emulator
//! writes its recordings through it.

use crate::files::FileError;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// The sidecar's `format` tag.
pub const FORMAT: &str = "hydrowave-recording/1";

pub const TIME: &str = "time";
pub const POSITION: &str = "position";
pub const VALVE_COMMAND: &str = "valve_command";
pub const POSITION_REFERENCE: &str = "position_reference";
pub const SPOOL_FEEDBACK: &str = "spool_feedback";
pub const PRESSURE_A: &str = "pressure_a";
pub const PRESSURE_B: &str = "pressure_b";
pub const SUPPLY_PRESSURE: &str = "supply_pressure";
pub const PTO_FORCE: &str = "pto_force";

/// The SI unit of a channel the workflow reads (the recording's columns are in SI units).
pub fn channel_unit(name: &str) -> &'static str {
    match name {
        TIME => "s",
        POSITION | POSITION_REFERENCE => "m",
        VALVE_COMMAND | SPOOL_FEEDBACK => "V",
        PTO_FORCE => "N",
        _ => "Pa",
    }
}

/// Channels the workflow reads; other columns are ignored.
pub const CHANNELS: [&str; 9] = [
    TIME,
    POSITION,
    VALVE_COMMAND,
    POSITION_REFERENCE,
    SPOOL_FEEDBACK,
    PRESSURE_A,
    PRESSURE_B,
    SUPPLY_PRESSURE,
    PTO_FORCE,
];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    OpenLoop,
    ClosedLoop,
}

impl Mode {
    pub const ALL: [Mode; 2] = [Mode::OpenLoop, Mode::ClosedLoop];

    /// The sidecar's `mode` value.
    pub fn name(self) -> &'static str {
        match self {
            Mode::OpenLoop => "open_loop",
            Mode::ClosedLoop => "closed_loop",
        }
    }

    pub fn from_name(name: &str) -> Option<Mode> {
        Mode::ALL.into_iter().find(|m| m.name() == name)
    }

    /// The channel that drives the rig in this mode: the valve command, or the position
    /// reference the rig's controller followed.
    pub fn drive_channel(self) -> &'static str {
        match self {
            Mode::OpenLoop => VALVE_COMMAND,
            Mode::ClosedLoop => POSITION_REFERENCE,
        }
    }
}

#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Sensor {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub noise_std: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub resolution: Option<f64>,
    /// Where a pressure transducer sits (pressure_a, pressure_b only): at the chamber (the
    /// default) or at the valve's port, which a counterbalance valve in that line parts from it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub at: Option<SensorAt>,
}

/// The place of a pressure sensor in its line.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SensorAt {
    #[default]
    Chamber,
    Port,
}

/// The sidecar `NAME.json` as written: what the rig's file knows about the rig.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SidecarFile {
    pub format: String,
    #[serde(default)]
    pub description: String,
    pub mode: String,
    #[serde(default)]
    pub parameters: BTreeMap<String, f64>,
    #[serde(default)]
    pub initial: BTreeMap<String, f64>,
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub uncertain: BTreeMap<String, [f64; 2]>,
    #[serde(default)]
    pub sensors: BTreeMap<String, Sensor>,
}

impl SidecarFile {
    /// An empty sidecar of this format for a recording in `mode`.
    pub fn new(mode: Mode, description: String) -> Self {
        SidecarFile {
            format: FORMAT.to_string(),
            description,
            mode: mode.name().to_string(),
            parameters: BTreeMap::new(),
            initial: BTreeMap::new(),
            uncertain: BTreeMap::new(),
            sensors: BTreeMap::new(),
        }
    }

    pub fn write(&self, path: &Path) -> Result<(), FileError> {
        let text = serde_json::to_string_pretty(self)
            .map_err(|e| FileError::Content(format!("{}: {e}", path.display())))?;
        std::fs::write(path, text).map_err(FileError::io(path))
    }
}
