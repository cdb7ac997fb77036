//! The human-readable reports: report.html (one self-contained page, plots embedded, read first
//! by the engineer) and report.md, both drawn from the same report.json values.

use crate::diagnose::decision::verdict::Verdict;
use crate::diagnose::Diagnosis;
use crate::files::FileError;
use base64::Engine as _;
use serde_json::Value;
use std::path::Path;

fn line(s: &mut String, text: &str) {
    s.push_str(text);
    s.push('\n');
}

/// The verdict in one sentence, with what to do next.
pub fn headline(d: &Diagnosis) -> String {
    let s = &d.selection;
    let found: Vec<String> = d
        .carried_discovery()
        .map(|x| x.described().into_iter().map(|t| t.2).collect())
        .unwrap_or_default();
    let discovered = !found.is_empty();
    let stated_leads = s
        .probabilities
        .first()
        .is_some_and(|w| w.kind == crate::diagnose::decision::rules::Kind::Stated);
    let found = found.join("; ");
    let carries = carries(d, &found);
    let todo = match s.verdict {
        Verdict::Named | Verdict::None => carries,
        Verdict::Ambiguous => format!(
            "Run the next test (next_test.csv) on the rig and diagnose both recordings together. {carries}"
        ),
        Verdict::Inconclusive => format!(
            "Run the stronger test (next_test.csv) and diagnose both recordings together. {carries}"
        ),
        Verdict::Unexplained if stated_leads => {
            format!("Check the suspect stated values first. {carries}")
        }
        Verdict::Unexplained if discovered => {
            format!("{carries} No effect of the vocabulary is named.")
        }
        Verdict::Unexplained => {
            format!("No term of the correction library explains it either. {carries}")
        }
    };
    format!("{}: {}. {todo}", s.verdict.name(), s.reason)
}

