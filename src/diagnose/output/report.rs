//! What `hydrowave diagnose` leaves in OUT: report.json (format hydrowave-diagnosis/3),
//! report.html (self-contained, read first), report.md, the plots, next_test.csv when the data
//! cannot decide, and HydroWave.fmu with the final model. Written to a scratch folder first and
//! moved into place at the end, so that a failure leaves nothing half-written.

use crate::diagnose::decision::rules;
use crate::diagnose::evidence::compare;
use crate::diagnose::evidence::fit::{self, Fitted};
use crate::diagnose::Diagnosis;
use crate::files::FileError;
use crate::model::params::parameter_info;
use crate::plot::{plot_panels, Line, Panel};
use crate::recording::quality::DataQuality;
use crate::recording::Recording;
use plotters::style::{BLACK, BLUE, RED};
use serde_json::{json, Map, Value};
use std::path::Path;

pub const OUTLIER_METHOD: &str = "Hampel filter: 11-sample window, |x - median| > 6 robust deviations and > 8 noise standard deviations; set aside as missing";

fn position_rms_of(f: &Fitted, d: &Diagnosis, rec: &Recording) -> (f64, f64) {
    let measured = rec.channel("position").unwrap_or(&[]);
    let pos = &f.prediction[0].position;
    let all = crate::diagnose::metrics(measured, pos, 0..pos.len());
    let held = crate::diagnose::metrics(measured, pos, d.heldout_rows.clone());
    (all.position_rms, held.fit_percent)
}

/// The fitted (`calibrated` false) or calibrated values of `f`; a declared value the data leaves
/// undetermined is no calibration and goes to `undetermined` instead.
fn parameters_map(f: &Fitted, calibrated: bool, uncertain: &[usize]) -> Map<String, Value> {
    f.parameter_values()
        .into_iter()
        .filter(|(i, _, _)| uncertain.contains(i) == calibrated)
        .filter(|(i, _, _)| !(calibrated && f.undetermined(*i)))
        .map(|(i, v, _)| (parameter_info(i).name.to_string(), json!(v)))
        .collect()
}

/// 95 % intervals of the final model's parameters, but for those at a bound (they get none).
fn uncertainty(f: &Fitted, uncertain: &[usize]) -> Map<String, Value> {
    let at_bound: Vec<usize> = f
        .bounds_reached(uncertain)
        .iter()
        .map(|b| b.index)
        .collect();
    f.parameter_values()
        .into_iter()
        .filter(|(i, _, _)| !at_bound.contains(i))
        .map(|(i, _, (lo, hi))| {
            let info = parameter_info(i);
            (
                info.name.to_string(),
                json!({ "ci95": [lo, hi], "unit": info.unit }),
            )
        })
        .collect()
}

/// Every hypothesis fitted, once each.
fn fitted_pool(d: &Diagnosis) -> Vec<&Fitted> {
    let mut pool: Vec<&Fitted> = vec![];
    let all = d
        .singles
        .iter()
        .chain(&d.structures.chain)
        .chain(&d.structures.tried)
        .chain(d.suspects.iter().map(|s| &s.fit))
        .chain(&d.corrected_fits);
    for f in all {
        if !pool.iter().any(|p| p.label() == f.label()) {
            pool.push(f);
        }
    }
    pool
}

fn candidates(d: &Diagnosis, rec: &Recording, uncertain: &[usize]) -> Vec<Value> {
    fitted_pool(d)
        .into_iter()
        .map(|c| {
            let (rms, held_fit) = position_rms_of(c, d, rec);
            json!({ "effect": c.label(), "parameters": parameters_map(c, false, uncertain),
                    "position_rms": rms, "score": c.bic, "heldout_fit_percent": held_fit,
                    "probability": rules::probability_of(&d.selection.probabilities, &c.label()), "simulations": c.simulations })
        })
        .collect()
}

