//! Running a campaign: on this machine every missing run in parallel, each row appended to
//! results.csv as it finishes; elsewhere (a Dask cluster) one run at a time by index, its row handed
//! back to the client that appends it. Either way the same rows, sorted once all are in.

use super::table::{done_rows, write_parquet, write_rows, write_timing};
use super::{Campaign, RunSpec};
use crate::files::FileError;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// While runs finish, results.parquet is rewritten at most this often (it cannot be appended).
const PARQUET_REFRESH: Duration = Duration::from_secs(10);

/// What a campaign run did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Outcome {
    pub total: usize,
    pub already_done: usize,
    pub ran: usize,
    pub failed: usize,
}

/// The state of `DIR` for a campaign: its whole rows, and the runs that have none.
#[derive(Clone, Debug, Default)]
pub struct Plan {
    pub total: usize,
    pub done: BTreeMap<usize, Vec<String>>,
    pub missing: Vec<usize>,
}

/// Reads what `dir` holds and rewrites results.csv with its whole rows only (a row torn by a kill
/// is gone), so that rows can be appended to it.
pub fn plan(c: &Campaign, dir: &Path) -> Result<Plan, FileError> {
    crate::files::create_dir(dir)?;
    let results = dir.join("results.csv");
    let header = c.header();
    let done = done_rows(&results, header.len());
    write_rows(&results, &header, done.values())?;
    let runs = c.runs();
    let missing = runs
        .iter()
        .map(|r| r.index)
        .filter(|i| !done.contains_key(i))
        .collect();
    Ok(Plan {
        total: runs.len(),
        done,
        missing,
    })
}

/// One run by its index: its row as results.csv holds it (one CSV record, newline included) and
/// its wall time, s.
pub fn run_one(c: &Campaign, index: usize) -> Result<(String, f64), FileError> {
    let runs = c.runs();
    let r = runs.get(index).ok_or_else(|| {
        FileError::Content(format!(
            "--run {index}: the campaign has {} runs, numbered 0 to {}",
            runs.len(),
            runs.len().saturating_sub(1)
        ))
    })?;
    let wall = Instant::now();
    let row = c.row(r, &c.run(r));
    let seconds = wall.elapsed().as_secs_f64();
    let mut w = csv::Writer::from_writer(vec![]);
    w.write_record(&row)
        .map_err(|e| FileError::Content(e.to_string()))?;
    let bytes = w
        .into_inner()
        .map_err(|e| FileError::Content(e.to_string()))?;
    Ok((String::from_utf8_lossy(&bytes).into_owned(), seconds))
}

/// Every run of the campaign in parallel, kept in memory (a notebook's call): the header and the
/// rows as results.csv holds them, in run order. `progress` hears of each finished run; once
/// `cancel` is set no new run starts and the call ends with `None`.
pub fn run_in_memory(
    c: &Campaign,
    progress: &(dyn Fn(usize, usize) + Sync),
    cancel: &AtomicBool,
) -> Option<(Vec<String>, Vec<Vec<String>>)> {
    let runs = c.runs();
    let finished = std::sync::atomic::AtomicUsize::new(0);
    let rows: Vec<Option<Vec<String>>> = runs
        .par_iter()
        .map(|r| {
            if cancel.load(Ordering::Relaxed) {
                return None;
            }
            let row = c.row(r, &c.run(r));
            let k = finished.fetch_add(1, Ordering::Relaxed);
            progress(k + 1, runs.len());
            Some(row)
        })
        .collect();
    let rows: Option<Vec<Vec<String>>> = rows.into_iter().collect();
    Some((c.header(), rows?)).filter(|_| !cancel.load(Ordering::Relaxed))
}

/// Sorts the rows by run into results.csv, writes results.parquet, merges the wall times.
pub fn finish(
    c: &Campaign,
    dir: &Path,
    rows: &BTreeMap<usize, Vec<String>>,
    timing: Vec<(usize, f64)>,
) -> Result<(), FileError> {
    let header = c.header();
    write_rows(&dir.join("results.csv"), &header, rows.values())?;
    write_parquet(&dir.join("results.parquet"), &header, rows.values())?;
    write_timing(&dir.join("timing.csv"), timing)
}

