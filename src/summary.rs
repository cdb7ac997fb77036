//! What a run did, in a few lines a rig engineer can trust: figures over the stretch that was
//! run (after a wave's ramp when the run is longer than it), the tracking whenever there is a
//! reference, what the reference demanded, and warnings whose advice fits the reference kind.

use crate::model::params::param;
use crate::model::Parameters;
use crate::scenario::Run;

/// Commands at their limit for more than this share of the run make a warning.
pub const SATURATION_SHARE: f64 = 0.05;
/// Sign flips of the saturated command per second above which it is called a limit cycle.
pub const LIMIT_CYCLE_FLIPS_PER_S: f64 = 5.0;

/// Figures of merit of a run, over `from_s..` of it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Summary {
    pub duration_s: f64,
    /// Start of the stretch the means and the tracking are taken over.
    pub from_s: f64,
    pub closed_loop: bool,
    pub tracking_rms_m: f64,
    pub tracking_max_m: f64,
    pub reference_amplitude_m: f64,
    pub pto_mean_power_w: f64,
    pub hydraulic_mean_power_w: f64,
    pub peak_command_v: f64,
    /// Share of the output rows with the command at its limit.
    pub saturated_share: f64,
    /// Sign flips of the saturated command per second.
    pub saturated_flips_per_s: f64,
    pub min_pressure_pa: f64,
    pub max_pressure_pa: f64,
    /// Controller samples at which the reference was beyond the stroke or too fast.
    pub unfollowable_samples: u64,
}

/// Where the figures start: after a wave reference's ramp, when the run outlasts it.
pub fn figures_from(params: &Parameters, stop_time: f64) -> f64 {
    let wave = matches!(params.get(param::REFERENCE_KIND) as i32, 2 | 3);
    let ramp = params.get(param::WAVE_RAMP_TIME);
    if wave && stop_time > ramp {
        ramp
    } else {
        0.0
    }
}

/// Summarises `run` (made with `params`).
pub fn summarize(run: &Run, params: &Parameters) -> Summary {
    let t = run.column("time");
    let duration = t.last().copied().unwrap_or(0.0);
    let from = figures_from(params, duration);
    let idx: Vec<usize> = (0..t.len()).filter(|&i| t[i] >= from - 1e-12).collect();
    let get = |name: &str| run.column(name);
    let (e, r, pto, hyd, cmd) = (
        get("tracking_error"),
        get("reference"),
        get("pto_power"),
        get("hydraulic_power"),
        get("command"),
    );
    let n = idx.len().max(1) as f64;
    let mean = |v: &[f64]| idx.iter().map(|&i| v[i]).sum::<f64>() / n;
    let limit = params.get(param::VALVE_COMMAND_LIMIT);
    let saturated: Vec<usize> = (0..cmd.len())
        .filter(|&i| cmd[i].abs() >= 0.999 * limit)
        .collect();
    let flips = saturated
        .windows(2)
        .filter(|w| cmd[w[0]].signum() != cmd[w[1]].signum())
        .count();
    let pressures = get("pressure_a").iter().chain(get("pressure_b"));
    let (lo, hi) = pressures.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &p| {
        (a.min(p), b.max(p))
    });
    Summary {
        duration_s: duration,
        from_s: from,
        closed_loop: params.get(param::CONTROLLER_MODE) != 0.0,
        tracking_rms_m: (idx.iter().map(|&i| e[i] * e[i]).sum::<f64>() / n).sqrt(),
        tracking_max_m: idx.iter().map(|&i| e[i].abs()).fold(0.0, f64::max),
        reference_amplitude_m: idx.iter().map(|&i| r[i].abs()).fold(0.0, f64::max),
        pto_mean_power_w: mean(pto),
        hydraulic_mean_power_w: mean(hyd),
        peak_command_v: cmd.iter().map(|v| v.abs()).fold(0.0, f64::max),
        saturated_share: saturated.len() as f64 / cmd.len().max(1) as f64,
        saturated_flips_per_s: flips as f64 / duration.max(1e-9),
        min_pressure_pa: lo,
        max_pressure_pa: hi,
        unfollowable_samples: run.events.unfollowable(),
    }
}

