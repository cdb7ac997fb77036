//! What a recording says by itself, before any fit: checks of the measured channels against
//! balances every rig obeys, each reported with its numbers and, where another rig's hardware
//! would explain it, that hardware's parameter as the suspect.
//!
//! - **The load is not held**: where the rod moves steadily (inertia negligible against the
//!   weight), the recorded chamber pressures must carry the weight and the PTO load,
//!   `A_A p_A - A_B p_B = -(F_g + F_L(y, v) + c v)` (model.md sections 4 and 8). Pressures that
//!   carry less than `HELD_SHARE` of it mean a load-holding valve between the sensors and the
//!   chamber, or sensors that are not at the chambers.
//! - **The flow ignores the pressure drop**: at one settled open-loop command, an orifice's flow
//!   follows the square root of the drop across its inlet edge (model.md section 3); across
//!   steady stretches of one command whose drops differ, a flow that hardly changes
//!   (exponent below `COMPENSATED_EXPONENT` where the orifice's is 0.5) is a pressure
//!   compensator keeping it.
//! - **The spool feedback is not the command**: where an open-loop command has been constant for
//!   long enough for the spool to settle, the feedback equals the clamped command
//!   (model.md section 1). A constant offset or a gain away from 1 is a sensor (or a null bias).

use crate::model::chamber::piston_areas;
use crate::model::params::param;
use crate::model::rod::STANDARD_GRAVITY_M_S2;
use crate::recording::{format, quality, Mode, Recording};

/// Below this share of the weight carried, the pressures do not hold the load.
const HELD_SHARE: f64 = 0.5;
/// A weight worth checking: this share of the full force or more.
const WEIGHT_SHARE: f64 = 0.02;
/// Rows of steady motion needed for a verdict on the force balance.
const STEADY_ROWS: usize = 20;
/// An offset or gain error is a finding from this many noise standard deviations of the
/// settled mean and this many volts (a tenth of a percent of the command range).
const FEEDBACK_SIGMAS: f64 = 5.0;
const FEEDBACK_OFFSET_MIN_V: f64 = 0.01;
const FEEDBACK_GAIN_MIN: f64 = 0.02;

/// Below this exponent of the drop, the flow is held by a compensator, not set by an orifice.
const COMPENSATED_EXPONENT: f64 = 0.2;
/// The drops at one command must differ by this much (standard deviation of their logarithm).
const DROP_SPREAD: f64 = 0.1;

#[derive(Clone, Debug, PartialEq)]
pub struct Finding {
    pub kind: &'static str,
    pub recording: String,
    /// One sentence with the numbers.
    pub text: String,
    /// The measured value and what the balance demands, in the unit of the check.
    pub measured: f64,
    pub expected: f64,
    /// The parameter of the hardware that would explain it, where there is one.
    pub suspect: Option<&'static str>,
}

/// Every finding on every recording.
pub fn findings(recs: &[Recording]) -> Vec<Finding> {
    recs.iter()
        .flat_map(|r| {
            load_not_held(r)
                .into_iter()
                .chain(flow_ignores_drop(r))
                .chain(feedback_not_command(r))
        })
        .collect()
}

/// Half the span of the velocity's central difference: 10 ms of rows, at the recording's rate.
fn half_span_rows(rec: &Recording) -> usize {
    ((0.01 * quality::rate_hz(&rec.time)).round() as usize).max(1)
}

/// Velocity and acceleration by central differences over `half` rows each side.
fn derivatives(t: &[f64], y: &[f64], half: usize) -> Vec<Option<(f64, f64)>> {
    (0..y.len())
        .map(|k| {
            if k < 2 * half || k + 2 * half >= y.len() {
                return None;
            }
            let slope = |a: usize, b: usize| (y[b] - y[a]) / (t[b] - t[a]);
            let v = slope(k - half, k + half);
            let (v0, v1) = (slope(k - 2 * half, k), slope(k, k + 2 * half));
            let a = (v1 - v0) / (t[k + half] - t[k - half]);
            (v.is_finite() && a.is_finite()).then_some((v, a))
        })
        .collect()
}

