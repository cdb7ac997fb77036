//! Campaigns (`hydrowave envelope CAMPAIGN.toml --out DIR`): many sea states, scales and rig
//! settings, each run natively, one row of figures per run in `DIR/results.csv`, appended as each
//! run finishes. A campaign started again with the same file runs only what is missing (a row
//! torn by a kill is run again) and ends with the same table, byte for byte, as an uninterrupted
//! one: rows are sorted by run at the end and wall times kept apart, in `DIR/timing.csv`.

use crate::files::FileError;
use crate::model::params::{param, variable_by_name, Causality};
use crate::model::Parameters;
use crate::simulator::{Simulator, DEFAULT_TOLERANCE};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

mod maps;
mod runner;
mod table;
pub use maps::{analytic_limit_hs, maps, plot, Map, Overlay, MAX_WAVE_OVER_HS, REPRODUCED_SHARE};
pub use runner::{finish, plan, run_campaign, run_in_memory, run_one, Outcome, Plan};

/// A list of values, or an even grid `{ from, to, n }`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum Values {
    List(Vec<f64>),
    Grid { from: f64, to: f64, n: usize },
}

impl Values {
    pub fn values(&self) -> Vec<f64> {
        match self {
            Values::List(v) => v.clone(),
            Values::Grid { from, to, n } if *n > 1 => (0..*n)
                .map(|k| from + (to - from) * k as f64 / (*n - 1) as f64)
                .collect(),
            Values::Grid { from, .. } => vec![*from],
        }
    }
}

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum SeaKind {
    Regular,
    Jonswap,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SeaGrid {
    pub kind: SeaKind,
    /// Wave height H (regular) or significant height Hs (JONSWAP), m, full scale.
    pub hs: Values,
    /// Period T or peak period Tp, s, full scale.
    pub tp: Values,
    #[serde(default = "default_gamma")]
    pub gamma: Values,
    #[serde(default = "default_seeds")]
    pub seeds: Vec<u64>,
    pub scale: Values,
}

fn default_gamma() -> Values {
    Values::List(vec![3.3])
}

fn default_seeds() -> Vec<u64> {
    vec![1]
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Campaign {
    #[serde(default)]
    pub description: String,
    /// Model-scale length of every run, s (the wave ramp included).
    pub duration: f64,
    pub sea: SeaGrid,
    /// Any parameter by its canonical name, with the values to try.
    #[serde(default)]
    pub settings: BTreeMap<String, Values>,
}

/// One run of the campaign: its place in the grid and every value that defines it.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSpec {
    pub index: usize,
    pub hs: f64,
    pub tp: f64,
    pub gamma: f64,
    pub seed: u64,
    pub scale: f64,
    pub settings: Vec<(String, f64)>,
}

/// What a run gives (numbers deterministic for a spec; no wall time here).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Figures {
    pub tracking_rms_m: f64,
    pub tracking_max_m: f64,
    pub too_fast_share: f64,
    pub beyond_stroke_share: f64,
    pub end_stop_contacts: u64,
    pub saturated_s: f64,
    pub pto_mean_power_w: f64,
    pub hydraulic_mean_power_w: f64,
}

impl Campaign {
    pub fn from_file(path: &Path) -> Result<Campaign, FileError> {
        let text = std::fs::read_to_string(path).map_err(FileError::io(path))?;
        Campaign::from_text(&text, &path.display().to_string(), false)
    }

    /// A campaign from TOML text (or JSON when `json`, as a notebook's dict arrives), checked as
    /// a file is; `origin` stands for the file in messages.
    pub fn from_text(text: &str, origin: &str, json: bool) -> Result<Campaign, FileError> {
        let parsed = if json {
            serde_json::from_str(text).map_err(|e| e.to_string())
        } else {
            toml::from_str(text).map_err(|e| e.to_string())
        };
        let c: Campaign = parsed.map_err(|e| FileError::Content(format!("{origin}: {e}")))?;
        for name in c.settings.keys() {
            match variable_by_name(name) {
                Some(v) if v.causality == Causality::Parameter => {}
                _ => {
                    return Err(FileError::Content(format!(
                        "{origin}: [settings]: {}",
                        crate::model::ModelError::UnknownParameter(name.clone())
                    )))
                }
            }
        }
        if !(c.duration > 0.0 && c.duration <= crate::scenario::MAX_STOP_TIME_S) {
            return Err(FileError::Content(format!(
                "{origin}: duration = {} s must be positive and at most a day",
                c.duration
            )));
        }
        Ok(c)
    }

