//! A test day from the emulator, diagnosed as one campaign through `hydrowave testday`: a dozen
//! short runs of one rig, open and closed loop, its leakage growing and its oil warming (both
//! declared uncertain), the seventh with a 12 ms spool lag. The day's table follows both values
//! within their intervals run by run, says both move, and flags the fault run alone, its effect
//! named.
use hydrowave::emulator::{synthesize, test_day, test_day_truth, TEST_DAY_FAULT_RUN};
use hydrowave::testday::{self, Calibration};
use std::path::{Path, PathBuf};
use std::process::Command;

fn dir(what: &str) -> PathBuf {
    std::env::temp_dir().join(format!("hydrowave-test-day-{what}-{}", std::process::id()))
}

fn testday_cli(day: &Path, out: &Path, extra: &[&str]) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_hydrowave"))
        .args([
            "testday",
            day.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .args(extra)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        o.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    text
}

/// Whether `truth` lies in the run's 95 % interval of `name`.
fn inside(c: Option<&Calibration>, truth: f64) -> bool {
    matches!(c, Some(Calibration::Value { lo, hi, .. }) if *lo <= truth && truth <= *hi)
}

#[test]
fn a_test_day_follows_the_drifting_values_and_flags_the_fault_run() {
    let (day, out) = (dir("runs"), dir("out"));
    let specs = test_day(8.0);
    for s in &specs {
        synthesize(s, &day).unwrap();
    }
    let stdout = testday_cli(&day, &out, &[]);
    assert!(stdout.contains("What moves from run to run"), "{stdout}");
    let csvs = testday::recordings(&day).unwrap();
    assert_eq!(csvs.len(), specs.len());
    let (runs, drifts) = testday::collect(&csvs, &out).unwrap();

    let mut misses = vec![];
    for (k, run) in runs.iter().enumerate() {
        let (leakage, viscous) = test_day_truth(k);
        for (name, truth) in [
            ("cylinder.internal_leakage", leakage),
            ("load.viscous_friction", viscous),
        ] {
            if !inside(run.calibration(name), truth) {
                misses.push(format!(
                    "run {}: {name} {truth:e}: {:?}",
                    k + 1,
                    run.calibration(name)
                ));
            }
        }
        let flagged = run.flag().is_some();
        assert_eq!(flagged, k == TEST_DAY_FAULT_RUN, "run {}: {run:?}", k + 1);
    }
    // 24 intervals of 95 %: one outside is chance, two would be a pattern.
    assert!(misses.len() <= 1, "{misses:#?}");
    let fault = &runs[TEST_DAY_FAULT_RUN];
    assert_eq!(
        fault.named,
        vec!["valve_dead_time".to_string()],
        "{fault:?}"
    );
    assert!(fault.final_rms_m < fault.baseline_rms_m / 3.0, "{fault:?}");

    let trend = |name: &str| drifts.iter().find(|d| d.name == name).unwrap();
    let (leak, friction) = (
        trend("cylinder.internal_leakage"),
        trend("load.viscous_friction"),
    );
    assert!(leak.moves && leak.change_per_run > 0.0, "{leak:?}");
    assert!(
        friction.moves && friction.change_per_run < 0.0,
        "{friction:?}"
    );
    assert_eq!(leak.runs, specs.len() - 1, "the flagged run sets no trend");

    let table = std::fs::read_to_string(out.join("testday.csv")).unwrap();
    assert_eq!(table.lines().count(), specs.len() + 1, "{table}");
    assert!(table
        .lines()
        .next()
        .unwrap()
        .contains("load.viscous_friction_ci95_lo"));
    // Started again, the day has nothing left to diagnose: the plan says so.
    let plan = testday_cli(&day, &out, &["--plan"]);
    assert!(plan.contains("\"missing\":[]"), "{plan}");
    std::fs::remove_dir_all(&day).ok();
    std::fs::remove_dir_all(&out).ok();
}
