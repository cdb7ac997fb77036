//! What `hydrowave diagnose` leaves in OUT: report.json (spec/measurement.md), report.md with
//! plots, and HydroWave.fmu carrying the corrected model. Written to a scratch folder first and
//! moved into place at the end, so that a failure leaves nothing half-written.

use super::recording::Recording;
use super::{Diagnosis, BIC_MARGIN, HELDOUT_GAIN, NONE_RATIO, UNEXPLAINED_RATIO};
use crate::plot::{plot_panels, Panel};
use plotters::style::{BLACK, BLUE, RED};
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::Path;

pub fn report_json(d: &Diagnosis) -> Value {
    let fitted: serde_json::Map<String, Value> = d
        .fitted
        .iter()
        .map(|(k, v)| (k.to_string(), json!(v)))
        .collect();
    let calibrated: serde_json::Map<String, Value> = d
        .calibrated
        .iter()
        .map(|(k, v)| (k.clone(), json!(v)))
        .collect();
    let candidates: Vec<Value> = d
        .candidates
        .iter()
        .map(|c| {
            let params: serde_json::Map<String, Value> = c.values.iter().map(|(k, v)| (k.to_string(), json!(v))).collect();
            json!({ "effect": c.name(), "parameters": params, "position_rms": c.position_rms, "score": c.bic,
                    "heldout_fit_percent": c.heldout.fit_percent, "heldout_position_rms": c.heldout.position_rms })
        })
        .collect();
    let windows: Vec<Value> = d
        .windows
        .iter()
        .map(|w| json!({ "t_start": w.0, "t_end": w.1, "regime": w.2, "position_rms": w.3 }))
        .collect();
    let confusable: Vec<Value> = d
        .confusable
        .iter()
        .map(|(a, b, hint)| json!({ "effects": [a.name(), b.name()], "separate_with": hint }))
        .collect();
    json!({
        "format": "hydrowave-diagnosis/1",
        "recording": d.recording,
        "named_effects": d.named.iter().map(|e| e.name()).collect::<Vec<_>>(),
        "fitted_parameters": fitted,
        "calibrated_parameters": calibrated,
        "baseline": { "position_rms": d.baseline.position_rms, "fit_percent": d.baseline.fit_percent },
        "final": { "position_rms": d.final_metrics.position_rms, "fit_percent": d.final_metrics.fit_percent },
        "windows": windows,
        "criterion": "BIC",
        "heldout": format!("rows {}-{} (the last third)", d.heldout_rows.start + 1, d.heldout_rows.end),
        "candidates": candidates,
        "unexplained": d.unexplained,
        "confusable": confusable,
        "noise": { "position_std": d.position_noise, "nominal_residual_over_noise": d.noise_ratio },
        "thresholds": { "none_below_noise_ratio": NONE_RATIO, "unexplained_above_noise_ratio": UNEXPLAINED_RATIO,
                        "bic_margin": BIC_MARGIN, "heldout_gain": HELDOUT_GAIN },
        "calibrated_fmu": "HydroWave.fmu"
    })
}

