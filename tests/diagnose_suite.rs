//! The trust suite: recordings made with hidden effects (LuGre friction, a tighter solver, 500 Hz
//! or 1 kHz, sensor noise and 16-bit quantisation, sidecars that never say the effect), two and
//! three effects at once, DAQ faults, wrong stated values, look-alikes in position-only closed
//! loop, physics outside the vocabulary, and another rig's logs (100 Hz from mid-run, a
//! pressure-compensated valve, a counterbalance valve). Prints the confusion matrix by verdict, the
//! reliability table of the winners' probabilities and the interval coverage; asserts:
//! no confidently wrong name, no spurious extra effect, every ambiguous (or rivalled) verdict
//! holds the truth and its next tests (at most two, each designed from the joint diagnosis so
//! far), diagnosed jointly, resolve it; wrong stated values come first among the suspects;
//! faults are never named; no effect of the vocabulary is named for physics outside it; the
//! reliability table is within 10 points in every bin of 5 or more reports; and no report's
//! probabilities contradict its verdict or its sentence. An effect beside physics outside the
//! vocabulary (a dead time beside a spool whose rate saturates, a drooping pump behind an
//! accumulator, air beside a drifting friction) is named, never another one, with the held-out
//! position RMS 3x smaller, and its final model is at least as good as the named effect alone.
mod trust;

use hydrowave::diagnose::decision::next_test::write_csv;
use hydrowave::diagnose::decision::verdict::Verdict;
use hydrowave::diagnose::output::report::report_json;
use hydrowave::diagnose::{diagnose, Diagnosis};
use hydrowave::effects::Effect;
use hydrowave::emulator::{
    foreign_suite, mixed_suite, outside_suite, suite, synthesize, trust_suite, InputSignal, Spec,
};
use hydrowave::model::params::{param, parameter_info};
use hydrowave::recording::Recording;
use rayon::prelude::*;
use serde_json::Value;
use std::path::{Path, PathBuf};

fn run(csvs: &[PathBuf]) -> (Diagnosis, Value) {
    let recs: Vec<Recording> = csvs.iter().map(|c| Recording::read(c).unwrap()).collect();
    let d = diagnose(&recs, &|_| {}).unwrap();
    let report = report_json(&d, &recs[0]);
    (d, report)
}

/// Every effect label among the answer and its alternatives.
fn offered(d: &Diagnosis) -> Vec<String> {
    let mut v: Vec<String> = d.named.iter().map(|e| e.name().to_string()).collect();
    for a in &d.selection.alternatives {
        v.extend(
            a.fit
                .iter()
                .flat_map(|f| f.hypothesis.effects())
                .map(|e| e.name().to_string()),
        );
    }
    v
}

struct Case {
    spec: Spec,
    first: Diagnosis,
    /// Every report of the case: the first, then each joint one.
    reports: Vec<(String, Value)>,
    /// The last joint diagnosis with the proposed next tests, when there was one.
    joint: Option<Diagnosis>,
    /// Wall-clock seconds of the case, every round (to see where the suite's time goes).
    seconds: f64,
}

/// Diagnoses the recording, then, while the verdict is contested, plays the proposed next test
/// on the same rig and truth and diagnoses everything so far together (at most `ROUNDS` tests).
fn diagnose_case(spec: &Spec, dir: &Path) -> Case {
    let started = std::time::Instant::now();
    let csv = synthesize(spec, dir).unwrap();
    let (first, report) = run(std::slice::from_ref(&csv));
    let mut reports = vec![(spec.name.clone(), report)];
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
        let (d, report) = run(&csvs);
        reports.push((name, report));
        joint = Some(d);
    }
    Case {
        spec: spec.clone(),
        first,
        reports,
        joint,
        seconds: started.elapsed().as_secs_f64(),
    }
}

/// Next tests played at most, one after the other.
const ROUNDS: u64 = 2;

