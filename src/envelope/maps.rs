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

/// A run counts as reproduced when fewer than this share of its samples cannot be followed.
pub const REPRODUCED_SHARE: f64 = 0.01;

/// What is drawn over the heat maps of one group: both limits and the PTO power contours.
#[derive(Clone, Debug, Default)]
pub struct Overlay {
    /// (Tp, Hs) of the analytic limit, finely sampled.
    pub analytic: Vec<(f64, f64)>,
    /// (Tp, largest Hs reproduced) per Tp of the grid; None where not even the smallest is.
    pub simulated: Vec<(f64, Option<f64>)>,
    /// (power W, its contour as (Tp, Hs)).
    pub contours: Vec<(f64, Vec<(f64, f64)>)>,
}

impl Map {
    fn at(&self, tp: f64, hs: f64) -> Option<&(f64, f64, f64, f64, f64)> {
        self.cells.iter().find(|c| c.0 == tp && c.1 == hs)
    }

    /// Per Tp, the largest Hs below which every run of the column was reproduced.
    pub fn simulated_limit(&self) -> Vec<(f64, Option<f64>)> {
        self.tp
            .iter()
            .map(|&tp| {
                let mut last = None;
                for &hs in &self.hs {
                    match self.at(tp, hs) {
                        Some(c) if c.3 < REPRODUCED_SHARE => last = Some(hs),
                        _ => break,
                    }
                }
                (tp, last)
            })
            .collect()
    }

    /// Contours of the PTO mean power at 1-2-5 levels within its range: per Tp, the Hs where
    /// the power (rising with Hs) first reaches the level, linearly interpolated.
    pub fn power_contours(&self) -> Vec<(f64, Vec<(f64, f64)>)> {
        let powers = self.cells.iter().map(|c| c.4).filter(|p| *p > 0.0);
        let (lo, hi) = powers.fold((f64::INFINITY, 0.0f64), |(a, b), p| (a.min(p), b.max(p)));
        let mut levels = vec![];
        let mut decade = 10f64.powf(lo.max(1e-6).log10().floor());
        while decade <= hi {
            levels.extend(
                [1.0, 2.0, 5.0]
                    .map(|m| m * decade)
                    .into_iter()
                    .filter(|l| *l > lo && *l < hi),
            );
            decade *= 10.0;
        }
        // At most five contours keep the maps readable.
        let keep = levels.len().div_ceil(5).max(1);
        let levels: Vec<f64> = levels.into_iter().rev().step_by(keep).collect();
        levels
            .into_iter()
            .map(|level| (level, self.crossings(level)))
            .filter(|(_, line)| line.len() > 1)
            .collect()
    }

    fn crossings(&self, level: f64) -> Vec<(f64, f64)> {
        let mut line = vec![];
        for &tp in &self.tp {
            let column: Vec<(f64, f64)> = self
                .hs
                .iter()
                .filter_map(|&hs| self.at(tp, hs).map(|c| (hs, c.4)))
                .collect();
            if let Some(w) = column
                .windows(2)
                .find(|w| w[0].1 < level && w[1].1 >= level)
            {
                let f = (level - w[0].1) / (w[1].1 - w[0].1);
                line.push((tp, w[0].0 + f * (w[1].0 - w[0].0)));
            }
        }
        line
    }
}

/// Draws `DIR/envelope_<k>.png` for every group of the table and writes the two limits side by
/// side in `DIR/envelope_<k>_limits.csv`; returns the plots.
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
        let limit = |tp: f64| analytic_limit_hs(tp, m.scale, v_cap, half);
        let (t0, t1) = (m.tp[0], m.tp[m.tp.len() - 1]);
        let overlay = Overlay {
            analytic: (0..=200)
                .map(|i| t0 + (t1 - t0) * i as f64 / 200.0)
                .map(|tp| (tp, limit(tp)))
                .collect(),
            simulated: m.simulated_limit(),
            contours: m.power_contours(),
        };
        write_limits(
            &dir.join(format!("envelope_{k}_limits.csv")),
            &overlay,
            &limit,
        )?;
        let path = dir.join(format!("envelope_{k}.png"));
        crate::plot::plot_envelope(&path, m, &overlay)?;
        files.push(path);
    }
    Ok(files)
}

fn write_limits(path: &Path, o: &Overlay, limit: &dyn Fn(f64) -> f64) -> Result<(), FileError> {
    let mut w = csv::Writer::from_path(path).map_err(FileError::csv(path))?;
    w.write_record(["tp_s", "analytic_hs_m", "simulated_hs_m"])
        .map_err(FileError::csv(path))?;
    for (tp, hs) in &o.simulated {
        let sim = hs.map(|h| format!("{h:?}")).unwrap_or_default();
        w.write_record([format!("{tp:?}"), format!("{:?}", limit(*tp)), sim])
            .map_err(FileError::csv(path))?;
    }
    w.flush().map_err(FileError::io(path))
}

#[cfg(test)]
mod tests {
    use super::Map;

    /// A 3 x 4 grid whose share not followable leaves zero above Hs = 1 at Tp 4 and above 2 at
    /// Tp 8 and 12, and whose power is 10 Hs^2 W.
    fn grid() -> Map {
        let (tp, hs) = (vec![4.0, 8.0, 12.0], vec![0.5, 1.0, 2.0, 3.0]);
        let mut cells = vec![];
        for &t in &tp {
            for &h in &hs {
                let limit = if t < 5.0 { 1.0 } else { 2.0 };
                let share = if h > limit { 0.3 } else { 0.0 };
                cells.push((t, h, 1.0, share, 10.0 * h * h));
            }
        }
        Map {
            tp,
            hs,
            cells,
            ..Map::default()
        }
    }

    #[test]
    fn the_simulated_limit_is_the_last_reproduced_height_of_each_period() {
        assert_eq!(
            grid().simulated_limit(),
            vec![(4.0, Some(1.0)), (8.0, Some(2.0)), (12.0, Some(2.0))]
        );
    }

    #[test]
    fn power_contours_cross_each_column_where_the_power_reaches_the_level() {
        let contours = grid().power_contours();
        let levels: Vec<f64> = contours.iter().map(|c| c.0).collect();
        assert_eq!(levels, vec![50.0, 20.0, 10.0, 5.0]);
        // 20 W lies between Hs 1 (10 W) and 2 (40 W): a third of the way.
        let (_, line) = &contours[1];
        assert_eq!(line.len(), 3);
        assert!((line[0].1 - (1.0 + 1.0 / 3.0)).abs() < 1e-12);
    }
}