/// What the final model (the FMU written beside the report) carries, in one sentence: the one
/// place the headline says it, whatever the verdict.
fn carries(d: &Diagnosis, found: &str) -> String {
    if !d.changes_model() {
        return "The FMU is left at the nominal model.".into();
    }
    // Discovered terms (balance:form) are said through `found`; effects and corrected values here.
    let label = crate::diagnose::evidence::hypothesis::readable_label(&d.final_fit.label());
    let effects = label
        .split(" + ")
        .filter(|part| !part.contains(':') && *part != "none")
        .collect::<Vec<_>>()
        .join(" + ");
    match (effects.is_empty(), found.is_empty()) {
        (false, true) => format!("The final model (HydroWave.fmu) carries {effects}."),
        (true, false) => format!(
            "The final model (HydroWave.fmu) carries, found beyond the vocabulary: {found}."
        ),
        (false, false) => format!(
            "The final model (HydroWave.fmu) carries {effects} and, found beyond the vocabulary: {found}."
        ),
        (true, true) => "The final model (HydroWave.fmu) carries the calibrated values.".into(),
    }
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// A report value in engineering form with its unit.
fn eng(v: &Value, unit: &str) -> String {
    v.as_f64()
        .map(|x| crate::units::engineering(x, unit))
        .unwrap_or_default()
}

/// Rows of (name, value, 95 % interval) of the final model's parameters, in engineering form.
fn parameter_rows(report: &Value) -> Vec<[String; 3]> {
    let fitted = report["fitted_parameters"]
        .as_object()
        .cloned()
        .unwrap_or_default();
    let calibrated = report["calibrated_parameters"]
        .as_object()
        .cloned()
        .unwrap_or_default();
    fitted
        .iter()
        .chain(calibrated.iter())
        .map(|(k, v)| {
            let unit = crate::model::params::variable_by_name(k).map_or("", |v| v.unit);
            let u = &report["parameter_uncertainty"][k];
            let at_bound = report["bounds_reached"]
                .as_array()
                .is_some_and(|b| b.iter().any(|x| x["name"].as_str() == Some(k.as_str())));
            let ci = match u["ci95"].as_array() {
                Some(a) if a.len() == 2 => format!("{} to {}", eng(&a[0], unit), eng(&a[1], unit)),
                _ if at_bound => "none: at the bound of its range".into(),
                // supply.model: the switch the effect turns on, not a fitted value.
                _ => "none: the structure the effect switches on, not fitted".into(),
            };
            [k.clone(), eng(v, unit), ci]
        })
        .chain(undetermined_rows(report))
        .collect()
}

/// The declared values the data leaves undetermined: the stated value they are held at, and the
/// range the data does not decide within.
fn undetermined_rows(report: &Value) -> Vec<[String; 3]> {
    let each = report["undetermined_parameters"].as_array().cloned();
    each.unwrap_or_default()
        .iter()
        .map(|u| {
            let unit = u["unit"].as_str().unwrap_or("");
            [
                u["name"].as_str().unwrap_or("").to_string(),
                format!(
                    "undetermined (held at the stated {})",
                    eng(&u["held_at"], unit)
                ),
                format!(
                    "the data does not decide within its range {} to {}",
                    eng(&u["range"][0], unit),
                    eng(&u["range"][1], unit)
                ),
            ]
        })
        .collect()
}

fn table(head: &[&str], rows: &[Vec<String>]) -> String {
    let mut s = String::from("<table><tr>");
    for h in head {
        s.push_str(&format!("<th>{}</th>", esc(h)));
    }
    s.push_str("</tr>");
    for r in rows {
        s.push_str("<tr>");
        for c in r {
            s.push_str(&format!("<td>{}</td>", esc(c)));
        }
        s.push_str("</tr>");
    }
    s.push_str("</table>");
    s
}

fn image(dir: &Path, file: &str, alt: &str) -> Result<String, FileError> {
    let path = dir.join(file);
    if !path.exists() {
        return Ok(String::new());
    }
    let bytes = std::fs::read(&path).map_err(FileError::io(&path))?;
    let b64 = base64::engine::general_purpose::STANDARD.encode(bytes);
    Ok(format!(
        "<figure><img alt=\"{}\" src=\"data:image/png;base64,{b64}\"><figcaption>{}</figcaption></figure>",
        esc(alt),
        esc(alt)
    ))
}

/// Below this a hypothesis is not worth a row of its own: the rest share one.
const SMALL_PROBABILITY: f64 = 0.001;

/// The probability space as rows, most probable first. A discovered model refines `other` (its
/// weight is other's), so it is said there; the hypotheses below `SMALL_PROBABILITY` share a row.
fn probability_rows(report: &Value) -> Vec<Vec<String>> {
    let note = |k: &str| {
        report["probability_notes"][k]
            .as_str()
            .unwrap_or("")
            .to_string()
    };
    let discovered = report["discovered"]
        .as_array()
        .is_some_and(|a| !a.is_empty());
    let mut p: Vec<(String, f64)> = report["probabilities"]
        .as_object()
        .into_iter()
        .flatten()
        .map(|(k, v)| (k.clone(), v.as_f64().unwrap_or(0.0)))
        .filter(|(k, _)| !note(k).starts_with("discovered"))
        .collect();
    p.sort_by(|a, b| b.1.total_cmp(&a.1));
    let (big, small): (Vec<_>, Vec<_>) = p.into_iter().partition(|x| x.1 >= SMALL_PROBABILITY);
    let mut rows: Vec<Vec<String>> = big
        .into_iter()
        .map(|(k, v)| {
            let mut n = note(&k);
            if k == "other" && discovered {
                n = "outside the vocabulary: its form, found in the correction library, is under \"Found beyond the vocabulary\"".into();
            }
            vec![crate::diagnose::evidence::hypothesis::readable_label(&k), format!("{v:.3}"), n]
        })
        .collect();
    if !small.is_empty() {
        let names: Vec<String> = small
            .iter()
            .map(|x| crate::diagnose::evidence::hypothesis::readable_label(&x.0))
            .collect();
        rows.push(vec![
            format!("{} more: {}", small.len(), names.join(", ")),
            format!("< {SMALL_PROBABILITY}"),
            "each; report.json has every value and why its weight counts elsewhere".into(),
        ]);
    }
    rows
}

/// Rows of the discovered terms: balance, what it does, its coefficients, share, held-out gain.
fn discovered_rows(report: &Value) -> Vec<Vec<String>> {
    report["discovered"]
        .as_array()
        .into_iter()
        .flatten()
        .map(|t| {
            let coefficients: Vec<String> = t["coefficients"]
                .as_object()
                .into_iter()
                .flatten()
                .map(|(name, c)| {
                    let unit = c["unit"].as_str().unwrap_or("");
                    let ci = c["ci95"]
                        .as_array()
                        .filter(|a| a.len() == 2)
                        .map(|a| format!(" (95 %: {} to {})", eng(&a[0], unit), eng(&a[1], unit)))
                        .unwrap_or_default();
                    format!("{name} = {}{ci}", eng(&c["value"], unit))
                })
                .collect();
            vec![
                t["balance"].as_str().unwrap_or("").into(),
                t["description"].as_str().unwrap_or("").into(),
                coefficients.join("; "),
                format!("{:.0} %", t["explains_percent"].as_f64().unwrap_or(0.0)),
                format!("{:.1} x", t["heldout_gain"].as_f64().unwrap_or(0.0)),
            ]
        })
        .collect()
}

fn regime_rows(d: &Diagnosis) -> Vec<Vec<String>> {
    d.regimes_before
        .iter()
        .map(|(r, before, n)| {
            let after = d
                .regimes_after
                .iter()
                .find(|x| x.0 == *r)
                .map(|x| x.1)
                .unwrap_or(f64::NAN);
            vec![
                r.to_string(),
                n.to_string(),
                format!("{:.4}", before * 1e3),
                format!("{:.4}", after * 1e3),
            ]
        })
        .collect()
}

fn suspect_rows(report: &Value) -> Vec<Vec<String>> {
    report["suspect_parameters"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|s| {
                    let unit = s["unit"].as_str().unwrap_or("");
                    let mut row = vec![
                        s["name"].as_str().unwrap_or("").to_string(),
                        eng(&s["stated"], unit),
                        eng(&s["would_be"], unit),
                        format!("{:.0}", s["explains_percent"].as_f64().unwrap_or(0.0)),
                    ];
                    row.extend(s["hardware"].as_str().map(str::to_string));
                    row
                })
                .collect()
        })
        .unwrap_or_default()
}

