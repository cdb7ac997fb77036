//! Bad recordings get errors that name the file, the line and the column, and nothing is
//! written to OUT when the diagnosis fails.
use std::path::{Path, PathBuf};
use std::process::Command;

const SIDECAR: &str = r#"{"format": "hydrowave-recording/1", "mode": "open_loop", "parameters": {"supply.pressure": 1.0e7}}"#;

fn good_rows() -> String {
    let mut s = String::from("time,position,valve_command\n");
    for k in 0..20 {
        s.push_str(&format!("{},{},{}\n", k as f64 * 1e-3, 0.0, 1.0));
    }
    s
}

fn write(dir: &Path, name: &str, csv: &str, sidecar: &str) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let p = dir.join(format!("{name}.csv"));
    std::fs::write(&p, csv).unwrap();
    std::fs::write(dir.join(format!("{name}.json")), sidecar).unwrap();
    p
}

fn diagnose(csv: &Path, out: &Path) -> (bool, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_hydrowave"))
        .arg("diagnose")
        .arg(csv)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn bad_recordings_are_refused_with_file_line_and_column() {
    let dir = std::env::temp_dir().join(format!("hydrowave-bad-{}", std::process::id()));
    let rows = good_rows();
    let cases: Vec<(&str, String, String, Vec<&str>)> = vec![
        (
            "missing_column",
            rows.replace("valve_command", "command_v"),
            SIDECAR.into(),
            vec!["line 1", "required column 'valve_command'"],
        ),
        (
            "time_back",
            rows.replace("\n0.005,", "\n0.001,"),
            SIDECAR.into(),
            vec!["line 7", "column 1", "does not increase"],
        ),
        (
            "nan",
            rows.replace("0.003,0,1", "0.003,NaN,1"),
            SIDECAR.into(),
            vec!["line 5", "column 2", "'position'", "not a finite number"],
        ),
        (
            "millimetres",
            rows.replace("0.004,0,1", "0.004,120,1"),
            SIDECAR.into(),
            vec!["line 6", "column 2", "beyond the stroke"],
        ),
        (
            "bar",
            rows.replace(
                "time,position,valve_command",
                "time,position,valve_command,pressure_a",
            )
            .replace(",1\n", ",1,50.0\n"),
            SIDECAR.into(),
            vec!["column 'pressure_a'", "in bar", "pascals"],
        ),
        (
            "unknown_parameter",
            rows.clone(),
            SIDECAR.replace("supply.pressure", "supply.presure"),
            vec![
                "unknown_parameter.json",
                "unknown parameter 'supply.presure'",
            ],
        ),
        (
            "heavy_range",
            rows.clone(),
            SIDECAR.replace(
                r#""mode""#,
                r#""uncertain": {"load.mass": [20.0, 2000.0]},
  "mode""#,
            ),
            vec![
                "line 1",
                "uncertain range [20, 2000] of 'load.mass' reaches 2000",
                "at most 1281 kg on this rig",
            ],
        ),
        ("empty", String::new(), SIDECAR.into(), vec!["empty"]),
        (
            "closed_no_reference",
            rows.clone(),
            SIDECAR.replace("open_loop", "closed_loop"),
            vec!["required column 'position_reference'"],
        ),
    ];
    for (name, csv, side, expect) in cases {
        let path = write(&dir, name, &csv, &side);
        let out = dir.join(format!("out_{name}"));
        let (ok, err) = diagnose(&path, &out);
        assert!(!ok, "{name}: accepted");
        assert!(
            err.contains(&format!("{name}.")),
            "{name}: the error does not name the file: {err}"
        );
        for e in expect {
            assert!(err.contains(e), "{name}: '{e}' missing from: {err}");
        }
        assert!(!out.exists(), "{name}: something was written to OUT");
        let leftovers: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().contains(".partial"))
            .collect();
        assert!(
            leftovers.is_empty(),
            "{name}: a scratch folder was left behind"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A recording in memory (as a notebook passes it) goes through the same checks; a diagnosis
/// whose cancel flag is set stops with `Cancelled` instead of a verdict.
#[test]
fn recordings_from_memory_are_checked_and_a_set_cancel_flag_stops_the_diagnosis() {
    use hydrowave::diagnose::{diagnose_with, DiagnoseError};
    use hydrowave::recording::Recording;
    let time: Vec<f64> = (0..400).map(|k| k as f64 * 1e-3).collect();
    let command: Vec<f64> = time.iter().map(|t| (20.0 * t).sin()).collect();
    let position = vec![0.0; time.len()];
    let columns = |p: Vec<f64>| {
        vec![
            ("time".to_string(), time.clone()),
            ("position".to_string(), p),
            ("valve_command".to_string(), command.clone()),
        ]
    };
    let far = vec![0.9; time.len()];
    let e = Recording::from_columns("frame", SIDECAR, columns(far)).unwrap_err();
    assert!(e.to_string().contains("'position'"), "{e}");
    let rec = Recording::from_columns("frame", SIDECAR, columns(position)).unwrap();
    let flag = std::sync::atomic::AtomicBool::new(true);
    let r = diagnose_with(&[rec], &|_| {}, Some(&flag));
    assert!(matches!(r, Err(DiagnoseError::Cancelled)), "{:?}", r.err());
}

#[test]
fn a_test_day_without_recordings_or_with_a_run_it_lacks_is_refused_with_the_folder() {
    let dir = std::env::temp_dir().join(format!("hydrowave-bad-day-{}", std::process::id()));
    let testday = |args: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_hydrowave"))
            .arg("testday")
            .arg(&dir)
            .args(["--out", dir.join("out").to_str().unwrap()])
            .args(args)
            .output()
            .unwrap();
        assert!(!o.status.success());
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    std::fs::create_dir_all(&dir).unwrap();
    let e = testday(&[]);
    assert!(
        e.contains("no recording") && e.contains(&*dir.to_string_lossy()),
        "{e}"
    );
    write(&dir, "only_run", &good_rows(), SIDECAR);
    let e = testday(&["--run", "3"]);
    assert!(
        e.contains("run 3") && e.contains("holds runs 0 to 0"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