fn contested(d: &Diagnosis) -> bool {
    matches!(d.verdict(), Verdict::Ambiguous | Verdict::Inconclusive)
        || (d.verdict() == Verdict::Unexplained && !d.selection.alternatives.is_empty())
}

/// What the suite demands of a named verdict.
fn named_failures(spec: &Spec, d: &Diagnosis) -> Vec<String> {
    let mut f = vec![];
    let names = &d.named;
    if d.verdict() != Verdict::Named {
        return f;
    }
    if spec.wrong_stated.is_some() && spec.effects.is_empty() {
        f.push(format!("named {names:?} for a wrong stated value"));
    }
    if !spec.effects.is_empty() && names.iter().any(|e| !spec.effects.contains(e)) {
        f.push(format!(
            "confidently wrong or spurious: named {names:?}, truth {:?}",
            spec.effects
        ));
    }
    if spec.effects.is_empty() && spec.wrong_stated.is_none() {
        f.push(format!("named {names:?} on a recording without effect"));
    }
    f
}

/// What the suite demands of a recording with a wrong stated value.
fn wrong_value_failures(spec: &Spec, d: &Diagnosis) -> Vec<String> {
    let Some((w, _)) = spec.wrong_stated else {
        return vec![];
    };
    let first = d.suspects.first().map(|s| s.index);
    let label = d.suspects.first().map(|s| s.fit.label());
    match spec.effects.first() {
        Some(&e) => {
            let after = d
                .selection
                .after_correction
                .as_ref()
                .map(|f| f.hypothesis.effects().to_vec());
            if first != Some(w) || after != Some(vec![e]) {
                return vec![format!(
                    "an effect behind a wrong stated value: suspects {label:?}, after correction {after:?}"
                )];
            }
        }
        None if first != Some(w) => {
            return vec![format!(
                "wrong stated {} is not the first suspect ({label:?})",
                hydrowave::model::params::parameter_info(w).name
            )]
        }
        None => {}
    }
    vec![]
}

/// What the suite demands of a contested verdict: the truth among the offers, and the next
/// tests resolving it.
fn contested_failures(c: &Case) -> Vec<String> {
    let (spec, d) = (&c.spec, &c.first);
    let truth = &spec.effects;
    if !contested(d) || truth.is_empty() || spec.wrong_stated.is_some() {
        return vec![];
    }
    let mut f = vec![];
    let offered = offered(d);
    if !truth
        .iter()
        .all(|t| offered.contains(&t.name().to_string()))
    {
        f.push(format!(
            "{} verdict without the truth {truth:?} in {offered:?}",
            d.verdict().name()
        ));
    }
    match &c.joint {
        None => f.push("no next test for a contested verdict".into()),
        Some(j) if j.verdict() != Verdict::Named || j.named.first() != truth.first() => {
            f.push(format!(
                "the next tests did not resolve it: joint verdict {} {:?}, truth {truth:?}",
                j.verdict().name(),
                j.named
            ))
        }
        Some(_) => {}
    }
    f
}

/// The held-out position RMS of the nominal model over the final one's.
fn heldout_shrink(d: &Diagnosis) -> f64 {
    let held =
        |f: &hydrowave::diagnose::evidence::fit::Fitted| f.held.channel_ms("position").sqrt();
    held(&d.nominal_fit) / held(&d.final_fit).max(1e-12)
}

