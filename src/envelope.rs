//! Campaigns (`hydrowave envelope CAMPAIGN.toml --out DIR`): many sea states, scales and rig
//! settings, each run natively, one row of figures per run in `DIR/results.csv`, appended as each
//! run finishes. A campaign started again with the same file runs only what is missing (a row
//! torn by a kill is run again) and ends with the same table, byte for byte, as an uninterrupted
//! one: rows are sorted by run at the end and wall times kept apart, in `DIR/timing.csv`.

use crate::files::FileError;
use crate::model::params::{param, variable_by_name, Causality};
use crate::model::Parameters;
use crate::simulator::{Simulator, DEFAULT_TOLERANCE};
use rayon::prelude::*;
use serde::Deserialize;
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
use std::sync::Mutex;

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
        let c: Campaign = toml::from_str(&text)
            .map_err(|e| FileError::Content(format!("{}: {e}", path.display())))?;
        for name in c.settings.keys() {
            match variable_by_name(name) {
                Some(v) if v.causality == Causality::Parameter => {}
                _ => {
                    return Err(FileError::Content(format!(
                        "{}: [settings]: {}",
                        path.display(),
                        crate::model::ModelError::UnknownParameter(name.clone())
                    )))
                }
            }
        }
        if !(c.duration > 0.0 && c.duration <= crate::scenario::MAX_STOP_TIME_S) {
            return Err(FileError::Content(format!(
                "{}: duration = {} s must be positive and at most a day",
                path.display(),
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

    fn header(&self) -> Vec<String> {
        let mut h: Vec<String> = [
            "run", "status", "sea", "hs_m", "tp_s", "gamma", "seed", "scale",
        ]
        .map(String::from)
        .to_vec();
        h.extend(self.settings.keys().cloned());
        h.extend(
            [
                "tracking_rms_m",
                "tracking_max_m",
                "tracking_rms_percent",
                "tracking_max_percent",
                "too_fast_share",
                "beyond_stroke_share",
                "end_stop_contacts",
                "saturated_s",
                "pto_mean_power_w",
                "hydraulic_mean_power_w",
                "error",
            ]
            .map(String::from),
        );
        h
    }

    /// The row of one run (numbers in the shortest form that reads back exactly).
    fn row(&self, r: &RunSpec, result: &Result<Figures, String>) -> Vec<String> {
        let sea = match self.sea.kind {
            SeaKind::Regular => "regular",
            SeaKind::Jonswap => "jonswap",
        };
        let mut row = vec![
            r.index.to_string(),
            if result.is_ok() { "ok" } else { "failed" }.to_string(),
            sea.to_string(),
            format!("{:?}", r.hs),
            format!("{:?}", r.tp),
            format!("{:?}", r.gamma),
            r.seed.to_string(),
            format!("{:?}", r.scale),
        ];
        row.extend(r.settings.iter().map(|(_, v)| format!("{v:?}")));
        // Percent of the model-scale wave height (H regular, Hs irregular).
        let height = r.hs / r.scale;
        match result {
            Ok(f) => {
                row.extend([
                    format!("{:?}", f.tracking_rms_m),
                    format!("{:?}", f.tracking_max_m),
                    format!("{:?}", 100.0 * f.tracking_rms_m / height),
                    format!("{:?}", 100.0 * f.tracking_max_m / height),
                    format!("{:?}", f.too_fast_share),
                    format!("{:?}", f.beyond_stroke_share),
                    f.end_stop_contacts.to_string(),
                    format!("{:?}", f.saturated_s),
                    format!("{:?}", f.pto_mean_power_w),
                    format!("{:?}", f.hydraulic_mean_power_w),
                    String::new(),
                ]);
            }
            Err(e) => {
                row.extend(std::iter::repeat_n(String::new(), 10));
                row.push(e.clone());
            }
        }
        row
    }
}

/// Rows already in `results.csv` (whole ones only: a row torn by a kill is dropped).
fn done_rows(path: &Path, width: usize) -> BTreeMap<usize, Vec<String>> {
    let mut done = BTreeMap::new();
    let Ok(mut rdr) = csv::ReaderBuilder::new().flexible(true).from_path(path) else {
        return done;
    };
    for rec in rdr.records().flatten() {
        if rec.len() != width {
            continue;
        }
        if let Ok(i) = rec[0].parse::<usize>() {
            done.insert(i, rec.iter().map(String::from).collect());
        }
    }
    done
}

/// What a campaign run did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Outcome {
    pub total: usize,
    pub already_done: usize,
    pub ran: usize,
    pub failed: usize,
}

/// Runs the campaign into `dir`, at most `max_runs` new runs (all if None); `progress` hears of
/// each finished run.
pub fn run_campaign(
    c: &Campaign,
    dir: &Path,
    max_runs: Option<usize>,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Outcome, FileError> {
    crate::files::create_dir(dir)?;
    let results = dir.join("results.csv");
    let header = c.header();
    let mut done = done_rows(&results, header.len());
    let todo: Vec<RunSpec> = c
        .runs()
        .into_iter()
        .filter(|r| !done.contains_key(&r.index))
        .take(max_runs.unwrap_or(usize::MAX))
        .collect();
    let outcome = Outcome {
        total: c.runs().len(),
        already_done: done.len(),
        ran: todo.len(),
        failed: 0,
    };
    // Rewrite the whole rows first (a torn last row is gone), then append as runs finish.
    write_rows(&results, &header, done.values())?;
    let file = std::fs::OpenOptions::new()
        .append(true)
        .open(&results)
        .map_err(FileError::io(&results))?;
    let out = Mutex::new(csv::Writer::from_writer(file));
    let timing = Mutex::new(Vec::new());
    let finished = std::sync::atomic::AtomicUsize::new(0);
    let rows: Vec<(usize, Vec<String>)> = todo
        .par_iter()
        .map(|r| {
            let wall = std::time::Instant::now();
            let result = c.run(r);
            let row = c.row(r, &result);
            if let Ok(mut w) = out.lock() {
                // A failed append is only a lost row, run again on the next start.
                if w.write_record(&row)
                    .and_then(|_| w.flush().map_err(csv::Error::from))
                    .is_err()
                {
                    eprintln!(
                        "envelope: could not append run {} to {}",
                        r.index,
                        results.display()
                    );
                }
            }
            if let Ok(mut t) = timing.lock() {
                t.push((r.index, wall.elapsed().as_secs_f64()));
            }
            progress(
                finished.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1,
                todo.len(),
            );
            (r.index, row)
        })
        .collect();
    drop(out);
    let failed = rows.iter().filter(|(_, r)| r[1] == "failed").count();
    done.extend(rows);
    write_rows(&results, &header, done.values())?;
    write_timing(
        &dir.join("timing.csv"),
        timing.into_inner().unwrap_or_default(),
    )?;
    Ok(Outcome { failed, ..outcome })
}

fn write_rows<'a>(
    path: &Path,
    header: &[String],
    rows: impl Iterator<Item = &'a Vec<String>>,
) -> Result<(), FileError> {
    let tmp = path.with_extension("csv.partial");
    let mut w = csv::Writer::from_path(&tmp).map_err(FileError::csv(&tmp))?;
    w.write_record(header).map_err(FileError::csv(&tmp))?;
    for r in rows {
        w.write_record(r).map_err(FileError::csv(&tmp))?;
    }
    w.flush().map_err(FileError::io(&tmp))?;
    std::fs::rename(&tmp, path).map_err(FileError::io(path))
}

/// Wall times, appended to those of earlier starts (a run is timed once).
fn write_timing(path: &Path, new: Vec<(usize, f64)>) -> Result<(), FileError> {
    let mut all: BTreeMap<usize, f64> = BTreeMap::new();
    if let Ok(mut rdr) = csv::Reader::from_path(path) {
        for rec in rdr.records().flatten() {
            if let (Some(i), Some(s)) = (
                rec.get(0).and_then(|v| v.parse().ok()),
                rec.get(1).and_then(|v| v.parse().ok()),
            ) {
                all.insert(i, s);
            }
        }
    }
    let seen: BTreeSet<usize> = all.keys().copied().collect();
    all.extend(new.into_iter().filter(|(i, _)| !seen.contains(i)));
    let mut w = csv::Writer::from_path(path).map_err(FileError::csv(path))?;
    w.write_record(["run", "wall_s"])
        .map_err(FileError::csv(path))?;
    for (i, s) in all {
        w.write_record([i.to_string(), format!("{s:.4}")])
            .map_err(FileError::csv(path))?;
    }
    w.flush().map_err(FileError::io(path))
}

/// The largest wave in a record of about a thousand waves is about this many times Hs
/// (Rayleigh-distributed heights: sqrt(ln(1000) / 2) = 1.86).
pub const MAX_WAVE_OVER_HS: f64 = 1.86;

/// The analytic limit: the largest full-scale Hs (at peak period `tp`, scale 1:`scale`) whose
/// largest wave the rig can deliver: its peak velocity pi H / T (model scale) within the valve and
/// pump capacity `v_cap`, its half height within the half stroke.
pub fn analytic_limit_hs(tp: f64, scale: f64, v_cap: f64, half_stroke: f64) -> f64 {
    let by_velocity = v_cap * tp * scale.sqrt() / std::f64::consts::PI;
    let by_stroke = 2.0 * half_stroke * scale;
    by_velocity.min(by_stroke) / MAX_WAVE_OVER_HS
}

/// One group of the table (a scale and a setting) as grids over (Tp, Hs).
#[derive(Clone, Debug, Default)]
pub struct Map {
    pub title: String,
    pub scale: f64,
    /// A run of the group (its parameters give the rig's capacities for the analytic limit).
    pub run: usize,
    pub tp: Vec<f64>,
    pub hs: Vec<f64>,
    /// (tp, hs, tracking RMS % of Hs, not-followable share, PTO mean power W) of each ok run.
    pub cells: Vec<(f64, f64, f64, f64, f64)>,
}

/// The results table grouped by scale and setting, for the envelope plots.
pub fn maps(c: &Campaign, dir: &Path) -> Result<Vec<Map>, FileError> {
    let path = dir.join("results.csv");
    let mut rdr = csv::Reader::from_path(&path).map_err(FileError::csv(&path))?;
    let header: Vec<String> = rdr
        .headers()
        .map_err(FileError::csv(&path))?
        .iter()
        .map(String::from)
        .collect();
    let col = |n: &str| header.iter().position(|h| h == n);
    let num = |rec: &csv::StringRecord, n: &str| -> f64 {
        col(n)
            .and_then(|i| rec.get(i))
            .and_then(|v| v.parse().ok())
            .unwrap_or(f64::NAN)
    };
    let mut groups: BTreeMap<String, Map> = BTreeMap::new();
    for rec in rdr.records().flatten() {
        if rec.get(1) != Some("ok") {
            continue;
        }
        let scale = num(&rec, "scale");
        let setting: Vec<String> = c
            .settings
            .keys()
            .map(|k| format!("{k} = {}", num(&rec, k)))
            .collect();
        let key = format!(
            "1:{scale}{}{}",
            if setting.is_empty() { "" } else { ", " },
            setting.join(", ")
        );
        let run = rec.get(0).and_then(|v| v.parse().ok()).unwrap_or(0);
        let m = groups.entry(key.clone()).or_insert_with(|| Map {
            title: key,
            scale,
            run,
            ..Map::default()
        });
        let (tp, hs) = (num(&rec, "tp_s"), num(&rec, "hs_m"));
        let unfollowable = num(&rec, "too_fast_share") + num(&rec, "beyond_stroke_share");
        m.cells.push((
            tp,
            hs,
            num(&rec, "tracking_rms_percent"),
            unfollowable,
            num(&rec, "pto_mean_power_w"),
        ));
    }
    let mut out: Vec<Map> = groups.into_values().collect();
    for m in out.iter_mut() {
        let mut tp: Vec<f64> = m.cells.iter().map(|c| c.0).collect();
        let mut hs: Vec<f64> = m.cells.iter().map(|c| c.1).collect();
        for v in [&mut tp, &mut hs] {
            v.sort_by(f64::total_cmp);
            v.dedup();
        }
        (m.tp, m.hs) = (tp, hs);
    }
    Ok(out)
}

/// Draws `DIR/envelope_<k>.png` for every group of the table; returns the files.
pub fn plot(c: &Campaign, dir: &Path) -> Result<Vec<std::path::PathBuf>, FileError> {
    let runs = c.runs();
    let mut files = vec![];
    for (k, m) in maps(c, dir)?.iter().enumerate() {
        let Some(spec) = runs.get(m.run) else {
            continue;
        };
        let rig = c
            .parameters(spec)
            .and_then(crate::model::Rig::new)
            .map_err(|e| FileError::Content(e.to_string()))?;
        let (v_cap, half) = (rig.velocity_capacity_m_s(), rig.chambers.half_stroke_m);
        let path = dir.join(format!("envelope_{k}.png"));
        crate::plot::plot_envelope(&path, m, &|tp| analytic_limit_hs(tp, m.scale, v_cap, half))?;
        files.push(path);
    }
    Ok(files)
}
