//! A fit with a bar (`evidence::bar`) is given up once its own Gauss-Newton model says it cannot
//! end below it: the discovery gives up the candidates that could only lose to a fit in hand.
//! A fit that reaches its bar must be the fit made without one, value for value; one given up
//! must be one that, finished, would have lost.
use hydrowave::diagnose::evidence::compare::bar_over;
use hydrowave::diagnose::evidence::fit::{fit, fit_below, Dataset, Fitted};
use hydrowave::diagnose::evidence::hypothesis::Hypothesis;
use hydrowave::effects::Effect;
use hydrowave::emulator::{synthesize, Excitation, Spec};
use hydrowave::recording::Recording;

fn recording() -> Recording {
    let dir = std::env::temp_dir().join(format!("hydrowave-given-up-{}", std::process::id()));
    let spec = Spec {
        name: "given_up".into(),
        effects: vec![Effect::ValveDeadTime],
        magnitude: 1,
        excitation: Excitation::ClosedSteps,
        noise: 1,
        duration_s: 10.0,
        sample_rate_hz: 200.0,
        seed: 4127,
        ..Spec::plain()
    };
    Recording::read(&synthesize(&spec, &dir).unwrap()).unwrap()
}

fn same_fit(a: &Fitted, b: &Fitted) -> bool {
    a.values
        .iter()
        .zip(&b.values)
        .all(|(x, y)| x.to_bits() == y.to_bits())
        && a.bic.to_bits() == b.bic.to_bits()
}

#[test]
fn a_fit_is_given_up_only_when_finished_it_would_have_lost() {
    let recs = [recording()];
    let data = Dataset::new(&recs);
    let nominal = fit(&data, &Hypothesis::Nominal, &[]).unwrap();
    let dead = Hypothesis::Effects(vec![Effect::ValveDeadTime]);
    let winner = fit(&data, &dead, &[]).unwrap();
    assert!(winner.bic < nominal.bic - 100.0, "the dead time is plain");

    // The winner's own bar (beat the nominal model) is within its reach: the same fit.
    let bar = bar_over(&nominal, data.free(&dead).len(), f64::INFINITY);
    let again = fit_below(&data, &dead, &[], Some(bar)).expect("a winner is not given up");
    assert!(same_fit(&again, &winner));

    // Every other effect, made to beat the winner: given up only where it would have lost.
    let mut given_up = 0;
    for e in [
        Effect::CoulombFriction,
        Effect::InternalLeakage,
        Effect::EntrainedAir,
        Effect::SpoolOverlap,
    ] {
        let h = Hypothesis::Effects(vec![e]);
        let bar = bar_over(&nominal, data.free(&h).len(), winner.bic);
        let finished = fit(&data, &h, &[]).unwrap();
        match fit_below(&data, &h, &[], Some(bar)) {
            None => {
                given_up += 1;
                assert!(finished.bic > winner.bic, "{e:?} was given up but wins");
            }
            Some(f) => assert!(same_fit(&f, &finished), "{e:?}: not the fit without a bar"),
        }
    }
    assert!(given_up >= 2, "only {given_up} of 4 losers given up");
}
