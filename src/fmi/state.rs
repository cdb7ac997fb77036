//! Byte format of a serialized FMU state: little-endian fields behind a magic, a version and
//! the GUID, closed by an FNV-1a checksum so that a corrupt or truncated buffer is refused.

use super::instance::{Experiment, Phase, Snapshot};
use crate::model::controller::PidState;
use crate::model::correction::ALL_SLOTS;
use crate::model::params::{Parameters, GUID, N_INPUTS, N_PARAMS};
use crate::model::valve::CommandDelay;
use crate::model::N_STATES;
use crate::simulator::{Demand, EventCounts, SimState};
use crate::solver::{Carried, SolverStats};

/// Version 2 carries the integrator's kept Jacobian, version 3 the correction terms' plays,
/// version 4 the counterbalance line's pressure (an eighth state) and section 12's parameters.
const MAGIC: &[u8; 8] = b"HYDROWV5";

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325_u64, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

struct Writer(Vec<u8>);

impl Writer {
    fn f(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn u(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn opt(&mut self, v: Option<f64>) {
        self.u(v.is_some() as u64);
        self.f(v.unwrap_or(0.0));
    }
}

/// A serialized FMU state that this FMU cannot restore, and why.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct StateError(pub String);

impl From<&str> for StateError {
    fn from(s: &str) -> Self {
        StateError(s.to_string())
    }
}

impl From<String> for StateError {
    fn from(s: String) -> Self {
        StateError(s)
    }
}

struct Reader<'a> {
    b: &'a [u8],
    pos: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8], StateError> {
        let end = self
            .pos
            .checked_add(n)
            .filter(|&e| e <= self.b.len())
            .ok_or_else(|| {
                StateError(format!(
                    "serialized FMU state is truncated at byte {} of {}",
                    self.pos,
                    self.b.len()
                ))
            })?;
        let s = &self.b[self.pos..end];
        self.pos = end;
        Ok(s)
    }
    fn u(&mut self) -> Result<u64, StateError> {
        let s = self.take(8)?;
        let bytes: [u8; 8] = s.try_into().map_err(|_| StateError("bad length".into()))?;
        Ok(u64::from_le_bytes(bytes))
    }
    fn f(&mut self) -> Result<f64, StateError> {
        Ok(f64::from_bits(self.u()?))
    }
    fn opt(&mut self) -> Result<Option<f64>, StateError> {
        let some = self.u()?;
        let v = self.f()?;
        Ok((some == 1).then_some(v))
    }
}

/// The proposed step and the kept Jacobian (flag, N x N column-major values, age, max age); its factorisation is
/// rebuilt from it at the next step, to the same bits.
fn read_carried(r: &mut Reader) -> Result<Carried<N_STATES>, StateError> {
    let h_next = r.f()?;
    let kept = match r.u()? {
        0 => None,
        1 => {
            let mut j = nalgebra::SMatrix::<f64, N_STATES, N_STATES>::zeros();
            for v in j.iter_mut() {
                *v = r.f()?;
            }
            Some(j)
        }
        _ => return Err("serialized FMU state: bad Jacobian flag".into()),
    };
    let age = u32::try_from(r.u()?).map_err(|_| StateError("bad Jacobian age".into()))?;
    let max_age = u32::try_from(r.u()?).map_err(|_| StateError("bad Jacobian age".into()))?;
    let mut reuse = Carried::new(h_next, max_age);
    reuse.restore(kept, age);
    Ok(reuse)
}

pub fn encode(s: &Snapshot) -> Vec<u8> {
    let mut w = Writer(Vec::with_capacity(1024));
    w.0.extend_from_slice(MAGIC);
    w.u(GUID.len() as u64);
    w.0.extend_from_slice(GUID.as_bytes());
    w.u(s.phase.code() as u64);
    for i in 0..N_PARAMS {
        w.f(s.params.get(i));
    }
    for &v in &s.inputs {
        w.f(v);
    }
    w.opt(s.experiment.tolerance);
    w.f(s.experiment.start_time);
    w.opt(s.experiment.stop_time);
    w.f(s.last_successful_time);
    match &s.sim {
        None => w.u(0),
        Some(sim) => {
            w.u(1);
            w.f(sim.time);
            w.f(sim.start_time);
            for &v in &sim.x {
                w.f(v);
            }
            let p = &sim.pid;
            for v in [
                p.integral,
                p.derivative,
                p.previous_error,
                p.previous_reference,
            ] {
                w.f(v);
            }
            w.u(p.samples);
            w.f(sim.command);
            let entries: Vec<_> = sim.delay.entries().copied().collect();
            w.u(entries.len() as u64);
            for (t, u) in entries {
                w.f(t);
                w.f(u);
            }
            for &v in &sim.inputs {
                w.f(v);
            }
            let jac = &sim.carried;
            w.f(jac.h_next());
            w.u(jac.jacobian.is_some() as u64);
            for &v in jac.jacobian.iter().flat_map(|j| j.iter()) {
                w.f(v);
            }
            w.u(jac.age as u64);
            w.u(jac.max_age as u64);
            for &v in &sim.memory {
                w.f(v);
            }
            let st = &sim.stats;
            for v in [
                st.steps,
                st.rejected,
                st.rhs_evaluations,
                st.jacobians,
                st.factorisations,
            ] {
                w.u(v);
            }
            let ev = &sim.events;
            for v in [
                ev.cavitation_floor,
                ev.end_stop,
                ev.command_saturated,
                ev.beyond_stroke,
                ev.too_fast,
            ] {
                w.u(v);
            }
            w.f(sim.demand.max_excursion_m);
            w.f(sim.demand.max_speed_m_s);
        }
    }
    let sum = fnv1a(&w.0);
    w.u(sum);
    w.0
}

