//! Replays taken along another's integration steps (`replay::replay_along`), which a fit's
//! finite-difference columns are made of: the leading replay is the plain one bit for bit, a
//! follower's trace is its own integration's to within the tolerance's position error, and a
//! column of differences taken along is the column of replays made alone (a 2 % change, so
//! that the alone column's own step-size noise, some 5e-8 m, is small beside it). A follower whose
//! step fails its error test stays along (that interval integrated on its own); one whose
//! timing differs (another dead time moves the command's breakpoints) is not taken along.
use hydrowave::diagnose::evidence::replay::{replay, replay_along, Jacobians, Trace};
use hydrowave::effects::Effect;
use hydrowave::emulator::{synthesize, Excitation, Spec};
use hydrowave::model::Parameters;
use hydrowave::recording::Recording;
use hydrowave::simulator::STATED_POSITION_ERROR_M;

fn recording(excitation: Excitation, seed: u64) -> Recording {
    let dir = std::env::temp_dir().join(format!("hydrowave-along-{}-{seed}", std::process::id()));
    let spec = Spec {
        name: format!("along_{seed}"),
        effects: vec![Effect::CoulombFriction],
        magnitude: 1,
        excitation,
        noise: 1,
        duration_s: 6.0,
        sample_rate_hz: 1000.0,
        seed,
        ..Spec::plain()
    };
    Recording::read(&synthesize(&spec, &dir).unwrap()).unwrap()
}

fn scaled(p: &Parameters, name: &str, factor: f64) -> Parameters {
    let mut q = p.clone();
    q.set_by_name(name, factor * p.get_by_name(name).unwrap())
        .unwrap();
    q
}

fn largest_gap(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn bits(t: &Trace) -> Vec<u64> {
    [&t.position, &t.pressure_a, &t.pressure_b, &t.command]
        .iter()
        .flat_map(|c| c.iter().map(|v| v.to_bits()))
        .collect()
}

const PERTURBED: [&str; 5] = [
    "load.mass",
    "load.viscous_friction",
    "valve.omega_n",
    "cylinder.bore",
    "fluid.bulk_modulus",
];

#[test]
fn a_followed_replay_is_its_own_integration_and_its_column_the_alone_column() {
    for (excitation, seed) in [(Excitation::ClosedSteps, 36), (Excitation::OpenSteps, 37)] {
        let rec = recording(excitation, seed);
        let p0 = rec.params.clone();
        let others: Vec<Parameters> = PERTURBED.iter().map(|n| scaled(&p0, n, 1.02)).collect();
        let refs: Vec<&Parameters> = others.iter().collect();
        let n = rec.len();
        let (lead, followed) = replay_along(&rec, &p0, &refs, n, Jacobians::EveryStep).unwrap();
        let alone = replay(&rec, &p0, n).unwrap();
        assert_eq!(bits(&lead), bits(&alone), "the leader is the plain replay");
        for ((name, other), along) in PERTURBED.iter().zip(&others).zip(&followed) {
            let along = along
                .as_ref()
                .unwrap_or_else(|| panic!("{name} taken along"));
            let own = replay(&rec, other, n).unwrap();
            let gap = largest_gap(&along.position, &own.position);
            assert!(gap < STATED_POSITION_ERROR_M, "{name}: {gap:e} m");
            let (col_along, col_own): (Vec<f64>, Vec<f64>) = (0..n)
                .map(|k| {
                    (
                        along.position[k] - lead.position[k],
                        own.position[k] - alone.position[k],
                    )
                })
                .unzip();
            let dot: f64 = col_along.iter().zip(&col_own).map(|(a, b)| a * b).sum();
            let norm = |c: &[f64]| c.iter().map(|v| v * v).sum::<f64>().sqrt();
            let (na, no) = (norm(&col_along), norm(&col_own));
            assert!(no > 0.0, "{name} moves the rod");
            assert!(
                dot / (na * no) > 0.999,
                "{name}: cosine {}",
                dot / (na * no)
            );
            assert!(
                (na / no - 1.0).abs() < 0.01,
                "{name}: size ratio {}",
                na / no
            );
        }
    }
}

#[test]
fn a_replay_of_another_timing_is_not_taken_along() {
    let rec = recording(Excitation::OpenSteps, 38);
    let p0 = rec.params.clone();
    let mut later = p0.clone();
    later.set_by_name("valve.dead_time", 0.0123).unwrap();
    let mass = scaled(&p0, "load.mass", 1.01);
    let (_, followed) =
        replay_along(&rec, &p0, &[&later, &mass], rec.len(), Jacobians::EveryStep).unwrap();
    assert!(
        followed[0].is_none(),
        "another dead time, other breakpoints"
    );
    assert!(followed[1].is_some(), "the mass changes no breakpoint");
}

#[test]
fn a_follower_whose_step_fails_stays_along_and_its_column_the_alone_column() {
    // Tier 2 rec07 of the independent recordings (Coulomb friction and a 19 ms dead time, open
    // loop) at its diagnosis's fit: the leader's steps failed the error test of every follower
    // of that fit's Jacobian at some instant of the first 0.3 s (a breakaway), and each was then
    // replayed alone. A follower now integrates such an interval on its own and follows again
    // from the next one. Around the breakaway the response to a 1 % change is itself
    // nonlinear by some 5 um (a 0.5 % change, doubled, differs by that much, taken along or
    // alone), so the column is compared as a whole: the alone column's direction and size.
    let csv = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/independent/tier2/rec07.csv");
    let rec = Recording::read(&csv).unwrap();
    let mut p0 = rec.params.clone();
    for (name, value) in [
        ("friction.coulomb", 253.0),
        ("friction.static", 541.0),
        ("valve.dead_time", 0.0186),
        ("fluid.bulk_modulus", 1.29e9),
        ("valve.discharge_coefficient", 0.704),
    ] {
        p0.set_by_name(name, value).unwrap();
    }
    let n = rec.len();
    let lead = replay(&rec, &p0, n).unwrap();
    let column = |t: &Trace| -> Vec<f64> {
        t.position
            .iter()
            .zip(&lead.position)
            .map(|(a, b)| a - b)
            .collect()
    };
    let norm = |c: &[f64]| c.iter().map(|v| v * v).sum::<f64>().sqrt();
    for name in [
        "friction.coulomb",
        "fluid.bulk_modulus",
        "load.mass",
        "valve.omega_n",
    ] {
        let other = scaled(&p0, name, 1.01);
        let (_, followed) = replay_along(&rec, &p0, &[&other], n, Jacobians::EveryStep).unwrap();
        let along = followed[0]
            .as_ref()
            .unwrap_or_else(|| panic!("{name} taken along"));
        let (a, o) = (column(along), column(&replay(&rec, &other, n).unwrap()));
        let cosine = a.iter().zip(&o).map(|(x, y)| x * y).sum::<f64>() / (norm(&a) * norm(&o));
        assert!(cosine > 0.99, "{name}: cosine {cosine}");
        let ratio = norm(&a) / norm(&o);
        assert!((ratio - 1.0).abs() < 0.05, "{name}: size ratio {ratio}");
    }
}
