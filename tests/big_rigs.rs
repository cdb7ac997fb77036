//! Rigs of the size labs and machines have (model.md section 12): a 160/100 mm boom cylinder
//! with 13 t is accepted, 30 t is refused with the numbers that limit it, and the crane-like
//! boom of `scenarios/crane_boom.toml` holds, lifts and lowers as its hardware says.
use hydrowave::model::params::{ModelError, Parameters};
use hydrowave::model::Rig;
use hydrowave::scenario::{Run, Scenario};

fn boom(mass_kg: f64) -> Result<Parameters, ModelError> {
    let mut p = Parameters::default();
    for (name, v) in [
        ("cylinder.bore", 0.16),
        ("cylinder.rod", 0.1),
        ("cylinder.rod_a", 0.0),
        ("cylinder.stroke", 1.0),
        ("load.inclination", -std::f64::consts::FRAC_PI_2),
        ("supply.pressure", 120e5),
        ("load.mass", mass_kg),
    ] {
        p.set_by_name(name, v)?;
    }
    p.check_consistency()?;
    Ok(p)
}

#[test]
fn a_boom_cylinder_with_13_t_is_a_rig_and_30_t_is_refused_with_its_limit() {
    let p = boom(13_000.0).expect("13 t on 160 mm at 120 bar (the default dead volume too)");
    assert!(Rig::new(p).is_ok());
    let e = boom(30_000.0).unwrap_err().to_string();
    // 120 bar on pi/4 0.16^2 = 2.0106e-2 m2 holds 241.3 kN: 24 603 kg.
    for part in [
        "load.mass = 30000 kg",
        "294.2 kN",
        "120.0 bar",
        "2.0106e-2 m2",
        "241.3 kN",
        "24603 kg",
    ] {
        assert!(e.contains(part), "'{part}' missing from: {e}");
    }
}

#[test]
fn a_dead_volume_too_small_for_the_bore_is_refused_with_the_swept_volume() {
    let mut p = boom(13_000.0).unwrap();
    p.set_by_name("cylinder.dead_volume", 4e-5).unwrap();
    // 2.0106e-2 m2 held at 132 bar above the vapour floor against 1e8 N/m: 2.67 mm, 5.38e-5 m3.
    let e = p.check_consistency().unwrap_err().to_string();
    assert!(e.contains("5.376e-5 m3") && e.contains("2.674e-3 m"), "{e}");
}

fn crane(changes: &[(&str, f64)]) -> Run {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/crane_boom.toml");
    let mut s = Scenario::from_file(std::path::Path::new(path)).unwrap();
    for (k, v) in changes {
        s.parameters.insert(k.to_string(), *v);
    }
    s.run(|_| {}).unwrap()
}

/// The mean of `name` over the rows in [t0, t1].
fn mean(run: &Run, name: &str, t0: f64, t1: f64) -> f64 {
    let (t, v) = (run.column("time"), run.column(name));
    let picked: Vec<f64> = (0..run.len())
        .filter(|&k| t[k] >= t0 && t[k] <= t1)
        .map(|k| v[k])
        .collect();
    picked.iter().sum::<f64>() / picked.len() as f64
}

fn travel(run: &Run, t0: f64, t1: f64) -> f64 {
    let (t, y) = (run.column("time"), run.column("position"));
    let at = |tt: f64| y[t.iter().position(|&x| x >= tt - 1e-9).unwrap()];
    at(t1) - at(t0)
}

#[test]
fn the_crane_boom_holds_lifts_and_lowers() {
    let run = crane(&[]);
    // Held by the counterbalance valve (before the lift, between, after the lowering).
    for (t0, t1) in [(0.0, 1.0), (5.5, 7.0), (11.5, 14.0)] {
        assert!(
            travel(&run, t0, t1).abs() < 1e-4,
            "moved {} m in [{t0}, {t1}] s",
            travel(&run, t0, t1)
        );
    }
    let lift = travel(&run, 2.0, 4.0) / 2.0;
    let lower = travel(&run, 8.0, 10.0) / 2.0;
    assert!(
        lift < -5e-3 && lower > 5e-3,
        "lift {lift} m/s, lower {lower} m/s"
    );
    // Lowering, the port's sensor reads the pilot-opened valve's outlet, far below the chamber.
    let (p_a, port_a) = (
        mean(&run, "pressure_a", 8.0, 10.0),
        mean(&run, "port_pressure_a", 8.0, 10.0),
    );
    assert!(
        p_a - port_a > 30e5,
        "chamber A {p_a} Pa, port A {port_a} Pa"
    );
}

#[test]
fn the_compensator_keeps_the_lifting_speed_whatever_the_supply() {
    let speed = |supply: f64, margin: f64| {
        let run = crane(&[
            ("supply.pressure", supply),
            ("valve.compensator_margin", margin),
        ]);
        travel(&run, 2.0, 4.0) / 2.0
    };
    let (compensated, raised) = (speed(120e5, 10e5), speed(160e5, 10e5));
    assert!(
        (raised / compensated - 1.0).abs() < 0.01,
        "{compensated} against {raised} m/s"
    );
    let (plain, plain_raised) = (speed(120e5, 0.0), speed(160e5, 0.0));
    assert!(
        plain_raised / plain - 1.0 > 0.1,
        "{plain} against {plain_raised} m/s"
    );
}

#[test]
fn the_cli_refuses_30_t_on_the_boom_with_the_supply_and_area() {
    let dir = std::env::temp_dir().join(format!("hydrowave-big-rigs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/crane_boom.toml");
    let text = std::fs::read_to_string(path)
        .unwrap()
        .replace("\"load.mass\" = 13000.0", "\"load.mass\" = 30000.0");
    let scenario = dir.join("heavy_boom.toml");
    std::fs::write(&scenario, text).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hydrowave"))
        .args([
            "simulate",
            scenario.to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "30 t accepted");
    assert!(
        e.contains("load.mass = 30000 kg") && e.contains("120.0 bar") && e.contains("24603 kg"),
        "{e}"
    );
}

/// The friction a diagnosis searches follows the cylinder: up to a tenth of the boom's full force
/// (120 bar on the 160 mm bore, 241 kN), while the paper's rig keeps the 3 kN its range was
/// sized for.
#[test]
fn the_friction_search_range_follows_the_full_force() {
    use hydrowave::effects::Effect;
    let hi = |p: &Parameters| Effect::CoulombFriction.parameters_on(p)[0].hi;
    let boom = boom(13000.0).unwrap();
    assert!((hi(&boom) - 24127.4).abs() < 1.0, "{}", hi(&boom));
    assert_eq!(hi(&Parameters::default()), 3000.0);
}