/// Why a hypothesis's weight counts elsewhere, for those whose does.
fn standing_notes(d: &Diagnosis) -> Map<String, Value> {
    d.selection
        .probabilities
        .iter()
        .filter_map(|w| {
            let note = match &w.standing {
                rules::Standing::Supported => return None,
                rules::Standing::Weak => "improves the fit without convincing".to_string(),
                rules::Standing::CountsFor(l) => {
                    format!("not supported by the evidence rules: counts for {l}")
                }
                rules::Standing::AtBound(n) => format!(
                    "{n} ends at the bound of its range (the range or the model is wrong): counts for other"
                ),
                rules::Standing::Refines(l) => format!(
                    "discovered beyond the vocabulary: evidence for {l}, less the search among the library's terms"
                ),
            };
            Some((w.label.clone(), json!(note)))
        })
        .collect()
}

fn bounds_reached(d: &Diagnosis, uncertain: &[usize]) -> Vec<Value> {
    d.final_fit
        .bounds_reached(uncertain)
        .iter()
        .map(|b| {
            json!({ "name": parameter_info(b.index).name, "bound": if b.lower { "lower" } else { "upper" },
                    "range": [b.range.0, b.range.1], "unit": parameter_info(b.index).unit })
        })
        .collect()
}

/// The declared (uncertain) values the data does not determine: their interval spans their
/// range, so they are no calibration; the baseline, the final model and the FMU hold them at the
/// stated value.
fn undetermined(d: &Diagnosis) -> Vec<Value> {
    d.held_at_stated
        .undetermined
        .iter()
        .map(|u| {
            let info = parameter_info(u.index);
            json!({ "name": info.name, "range": [u.range.0, u.range.1], "unit": info.unit,
                    "held_at": d.final_fit.params.get(u.index) })
        })
        .collect()
}

/// The declared (uncertain) values that the data pushed to a bound of their range: a finding
/// about each value (its range, or the model, is off), held at the stated value in the final
/// model and the FMU.
fn held_at_stated(d: &Diagnosis) -> Vec<Value> {
    d.held_at_stated
        .at_bound
        .iter()
        .map(|b| {
            let info = parameter_info(b.index);
            json!({ "name": info.name, "bound": if b.lower { "lower" } else { "upper" },
                    "range": [b.range.0, b.range.1], "unit": info.unit,
                    "held_at": d.final_fit.params.get(b.index) })
        })
        .collect()
}

/// Each recording predicted by the final structure fitted on the others: per measured channel
/// the noise and the RMS of measured minus model with the stated values and with the values
/// fitted without it, SI units.
fn leave_one_out(d: &Diagnosis) -> Vec<Value> {
    d.leave_one_out
        .iter()
        .map(|v| {
            let channels: Vec<Value> = v
                .channels
                .iter()
                .map(|c| {
                    json!({ "channel": c.channel, "noise": c.noise,
                                 "stated_rms": c.before_rms, "learned_rms": c.after_rms })
                })
                .collect();
            json!({ "recording": v.recording, "rows": v.rows, "channels": channels })
        })
        .collect()
}

/// What each part of the final model is worth on the held-out rows: per measured channel the
/// RMS of measured minus model in noise units, with the part and without it.
fn parts(d: &Diagnosis) -> Vec<Value> {
    d.parts
        .iter()
        .map(|p| {
            let channels: Map<String, Value> = p
                .channels
                .iter()
                .map(|&(c, with, without)| {
                    (c.to_string(), json!({ "with": with, "without": without }))
                })
                .collect();
            json!({ "part": p.part, "kind": p.kind.name(), "heldout_rms_over_noise": channels })
        })
        .collect()
}

/// The terms discovered beyond the vocabulary that the final model carries (measurement.md,
/// "Version 3"): balance, form, what it does in words, coefficients with units and intervals,
/// share of the nominal residual, held-out gain.
fn discovered(d: &Diagnosis) -> Vec<Value> {
    let Some(disc) = d.carried_discovery() else {
        return vec![];
    };
    let values = disc.fit.parameter_values();
    let value_of = |i: usize| values.iter().find(|v| v.0 == i);
    disc.described()
        .into_iter()
        .map(|(term, slot, description)| {
            let mut coefficients = Map::new();
            for i in [slot + 1, slot + 2, slot + 3] {
                if let Some((_, v, (lo, hi))) = value_of(i) {
                    let info = parameter_info(i);
                    coefficients.insert(info.name.into(), json!({ "value": v, "ci95": [lo, hi], "unit": info.unit }));
                }
            }
            let without = disc.without.iter().find(|w| w.0 == term).map(|w| &w.1);
            let held = |f: &Fitted| f.held.channel_ms("position").sqrt();
            json!({
                "balance": term.balance.name(),
                "form": crate::diagnose::evidence::terms::form_name(&term),
                "form_code": term.form.code(),
                "description": description,
                "coefficients": coefficients,
                "explains_percent": without.map(|w| compare::explains_percent(&d.nominal_fit, &disc.fit)
                    - compare::explains_percent(&d.nominal_fit, w)),
                "heldout_gain": without.map(|w| held(w) / held(&disc.fit).max(1e-12)),
                "acts_alike_here": acts_alike(disc, term),
            })
        })
        .collect()
}