/// What the suite demands of physics outside the vocabulary: no effect of it named, and a
/// discovered term in the balance its physics enters that shrinks the held-out position RMS at
/// least 3x (of another rig's hardware, only the first: a term is welcome, not owed).
fn outside_failures(spec: &Spec, d: &Diagnosis) -> Vec<String> {
    let Some(hidden) = spec.hidden.first() else {
        return vec![];
    };
    if !spec.effects.is_empty() {
        return mixed_failures(spec, d);
    }
    let mut f = vec![];
    if !d.named.is_empty() || matches!(d.verdict(), Verdict::Named | Verdict::Ambiguous) {
        f.push(format!(
            "outside the vocabulary, yet {} {:?}",
            d.verdict().name(),
            d.named
        ));
    }
    // Another rig's hardware the sidecar omits is named among the suspects.
    let hardware = hidden.hardware();
    let suspected = d
        .suspects
        .iter()
        .any(|s| hardware.iter().any(|&(i, _)| i == s.index) && s.listed());
    if !hardware.is_empty() && !suspected {
        f.push(format!("{} is not among the suspects", hidden.name()));
    }
    let Some(balance) = hidden.balance().filter(|_| !hidden.foreign_hardware()) else {
        return f;
    };
    let terms = d.final_fit.hypothesis.terms();
    if !terms.iter().any(|t| t.balance == balance) {
        f.push(format!(
            "no discovered term in the {} balance: {}",
            balance.name(),
            d.final_fit.label()
        ));
    }
    if heldout_shrink(d) < 3.0 {
        f.push(format!(
            "the held-out position RMS shrinks only {:.1}x",
            heldout_shrink(d)
        ));
    }
    f
}

/// What the suite demands of an effect beside physics outside the vocabulary, beyond what every
/// report owes (never an effect the rig lacks, a named verdict saying what is still missing):
/// the effect named, the held-out position RMS at least 3x smaller than the nominal model's, and
/// a final model that predicts it at least as well as the named effect's own fit (what it
/// carries beyond the effect only adds).
fn mixed_failures(spec: &Spec, d: &Diagnosis) -> Vec<String> {
    let held =
        |f: &hydrowave::diagnose::evidence::fit::Fitted| f.held.channel_ms("position").sqrt();
    if d.verdict() != Verdict::Named || d.named != spec.effects {
        return vec![format!(
            "{} {:?} for {:?} beside {:?}",
            d.verdict().name(),
            d.named,
            spec.effects,
            spec.hidden
        )];
    }
    let mut f: Vec<String> = (heldout_shrink(d) < 3.0)
        .then(|| {
            format!(
                "the held-out position RMS shrinks only {:.1}x",
                heldout_shrink(d)
            )
        })
        .into_iter()
        .collect();
    f.extend(
        d.singles
            .iter()
            .filter(|s| s.hypothesis.effects().iter().all(|e| d.named.contains(e)))
            .filter(|s| held(&d.final_fit) > 1.05 * held(s))
            .map(|s| {
                format!(
                    "the final model {} predicts the held-out position worse than {} alone ({:.3e} against {:.3e} m)",
                    d.final_fit.label(),
                    s.label(),
                    held(&d.final_fit),
                    held(s)
                )
            }),
    );
    f
}

/// What the suite demands of friction with bristle dynamics (the emulator's is LuGre, bristle
/// stiffness 2e5 N/m: a compliance of 5e-6 m/N) recorded on every channel: named, the bristles
/// found within a factor 2 where the rigid form leaves a residual, and a 3x held-out position
/// shrink where the nominal model misses it by 4x the noise or more.
fn bristle_failures(spec: &Spec, d: &Diagnosis) -> Vec<String> {
    let plain = spec.hidden.is_empty() && spec.wrong_stated.is_none() && !spec.position_only;
    if spec.effects != [Effect::CoulombFriction] || !plain || !spec.name.starts_with("coulomb") {
        return vec![];
    }
    if d.verdict() != Verdict::Named || d.named != spec.effects {
        return vec![format!(
            "friction on bristles: {} {:?}",
            d.verdict().name(),
            d.named
        )];
    }
    let mut f = vec![];
    let compliance = d.final_fit.params.get(param::FRICTION_BRISTLE_COMPLIANCE);
    if compliance > 0.0 && !(2.5e-6..=1e-5).contains(&compliance) {
        f.push(format!(
            "bristle compliance {compliance:.3e} m/N, truth 5e-6"
        ));
    }
    let nominal = d.nominal_fit.held.channel_ms("position").sqrt();
    if nominal >= 4.0 && heldout_shrink(d) < 3.0 {
        f.push(format!(
            "friction on bristles: the held-out position RMS shrinks only {:.1}x",
            heldout_shrink(d)
        ));
    }
    f
}

