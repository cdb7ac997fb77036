//! The trust suite: recordings made with hidden effects (LuGre friction, a tighter solver, 500 Hz
//! or 1 kHz, sensor noise and 16-bit quantisation, sidecars that never say the effect), two
//! effects at once, DAQ faults, wrong stated values and look-alikes in position-only closed
//! loop. Prints the confusion matrix by verdict and the interval coverage; asserts what issue 8
//! asks: no confidently wrong name, no spurious extra effect, every ambiguous (or rivalled)
//! verdict holds the truth and its next tests (at most two, each designed from the joint diagnosis
//! so far), diagnosed jointly, resolve it; wrong stated values
//! come first among the suspects; faults are never named.
use hydrowave::diagnose::effects::Effect;
use hydrowave::diagnose::next_test::write_csv;
use hydrowave::diagnose::recording::Recording;
use hydrowave::diagnose::select::Verdict;
use hydrowave::diagnose::{diagnose, Diagnosis};
use hydrowave::emulator::{suite, synthesize, trust_suite, InputSignal, Spec};
use hydrowave::model::params::param;
use rayon::prelude::*;
use std::path::Path;

fn run(csvs: &[std::path::PathBuf]) -> Diagnosis {
    let recs: Vec<Recording> = csvs.iter().map(|c| Recording::read(c).unwrap()).collect();
    diagnose(&recs, &|_| {}).unwrap()
}

fn truth_effects(spec: &Spec) -> Vec<Effect> {
    spec.effects.clone()
}

/// Every effect label among the answer and its alternatives.
fn offered(d: &Diagnosis) -> Vec<String> {
    let mut v: Vec<String> = d.named.iter().map(|e| e.name().to_string()).collect();
    for a in &d.selection.alternatives {
        v.extend(
            a.fit
                .hypothesis
                .effects()
                .iter()
                .map(|e| e.name().to_string()),
        );
    }
    v
}

struct Case {
    spec: Spec,
    first: Diagnosis,
    /// The joint diagnosis with the proposed next test, when there was one.
    joint: Option<Diagnosis>,
}

/// Diagnoses the recording, then, while the verdict is contested, plays the proposed next test
/// on the same rig and truth and diagnoses everything so far together (at most `ROUNDS` tests).
fn diagnose_case(spec: &Spec, dir: &Path) -> Case {
    let csv = synthesize(spec, dir).unwrap();
    let first = run(std::slice::from_ref(&csv));
    let mut csvs = vec![csv];
    let mut joint: Option<Diagnosis> = None;
    for round in 1..=ROUNDS {
        let last = joint.as_ref().unwrap_or(&first);
        let Some(t) = last
            .next_test
            .as_ref()
            .filter(|_| round == 1 || contested(last))
        else {
            break;
        };
        let input = dir.join(format!("{}_input{round}.csv", spec.name));
        write_csv(t, &input).unwrap();
        let name = format!("{}_next{round}", spec.name);
        let next = spec.playing(&name, InputSignal::read(&input).unwrap(), round);
        csvs.push(synthesize(&next, dir).unwrap());
        joint = Some(run(&csvs));
    }
    Case {
        spec: spec.clone(),
        first,
        joint,
    }
}

/// Next tests played at most, one after the other.
const ROUNDS: u64 = 2;

fn contested(d: &Diagnosis) -> bool {
    matches!(d.verdict(), Verdict::Ambiguous | Verdict::Inconclusive)
        || (d.verdict() == Verdict::Unexplained && !d.selection.alternatives.is_empty())
}

/// What the suite demands of one case; an empty list is a pass.
fn failures(c: &Case) -> Vec<String> {
    let mut f = vec![];
    let (spec, d) = (&c.spec, &c.first);
    let truth = truth_effects(spec);
    let names: Vec<Effect> = d.named.clone();
    let wrong_value = spec.wrong_stated.map(|w| w.0);
    if d.verdict() == Verdict::Named {
        if wrong_value.is_some() && spec.effects.is_empty() {
            f.push(format!("named {:?} for a wrong stated value", names));
        }
        if names.iter().any(|e| !truth.contains(e)) && !spec.effects.is_empty() {
            f.push(format!(
                "confidently wrong or spurious: named {:?}, truth {:?}",
                names, truth
            ));
        }
        if spec.effects.is_empty() && wrong_value.is_none() {
            f.push(format!("named {:?} on a recording without effect", names));
        }
    }
    if let (Some(w), Some(&e)) = (wrong_value, spec.effects.first()) {
        let after = d
            .selection
            .after_correction
            .as_ref()
            .map(|f| f.hypothesis.effects().to_vec());
        if d.suspects.first().map(|s| s.index) != Some(w) || after != Some(vec![e]) {
            f.push(format!(
                "an effect behind a wrong stated value: suspects {:?}, after correction {after:?}",
                d.suspects.first().map(|s| s.fit.label())
            ));
        }
    }
    if let Some(w) = wrong_value {
        if spec.effects.is_empty() && d.suspects.first().map(|s| s.index) != Some(w) {
            f.push(format!(
                "wrong stated {} is not the first suspect ({:?})",
                hydrowave::model::params::parameter_info(w).name,
                d.suspects.first().map(|s| s.fit.label())
            ));
        }
    }
    if contested(d) && !truth.is_empty() && wrong_value.is_none() {
        let offered = offered(d);
        if !truth
            .iter()
            .all(|t| offered.contains(&t.name().to_string()))
        {
            f.push(format!(
                "{} verdict without the truth {:?} in {:?}",
                d.verdict().name(),
                truth,
                offered
            ));
        }
        match &c.joint {
            None => f.push("no next test for a contested verdict".into()),
            Some(j) => {
                if j.verdict() != Verdict::Named || j.named.first() != truth.first() {
                    f.push(format!(
                        "the next tests did not resolve it: joint verdict {} {:?}, truth {:?}",
                        j.verdict().name(),
                        j.named,
                        truth
                    ));
                }
            }
        }
    }
    f
}

