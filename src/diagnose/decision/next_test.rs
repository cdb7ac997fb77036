//! The next test: when the data cannot decide between two fitted hypotheses, simulate both under
//! a library of excitations the rig can play (within its stroke, +-command limit, valve and pump
//! capacity) and pick the one whose predictions differ most, in noise units per second of test.

use crate::diagnose::evidence::fit::{Fitted, FIT_CHANNELS};
use crate::diagnose::evidence::replay::{replay, Trace};
use crate::files::FileError;
use crate::model::params::param;
use crate::model::{Parameters, Rig};
use crate::recording::{Mode, Recording};
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// Length of every test of the library, s.
pub const TEST_S: f64 = 10.0;
/// The rod stays within this share of the half stroke.
const STROKE_SHARE: f64 = 0.8;
/// A closed-loop test may hold the command at its limit for at most this share of the time.
const SATURATION_SHARE: f64 = 0.05;

/// One excitation of the library: the inputs at each sample, zero-order hold.
#[derive(Clone, Debug)]
pub struct Excitation {
    pub name: String,
    pub mode: Mode,
    pub time: Vec<f64>,
    /// valve_command (V, open loop) or position_reference (m, closed loop).
    pub drive: Vec<f64>,
    pub pto_force: Vec<f64>,
}

impl Excitation {
    pub fn drive_name(&self) -> &'static str {
        match self.mode {
            Mode::OpenLoop => "valve_command",
            Mode::ClosedLoop => "position_reference",
        }
    }
}

/// What the designer chose, and how every excitation scored.
#[derive(Clone, Debug)]
pub struct NextTest {
    pub separates: [String; 2],
    pub excitation: Excitation,
    pub channels: Vec<&'static str>,
    /// Worst-channel RMS difference of the two predictions, noise units.
    pub predicted_difference_noise_ratio: f64,
    /// Sum over channels and samples of the squared difference, per second of test.
    pub information_per_s: f64,
    /// (excitation, predicted difference, feasible) of every excitation tried.
    pub tried: Vec<(String, f64, bool)>,
    /// The two hypotheses' predicted positions during the test.
    pub predicted: [Vec<f64>; 2],
}

/// The rig's limits the library respects.
struct Limits {
    half_stroke: f64,
    velocity: f64,
    command: f64,
    load_force: f64,
}

fn limits(p: &Parameters) -> Option<Limits> {
    let rig = Rig::new(p.clone()).ok()?;
    let area = std::f64::consts::FRAC_PI_4
        * (p.get(param::CYLINDER_BORE).powi(2) - p.get(param::CYLINDER_ROD).powi(2));
    Some(Limits {
        half_stroke: p.get(param::CYLINDER_STROKE) / 2.0,
        velocity: rig.velocity_capacity_m_s(),
        command: p.get(param::VALVE_COMMAND_LIMIT),
        load_force: 0.25 * area * p.get(param::SUPPLY_PRESSURE),
    })
}

fn triangle(phase: f64) -> f64 {
    let ph = phase.rem_euclid(1.0);
    if ph < 0.25 {
        4.0 * ph
    } else if ph < 0.75 {
        2.0 - 4.0 * ph
    } else {
        4.0 * ph - 4.0
    }
}

fn excitation(name: String, mode: Mode, rate: f64, f: &dyn Fn(f64) -> (f64, f64)) -> Excitation {
    let n = (TEST_S * rate).round() as usize + 1;
    let time: Vec<f64> = (0..n).map(|k| k as f64 / rate).collect();
    let (drive, pto_force) = time.iter().map(|&t| f(t)).unzip();
    Excitation {
        name,
        mode,
        time,
        drive,
        pto_force,
    }
}

