//! The native simulator against the independent reference trajectories (model.md nominal).
mod common;
use common::*;

fn check(name: &str) {
    let r = Reference::load(name);
    let out = run_native(&r, hydrowave::simulator::DEFAULT_TOLERANCE);
    let w = worst_deviation(&r, &out);
    let mut keys: Vec<_> = w.keys().cloned().collect();
    keys.sort();
    for k in &keys {
        println!(
            "{name} {k:18} worst |diff| = {:.3e} at t = {:.3} s",
            w[k].0, w[k].1
        );
    }
    assert!(
        w["position"].0 < 5e-5,
        "{name}: position deviates by {} m",
        w["position"].0
    );
    assert!(
        w["pressure_a"].0 < 2e4,
        "{name}: pressure_a deviates by {} Pa",
        w["pressure_a"].0
    );
    assert!(
        w["pressure_b"].0 < 2e4,
        "{name}: pressure_b deviates by {} Pa",
        w["pressure_b"].0
    );
    // One meaning of `command` in every mode: the sample in effect over the interval just ended.
    assert!(
        w["command"].0 < 0.01,
        "{name}: command deviates by {} V",
        w["command"].0
    );
    for k in ["port_pressure_a", "port_pressure_b"] {
        if let Some((d, t)) = w.get(k) {
            assert!(*d < 2e4, "{name}: {k} deviates by {d} Pa at t = {t} s");
        }
    }
    for k in ["reference", "tracking_error"] {
        if let Some((d, t)) = w.get(k) {
            assert!(*d < 5e-5, "{name}: {k} deviates by {d} m at t = {t} s");
        }
    }
}

#[test]
fn f1_valve_step_matches_reference() {
    check("F1");
}

#[test]
fn f2_closed_loop_step_matches_reference() {
    check("F2");
}

#[test]
fn f3_regular_wave_matches_reference() {
    check("F3");
}

/// A differential cylinder (no rod through chamber A) standing vertical with 100 kg: two areas
/// and the weight, from both chambers at 50 bar, so the rod first sags.
#[test]
fn d1_vertical_differential_cylinder_matches_reference() {
    check("D1");
}

/// A valve described by its datasheet (40 L/min at 35 bar per edge: linear edges) on a
/// standing 63/36 mm differential cylinder with 200 kg.
#[test]
fn d2_datasheet_valve_matches_reference() {
    check("D2");
}

/// D2's valve pressure-compensated (10 bar margin), the load changing mid-run: the lift
/// speed hardly moves with the load until the supply cannot give the margin.
#[test]
fn d3_pressure_compensated_valve_matches_reference() {
    check("D3");
}

/// A counterbalance valve in line B behind a float-centre valve holding, lifting and lowering
/// 600 kg: chamber and port pressures both.
#[test]
fn d4_counterbalance_valve_matches_reference() {
    check("D4");
}

/// The reference scenario as a user runs it through the CLI: its parameters in a scenario file,
/// its input columns in an input CSV; the CLI's CSV against the reference at every 1 ms row.
fn check_cli(name: &str) {
    let r = Reference::load(name);
    let dir = std::env::temp_dir().join(format!("hydrowave-ref-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let inputs: Vec<(&str, usize)> = input_columns(&r)
        .into_iter()
        .map(|(i, c)| (hydrowave::simulator::input_name(i), c))
        .collect();
    let mut csv = format!(
        "time,{}\n",
        inputs.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(",")
    );
    let t = r.col("time").unwrap();
    for row in &r.rows {
        let cells: Vec<String> = inputs.iter().map(|(_, c)| row[*c].to_string()).collect();
        csv.push_str(&format!("{},{}\n", row[t], cells.join(",")));
    }
    std::fs::write(dir.join("inputs.csv"), csv).unwrap();
    let mut toml = format!(
        "mode = \"open_loop\"\nstop_time = {}\noutput_interval = 0.001\ninput_csv = {:?}\n\n[parameters]\n",
        r.stop_time,
        dir.join("inputs.csv").display().to_string()
    );
    for v in hydrowave::model::params::VARIABLES
        .iter()
        .filter(|v| v.causality == hydrowave::model::params::Causality::Parameter)
    {
        if v.name != "controller.mode" {
            toml.push_str(&format!("\"{}\" = {:?}\n", v.name, r.params.get(v.index)));
        }
    }
    std::fs::write(dir.join(format!("{name}.toml")), toml).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hydrowave"))
        .args([
            "simulate",
            dir.join(format!("{name}.toml")).to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut rdr = csv::Reader::from_path(dir.join(format!("{name}.csv"))).unwrap();
    let header: Vec<String> = rdr.headers().unwrap().iter().map(str::to_string).collect();
    let rows: Vec<Vec<f64>> = rdr
        .records()
        .map(|x| x.unwrap().iter().map(|s| s.parse().unwrap()).collect())
        .collect();
    assert_eq!(
        rows.len(),
        r.rows.len(),
        "{name}: one CLI row per reference row"
    );
    for (column, limit) in [
        ("position", 5e-5),
        ("pressure_a", 2e4),
        ("pressure_b", 2e4),
        ("port_pressure_a", 2e4),
        ("port_pressure_b", 2e4),
    ] {
        let (mine, theirs) = (
            header.iter().position(|h| h == column).unwrap(),
            r.col(column).unwrap(),
        );
        let worst = rows
            .iter()
            .zip(&r.rows)
            .map(|(a, b)| (a[mine] - b[theirs]).abs())
            .fold(0.0, f64::max);
        println!("{name} CLI {column:16} worst |diff| = {worst:.3e}");
        assert!(
            worst < limit,
            "{name}: the CLI's {column} deviates by {worst}"
        );
    }
}

#[test]
fn d2_d3_d4_through_the_cli_match_the_reference() {
    for name in ["D2", "D3", "D4"] {
        check_cli(name);
    }
}
