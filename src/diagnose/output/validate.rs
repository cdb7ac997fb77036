//! Judged on a run it did not see: what a diagnosis learned (the values its final model changed
//! from the stated ones: calibrated values, effects, discovered terms) applied to another
//! recording of the same rig, replayed from that recording's own inputs and sidecar, and
//! compared channel by channel with the model before calibration.

use crate::diagnose::evidence::replay::{replay, settle_moving_start, Trace};
use crate::diagnose::Diagnosis;
use crate::files::FileError;
use crate::model::params::{variable_by_name, VARIABLES};
use crate::model::Parameters;
use crate::recording::quality::MEASURED;
use crate::recording::Recording;
use serde_json::{json, Map, Value};
use std::path::Path;

/// The file a diagnosis writes beside its report: what it learned, by parameter name.
pub const LEARNED_FILE: &str = "calibrated.json";
const LEARNED_FORMAT: &str = "hydrowave-calibrated/1";

/// The values the final model changed from the diagnosed recording's stated ones, but for
/// declared values the data left undetermined (no calibration to carry).
pub fn learned(d: &Diagnosis, diagnosed: &Recording) -> Vec<(String, f64)> {
    let undetermined = |i: usize| d.uncertain_indices().contains(&i) && d.final_fit.undetermined(i);
    VARIABLES
        .iter()
        .filter(|v| v.causality == crate::model::params::Causality::Parameter)
        .filter(|v| d.final_fit.params.get(v.index) != diagnosed.params.get(v.index))
        .filter(|v| !undetermined(v.index))
        .map(|v| (v.name.to_string(), d.final_fit.params.get(v.index)))
        .collect()
}

/// `calibrated.json`: the learned values and the recordings they were learned from.
pub fn learned_json(d: &Diagnosis, diagnosed: &Recording) -> Value {
    let values: Map<String, Value> = learned(d, diagnosed)
        .into_iter()
        .map(|(n, v)| (n, json!(v)))
        .collect();
    json!({ "format": LEARNED_FORMAT,
            "learned_from": d.recordings.iter().map(|r| r.name.clone()).collect::<Vec<_>>(),
            "parameters": values })
}

/// Reads the learned values a diagnosis wrote into `dir`.
pub fn read_learned(dir: &Path) -> Result<Vec<(String, f64)>, FileError> {
    let path = dir.join(LEARNED_FILE);
    let text = std::fs::read_to_string(&path).map_err(|e| {
        FileError::Content(format!(
            "{}: {e}; --diagnosis takes the folder `hydrowave diagnose --out` wrote",
            path.display()
        ))
    })?;
    let bad = |why: String| FileError::Content(format!("{}: {why}", path.display()));
    let v: Value = serde_json::from_str(&text).map_err(|e| bad(e.to_string()))?;
    if v["format"] != LEARNED_FORMAT {
        return Err(bad(format!(
            "format {} is not {LEARNED_FORMAT} (written by `hydrowave diagnose`)",
            v["format"]
        )));
    }
    let values = v["parameters"]
        .as_object()
        .ok_or_else(|| bad("no \"parameters\" object".into()))?;
    values
        .iter()
        .map(|(name, x)| match (variable_by_name(name), x.as_f64()) {
            (Some(_), Some(x)) => Ok((name.clone(), x)),
            (None, _) => Err(bad(format!("{name} is no parameter of the model"))),
            (_, None) => Err(bad(format!("{name} = {x} is not a number"))),
        })
        .collect()
}

/// One measured channel of the unseen recording: RMS of measured minus modelled, before and
/// after, in the channel's unit, and its noise.
#[derive(Clone, Debug)]
pub struct ChannelCheck {
    pub channel: &'static str,
    pub noise: f64,
    pub before_rms: f64,
    pub after_rms: f64,
}

#[derive(Clone, Debug)]
pub struct Validation {
    pub recording: String,
    pub rows: usize,
    pub channels: Vec<ChannelCheck>,
}

impl ChannelCheck {
    /// What a residual RMS holds beyond the channel's noise: the model's own error.
    fn beyond_noise(&self, rms: f64) -> f64 {
        (rms * rms - self.noise * self.noise).max(0.0).sqrt()
    }

    pub fn before_beyond_noise(&self) -> f64 {
        self.beyond_noise(self.before_rms)
    }

    pub fn after_beyond_noise(&self) -> f64 {
        self.beyond_noise(self.after_rms)
    }
}

impl Validation {
    pub fn channel(&self, name: &str) -> Option<&ChannelCheck> {
        self.channels.iter().find(|c| c.channel == name)
    }
}

/// The recording's stated parameters with the learned values on top, checked as a whole.
fn with_learned(rec: &Recording, learned: &[(String, f64)]) -> Result<Parameters, FileError> {
    let mut p = rec.params.clone();
    for (name, v) in learned {
        let i = variable_by_name(name)
            .ok_or_else(|| FileError::Content(format!("{name} is no parameter of the model")))?
            .index;
        p.set(i, *v)
            .map_err(|e| FileError::Content(e.to_string()))?;
    }
    p.check_consistency().map_err(|e| {
        FileError::Content(format!(
            "the learned values do not fit {}'s rig: {e}",
            rec.csv.display()
        ))
    })?;
    Ok(p)
}

/// The replay of `rec` under `params`, as the diagnosis replays it: a closed-loop log that starts
/// with the rod moving gets its controller integral fitted and its settling time left out.
fn replayed(rec: &Recording, params: &Parameters) -> Result<(Trace, Recording), FileError> {
    let mut rec = rec.clone();
    settle_moving_start(&mut rec, params);
    let trace = replay(&rec, params, rec.len()).map_err(|e| {
        FileError::Content(format!(
            "the model cannot replay {}: {e}",
            rec.csv.display()
        ))
    })?;
    Ok((trace, rec))
}

fn rms(measured: &[f64], model: &[f64]) -> f64 {
    let d: Vec<f64> = measured
        .iter()
        .zip(model)
        .map(|(a, b)| a - b)
        .filter(|x| x.is_finite())
        .collect();
    (d.iter().map(|x| x * x).sum::<f64>() / d.len().max(1) as f64).sqrt()
}

/// Replays `rec` with its stated values and with `learned` on top, every measured channel.
pub fn validate(rec: &Recording, learned: &[(String, f64)]) -> Result<Validation, FileError> {
    let after_params = with_learned(rec, learned)?;
    let (before, kept) = replayed(rec, &rec.params)?;
    let (after, _) = replayed(rec, &after_params)?;
    let channels = MEASURED
        .iter()
        .filter_map(|&c| {
            let measured = kept.channel(c)?;
            Some(ChannelCheck {
                channel: c,
                noise: rec.noise(c),
                before_rms: rms(measured, before.channel(c)?),
                after_rms: rms(measured, after.channel(c)?),
            })
        })
        .collect();
    Ok(Validation {
        recording: rec.file_name(),
        rows: rec.len(),
        channels,
    })
}