const STYLE: &str = "body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}\
h1{font-size:1.5em}.verdict{font-size:1.25em;padding:.8em;border-left:6px solid #2a6;background:#f3faf5}\
.verdict.warn{border-color:#d80;background:#fdf7ec}table{border-collapse:collapse;margin:.5em 0 1.5em}\
td,th{border:1px solid #ccc;padding:.3em .6em;text-align:left}th{background:#eee}img{max-width:100%}\
figure{margin:1em 0}figcaption{color:#555;font-size:.9em}";

/// The summary under the verdict: what the models leave, what remains.
fn summary(d: &Diagnosis, report: &Value, elapsed_s: f64) -> String {
    let mm = |m: f64| crate::units::engineering(m, "m");
    let still = &report["still_missing"];
    let left = if still["visible"].as_bool().unwrap_or(false) {
        format!(
            " The final model still leaves {:.1} x noise in {}.",
            still["worst_over_noise"].as_f64().unwrap_or(0.0),
            still["worst_channel"].as_str().unwrap_or("")
        )
    } else {
        String::new()
    };
    format!("<p>Position RMS{} {} (nominal) &rarr; {} (final); position noise {}; nominal residual {:.1} x noise (worst channel).{} {} rows, {} simulations, {:.1} s.</p>",
        d.figures_of(), mm(d.baseline.position_rms), mm(d.final_metrics.position_rms), mm(d.position_noise), d.noise_ratio,
        esc(&left), d.recordings.iter().map(|r| r.rows).sum::<usize>(), d.simulations, elapsed_s)
        + &recordings_table(d)
        + &parts_table(d)
}