/// Runs the campaign into `dir`, at most `max_runs` new runs (all if None); `progress` hears of
/// each finished run.
pub fn run_campaign(
    c: &Campaign,
    dir: &Path,
    max_runs: Option<usize>,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Outcome, FileError> {
    let Plan {
        total,
        done,
        missing,
    } = plan(c, dir)?;
    let already_done = done.len();
    let runs = c.runs();
    let todo: Vec<&RunSpec> = missing
        .iter()
        .filter_map(|&i| runs.get(i))
        .take(max_runs.unwrap_or(usize::MAX))
        .collect();
    let table = Mutex::new(Table::open(c, dir, done)?);
    let finished = std::sync::atomic::AtomicUsize::new(0);
    todo.par_iter().for_each(|r| {
        let wall = Instant::now();
        let row = c.row(r, &c.run(r));
        if let Ok(mut t) = table.lock() {
            t.add(r.index, row, wall.elapsed().as_secs_f64());
        }
        let k = finished.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        progress(k + 1, todo.len());
    });
    let table = table
        .into_inner()
        .map_err(|_| FileError::Content("a run panicked while adding its row".into()))?;
    let failed = table.failed;
    finish(c, dir, &table.rows, table.timing)?;
    Ok(Outcome {
        total,
        already_done,
        ran: todo.len(),
        failed,
    })
}

/// The rows while a campaign runs: results.csv appended and flushed per row, results.parquet
/// refreshed now and then.
struct Table<'a> {
    campaign: &'a Campaign,
    dir: &'a Path,
    csv: csv::Writer<std::fs::File>,
    /// timing.csv, appended as well, so that a kill loses no wall time either.
    timing_csv: Option<std::fs::File>,
    rows: BTreeMap<usize, Vec<String>>,
    timing: Vec<(usize, f64)>,
    failed: usize,
    parquet_at: Instant,
}

impl<'a> Table<'a> {
    fn open(
        campaign: &'a Campaign,
        dir: &'a Path,
        rows: BTreeMap<usize, Vec<String>>,
    ) -> Result<Table<'a>, FileError> {
        let path = dir.join("results.csv");
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(&path)
            .map_err(FileError::io(&path))?;
        let timing = dir.join("timing.csv");
        let before = std::fs::read(&timing).unwrap_or_default();
        let mut timing_csv = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&timing)
            .ok();
        if let Some(f) = timing_csv.as_mut() {
            // A header for a new file; a newline after a line torn by a kill.
            let start: &[u8] = match before.last() {
                None => b"run,wall_s\n",
                Some(b'\n') => b"",
                Some(_) => b"\n",
            };
            let _ = std::io::Write::write_all(f, start);
        }
        Ok(Table {
            campaign,
            dir,
            csv: csv::Writer::from_writer(file),
            timing_csv,
            rows,
            timing: vec![],
            failed: 0,
            parquet_at: Instant::now(),
        })
    }

    fn add(&mut self, index: usize, row: Vec<String>, wall_s: f64) {
        // A failed append is only a lost row, run again on the next start.
        if self
            .csv
            .write_record(&row)
            .and_then(|_| self.csv.flush().map_err(csv::Error::from))
            .is_err()
        {
            eprintln!("envelope: could not append run {index} to results.csv");
        }
        self.failed += usize::from(row.get(1).is_some_and(|s| s == "failed"));
        self.rows.insert(index, row);
        self.timing.push((index, wall_s));
        if let Some(f) = self.timing_csv.as_mut() {
            // The same form as write_timing's; a lost line only loses a wall time.
            let _ = std::io::Write::write_all(f, format!("{index},{wall_s:.4}\n").as_bytes());
        }
        if self.parquet_at.elapsed() >= PARQUET_REFRESH {
            let path = self.dir.join("results.parquet");
            if let Err(e) = write_parquet(&path, &self.campaign.header(), self.rows.values()) {
                eprintln!("envelope: {e}");
            }
            self.parquet_at = Instant::now();
        }
    }
}
