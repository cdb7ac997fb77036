//! Synthetic rig recordings with one effect hidden in them, for testing the workflow.
//!
//! They do not share the workflow's exact forms: friction is generated with a LuGre (bristle)
//! model while the workflow fits the static Stribeck form; the generator integrates at tolerance
//! 1e-7 (the replay at the default 1e-4) and records at 500 Hz or 1 kHz; sensor noise and 16-bit
//! quantisation are added; the sidecar names the nominal parameters and never the effect's.

use super::effects::Effect;
use crate::files::FileError;
use crate::model::params::{input, param, Causality, N_INPUTS, VARIABLES};
use crate::model::{state, Drive, DrivenRig, Parameters, Rig, State, N_STATES};
use crate::simulator::{IntervalIntegrator, Simulator};
use crate::solver::{OdeSystem, Rosenbrock23, SolverError, SolverStats};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::json;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Excitation {
    /// Open loop: voltage pulses +a, 0, -a, 0 of random height.
    OpenSteps,
    /// Open loop: a +-5 V triangle, 2 s period.
    OpenTriangle,
    /// Open loop: small commands around centre (+-1 V triangle and +-0.6 V pulses).
    OpenCentre,
    /// Closed loop: reference steps to random levels.
    ClosedSteps,
    /// Closed loop: a four-tone multisine reference.
    ClosedMultisine,
}

impl Excitation {
    pub fn name(self) -> &'static str {
        match self {
            Excitation::OpenSteps => "open_steps",
            Excitation::OpenTriangle => "open_triangle",
            Excitation::OpenCentre => "open_centre",
            Excitation::ClosedSteps => "closed_steps",
            Excitation::ClosedMultisine => "closed_multisine",
        }
    }

    fn closed(self) -> bool {
        matches!(self, Excitation::ClosedSteps | Excitation::ClosedMultisine)
    }
}

#[derive(Clone, Debug)]
pub struct Spec {
    pub name: String,
    pub effect: Option<Effect>,
    /// 0 or 1: the smaller or the larger magnitude of the effect.
    pub magnitude: usize,
    pub excitation: Excitation,
    /// 0 or 1: quiet or noisy sensors.
    pub noise: usize,
    pub duration_s: f64,
    pub sample_rate_hz: f64,
    pub seed: u64,
    /// Whether the sidecar declares the viscous friction uncertain (and the rig's differs).
    pub uncertain_viscous: bool,
    /// A second hidden effect (at the same magnitude), for two-effect recordings.
    pub second: Option<Effect>,
    /// Data-acquisition faults written into the recording.
    pub faults: Faults,
    /// A stated value the sidecar gets wrong: (parameter index, value written in the sidecar).
    pub wrong_stated: Option<(usize, f64)>,
    /// Record the position only (no pressure channels).
    pub position_only: bool,
    /// Play these inputs instead of the excitation (a next_test.csv).
    pub input: Option<InputSignal>,
}

/// The faults of a data acquisition (spec: never to be named as effects).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Faults {
    /// Outlier spikes per channel, 30-100 noise standard deviations, at random rows.
    pub spikes: usize,
    /// Empty cells: this many random single cells plus one stretch of 0.3 s in every channel.
    pub dropouts: usize,
    /// Sample times jittered uniformly by up to +-this many seconds.
    pub jitter_s: f64,
}

/// Inputs read from a CSV (time, valve_command or position_reference, optional pto_force), held
/// between rows.
#[derive(Clone, Debug, PartialEq)]
pub struct InputSignal {
    pub closed_loop: bool,
    pub time: Vec<f64>,
    pub drive: Vec<f64>,
    pub pto_force: Vec<f64>,
}

