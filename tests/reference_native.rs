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
