//! A diagnosis judged on a run it did not see: a rig whose viscous friction differs from the
//! stated value (declared uncertain) is diagnosed on one recording, and what it learned
//! predicts another recording of the rig, made with another input, better than the stated
//! values did; through the library and through `hydrowave validate`.
use hydrowave::diagnose::diagnose;
use hydrowave::diagnose::output::validate;
use hydrowave::emulator::{synthesize, Excitation, Spec};
use hydrowave::recording::Recording;
use std::path::PathBuf;

fn dir() -> PathBuf {
    std::env::temp_dir().join(format!("hydrowave-validate-{}", std::process::id()))
}

/// The rig's viscous friction is the same in every recording; the seed draws the noise.
fn recording(name: &str, seed: u64, excitation: Excitation) -> Recording {
    let spec = Spec {
        name: name.into(),
        excitation,
        noise: 1,
        seed,
        uncertain_viscous: true,
        ..Spec::plain()
    };
    Recording::read(&synthesize(&spec, &dir()).unwrap()).unwrap()
}

#[test]
fn what_a_diagnosis_learned_predicts_a_run_it_did_not_see() {
    let seen = recording("validate_seen", 1, Excitation::OpenSteps);
    let unseen = recording("validate_unseen", 2, Excitation::OpenTriangle);
    let d = diagnose(std::slice::from_ref(&seen), &|_: &str| {}).unwrap();
    let learned = validate::learned(&d, &seen);
    assert!(
        learned.iter().any(|(n, _)| n == "load.viscous_friction"),
        "{learned:?}"
    );
    let v = validate::validate(&unseen, &learned).unwrap();
    for c in ["position", "pressure_a", "pressure_b"] {
        let c = v.channel(c).unwrap();
        assert!(
            c.after_beyond_noise() < c.before_beyond_noise() / 3.0,
            "{c:?}: beyond the noise {} -> {}",
            c.before_beyond_noise(),
            c.after_beyond_noise()
        );
    }

    let out = dir().join("diagnosis");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(
        out.join(validate::LEARNED_FILE),
        validate::learned_json(&d, &seen).to_string(),
    )
    .unwrap();
    let cli = std::process::Command::new(env!("CARGO_BIN_EXE_hydrowave"))
        .args(["validate", "--diagnosis"])
        .arg(&out)
        .arg(&unseen.csv)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&cli.stdout);
    assert!(
        cli.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&cli.stderr)
    );
    assert!(text.contains("validate_unseen.csv"), "{text}");
    assert!(text.contains("load.viscous_friction = "), "{text}");
    assert!(
        text.lines().any(|l| l.trim_start().starts_with("position")),
        "{text}"
    );
}

#[test]
fn a_learned_file_that_is_not_one_is_refused_with_its_path() {
    let out = dir().join("not-a-diagnosis");
    std::fs::create_dir_all(&out).unwrap();
    let e = validate::read_learned(&out).unwrap_err().to_string();
    assert!(e.contains("calibrated.json"), "{e}");
    std::fs::write(
        out.join(validate::LEARNED_FILE),
        r#"{"format": "hydrowave-calibrated/1", "parameters": {"load.weight": 3.0}}"#,
    )
    .unwrap();
    let e = validate::read_learned(&out).unwrap_err().to_string();
    assert!(
        e.contains("load.weight is no parameter of the model"),
        "{e}"
    );
}
