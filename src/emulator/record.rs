//! Writes a synthetic recording and its sidecar: the emulated rig run through the simulator at
//! the recording's rows, sensor noise, 16-bit quantisation, spikes, dropouts and jittered times.

use super::excitation::drive_signal;
use super::physics::{Hidden, HiddenIntervals, LuGre};
use super::spec::Spec;
use super::truth::truth;
use crate::files::FileError;
use crate::model::params::{input, param, Causality, Variable, N_INPUTS, VARIABLES};
use crate::model::{state, Parameters, HARDWARE_OF_OTHER_RIGS};
use crate::recording::format::{self, Mode, Sensor, SidecarFile};
use crate::simulator::Simulator;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

/// Clean trajectories (position, p_A, p_B, p_S) at the recording's rows, the inputs held from
/// each row, through the simulator (with LuGre friction and the hidden physics beside it when
/// the truth has them).
fn simulate(
    p: &Parameters,
    closed: bool,
    times: &[f64],
    drive: &dyn Fn(f64) -> (f64, f64),
    lugre: Option<LuGre>,
    hidden: &[Hidden],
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
    sim.jacobian_every_step();
    let mut extra = (lugre.is_some() || !hidden.is_empty()).then(|| HiddenIntervals {
        lugre,
        bristle: 0.0,
        hidden: hidden.to_vec(),
        played_v: None,
        load: None,
    });
    let mut out = Vec::with_capacity(times.len());
    for (k, &t) in times.iter().enumerate() {
        if k > 0 {
            match extra.as_mut() {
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
        let supply_offset: f64 = hidden.iter().map(|h| h.supply_offset(t)).sum();
        let gain_a: f64 = hidden.iter().map(|h| h.pressure_a_gain()).product();
        out.push([
            x[state::POSITION],
            gain_a * x[state::PRESSURE_A],
            x[state::PRESSURE_B],
            sim.rig.supply_pressure(x) + supply_offset,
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

/// Sample times: on the grid, or jittered (the recorded times are the true sampling instants).
fn sample_times(spec: &Spec, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let n = ((spec.duration_s + spec.lead_in_s) * spec.sample_rate_hz).round() as usize + 1;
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
    // Another rig's hardware is in the truth's parameters, not in physics beside the model.
    let beside: Vec<Hidden> = spec
        .hidden
        .iter()
        .copied()
        .filter(|h| h.hardware().is_empty())
        .collect();
    let clean = simulate(&p, closed, &times, &drive, lugre, &beside)?;
    // The rows the logger saw: from the end of the lead-in on.
    let skip = (spec.lead_in_s * spec.sample_rate_hz).round() as usize;
    let (times, clean) = (&times[skip..], &clean[skip..]);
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
    let mode = if closed {
        Mode::ClosedLoop
    } else {
        Mode::OpenLoop
    };
    let mut header = vec![
        format::TIME,
        format::POSITION,
        mode.drive_channel(),
        format::PTO_FORCE,
    ];
    if !spec.position_only {
        header.extend([
            format::PRESSURE_A,
            format::PRESSURE_B,
            format::SUPPLY_PRESSURE,
        ]);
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
        let mut row = vec![format!("{:.6}", t - spec.lead_in_s)];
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
    write_sidecar(spec, dir, mode, [pos_noise, pos_q, p_noise, p_q])
}

/// The sidecar states what a rig's file knows: every nominal parameter but the effects', one of
/// them possibly wrong.
fn write_sidecar(
    spec: &Spec,
    dir: &Path,
    mode: Mode,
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
    let mut nominal = Parameters::default();
    nominal
        .set(param::PTO_DAMPING, super::truth::SYNTHETIC_PTO_DAMPING)
        .map_err(|e| FileError::Content(format!("synthetic rig: {e}")))?;
    for &(index, value) in &spec.rig {
        nominal
            .set(index, value)
            .map_err(|e| FileError::Content(format!("synthetic rig: {e}")))?;
    }
    let description = format!(
        "synthetic {} test, {} Hz",
        spec.excitation.name(),
        spec.sample_rate_hz
    );
    let mut side = SidecarFile::new(mode, description);
    // A rig's file states the hardware of other rigs only where the rig has it.
    let hardware = |v: &Variable| {
        HARDWARE_OF_OTHER_RIGS.contains(&v.index) && !spec.rig.iter().any(|&(i, _)| i == v.index)
    };
    for v in VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Parameter && !hidden.contains(&v.index))
        .filter(|v| !v.name.starts_with("initial.") && !hardware(v))
    {
        side.parameters
            .insert(v.name.to_string(), nominal.get(v.index));
    }
    if !spec.uncertain_viscous {
        side.parameters
            .insert("load.viscous_friction".into(), 1500.0);
    }
    if let Some((index, value)) = spec.wrong_stated {
        let name = crate::model::params::parameter_info(index).name;
        side.parameters.insert(name.into(), value);
    }
    // A log that starts mid-run cannot state where the rod was when the run started.
    let stated_initial: &[(&str, f64)] = if spec.lead_in_s > 0.0 {
        &[]
    } else {
        &[
            (format::POSITION, 0.0),
            (format::PRESSURE_A, 5.0e6),
            (format::PRESSURE_B, 5.0e6),
        ]
    };
    side.initial = stated_initial
        .iter()
        .map(|&(k, v)| (k.to_string(), v))
        .collect();
    let sensor = |noise_std, resolution| Sensor {
        noise_std: Some(noise_std),
        resolution: Some(resolution),
        at: None,
    };
    side.sensors
        .insert(format::POSITION.into(), sensor(pos_noise, pos_q));
    if !spec.position_only {
        for channel in [
            format::PRESSURE_A,
            format::PRESSURE_B,
            format::SUPPLY_PRESSURE,
        ] {
            side.sensors.insert(channel.into(), sensor(p_noise, p_q));
        }
    }
    if spec.uncertain_viscous {
        side.uncertain
            .insert("load.viscous_friction".into(), [1000.0, 2500.0]);
    }
    for d in &spec.declared {
        let name = crate::model::params::parameter_info(d.index).name;
        side.parameters
            .insert(name.into(), Parameters::default().get(d.index));
        side.uncertain.insert(name.into(), d.range);
    }
    side.write(&dir.join(format!("{}.json", spec.name)))?;
    Ok(dir.join(format!("{}.csv", spec.name)))
}
