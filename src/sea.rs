//! `hydrowave sea`: a synthesised JONSWAP sea as a CSV. By default at model scale as a
//! `position_reference` column, which a closed-loop scenario's `input_csv` reads as it is
//! (Froude scaling: time / sqrt(scale), elevation / scale); `full_scale` writes the elevation.

use crate::files::FileError;
use crate::model::waves::{elevation, jonswap_components, jonswap_density};
use std::path::Path;

/// What to synthesise (full-scale Hs, Tp, record length and sample interval).
#[derive(Clone, Debug, PartialEq)]
pub struct Sea {
    pub hs: f64,
    pub tp: f64,
    pub gamma: f64,
    pub components: usize,
    pub seed: u64,
    pub duration_s: f64,
    pub dt_s: f64,
    /// Model scale 1:scale; None writes the full-scale elevation.
    pub scale: Option<f64>,
}

fn writer(path: &Path) -> Result<csv::Writer<std::fs::File>, FileError> {
    if let Some(d) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        crate::files::create_dir(d)?;
    }
    csv::Writer::from_path(path).map_err(FileError::csv(path))
}

impl Sea {
    /// Writes the record; returns the number of rows.
    pub fn write(&self, path: &Path) -> Result<usize, FileError> {
        if !(self.dt_s > 0.0 && self.duration_s > self.dt_s) {
            return Err(FileError::Content(format!(
                "--dt {} and --duration {} must be positive, duration > dt",
                self.dt_s, self.duration_s
            )));
        }
        if let Some(s) = self.scale.filter(|s| s.is_nan() || *s < 1.0) {
            return Err(FileError::Content(format!(
                "--scale {s} must be at least 1 (1:scale model)"
            )));
        }
        let comps = jonswap_components(self.hs, self.tp, self.gamma, self.components, self.seed);
        let mut w = writer(path)?;
        let header = match self.scale {
            Some(_) => ["time", "position_reference"],
            None => ["time", "elevation"],
        };
        w.write_record(header).map_err(FileError::csv(path))?;
        let n = (self.duration_s / self.dt_s).round() as usize;
        for k in 0..n {
            let t = k as f64 * self.dt_s;
            let e = elevation(&comps, t).0;
            let (t, e) = match self.scale {
                Some(s) => (t / s.sqrt(), e / s),
                None => (t, e),
            };
            w.write_record([format!("{t}"), format!("{e:.9e}")])
                .map_err(FileError::csv(path))?;
        }
        w.flush().map_err(FileError::io(path))?;
        Ok(n)
    }

    /// Writes the JONSWAP formula S(f) (full scale) on 0.2-5 fp: frequency, density.
    pub fn write_spectrum(&self, path: &Path) -> Result<(), FileError> {
        let mut w = writer(path)?;
        w.write_record(["frequency", "density"])
            .map_err(FileError::csv(path))?;
        let (lo, hi) = (0.2 / self.tp, 5.0 / self.tp);
        for k in 0..=2000 {
            let f = lo + (hi - lo) * k as f64 / 2000.0;
            let s = jonswap_density(f, self.hs, self.tp, self.gamma);
            w.write_record([format!("{f:.17e}"), format!("{s:.17e}")])
                .map_err(FileError::csv(path))?;
        }
        w.flush().map_err(FileError::io(path))
    }
}