fn report_md(d: &Diagnosis, elapsed_s: f64) -> String {
    let mut s = String::new();
    let named = d.named_label();
    let _ = writeln!(s, "# Diagnosis of {}\n", d.recording);
    let _ = writeln!(
        s,
        "**Named effect(s): {named}**{}\n",
        if d.unexplained {
            " (a structured residual remains unexplained)"
        } else {
            ""
        }
    );
    let _ = writeln!(
        s,
        "Position RMS {:.4} mm -> {:.4} mm ({:.1}x); fit {:.2} % -> {:.2} %; position noise {:.4} mm. {} rows, {} simulations, {:.1} s.\n",
        d.baseline.position_rms * 1e3,
        d.final_metrics.position_rms * 1e3,
        d.baseline.position_rms / d.final_metrics.position_rms.max(1e-300),
        d.baseline.fit_percent,
        d.final_metrics.fit_percent,
        d.position_noise * 1e3,
        d.rows,
        d.simulations,
        elapsed_s
    );
    if !d.fitted.is_empty() {
        let _ = writeln!(
            s,
            "Fitted: {}\n",
            d.fitted
                .iter()
                .map(|(k, v)| format!("`{k}` = {v:.4e}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    if !d.calibrated.is_empty() {
        let _ = writeln!(
            s,
            "Calibrated nominal parameters (the sidecar's `uncertain`): {}\n",
            d.calibrated
                .iter()
                .map(|(k, v)| format!("`{k}` = {v:.4e}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let _ = writeln!(
        s,
        "![overview](overview.png)\n\n![worst window](worst_window.png)\n"
    );
    let _ = writeln!(
        s,
        "## Candidates (fitted on rows {}-{}, held out: rows {}-{})\n",
        d.train.start + 1,
        d.train.end,
        d.heldout_rows.start + 1,
        d.heldout_rows.end
    );
    let _ = writeln!(s, "| hypothesis | parameters | position RMS [mm] | BIC | held-out fit [%] |\n|---|---|---|---|---|");
    let _ = writeln!(
        s,
        "| nominal | | {:.4} | {:.1} | {:.2} |",
        d.baseline.position_rms * 1e3,
        d.baseline_bic,
        d.baseline_heldout.fit_percent
    );
    for c in &d.candidates {
        let p = c
            .values
            .iter()
            .map(|(k, v)| format!("{k} = {v:.3e}"))
            .collect::<Vec<_>>()
            .join(", ");
        let _ = writeln!(
            s,
            "| {} | {p} | {:.4} | {:.1} | {:.2} |",
            c.name(),
            c.position_rms * 1e3,
            c.bic,
            c.heldout.fit_percent
        );
    }
    let _ = writeln!(s, "\n## Residual by regime, before and after\n\n| regime | rows | nominal RMS [mm] | corrected RMS [mm] |\n|---|---|---|---|");
    for (r, before, n) in &d.regimes_before {
        let after = d
            .regimes_after
            .iter()
            .find(|x| x.0 == *r)
            .map(|x| x.1)
            .unwrap_or(f64::NAN);
        let _ = writeln!(
            s,
            "| {r} | {n} | {:.4} | {:.4} |",
            before * 1e3,
            after * 1e3
        );
    }
    let _ = writeln!(s, "\n## Windows where the nominal model stands out (RMS > 2x noise)\n\n| from [s] | to [s] | regime | RMS [mm] |\n|---|---|---|---|");
    for w in &d.windows {
        let _ = writeln!(
            s,
            "| {:.3} | {:.3} | {} | {:.4} |",
            w.0,
            w.1,
            w.2,
            w.3 * 1e3
        );
    }
    if !d.confusable.is_empty() {
        let _ = writeln!(s, "\n## Look-alikes\n");
        for (a, b, hint) in &d.confusable {
            let _ = writeln!(s, "- `{}` and `{}` explain this recording almost equally well; to separate them use {hint}.", a.name(), b.name());
        }
    }
    let _ = writeln!(
        s,
        "\n`HydroWave.fmu` carries the corrected model as start values."
    );
    s
}

fn plots(rec: &Recording, d: &Diagnosis, dir: &Path) -> Result<(), String> {
    let t: Vec<f64> = rec.time.iter().map(|x| x - rec.time[0]).collect();
    let meas = rec.channel("position").unwrap_or(&[]);
    let mm = |v: &[f64]| v.iter().map(|x| x * 1e3).collect::<Vec<_>>();
    let res = |model: &[f64]| {
        meas.iter()
            .zip(model)
            .map(|(m, s)| (m - s) * 1e3)
            .collect::<Vec<_>>()
    };
    let panels = [
        Panel {
            y_label: "position [mm]",
            series: vec![
                ("measured", mm(meas), BLACK),
                ("nominal", mm(&d.nominal.position), RED),
                ("corrected", mm(&d.corrected.position), BLUE),
            ],
        },
        Panel {
            y_label: "residual [mm]",
            series: vec![
                ("nominal", res(&d.nominal.position), RED),
                ("corrected", res(&d.corrected.position), BLUE),
            ],
        },
    ];
    plot_panels(
        &dir.join("overview.png"),
        &format!("{}: measured vs nominal vs corrected", d.recording),
        &t,
        &panels,
    )?;
    let (a, b) = d
        .windows
        .first()
        .map(|w| (w.0, w.1))
        .unwrap_or((0.0, t.last().copied().unwrap_or(1.0).min(1.0)));
    let pad = 0.5 * (b - a).max(0.1);
    let idx: Vec<usize> = (0..t.len())
        .filter(|&k| t[k] >= a - pad && t[k] <= b + pad)
        .collect();
    let pick = |v: &[f64]| idx.iter().map(|&k| v[k]).collect::<Vec<_>>();
    let zoom = [
        Panel {
            y_label: "position [mm]",
            series: vec![
                ("measured", pick(&mm(meas)), BLACK),
                ("nominal", pick(&mm(&d.nominal.position)), RED),
                ("corrected", pick(&mm(&d.corrected.position)), BLUE),
            ],
        },
        Panel {
            y_label: "residual [mm]",
            series: vec![
                ("nominal", pick(&res(&d.nominal.position)), RED),
                ("corrected", pick(&res(&d.corrected.position)), BLUE),
            ],
        },
    ];
    plot_panels(
        &dir.join("worst_window.png"),
        &format!("{}: the worst window", d.recording),
        &pick(&t),
        &zoom,
    )
}

/// Writes OUT atomically: a scratch folder beside it, renamed into place when complete.
pub fn write(
    rec: &Recording,
    d: &Diagnosis,
    out: &Path,
    library: &Path,
    elapsed_s: f64,
) -> Result<(), String> {
    let parent = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent)
        .map_err(|e| format!("cannot create {}: {e}", parent.display()))?;
    let name = out
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let scratch = parent.join(format!(".{name}.partial-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&scratch);
    let result = (|| -> Result<(), String> {
        std::fs::create_dir_all(&scratch)
            .map_err(|e| format!("cannot create {}: {e}", scratch.display()))?;
        let json = serde_json::to_string_pretty(&report_json(d)).map_err(|e| e.to_string())?;
        std::fs::write(scratch.join("report.json"), json).map_err(|e| e.to_string())?;
        std::fs::write(scratch.join("report.md"), report_md(d, elapsed_s))
            .map_err(|e| e.to_string())?;
        plots(rec, d, &scratch)?;
        let starts: Vec<(String, f64)> = crate::model::params::VARIABLES
            .iter()
            .filter(|v| v.causality == crate::model::params::Causality::Parameter)
            .filter(|v| d.final_params.get(v.index) != v.start)
            .map(|v| (v.name.to_string(), d.final_params.get(v.index)))
            .collect();
        crate::package::write_fmu(&scratch.join("HydroWave.fmu"), library, &starts)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_dir_all(&scratch);
        return Err(e);
    }
    if out.exists() {
        std::fs::remove_dir_all(out)
            .map_err(|e| format!("cannot replace {}: {e}", out.display()))?;
    }
    std::fs::rename(&scratch, out)
        .map_err(|e| format!("cannot move the report to {}: {e}", out.display()))
}