/// `v` with `digits` decimals, never "-0.0".
pub fn fixed(v: f64, digits: usize) -> String {
    let s = format!("{v:.digits$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// How a too-big reference can be made smaller, by reference kind.
pub fn shrink_advice(params: &Parameters) -> &'static str {
    match params.get(param::REFERENCE_KIND) as i32 {
        1 => "lower reference.step_size",
        2 | 3 => "lower wave.height or raise wave.scale",
        _ => "scale the position_reference input down",
    }
}

/// The summary's lines, figures first.
pub fn lines(s: &Summary, run: &Run, params: &Parameters) -> Vec<String> {
    let mut out = vec![];
    let over = if s.from_s > 0.0 {
        format!("after the {} s ramp", fixed(s.from_s, 1))
    } else {
        "over the whole run".to_string()
    };
    if s.closed_loop {
        let kind = params.get(param::REFERENCE_KIND) as i32;
        let (label, size) = match kind {
            3 => (
                "Hs",
                params.get(param::WAVE_HEIGHT) / params.get(param::WAVE_SCALE),
            ),
            1 => ("the step", params.get(param::REFERENCE_STEP_SIZE).abs()),
            _ => ("the amplitude", s.reference_amplitude_m),
        };
        let pct = |v: f64| {
            if size > 0.0 {
                format!(" ({} % of {label})", fixed(100.0 * v / size, 2))
            } else {
                String::new()
            }
        };
        out.push(format!(
            "tracking error {over}: RMS {} mm{}, max {} mm{}",
            fixed(s.tracking_rms_m * 1e3, 3),
            pct(s.tracking_rms_m),
            fixed(s.tracking_max_m * 1e3, 3),
            pct(s.tracking_max_m)
        ));
        out.push(demand_line(run, params));
    }
    out.push(format!(
        "PTO mean power {} W, hydraulic power drawn {} W ({over})",
        fixed(s.pto_mean_power_w, 1),
        fixed(s.hydraulic_mean_power_w, 1)
    ));
    out.push(format!(
        "peak command {} V ({} % of the run at the +-{} V limit), chamber pressures {} .. {} bar",
        fixed(s.peak_command_v, 2),
        fixed(100.0 * s.saturated_share, 1),
        fixed(params.get(param::VALVE_COMMAND_LIMIT), 0),
        fixed(s.min_pressure_pa * 1e-5, 2),
        fixed(s.max_pressure_pa * 1e-5, 2)
    ));
    out
}

fn demand_line(run: &Run, params: &Parameters) -> String {
    let v_cap = run.velocity_capacity_m_s;
    if params.get(param::REFERENCE_KIND) as i32 == 1 {
        let step = params.get(param::REFERENCE_STEP_SIZE).abs();
        return format!(
            "demand: a step of {} m; at the rig's {} m/s it takes at least {} s",
            fixed(step, 3),
            fixed(v_cap, 3),
            fixed(step / v_cap.max(1e-12), 2)
        );
    }
    format!(
        "demand: up to {} m/s and {} m; samples the rig could not follow: {} ({} too fast for its {} m/s, {} beyond the stroke)",
        fixed(run.demand.max_speed_m_s, 3),
        fixed(run.demand.max_excursion_m, 3),
        run.events.unfollowable(),
        run.events.too_fast,
        fixed(v_cap, 3),
        run.events.beyond_stroke
    )
}

/// Warnings about what the run shows (saturation, limit cycle, a reference beyond the rig).
pub fn warnings(s: &Summary, run: &Run, params: &Parameters) -> Vec<String> {
    let mut w = run.notes.clone();
    if s.saturated_share > SATURATION_SHARE {
        let cycle = s.saturated_flips_per_s > LIMIT_CYCLE_FLIPS_PER_S;
        w.push(if cycle {
            format!(
                "the command sits at its +-{} V limit {} % of the time and flips sign {} times a second: a limit cycle; lower controller.kp (or the other gains)",
                fixed(params.get(param::VALVE_COMMAND_LIMIT), 0),
                fixed(100.0 * s.saturated_share, 0),
                fixed(s.saturated_flips_per_s, 0)
            )
        } else {
            format!(
                "the command sits at its +-{} V limit {} % of the time: the valve cannot give more; {}",
                fixed(params.get(param::VALVE_COMMAND_LIMIT), 0),
                fixed(100.0 * s.saturated_share, 0),
                shrink_advice(params)
            )
        });
    }
    if run.events.beyond_stroke > 0 {
        w.push(format!(
            "the reference reaches beyond the stroke of +-{} m at {} samples: {}",
            fixed(run.half_stroke_m, 3),
            run.events.beyond_stroke,
            shrink_advice(params)
        ));
    }
    if run.events.too_fast > 0 && params.get(param::REFERENCE_KIND) as i32 != 1 {
        w.push(format!(
            "the reference is faster than the rig's {} m/s at {} samples: {}",
            fixed(run.velocity_capacity_m_s, 3),
            run.events.too_fast,
            shrink_advice(params)
        ));
    }
    w
}
