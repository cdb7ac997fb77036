//! Replays a recording through the model: open loop replays `valve_command`, closed loop re-runs
//! the controller against `position_reference` (inputs held between rows, as a DAQ holds them;
//! an open-loop command acts from its row on, which need not be a controller sample).

use crate::model::params::{input, output, N_INPUTS};
use crate::model::Parameters;
use crate::recording::Recording;
use crate::simulator::{SimError, Simulator, DEFAULT_TOLERANCE};

/// Modelled channels at every row of the recording.
#[derive(Clone, Debug, Default)]
pub struct Trace {
    pub position: Vec<f64>,
    pub pressure_a: Vec<f64>,
    pub pressure_b: Vec<f64>,
    pub supply_pressure: Vec<f64>,
    pub spool_feedback: Vec<f64>,
    /// The clamped valve command the model applied (V).
    pub command: Vec<f64>,
}

impl Trace {
    pub fn channel(&self, name: &str) -> Option<&[f64]> {
        Some(match name {
            "position" => &self.position,
            "pressure_a" => &self.pressure_a,
            "pressure_b" => &self.pressure_b,
            "supply_pressure" => &self.supply_pressure,
            "spool_feedback" => &self.spool_feedback,
            "command" => &self.command,
            _ => return None,
        })
    }
}

/// The inputs held from row k on: the last non-missing value of each input channel.
fn inputs_at(rec: &Recording, k: usize, held: &mut [f64; N_INPUTS]) {
    for (name, idx) in [
        ("valve_command", input::VALVE_COMMAND),
        ("position_reference", input::POSITION_REFERENCE),
        ("pto_force", input::PTO_FORCE),
    ] {
        if let Some(v) = rec.channel(name).map(|c| c[k]) {
            if v.is_finite() {
                held[idx] = v;
            }
        }
    }
}

/// Simulates `params` over the first `rows` rows of `rec`.
pub fn replay(rec: &Recording, params: &Parameters, rows: usize) -> Result<Trace, SimError> {
    let t0 = rec.time[0];
    let mut held = [0.0; N_INPUTS];
    inputs_at(rec, 0, &mut held);
    let mut sim = Simulator::new(params.clone(), held, 0.0, DEFAULT_TOLERANCE)?;
    sim.jacobian_every_step();
    let n = rows.min(rec.len());
    let mut tr = Trace {
        position: Vec::with_capacity(n),
        pressure_a: Vec::with_capacity(n),
        pressure_b: Vec::with_capacity(n),
        supply_pressure: Vec::with_capacity(n),
        spool_feedback: Vec::with_capacity(n),
        command: Vec::with_capacity(n),
    };
    for k in 0..n {
        inputs_at(rec, k, &mut held);
        for (i, &v) in held.iter().enumerate() {
            sim.set_input(i, v)?;
        }
        sim.latch_valve_command_now();
        let o = sim.outputs();
        tr.position.push(o[output::POSITION]);
        tr.pressure_a.push(o[output::PRESSURE_A]);
        tr.pressure_b.push(o[output::PRESSURE_B]);
        tr.supply_pressure.push(o[output::SUPPLY_PRESSURE]);
        tr.spool_feedback.push(o[output::SPOOL_FEEDBACK]);
        tr.command.push(o[output::COMMAND]);
        if k + 1 < n {
            sim.step_to(rec.time[k + 1] - t0)?;
        }
    }
    Ok(tr)
}