/// Each recording of a joint diagnosis: its rows, and the position RMS before and after.
fn recording_rows(d: &Diagnosis) -> Vec<Vec<String>> {
    let mm = |m: f64| crate::units::engineering(m, "m");
    d.recordings
        .iter()
        .map(|r| {
            vec![
                r.name.clone(),
                r.rows.to_string(),
                mm(r.baseline.position_rms),
                mm(r.final_metrics.position_rms),
            ]
        })
        .collect()
}

const RECORDING_HEAD: [&str; 4] = ["recording", "rows", "position RMS, nominal", "final"];

fn recordings_table(d: &Diagnosis) -> String {
    if d.recordings.len() < 2 {
        return String::new();
    }
    let mut html = table(&RECORDING_HEAD, &recording_rows(d));
    if !d.leave_one_out.is_empty() {
        html += "<p>Each recording predicted by the final model fitted on the others only \
                 (leave one recording out), against its stated values:</p>";
        html += &table(&LEFT_OUT_HEAD, &left_out_rows(d));
    }
    html
}

/// What each part of the final model is worth on the held-out rows.
fn parts_table(d: &Diagnosis) -> String {
    if d.parts.is_empty() {
        return String::new();
    }
    let intro = "<p>Each part of the final model taken out: the held-out rows' RMS of measured \
                 minus model per channel, in noise units, with the part -> without it.</p>";
    let head = parts_head(d);
    let head: Vec<&str> = head.iter().map(String::as_str).collect();
    format!("{intro}{}", table(&head, &part_rows(d)))
}

const LEFT_OUT_HEAD: [&str; 5] = [
    "left out",
    "channel",
    "noise",
    "RMS, stated values",
    "fitted on the others",
];

/// One row per left-out recording and measured channel, in the channel's unit.
pub fn left_out_rows(d: &Diagnosis) -> Vec<Vec<String>> {
    d.leave_one_out
        .iter()
        .flat_map(|v| {
            v.channels.iter().map(|c| {
                let unit = crate::recording::format::channel_unit(c.channel);
                let show = |x: f64| crate::units::engineering(x, unit);
                vec![
                    v.recording.clone(),
                    c.channel.to_string(),
                    show(c.noise),
                    show(c.before_rms),
                    show(c.after_rms),
                ]
            })
        })
        .collect()
}

/// The head of the parts' table: part, kind, then each measured channel.
pub fn parts_head(d: &Diagnosis) -> Vec<String> {
    let mut head = vec!["part".to_string(), "kind".to_string()];
    if let Some(p) = d.parts.first() {
        head.extend(p.channels.iter().map(|c| c.0.to_string()));
    }
    head
}

/// One row per part of the final model: per measured channel, the held-out RMS over noise with
/// it -> without it.
pub fn part_rows(d: &Diagnosis) -> Vec<Vec<String>> {
    d.parts
        .iter()
        .map(|p| {
            let mut row = vec![p.part.clone(), p.kind.name().to_string()];
            row.extend(
                p.channels
                    .iter()
                    .map(|&(_, with, without)| format!("{with:.1} -> {without:.1}")),
            );
            row
        })
        .collect()
}

/// The findings of the data by itself, one line each with its recording.
fn finding_lines(report: &Value) -> Vec<String> {
    report["findings"]
        .as_array()
        .into_iter()
        .flatten()
        .map(|f| {
            format!(
                "{}: {}",
                f["recording"].as_str().unwrap_or(""),
                f["text"].as_str().unwrap_or("")
            )
        })
        .collect()
}

fn findings_section(report: &Value) -> String {
    let lines = finding_lines(report);
    if lines.is_empty() {
        return String::new();
    }
    let items: String = lines
        .iter()
        .map(|l| format!("<li>{}</li>", esc(l)))
        .collect();
    format!("<h2>What the data says by itself</h2><p>Checks of the measured channels against balances every rig obeys, before any fit:</p><ul>{items}</ul>")
}