/// The terms dropped for acting like `term` on this recording, each with the test that would
/// tell them apart.
fn acts_alike(
    disc: &crate::diagnose::search::discover::Discovery,
    term: crate::diagnose::evidence::terms::TermForm,
) -> Value {
    use crate::diagnose::evidence::terms::form_name;
    disc.alike
        .iter()
        .filter(|(kept, _)| *kept == term)
        .map(|(_, dropped)| {
            let (k, d) = (form_name(&term), form_name(dropped));
            json!({
                "balance": dropped.balance.name(),
                "form": d,
                "why": format!("on this recording {k} and {d} move the prediction alike (|cos| > {}): one coefficient for both, the simpler form kept", crate::diagnose::search::discover::ALIKE),
                "tells_apart": format!("a test in which {k} and {d} differ (the two signals apart in sign or shape)"),
            })
        })
        .collect()
}

fn still_missing(d: &Diagnosis) -> Value {
    let (channel, ratio) = d.still_missing;
    let position = d.final_fit.window.channel_ms("position").sqrt();
    json!({ "position_rms_over_noise": position, "worst_channel": channel, "worst_over_noise": ratio,
            "visible": ratio > compare::UNEXPLAINED_RATIO })
}

fn quality_json(q: &DataQuality) -> Value {
    json!({ "rows": q.rows, "missing": q.missing, "outliers": q.outlier_count(),
            "outliers_by_channel": q.outliers.iter().map(|(c, n)| (c.to_string(), json!(n))).collect::<Map<_, _>>(),
            "outlier_method": OUTLIER_METHOD,
            "gaps": q.gaps.iter().map(|g| json!([g.0, g.1])).collect::<Vec<_>>(),
            "rate_hz": q.rate_hz, "time_jitter_s": q.time_jitter_s,
            "start_from_first_row": q.start_from_first_row, "left_out_at_start_s": q.left_out_at_start_s })
}

/// The first recording's data quality (the fields of measurement.md) and, when several were
/// diagnosed together, every recording's under `by_recording`.
fn data_quality(d: &Diagnosis) -> Value {
    let mut first = quality_json(&d.recordings[0].quality);
    if d.recordings.len() > 1 {
        first["by_recording"] = d
            .recordings
            .iter()
            .map(|r| {
                let mut q = quality_json(&r.quality);
                q["recording"] = json!(r.name);
                q
            })
            .collect();
    }
    first
}

fn next_test_json(d: &Diagnosis) -> Value {
    match &d.next_test {
        None => Value::Null,
        Some(t) => json!({
            "separates": t.separates, "input_csv": "next_test.csv",
            "mode": t.excitation.mode.name(),
            "excitation": t.excitation.name, "duration_s": crate::diagnose::decision::next_test::TEST_S,
            "channels": t.channels, "predicted_difference_noise_ratio": t.predicted_difference_noise_ratio,
            "tried": t.tried.iter().map(|(n, r, ok)| json!({"excitation": n, "predicted_difference_noise_ratio": r, "within_limits": ok})).collect::<Vec<_>>() }),
    }
}

/// The fitted effect parameters of the final model (and `supply.model` when droop is named).
pub fn fitted_parameters(d: &Diagnosis, uncertain: &[usize]) -> Map<String, Value> {
    let mut fitted = if d.named.is_empty() {
        Map::new()
    } else {
        parameters_map(&d.final_fit, false, uncertain)
    };
    if d.named
        .contains(&crate::effects::Effect::SupplyPressureDroop)
    {
        fitted.insert("supply.model".into(), json!(1.0));
    }
    fitted
}