/// The force the recorded pressures carry against what the weight and the PTO demand, over
/// the rows of steady motion: median of each.
fn load_not_held(rec: &Recording) -> Option<Finding> {
    let p = &rec.params;
    let at_port = rec.sensed_at_port(format::PRESSURE_A) || rec.sensed_at_port(format::PRESSURE_B);
    let stated_holding = p.get(param::COUNTERBALANCE_LINE) != 0.0;
    let (pa, pb, y) = (
        rec.channel(format::PRESSURE_A)?,
        rec.channel(format::PRESSURE_B)?,
        rec.channel(format::POSITION)?,
    );
    let (a_a, a_b) = piston_areas(p);
    let weight =
        p.get(param::LOAD_MASS) * STANDARD_GRAVITY_M_S2 * p.get(param::LOAD_INCLINATION).sin();
    let full = crate::model::consistency::full_force_n(p);
    if at_port || stated_holding || weight.abs() < WEIGHT_SHARE * full {
        return None;
    }
    let half = half_span_rows(rec);
    let mass = p.get(param::LOAD_MASS);
    let damping = p.get(param::PTO_DAMPING) + p.get(param::LOAD_VISCOUS_FRICTION);
    let mut steady = 0;
    let mut carried = vec![];
    let mut demanded = vec![];
    for (k, d) in derivatives(&rec.time, y, half).into_iter().enumerate() {
        let Some((v, a)) = d else { continue };
        if mass * a.abs() > 0.05 * weight.abs() || !(pa[k].is_finite() && pb[k].is_finite()) {
            continue;
        }
        let (c, d) = (
            a_b * pb[k] - a_a * pa[k],
            weight + p.get(param::PTO_STIFFNESS) * y[k] + damping * v,
        );
        if d.abs() < 0.25 * weight.abs() {
            continue;
        }
        steady += 1;
        if c / d < HELD_SHARE {
            carried.push(c);
            demanded.push(d);
        }
    }
    if carried.len() < STEADY_ROWS.max(steady / 10) {
        return None;
    }
    let (c, d) = (
        quality::median(&mut carried),
        quality::median(&mut demanded),
    );
    Some(Finding {
        kind: "load_not_held",
        recording: rec.file_name(),
        text: format!(
            "on {} of {steady} rows of steady motion the recorded pressures carry less than half of what the weight and the PTO demand (median {} against {}): the pressures cannot hold the load as stated; a load-holding (counterbalance) valve between the sensors and the chamber, sensors that are not at the chambers (say \"at\": \"port\" in the sidecar), or a stated load.mass or load.inclination that is wrong",
            carried.len(),
            crate::units::engineering(c, "N"),
            crate::units::engineering(d, "N")
        ),
        measured: c,
        expected: d,
        suspect: Some("counterbalance.cracking_pressure"),
    })
}

/// Rows where an open-loop command has held its value long enough for the spool to settle
/// (five time constants of the spool, and the dead time).
fn settled_rows(rec: &Recording, command: &[f64]) -> Vec<usize> {
    let p = &rec.params;
    let settle = 5.0 / (p.get(param::VALVE_ZETA) * p.get(param::VALVE_OMEGA_N))
        + p.get(param::VALVE_DEAD_TIME);
    let mut since = rec.time[0];
    let mut out = vec![];
    for k in 1..command.len() {
        if command[k] != command[k - 1] {
            since = rec.time[k];
        } else if rec.time[k] - since >= settle {
            out.push(k);
        }
    }
    out
}

