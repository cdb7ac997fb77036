//! The day's tables: OUT/testday.csv (a row per run: verdict, flag, position RMS, each declared
//! value with its interval, SI units), OUT/drift.csv (a row per declared value) and
//! OUT/testday.md (both, in engineering units, for a person).

use super::{declared_names, Calibration, Drift, Run};
use crate::files::FileError;
use crate::units::engineering;
use std::path::{Path, PathBuf};

/// A number as a CSV cell: plain where that reads well, else in exponent form (a leakage of
/// 2e-12 m^3/(s Pa) is not twenty digits).
fn num(v: f64) -> String {
    if v == 0.0 || (1e-3..1e7).contains(&v.abs()) || !v.is_finite() {
        v.to_string()
    } else {
        format!("{v:e}")
    }
}

/// A calibration's four cells: value, interval ends, status.
fn cells(c: Option<&Calibration>) -> [String; 4] {
    match c {
        Some(Calibration::Value { value, lo, hi }) => {
            [num(*value), num(*lo), num(*hi), "calibrated".into()]
        }
        Some(Calibration::Undetermined { held_at }) => [
            num(*held_at),
            String::new(),
            String::new(),
            "undetermined".into(),
        ],
        Some(Calibration::AtBound { held_at, bound }) => [
            num(*held_at),
            String::new(),
            String::new(),
            format!("{bound} bound"),
        ],
        None => Default::default(),
    }
}

fn write_csv(path: &Path, header: Vec<String>, rows: Vec<Vec<String>>) -> Result<(), FileError> {
    let content = |e: csv::Error| FileError::Content(format!("{}: {e}", path.display()));
    let mut w = csv::Writer::from_path(path).map_err(content)?;
    w.write_record(&header).map_err(content)?;
    for r in rows {
        w.write_record(&r).map_err(content)?;
    }
    w.flush().map_err(FileError::io(path))
}

fn runs_csv(path: &Path, runs: &[Run]) -> Result<(), FileError> {
    let names = declared_names(runs);
    let mut header: Vec<String> = [
        "run",
        "recording",
        "verdict",
        "named_effects",
        "flag",
        "position_rms_baseline_m",
        "position_rms_final_m",
    ]
    .map(String::from)
    .to_vec();
    for (n, _) in &names {
        for suffix in ["", "_ci95_lo", "_ci95_hi", "_status"] {
            header.push(format!("{n}{suffix}"));
        }
    }
    let rows = runs
        .iter()
        .enumerate()
        .map(|(k, r)| {
            let mut row = vec![
                (k + 1).to_string(),
                r.recording.clone(),
                r.verdict.clone(),
                r.named.join("+"),
                r.flag().unwrap_or_default(),
                num(r.baseline_rms_m),
                num(r.final_rms_m),
            ];
            for (n, _) in &names {
                row.extend(cells(r.calibration(n)));
            }
            row
        })
        .collect();
    write_csv(path, header, rows)
}

fn drift_csv(path: &Path, drifts: &[Drift]) -> Result<(), FileError> {
    let header = [
        "name",
        "unit",
        "runs",
        "first",
        "last",
        "change_per_run",
        "chi2",
        "dof",
        "moves",
    ]
    .map(String::from)
    .to_vec();
    let rows = drifts
        .iter()
        .map(|d| {
            vec![
                d.name.clone(),
                d.unit.clone(),
                d.runs.to_string(),
                num(d.first),
                num(d.last),
                num(d.change_per_run),
                num(d.chi2),
                d.dof.to_string(),
                d.moves.to_string(),
            ]
        })
        .collect();
    write_csv(path, header, rows)
}

/// A calibration for a person: value and interval in engineering units, the unit said once.
fn shown(c: Option<&Calibration>, unit: &str) -> String {
    let e = |v: f64| engineering(v, unit);
    match c {
        Some(Calibration::Value { value, lo, hi }) => {
            let (v, lo, hi) = (e(*value), e(*lo), e(*hi));
            let suffix = |s: &str| s.split_once(' ').map(|x| x.1.to_string());
            match (suffix(&v), suffix(&lo), suffix(&hi)) {
                (Some(a), Some(b), Some(c)) if a == b && b == c => {
                    let bare = |s: &str| s.split(' ').next().unwrap_or("").to_string();
                    format!("{} ({} to {}) {a}", bare(&v), bare(&lo), bare(&hi))
                }
                _ => format!("{v} ({lo} to {hi})"),
            }
        }
        Some(Calibration::Undetermined { held_at }) => {
            format!("undetermined (held {})", e(*held_at))
        }
        Some(Calibration::AtBound { held_at, bound }) => {
            format!("at its {bound} bound (held {})", e(*held_at))
        }
        None => "-".into(),
    }
}

/// The day as markdown: the runs' table, then which values move. Also what stdout prints.
pub fn markdown(runs: &[Run], drifts: &[Drift]) -> String {
    let names = declared_names(runs);
    let mut s = format!("# Test day: {} runs\n\n", runs.len());
    s += "Each run diagnosed on its own; declared values with their 95 % intervals.\n\n";
    s += "| run | recording | verdict | position RMS before -> after |";
    for (n, _) in &names {
        s += &format!(" {n} |");
    }
    s += "\n|---|---|---|---|";
    s += &"---|".repeat(names.len());
    s += "\n";
    for (k, r) in runs.iter().enumerate() {
        let verdict = r.flag().map_or("none".to_string(), |f| format!("**{f}**"));
        s += &format!(
            "| {} | {} | {verdict} | {} -> {} |",
            k + 1,
            r.recording,
            engineering(r.baseline_rms_m, "m"),
            engineering(r.final_rms_m, "m")
        );
        for (n, u) in &names {
            s += &format!(" {} |", shown(r.calibration(n), u));
        }
        s += "\n";
    }
    s += "\n## What moves from run to run\n\n";
    s += "Over the runs not flagged: one value for the whole day is rejected at the 99.9 % level (chi-square about the weighted mean) when a value moves.\n\n";
    s += "| value | runs | first | last | trend per run | chi-square / dof | moves |\n";
    s += "|---|---|---|---|---|---|---|\n";
    for d in drifts {
        s += &format!(
            "| {} | {} | {} | {} | {} | {:.1} / {} | {} |\n",
            d.name,
            d.runs,
            engineering(d.first, &d.unit),
            engineering(d.last, &d.unit),
            engineering(d.change_per_run, &d.unit),
            d.chi2,
            d.dof,
            if d.moves { "**yes**" } else { "no" }
        );
    }
    s
}

/// Writes the three tables into `out`; returns their paths.
pub fn write(out: &Path, runs: &[Run], drifts: &[Drift]) -> Result<Vec<PathBuf>, FileError> {
    let paths = [
        out.join("testday.csv"),
        out.join("drift.csv"),
        out.join("testday.md"),
    ];
    runs_csv(&paths[0], runs)?;
    drift_csv(&paths[1], drifts)?;
    std::fs::write(&paths[2], markdown(runs, drifts)).map_err(FileError::io(&paths[2]))?;
    Ok(paths.to_vec())
}