/// The library: steps of several sizes, holds under load, slow triangles, a small multisine, a
/// chirp; open and closed loop.
fn library(lim: &Limits, rate: f64) -> Vec<Excitation> {
    use Mode::*;
    let mut lib = vec![];
    for a in [0.2, 0.4, 0.7] {
        let v = a * lim.command;
        lib.push(excitation(
            format!("open-loop pulses +-{v:.1} V"),
            OpenLoop,
            rate,
            &|t| {
                let k = (t / 0.3).floor() as usize;
                ([v, 0.0, -v, 0.0][k % 4], 0.0)
            },
        ));
    }
    let v = 0.3 * lim.command;
    lib.push(excitation(
        format!("open-loop triangle +-{v:.1} V, 2 s"),
        OpenLoop,
        rate,
        &|t| (v * triangle(t / 2.0), 0.0),
    ));
    let f = lim.load_force;
    let load = move |t: f64| {
        if (t / 2.0).floor() as i64 % 2 == 0 {
            f
        } else {
            -f
        }
    };
    lib.push(excitation(
        format!("open-loop centred valve, load steps +-{f:.0} N"),
        OpenLoop,
        rate,
        &|t| (0.0, if t < 0.5 { 0.0 } else { load(t) }),
    ));
    lib.push(excitation(
        format!("closed-loop hold at 0, load steps +-{f:.0} N"),
        ClosedLoop,
        rate,
        &|t| (0.0, if t < 0.5 { 0.0 } else { load(t) }),
    ));
    for s in [0.01f64, 0.04, 0.1] {
        let s = s.min(0.4 * lim.half_stroke);
        lib.push(excitation(
            format!("closed-loop steps +-{:.0} mm", s * 1e3),
            ClosedLoop,
            rate,
            &|t| {
                let k = (t / 1.5).floor() as usize;
                (
                    if t < 0.2 {
                        0.0
                    } else if k % 2 == 0 {
                        s
                    } else {
                        -s
                    },
                    0.0,
                )
            },
        ));
    }
    let a = (0.4 * lim.half_stroke).min(0.1);
    lib.push(excitation(
        format!("closed-loop slow triangle +-{:.0} mm, 8 s", a * 1e3),
        ClosedLoop,
        rate,
        &|t| (a * triangle(t / 8.0), 0.0),
    ));
    lib.push(excitation(
        "closed-loop small multisine (4 x 1 mm)".into(),
        ClosedLoop,
        rate,
        &|t| {
            let tones = [0.5, 1.3, 2.9, 6.1];
            let ramp = (t / 0.5).min(1.0);
            (
                ramp * tones
                    .iter()
                    .map(|f| 1e-3 * (2.0 * PI * f * t + f).sin())
                    .sum::<f64>(),
                0.0,
            )
        },
    ));
    let vmax = 0.5 * lim.velocity;
    lib.push(excitation(
        "closed-loop chirp 0.2-5 Hz".into(),
        ClosedLoop,
        rate,
        &|t| {
            let (f0, f1) = (0.2, 5.0);
            let f = f0 + (f1 - f0) * t / TEST_S;
            let amp = (0.05f64)
                .min(vmax / (2.0 * PI * f))
                .min(0.4 * lim.half_stroke);
            let phase = 2.0 * PI * (f0 * t + 0.5 * (f1 - f0) * t * t / TEST_S);
            (amp * phase.sin() * (t / 0.5).min(1.0), 0.0)
        },
    ));
    lib
}

/// The test as a recording the replay can run (inputs only).
fn as_recording(rec: &Recording, ex: &Excitation, params: Parameters) -> Recording {
    let mut channels = BTreeMap::new();
    channels.insert(ex.drive_name().to_string(), ex.drive.clone());
    channels.insert("pto_force".to_string(), ex.pto_force.clone());
    Recording {
        csv: rec.csv.clone(),
        description: ex.name.clone(),
        mode: ex.mode,
        params,
        uncertain: vec![],
        sensors: rec.sensors.clone(),
        time: ex.time.clone(),
        channels,
        // A next test is played on purpose, from rest.
        start: Default::default(),
    }
}

fn params_for(f: &Fitted, mode: Mode) -> Option<Parameters> {
    let mut p = f.params.clone();
    let closed = mode == Mode::ClosedLoop;
    p.set(param::CONTROLLER_MODE, if closed { 1.0 } else { 0.0 })
        .ok()?;
    p.set(param::REFERENCE_KIND, 0.0).ok()?;
    Some(p)
}