/// The feedback against the settled, clamped command: least-squares offset and gain.
fn feedback_not_command(rec: &Recording) -> Option<Finding> {
    if rec.mode != Mode::OpenLoop {
        return None;
    }
    let command = rec.channel(format::VALVE_COMMAND)?;
    let feedback = rec.channel(format::SPOOL_FEEDBACK)?;
    let limit = rec.params.get(param::VALVE_COMMAND_LIMIT);
    let rows: Vec<(f64, f64)> = settled_rows(rec, command)
        .into_iter()
        .map(|k| (command[k].clamp(-limit, limit), feedback[k]))
        .filter(|(u, f)| u.is_finite() && f.is_finite())
        .collect();
    if rows.len() < STEADY_ROWS {
        return None;
    }
    let n = rows.len() as f64;
    let (mu, mf) = (
        rows.iter().map(|r| r.0).sum::<f64>() / n,
        rows.iter().map(|r| r.1).sum::<f64>() / n,
    );
    let suu: f64 = rows.iter().map(|r| (r.0 - mu).powi(2)).sum();
    let suf: f64 = rows.iter().map(|r| (r.0 - mu) * (r.1 - mf)).sum();
    let spread_v = (suu / n).sqrt();
    let gain = if spread_v > 0.1 { suf / suu } else { 1.0 };
    let offset = mf - gain * mu;
    let noise = rec.noise(format::SPOOL_FEEDBACK);
    let sigmas = offset.abs() / (noise / n.sqrt()).max(1e-12);
    let gain_off = (gain - 1.0).abs() >= FEEDBACK_GAIN_MIN && spread_v > 0.5;
    let offset_off = offset.abs() >= FEEDBACK_OFFSET_MIN_V && sigmas >= FEEDBACK_SIGMAS;
    if !(gain_off || offset_off) {
        return None;
    }
    Some(Finding {
        kind: "spool_feedback_not_command",
        recording: rec.file_name(),
        text: format!(
            "where the command has settled ({} rows), the spool feedback reads {gain:.3} x the command {:+.3} V ({:.0} x its noise of {:.3} V): the settled spool follows the command exactly in the model, so this is the feedback sensor's offset or gain (or a null bias of the valve), not an effect",
            rows.len(),
            offset,
            offset.abs() / noise.max(1e-12),
            noise
        ),
        measured: offset,
        expected: 0.0,
        suspect: None,
    })
}

/// One steady row of an open-loop command: the command's magnitude, the inlet edge's drop and
/// the flow.
struct Metered {
    command: f64,
    drop_pa: f64,
    flow_m3_s: f64,
}

/// The steady rows of settled commands beyond the centre, with the inlet edge's drop and the
/// flow into the chamber it fills (positive command: P to B, model.md section 2).
fn metered_rows(rec: &Recording) -> Option<Vec<Metered>> {
    let p = &rec.params;
    let command = rec.channel(format::VALVE_COMMAND)?;
    let (pa, pb, y) = (
        rec.channel(format::PRESSURE_A)?,
        rec.channel(format::PRESSURE_B)?,
        rec.channel(format::POSITION)?,
    );
    let supply = rec.channel(format::SUPPLY_PRESSURE);
    let (a_a, a_b) = piston_areas(p);
    let half = half_span_rows(rec);
    let v_floor =
        10.0 * rec.noise(format::POSITION) * quality::rate_hz(&rec.time) / (2 * half) as f64;
    let d = derivatives(&rec.time, y, half);
    let rows = settled_rows(rec, command)
        .into_iter()
        .filter_map(|k| {
            let (v, a) = d[k]?;
            let u = command[k];
            let p_s = supply.map_or(p.get(param::SUPPLY_PRESSURE), |s| s[k]);
            let (drop, flow) = if u > 0.0 {
                (p_s - pb[k], v * a_b)
            } else {
                (p_s - pa[k], -v * a_a)
            };
            // Steady: the speed changes by less than 5 % over 50 ms, and stands above its noise.
            let steady = a.abs() * 0.05 < 0.05 * v.abs() && v.abs() > v_floor.max(1e-3);
            // The valve's edges open alike both ways (model.md section 2): lifting and lowering
            // at one command magnitude meter through the same area.
            (u.abs() > 0.5 && steady && drop > 2e5 && flow > 0.0).then_some(Metered {
                command: u.abs(),
                drop_pa: drop,
                flow_m3_s: flow,
            })
        })
        .collect();
    Some(rows)
}

