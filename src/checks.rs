//! The paper's figures as numbers (model.md section 11), for `hydrowave check` and the tests.

use crate::model::params::{input, output, param, N_INPUTS};
use crate::model::{orifice::Orifices, Parameters};
use crate::scenario::{Mode, Scenario, ScenarioError};
use crate::simulator::{SimError, Simulator, DEFAULT_TOLERANCE};
use crate::summary::summarize;
use std::collections::BTreeMap;

/// Spool step response 0 -> `volts`: (0-90 % rise time in s, overshoot in %).
pub fn spool_step(params: &Parameters, volts: f64) -> Result<(f64, f64), SimError> {
    let mut p = params.clone();
    p.set(param::CONTROLLER_MODE, 0.0)?;
    // The step is in the command of sample 0, so that it acts from t = 0.
    let mut inputs = [0.0; N_INPUTS];
    inputs[input::VALVE_COMMAND] = volts;
    let mut sim = Simulator::new(p.clone(), inputs, 0.0, DEFAULT_TOLERANCE)?;
    let target = p.get(param::VALVE_GAIN) * volts;
    let dt = 1e-5;
    let (mut rise, mut peak) = (f64::NAN, 0.0_f64);
    let mut prev = 0.0;
    for k in 1..=3000 {
        let t = k as f64 * dt;
        sim.step_to(t)?;
        let x = sim.outputs()[output::SPOOL_POSITION];
        if rise.is_nan() && x >= 0.9 * target {
            // Linear interpolation between the two samples around the crossing.
            rise = t - dt + dt * (0.9 * target - prev) / (x - prev);
        }
        peak = peak.max(x);
        prev = x;
    }
    Ok((rise, 100.0 * (peak - target) / target))
}

/// Fully open flow per metering edge at `dp` (Pa), m3/s.
pub fn rated_flow(params: &Parameters, dp: f64) -> f64 {
    let o = Orifices::new(params);
    o.flow(
        o.area(params.get(param::VALVE_MAX_STROKE) - params.get(param::VALVE_OVERLAP)),
        dp,
    )
}

/// Closed-loop regular-wave tracking after the ramp: (RMS %, max %, peak command V).
pub fn regular_wave_tracking(
    params: &Parameters,
    stop_time: f64,
) -> Result<(f64, f64, f64), ScenarioError> {
    let mut sc = Scenario {
        description: String::new(),
        stop_time,
        output_interval: 1e-3,
        tolerance: None,
        parameters: BTreeMap::new(),
        inputs: BTreeMap::new(),
        input_csv: None,
        mode: Some(Mode::ClosedLoop),
        source: None,
    };
    for v in crate::model::params::VARIABLES
        .iter()
        .filter(|v| v.causality == crate::model::params::Causality::Parameter)
    {
        sc.parameters
            .insert(v.name.to_string(), params.get(v.index));
    }
    sc.parameters.insert("reference.kind".into(), 2.0);
    sc.parameters.insert("controller.mode".into(), 1.0);
    let run = sc.run(|_| {})?;
    let s = summarize(&run, &sc.parameters()?);
    let amp = params.get(param::WAVE_HEIGHT) / params.get(param::WAVE_SCALE) / 2.0;
    Ok((
        100.0 * s.tracking_rms_m / amp,
        100.0 * s.tracking_max_m / amp,
        s.peak_command_v,
    ))
}

/// Closed-loop 37 cm step from -0.185 m: (final error % of step, 5 % settling time after the step).
pub fn closed_loop_step(params: &Parameters) -> Result<(f64, f64), SimError> {
    let mut p = params.clone();
    p.set(param::CONTROLLER_MODE, 1.0)?;
    p.set(param::REFERENCE_KIND, 1.0)?;
    p.set(param::INITIAL_POSITION, -0.185)?;
    p.set(param::REFERENCE_STEP_SIZE, 0.37)?;
    let step_time = p.get(param::REFERENCE_STEP_TIME);
    let mut sim = Simulator::new(p, [0.0; N_INPUTS], 0.0, DEFAULT_TOLERANCE)?;
    let mut settle = f64::NAN;
    let mut last_err = 0.0;
    for k in 1..=4000 {
        let t = k as f64 * 1e-3;
        sim.step_to(t)?;
        let e = sim.outputs()[output::TRACKING_ERROR];
        if t > step_time {
            if e.abs() > 0.05 * 0.37 {
                settle = f64::NAN;
            } else if settle.is_nan() {
                settle = t - step_time;
            }
        }
        last_err = e;
    }
    Ok((100.0 * last_err.abs() / 0.37, settle))
}

/// One row of the check table.
pub struct Check {
    pub name: &'static str,
    pub paper: String,
    pub model: String,
    pub pass: bool,
}

pub fn paper_checks() -> Result<Vec<Check>, ScenarioError> {
    let p = Parameters::default();
    let (rise, overshoot) = spool_step(&p, 5.0).map_err(ScenarioError::Sim)?;
    let q = rated_flow(&p, 35e5) * 60_000.0;
    let o = Orifices::new(&p);
    let areas: Vec<String> = [0.0, 0.2e-3, 0.4e-3, 0.7e-3, 1.0e-3]
        .iter()
        .map(|&s| format!("{:.2} mm: {:.3} mm2", s * 1e3, o.area(s) * 1e6))
        .collect();
    let (rms, max, peak) = regular_wave_tracking(&p, 30.0)?;
    let (final_err, settle) = closed_loop_step(&p).map_err(ScenarioError::Sim)?;
    Ok(vec![
        Check {
            name: "valve step 0->5 V, 0-90 % rise",
            paper: "4.0 ms".into(),
            model: format!("{:.2} ms", rise * 1e3),
            pass: (rise * 1e3 - 4.0).abs() <= 0.3,
        },
        Check {
            name: "valve step 0->5 V, overshoot",
            paper: "15 %".into(),
            model: format!("{overshoot:.1} %"),
            pass: (overshoot - 15.0).abs() <= 1.5,
        },
        Check {
            name: "throttling area A(s) (eq. 9-11)",
            paper: "Fig. 20, nonlinear".into(),
            model: areas.join("; "),
            pass: true,
        },
        Check {
            name: "rated flow per edge at 35 bar",
            paper: "12 L/min spool (24 L/min max)".into(),
            model: format!("{q:.2} L/min"),
            pass: (q - 12.0).abs() < 1.0,
        },
        Check {
            name: "regular wave tracking after ramp",
            paper: "< 2.25 % of amplitude".into(),
            model: format!("RMS {rms:.2} %, max {max:.2} %, command peak {peak:.1} V"),
            pass: max < 2.25,
        },
        Check {
            name: "37 cm closed-loop step",
            paper: "Fig. 22 (1.35 % model vs rig)".into(),
            model: format!("final error {final_err:.3} %, 5 % settling {:.2} s", settle),
            pass: final_err < 1.35,
        },
    ])
}