impl InputSignal {
    pub fn read(path: &Path) -> Result<InputSignal, FileError> {
        let mut rdr = csv::Reader::from_path(path).map_err(FileError::csv(path))?;
        let headers: Vec<String> = rdr
            .headers()
            .map_err(FileError::csv(path))?
            .iter()
            .map(|h| h.trim().to_string())
            .collect();
        let col = |n: &str| headers.iter().position(|h| h == n);
        let (closed_loop, drive_col) = match (col("valve_command"), col("position_reference")) {
            (Some(c), _) => (false, c),
            (None, Some(c)) => (true, c),
            _ => {
                return Err(FileError::Content(format!(
                    "{}: line 1: needs a valve_command or position_reference column",
                    path.display()
                )))
            }
        };
        let (t_col, f_col) = (
            col("time").ok_or_else(|| {
                FileError::Content(format!("{}: line 1: no time column", path.display()))
            })?,
            col("pto_force"),
        );
        let mut sig = InputSignal {
            closed_loop,
            time: vec![],
            drive: vec![],
            pto_force: vec![],
        };
        for (line, r) in rdr.records().enumerate() {
            let r = r.map_err(FileError::csv(path))?;
            let num = |c: usize| -> Result<f64, FileError> {
                r.get(c).unwrap_or("").trim().parse::<f64>().map_err(|_| {
                    FileError::Content(format!(
                        "{}: line {}, column {}: not a number",
                        path.display(),
                        line + 2,
                        c + 1
                    ))
                })
            };
            sig.time.push(num(t_col)?);
            sig.drive.push(num(drive_col)?);
            sig.pto_force
                .push(f_col.map(num).transpose()?.unwrap_or(0.0));
        }
        if sig.time.len() < 2 {
            return Err(FileError::Content(format!(
                "{}: fewer than two rows",
                path.display()
            )));
        }
        Ok(sig)
    }

    /// (drive, pto_force) held from the last row at or before t.
    fn at(&self, t: f64) -> (f64, f64) {
        let k = self
            .time
            .partition_point(|&x| x <= t + 1e-9)
            .saturating_sub(1);
        (self.drive[k], self.pto_force[k])
    }

    fn duration(&self) -> f64 {
        self.time[self.time.len() - 1] - self.time[0]
    }
}

impl Spec {
    /// A 8 s open-loop step recording without effect, faults or mistakes, to build on.
    pub fn plain() -> Spec {
        Spec {
            name: "plain".into(),
            effect: None,
            magnitude: 0,
            excitation: Excitation::OpenSteps,
            noise: 0,
            duration_s: 8.0,
            sample_rate_hz: 500.0,
            seed: 1,
            uncertain_viscous: false,
            second: None,
            faults: Faults::default(),
            wrong_stated: None,
            position_only: false,
            input: None,
        }
    }

    fn closed(&self) -> bool {
        match &self.input {
            Some(i) => i.closed_loop,
            None => self.excitation.closed(),
        }
    }

    /// The same rig and hidden truth playing `input` instead (the next test of a diagnosis).
    /// `round` counts the tests played after the first recording (its noise is drawn anew).
    pub fn playing(&self, name: &str, input: InputSignal, round: u64) -> Spec {
        Spec {
            name: name.to_string(),
            duration_s: input.duration(),
            seed: self.seed + 5000 * round,
            faults: Faults::default(),
            input: Some(input),
            ..self.clone()
        }
    }

    /// The values the recording's truth was generated with (effect parameter, value).
    pub fn truths(&self) -> Vec<(usize, f64)> {
        let mut p = Parameters::default();
        let mut out = vec![];
        for e in self.effect.iter().chain(self.second.iter()) {
            match apply_truth(*e, self.magnitude, &mut p) {
                Some(l) => out.push((param::FRICTION_COULOMB, l.coulomb)),
                None => out.push((e.parameters()[0].index, p.get(e.parameters()[0].index))),
            }
        }
        out
    }
}

/// LuGre friction: bristle stiffness, micro-damping, and the Stribeck curve g(v) it settles to.
#[derive(Clone, Copy, Debug)]
pub struct LuGre {
    pub sigma0: f64,
    pub sigma1: f64,
    pub coulomb: f64,
    pub stiction: f64,
    pub stribeck_velocity: f64,
}

impl LuGre {
    fn g(&self, v: f64) -> f64 {
        self.coulomb
            + (self.stiction - self.coulomb) * (-(v / self.stribeck_velocity).powi(2)).exp()
    }
}

