//! What a recording says by itself, before any fit: D4 of the independent reference (a
//! counterbalance valve in line B holding 600 kg) logged as a lab would, with the sensor of
//! line B at the valve port and a sidecar that does not state the valve: the pressures cannot
//! hold the load. Its spool feedback with an offset added: the feedback is not the command.
use hydrowave::diagnose::evidence::findings::findings;
use hydrowave::recording::Recording;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

const SHARED: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/reference");

/// D4's inputs, position, pressure A, `pressure_b` from the column `pressure_b_from` and the
/// spool feedback plus `offset_v`; the sidecar states the counterbalance valve or not.
fn d4(tag: &str, pressure_b_from: &str, offset_v: f64, state_valve: bool) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hydrowave-findings-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(Path::new(SHARED).join("D4.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let cols = [
        col("time"),
        col("valve_command"),
        col("position"),
        col("pressure_a"),
        col(pressure_b_from),
        col("spool_feedback"),
    ];
    let mut csv =
        String::from("time,valve_command,position,pressure_a,pressure_b,spool_feedback\n");
    for l in lines {
        let f: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        let v: Vec<f64> = cols.iter().map(|&c| f[c]).collect();
        csv.push_str(&format!(
            "{},{},{},{},{},{}\n",
            v[0],
            v[1],
            v[2],
            v[3],
            v[4],
            v[5] + offset_v
        ));
    }
    let path = dir.join(format!("d4_{tag}.csv"));
    std::fs::write(&path, csv).unwrap();
    let meta: Value =
        serde_json::from_str(&std::fs::read_to_string(Path::new(SHARED).join("D4.json")).unwrap())
            .unwrap();
    let mut parameters = meta["parameters"].as_object().unwrap().clone();
    parameters.remove("controller.mode");
    if !state_valve {
        parameters.retain(|k, _| !k.starts_with("counterbalance."));
    }
    let side = json!({
        "format": "hydrowave-recording/1",
        "mode": "open_loop",
        "parameters": parameters,
        "sensors": {"pressure_a": {"noise_std": 100.0}, "pressure_b": {"noise_std": 100.0},
                    "spool_feedback": {"noise_std": 0.002}},
    });
    std::fs::write(
        path.with_extension("json"),
        serde_json::to_string_pretty(&side).unwrap(),
    )
    .unwrap();
    path
}

fn kinds(csv: &Path) -> Vec<&'static str> {
    let rec = Recording::read(csv).unwrap();
    findings(std::slice::from_ref(&rec))
        .iter()
        .map(|f| f.kind)
        .collect()
}

#[test]
fn pressures_behind_an_unstated_counterbalance_valve_cannot_hold_the_load() {
    let port = d4("port", "port_pressure_b", 0.0, false);
    let rec = Recording::read(&port).unwrap();
    let found = findings(std::slice::from_ref(&rec));
    let f = found.iter().find(|f| f.kind == "load_not_held").unwrap();
    assert_eq!(f.suspect, Some("counterbalance.cracking_pressure"));
    // Holding, the port reads 0.027 bar where 17.1 bar hold the 5.88 kN weight.
    assert!(f.measured.abs() < 0.1 * f.expected.abs(), "{f:?}");
    assert!((f.expected - 5884.0).abs() < 600.0, "{f:?}");
    assert!(f.text.contains("cannot hold the load"), "{}", f.text);
    // The chamber's own pressure holds it; a stated valve accounts for the port reading.
    assert!(kinds(&d4("chamber", "pressure_b", 0.0, false)).is_empty());
    assert!(!kinds(&d4("stated", "port_pressure_b", 0.0, true)).contains(&"load_not_held"));
}

