//! The human-readable reports: report.html (one self-contained page, plots embedded, read first
//! by the engineer) and report.md, both drawn from the same report.json values.

use super::select::Verdict;
use super::Diagnosis;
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
    let todo = match s.verdict {
        Verdict::Named => "The final model (HydroWave.fmu) carries the fitted effect.",
        Verdict::Ambiguous => {
            "Run the next test (next_test.csv) on the rig and diagnose both recordings together."
        }
        Verdict::Inconclusive => {
            "Run the stronger test (next_test.csv) and diagnose both recordings together."
        }
        Verdict::Unexplained => {
            "Check the suspect stated values first; the FMU is left at the nominal model."
        }
        Verdict::None => "No change to the model: the FMU is the nominal one.",
    };
    format!("{}: {}. {todo}", s.verdict.name(), s.reason)
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn num(v: &Value) -> String {
    v.as_f64().map(|x| format!("{x:.4e}")).unwrap_or_default()
}

/// Rows of (name, value, ci lo, ci hi, unit) of the final model's parameters.
fn parameter_rows(report: &Value) -> Vec<[String; 4]> {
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
            let u = &report["parameter_uncertainty"][k];
            let ci = match u["ci95"].as_array() {
                Some(a) if a.len() == 2 => format!("[{}, {}]", num(&a[0]), num(&a[1])),
                _ => "-".into(),
            };
            [
                k.clone(),
                num(v),
                ci,
                u["unit"].as_str().unwrap_or("").to_string(),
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

fn probability_rows(report: &Value) -> Vec<Vec<String>> {
    let mut p: Vec<(String, f64)> = report["probabilities"]
        .as_object()
        .map(|o| {
            o.iter()
                .map(|(k, v)| (k.clone(), v.as_f64().unwrap_or(0.0)))
                .collect()
        })
        .unwrap_or_default();
    p.sort_by(|a, b| b.1.total_cmp(&a.1));
    p.into_iter()
        .map(|(k, v)| vec![k, format!("{:.3}", v)])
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
                    vec![
                        s["name"].as_str().unwrap_or("").to_string(),
                        num(&s["stated"]),
                        num(&s["would_be"]),
                        s["unit"].as_str().unwrap_or("").to_string(),
                        format!("{:.0}", s["explains_percent"].as_f64().unwrap_or(0.0)),
                    ]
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

/// The self-contained page.
pub fn html(
    d: &Diagnosis,
    report: &Value,
    dir: &Path,
    elapsed_s: f64,
) -> Result<String, FileError> {
    let mut s = String::new();
    let warn = if d.verdict() == Verdict::Named || d.verdict() == Verdict::None {
        ""
    } else {
        " warn"
    };
    s.push_str(&format!("<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>Diagnosis of {}</title><style>{STYLE}</style></head><body>", esc(&d.recording)));
    s.push_str(&format!(
        "<h1>Diagnosis of {}</h1><p class=\"verdict{warn}\">{}</p>",
        esc(&d.recording),
        esc(&headline(d))
    ));
    s.push_str(&format!("<p>Position RMS {:.4} mm (nominal) &rarr; {:.4} mm (final); position noise {:.4} mm; nominal residual {:.2} x noise (worst channel). {} rows, {} simulations, {:.1} s.</p>",
        d.baseline.position_rms * 1e3, d.final_metrics.position_rms * 1e3, d.position_noise * 1e3, d.noise_ratio,
        d.recordings[0].rows, d.simulations, elapsed_s));
    s.push_str("<h2>How sure</h2>");
    s.push_str(&table(
        &["hypothesis", "probability"],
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
    let params: Vec<Vec<String>> = parameter_rows(report)
        .into_iter()
        .map(|r| r.to_vec())
        .collect();
    if !params.is_empty() {
        s.push_str("<h2>Fitted values (95 % intervals)</h2>");
        s.push_str(&table(
            &["parameter", "value", "95 % interval", "unit"],
            &params,
        ));
        s.push_str(&format!(
            "<p>Intervals: {}.</p>",
            esc(super::report::INTERVAL_METHOD)
        ));
    }
    let suspects = suspect_rows(report);
    if !suspects.is_empty() {
        s.push_str("<h2>Stated values to check</h2>");
        s.push_str(&table(
            &["parameter", "stated", "would be", "unit", "explains [%]"],
            &suspects,
        ));
    }
    s.push_str("<h2>Where the nominal model disagreed</h2>");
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
            esc(&t.excitation.name), super::next_test::TEST_S, esc(&t.channels.join(", ")), esc(&d.recording),
            esc(&t.separates[0]), esc(&t.separates[1]), t.predicted_difference_noise_ratio));
        s.push_str(&image(
            dir,
            "next_test.png",
            "the next test and what each hypothesis predicts",
        )?);
    }
    let q = &report["data_quality"];
    s.push_str(&format!("<h2>Data quality</h2><p>{} rows at {:.1} Hz (jitter {:.2e} s), {} empty cells, {} outliers set aside, {} gaps.</p>",
        q["rows"], q["rate_hz"].as_f64().unwrap_or(0.0), q["time_jitter_s"].as_f64().unwrap_or(0.0), q["missing"], q["outliers"],
        q["gaps"].as_array().map(|g| g.len()).unwrap_or(0)));
    s.push_str("</body></html>\n");
    Ok(s)
}

/// The same content as Markdown, with the plots beside it.
pub fn markdown(d: &Diagnosis, report: &Value, elapsed_s: f64) -> String {
    let mut s = String::new();
    line(
        &mut s,
        &format!("# Diagnosis of {}\n\n**{}**\n", d.recording, headline(d)),
    );
    line(
        &mut s,
        &format!(
            "Position RMS {:.4} mm -> {:.4} mm; noise {:.4} mm; {} simulations, {:.1} s.\n",
            d.baseline.position_rms * 1e3,
            d.final_metrics.position_rms * 1e3,
            d.position_noise * 1e3,
            d.simulations,
            elapsed_s
        ),
    );
    line(&mut s, "| hypothesis | probability |\n|---|---|");
    for r in probability_rows(report) {
        line(&mut s, &format!("| {} | {} |", r[0], r[1]));
    }
    let params = parameter_rows(report);
    if !params.is_empty() {
        line(
            &mut s,
            "\n| parameter | value | 95 % interval | unit |\n|---|---|---|---|",
        );
        for r in params {
            line(
                &mut s,
                &format!("| {} | {} | {} | {} |", r[0], r[1], r[2], r[3]),
            );
        }
    }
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
        line(
            &mut s,
            &format!(
                "\n- check stated `{}` = {} (would be {} {}, explains {} %)",
                r[0], r[1], r[2], r[3], r[4]
            ),
        );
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