/// The true values each effect is generated with, at the two magnitudes.
fn apply_truth(effect: Effect, magnitude: usize, p: &mut Parameters) -> Option<LuGre> {
    let pick = |a: f64, b: f64| if magnitude == 0 { a } else { b };
    let set = |p: &mut Parameters, i, v| p.set(i, v).expect("synth values lie in range");
    match effect {
        Effect::CoulombFriction => {
            let fc = pick(150.0, 400.0);
            return Some(LuGre {
                sigma0: 2e5,
                sigma1: 2000.0,
                coulomb: fc,
                stiction: 1.4 * fc,
                stribeck_velocity: 0.005,
            });
        }
        Effect::ValveDeadTime => set(p, param::VALVE_DEAD_TIME, pick(4e-3, 12e-3)),
        Effect::SpoolOverlap => set(p, param::VALVE_OVERLAP, pick(40e-6, 120e-6)),
        Effect::InternalLeakage => set(p, param::CYLINDER_INTERNAL_LEAKAGE, pick(3e-12, 2e-11)),
        Effect::EntrainedAir => set(p, param::FLUID_AIR_FRACTION, pick(0.01, 0.05)),
        Effect::SupplyPressureDroop => {
            set(p, param::SUPPLY_MODEL, 1.0);
            set(p, param::SUPPLY_PUMP_FLOW, pick(1.5e-4, 0.8e-4));
        }
    }
    None
}

/// The drive signal (V open loop, m closed loop) at time t.
fn drive_signal(ex: Excitation, t: f64, levels: &[f64], phases: &[f64]) -> f64 {
    match ex {
        Excitation::OpenSteps => {
            let k = (t / 0.3).floor() as usize;
            let a = levels[(k / 4) % levels.len()];
            [a, 0.0, -a, 0.0][k % 4]
        }
        Excitation::OpenTriangle => {
            let ph = (t / 2.0).fract();
            5.0 * if ph < 0.25 {
                4.0 * ph
            } else if ph < 0.75 {
                2.0 - 4.0 * ph
            } else {
                4.0 * ph - 4.0
            }
        }
        Excitation::OpenCentre => {
            let ph = t.fract();
            let tri = if ph < 0.25 {
                4.0 * ph
            } else if ph < 0.75 {
                2.0 - 4.0 * ph
            } else {
                4.0 * ph - 4.0
            };
            let k = (t / 0.25).floor() as usize;
            tri + [0.6, 0.0, -0.6, 0.0][k % 4] * (1.0 - (t / 4.0).floor() % 2.0)
        }
        Excitation::ClosedSteps => {
            levels[((t / 1.0).floor() as usize) % levels.len()] * (t >= 0.2) as u8 as f64
        }
        Excitation::ClosedMultisine => {
            let f = [0.2, 0.45, 0.9, 1.7];
            let a = [0.05, 0.025, 0.012, 0.006];
            let ramp = (t / 1.0).min(1.0);
            ramp * (0..4)
                .map(|i| a[i] * (2.0 * PI * f[i] * t + phases[i]).sin())
                .sum::<f64>()
        }
    }
}

/// Rig plus the LuGre bristle state (index 7), friction off in the rig itself.
struct WithLuGre<'a> {
    inner: DrivenRig<'a>,
    lugre: LuGre,
}

impl OdeSystem<8> for WithLuGre<'_> {
    fn rhs(&self, x: &[f64; 8], dx: &mut [f64; 8]) {
        let mut s: State = [0.0; N_STATES];
        s.copy_from_slice(&x[..N_STATES]);
        let mut d = [0.0; N_STATES];
        self.inner.rhs(&s, &mut d);
        let v = x[state::VELOCITY];
        let l = &self.lugre;
        let dz = v - l.sigma0 * v.abs() * x[7] / l.g(v);
        let f = l.sigma0 * x[7] + l.sigma1 * dz;
        d[state::VELOCITY] -= f / self.inner.rig.rod.mass_kg;
        dx[..N_STATES].copy_from_slice(&d);
        dx[7] = dz;
    }

    fn project(&self, x: &mut [f64; 8]) -> bool {
        let mut s: State = [0.0; N_STATES];
        s.copy_from_slice(&x[..N_STATES]);
        let changed = self.inner.rig.project_to_floor(&mut s);
        x[..N_STATES].copy_from_slice(&s);
        changed
    }
}

/// The simulator's intervals integrated with the LuGre bristle state beside the rig's: the
/// controller timing, dead time and inputs stay the simulator's own.
struct LuGreIntervals {
    lugre: LuGre,
    bristle: f64,
}