pub fn report_json(d: &Diagnosis, rec: &Recording) -> Value {
    let uncertain: Vec<usize> = rec
        .uncertain
        .iter()
        .filter_map(|u| crate::model::params::variable_by_name(&u.0).map(|v| v.index))
        .collect();
    let sel = &d.selection;
    let alternatives: Vec<Value> = sel
        .alternatives
        .iter()
        .map(|a| json!({ "effect": a.label, "probability": rules::probability_of(&sel.probabilities, &a.label),
                         "separated_by": a.separated_by }))
        .collect();
    let suspects: Vec<Value> = d
        .suspects
        .iter()
        .filter(|s| s.listed())
        .map(|s| {
            let mut v = json!({ "name": parameter_info(s.index).name, "stated": s.stated, "would_be": s.would_be,
                                "explains_percent": s.explains_percent, "unit": parameter_info(s.index).unit });
            if let Some(part) = hardware_part(s) {
                v["hardware"] = json!(part);
            }
            v
        })
        .collect();
    let windows: Vec<Value> = d
        .windows
        .iter()
        .map(|w| json!({ "t_start": w.t_start, "t_end": w.t_end, "regime": w.regime, "position_rms": w.position_rms }))
        .collect();
    let mut report = json!({
        "format": "hydrowave-diagnosis/3",
        "recording": d.recording,
        "recordings": d.recordings.iter().map(|r| json!({ "recording": r.name, "rows": r.rows,
            "baseline": { "position_rms": r.baseline.position_rms, "fit_percent": r.baseline.fit_percent },
            "final": { "position_rms": r.final_metrics.position_rms, "fit_percent": r.final_metrics.fit_percent } })).collect::<Vec<_>>(),
        "verdict": sel.verdict.name(),
        "reason": sel.reason,
        "named_effects": d.named.iter().map(|e| e.name()).collect::<Vec<_>>(),
        "fitted_parameters": fitted_parameters(d, &uncertain),
        "calibrated_parameters": parameters_map(&d.final_fit, true, &uncertain),
        "undetermined_parameters": undetermined(d),
        "parameter_uncertainty": uncertainty(&d.final_fit, &uncertain),
        "bounds_reached": bounds_reached(d, &uncertain),
        "declared_values_at_bound": held_at_stated(d),
        "leave_one_out": leave_one_out(d),
        "still_missing": still_missing(d),
        "discovered": discovered(d),
        "discovered_largest_alikeness": d.carried_discovery().and_then(|x| x.largest_alikeness),
        "probability_notes": standing_notes(d),
        "parameter_uncertainty_method": fit::INTERVAL_METHOD,
        "alternatives": alternatives,
        "probabilities": sel.probabilities.iter().map(|w| (w.label.clone(), json!(w.probability))).collect::<Map<_, _>>(),
        "suspect_parameters": suspects,
        "next_test": next_test_json(d),
        "after_correction": d.selection.after_correction.as_ref().map(|f| json!({
            "named_effects": f.hypothesis.effects().iter().map(|e| e.name()).collect::<Vec<_>>(),
            "parameters": parameters_map(f, false, &uncertain) })),
        "data_quality": data_quality(d),
        "findings": d.findings.iter().map(|f| json!({ "kind": f.kind, "recording": f.recording, "text": f.text,
            "measured": f.measured, "expected": f.expected, "suspect": f.suspect })).collect::<Vec<_>>(),
        "baseline": { "position_rms": d.baseline.position_rms, "fit_percent": d.baseline.fit_percent },
        "final": { "position_rms": d.final_metrics.position_rms, "fit_percent": d.final_metrics.fit_percent },
        "windows": windows,
        "criterion": "BIC",
        "heldout": format!("rows {}-{} (the last third of the analysed rows)", d.heldout_rows.start + 1, d.heldout_rows.end),
        "candidates": candidates(d, rec, &uncertain),
        "unexplained": d.unexplained,
        "noise": { "position_std": d.position_noise, "nominal_residual_over_noise": d.noise_ratio },
        "thresholds": { "none_below_noise_ratio": compare::NONE_RATIO, "unexplained_above_noise_ratio": compare::UNEXPLAINED_RATIO,
                        "bic_margin": compare::BIC_MARGIN, "heldout_gain": compare::HELDOUT_GAIN,
                        "separation_noise_ratio": compare::SEPARATION, "close_odds": rules::CLOSE_ODDS,
                        "other_floor_noise_ratio": rules::OTHER_FLOOR },
        "calibrated_fmu": "HydroWave.fmu",
        "fmu_changed": d.changes_model()
    });
    // Beside the macro: one more field there passes its recursion limit.
    report["parts"] = json!(parts(d));
    report
}

