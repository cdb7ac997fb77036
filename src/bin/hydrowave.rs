//! The `hydrowave` command line: package the FMU, simulate scenarios, check the paper's figures.

use clap::{Parser, Subcommand};
use hydrowave::files::FileError;
use hydrowave::{checks, package, plot, scenario};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "hydrowave",
    version,
    about = "Electro-hydraulic wave simulator: FMU, simulation, checks"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Package the FMU (modelDescription.xml, the shared library, documentation).
    Fmu {
        /// Where to write the FMI 2.0 FMU (co-simulation and model exchange).
        #[arg(long, default_value = "target/fmu/HydroWave.fmu")]
        out: PathBuf,
        /// Where to write the FMI 3.0 FMU (default: HydroWave3.fmu beside --out).
        #[arg(long)]
        out3: Option<PathBuf>,
        /// The cdylib to package (default: the one built beside this executable).
        #[arg(long)]
        lib: Option<PathBuf>,
        /// Start values to change, as name=value (e.g. friction.coulomb=150).
        #[arg(long = "start", value_parser = parse_start)]
        starts: Vec<(String, f64)>,
    },
    /// Simulate a scenario (TOML) natively; write CSV, PNG and print a summary.
    Simulate {
        scenario: PathBuf,
        /// Output folder.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// One CSV row per this many seconds (overrides the scenario's output_interval).
        #[arg(long)]
        output_interval: Option<f64>,
        /// Also write NAME.parquet: the CSV's columns as DOUBLE, from the same buffers.
        #[arg(long)]
        parquet: bool,
    },
    /// Run the checks of the paper's figures and print a table.
    Check,
    /// Write a synthesised irregular sea as CSV: model-scale time, position_reference (what a
    /// scenario's input_csv reads), or with --full-scale time, elevation.
    Sea {
        /// Significant height Hs, m (full scale).
        #[arg(long, default_value_t = 1.5)]
        hs: f64,
        /// Peak period Tp, s (full scale).
        #[arg(long, default_value_t = 8.0)]
        tp: f64,
        /// JONSWAP peak enhancement (1 = Pierson-Moskowitz).
        #[arg(long, default_value_t = 3.3)]
        gamma: f64,
        #[arg(long, default_value_t = 200)]
        components: usize,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Record length, s (full scale).
        #[arg(long, default_value_t = 3600.0)]
        duration: f64,
        /// Sample interval, s (full scale).
        #[arg(long, default_value_t = 0.25)]
        dt: f64,
        /// Model scale 1:SCALE of the written position_reference (Froude scaling).
        #[arg(long, default_value_t = 5.0)]
        scale: f64,
        /// Write the full-scale elevation (time, elevation) instead.
        #[arg(long)]
        full_scale: bool,
        #[arg(long, default_value = "out/sea.csv")]
        out: PathBuf,
        /// Also write the JONSWAP formula S(f) on the synthesised band: frequency, density.
        #[arg(long)]
        spectrum_out: Option<PathBuf>,
    },
    /// Diagnose rig recordings: say whether an effect is missing and how sure, fit it, write
    /// OUT/report.html, report.json, report.md, plots, next_test.csv (when the data cannot
    /// decide) and HydroWave.fmu with the final model. Progress goes to stderr, a line a stage.
    Diagnose {
        /// One or more recordings of the same rig (NAME.csv with NAME.json beside each); several
        /// are fitted jointly, e.g. a recording and the next test it proposed.
        #[arg(required = true)]
        recordings: Vec<PathBuf>,
        #[arg(long, default_value = "out/diagnosis")]
        out: PathBuf,
        /// The cdylib to package into the corrected FMU (default: beside this executable).
        #[arg(long)]
        lib: Option<PathBuf>,
    },
    /// Replay recordings a diagnosis did not see with what it learned (OUT/calibrated.json) and
    /// compare every measured channel with the model before calibration.
    Validate {
        /// The diagnosis's output folder (`hydrowave diagnose --out`).
        #[arg(long)]
        diagnosis: PathBuf,
        /// Recordings of the same rig that the diagnosis did not see.
        #[arg(required = true)]
        recordings: Vec<PathBuf>,
    },
    /// Write synthetic recordings with hidden effects (the test suite's data).
    Synth {
        #[arg(long, default_value = "out/synth")]
        out: PathBuf,
        /// Length of each recording, s.
        #[arg(long, default_value_t = 8.0)]
        duration: f64,
        /// Only the recordings whose name contains this.
        #[arg(long)]
        only: Option<String>,
        /// Sample rate of every recording, Hz (default: 500 Hz and 1 kHz alternately).
        #[arg(long)]
        rate: Option<f64>,
        /// Also write the trust suite: two effects, DAQ faults, wrong stated values, look-alikes.
        #[arg(long)]
        trust: bool,
        /// Also write the recordings of physics outside the vocabulary (valve hysteresis, a seal
        /// dragging by position, turbulent leakage, a worn edge, an oscillating supply, a drifting
        /// valve null, a weight on the rod and a heavier one, a coil warming, a relief valve on
        /// chamber A, a damper engaging above a speed, play between the rod and its load).
        #[arg(long)]
        outside: bool,
        /// Also write the recordings of another rig: logged at 100 Hz from mid-run (a differential
        /// cylinder declared double-rod among them), a pressure-compensated valve, a
        /// counterbalance valve in line B.
        #[arg(long)]
        foreign: bool,
        /// Also write the recordings of an effect of the vocabulary beside physics outside it
        /// (a dead time beside a spool whose rate saturates, a drooping pump behind a gas
        /// accumulator, entrained air beside a viscous friction that drifts as the oil warms).
        #[arg(long)]
        mixed: bool,
        /// Write only the runs of a test day instead: one rig in open and closed loop, its
        /// leakage growing and its oil warming from run to run (both declared uncertain), the
        /// seventh run with a transient fault (`hydrowave testday` reads such a folder).
        #[arg(long)]
        test_day: bool,
        /// DAQ fault: this many outlier spikes per channel.
        #[arg(long, default_value_t = 0)]
        spikes: usize,
        /// DAQ fault: this many empty cells per channel, plus one 0.3 s dropout.
        #[arg(long, default_value_t = 0)]
        dropouts: usize,
        /// DAQ fault: sample times jittered by up to +-this, s.
        #[arg(long, default_value_t = 0.0)]
        jitter: f64,
        /// A wrong stated value in the sidecar, as name=value (the rig keeps its true value).
        #[arg(long = "wrong", value_parser = parse_start)]
        wrong: Option<(String, f64)>,
        /// Play this input CSV (e.g. a diagnosis's next_test.csv) on each selected recording's
        /// rig and truth; writes NAME_next.csv (NAME_next2.csv ... with --round 2 ...).
        #[arg(long)]
        input: Option<PathBuf>,
        /// Which next test this is (1 = the first proposed; each round draws its own noise).
        #[arg(long, default_value_t = 1)]
        round: u64,
    },
    /// Run a campaign of sea states, scales and rig settings (TOML): one row per run in
    /// OUT/results.csv, written as each run finishes; started again, runs only what is missing.
    Envelope {
        campaign: PathBuf,
        #[arg(long, default_value = "out/envelope")]
        out: PathBuf,
        /// Stop after this many new runs (the rest on the next start; 0 only sorts the table,
        /// writes results.parquet and draws the plots).
        #[arg(long)]
        max_runs: Option<usize>,
        /// Only say, as JSON, which runs OUT is missing (for a client that farms them out).
        #[arg(long, conflicts_with = "run")]
        plan: bool,
        /// Only run this one run and print its row as JSON (what a cluster worker does);
        /// OUT is not touched.
        #[arg(long)]
        run: Option<usize>,
    },
    /// Diagnose a test day: every recording in DIR (NAME.csv with NAME.json) on its own, each
    /// report in OUT/NAME/, and one table of what each run calibrated (OUT/testday.csv,
    /// testday.md) with which declared values move from run to run (OUT/drift.csv). Started
    /// again, diagnoses only the runs OUT lacks.
    Testday {
        dir: PathBuf,
        #[arg(long, default_value = "out/testday")]
        out: PathBuf,
        /// The cdylib to package into each run's FMU (default: beside this executable).
        #[arg(long)]
        lib: Option<PathBuf>,
        /// Only say, as JSON, which runs OUT lacks (for a client that farms them out).
        #[arg(long, conflicts_with = "run")]
        plan: bool,
        /// Only diagnose this run (from 0, in name order) into OUT/NAME/ (what a cluster worker
        /// does); the tables are written by a run without --run.
        #[arg(long)]
        run: Option<usize>,
    },
    /// Write the parameter table (docs/parameters.md) from the model description.
    Parameters {
        #[arg(long, default_value = "docs/parameters.md")]
        out: PathBuf,
    },
    /// Write the C header of the exported functions (cbindgen; includes fmi2Functions.h).
    Header {
        #[arg(long, default_value = "target/include/HydroWave_fmi2.h")]
        out: PathBuf,
        /// Where to write the FMI 3.0 header (default: HydroWave_fmi3.h beside --out).
        #[arg(long)]
        out3: Option<PathBuf>,
    },
}