impl IntervalIntegrator for LuGreIntervals {
    fn integrate(
        &mut self,
        rig: &Rig,
        drive: Drive,
        solver: &Rosenbrock23<N_STATES>,
        x: &mut State,
        span: (f64, f64),
        h: &mut f64,
    ) -> Result<SolverStats, SolverError> {
        let mut atol = [1e-10; 8];
        atol[..N_STATES].copy_from_slice(&solver.atol);
        let solver8 = Rosenbrock23::<8> {
            rtol: solver.rtol,
            atol,
            max_steps: solver.max_steps,
        };
        let mut x8 = [0.0; 8];
        x8[..N_STATES].copy_from_slice(x);
        x8[7] = self.bristle;
        let sys = WithLuGre {
            inner: DrivenRig { rig, drive },
            lugre: self.lugre,
        };
        let stats = solver8.integrate(&sys, &mut x8, span.0, span.1, h)?;
        x.copy_from_slice(&x8[..N_STATES]);
        self.bristle = x8[7];
        Ok(stats)
    }
}

/// Clean trajectories (position, p_A, p_B, p_S) at the recording's rows, the inputs held from
/// each row, through the simulator (with LuGre friction beside it when the truth has it).
fn simulate(
    p: &Parameters,
    closed: bool,
    times: &[f64],
    drive: &dyn Fn(f64) -> (f64, f64),
    lugre: Option<LuGre>,
) -> Result<Vec<[f64; 4]>, FileError> {
    const TOL: f64 = 1e-7;
    let row_inputs = |t: f64| {
        let mut u = [0.0; N_INPUTS];
        let (d, f) = drive(t);
        u[if closed {
            input::POSITION_REFERENCE
        } else {
            input::VALVE_COMMAND
        }] = d;
        u[input::PTO_FORCE] = f;
        u
    };
    let e =
        |e: crate::simulator::SimError| FileError::Content(format!("the synthetic run fails: {e}"));
    let mut sim = Simulator::new(p.clone(), row_inputs(times[0]), times[0], TOL).map_err(e)?;
    let mut friction = lugre.map(|lugre| LuGreIntervals {
        lugre,
        bristle: 0.0,
    });
    let mut out = Vec::with_capacity(times.len());
    for (k, &t) in times.iter().enumerate() {
        if k > 0 {
            match friction.as_mut() {
                Some(f) => sim.step_to_with(t, f),
                None => sim.step_to(t),
            }
            .map_err(e)?;
        }
        for (i, &v) in row_inputs(t).iter().enumerate() {
            sim.set_input(i, v).map_err(e)?;
        }
        sim.latch_valve_command_now();
        let x = sim.state();
        out.push([
            x[state::POSITION],
            x[state::PRESSURE_A],
            x[state::PRESSURE_B],
            sim.rig.supply_pressure(x),
        ]);
    }
    Ok(out)
}

fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    let (u1, u2): (f64, f64) = (rng.gen::<f64>().max(1e-300), rng.gen());
    (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
}

fn quantize(v: f64, step: f64) -> f64 {
    (v / step).round() * step
}

/// The rig's true parameters and the LuGre friction of `spec`'s hidden effects.
fn truth(spec: &Spec) -> Result<(Parameters, Option<LuGre>), FileError> {
    let mut p = Parameters::default();
    let closed = spec.closed();
    let e = |e: crate::model::ModelError| FileError::Content(format!("synthetic rig: {e}"));
    p.set(param::CONTROLLER_MODE, if closed { 1.0 } else { 0.0 })
        .map_err(e)?;
    p.set(param::REFERENCE_KIND, 0.0).map_err(e)?;
    p.set(param::PTO_DAMPING, 4000.0).map_err(e)?;
    if spec.uncertain_viscous {
        p.set(param::LOAD_VISCOUS_FRICTION, 1800.0).map_err(e)?;
    }
    let mut lugre = None;
    for effect in spec.effect.iter().chain(spec.second.iter()) {
        lugre = apply_truth(*effect, spec.magnitude, &mut p).or(lugre);
    }
    Ok((p, lugre))
}

/// Sample times: on the grid, or jittered (the recorded times are the true sampling instants).
fn sample_times(spec: &Spec, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let n = (spec.duration_s * spec.sample_rate_hz).round() as usize + 1;
    let dt = 1.0 / spec.sample_rate_hz;
    let j = spec.faults.jitter_s.min(0.4 * dt);
    (0..n)
        .map(|k| {
            let t = k as f64 * dt;
            if k == 0 || j == 0.0 {
                t
            } else {
                t + rng.gen_range(-j..j)
            }
        })
        .collect()
}

