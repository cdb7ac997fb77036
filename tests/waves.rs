//! Sea states at model scale: Froude scaling, the ramp, reproducibility from the seed.
use hydrowave::model::params::param;
use hydrowave::model::waves::{jonswap_components, jonswap_density, Reference};
use hydrowave::model::Parameters;

#[test]
fn regular_wave_is_froude_scaled() {
    let mut p = Parameters::default();
    p.set(param::WAVE_HEIGHT, 1.2).unwrap();
    p.set(param::WAVE_PERIOD, 9.0).unwrap();
    p.set(param::WAVE_SCALE, 9.0).unwrap();
    p.set(param::WAVE_RAMP_TIME, 0.0).unwrap();
    let r = Reference::new(&p);
    // Lengths / 9, times / 3: amplitude 1.2 / 9 / 2 m, period 3 s.
    let dt = 1e-4;
    let samples: Vec<f64> = (0..=120_000)
        .map(|k| r.value_and_rate(k as f64 * dt).unwrap().0)
        .collect();
    let peak = samples.iter().fold(0.0_f64, |a, &b| a.max(b.abs()));
    assert!((peak - 1.2 / 9.0 / 2.0).abs() < 1e-9, "{peak}");
    let ups: Vec<f64> = samples
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[0] < 0.0 && w[1] >= 0.0)
        .map(|(k, w)| (k as f64 + -w[0] / (w[1] - w[0])) * dt)
        .collect();
    let period = (ups.last().unwrap() - ups[0]) / (ups.len() - 1) as f64;
    assert!((period - 3.0).abs() < 1e-6, "{period}");
    // The analytic rate is the derivative of the reference.
    let (t, h) = (1.234, 1e-6);
    let fd = (r.value_and_rate(t + h).unwrap().0 - r.value_and_rate(t - h).unwrap().0) / (2.0 * h);
    assert!((fd - r.value_and_rate(t).unwrap().1).abs() < 1e-7);
}

#[test]
fn ramp_starts_the_sea_smoothly() {
    let p = Parameters::default();
    let r = Reference::new(&p);
    assert_eq!(r.value_and_rate(0.0).unwrap(), (0.0, 0.0));
    let (early, _) = r.value_and_rate(0.5).unwrap();
    assert!(early.abs() < 0.01 * 0.08);
}

#[test]
fn irregular_sea_has_hm0_at_model_scale_and_follows_its_seed() {
    let hs = 1.5;
    let scale = 5.0;
    let mut p = Parameters::default();
    p.set(param::REFERENCE_KIND, 3.0).unwrap();
    p.set(param::WAVE_HEIGHT, hs).unwrap();
    p.set(param::WAVE_RAMP_TIME, 0.0).unwrap();
    let r = Reference::new(&p);
    let n = 500_000;
    let dt = 8e-3;
    let xs: Vec<f64> = (0..n)
        .map(|k| r.value_and_rate(k as f64 * dt).unwrap().0)
        .collect();
    let mean = xs.iter().sum::<f64>() / n as f64;
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
    let hm0 = 4.0 * var.sqrt();
    println!("model-scale Hm0 {hm0:.4} m for Hs {hs} m / {scale}");
    assert!((hm0 / (hs / scale) - 1.0).abs() < 0.02);
    // The components carry m0 = Hs^2 / 16 exactly; the same seed gives the same sea.
    let c = jonswap_components(hs, 8.0, 3.3, 200, 1);
    let m0: f64 = c.iter().map(|c| 0.5 * c.amplitude_m.powi(2)).sum();
    assert!((4.0 * m0.sqrt() - hs).abs() < 1e-12);
    assert_eq!(c, jonswap_components(hs, 8.0, 3.3, 200, 1));
    assert_ne!(c, jonswap_components(hs, 8.0, 3.3, 200, 2));
}

#[test]
fn jonswap_density_integrates_to_hs_squared_over_16() {
    // The IEC normalisation is approximate: within a few per cent for gamma 1 to 7.
    for gamma in [1.0, 3.3, 7.0] {
        let (hs, tp) = (2.0, 10.0);
        let df = 1e-4;
        let m0: f64 = (1..20_000)
            .map(|k| jonswap_density(k as f64 * df, hs, tp, gamma) * df)
            .sum();
        let rel = m0 / (hs * hs / 16.0) - 1.0;
        println!(
            "gamma {gamma}: m0 of the formula {:+.2} % off Hs^2/16",
            100.0 * rel
        );
        assert!(rel.abs() < 0.05);
    }
}

/// The irregular sea's samples: summed exactly at every eighth instant (the knots, rotated from
/// exact phases) and interpolated between; against the sum of cosines evaluated at every
/// instant, over the first 60 s (the ramp's end at 10 s included) of the default sea and of the
/// JONSWAP sea of Hs 1.5 m.
#[test]
fn interpolated_samples_agree_with_direct_evaluation() {
    use hydrowave::model::waves::EXACT_EVERY;
    for hs in [0.8, 1.5] {
        let mut p = Parameters::default();
        p.set(param::REFERENCE_KIND, 3.0).unwrap();
        p.set(param::WAVE_HEIGHT, hs).unwrap();
        let r = Reference::new(&p);
        let ts = 1e-3;
        let fast = r.samples(0.0, ts, 60_000).unwrap();
        let (mut worst_r, mut worst_rate) = (0.0f64, 0.0f64);
        for (j, &(v, dv)) in fast.iter().enumerate() {
            let (e, de) = r.value_and_rate(j as f64 * ts).unwrap();
            if j % EXACT_EVERY == 0 {
                assert!(
                    (v - e).abs() < 1e-12 && (dv - de).abs() < 1e-11,
                    "knot {j}: {v} vs {e}, {dv} vs {de}"
                );
            }
            worst_r = worst_r.max((v - e).abs());
            worst_rate = worst_rate.max((dv - de).abs());
        }
        println!("Hs {hs} m: interpolation off by {worst_r:.2e} m, {worst_rate:.2e} m/s");
        assert!(
            worst_r < 1e-9 && worst_rate < 5e-7,
            "{worst_r} m, {worst_rate} m/s"
        );
        assert!(
            worst_r > 1e-13,
            "between the knots the samples are interpolated"
        );
    }
}