/// The exponent of the drop in the flow at one command (pooled over commands), the spread of
/// the drops, and the command with the widest spread of drops: its (drop, flow) extremes.
struct DropLaw {
    exponent: f64,
    /// Standard deviation of the logarithm of the drops within one command.
    spread: f64,
    command: f64,
    /// (drop, flow) at the lowest and the highest drop of the command with the widest spread.
    low: (f64, f64),
    high: (f64, f64),
}

fn drop_exponent(rows: &[Metered]) -> Option<DropLaw> {
    let mut commands: Vec<f64> = rows.iter().map(|r| r.command).collect();
    commands.sort_by(f64::total_cmp);
    commands.dedup();
    let (mut sxy, mut sxx, mut n) = (0.0, 0.0, 0usize);
    let mut widest: Option<(f64, f64, &Metered, &Metered)> = None;
    for &u in &commands {
        let g: Vec<&Metered> = rows.iter().filter(|r| r.command == u).collect();
        let m = g.len() as f64;
        let xb = g.iter().map(|r| r.drop_pa.ln()).sum::<f64>() / m;
        let yb = g.iter().map(|r| r.flow_m3_s.ln()).sum::<f64>() / m;
        let gxx: f64 = g.iter().map(|r| (r.drop_pa.ln() - xb).powi(2)).sum();
        sxx += gxx;
        sxy += g
            .iter()
            .map(|r| (r.drop_pa.ln() - xb) * (r.flow_m3_s.ln() - yb))
            .sum::<f64>();
        n += g.len();
        let lo = g
            .iter()
            .copied()
            .min_by(|a, b| a.drop_pa.total_cmp(&b.drop_pa))?;
        let hi = g
            .iter()
            .copied()
            .max_by(|a, b| a.drop_pa.total_cmp(&b.drop_pa))?;
        if widest.is_none_or(|w| gxx > w.1) {
            widest = Some((u, gxx, lo, hi));
        }
    }
    let (u, _, lo, hi) = widest?;
    let spread = (sxx / n.max(1) as f64).sqrt();
    (n >= STEADY_ROWS && sxx > 0.0).then(|| DropLaw {
        exponent: sxy / sxx,
        spread,
        command: u,
        low: (lo.drop_pa, lo.flow_m3_s),
        high: (hi.drop_pa, hi.flow_m3_s),
    })
}

fn flow_ignores_drop(rec: &Recording) -> Option<Finding> {
    let stated = rec.params.get(param::VALVE_COMPENSATOR_MARGIN) > 0.0;
    if rec.mode != Mode::OpenLoop || stated {
        return None;
    }
    let rows = metered_rows(rec)?;
    let law = drop_exponent(&rows)?;
    let (exponent, u, lo, hi) = (law.exponent, law.command, law.low, law.high);
    if law.spread < DROP_SPREAD || exponent >= COMPENSATED_EXPONENT {
        return None;
    }
    let l_min = |q: f64| q * 60e3;
    Some(Finding {
        kind: "flow_ignores_pressure_drop",
        recording: rec.file_name(),
        text: format!(
            "at one command the flow follows the drop across the valve's inlet edge as drop^{exponent:.2}, where an orifice's follows drop^0.5 ({} steady rows; at {u:.2} V either way, {:.1} L/min across {:.1} bar and {:.1} L/min across {:.1} bar): a pressure compensator keeps the flow, which the sidecar does not state (valve.compensator_margin)",
            rows.len(),
            l_min(lo.1),
            lo.0 / 1e5,
            l_min(hi.1),
            hi.0 / 1e5
        ),
        measured: exponent,
        expected: 0.5,
        suspect: Some("valve.compensator_margin"),
    })
}
