//! The envelope: the table grouped by scale and setting over (Tp, Hs), and the analytic limit.

use super::Campaign;
use crate::files::FileError;
use std::collections::BTreeMap;
use std::path::Path;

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