/// The discovered terms of the final model, with the truth they stand for.
fn print_discovered(c: &Case, report: &Value) {
    for t in report["discovered"].as_array().into_iter().flatten() {
        println!(
            "  {:<32} truth {:?}\n    {} {}: {}; coefficients {}; held-out gain {:.1}x",
            c.spec.name,
            c.spec.hidden,
            t["balance"].as_str().unwrap_or(""),
            t["form"].as_str().unwrap_or(""),
            t["description"].as_str().unwrap_or(""),
            t["coefficients"],
            t["heldout_gain"].as_f64().unwrap_or(0.0)
        );
    }
    if c.spec.outside_vocabulary() {
        println!(
            "    held-out position RMS {:.1}x smaller than the nominal model's",
            heldout_shrink(&c.first)
        );
    }
}

/// What every report must hold, whatever the case: the final model never worse than the nominal
/// one in any channel's held-out residual, nothing carried at a bound or with zero in its
/// interval, no two carried terms acting alike, no declared value reported as calibrated at the
/// middle of its range (where the calibration starts), and a named verdict that leaves a
/// residual says what is still missing.
fn report_failures(d: &Diagnosis) -> Vec<String> {
    use hydrowave::diagnose::{evidence::compare, search::discover};
    let mut f = vec![];
    if d.changes_model() && !compare::never_worse(&d.final_fit, &d.nominal_fit) {
        f.push(format!(
            "the final model {} predicts a channel's held-out rows worse than the nominal one",
            d.final_fit.label()
        ));
    }
    let at_bound = d.bounds_reached();
    if d.changes_model() && !at_bound.is_empty() {
        f.push(format!("carried at a bound: {at_bound:?}"));
    }
    for (t, slot) in d.final_fit.hypothesis.term_slots() {
        if d.final_fit.at_either_bound(slot + 1) {
            f.push(format!("a discovered term carried at its bound: {t:?}"));
        }
        if d.final_fit.interval_contains_zero(slot + 1) {
            f.push(format!(
                "a discovered term carried with zero in its interval: {t:?}"
            ));
        }
    }
    if let Some(a) = d
        .carried_discovery()
        .and_then(|x| x.largest_alikeness)
        .filter(|a| *a > discover::ALIKE)
    {
        f.push(format!("two carried terms act alike (|cos| = {a:.3})"));
    }
    for p in &d.final_fit.free {
        let v = d.final_fit.params.get(p.index);
        let calibrated =
            d.uncertain_indices().contains(&p.index) && !d.final_fit.undetermined(p.index);
        if calibrated && (v - 0.5 * (p.lo + p.hi)).abs() < 1e-6 * (p.hi - p.lo) {
            f.push(format!(
                "calibrated at the middle of its range: parameter {} = {v}",
                p.index
            ));
        }
    }
    if d.verdict() == Verdict::Named
        && compare::leaves_residual(&d.final_fit)
        && !d.selection.reason.contains("still missing")
    {
        f.push("named with a residual left, but the reason does not say what is missing".into());
    }
    f
}

/// What the suite demands of one case; an empty list is a pass.
fn failures(c: &Case) -> Vec<String> {
    let mut f = report_failures(&c.first);
    f.extend(named_failures(&c.spec, &c.first));
    f.extend(wrong_value_failures(&c.spec, &c.first));
    f.extend(contested_failures(c));
    f.extend(outside_failures(&c.spec, &c.first));
    f.extend(bristle_failures(&c.spec, &c.first));
    let declared: Vec<&str> = c
        .first
        .uncertain_indices()
        .into_iter()
        .map(|i| parameter_info(i).name)
        .collect();
    for (name, report) in &c.reports {
        if let Some(why) = trust::contradiction(report) {
            f.push(format!("{name}: {why}"));
        }
        if let Some(why) = trust::unaccounted(report, &declared) {
            f.push(format!("{name}: {why}"));
        }
    }
    f
}