/// The recorded value of one measured channel: noise, quantisation, spikes, dropouts.
struct Channel {
    noise: f64,
    step: f64,
}

fn noisy(v: f64, c: &Channel, rng: &mut ChaCha8Rng) -> f64 {
    quantize(v + c.noise * gaussian(rng), c.step)
}

/// Rows (per channel) turned into spikes and into empty cells.
fn fault_rows(spec: &Spec, n: usize, rate: f64, rng: &mut ChaCha8Rng) -> (Vec<usize>, Vec<usize>) {
    let spikes = (0..spec.faults.spikes)
        .map(|_| rng.gen_range(5..n - 5))
        .collect();
    let mut empty: Vec<usize> = (0..spec.faults.dropouts)
        .map(|_| rng.gen_range(1..n))
        .collect();
    if spec.faults.dropouts > 0 {
        let start = rng.gen_range(n / 4..n / 2);
        empty.extend(start..(start + (0.3 * rate) as usize).min(n));
    }
    (spikes, empty)
}

/// Writes `dir/NAME.csv` and `dir/NAME.json`; returns the CSV path.
pub fn synthesize(spec: &Spec, dir: &Path) -> Result<PathBuf, FileError> {
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let closed = spec.closed();
    let (p, lugre) = truth(spec)?;
    let levels: Vec<f64> = (0..16)
        .map(|_| {
            if closed {
                rng.gen_range(-0.15..0.15)
            } else {
                rng.gen_range(1.5..6.0)
            }
        })
        .collect();
    let phases: Vec<f64> = (0..4).map(|_| rng.gen_range(0.0..2.0 * PI)).collect();
    let drive = |t: f64| match &spec.input {
        Some(i) => i.at(t),
        None => (drive_signal(spec.excitation, t, &levels, &phases), 0.0),
    };
    let times = sample_times(spec, &mut rng);
    let clean = simulate(&p, closed, &times, &drive, lugre)?;
    let (pos_noise, p_noise) = if spec.noise == 0 {
        (1e-5, 2e3)
    } else {
        (5e-5, 1e4)
    };
    let (pos_q, p_q) = (0.5 / 65536.0, 250e5 / 65536.0);
    let pos = Channel {
        noise: pos_noise,
        step: pos_q,
    };
    let pres = Channel {
        noise: p_noise,
        step: p_q,
    };
    let (spikes, empty) = fault_rows(spec, times.len(), spec.sample_rate_hz, &mut rng);
    crate::files::create_dir(dir)?;
    let csv_path = dir.join(format!("{}.csv", spec.name));
    let mut w = csv::Writer::from_path(&csv_path).map_err(FileError::csv(&csv_path))?;
    let drive_name = if closed {
        "position_reference"
    } else {
        "valve_command"
    };
    let mut header = vec!["time", "position", drive_name, "pto_force"];
    if !spec.position_only {
        header.extend(["pressure_a", "pressure_b", "supply_pressure"]);
    }
    w.write_record(&header).map_err(FileError::csv(&csv_path))?;
    for (k, &t) in times.iter().enumerate() {
        let (d, f) = drive(t);
        let mut values = vec![(noisy(clean[k][0], &pos, &mut rng), pos_noise)];
        if !spec.position_only {
            for &v in &clean[k][1..4] {
                values.push((noisy(v, &pres, &mut rng), p_noise));
            }
        }
        let mut row = vec![format!("{t:.6}")];
        for (i, (v, sigma)) in values.into_iter().enumerate() {
            let sign = if rng.gen::<bool>() { 1.0 } else { -1.0 };
            let spiked = if spikes.contains(&k) {
                v + sign * rng.gen_range(30.0..100.0) * sigma
            } else {
                v
            };
            // Each channel drops its own cells: the position and the pressures at other rows.
            let dropped = empty.contains(&((k + 7 * i) % times.len().max(1)));
            row.push(if dropped {
                String::new()
            } else if i == 0 {
                format!("{spiked:.9e}")
            } else {
                format!("{spiked:.6e}")
            });
            if i == 0 {
                row.push(format!("{d:.9e}"));
                row.push(format!("{f:.6e}"));
            }
        }
        w.write_record(&row).map_err(FileError::csv(&csv_path))?;
    }
    w.flush().map_err(FileError::io(&csv_path))?;
    write_sidecar(spec, dir, closed, [pos_noise, pos_q, p_noise, p_q])
}