pub fn decode(bytes: &[u8]) -> Result<Snapshot, StateError> {
    if bytes.len() < MAGIC.len() + 16 || &bytes[..MAGIC.len()] != MAGIC {
        return Err(
            "buffer is not a serialized HydroWave FMU state (bad magic or too short)".into(),
        );
    }
    let (body, tail) = bytes.split_at(bytes.len() - 8);
    let sum = u64::from_le_bytes(tail.try_into().map_err(|_| "bad checksum length")?);
    if fnv1a(body) != sum {
        return Err("serialized FMU state is corrupt (checksum mismatch)".into());
    }
    let mut r = Reader {
        b: body,
        pos: MAGIC.len(),
    };
    let glen = r.u()? as usize;
    let guid = r.take(glen)?;
    if guid != GUID.as_bytes() {
        return Err("serialized FMU state belongs to another FMU (GUID differs)".into());
    }
    let phase =
        Phase::from_code(r.u()? as u8).ok_or("serialized FMU state has an unknown phase")?;
    let mut params = Parameters::default();
    for i in 0..N_PARAMS {
        let v = r.f()?;
        params
            .set(i, v)
            .map_err(|e| format!("serialized FMU state: {e}"))?;
    }
    let mut inputs = [0.0; N_INPUTS];
    for v in &mut inputs {
        *v = r.f()?;
    }
    let experiment = Experiment {
        tolerance: r.opt()?,
        start_time: r.f()?,
        stop_time: r.opt()?,
    };
    let last_successful_time = r.f()?;
    let sim = match r.u()? {
        0 => None,
        1 => {
            let time = r.f()?;
            let start_time = r.f()?;
            let mut x = [0.0; N_STATES];
            for v in &mut x {
                *v = r.f()?;
            }
            let pid = PidState {
                integral: r.f()?,
                derivative: r.f()?,
                previous_error: r.f()?,
                previous_reference: r.f()?,
                samples: r.u()?,
            };
            let command = r.f()?;
            let n = r.u()? as usize;
            if n == 0 || n > (body.len() / 16) {
                return Err(StateError(format!(
                    "serialized FMU state: command history of {n} entries is impossible"
                )));
            }
            let mut entries = Vec::with_capacity(n);
            for _ in 0..n {
                entries.push((r.f()?, r.f()?));
            }
            let delay = CommandDelay::from_entries(entries).ok_or("empty command history")?;
            let mut sim_inputs = [0.0; N_INPUTS];
            for v in &mut sim_inputs {
                *v = r.f()?;
            }
            let carried = read_carried(&mut r)?;
            let mut memory = [0.0; ALL_SLOTS];
            for v in &mut memory {
                *v = r.f()?;
            }
            let stats = SolverStats {
                steps: r.u()?,
                rejected: r.u()?,
                rhs_evaluations: r.u()?,
                jacobians: r.u()?,
                factorisations: r.u()?,
            };
            let events = EventCounts {
                cavitation_floor: r.u()?,
                end_stop: r.u()?,
                command_saturated: r.u()?,
                beyond_stroke: r.u()?,
                too_fast: r.u()?,
            };
            let demand = Demand {
                max_excursion_m: r.f()?,
                max_speed_m_s: r.f()?,
            };
            Some(SimState {
                time,
                start_time,
                x,
                pid,
                command,
                delay,
                inputs: sim_inputs,
                carried,
                memory,
                stats,
                events,
                demand,
            })
        }
        _ => return Err("serialized FMU state: bad simulator flag".into()),
    };
    if r.pos != body.len() {
        return Err(StateError(format!(
            "serialized FMU state has {} unexpected trailing bytes",
            body.len() - r.pos
        )));
    }
    Ok(Snapshot {
        phase,
        params,
        inputs,
        experiment,
        sim,
        last_successful_time,
    })
}
