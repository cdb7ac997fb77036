//! The discovery's first screen against what the fits see: it replays with the Jacobian kept
//! (`Jacobians::Kept`) and differences a probe with its base replayed alike, so its column of
//! the fit's Jacobian must be the every-step replays' column; it ranks by the first half of the
//! training rows only where that half lasts `SCREEN_START_MIN_S`.
use hydrowave::diagnose::evidence::fit::{Dataset, Rows, SCREEN_START_MIN_S};
use hydrowave::diagnose::evidence::hypothesis::Hypothesis;
use hydrowave::diagnose::evidence::replay::Jacobians;
use hydrowave::effects::Effect;
use hydrowave::emulator::{synthesize, Excitation, Spec};
use hydrowave::recording::Recording;
use nalgebra::DVector;

fn recording(name: &str, effect: Effect, duration_s: f64) -> Recording {
    let dir = std::env::temp_dir().join(format!("hydrowave-screen-{}", std::process::id()));
    let spec = Spec {
        name: name.into(),
        effects: vec![effect],
        magnitude: 1,
        excitation: Excitation::ClosedSteps,
        noise: 1,
        duration_s,
        sample_rate_hz: 1000.0,
        seed: 4242,
        ..Spec::plain()
    };
    let csv = synthesize(&spec, &dir).unwrap();
    Recording::read(&csv).unwrap()
}

fn cosine(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    a.dot(b) / (a.norm() * b.norm())
}

/// The column of one effect parameter, by replays with a kept Jacobian and by the fits' own:
/// the same direction and size to well within what a ranking could notice.
#[test]
fn a_screens_column_is_the_fits_column() {
    let rec = recording("screen_leakage", Effect::InternalLeakage, 8.0);
    let recs = [rec];
    let data = Dataset::new(&recs);
    let h = Hypothesis::Effects(vec![Effect::InternalLeakage]);
    let free = data.free(&h);
    let at = |p: f64| -> Vec<f64> {
        free.iter()
            .map(|f| f.lo + p * (f.hi - f.lo))
            .collect::<Vec<f64>>()
    };
    let (v0, v1) = (at(0.3), at(0.31));
    let delta = v1[0] - v0[0];
    let column = |jacobians: Jacobians| {
        let at = |v: &[f64]| {
            data.replayed_residuals(&h, &free, v, Rows::Train, jacobians)
                .expect("the leakage rig replays")
        };
        (at(&v1) - at(&v0)) / delta
    };
    let (kept, fits) = (column(Jacobians::Kept), column(Jacobians::EveryStep));
    let (cos, ratio) = (cosine(&kept, &fits), kept.norm() / fits.norm());
    assert!(fits.norm() > 0.0, "the parameter moves the prediction");
    assert!(cos > 0.9999, "cosine {cos}");
    assert!((ratio - 1.0).abs() < 1e-3, "norm ratio {ratio}");
}

/// A 30 s log at 1 kHz trains on 20 000 rows: the first screen ranks by the first 8 s of them
/// (`COARSE_SPAN_S`, what its coarse fits see; half of them would last 10 s); a 12 s log's half
/// would last 4 s, under the minimum, so its first screen takes them all.
#[test]
fn a_first_screen_takes_half_the_training_rows_where_that_lasts() {
    let long = [recording("screen_long", Effect::ValveDeadTime, 30.0)];
    let part = &Dataset::new(&long).parts[0];
    assert_eq!((part.train.len(), part.train_start.len()), (20000, 8001));
    let lasts = long[0].time[part.train_start.end] - long[0].time[0];
    assert!(lasts >= SCREEN_START_MIN_S, "{lasts}");
    let short = [recording("screen_short", Effect::ValveDeadTime, 12.0)];
    let part = &Dataset::new(&short).parts[0];
    assert_eq!(part.train_start, part.train);
}

/// A replay that does not run gives no residuals at all: a failed simulation's stand-in (one
/// large constant at every row) differenced with its base is no column, and it once ranked every
/// failing probe first with the same "drop".
#[test]
fn a_replay_that_does_not_run_gives_no_residuals_to_screen_with() {
    let recs = [recording("screen_fails", Effect::InternalLeakage, 4.0)];
    let mut data = Dataset::new(&recs);
    let h = Hypothesis::Effects(vec![Effect::InternalLeakage]);
    let free = data.free(&h);
    let mid: Vec<f64> = free.iter().map(|f| 0.5 * (f.lo + f.hi)).collect();
    let runs = data.replayed_residuals(&h, &free, &mid, Rows::TrainStart, Jacobians::Kept);
    let rows = data.residuals(None, Rows::TrainStart).len();
    assert_eq!(runs.map(|r| r.len()), Some(rows));
    let cancelled = std::sync::atomic::AtomicBool::new(true);
    data.cancel = Some(&cancelled);
    let stopped = data.replayed_residuals(&h, &free, &mid, Rows::TrainStart, Jacobians::Kept);
    assert!(stopped.is_none());
    assert_eq!(
        data.residuals(None, Rows::TrainStart).max(),
        1e4,
        "the fits' stand-in"
    );
}
