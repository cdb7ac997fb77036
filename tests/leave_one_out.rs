//! Judged on the run it did not see, inside the diagnosis: a lift and a lower of a crane-like
//! rig (a 160/100 mm differential cylinder standing upright under 5 t, logged at 100 Hz from
//! mid-run, a leakage that has grown, the mass stated 20 % light and declared uncertain),
//! diagnosed together. Each run, predicted by the final model fitted on the other run alone,
//! must beat the stated values, and the report must say so for both.
use hydrowave::diagnose::diagnose;
use hydrowave::diagnose::output::report::report_json;
use hydrowave::effects::Effect;
use hydrowave::emulator::{synthesize, InputSignal, Spec};
use hydrowave::model::params::param;
use hydrowave::recording::Recording;
use std::path::Path;

const MASS_KG: f64 = 5000.0;

/// Open loop: the valve held at `command_v` for 3 s from 0.5 s, then closed.
fn run(command_v: f64) -> InputSignal {
    let time: Vec<f64> = (0..=600).map(|k| k as f64 * 0.01).collect();
    let drive = time
        .iter()
        .map(|&t| {
            if (0.5..3.5).contains(&t) {
                command_v
            } else {
                0.0
            }
        })
        .collect();
    InputSignal {
        closed_loop: false,
        pto_force: vec![0.0; time.len()],
        time,
        drive,
    }
}

fn crane(name: &str, seed: u64, command_v: f64, dir: &Path) -> Recording {
    let input = run(command_v);
    let spec = Spec {
        name: name.into(),
        effects: vec![Effect::InternalLeakage],
        magnitude: 1,
        noise: 1,
        sample_rate_hz: 100.0,
        seed,
        rig: vec![
            (param::CYLINDER_BORE, 0.16),
            (param::CYLINDER_ROD, 0.10),
            (param::CYLINDER_ROD_A, 0.0),
            (param::SUPPLY_PRESSURE, 120e5),
            (param::LOAD_MASS, MASS_KG),
            (param::LOAD_INCLINATION, std::f64::consts::FRAC_PI_2),
        ],
        wrong_stated: Some((param::LOAD_MASS, 0.8 * MASS_KG)),
        duration_s: 6.0,
        lead_in_s: 0.7,
        input: Some(input),
        ..Spec::plain()
    };
    let csv = synthesize(&spec, dir).unwrap();
    // What the lab knows: the mass only to within a range.
    let sidecar = csv.with_extension("json");
    let mut meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&sidecar).unwrap()).unwrap();
    meta["uncertain"]["load.mass"] = serde_json::json!([2000.0, 8000.0]);
    std::fs::write(&sidecar, meta.to_string()).unwrap();
    Recording::read(&csv).unwrap()
}

#[test]
fn each_of_a_lift_and_a_lower_is_predicted_better_from_the_other_than_by_the_stated_values() {
    let dir = std::env::temp_dir().join(format!("hydrowave-loo-{}", std::process::id()));
    let recs = [
        crane("crane_lift", 3101, 5.0, &dir),
        crane("crane_lower", 3102, -5.0, &dir),
    ];
    let d = diagnose(&recs, &|_| {}).unwrap();
    assert_eq!(d.leave_one_out.len(), 2, "{}", d.selection.reason);
    for v in &d.leave_one_out {
        let p = v.channel("position").unwrap();
        println!(
            "{} left out: position RMS {:.3e} m stated, {:.3e} m fitted on the other ({})",
            v.recording, p.before_rms, p.after_rms, d.selection.reason
        );
        assert!(
            p.after_rms < 0.5 * p.before_rms,
            "{}: position RMS {:.3e} fitted on the other run against {:.3e} stated",
            v.recording,
            p.after_rms,
            p.before_rms
        );
    }
    let report = report_json(&d, &recs[0]);
    let left: Vec<&str> = report["leave_one_out"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v["recording"].as_str().unwrap())
        .collect();
    assert_eq!(left, ["crane_lift.csv", "crane_lower.csv"]);
    let mass = report["calibrated_parameters"]["load.mass"].as_f64();
    assert!(
        mass.is_some_and(|m| (m - MASS_KG).abs() < 0.1 * MASS_KG),
        "{mass:?}"
    );
}

#[test]
fn one_recording_has_nothing_to_leave_out() {
    let dir = std::env::temp_dir().join(format!("hydrowave-loo1-{}", std::process::id()));
    let recs = [crane("crane_alone", 3103, 5.0, &dir)];
    let d = diagnose(&recs, &|_| {}).unwrap();
    assert!(d.leave_one_out.is_empty());
    assert_eq!(
        report_json(&d, &recs[0])["leave_one_out"],
        serde_json::json!([])
    );
}