/// The sidecar states what a rig's file knows: every nominal parameter but the effects', one of
/// them possibly wrong.
fn write_sidecar(
    spec: &Spec,
    dir: &Path,
    closed: bool,
    noise: [f64; 4],
) -> Result<PathBuf, FileError> {
    let [pos_noise, pos_q, p_noise, p_q] = noise;
    let hidden = [
        param::FRICTION_COULOMB,
        param::FRICTION_STATIC,
        param::FRICTION_STRIBECK_VELOCITY,
        param::FRICTION_SMOOTHING_VELOCITY,
        param::VALVE_DEAD_TIME,
        param::VALVE_OVERLAP,
        param::CYLINDER_INTERNAL_LEAKAGE,
        param::FLUID_AIR_FRACTION,
        param::SUPPLY_MODEL,
        param::SUPPLY_PUMP_FLOW,
        param::CONTROLLER_MODE,
        param::REFERENCE_KIND,
        param::LOAD_VISCOUS_FRICTION,
    ];
    let nominal = Parameters::default();
    let mut params = serde_json::Map::new();
    for v in VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Parameter && !hidden.contains(&v.index))
    {
        if !v.name.starts_with("initial.") {
            params.insert(
                v.name.to_string(),
                json!(if v.index == param::PTO_DAMPING {
                    4000.0
                } else {
                    nominal.get(v.index)
                }),
            );
        }
    }
    if !spec.uncertain_viscous {
        params.insert("load.viscous_friction".into(), json!(1500.0));
    }
    if let Some((index, value)) = spec.wrong_stated {
        params.insert(
            crate::model::params::parameter_info(index).name.into(),
            json!(value),
        );
    }
    let mut sidecar = json!({
        "format": "hydrowave-recording/1",
        "description": format!("synthetic {} test, {} Hz", spec.excitation.name(), spec.sample_rate_hz),
        "mode": if closed { "closed_loop" } else { "open_loop" },
        "parameters": params,
        "initial": { "position": 0.0, "pressure_a": 5.0e6, "pressure_b": 5.0e6 },
        "sensors": {
            "position": { "noise_std": pos_noise, "resolution": pos_q },
            "pressure_a": { "noise_std": p_noise, "resolution": p_q },
            "pressure_b": { "noise_std": p_noise, "resolution": p_q },
            "supply_pressure": { "noise_std": p_noise, "resolution": p_q }
        }
    });
    if spec.uncertain_viscous {
        sidecar["uncertain"] = json!({ "load.viscous_friction": [1000.0, 2500.0] });
    }
    if spec.position_only {
        sidecar["sensors"] = json!({ "position": { "noise_std": pos_noise, "resolution": pos_q } });
    }
    let json_path = dir.join(format!("{}.json", spec.name));
    let text = serde_json::to_string_pretty(&sidecar)
        .map_err(|e| FileError::Content(format!("{}: {e}", json_path.display())))?;
    std::fs::write(&json_path, text).map_err(FileError::io(&json_path))?;
    Ok(dir.join(format!("{}.csv", spec.name)))
}

/// The hidden-effect suite: every effect at two magnitudes and two noise levels, on excitations
/// an engineer would choose for it, plus recordings with no effect.
pub fn suite(duration_s: f64) -> Vec<Spec> {
    use Excitation::*;
    let mut specs = vec![];
    let mut seed = 100;
    let tests: [(Effect, [Excitation; 2]); 6] = [
        (Effect::CoulombFriction, [OpenTriangle, ClosedMultisine]),
        (Effect::ValveDeadTime, [OpenSteps, ClosedSteps]),
        (Effect::SpoolOverlap, [OpenCentre, OpenTriangle]),
        (Effect::InternalLeakage, [OpenSteps, ClosedSteps]),
        (Effect::EntrainedAir, [OpenSteps, ClosedSteps]),
        (Effect::SupplyPressureDroop, [OpenSteps, OpenTriangle]),
    ];
    for (effect, ex) in tests {
        for magnitude in 0..2 {
            for noise in 0..2 {
                seed += 1;
                specs.push(Spec {
                    name: format!("{}_m{magnitude}_n{noise}", effect.name()),
                    effect: Some(effect),
                    magnitude,
                    excitation: ex[(magnitude + noise) % 2],
                    noise,
                    duration_s,
                    sample_rate_hz: if seed % 2 == 0 { 1000.0 } else { 500.0 },
                    seed,
                    uncertain_viscous: seed % 3 == 0,
                    ..Spec::plain()
                });
            }
        }
    }
    for (i, ex) in [OpenSteps, OpenTriangle, ClosedSteps, ClosedMultisine]
        .into_iter()
        .enumerate()
    {
        specs.push(Spec {
            name: format!("none_{}", ex.name()),
            effect: None,
            magnitude: 0,
            excitation: ex,
            noise: i % 2,
            duration_s,
            sample_rate_hz: if i % 2 == 0 { 1000.0 } else { 500.0 },
            seed: 900 + i as u64,
            uncertain_viscous: i == 1,
            ..Spec::plain()
        });
    }
    specs
}