fn feasible(tr: &Trace, lim: &Limits, mode: Mode) -> bool {
    let inside = tr
        .position
        .iter()
        .all(|x| x.abs() <= STROKE_SHARE * lim.half_stroke);
    let saturated = tr
        .command
        .iter()
        .filter(|c| c.abs() >= 0.99 * lim.command)
        .count();
    inside
        && (mode == Mode::OpenLoop
            || (saturated as f64) < SATURATION_SHARE * tr.command.len() as f64)
}

/// Per-channel (name, mean squared difference in noise units) of two traces.
fn differences(rec: &Recording, a: &Trace, b: &Trace) -> Vec<(&'static str, f64)> {
    FIT_CHANNELS
        .iter()
        .filter(|c| rec.channel(c).is_some())
        .map(|&c| {
            let (xa, xb) = (a.channel(c).expect("traced"), b.channel(c).expect("traced"));
            let sigma = rec.noise(c).max(1e-12);
            let ms = xa
                .iter()
                .zip(xb)
                .map(|(p, q)| ((p - q) / sigma).powi(2))
                .sum::<f64>()
                / xa.len().max(1) as f64;
            (c, ms)
        })
        .collect()
}

/// Designs the test that separates `a` from `b` on the rig of `rec`.
pub fn design(rec: &Recording, a: &Fitted, b: &Fitted) -> Option<NextTest> {
    let lim = limits(&rec.params)?;
    let rate = crate::recording::quality::rate_hz(&rec.time).clamp(100.0, 2000.0);
    let mut best: Option<(f64, NextTest)> = None;
    let mut tried = vec![];
    for ex in library(&lim, rate) {
        let run = |f: &Fitted| {
            let p = params_for(f, ex.mode)?;
            let r = as_recording(rec, &ex, p.clone());
            replay(&r, &p, r.len()).ok()
        };
        let (Some(ta), Some(tb)) = (run(a), run(b)) else {
            tried.push((ex.name.clone(), 0.0, false));
            continue;
        };
        let ok = feasible(&ta, &lim, ex.mode) && feasible(&tb, &lim, ex.mode);
        let diffs = differences(rec, &ta, &tb);
        let ratio = diffs.iter().map(|d| d.1.sqrt()).fold(0.0, f64::max);
        let info = diffs.iter().map(|d| d.1).sum::<f64>() * rate;
        tried.push((ex.name.clone(), ratio, ok));
        if ok && best.as_ref().is_none_or(|b| info > b.0) {
            let channels = diffs
                .iter()
                .filter(|d| {
                    d.0 == "position"
                        || d.1.sqrt() >= crate::diagnose::evidence::compare::SEPARATION
                })
                .map(|d| d.0)
                .collect();
            let test = NextTest {
                separates: [a.label(), b.label()],
                channels,
                predicted_difference_noise_ratio: ratio,
                information_per_s: info,
                tried: vec![],
                predicted: [ta.position, tb.position],
                excitation: ex,
            };
            best = Some((info, test));
        }
    }
    best.map(|(_, mut t)| {
        t.tried = tried;
        t
    })
}

/// Writes the test's inputs as a CSV a rig can play (time, drive, pto_force; zero-order hold).
pub fn write_csv(t: &NextTest, path: &std::path::Path) -> Result<(), FileError> {
    let mut w = csv::Writer::from_path(path).map_err(FileError::csv(path))?;
    let ex = &t.excitation;
    w.write_record(["time", ex.drive_name(), "pto_force"])
        .map_err(FileError::csv(path))?;
    for k in 0..ex.time.len() {
        w.write_record([
            format!("{:.6}", ex.time[k]),
            format!("{:.9e}", ex.drive[k]),
            format!("{:.6e}", ex.pto_force[k]),
        ])
        .map_err(FileError::csv(path))?;
    }
    w.flush().map_err(FileError::io(path))
}
