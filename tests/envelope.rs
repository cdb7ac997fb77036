//! Campaigns: a grid of seas and settings, one row per run; a campaign stopped part-way and
//! started again ends with the same table, byte for byte; a refused setting is a row with its
//! error, not a failed campaign.
use hydrowave::envelope::{run_campaign, Campaign};

const CAMPAIGN: &str = r#"
duration = 12.0
[sea]
kind = "jonswap"
hs = [0.5, 2.5]
tp = { from = 6.0, to = 10.0, n = 2 }
scale = [5.0]
[settings]
"pto.damping" = [4000.0, -1.0]
"#;

fn campaign(dir: &std::path::Path) -> Campaign {
    std::fs::create_dir_all(dir).unwrap();
    let path = dir.join("c.toml");
    std::fs::write(&path, CAMPAIGN).unwrap();
    Campaign::from_file(&path).unwrap()
}

#[test]
fn a_stopped_campaign_resumes_to_the_same_table() {
    let base = std::env::temp_dir().join(format!("hydrowave-envelope-{}", std::process::id()));
    let c = campaign(&base);
    assert_eq!(c.runs().len(), 8);
    let whole = base.join("whole");
    let o = run_campaign(&c, &whole, None, &|_, _| {}).unwrap();
    assert_eq!((o.total, o.ran, o.failed), (8, 8, 4));
    let parts = base.join("parts");
    run_campaign(&c, &parts, Some(3), &|_, _| {}).unwrap();
    // A kill in the middle of an append leaves a torn row: it is run again, not kept.
    let results = parts.join("results.csv");
    let mut text = std::fs::read_to_string(&results).unwrap();
    text.push_str("7,ok,jonswap,2.5");
    std::fs::write(&results, text).unwrap();
    let o = run_campaign(&c, &parts, None, &|_, _| {}).unwrap();
    assert_eq!((o.already_done, o.ran), (3, 5));
    let a = std::fs::read(whole.join("results.csv")).unwrap();
    let b = std::fs::read(parts.join("results.csv")).unwrap();
    assert_eq!(a, b, "the resumed table differs from the uninterrupted one");
    let table = String::from_utf8(a).unwrap();
    assert_eq!(table.lines().count(), 9);
    let failed: Vec<&str> = table.lines().filter(|l| l.contains(",failed,")).collect();
    assert_eq!(failed.len(), 4);
    assert!(
        failed[0].contains("pto.damping") && failed[0].contains("-1"),
        "{}",
        failed[0]
    );
    // The big sea cannot be followed, the small one can.
    let share = |hs: &str| -> f64 {
        let header: Vec<&str> = table.lines().next().unwrap().split(',').collect();
        let col = header.iter().position(|h| *h == "too_fast_share").unwrap();
        table
            .lines()
            .skip(1)
            .filter(|l| l.contains(",ok,") && l.split(',').nth(3) == Some(hs))
            .map(|l| l.split(',').nth(col).unwrap().parse::<f64>().unwrap())
            .fold(0.0, f64::max)
    };
    assert!(
        share("0.5") < 0.02 && share("2.5") > 0.1,
        "{} {}",
        share("0.5"),
        share("2.5")
    );
    let plots = hydrowave::envelope::plot(&c, &parts).unwrap();
    assert_eq!(plots.len(), 1, "one scale, one valid setting");
    assert!(std::fs::metadata(&plots[0]).unwrap().len() > 10_000);
    std::fs::remove_dir_all(&base).ok();
}

#[test]
fn the_analytic_limit_is_the_valve_at_long_periods_and_the_stroke_at_longer_ones() {
    use hydrowave::envelope::{analytic_limit_hs, MAX_WAVE_OVER_HS};
    // 0.194 m/s at 1:5, Tp 8 s: the largest wave pi H_m / T_m = v_cap.
    let hs = analytic_limit_hs(8.0, 5.0, 0.194, 0.25);
    let h_model = MAX_WAVE_OVER_HS * hs / 5.0;
    let t_model = 8.0 / 5f64.sqrt();
    assert!((std::f64::consts::PI * h_model / t_model - 0.194).abs() < 1e-12);
    // Very long periods: the stroke binds (H_m <= 0.5 m).
    assert!(
        (analytic_limit_hs(1e4, 5.0, 0.194, 0.25) * MAX_WAVE_OVER_HS / 5.0 - 0.5).abs() < 1e-12
    );
}
