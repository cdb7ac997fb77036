//! A test's inputs read from a CSV (a diagnosis's next_test.csv), to be played on the emulated rig.

use crate::files::FileError;
use std::path::Path;

/// Inputs read from a CSV (time, valve_command or position_reference, optional pto_force), held
/// between rows.
#[derive(Clone, Debug, PartialEq)]
pub struct InputSignal {
    pub closed_loop: bool,
    pub time: Vec<f64>,
    pub drive: Vec<f64>,
    pub pto_force: Vec<f64>,
}

impl InputSignal {
    pub fn read(path: &Path) -> Result<InputSignal, FileError> {
        let mut rdr = csv::Reader::from_path(path).map_err(FileError::csv(path))?;
        let headers: Vec<String> = rdr
            .headers()
            .map_err(FileError::csv(path))?
            .iter()
            .map(|h| h.trim().to_string())
            .collect();
        let col = |n: &str| headers.iter().position(|h| h == n);
        let (closed_loop, drive_col) = match (col("valve_command"), col("position_reference")) {
            (Some(c), _) => (false, c),
            (None, Some(c)) => (true, c),
            _ => {
                return Err(FileError::Content(format!(
                    "{}: line 1: needs a valve_command or position_reference column",
                    path.display()
                )))
            }
        };
        let (t_col, f_col) = (
            col("time").ok_or_else(|| {
                FileError::Content(format!("{}: line 1: no time column", path.display()))
            })?,
            col("pto_force"),
        );
        let mut sig = InputSignal {
            closed_loop,
            time: vec![],
            drive: vec![],
            pto_force: vec![],
        };
        for (line, r) in rdr.records().enumerate() {
            let r = r.map_err(FileError::csv(path))?;
            let num = |c: usize| -> Result<f64, FileError> {
                r.get(c).unwrap_or("").trim().parse::<f64>().map_err(|_| {
                    FileError::Content(format!(
                        "{}: line {}, column {}: not a number",
                        path.display(),
                        line + 2,
                        c + 1
                    ))
                })
            };
            sig.time.push(num(t_col)?);
            sig.drive.push(num(drive_col)?);
            sig.pto_force
                .push(f_col.map(num).transpose()?.unwrap_or(0.0));
        }
        if sig.time.len() < 2 {
            return Err(FileError::Content(format!(
                "{}: fewer than two rows",
                path.display()
            )));
        }
        Ok(sig)
    }

    /// (drive, pto_force) held from the last row at or before t.
    pub(super) fn at(&self, t: f64) -> (f64, f64) {
        let k = self
            .time
            .partition_point(|&x| x <= t + 1e-9)
            .saturating_sub(1);
        (self.drive[k], self.pto_force[k])
    }

    pub(super) fn duration(&self) -> f64 {
        self.time[self.time.len() - 1] - self.time[0]
    }
}