    /// Every run, in a fixed order (sea, then scale, then settings, each in the file's order).
    pub fn runs(&self) -> Vec<RunSpec> {
        let mut settings: Vec<Vec<(String, f64)>> = vec![vec![]];
        for (name, values) in &self.settings {
            settings = settings
                .into_iter()
                .flat_map(|s| {
                    values.values().into_iter().map(move |v| {
                        let mut s = s.clone();
                        s.push((name.clone(), v));
                        s
                    })
                })
                .collect();
        }
        let mut runs = vec![];
        let sea = &self.sea;
        for hs in sea.hs.values() {
            for tp in sea.tp.values() {
                for gamma in sea.gamma.values() {
                    for &seed in &sea.seeds {
                        for scale in sea.scale.values() {
                            for s in &settings {
                                runs.push(RunSpec {
                                    index: runs.len(),
                                    hs,
                                    tp,
                                    gamma,
                                    seed,
                                    scale,
                                    settings: s.clone(),
                                });
                            }
                        }
                    }
                }
            }
        }
        runs
    }

    /// The rig's parameters for one run.
    pub fn parameters(&self, r: &RunSpec) -> Result<Parameters, crate::model::ModelError> {
        let mut p = Parameters::default();
        p.set(param::CONTROLLER_MODE, 1.0)?;
        let kind = match self.sea.kind {
            SeaKind::Regular => 2.0,
            SeaKind::Jonswap => 3.0,
        };
        p.set(param::REFERENCE_KIND, kind)?;
        p.set(param::WAVE_HEIGHT, r.hs)?;
        p.set(param::WAVE_PERIOD, r.tp)?;
        p.set(param::WAVE_GAMMA, r.gamma)?;
        p.set(param::WAVE_SEED, r.seed as f64)?;
        p.set(param::WAVE_SCALE, r.scale)?;
        for (k, v) in &r.settings {
            p.set_by_name(k, *v)?;
        }
        p.check_consistency()?;
        Ok(p)
    }

    /// Runs one spec at the controller's 1 ms grid and reduces it to its figures.
    pub fn run(&self, r: &RunSpec) -> Result<Figures, String> {
        let p = self.parameters(r).map_err(|e| e.to_string())?;
        let ramp = p.get(param::WAVE_RAMP_TIME);
        let limit = p.get(param::VALVE_COMMAND_LIMIT);
        let mut sim = Simulator::new(
            p,
            [0.0; crate::model::params::N_INPUTS],
            0.0,
            DEFAULT_TOLERANCE,
        )
        .map_err(|e| e.to_string())?;
        let ts = sim.sample_time();
        let n = (self.duration / ts).round() as u64;
        let (mut sq, mut max, mut pto, mut hyd, mut count, mut sat) =
            (0.0, 0.0f64, 0.0, 0.0, 0u64, 0u64);
        use crate::model::params::output;
        for k in 1..=n {
            sim.step_to(k as f64 * ts).map_err(|e| e.to_string())?;
            let o = sim.outputs();
            if o[output::COMMAND].abs() >= 0.999 * limit {
                sat += 1;
            }
            if k as f64 * ts >= ramp {
                let e = o[output::TRACKING_ERROR];
                sq += e * e;
                max = max.max(e.abs());
                pto += o[output::PTO_POWER];
                hyd += o[output::HYDRAULIC_POWER];
                count += 1;
            }
        }
        let c = count.max(1) as f64;
        let ev = sim.s.events;
        Ok(Figures {
            tracking_rms_m: (sq / c).sqrt(),
            tracking_max_m: max,
            too_fast_share: ev.too_fast as f64 / n.max(1) as f64,
            beyond_stroke_share: ev.beyond_stroke as f64 / n.max(1) as f64,
            end_stop_contacts: ev.end_stop,
            saturated_s: sat as f64 * ts,
            pto_mean_power_w: pto / c,
            hydraulic_mean_power_w: hyd / c,
        })
    }
}
