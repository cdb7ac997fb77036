//! A pressure transducer at the valve's port reads the line behind a counterbalance valve, not
//! the chamber: the sidecar says so (`"sensors": {"pressure_b": {"at": "port"}}`) and the replay
//! compares that channel with `port_pressure_b`. Shown on D4 of the independent reference
//! recorded as a lab would: its port pressure written as `pressure_b`.
use hydrowave::diagnose::evidence::replay::replay;
use hydrowave::recording::Recording;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

const SHARED: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/reference");

/// D4 as a recording whose `pressure_b` is what a sensor at port B read; `at` goes in its
/// sidecar. Each test writes its own folder (`tag`): the tests run at once.
fn d4_recording(at: Option<&str>, tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "hydrowave-port-{}-{}-{tag}",
        std::process::id(),
        at.unwrap_or("none")
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(Path::new(SHARED).join("D4.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let (t, u, y, pb) = (
        col("time"),
        col("valve_command"),
        col("position"),
        col("port_pressure_b"),
    );
    let mut csv = String::from("time,valve_command,position,pressure_b\n");
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        csv.push_str(&format!("{},{},{},{}\n", f[t], f[u], f[y], f[pb]));
    }
    std::fs::write(dir.join("d4.csv"), csv).unwrap();
    let meta: Value =
        serde_json::from_str(&std::fs::read_to_string(Path::new(SHARED).join("D4.json")).unwrap())
            .unwrap();
    let mut parameters = meta["parameters"].as_object().unwrap().clone();
    parameters.remove("controller.mode");
    let mut sensor = json!({"noise_std": 100.0});
    if let Some(at) = at {
        sensor["at"] = json!(at);
    }
    let side = json!({
        "format": "hydrowave-recording/1",
        "mode": "open_loop",
        "parameters": parameters,
        "sensors": {"pressure_b": sensor},
    });
    std::fs::write(
        dir.join("d4.json"),
        serde_json::to_string_pretty(&side).unwrap(),
    )
    .unwrap();
    dir.join("d4.csv")
}

fn worst_pressure_b(at: Option<&str>) -> f64 {
    let rec = Recording::read(&d4_recording(at, "compared")).unwrap();
    let trace = replay(&rec, &rec.params, rec.len()).unwrap();
    let measured = rec.channel("pressure_b").unwrap();
    trace
        .pressure_b
        .iter()
        .zip(measured)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
}

#[test]
fn a_sensor_at_the_port_is_compared_with_the_port_pressure() {
    let at_port = worst_pressure_b(Some("port"));
    let at_chamber = worst_pressure_b(None);
    assert!(at_port < 2e4, "at the port: {at_port} Pa");
    // Lowering, the pilot-opened valve drops 2.9 bar between chamber and port.
    assert!(at_chamber > 2e5, "read as the chamber's: {at_chamber} Pa");
}

#[test]
fn at_is_refused_on_a_sensor_that_is_no_pressure() {
    let csv = d4_recording(Some("port"), "refused");
    let side = csv.with_extension("json");
    let text = std::fs::read_to_string(&side).unwrap().replace(
        "\"pressure_b\": {",
        "\"position\": {\"at\": \"port\"}, \"pressure_b\": {",
    );
    std::fs::write(&side, text).unwrap();
    let e = Recording::read(&csv).unwrap_err().to_string();
    assert!(
        e.contains("sensor 'position' has \"at\"") && e.contains("pressure_a and pressure_b"),
        "{e}"
    );
}