/// The headers cbindgen generated for this build (see build.rs).
const HEADER: &str = include_str!(env!("HYDROWAVE_FMI2_HEADER"));
const HEADER3: &str = include_str!(env!("HYDROWAVE_FMI3_HEADER"));

/// A `name=value` argument that is not one.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
struct NameValueError(String);

/// Every error the CLI reports: the library's, and a usage mistake.
#[derive(Debug, thiserror::Error)]
enum CliError {
    #[error(transparent)]
    File(#[from] FileError),
    #[error(transparent)]
    Scenario(#[from] hydrowave::scenario::ScenarioError),
    #[error(transparent)]
    Recording(#[from] hydrowave::recording::RecordingError),
    #[error(transparent)]
    Diagnose(#[from] hydrowave::diagnose::DiagnoseError),
    #[error(transparent)]
    Sim(#[from] hydrowave::simulator::SimError),
    #[error(transparent)]
    Model(#[from] hydrowave::model::ModelError),
    #[error(transparent)]
    TestDay(#[from] hydrowave::testday::TestDayError),
    #[error("{0}")]
    Usage(String),
}

fn parse_start(s: &str) -> Result<(String, f64), NameValueError> {
    let (k, v) = s
        .split_once('=')
        .ok_or_else(|| NameValueError(format!("'{s}' is not name=value")))?;
    let v: f64 = v
        .trim()
        .parse()
        .map_err(|_| NameValueError(format!("'{v}' is not a number")))?;
    Ok((k.trim().to_string(), v))
}

fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Fmu {
            out,
            out3,
            lib,
            starts,
        } => package_fmus(&out, out3, lib, &starts)?,
        Command::Simulate {
            scenario: path,
            out,
            output_interval,
            parquet,
        } => simulate(&path, &out, output_interval, parquet)?,
        Command::Sea {
            hs,
            tp,
            gamma,
            components,
            seed,
            duration,
            dt,
            scale,
            full_scale,
            out,
            spectrum_out,
        } => {
            let sea = hydrowave::sea::Sea {
                hs,
                tp,
                gamma,
                components,
                seed,
                duration_s: duration,
                dt_s: dt,
                scale: (!full_scale).then_some(scale),
            };
            if let Some(p) = spectrum_out {
                sea.write_spectrum(&p)?;
            }
            let n = sea.write(&out)?;
            let form = match sea.scale {
                Some(s) => format!("model scale 1:{s}, column position_reference: the input_csv of a closed_loop scenario with reference.kind = 0"),
                None => "full scale, column elevation".into(),
            };
            println!("wrote {} ({n} samples, Hs {hs} m, Tp {tp} s, gamma {gamma}, {components} components, seed {seed}; {form})", out.display());
        }
        Command::Diagnose {
            recordings,
            out,
            lib,
        } => run_diagnose(&recordings, &out, lib)?,
        Command::Validate {
            diagnosis,
            recordings,
        } => run_validate(&diagnosis, &recordings)?,
        Command::Synth {
            out,
            duration,
            only,
            rate,
            trust,
            outside,
            foreign,
            mixed,
            test_day,
            spikes,
            dropouts,
            jitter,
            wrong,
            input,
            round,
        } => {
            let next_name = if round <= 1 {
                "next".to_string()
            } else {
                format!("next{round}")
            };
            let input = input
                .map(|p| hydrowave::emulator::InputSignal::read(&p))
                .transpose()?;
            let mut specs = if test_day {
                hydrowave::emulator::test_day(duration)
            } else {
                hydrowave::emulator::suite(duration)
            };
            if trust {
                specs.extend(hydrowave::emulator::trust_suite(duration));
            }
            if outside {
                specs.extend(hydrowave::emulator::outside_suite(duration));
            }
            if foreign {
                specs.extend(hydrowave::emulator::foreign_suite(duration));
            }
            if mixed {
                specs.extend(hydrowave::emulator::mixed_suite(duration));
            }
            for mut spec in specs {
                if only
                    .as_ref()
                    .is_some_and(|o| !spec.name.contains(o.as_str()))
                {
                    continue;
                }
                if let Some(r) = rate {
                    spec.sample_rate_hz = r;
                }
                spec.faults.spikes += spikes;
                spec.faults.dropouts += dropouts;
                spec.faults.jitter_s = spec.faults.jitter_s.max(jitter);
                if let Some((name, v)) = &wrong {
                    let info =
                        hydrowave::model::params::variable_by_name(name).ok_or_else(|| {
                            CliError::Usage(format!("--wrong: unknown parameter '{name}'"))
                        })?;
                    spec.wrong_stated = Some((info.index, *v));
                }
                if let Some(i) = &input {
                    spec = spec.playing(&format!("{}_{next_name}", spec.name), i.clone(), round);
                }
                let p = hydrowave::emulator::synthesize(&spec, &out)?;
                println!("wrote {}", p.display());
            }
        }
        Command::Envelope {
            campaign,
            out,
            max_runs,
            plan,
            run,
        } => envelope(&campaign, &out, max_runs, plan, run)?,
        Command::Testday {
            dir,
            out,
            lib,
            plan,
            run,
        } => testday(&dir, &out, lib, plan, run)?,
        Command::Parameters { out } => {
            std::fs::write(&out, hydrowave::docs::parameters()).map_err(FileError::io(&out))?;
            println!("wrote {}", out.display());
        }
        Command::Header { out, out3 } => write_headers(&out, out3)?,
        Command::Check => {
            let rows = checks::paper_checks()?;
            println!("{:<36} | {:<30} | {:<60} | ok", "check", "paper", "model");
            println!("{}", "-".repeat(136));
            let mut all = true;
            for r in &rows {
                all &= r.pass;
                println!(
                    "{:<36} | {:<30} | {:<60} | {}",
                    r.name,
                    r.paper,
                    r.model,
                    if r.pass { "yes" } else { "NO" }
                );
            }
            if !all {
                return Err(CliError::Usage("some paper checks failed".into()));
            }
        }
    }
    Ok(())
}

/// A bar of simulated milliseconds, labelled with the run's name.
fn progress_bar(stem: &str, stop_time_s: f64) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new((stop_time_s * 1000.0).round() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{msg} [{bar:40}] {pos}/{len} ms simulated, {elapsed} elapsed, eta {eta}",
        )
        .expect("the template is a constant")
        .progress_chars("=> "),
    );
    bar.set_message(stem.to_string());
    bar
}

/// The warnings of a reference that asks more than the rig can give, before the run's results.
fn demand_warnings(
    demand: Option<&(hydrowave::simulator::Demand, f64, f64)>,
    params: &hydrowave::model::Parameters,
) {
    let Some((d, v_cap, half)) = demand else {
        return;
    };
    let advice = hydrowave::summary::shrink_advice(params);
    if d.max_speed_m_s > *v_cap {
        eprintln!(
            "hydrowave: warning: the reference asks for up to {:.3} m/s; valve and pump deliver {v_cap:.3} m/s: the rig will lag where it is faster ({advice})",
            d.max_speed_m_s
        );
    }
    if d.max_excursion_m > *half {
        eprintln!(
            "hydrowave: warning: the reference reaches {:.3} m, beyond the stroke of +-{half:.3} m: the rod will sit on the end stops ({advice})",
            d.max_excursion_m
        );
    }
}

fn simulate(
    path: &std::path::Path,
    out: &std::path::Path,
    output_interval: Option<f64>,
    parquet: bool,
) -> Result<(), CliError> {
    let mut sc = scenario::Scenario::from_file(path)?;
    if let Some(dt) = output_interval {
        sc.output_interval = dt;
    }
    let params = sc.parameters()?;
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("run")
        .to_string();
    if sc.output_bytes() > scenario::LARGE_OUTPUT_BYTES {
        eprintln!(
            "hydrowave: warning: the CSV will be about {:.0} MB ({} s at one row per {} s); pass --output-interval {} for a tenth of it",
            sc.output_bytes() / 1e6,
            sc.stop_time,
            sc.output_interval,
            10.0 * sc.output_interval
        );
    }
    let bar = progress_bar(&stem, sc.stop_time);
    let wall = std::time::Instant::now();
    // What the reference will ask is scanned on the second core while the first simulates (the
    // simulation is one thread): its warnings come within a fraction of a second, above the bar.
    let (demand, run) = std::thread::scope(|scope| {
        let scan = scope.spawn(|| {
            let demand = sc.demand()?;
            bar.suspend(|| demand_warnings(demand.as_ref(), &params));
            Ok::<_, scenario::ScenarioError>(())
        });
        let run = sc.run(|t| bar.set_position((t * 1000.0).round() as u64));
        (scan.join(), run)
    });
    bar.finish();
    demand.unwrap_or_else(|panic| std::panic::resume_unwind(panic))?;
    let run = run?;
    let secs = wall.elapsed().as_secs_f64();
    hydrowave::files::create_dir(out)?;
    let csv = out.join(format!("{stem}.csv"));
    let png = out.join(format!("{stem}.png"));
    let table = parquet.then(|| out.join(format!("{stem}.parquet")));
    // The tables and the plots read the same finished run: written side by side.
    let (written, plots) = rayon::join(
        || {
            run.write_csv(&csv)?;
            table.as_ref().map_or(Ok(()), |t| run.write_parquet(t))
        },
        || plot::plot_run(&run, &params, &png, &format!("HydroWave: {stem}")),
    );
    written?;
    let mut plots = plots?;
    plots.extend(table);
    let s = hydrowave::summary::summarize(&run, &params);
    println!(
        "{stem}: {} s simulated in {secs:.2} s wall ({:.0}x real time)",
        s.duration_s,
        s.duration_s / secs
    );
    for line in hydrowave::summary::lines(&s, &run, &params) {
        println!("{line}");
    }
    for w in hydrowave::summary::warnings(&s, &run, &params) {
        eprintln!("hydrowave: warning: {w}");
    }
    println!(
        "wrote {} and {}",
        csv.display(),
        plots
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok(())
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("hydrowave: error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run_diagnose(
    recordings: &[PathBuf],
    out: &std::path::Path,
    lib: Option<PathBuf>,
) -> Result<(), CliError> {
    let lib = lib.or_else(package::default_library).ok_or_else(|| CliError::Usage(
        "no shared library found beside this executable to package the corrected FMU; pass --lib".into(),
    ))?;
    let wall = std::time::Instant::now();
    let recs = recordings
        .iter()
        .map(|r| hydrowave::recording::Recording::read(r))
        .collect::<Result<Vec<_>, _>>()?;
    eprintln!(
        "diagnose: {} recording(s), {} rows",
        recs.len(),
        recs.iter().map(|r| r.len()).sum::<usize>()
    );
    let d = hydrowave::diagnose::diagnose(&recs, &|line: &str| eprintln!("{line}"))?;
    let secs = wall.elapsed().as_secs_f64();
    hydrowave::diagnose::output::report::write(&recs[0], &d, out, &lib, secs)?;
    println!(
        "{}: {}",
        d.title(),
        hydrowave::diagnose::output::html::headline(&d)
    );
    for f in &d.findings {
        println!("  found in the data, {}: {}", f.recording, f.text);
    }
    let mm = |m: f64| hydrowave::units::engineering(m, "m");
    if d.recordings.len() > 1 {
        for r in &d.recordings {
            println!(
                "  {}: {} rows, position RMS {} -> {}",
                r.name,
                r.rows,
                mm(r.baseline.position_rms),
                mm(r.final_metrics.position_rms)
            );
        }
    }
    for v in &d.leave_one_out {
        if let Some(c) = v.channel("position") {
            println!(
                "  {} left out: position RMS {} with the stated values, {} fitted on the others",
                v.recording,
                mm(c.before_rms),
                mm(c.after_rms)
            );
        }
    }
    println!(
        "position RMS{} {} -> {} ({:.1}x), noise {}; {} simulations in {secs:.1} s",
        d.figures_of(),
        mm(d.baseline.position_rms),
        mm(d.final_metrics.position_rms),
        d.baseline.position_rms / d.final_metrics.position_rms.max(1e-300),
        mm(d.position_noise),
        d.simulations
    );
    print_final_model(&d);
    println!(
        "wrote {}/report.html, report.json, report.md{}, HydroWave.fmu{}",
        out.display(),
        if d.next_test.is_some() {
            ", next_test.csv"
        } else {
            ""
        },
        if d.changes_model() {
            ""
        } else {
            " (unchanged: the nominal model)"
        }
    );
    Ok(())
}

/// The final model's values in engineering units with their intervals, the discovered terms in
/// words, and the hypotheses that carry weight.
fn run_validate(diagnosis: &Path, recordings: &[PathBuf]) -> Result<(), CliError> {
    use hydrowave::diagnose::output::validate;
    let learned = validate::read_learned(diagnosis)?;
    println!(
        "learned in {}: {}",
        diagnosis.display(),
        if learned.is_empty() {
            "nothing (the diagnosis kept the stated values)".to_string()
        } else {
            learned
                .iter()
                .map(|(n, v)| {
                    let unit = hydrowave::model::params::variable_by_name(n).map_or("", |x| x.unit);
                    format!("{n} = {}", hydrowave::units::engineering(*v, unit))
                })
                .collect::<Vec<_>>()
                .join(", ")
        }
    );
    for path in recordings {
        let rec = hydrowave::recording::Recording::read(path)?;
        let v = validate::validate(&rec, &learned)?;
        println!(
            "{} ({} rows), RMS of measured minus model, and what of it lies beyond the noise:",
            v.recording, v.rows
        );
        println!(
            "  {:<16} {:>11} {:>14} {:>11} {:>22} {:>11}",
            "channel", "noise", "stated values", "learned", "beyond noise: stated", "learned"
        );
        for c in &v.channels {
            let unit = hydrowave::recording::format::channel_unit(c.channel);
            let eng = |x: f64| hydrowave::units::engineering(x, unit);
            println!(
                "  {:<16} {:>11} {:>14} {:>11} {:>22} {:>11}",
                c.channel,
                eng(c.noise),
                eng(c.before_rms),
                eng(c.after_rms),
                eng(c.before_beyond_noise()),
                eng(c.after_beyond_noise())
            );
        }
    }
    Ok(())
}

fn print_final_model(d: &hydrowave::diagnose::Diagnosis) {
    use hydrowave::units::engineering;
    let at_bound: Vec<usize> = d.bounds_reached().iter().map(|b| b.index).collect();
    for (i, v, (lo, hi)) in d.final_fit.parameter_values() {
        let info = hydrowave::model::params::parameter_info(i);
        let declared = d.uncertain_indices().contains(&i);
        let ci = if at_bound.contains(&i) {
            "at the bound of its range".to_string()
        } else if declared && d.final_fit.undetermined(i) {
            "undetermined: the data does not decide it within its declared range".to_string()
        } else {
            format!(
                "95 %: {} to {}",
                engineering(lo, info.unit),
                engineering(hi, info.unit)
            )
        };
        println!("  {} = {} ({ci})", info.name, engineering(v, info.unit));
    }
    print_held(d);
    if let Some(disc) = d.carried_discovery() {
        for (term, _, words) in disc.described() {
            println!("  discovered ({}): {words}", term.balance.name());
        }
    }
    for w in &d.selection.probabilities {
        if w.probability >= 0.01 {
            println!("  p({}) = {:.2}", w.label, w.probability);
        }
    }
}

/// The declared values the final model holds at their stated values, and why: the data pushed
/// them to a bound of their range, or leaves them undetermined within it.
fn print_held(d: &hydrowave::diagnose::Diagnosis) {
    use hydrowave::units::engineering;
    let held = &d.held_at_stated;
    let why = held
        .at_bound
        .iter()
        .map(|b| {
            let side = if b.lower { "lower" } else { "upper" };
            (
                b.index,
                format!("the fit went to the {side} bound of its declared range"),
            )
        })
        .chain(held.undetermined.iter().map(|u| {
            (
                u.index,
                "the data does not decide it within its declared range (undetermined)".to_string(),
            )
        }));
    for (i, why) in why {
        let info = hydrowave::model::params::parameter_info(i);
        let stated = engineering(d.final_fit.params.get(i), info.unit);
        println!(
            "  {} = {stated} (held at the stated value: {why})",
            info.name
        );
    }
}

fn envelope(
    campaign: &Path,
    out: &Path,
    max_runs: Option<usize>,
    plan: bool,
    run: Option<usize>,
) -> Result<(), CliError> {
    use hydrowave::envelope as env;
    let c = env::Campaign::from_file(campaign)?;
    if let Some(i) = run {
        let (row, wall_s) = env::run_one(&c, i)?;
        println!(
            "{}",
            serde_json::json!({ "run": i, "row": row, "wall_s": wall_s })
        );
        return Ok(());
    }
    if plan {
        let p = env::plan(&c, out)?;
        println!(
            "{}",
            serde_json::json!({ "total": p.total, "done": p.done.len(), "missing": p.missing })
        );
        return Ok(());
    }
    let bar = indicatif::ProgressBar::new(0);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "envelope [{bar:40}] {pos}/{len} runs, {elapsed} elapsed, about {eta} left",
        )
        .expect("the template is a constant")
        .progress_chars("=> "),
    );
    let o = env::run_campaign(&c, out, max_runs, &|k, n| {
        bar.set_length(n as u64);
        bar.set_position(k as u64);
    })?;
    bar.finish_and_clear();
    let plots = env::plot(&c, out)?;
    println!(
        "{} runs: {} done before, {} run now ({} failed, their rows carry the error); wrote {}/results.csv, results.parquet, timing.csv and {} envelope plot(s)",
        o.total,
        o.already_done,
        o.ran,
        o.failed,
        out.display(),
        plots.len()
    );
    Ok(())
}

/// `hydrowave testday`: the runs OUT lacks diagnosed (or only the plan, or one run), then the
/// day's tables.
fn testday(
    dir: &Path,
    out: &Path,
    lib: Option<PathBuf>,
    plan: bool,
    run: Option<usize>,
) -> Result<(), CliError> {
    use hydrowave::testday as day;
    let csvs = day::recordings(dir)?;
    if plan {
        let missing = day::missing(&csvs, out);
        println!(
            "{}",
            serde_json::json!({ "total": csvs.len(), "missing": missing })
        );
        return Ok(());
    }
    let lib = lib.or_else(package::default_library).ok_or_else(|| {
        CliError::Usage(
            "no shared library found beside this executable to package the runs' FMUs; pass --lib"
                .into(),
        )
    })?;
    if let Some(i) = run {
        let csv = day::run_of(dir, &csvs, i)?;
        day::diagnose_run(&csv, out, &lib)?;
        println!(
            "{}",
            serde_json::json!({ "run": i, "recording": csv.display().to_string() })
        );
        return Ok(());
    }
    let missing = day::missing(&csvs, out).len();
    let bar = indicatif::ProgressBar::new(missing as u64);
    bar.set_message(format!("diagnosing {missing} of {} runs", csvs.len()));
    let failed = day::diagnose_missing(&csvs, out, &lib, &|_| bar.inc(1));
    bar.finish_and_clear();
    if let Some((csv, why)) = failed.first() {
        return Err(CliError::Usage(format!(
            "{} of {} runs failed (the others are kept in {}; started again, only the failed run): {}: {why}",
            failed.len(),
            missing,
            out.display(),
            csv.display()
        )));
    }
    let (runs, drifts) = day::collect(&csvs, out)?;
    let paths = day::table::write(out, &runs, &drifts)?;
    print!("{}", day::table::markdown(&runs, &drifts));
    let names: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
    println!("wrote {} and a report folder per run", names.join(", "));
    Ok(())
}

/// `hydrowave fmu`: HydroWave.fmu (FMI 2.0) and HydroWave3.fmu (FMI 3.0) from one library.
fn package_fmus(
    out: &Path,
    out3: Option<PathBuf>,
    lib: Option<PathBuf>,
    starts: &[(String, f64)],
) -> Result<(), CliError> {
    let lib = lib.or_else(package::default_library).ok_or_else(|| CliError::Usage(
        "no shared library found beside this executable; build with `cargo build --release` or pass --lib".into(),
    ))?;
    let out3 = out3.unwrap_or_else(|| out.with_file_name("HydroWave3.fmu"));
    package::write_fmu(out, &lib, starts)?;
    package::write_fmu3(&out3, &lib, starts)?;
    println!(
        "wrote {} (FMI 2.0) and {} (FMI 3.0)",
        out.display(),
        out3.display()
    );
    Ok(())
}

/// `hydrowave header`: the FMI 2.0 and 3.0 headers cbindgen made for this build.
fn write_headers(out: &Path, out3: Option<PathBuf>) -> Result<(), CliError> {
    let out3 = out3.unwrap_or_else(|| out.with_file_name("HydroWave_fmi3.h"));
    for (path, text) in [(out, HEADER), (out3.as_path(), HEADER3)] {
        if let Some(d) = path.parent() {
            std::fs::create_dir_all(d).map_err(FileError::io(d))?;
        }
        std::fs::write(path, text).map_err(FileError::io(path))?;
    }
    println!("wrote {} and {}", out.display(), out3.display());
    Ok(())
}
