//! Judged on a run it did not see: what a diagnosis learned (the values its final model changed
//! from the stated ones: calibrated values, effects, discovered terms) applied to another
//! recording of the same rig, replayed from that recording's own inputs and sidecar, and
//! compared channel by channel with the model before calibration.

use crate::diagnose::evidence::unseen::changed;
use crate::diagnose::Diagnosis;
use crate::files::FileError;
use crate::model::params::variable_by_name;
use crate::recording::Recording;
use serde_json::{json, Map, Value};
use std::path::Path;

pub use crate::diagnose::evidence::unseen::{validate, ChannelCheck, Validation};

/// The file a diagnosis writes beside its report: what it learned, by parameter name.
pub const LEARNED_FILE: &str = "calibrated.json";
const LEARNED_FORMAT: &str = "hydrowave-calibrated/1";

/// The values the final model changed from the diagnosed recording's stated ones, but for
/// declared values the data left undetermined (no calibration to carry).
pub fn learned(d: &Diagnosis, diagnosed: &Recording) -> Vec<(String, f64)> {
    let undetermined = |i: usize| d.uncertain_indices().contains(&i) && d.final_fit.undetermined(i);
    changed(&d.final_fit.params, &diagnosed.params, undetermined)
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
