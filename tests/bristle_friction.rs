//! Friction on bristles (LuGre): the model's own form against its definition and against the
//! emulator's independent implementation of it.
use hydrowave::diagnose::evidence::replay::replay;
use hydrowave::effects::Effect;
use hydrowave::emulator::{synthesize, Excitation, Spec};
use hydrowave::model::rod::Rod;
use hydrowave::model::{param, Parameters};
use hydrowave::recording::Recording;

fn rod(compliance: f64) -> Rod {
    let mut p = Parameters::default();
    p.set(param::FRICTION_COULOMB, 200.0).unwrap();
    p.set(param::FRICTION_STATIC, 300.0).unwrap();
    p.set(param::FRICTION_BRISTLE_COMPLIANCE, compliance)
        .unwrap();
    p.set(param::FRICTION_BRISTLE_DAMPING, 1000.0).unwrap();
    Rod::new(&p)
}

#[test]
fn sliding_settles_on_the_stribeck_curve_and_reversal_passes_a_spring() {
    let r = rod(5e-6);
    for v in [-0.2, -0.01, 0.003, 0.05] {
        // At steady sliding dz/dt = 0: z = c g(v) sign(v), and the force is the Stribeck curve.
        let g = 200.0 + 100.0 * (-(v / 0.01f64).powi(2)).exp();
        let z = 5e-6 * g * f64::signum(v);
        let (force, rate) = r.friction(v, z);
        assert!(rate.abs() < 1e-12, "v {v}: dz/dt {rate}");
        assert!(
            (force - g * v.signum()).abs() < 1e-9,
            "v {v}: {force} N, g {g}"
        );
        // Rigid bristles give the same force (their tanh is saturated here).
        let (rigid, _) = rod(0.0).friction(v, 0.0);
        assert!((rigid - force).abs() < 1e-6 * g, "{rigid} against {force}");
    }
    // At rest the bristles are a spring of stiffness 1/c: 0.1 mm of deflection holds 20 N.
    let (held, rate) = r.friction(0.0, 1e-4);
    assert_eq!(rate, 0.0);
    assert!((held - 20.0).abs() < 1e-9, "{held}");
}

#[test]
fn the_models_bristles_reproduce_the_emulators_lugre_friction() {
    // The emulator's coulomb_friction truth is LuGre (sigma_0 = 2e5 N/m, sigma_1 = 2000 N s/m,
    // F_C = 400 N, F_S = 560 N, v_S = 5 mm/s), integrated beside the rig in its own code.
    let spec = Spec {
        name: "bristles".into(),
        effects: vec![Effect::CoulombFriction],
        magnitude: 1,
        excitation: Excitation::OpenTriangle,
        duration_s: 12.0,
        seed: 77,
        ..Spec::plain()
    };
    let dir = std::env::temp_dir().join(format!("hydrowave-bristles-{}", std::process::id()));
    let rec = Recording::read(&synthesize(&spec, &dir).unwrap()).unwrap();
    let mut p = rec.params.clone();
    let set = |p: &mut Parameters, i, v| p.set(i, v).unwrap();
    set(&mut p, param::FRICTION_COULOMB, 400.0);
    set(&mut p, param::FRICTION_STATIC, 560.0);
    set(&mut p, param::FRICTION_STRIBECK_VELOCITY, 0.005);
    let rms_over_noise = |p: &Parameters, channel: &str| {
        let t = replay(&rec, p, rec.len()).unwrap();
        let model = t.channel(channel).unwrap();
        let measured = rec.channel(channel).unwrap();
        let n = measured.len() as f64;
        let ss: f64 = measured
            .iter()
            .zip(model)
            .map(|(a, b)| (a - b).powi(2))
            .sum();
        (ss / n).sqrt() / rec.noise(channel)
    };
    let stribeck = rms_over_noise(&p, "pressure_b");
    set(&mut p, param::FRICTION_BRISTLE_COMPLIANCE, 5e-6);
    set(&mut p, param::FRICTION_BRISTLE_DAMPING, 2000.0);
    let bristles = rms_over_noise(&p, "pressure_b");
    let position = rms_over_noise(&p, "position");
    assert!(bristles < 1.3 && position < 1.3, "{bristles}, {position}");
    assert!(
        stribeck > 3.0 * bristles,
        "Stribeck {stribeck}, bristles {bristles}"
    );
}