/// The trust suite beyond one effect at a time: two effects at once, data-acquisition faults,
/// wrong stated values (load, PTO, supply, valve) and look-alikes in position-only closed loop.
pub fn trust_suite(duration_s: f64) -> Vec<Spec> {
    use Excitation::*;
    let base = |name: &str, seed: u64, excitation| Spec {
        name: name.into(),
        excitation,
        duration_s,
        seed,
        ..Spec::plain()
    };
    let effect = |name: &str, seed, ex, e: Effect, m: usize| Spec {
        effect: Some(e),
        magnitude: m,
        ..base(name, seed, ex)
    };
    let wrong = |name: &str, seed, ex, index: usize, stated: f64| Spec {
        wrong_stated: Some((index, stated)),
        ..base(name, seed, ex)
    };
    let faults = Faults {
        spikes: 20,
        dropouts: 40,
        jitter_s: 0.0,
    };
    vec![
        Spec {
            second: Some(Effect::InternalLeakage),
            ..effect(
                "pair_dead_time_leakage",
                1201,
                OpenSteps,
                Effect::ValveDeadTime,
                1,
            )
        },
        Spec {
            second: Some(Effect::ValveDeadTime),
            ..effect(
                "pair_droop_dead_time",
                1202,
                OpenSteps,
                Effect::SupplyPressureDroop,
                1,
            )
        },
        Spec {
            faults: faults.clone(),
            ..base("faults_none_open_steps", 1301, OpenSteps)
        },
        Spec {
            faults: faults.clone(),
            noise: 1,
            ..base("faults_none_closed_multisine", 1302, ClosedMultisine)
        },
        Spec {
            faults: Faults {
                jitter_s: 0.3e-3,
                ..Faults::default()
            },
            sample_rate_hz: 1000.0,
            ..base("jitter_none_closed_steps", 1303, ClosedSteps)
        },
        Spec {
            faults,
            ..effect(
                "faults_dead_time",
                1304,
                OpenSteps,
                Effect::ValveDeadTime,
                0,
            )
        },
        wrong(
            "wrong_pto_damping",
            1401,
            ClosedSteps,
            param::PTO_DAMPING,
            10000.0,
        ),
        wrong("wrong_load_mass", 1402, OpenSteps, param::LOAD_MASS, 60.0),
        wrong(
            "wrong_supply_pressure",
            1403,
            OpenTriangle,
            param::SUPPLY_PRESSURE,
            1.3e7,
        ),
        wrong(
            "wrong_valve_gain",
            1404,
            OpenSteps,
            param::VALVE_GAIN,
            0.8 * Parameters::default().get(param::VALVE_GAIN),
        ),
        Spec {
            wrong_stated: Some((param::PTO_DAMPING, 10000.0)),
            ..effect(
                "dead_time_and_wrong_pto_damping",
                1405,
                ClosedSteps,
                Effect::ValveDeadTime,
                1,
            )
        },
        Spec {
            position_only: true,
            noise: 1,
            ..effect(
                "position_only_friction",
                1501,
                ClosedMultisine,
                Effect::CoulombFriction,
                1,
            )
        },
        Spec {
            position_only: true,
            noise: 1,
            ..effect(
                "position_only_leakage",
                1502,
                ClosedMultisine,
                Effect::InternalLeakage,
                0,
            )
        },
    ]
}
