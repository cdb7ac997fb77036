//! Long logs are fitted coarse to fine (`Dataset::coarse`): the start and the descent on the
//! first `COARSE_SPAN_S` of the training rows, replayed with kept Jacobians, then one polishing
//! step on all of them; the model a diagnosis carries is descended on all of them from there
//! (`fit::finished`). The values must be the ones a descent on every row finds, within their
//! intervals, and the truth inside; short logs must not be touched.
use hydrowave::diagnose::evidence::fit::{finished, fit, Dataset, COARSE_FROM_S, COARSE_SPAN_S};
use hydrowave::diagnose::evidence::hypothesis::Hypothesis;
use hydrowave::diagnose::evidence::replay::Jacobians;
use hydrowave::effects::Effect;
use hydrowave::emulator::{synthesize, Excitation, Spec};
use hydrowave::model::params::param;
use hydrowave::recording::Recording;

fn recording(name: &str, duration_s: f64, rate_hz: f64) -> Recording {
    let dir = std::env::temp_dir().join(format!("hydrowave-coarse-{}-{name}", std::process::id()));
    let spec = Spec {
        name: name.into(),
        effects: vec![Effect::ValveDeadTime],
        magnitude: 1,
        excitation: Excitation::ClosedSteps,
        noise: 1,
        duration_s,
        sample_rate_hz: rate_hz,
        seed: 977,
        ..Spec::plain()
    };
    let csv = synthesize(&spec, &dir).unwrap();
    Recording::read(&csv).unwrap()
}

#[test]
fn only_a_long_training_span_is_cut_and_its_screen_sees_the_same_rows() {
    // 15 s trains on 10 s: fitted whole, as every suite recording is.
    let short = [recording("short", 15.0, 200.0)];
    assert!(Dataset::new(&short).coarse().is_none());
    // 30 s (a shared tier recording's length) trains on 20 s: the coarse fits and the first
    // screen see its first 8 s.
    let long = [recording("long", 30.0, 200.0)];
    let data = Dataset::new(&long);
    assert!(data.parts[0].rec.time[data.parts[0].train.end - 1] > COARSE_FROM_S);
    let coarse = data.coarse().expect("a 20 s training span is cut");
    assert_eq!(coarse.jacobians, Jacobians::Kept);
    for rows in [&coarse.parts[0].train, &data.parts[0].train_start] {
        let lasts = long[0].time[rows.end - 1] - long[0].time[rows.start];
        assert!(
            lasts <= COARSE_SPAN_S && lasts > COARSE_SPAN_S - 0.01,
            "{lasts}"
        );
    }
    assert_eq!(coarse.parts[0].held, data.parts[0].held);
}

#[test]
fn coarse_to_fine_finds_what_a_descent_on_every_row_finds() {
    let long = [recording("agree", 30.0, 200.0)];
    let data = Dataset::new(&long);
    let mut whole = data.clone();
    whole.coarse_from_s = f64::INFINITY;
    let h = Hypothesis::Effects(vec![Effect::ValveDeadTime]);
    let quick = fit(&data, &h, &[]).unwrap();
    let reference = fit(&whole, &h, &[]).unwrap();
    let dead_time = |f: &hydrowave::diagnose::evidence::fit::Fitted| {
        let (_, v, ci) = f.parameter_values()[0];
        assert_eq!(f.free[0].index, param::VALVE_DEAD_TIME);
        (v, ci)
    };
    let ((v, ci), (v_ref, ci_ref)) = (dead_time(&quick), dead_time(&reference));
    assert!(ci.0 <= v_ref && v_ref <= ci.1, "{v_ref} outside {ci:?}");
    assert!(ci_ref.0 <= v && v <= ci_ref.1, "{v} outside {ci_ref:?}");
    // The emulator's dead time at magnitude 1 (`emulator::truth`).
    let truth = 12e-3;
    assert!(
        ci.0 <= truth && truth <= ci.1,
        "truth {truth} outside {ci:?}"
    );
    // Its held-out prediction is as good as the reference's, to a few per cent of the noise.
    let (a, b) = (quick.held.max_ratio(), reference.held.max_ratio());
    assert!(a <= b * 1.05 + 0.02, "held-out {a} against {b} noise units");
    // Carried, it is descended on every row: as low as the reference's descent there, never
    // above where the polish left it, its value inside the reference's interval.
    let (quick_rss, reference_rss) = (quick.train.rss, reference.train.rss);
    let carried = finished(&data, &quick).unwrap_or(quick);
    assert!(
        carried.train.rss <= quick_rss,
        "{} > {quick_rss}",
        carried.train.rss
    );
    assert!(
        carried.train.rss <= reference_rss * 1.001,
        "{} against the reference's {reference_rss}",
        carried.train.rss
    );
    let (v_carried, _) = dead_time(&carried);
    assert!(ci_ref.0 <= v_carried && v_carried <= ci_ref.1);
    // Fitted whole, there is nothing to finish: the fit stays as it is.
    assert!(finished(&whole, &reference).is_none());
}