/// How sure: the probability space with the notes on moved weight, and the alternatives.
fn how_sure(report: &Value) -> String {
    let mut s = String::from("<h2>How sure</h2>");
    s.push_str(&table(
        &["hypothesis", "probability", "note"],
        &probability_rows(report),
    ));
    if let Some(alts) = report["alternatives"].as_array().filter(|a| !a.is_empty()) {
        let rows: Vec<Vec<String>> = alts
            .iter()
            .map(|a| {
                vec![
                    a["effect"].as_str().unwrap_or("").into(),
                    format!("{:.3}", a["probability"].as_f64().unwrap_or(0.0)),
                    a["separated_by"].as_str().unwrap_or("").into(),
                ]
            })
            .collect();
        s.push_str("<h2>Alternatives</h2>");
        s.push_str(&table(
            &["hypothesis", "probability", "what separates it"],
            &rows,
        ));
    }
    s
}

/// The model: discovered terms, fitted values with intervals, bounds reached, suspects.
fn model_sections(report: &Value) -> String {
    let mut s = String::new();
    let found = discovered_rows(report);
    if !found.is_empty() {
        s.push_str("<h2>Found beyond the vocabulary</h2><p>Terms of the correction library that pass the evidence rules of an effect; the final model and HydroWave.fmu carry them as <code>correction.*</code> parameters.</p>");
        s.push_str(&table(
            &[
                "balance",
                "what it does",
                "coefficients",
                "share of the residual",
                "held-out gain",
            ],
            &found,
        ));
    }
    let params: Vec<Vec<String>> = parameter_rows(report)
        .into_iter()
        .map(|r| r.to_vec())
        .collect();
    if !params.is_empty() {
        s.push_str("<h2>Fitted values (95 % intervals)</h2>");
        s.push_str(&table(&["parameter", "value", "95 % interval"], &params));
        s.push_str(&format!(
            "<p>Intervals: {}.</p>",
            esc(crate::diagnose::evidence::fit::INTERVAL_METHOD)
        ));
    }
    for b in report["bounds_reached"].as_array().into_iter().flatten() {
        s.push_str(&format!(
            "<p class=\"warn\">{} ended at the {} bound of its range: the range or the model is wrong.</p>",
            esc(b["name"].as_str().unwrap_or("")),
            esc(b["bound"].as_str().unwrap_or(""))
        ));
    }
    for b in report["declared_values_at_bound"]
        .as_array()
        .into_iter()
        .flatten()
    {
        s.push_str(&format!(
            "<p class=\"warn\">{} went to the {} bound of its declared range in a fit: check that range (or what the model lacks); the final model and the FMU keep the stated {}.</p>",
            esc(b["name"].as_str().unwrap_or("")),
            esc(b["bound"].as_str().unwrap_or("")),
            b["held_at"]
                .as_f64()
                .map(|v| crate::units::engineering(v, b["unit"].as_str().unwrap_or("")))
                .unwrap_or_default()
        ));
    }
    // Hardware the sidecar lacks has no stated value: its cell says which part is missing.
    let suspects: Vec<Vec<String>> = suspect_rows(report)
        .into_iter()
        .map(|mut r| {
            if let Some(part) = r.get(4).cloned() {
                r[1] = format!("none stated: {part}");
                r.truncate(4);
            }
            r
        })
        .collect();
    if !suspects.is_empty() {
        s.push_str("<h2>Stated values to check</h2>");
        s.push_str(&table(
            &["parameter", "stated", "would be", "explains [%]"],
            &suspects,
        ));
    }
    s
}

