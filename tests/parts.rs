//! Every part of a final model checked by taking it out: the held-out rows' RMS per channel with
//! the part and without it, in the report and on the page.
use hydrowave::diagnose::diagnose;
use hydrowave::diagnose::evidence::parts::PartKind;
use hydrowave::diagnose::output::report::report_json;
use hydrowave::effects::Effect;
use hydrowave::emulator::{synthesize, Excitation, Spec};
use hydrowave::recording::Recording;

fn recording(spec: &Spec) -> Recording {
    let dir = std::env::temp_dir().join(format!("hydrowave-parts-{}", std::process::id()));
    Recording::read(&synthesize(spec, &dir).unwrap()).unwrap()
}

/// The held-out position RMS over noise of `part` (with it, without it).
fn position(d: &hydrowave::diagnose::Diagnosis, part: &str) -> (f64, f64) {
    let p = d.parts.iter().find(|p| p.part == part).unwrap();
    let c = p.channels.iter().find(|c| c.0 == "position").unwrap();
    (c.1, c.2)
}

#[test]
fn each_of_three_named_effects_is_worth_its_place_on_the_held_out_rows() {
    let spec = Spec {
        name: "parts_triple".into(),
        effects: vec![
            Effect::ValveDeadTime,
            Effect::InternalLeakage,
            Effect::SupplyPressureDroop,
        ],
        magnitude: 1,
        seed: 1213,
        ..Spec::plain()
    };
    let rec = recording(&spec);
    let d = diagnose(std::slice::from_ref(&rec), &|_: &str| {}).unwrap();
    assert_eq!(d.named.len(), 3, "{:?}", d.named);
    assert_eq!(d.parts.len(), 3, "{:?}", d.parts);
    for e in &spec.effects {
        let (with, without) = position(&d, e.name());
        assert!(without > 3.0 * with, "{}: {with} -> {without}", e.name());
    }
    assert!(d.parts.iter().all(|p| p.kind == PartKind::Effect));
    let r = report_json(&d, &rec);
    assert_eq!(r["parts"].as_array().unwrap().len(), 3);
    assert_eq!(r["parts"][0]["kind"], "effect");
    assert!(
        r["parts"][0]["heldout_rms_over_noise"]["supply_pressure"]["without"]
            .as_f64()
            .unwrap()
            > 3.0
    );
}

#[test]
fn a_calibration_is_a_part_too() {
    let spec = Spec {
        name: "parts_calibrated".into(),
        effects: vec![Effect::ValveDeadTime],
        magnitude: 1,
        excitation: Excitation::OpenSteps,
        uncertain_viscous: true,
        seed: 77,
        ..Spec::plain()
    };
    let rec = recording(&spec);
    let d = diagnose(std::slice::from_ref(&rec), &|_: &str| {}).unwrap();
    assert_eq!(d.named, vec![Effect::ValveDeadTime]);
    let (with, without) = position(&d, "calibrated declared values");
    assert!(without > with, "{with} -> {without}");
    let (with, without) = position(&d, "valve_dead_time");
    assert!(without > 3.0 * with, "{with} -> {without}");
}