#[test]
fn a_spool_feedback_offset_is_found_and_an_exact_feedback_is_not() {
    let off = d4("offset", "pressure_b", 0.21, false);
    let rec = Recording::read(&off).unwrap();
    let found = findings(std::slice::from_ref(&rec));
    let f = found
        .iter()
        .find(|f| f.kind == "spool_feedback_not_command")
        .unwrap();
    assert!((f.measured - 0.21).abs() < 0.005, "{f:?}");
    assert!(f.text.contains("+0.210 V"), "{}", f.text);
    assert!(!kinds(&d4("exact", "pressure_b", 0.0, false)).contains(&"spool_feedback_not_command"));
}

/// D3 (a pressure-compensated valve lifting a load that changes at one command) with its
/// chamber pressures and supply, and a sidecar with or without the compensator.
fn d3(tag: &str, margin_pa: f64, simulated: bool) -> PathBuf {
    use hydrowave::diagnose::evidence::replay::replay;
    let dir = std::env::temp_dir().join(format!("hydrowave-findings-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let meta: Value =
        serde_json::from_str(&std::fs::read_to_string(Path::new(SHARED).join("D3.json")).unwrap())
            .unwrap();
    let mut parameters = meta["parameters"].as_object().unwrap().clone();
    parameters.remove("controller.mode");
    parameters.insert("valve.compensator_margin".into(), json!(margin_pa));
    let side = json!({"format": "hydrowave-recording/1", "mode": "open_loop",
                      "parameters": parameters,
                      "sensors": {"pressure_a": {"noise_std": 100.0}, "pressure_b": {"noise_std": 100.0}}});
    let text = std::fs::read_to_string(Path::new(SHARED).join("D3.csv")).unwrap();
    let mut rdr = csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = rdr.headers().unwrap().iter().map(String::from).collect();
    let rows: Vec<Vec<f64>> = rdr
        .records()
        .map(|r| r.unwrap().iter().map(|x| x.parse().unwrap()).collect())
        .collect();
    let names = [
        "time",
        "valve_command",
        "pto_force",
        "position",
        "pressure_a",
        "pressure_b",
        "supply_pressure",
    ];
    let mut columns: Vec<(String, Vec<f64>)> = names
        .iter()
        .map(|n| {
            let c = header.iter().position(|h| h == n).unwrap();
            (n.to_string(), rows.iter().map(|r| r[c]).collect())
        })
        .collect();
    let sidecar = side.to_string();
    if simulated {
        // What the rig would have done without the compensator: the model's own replay.
        let rec = Recording::from_columns("d3", &sidecar, columns.clone()).unwrap();
        let tr = replay(&rec, &rec.params, rec.len()).unwrap();
        for (name, c) in columns.iter_mut() {
            if let Some(x) = tr.channel(name).filter(|_| name != "time") {
                *c = x.to_vec();
            }
        }
    }
    let path = dir.join(format!("d3_{tag}.csv"));
    let mut csv = names.join(",") + "\n";
    for k in 0..rows.len() {
        let line: Vec<String> = columns.iter().map(|c| c.1[k].to_string()).collect();
        csv.push_str(&(line.join(",") + "\n"));
    }
    std::fs::write(&path, csv).unwrap();
    std::fs::write(path.with_extension("json"), sidecar).unwrap();
    path
}

#[test]
fn a_flow_that_ignores_the_pressure_drop_points_to_a_compensator() {
    let rec = Recording::read(&d3("unstated", 0.0, false)).unwrap();
    let found = findings(std::slice::from_ref(&rec));
    let f = found
        .iter()
        .find(|f| f.kind == "flow_ignores_pressure_drop")
        .unwrap_or_else(|| panic!("{found:?}"));
    assert!(f.measured < 0.2, "{f:?}");
    assert_eq!(f.suspect, Some("valve.compensator_margin"));
    // Stated, it is no finding; the same rig without one follows the orifice's square root.
    let stated = d3("stated", 1e6, false);
    assert!(!kinds(&stated).contains(&"flow_ignores_pressure_drop"));
    let orifice = d3("orifice", 0.0, true);
    assert!(
        !kinds(&orifice).contains(&"flow_ignores_pressure_drop"),
        "{:?}",
        kinds(&orifice)
    );
}