/// Where the nominal model disagreed, what to do next, and the data quality.
fn where_and_next(d: &Diagnosis, report: &Value, dir: &Path) -> Result<String, FileError> {
    let mut s = String::from("<h2>Where the nominal model disagreed</h2>");
    s.push_str(&table(
        &["regime", "rows", "nominal RMS [mm]", "final RMS [mm]"],
        &regime_rows(d),
    ));
    s.push_str(&image(
        dir,
        "overview.png",
        "measured position, nominal and final model, residuals",
    )?);
    s.push_str(&image(
        dir,
        "worst_window.png",
        "the window where the nominal model stands out most",
    )?);
    if let Some(t) = &d.next_test {
        s.push_str(&format!("<h2>What to do next</h2><p>Play <code>next_test.csv</code> ({}, {} s) on the rig, record {}, then run <code>hydrowave diagnose {} NEXT.csv --out OUT</code>. Predicted difference between {} and {}: {:.1} x noise.</p>",
            esc(&t.excitation.name), crate::diagnose::decision::next_test::TEST_S, esc(&t.channels.join(", ")), esc(&d.recording),
            esc(&t.separates[0]), esc(&t.separates[1]), t.predicted_difference_noise_ratio));
        s.push_str(&image(
            dir,
            "next_test.png",
            "the next test and what each hypothesis predicts",
        )?);
    }
    s.push_str("<h2>Data quality</h2>");
    let q = &report["data_quality"];
    match q["by_recording"].as_array() {
        Some(each) => {
            for r in each {
                s.push_str(&format!(
                    "<p><b>{}</b>: {}</p>",
                    esc(r["recording"].as_str().unwrap_or("")),
                    quality_sentence(r)
                ));
                s.push_str(&start_sentence(r));
            }
        }
        None => {
            s.push_str(&format!("<p>{}</p>", quality_sentence(q)));
            s.push_str(&start_sentence(q));
        }
    }
    Ok(s)
}

/// One recording's data quality in a sentence.
fn quality_sentence(q: &Value) -> String {
    format!(
        "{} rows at {:.1} Hz (jitter {}), {} empty cells, {} outliers set aside, {} gaps.",
        q["rows"],
        q["rate_hz"].as_f64().unwrap_or(0.0),
        eng(&q["time_jitter_s"], "s"),
        q["missing"],
        q["outliers"],
        q["gaps"].as_array().map(|g| g.len()).unwrap_or(0)
    )
}

/// What the replay took from the log's first rows, where the sidecar stated no initial values.
fn start_sentence(q: &Value) -> String {
    let from_row: Vec<&str> = q["start_from_first_row"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|v| v.as_str())
        .collect();
    let mut s = String::new();
    if !from_row.is_empty() {
        s.push_str(&format!(
            "<p>The sidecar states no initial values: the replay starts from the first row's ({}).",
            esc(&from_row.join(", "))
        ));
        let left = q["left_out_at_start_s"].as_f64().unwrap_or(0.0);
        if left > 0.0 {
            s.push_str(&format!(" The rod is moving there under closed-loop control: the replay runs on ahead along the reference, fits the controller's integral at the first row to the recording, and leaves the first {} out of every comparison (the rig's controller still remembers a history the log does not show).", esc(&eng(&q["left_out_at_start_s"], "s"))));
        }
        s.push_str("</p>");
    }
    s
}

/// The self-contained page.
pub fn html(
    d: &Diagnosis,
    report: &Value,
    dir: &Path,
    elapsed_s: f64,
) -> Result<String, FileError> {
    let warn = if d.verdict() == Verdict::Named || d.verdict() == Verdict::None {
        ""
    } else {
        " warn"
    };
    let mut s = format!("<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>Diagnosis of {}</title><style>{STYLE}</style></head><body>", esc(&d.title()));
    s.push_str(&format!(
        "<h1>Diagnosis of {}</h1><p class=\"verdict{warn}\">{}</p>",
        esc(&d.title()),
        esc(&headline(d))
    ));
    s.push_str(&summary(d, report, elapsed_s));
    s.push_str(&findings_section(report));
    s.push_str(&how_sure(report));
    s.push_str(&model_sections(report));
    s.push_str(&where_and_next(d, report, dir)?);
    s.push_str("</body></html>\n");
    Ok(s)
}

/// A Markdown table of `rows` under `head`.
fn md_table(s: &mut String, head: &[&str], rows: &[Vec<String>]) {
    if rows.is_empty() {
        return;
    }
    line(s, &format!("\n| {} |", head.join(" | ")));
    line(s, &format!("|{}", "---|".repeat(head.len())));
    for r in rows {
        line(s, &format!("| {} |", r.join(" | ").replace('\n', " ")));
    }
}