/// Whether the truth of the named effect's main parameter lies in its interval (None when the
/// law differs: LuGre friction is fitted with the Stribeck form).
fn covers(spec: &Spec, d: &Diagnosis) -> Option<bool> {
    let (index, value) = *spec.truths().first()?;
    if index == param::FRICTION_COULOMB
        || spec.effects.len() > 1
        || d.named.first() != spec.effects.first()
    {
        return None;
    }
    let (_, v, (lo, hi)) = d
        .final_fit
        .parameter_values()
        .into_iter()
        .find(|p| p.0 == index)?;
    let ok = lo <= value && value <= hi;
    if !ok {
        println!(
            "{}: truth {value:.4e} outside [{lo:.4e}, {hi:.4e}] (fitted {v:.4e})",
            spec.name
        );
    }
    Some(ok)
}

#[test]
fn diagnosis_is_never_confidently_wrong_and_its_next_test_decides() {
    let dir = std::env::temp_dir().join(format!("hydrowave-trust-{}", std::process::id()));
    let mut specs = suite(8.0);
    specs.extend(trust_suite(8.0));
    let cases: Vec<Case> = specs.par_iter().map(|s| diagnose_case(s, &dir)).collect();
    std::fs::remove_dir_all(&dir).ok();
    println!(
        "\n{:<34} {:>8} {:<12} {:<36} {:<28} joint",
        "recording", "vis.", "verdict", "named", "first suspect"
    );
    let mut all = vec![];
    let verdicts = ["named", "ambiguous", "inconclusive", "unexplained", "none"];
    let mut matrix: std::collections::BTreeMap<String, [usize; 5]> = Default::default();
    let (mut covered, mut intervals) = (0, 0);
    for c in &cases {
        let d = &c.first;
        println!(
            "{:<34} {:>8.2} {:<12} {:<36} {:<28} {}",
            c.spec.name,
            d.noise_ratio,
            d.verdict().name(),
            d.named_label(),
            d.suspects
                .first()
                .map(|s| s.fit.label())
                .unwrap_or_default(),
            c.joint
                .as_ref()
                .map(|j| format!("{} {}", j.verdict().name(), j.named_label()))
                .unwrap_or_default()
        );
        let names: Vec<&str> = c.spec.effects.iter().map(|e| e.name()).collect();
        let truth = match (names.is_empty(), c.spec.wrong_stated) {
            (false, Some(_)) => format!("{} + wrong value", names.join("+")),
            (false, None) => names.join("+"),
            (true, Some(_)) => "wrong stated value".into(),
            (true, None) => "none".into(),
        };
        let col = verdicts
            .iter()
            .position(|v| *v == d.verdict().name())
            .unwrap();
        matrix.entry(truth).or_default()[col] += 1;
        if let Some(ok) = covers(&c.spec, d) {
            intervals += 1;
            covered += ok as usize;
        }
        all.extend(
            failures(c)
                .into_iter()
                .map(|f| format!("{}: {f}", c.spec.name)),
        );
    }
    println!(
        "\nconfusion by verdict (rows: truth)\n{:<40} {:>10} {:>10} {:>13} {:>12} {:>6}",
        "", "named", "ambiguous", "inconclusive", "unexplained", "none"
    );
    for (truth, row) in &matrix {
        println!(
            "{truth:<40} {:>10} {:>10} {:>13} {:>12} {:>6}",
            row[0], row[1], row[2], row[3], row[4]
        );
    }
    println!("95 % intervals holding the true value: {covered} of {intervals}");
    // 95 % nominal: with n intervals, fewer than n - 3 covered is below the binomial 2.5 % tail
    // for the n of this suite (about 20).
    assert!(
        covered + 3 >= intervals,
        "interval coverage {covered}/{intervals}"
    );
    assert!(all.is_empty(), "{}", all.join("\n"));
}
