//! The paper's figures (model.md section 11) with the shipped defaults.
use hydrowave::checks;
use hydrowave::model::{orifice::Orifices, Parameters};

#[test]
fn spool_step_rise_time_and_overshoot() {
    let (rise, overshoot) = checks::spool_step(&Parameters::default(), 5.0).unwrap();
    println!(
        "spool step 0 -> 5 V: rise {:.3} ms, overshoot {overshoot:.2} %",
        rise * 1e3
    );
    assert!((rise - 4.0e-3).abs() <= 0.3e-3, "rise {rise}");
    assert!((overshoot - 15.0).abs() <= 1.5, "overshoot {overshoot}");
}

#[test]
fn area_curve_of_eq_9_to_11() {
    let o = Orifices::new(&Parameters::default());
    let leak = std::f64::consts::PI * 6e-3 * 2e-6;
    let tan55 = 0.959_931_1_f64.tan();
    // (opening, expected area) computed by hand from the corrected eq. 9-11.
    for (s, a) in [
        (-0.3e-3, leak),
        (0.0, leak),
        (0.1e-3, 2.8e-3 * 0.1e-3 + leak),
        (0.4e-3, 2.8e-3 * 0.4e-3 + leak),
        (0.7e-3, 2.8e-3 * 0.7e-3 + 0.3e-3_f64.powi(2) * tan55 + leak),
        (1.0e-3, 2.8e-3 * 1.0e-3 + 0.6e-3_f64.powi(2) * tan55 + leak),
    ] {
        assert!(
            (o.area(s) - a).abs() < 1e-15,
            "A({s}) = {} expected {a}",
            o.area(s)
        );
    }
    // Continuous in value and slope at the notch end s1 = 0.4 mm (the paper's typo is not).
    let s1 = 0.4e-3;
    let d = 1e-9;
    assert!((o.area(s1 + d) - o.area(s1 - d)).abs() < 2.0 * 2.8e-3 * d * 1.001);
    let slope_l = (o.area(s1) - o.area(s1 - d)) / d;
    let slope_r = (o.area(s1 + d) - o.area(s1)) / d;
    assert!((slope_l - slope_r).abs() < 1e-4 * slope_l);
    // Nonlinear above s1: the chamfers add area faster than the notch alone.
    assert!(o.area(1e-3) - o.area(0.7e-3) > 2.8e-3 * 0.3e-3);
}

#[test]
fn rated_flow_at_35_bar_per_edge() {
    let q = checks::rated_flow(&Parameters::default(), 35e5) * 60_000.0;
    println!("rated flow per metering edge at 35 bar: {q:.2} L/min");
    assert!((q - 12.0).abs() < 1.0, "{q} L/min");
}

#[test]
fn closed_loop_regular_wave_tracks_within_the_paper_s_bound() {
    let (rms, max, peak) = checks::regular_wave_tracking(&Parameters::default(), 30.0).unwrap();
    println!("regular sea after the ramp: RMS {rms:.3} %, max {max:.3} % of amplitude, peak command {peak:.2} V");
    assert!(max < 2.25, "max tracking error {max} % of amplitude");
    // The independent implementation reports 0.4 % RMS, 0.7 % max and 8.4 V (model.md section 9).
    assert!((rms - 0.4).abs() < 0.1 && (max - 0.7).abs() < 0.1 && (peak - 8.4).abs() < 0.1);
}

#[test]
fn the_37_cm_step_settles_on_target() {
    let (final_err, settle) = checks::closed_loop_step(&Parameters::default()).unwrap();
    println!("37 cm step: final error {final_err:.3} % of step, 5 % settling {settle:.2} s");
    assert!(final_err < 1.35);
    // Limited by the 12 L/min spool: about 0.19 m/s, so 0.37 m takes about 2 s.
    assert!(settle > 1.5 && settle < 3.0, "{settle}");
}