/// Every n-th row, so that a plot of a long recording keeps its shape without millions of points.
fn decimate(len: usize) -> Vec<usize> {
    let step = (len / 4000).max(1);
    (0..len).step_by(step).collect()
}

fn plots(rec: &Recording, d: &Diagnosis, dir: &Path) -> Result<(), FileError> {
    let t: Vec<f64> = rec.time.iter().map(|x| x - rec.time[0]).collect();
    let meas = rec.channel("position").unwrap_or(&[]);
    let overview = position_panels(meas, d, &decimate(t.len()));
    plot_panels(
        &dir.join("overview.png"),
        &format!("{}: measured, nominal and final model", d.recording),
        &decimate(t.len()).iter().map(|&k| t[k]).collect::<Vec<_>>(),
        &overview,
    )?;
    let (a, b) = d
        .windows
        .first()
        .map(|w| (w.t_start, w.t_end))
        .unwrap_or((0.0, t.last().copied().unwrap_or(1.0).min(1.0)));
    let pad = 0.5 * (b - a).max(0.1);
    let idx: Vec<usize> = (0..t.len())
        .filter(|&k| t[k] >= a - pad && t[k] <= b + pad)
        .collect();
    plot_panels(
        &dir.join("worst_window.png"),
        &format!("{}: the worst window, {:.2}-{:.2} s", d.recording, a, b),
        &idx.iter().map(|&k| t[k]).collect::<Vec<_>>(),
        &position_panels(meas, d, &idx),
    )?;
    if let Some(nt) = &d.next_test {
        let mm = |v: &[f64]| v.iter().map(|x| x * 1e3).collect::<Vec<_>>();
        let drive_label = match nt.excitation.mode {
            crate::recording::Mode::OpenLoop => "command [V]",
            crate::recording::Mode::ClosedLoop => "reference [mm]",
        };
        let drive = match nt.excitation.mode {
            crate::recording::Mode::OpenLoop => nt.excitation.drive.clone(),
            crate::recording::Mode::ClosedLoop => mm(&nt.excitation.drive),
        };
        // Only the inputs the test moves (a hold under load keeps the valve command at zero).
        let mut panels = vec![];
        if drive.iter().any(|v| *v != 0.0) {
            panels.push(Panel {
                y_label: drive_label,
                series: vec![Line::new("input", drive, BLACK)],
            });
        }
        if nt.excitation.pto_force.iter().any(|f| *f != 0.0) {
            panels.push(Panel {
                y_label: "PTO load [N]",
                series: vec![Line::new(
                    "pto_force",
                    nt.excitation.pto_force.clone(),
                    BLACK,
                )],
            });
        }
        panels.push(Panel {
            y_label: "position [mm]",
            series: vec![
                Line::new(nt.separates[0].as_str(), mm(&nt.predicted[0]), BLUE),
                Line::new(nt.separates[1].as_str(), mm(&nt.predicted[1]), RED),
            ],
        });
        plot_panels(
            &dir.join("next_test.png"),
            &format!("next test: {}", nt.excitation.name),
            &nt.excitation.time,
            &panels,
        )?;
    }
    Ok(())
}

/// The measurement's colour: light, drawn wide under the model lines (they stay readable on it).
const MEASURED: plotters::style::RGBColor = plotters::style::RGBColor(160, 160, 160);

