//! Two recordings of one rig diagnosed together: every part of the report covers both (title,
//! headline, per-recording results and data quality), and a declared value the data cannot
//! determine is reported as undetermined, never as a calibration at the middle of its range.
use hydrowave::diagnose::diagnose;
use hydrowave::diagnose::output::{html, report};
use hydrowave::emulator::{synthesize, Excitation, Spec};
use hydrowave::recording::Recording;
use serde_json::{json, Value};
use std::path::PathBuf;

/// A clean run of the paper's rig whose sidecar declares two values uncertain: the PTO damping
/// (which the run determines) and the friction's smoothing velocity (which nothing in it
/// touches: the rig has no dry friction to smooth).
fn recording(name: &str, seed: u64, excitation: Excitation) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hydrowave-joint-{}", std::process::id()));
    let spec = Spec {
        name: name.into(),
        excitation,
        noise: 1,
        seed,
        ..Spec::plain()
    };
    let csv = synthesize(&spec, &dir).unwrap();
    let side = csv.with_extension("json");
    let mut meta: Value = serde_json::from_str(&std::fs::read_to_string(&side).unwrap()).unwrap();
    let damping = meta["parameters"]["pto.damping"].as_f64().unwrap();
    meta["uncertain"] = json!({
        "pto.damping": [0.5 * damping, 2.0 * damping],
        "friction.smoothing_velocity": [1e-5, 1e-3],
    });
    std::fs::write(&side, serde_json::to_string_pretty(&meta).unwrap()).unwrap();
    csv
}

#[test]
fn a_joint_diagnosis_reports_every_recording_and_no_undetermined_calibration() {
    let recs: Vec<Recording> = [
        recording("joint_steps", 11, Excitation::OpenSteps),
        recording("joint_triangle", 12, Excitation::OpenTriangle),
    ]
    .iter()
    .map(|p| Recording::read(p).unwrap())
    .collect();
    let d = diagnose(&recs, &|_: &str| {}).unwrap();
    assert_eq!(d.title(), "joint_steps.csv + joint_triangle.csv");
    let r = report::report_json(&d, &recs[0]);

    let by = r["data_quality"]["by_recording"].as_array().unwrap();
    let names: Vec<&str> = by
        .iter()
        .map(|q| q["recording"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["joint_steps.csv", "joint_triangle.csv"]);
    for (q, rec) in by.iter().zip(&recs) {
        assert_eq!(q["rows"].as_u64().unwrap() as usize, rec.len());
    }

    let md = html::markdown(&d, &r, 1.0);
    assert!(md.starts_with("# Diagnosis of joint_steps.csv + joint_triangle.csv"));
    assert!(md.contains("| joint_triangle.csv |"), "{md}");
    let page = html::html(
        &d,
        &r,
        &std::env::temp_dir().join("hydrowave-joint-no-plots"),
        1.0,
    )
    .unwrap();
    assert!(page.contains("<h1>Diagnosis of joint_steps.csv + joint_triangle.csv</h1>"));
    assert!(page.contains("<b>joint_triangle.csv</b>"));

    let calibrated = r["calibrated_parameters"].as_object().unwrap();
    let damping = calibrated["pto.damping"].as_f64().unwrap();
    let stated = recs[0]
        .params
        .get(hydrowave::model::params::param::PTO_DAMPING);
    assert!(
        (damping / stated - 1.0).abs() < 0.05,
        "pto.damping {damping} against {stated}"
    );
    assert_eq!(r["verdict"], "none");
    assert!(!calibrated.contains_key("friction.smoothing_velocity"));
    let undetermined = r["undetermined_parameters"].as_array().unwrap();
    assert_eq!(undetermined.len(), 1, "{undetermined:?}");
    assert_eq!(undetermined[0]["name"], "friction.smoothing_velocity");
    assert_eq!(undetermined[0]["range"], json!([1e-5, 1e-3]));
    assert!(page.contains("undetermined (held at the stated"));
    // Held at the stated value in the model the report and the FMU carry, not where a fit left it.
    let stated_smoothing = recs[0]
        .params
        .get(hydrowave::model::params::param::FRICTION_SMOOTHING_VELOCITY);
    assert_eq!(undetermined[0]["held_at"], json!(stated_smoothing));
    assert_eq!(
        d.final_fit
            .params
            .get(hydrowave::model::params::param::FRICTION_SMOOTHING_VELOCITY),
        stated_smoothing
    );
}

/// The command line says which declared values the final model holds at their stated values,
/// and why, beside the values it calibrated.
#[test]
fn the_command_line_prints_every_value_held_at_its_stated_value() {
    let csv = recording("held_steps", 13, Excitation::OpenSteps);
    let out = csv.with_file_name("held_steps_diagnosis");
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_hydrowave"))
        .arg("diagnose")
        .arg(&csv)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{stdout}");
    let line = stdout
        .lines()
        .find(|l| l.trim_start().starts_with("friction.smoothing_velocity ="))
        .unwrap_or_else(|| panic!("no line for the held value in\n{stdout}"));
    assert!(
        line.contains("held at the stated value: the data does not decide it"),
        "{line}"
    );
    assert!(line.contains("(undetermined)"), "{line}");
    assert!(stdout.contains("pto.damping = "), "{stdout}");
}