/// The same content as Markdown, with the plots beside it.
pub fn markdown(d: &Diagnosis, report: &Value, elapsed_s: f64) -> String {
    let mut s = String::new();
    let mm = |m: f64| crate::units::engineering(m, "m");
    line(
        &mut s,
        &format!("# Diagnosis of {}\n\n**{}**\n", d.title(), headline(d)),
    );
    line(
        &mut s,
        &format!(
            "Position RMS{} {} -> {}; noise {}; {} simulations, {:.1} s.",
            d.figures_of(),
            mm(d.baseline.position_rms),
            mm(d.final_metrics.position_rms),
            mm(d.position_noise),
            d.simulations,
            elapsed_s
        ),
    );
    if d.recordings.len() > 1 {
        md_table(&mut s, &RECORDING_HEAD, &recording_rows(d));
    }
    if !d.leave_one_out.is_empty() {
        line(
            &mut s,
            "\nEach recording predicted by the final model fitted on the others only:",
        );
        md_table(&mut s, &LEFT_OUT_HEAD, &left_out_rows(d));
    }
    if !d.parts.is_empty() {
        line(
            &mut s,
            "\nEach part of the final model taken out (held-out RMS / noise, with it -> without):",
        );
        let head = parts_head(d);
        let head: Vec<&str> = head.iter().map(String::as_str).collect();
        md_table(&mut s, &head, &part_rows(d));
    }
    for f in finding_lines(report) {
        line(&mut s, &format!("\n- found in the data: {f}"));
    }
    md_table(
        &mut s,
        &["hypothesis", "probability", "note"],
        &probability_rows(report),
    );
    md_table(
        &mut s,
        &[
            "balance",
            "what it does",
            "coefficients",
            "share of the residual",
            "held-out gain",
        ],
        &discovered_rows(report),
    );
    let params: Vec<Vec<String>> = parameter_rows(report)
        .into_iter()
        .map(|r| r.to_vec())
        .collect();
    md_table(&mut s, &["parameter", "value", "95 % interval"], &params);
    for a in report["alternatives"].as_array().into_iter().flatten() {
        line(
            &mut s,
            &format!(
                "\n- alternative `{}`: {}",
                a["effect"].as_str().unwrap_or(""),
                a["separated_by"].as_str().unwrap_or("")
            ),
        );
    }
    for r in suspect_rows(report) {
        let said = match r.get(4) {
            Some(part) => format!(
                "\n- the sidecar states no such part, yet {part} explains {} % (`{}` = {})",
                r[3], r[0], r[2]
            ),
            None => format!(
                "\n- check stated `{}` = {} (would be {}, explains {} %)",
                r[0], r[1], r[2], r[3]
            ),
        };
        line(&mut s, &said);
    }
    line(
        &mut s,
        "\n![overview](overview.png)\n\n![worst window](worst_window.png)",
    );
    if d.next_test.is_some() {
        line(&mut s, "\n![next test](next_test.png)");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::parameter_rows;
    use serde_json::json;

    #[test]
    fn a_value_without_interval_is_at_a_bound_only_where_the_report_says_so() {
        let report = json!({
            "fitted_parameters": { "supply.pump_flow": 8.0e-5, "supply.model": 1.0 },
            "calibrated_parameters": { "load.mass": 18.75 },
            "parameter_uncertainty": { "supply.pump_flow": { "ci95": [7.9e-5, 8.1e-5] } },
            "bounds_reached": [ { "name": "load.mass", "bound": "lower" } ],
        });
        let rows = parameter_rows(&report);
        let ci = |name: &str| rows.iter().find(|r| r[0] == name).unwrap()[2].clone();
        assert_eq!(ci("supply.pump_flow"), "4.74 L/min to 4.86 L/min");
        assert!(ci("supply.model").contains("switches on, not fitted"));
        assert_eq!(ci("load.mass"), "none: at the bound of its range");
    }
}
