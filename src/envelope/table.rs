//! The results table: one row per run in results.csv (and results.parquet), timing.csv apart.

use super::{Campaign, Figures, RunSpec, SeaKind};
use crate::files::FileError;
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

impl Campaign {
    pub fn header(&self) -> Vec<String> {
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
    pub(super) fn row(&self, r: &RunSpec, result: &Result<Figures, String>) -> Vec<String> {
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
pub(super) fn done_rows(path: &Path, width: usize) -> BTreeMap<usize, Vec<String>> {
    let mut done = BTreeMap::new();
    let Ok(text) = std::fs::read_to_string(path) else {
        return done;
    };
    // Every append ends with its newline, so what follows the last one is a torn row.
    let whole = &text[..text.rfind('\n').map_or(0, |i| i + 1)];
    let mut rdr = csv::ReaderBuilder::new()
        .flexible(true)
        .from_reader(whole.as_bytes());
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

pub(super) fn write_rows<'a>(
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
pub(super) fn write_timing(path: &Path, new: Vec<(usize, f64)>) -> Result<(), FileError> {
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

/// How a column of the table is typed in results.parquet (every other column is a float).
#[derive(Clone, Copy, PartialEq)]
enum Column {
    Integer,
    Text,
    Float,
}

fn column_kind(name: &str) -> Column {
    match name {
        "run" | "seed" | "end_stop_contacts" => Column::Integer,
        "status" | "sea" | "error" => Column::Text,
        _ => Column::Float,
    }
}

/// Writes the table as `path` (Parquet, one row group, uncompressed): integers as INT64, texts as
/// UTF-8, figures as DOUBLE; an empty cell (a failed run's figures, an ok run's error) is null.
/// The numbers are parsed from the CSV cells, which read back exactly, so both files agree.
pub(super) fn write_parquet<'a>(
    path: &Path,
    header: &[String],
    rows: impl Iterator<Item = &'a Vec<String>> + Clone,
) -> Result<(), FileError> {
    use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
    let fields: Vec<String> = header
        .iter()
        .map(|h| match column_kind(h) {
            Column::Integer => format!("OPTIONAL INT64 {h};"),
            Column::Text => format!("OPTIONAL BYTE_ARRAY {h} (UTF8);"),
            Column::Float => format!("OPTIONAL DOUBLE {h};"),
        })
        .collect();
    crate::parquet_columns::write_table(path, "hydrowave_envelope", &fields, |writer| {
        let mut group = writer.next_row_group()?;
        for (k, name) in header.iter().enumerate() {
            let Some(mut col) = group.next_column()? else {
                break;
            };
            let cells: Vec<&str> = rows
                .clone()
                .map(|r| r.get(k).map_or("", |s| s.as_str()))
                .collect();
            match column_kind(name) {
                Column::Integer => {
                    let (v, levels) = present(&cells, |c| c.parse::<i64>().ok());
                    col.typed::<Int64Type>()
                        .write_batch(&v, Some(&levels), None)
                }
                Column::Text => {
                    let (v, levels) =
                        present(&cells, |c| Some(ByteArray::from(c.as_bytes().to_vec())));
                    col.typed::<ByteArrayType>()
                        .write_batch(&v, Some(&levels), None)
                }
                Column::Float => {
                    let (v, levels) = present(&cells, |c| c.parse::<f64>().ok());
                    col.typed::<DoubleType>()
                        .write_batch(&v, Some(&levels), None)
                }
            }?;
            col.close()?;
        }
        group.close()?;
        Ok(())
    })
}

/// The values of the non-empty cells that parse, and the definition level (1 present, 0 null) of
/// every cell.
fn present<T>(cells: &[&str], parse: impl Fn(&str) -> Option<T>) -> (Vec<T>, Vec<i16>) {
    let parsed: Vec<Option<T>> = cells
        .iter()
        .map(|c| if c.is_empty() { None } else { parse(c) })
        .collect();
    let levels = parsed.iter().map(|v| i16::from(v.is_some())).collect();
    (parsed.into_iter().flatten().collect(), levels)
}
