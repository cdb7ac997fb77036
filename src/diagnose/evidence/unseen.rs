//! A recording the fits did not see, replayed from its own inputs and sidecar with values
//! learned elsewhere on top, and compared channel by channel with its stated values: the test
//! of `hydrowave validate` and of the diagnosis's leave-one-recording-out.

use crate::diagnose::evidence::replay::{replay, settle_moving_start, Trace};
use crate::files::FileError;
use crate::model::params::{variable_by_name, Causality, VARIABLES};
use crate::model::Parameters;
use crate::recording::quality::MEASURED;
use crate::recording::Recording;

/// The parameters whose value in `fitted` differs from `stated`, by name, but for those `skip`
/// names (a declared value the data left undetermined is no calibration to carry).
pub fn changed(
    fitted: &Parameters,
    stated: &Parameters,
    skip: impl Fn(usize) -> bool,
) -> Vec<(String, f64)> {
    VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
        .filter(|v| fitted.get(v.index) != stated.get(v.index))
        .filter(|v| !skip(v.index))
        .map(|v| (v.name.to_string(), fitted.get(v.index)))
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