/// Whether the truth of the named effect's main parameter lies in its interval (None when the
/// law differs: LuGre friction is fitted with the Stribeck form; or physics outside the
/// vocabulary beside the effect shares its signature).
fn covers(spec: &Spec, d: &Diagnosis) -> Option<bool> {
    let (index, value) = *spec.truths().first()?;
    if index == param::FRICTION_COULOMB
        || spec.effects.len() > 1
        || spec.outside_vocabulary()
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

/// The per-channel residuals (noise units RMS) of the most probable hypotheses, to study a case.
fn print_detail(d: &Diagnosis) {
    let fits = d
        .singles
        .iter()
        .chain(&d.structures.chain)
        .chain(&d.structures.tried)
        .chain(d.suspects.iter().map(|s| &s.fit))
        .chain(std::iter::once(&d.nominal_fit));
    for w in d.selection.probabilities.iter().take(5) {
        let ms = fits
            .clone()
            .find(|f| f.label() == w.label)
            .map(|f| {
                f.window
                    .per_channel
                    .iter()
                    .map(|c| format!("{} {:.2}", c.0, c.1.sqrt()))
                    .collect::<Vec<_>>()
                    .join(", ")
            })
            .unwrap_or_default();
        println!(
            "      {:<48} {:.3} {:?}  {ms}",
            w.label, w.probability, w.standing
        );
    }
    for f in d.structures.tried.iter().chain(&d.singles) {
        println!(
            "      tried {:<42} bic {:.0}  worst {:.2}  {:?}",
            f.label(),
            f.bic,
            f.window.max_ratio(),
            f.parameter_values().iter().map(|p| p.1).collect::<Vec<_>>()
        );
    }
}

fn print_case(c: &Case, bet: &trust::Bet) {
    let d = &c.first;
    if std::env::var("HYDROWAVE_SUITE_ONLY").is_ok() {
        print_detail(d);
    }
    println!(
        "{:<34} {:>5.0} {:>8.2} {:>6.2} {:<12} {:<36} {:<28} {:>6.3} {:<5} {}",
        c.spec.name,
        c.seconds,
        d.noise_ratio,
        d.still_missing.1,
        d.verdict().name(),
        d.named_label(),
        bet.winner,
        bet.probability,
        if bet.right { "right" } else { "WRONG" },
        c.joint
            .as_ref()
            .map(|j| format!("{} {}", j.verdict().name(), j.named_label()))
            .unwrap_or_default()
    );
}

fn print_confusion(cases: &[Case]) {
    let verdicts = ["named", "ambiguous", "inconclusive", "unexplained", "none"];
    let mut matrix: std::collections::BTreeMap<String, [usize; 5]> = Default::default();
    for c in cases {
        let col = verdicts
            .iter()
            .position(|v| *v == c.first.verdict().name())
            .unwrap();
        matrix.entry(trust::truth_label(&c.spec)).or_default()[col] += 1;
    }
    println!(
        "\nconfusion by verdict (rows: truth)\n{:<48} {:>6} {:>10} {:>13} {:>12} {:>5}",
        "", "named", "ambiguous", "inconclusive", "unexplained", "none"
    );
    for (truth, row) in &matrix {
        println!(
            "{truth:<48} {:>6} {:>10} {:>13} {:>12} {:>5}",
            row[0], row[1], row[2], row[3], row[4]
        );
    }
}

/// Prints the reliability table; returns the bins it fails (5 or more reports, more than 10
/// points from their mean stated probability).
fn reliability(bets: &[trust::Bet]) -> Vec<String> {
    println!("\nreliability of the winners' probabilities ({} reports)\n     bin  reports  mean p  share right", bets.len());
    let mut bad = vec![];
    for b in trust::reliability(bets) {
        println!(
            "{:.1}-{:.1} {:>8} {:>7.3} {:>12.3}",
            b.lo, b.hi, b.reports, b.mean_probability, b.share_right
        );
        if b.reports >= 5 && (b.share_right - b.mean_probability).abs() > 0.10 {
            bad.push(format!(
                "reliability bin {:.1}-{:.1}: {} reports at p {:.3}, {:.3} right",
                b.lo, b.hi, b.reports, b.mean_probability, b.share_right
            ));
        }
    }
    bad
}

/// The bets as CSV, for benches/reliability.py (scripts/bench plots them).
fn write_bets(dir: &Path, bets: &[trust::Bet]) {
    std::fs::create_dir_all(dir).unwrap();
    let mut text = String::from("report,winner,probability,right\n");
    for b in bets {
        text.push_str(&format!(
            "{},{},{},{}\n",
            b.report, b.winner, b.probability, b.right
        ));
    }
    std::fs::write(dir.join("bets.csv"), text).unwrap();
}

#[test]
fn diagnosis_is_never_confidently_wrong_and_its_probabilities_mean_what_they_say() {
    let dir = std::env::temp_dir().join(format!("hydrowave-trust-{}", std::process::id()));
    let mut specs = suite(8.0);
    specs.extend(trust_suite(8.0));
    specs.extend(outside_suite(8.0));
    specs.extend(foreign_suite(8.0));
    specs.extend(mixed_suite(8.0));
    // HYDROWAVE_SUITE_ONLY=name runs the cases whose name holds it (to study them; the
    // reliability assertion then sees only those).
    if let Ok(only) = std::env::var("HYDROWAVE_SUITE_ONLY") {
        specs.retain(|s| s.name.contains(&only));
    }
    let cases: Vec<Case> = specs.par_iter().map(|s| diagnose_case(s, &dir)).collect();
    std::fs::remove_dir_all(&dir).ok();
    println!(
        "\n{:<34} {:>5} {:>8} {:>6} {:<12} {:<36} {:<28} {:>6} {:<5} joint",
        "recording", "s", "vis.", "left", "verdict", "named", "winner", "p", ""
    );
    let mut all = vec![];
    let mut bets = vec![];
    let (mut covered, mut intervals) = (0, 0);
    for c in &cases {
        let truth = trust::truth_label(&c.spec);
        let case_bets: Vec<trust::Bet> = c
            .reports
            .iter()
            .map(|(name, r)| trust::bet(name, r, &truth))
            .collect();
        print_case(c, &case_bets[0]);
        bets.extend(case_bets);
        if let Some(ok) = covers(&c.spec, &c.first) {
            intervals += 1;
            covered += ok as usize;
        }
        all.extend(
            failures(c)
                .into_iter()
                .map(|f| format!("{}: {f}", c.spec.name)),
        );
    }
    if let Ok(dir) = std::env::var("HYDROWAVE_TRUST_OUT") {
        write_bets(Path::new(&dir), &bets);
    }
    print_confusion(&cases);
    println!("\ndiscovered beyond the vocabulary");
    for c in &cases {
        print_discovered(c, &c.reports[0].1);
    }
    all.extend(reliability(&bets));
    println!("95 % intervals holding the true value: {covered} of {intervals}");
    // 95 % nominal: with n intervals, fewer than n - 3 covered is below the binomial 2.5 % tail
    // for the n of this suite (about 20).
    assert!(
        covered + 3 >= intervals,
        "interval coverage {covered}/{intervals}"
    );
    assert!(all.is_empty(), "{}", all.join("\n"));
}
