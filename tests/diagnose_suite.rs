//! The hidden-effect suite: recordings made with one effect switched on (LuGre friction, a
//! tighter solver, 500 Hz or 1 kHz, sensor noise and 16-bit quantisation, sidecars that do not
//! say the effect), diagnosed by the workflow. Prints the confusion matrix, false positives on
//! `none`, parameter recovery and the RMS ratios; asserts what issue 4 asks.
use hydrowave::diagnose::effects::Effect;
use hydrowave::diagnose::recording::Recording;
use hydrowave::diagnose::synth::{suite, synthesize};
use hydrowave::diagnose::{diagnose, NONE_RATIO};
use rayon::prelude::*;

fn truth_value(effect: Effect, magnitude: usize) -> Option<(&'static str, f64)> {
    let pick = |a: f64, b: f64| if magnitude == 0 { a } else { b };
    Some(match effect {
        Effect::CoulombFriction => ("friction.coulomb", pick(150.0, 400.0)),
        Effect::ValveDeadTime => ("valve.dead_time", pick(4e-3, 12e-3)),
        Effect::SpoolOverlap => ("valve.overlap", pick(40e-6, 120e-6)),
        Effect::InternalLeakage => ("cylinder.internal_leakage", pick(3e-12, 2e-11)),
        Effect::EntrainedAir => ("fluid.air_fraction", pick(0.01, 0.05)),
        Effect::SupplyPressureDroop => ("supply.pump_flow", pick(1.5e-4, 0.8e-4)),
    })
}

#[test]
fn hidden_effects_are_named_fitted_and_the_gap_shrinks() {
    let dir = std::env::temp_dir().join(format!("hydrowave-suite-{}", std::process::id()));
    let specs = suite(8.0);
    let results: Vec<_> = specs
        .par_iter()
        .map(|spec| {
            let csv = synthesize(spec, &dir).unwrap();
            let rec = Recording::read(&csv).unwrap();
            let d = diagnose(&rec, &|_| {}).unwrap();
            (spec.clone(), d)
        })
        .collect();
    let _ = std::fs::remove_dir_all(&dir);

    let labels: Vec<&str> = hydrowave::diagnose::effects::ALL
        .iter()
        .map(|e| e.name())
        .chain(["none"])
        .collect();
    let mut matrix = vec![vec![0usize; labels.len()]; labels.len()];
    let idx = |name: &str| labels.iter().position(|l| *l == name).unwrap();
    println!(
        "\n{:<34} {:>7} {:>10} {:>10} {:>7}  named (first)            fitted vs truth",
        "recording", "vis.", "RMS0 [mm]", "RMS1 [mm]", "ratio"
    );
    let mut failures = vec![];
    for (spec, d) in &results {
        let truth = spec.effect.map(|e| e.name()).unwrap_or("none");
        let first = d.named.first().map(|e| e.name()).unwrap_or("none");
        matrix[idx(truth)][idx(first)] += 1;
        let ratio = d.baseline.position_rms / d.final_metrics.position_rms;
        let recovery = spec
            .effect
            .and_then(|e| truth_value(e, spec.magnitude))
            .and_then(|(k, v)| {
                d.fitted.iter().find(|f| f.0 == k).map(|f| {
                    format!(
                        "{k} {:.3e} vs {v:.3e} ({:+.0} %)",
                        f.1,
                        100.0 * (f.1 / v - 1.0)
                    )
                })
            });
        println!(
            "{:<34} {:>7.2} {:>10.4} {:>10.4} {:>7.1}  {:<24} {}",
            spec.name,
            d.noise_ratio,
            d.baseline.position_rms * 1e3,
            d.final_metrics.position_rms * 1e3,
            ratio,
            d.named
                .iter()
                .map(|e| e.name())
                .collect::<Vec<_>>()
                .join("+"),
            recovery.unwrap_or_default()
        );
        // Visible above noise: decided from the data, the nominal residual over all channels.
        let visible = d.noise_ratio > NONE_RATIO;
        if spec.effect.is_none() && !d.named.is_empty() {
            failures.push(format!(
                "{}: named {first} on a recording without effect",
                spec.name
            ));
        }
        if spec.effect.is_some() && visible && first != truth {
            failures.push(format!(
                "{}: named {first} first, the recording hides {truth}",
                spec.name
            ));
        }
        // A 3x shrink needs room: the fit cannot go below the noise (1.5x it, as the threshold).
        if spec.effect.is_some()
            && d.baseline.position_rms > 3.0 * NONE_RATIO * d.position_noise
            && ratio < 3.0
        {
            failures.push(format!(
                "{}: position RMS shrank only {ratio:.2}x",
                spec.name
            ));
        }
    }
    println!("\nconfusion matrix (rows: hidden effect, columns: named first)");
    print!("{:<24}", "");
    for l in &labels {
        print!("{:>8}", &l[..l.len().min(7)]);
    }
    println!();
    for (i, row) in matrix.iter().enumerate() {
        print!("{:<24}", labels[i]);
        for c in row {
            print!("{c:>8}");
        }
        println!();
    }
    let nones = results.iter().filter(|(s, _)| s.effect.is_none()).count();
    let fp = results
        .iter()
        .filter(|(s, d)| s.effect.is_none() && !d.named.is_empty())
        .count();
    println!("false positives on none: {fp} of {nones}");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