fn position_panels<'a>(meas: &[f64], d: &Diagnosis, idx: &[usize]) -> Vec<Panel<'a>> {
    let pick = |v: &[f64], scale: f64| idx.iter().map(|&k| v[k] * scale).collect::<Vec<_>>();
    let res = |model: &[f64]| {
        idx.iter()
            .map(|&k| (meas[k] - model[k]) * 1e3)
            .collect::<Vec<_>>()
    };
    // A final model that is the nominal one is one line, labelled so.
    if d.final_fit.hypothesis == d.nominal_fit.hypothesis {
        return vec![
            Panel {
                y_label: "position [mm]",
                series: vec![
                    Line::beneath("measured", pick(meas, 1e3), MEASURED),
                    Line::new("nominal = final", pick(&d.nominal.position, 1e3), RED),
                ],
            },
            Panel {
                y_label: "residual [mm]",
                series: vec![Line::new("nominal = final", res(&d.nominal.position), RED)],
            },
        ];
    }
    vec![
        Panel {
            y_label: "position [mm]",
            series: vec![
                Line::beneath("measured", pick(meas, 1e3), MEASURED),
                Line::new("nominal", pick(&d.nominal.position, 1e3), RED),
                Line::new("final", pick(&d.corrected.position, 1e3), BLUE),
            ],
        },
        Panel {
            y_label: "residual [mm]",
            series: vec![
                Line::new("nominal", res(&d.nominal.position), RED),
                Line::new("final", res(&d.corrected.position), BLUE),
            ],
        },
    ]
}

/// Writes OUT atomically: a scratch folder beside it, renamed into place when complete.
pub fn write(
    rec: &Recording,
    d: &Diagnosis,
    out: &Path,
    library: &Path,
    elapsed_s: f64,
) -> Result<(), FileError> {
    let parent = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    crate::files::create_dir(parent)?;
    let name = out
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let scratch = parent.join(format!(".{name}.partial-{}", std::process::id()));
    if scratch.exists() {
        std::fs::remove_dir_all(&scratch).map_err(FileError::io(&scratch))?;
    }
    let result = write_all(rec, d, &scratch, library, elapsed_s);
    if let Err(e) = result {
        // The scratch folder is ours; failing to remove it must not hide the first error.
        std::fs::remove_dir_all(&scratch).ok();
        return Err(e);
    }
    if out.exists() {
        std::fs::remove_dir_all(out).map_err(FileError::io(out))?;
    }
    std::fs::rename(&scratch, out).map_err(FileError::io(out))
}

fn write_all(
    rec: &Recording,
    d: &Diagnosis,
    dir: &Path,
    library: &Path,
    elapsed_s: f64,
) -> Result<(), FileError> {
    crate::files::create_dir(dir)?;
    let report = report_json(d, rec);
    let json = serde_json::to_string_pretty(&report)
        .map_err(|e| FileError::Content(format!("report.json: {e}")))?;
    let write = |file: &str, text: &str| {
        let path = dir.join(file);
        std::fs::write(&path, text).map_err(FileError::io(&path))
    };
    write("report.json", &json)?;
    let learned = serde_json::to_string_pretty(&super::validate::learned_json(d, rec))
        .map_err(|e| FileError::Content(format!("{}: {e}", super::validate::LEARNED_FILE)))?;
    write(super::validate::LEARNED_FILE, &learned)?;
    plots(rec, d, dir)?;
    if let Some(t) = &d.next_test {
        crate::diagnose::decision::next_test::write_csv(t, &dir.join("next_test.csv"))?;
    }
    write(
        "report.md",
        &crate::diagnose::output::html::markdown(d, &report, elapsed_s),
    )?;
    write(
        "report.html",
        &crate::diagnose::output::html::html(d, &report, dir, elapsed_s)?,
    )?;
    let starts: Vec<(String, f64)> = crate::model::params::VARIABLES
        .iter()
        .filter(|v| v.causality == crate::model::params::Causality::Parameter)
        .filter(|v| d.final_fit.params.get(v.index) != v.start)
        .map(|v| (v.name.to_string(), d.final_fit.params.get(v.index)))
        .collect();
    crate::package::write_fmu(&dir.join("HydroWave.fmu"), library, &starts)
}

/// What a hardware suspect stands for: the part the sidecar lacks, where it would sit.
fn hardware_part(s: &crate::diagnose::search::select::Suspect) -> Option<String> {
    use crate::model::params::param;
    match s.index {
        param::VALVE_COMPENSATOR_MARGIN => Some("a pressure compensator on the valve".into()),
        param::COUNTERBALANCE_CRACKING_PRESSURE => {
            let line = if s.fit.params.get(param::COUNTERBALANCE_LINE) == 1.0 {
                "A"
            } else {
                "B"
            };
            Some(format!("a counterbalance valve in line {line}"))
        }
        _ => None,
    }
}
