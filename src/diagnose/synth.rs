//! Synthetic rig recordings with one effect hidden in them, for testing the workflow.
//!
//! They do not share the workflow's exact forms: friction is generated with a LuGre (bristle)
//! model while the workflow fits the static Stribeck form; the generator integrates at tolerance
//! 1e-7 (the replay at the default 1e-4) and records at 500 Hz or 1 kHz; sensor noise and 16-bit
//! quantisation are added; the sidecar names the nominal parameters and never the effect's.

use super::effects::Effect;
use crate::model::params::{input, param, Causality, N_INPUTS, VARIABLES};
use crate::model::{state, ControllerMode, Drive, DrivenRig, Parameters, Rig, State, N_STATES};
use crate::simulator::Simulator;
use crate::solver::{OdeSystem, Rosenbrock23};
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

/// Clean trajectories (position, p_A, p_B, p_S) at the recording's rows.
fn simulate(
    p: &Parameters,
    ex: Excitation,
    times: &[f64],
    drive: &dyn Fn(f64) -> f64,
    lugre: Option<LuGre>,
) -> Vec<[f64; 4]> {
    const TOL: f64 = 1e-7;
    let row_inputs = |t: f64| {
        let mut u = [0.0; N_INPUTS];
        if ex.closed() {
            u[input::POSITION_REFERENCE] = drive(t);
        } else {
            u[input::VALVE_COMMAND] = drive(t);
        }
        u
    };
    let mut out = Vec::with_capacity(times.len());
    match lugre {
        None => {
            let mut sim = Simulator::new(p.clone(), row_inputs(0.0), 0.0, TOL)
                .expect("synth parameters are valid");
            for (k, &t) in times.iter().enumerate() {
                if k > 0 {
                    sim.step_to(t).expect("the synthetic run integrates");
                }
                for (i, &v) in row_inputs(t).iter().enumerate() {
                    sim.set_input(i, v).expect("finite input");
                }
                let x = sim.state();
                out.push([
                    x[state::POSITION],
                    x[state::PRESSURE_A],
                    x[state::PRESSURE_B],
                    sim.rig.supply_pressure(x),
                ]);
            }
        }
        Some(l) => {
            // The LuGre state is outside the FMU's model: a plain loop over the 1 ms controller
            // samples, the inputs held from each recording row.
            let rig = Rig::new(p.clone()).expect("synth parameters are valid");
            let ts = rig.pid.sample_time_s;
            let solver = Rosenbrock23::<8> {
                rtol: TOL,
                atol: [1e-10, 1e-7, 1.0, 1.0, 1e-8, 1e-8, 1.0, 1e-10],
                max_steps: 1_000_000,
            };
            let mut x = [0.0; 8];
            x[..N_STATES].copy_from_slice(&rig.initial_state());
            let mut pid = crate::model::controller::PidState::default();
            let mut h = 1e-5;
            let dt_row = times[1] - times[0];
            let n_samples = (times[times.len() - 1] / ts).round() as usize;
            let mut row = 0;
            for k in 0..=n_samples {
                let t = k as f64 * ts;
                let t_row = (t / dt_row + 1e-9).floor() * dt_row;
                let u = row_inputs(t_row);
                while row < times.len() && (times[row] - t).abs() < 1e-9 {
                    out.push([
                        x[state::POSITION],
                        x[state::PRESSURE_A],
                        x[state::PRESSURE_B],
                        rig.supply_pressure(&{
                            let mut s = [0.0; N_STATES];
                            s.copy_from_slice(&x[..N_STATES]);
                            s
                        }),
                    ]);
                    row += 1;
                }
                if k == n_samples {
                    break;
                }
                let command = match rig.mode {
                    ControllerMode::OpenLoop => rig.valve.clamp_command(u[input::VALVE_COMMAND]),
                    ControllerMode::ClosedLoop => {
                        let r = u[input::POSITION_REFERENCE];
                        let rdot = if pid.samples == 0 {
                            0.0
                        } else {
                            (r - pid.previous_reference) / ts
                        };
                        let (c, next) = rig.pid.sample(&pid, r, rdot, x[state::POSITION]);
                        pid = next;
                        c
                    }
                };
                let sys = WithLuGre {
                    inner: DrivenRig {
                        rig: &rig,
                        drive: Drive {
                            command_v: command,
                            pto_force_n: 0.0,
                        },
                    },
                    lugre: l,
                };
                solver
                    .integrate(&sys, &mut x, t, t + ts, &mut h)
                    .expect("the synthetic run integrates");
            }
        }
    }
    out
}

fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    let (u1, u2): (f64, f64) = (rng.gen::<f64>().max(1e-300), rng.gen());
    (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
}

fn quantize(v: f64, step: f64) -> f64 {
    (v / step).round() * step
}

/// Writes `dir/NAME.csv` and `dir/NAME.json`; returns the CSV path.
pub fn synthesize(spec: &Spec, dir: &Path) -> Result<PathBuf, String> {
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let mut p = Parameters::default();
    let closed = spec.excitation.closed();
    p.set(param::CONTROLLER_MODE, if closed { 1.0 } else { 0.0 })
        .map_err(|e| e.to_string())?;
    p.set(param::REFERENCE_KIND, 0.0)
        .map_err(|e| e.to_string())?;
    p.set(param::PTO_DAMPING, 4000.0)
        .map_err(|e| e.to_string())?;
    if spec.uncertain_viscous {
        p.set(param::LOAD_VISCOUS_FRICTION, 1800.0)
            .map_err(|e| e.to_string())?;
    }
    let lugre = spec
        .effect
        .and_then(|e| apply_truth(e, spec.magnitude, &mut p));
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
    let drive = |t: f64| drive_signal(spec.excitation, t, &levels, &phases);
    let n = (spec.duration_s * spec.sample_rate_hz).round() as usize + 1;
    let times: Vec<f64> = (0..n).map(|k| k as f64 / spec.sample_rate_hz).collect();
    let clean = simulate(&p, spec.excitation, &times, &drive, lugre);

    let (pos_noise, p_noise) = if spec.noise == 0 {
        (1e-5, 2e3)
    } else {
        (5e-5, 1e4)
    };
    let (pos_q, p_q) = (0.5 / 65536.0, 250e5 / 65536.0);
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let csv_path = dir.join(format!("{}.csv", spec.name));
    let mut w = csv::Writer::from_path(&csv_path).map_err(|e| e.to_string())?;
    let drive_name = if closed {
        "position_reference"
    } else {
        "valve_command"
    };
    w.write_record([
        "time",
        "position",
        drive_name,
        "pressure_a",
        "pressure_b",
        "supply_pressure",
    ])
    .map_err(|e| e.to_string())?;
    for (k, &t) in times.iter().enumerate() {
        let [y, pa, pb, ps] = clean[k];
        let noisy =
            |v: f64, s: f64, q: f64, rng: &mut ChaCha8Rng| quantize(v + s * gaussian(rng), q);
        let row = [
            format!("{t:.6}"),
            format!("{:.9e}", noisy(y, pos_noise, pos_q, &mut rng)),
            format!("{:.9e}", drive(t)),
            format!("{:.6e}", noisy(pa, p_noise, p_q, &mut rng)),
            format!("{:.6e}", noisy(pb, p_noise, p_q, &mut rng)),
            format!("{:.6e}", noisy(ps, p_noise, p_q, &mut rng)),
        ];
        w.write_record(&row).map_err(|e| e.to_string())?;
    }
    w.flush().map_err(|e| e.to_string())?;

    // The sidecar states what a rig's file knows: every nominal parameter but the effects'.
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
    let json_path = dir.join(format!("{}.json", spec.name));
    std::fs::write(
        &json_path,
        serde_json::to_string_pretty(&sidecar).map_err(|e| e.to_string())?,
    )
    .map_err(|e| e.to_string())?;
    Ok(csv_path)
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
        });
    }
    specs
}
