//! Replays a recording through the model: open loop replays `valve_command`, closed loop re-runs
//! the controller against `position_reference` (inputs held between rows, as a DAQ holds them;
//! an open-loop command acts from its row on, which need not be a controller sample).

use crate::model::params::{input, output, param, N_INPUTS, N_OUTPUTS};
use crate::model::Parameters;
use crate::recording::{Mode, Recording};
use crate::simulator::{Cohort, SimError, Simulator, DEFAULT_TOLERANCE};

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
    /// The integrator steps the replay took, accepted and rejected (`Simulator::work_done`).
    pub work: u64,
}

impl Trace {
    fn with_capacity(n: usize) -> Self {
        Trace {
            position: Vec::with_capacity(n),
            pressure_a: Vec::with_capacity(n),
            pressure_b: Vec::with_capacity(n),
            supply_pressure: Vec::with_capacity(n),
            spool_feedback: Vec::with_capacity(n),
            command: Vec::with_capacity(n),
            work: 0,
        }
    }

    /// Appends one row of `sensed_outputs`, the pressures read at `sensed_a`, `sensed_b`.
    fn push(&mut self, o: &[f64; N_OUTPUTS], sensed_a: usize, sensed_b: usize) {
        self.position.push(o[output::POSITION]);
        self.pressure_a.push(o[sensed_a]);
        self.pressure_b.push(o[sensed_b]);
        self.supply_pressure.push(o[output::SUPPLY_PRESSURE]);
        self.spool_feedback.push(o[output::SPOOL_FEEDBACK]);
        self.command.push(o[output::COMMAND]);
    }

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

/// The recording's input channels, each with the model input it drives (looked up once per
/// replay: by name at every row they were a tenth of a replay).
struct InputChannels<'a>(Vec<(&'a [f64], usize)>);

impl<'a> InputChannels<'a> {
    fn of(rec: &'a Recording) -> Self {
        let names = [
            ("valve_command", input::VALVE_COMMAND),
            ("position_reference", input::POSITION_REFERENCE),
            ("pto_force", input::PTO_FORCE),
        ];
        InputChannels(
            names
                .iter()
                .filter_map(|&(name, idx)| Some((rec.channel(name)?, idx)))
                .collect(),
        )
    }

    /// The inputs held from row k on: the last non-missing value of each input channel.
    fn held_at(&self, k: usize, held: &mut [f64; N_INPUTS]) {
        for &(column, idx) in &self.0 {
            if column[k].is_finite() {
                held[idx] = column[k];
            }
        }
    }
}

/// How a replay's integrator gets its Jacobian.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Jacobians {
    /// A fresh one at every step: the integrator the fits and the evidence rules were validated
    /// on (a kept one moves a replay by about 3e-7 m, which turned two borderline verdicts).
    EveryStep,
    /// Kept over steps, as the FMU keeps it: about 0.6 of the work. For a screen, which only
    /// differences two replays made alike (a probe's and its base's) and ranks what it finds.
    Kept,
}

/// How long a replay runs ahead of a log's first row where the rod moves there: long against
/// the valve's and the load's time constants (a few ms to tens of ms), short against a sea's
/// period; a whole number of controller samples.
const LEAD_IN_S: f64 = 0.2;

/// How a log that starts with the rod in motion is entered: the lead-in's first rod
/// position, the reference's first value and slope it follows (closed loop), and where the
/// rod is put at the first row.
struct LeadIn {
    from_m: f64,
    reference: Option<(f64, f64)>,
    to_m: f64,
}

fn lead_in(rec: &Recording, params: &Parameters, v0: f64) -> LeadIn {
    let y0 = params.get(param::INITIAL_POSITION);
    let half = 0.45 * params.get(param::CYLINDER_STROKE);
    let reference = rec
        .channel("position_reference")
        .filter(|_| rec.mode == Mode::ClosedLoop);
    LeadIn {
        from_m: (y0 - v0 * LEAD_IN_S).clamp(-half, half),
        reference: reference.map(|r| reference_start(&rec.time, r).unwrap_or((y0, v0))),
        to_m: y0,
    }
}

/// A simulator of `params` at rest at the initial values, or at the lead-in's start.
fn member(
    rec: &Recording,
    params: &Parameters,
    held: &[f64; N_INPUTS],
    jacobians: Jacobians,
) -> Result<(Simulator, Option<LeadIn>), SimError> {
    let lead = rec.start.moving_m_s.map(|v0| lead_in(rec, params, v0));
    let mut p = params.clone();
    if let Some(l) = &lead {
        p.set(param::INITIAL_POSITION, l.from_m)
            .map_err(SimError::from)?;
    }
    let mut sim = Simulator::new(p, *held, 0.0, DEFAULT_TOLERANCE)?;
    if jacobians == Jacobians::EveryStep {
        sim.jacobian_every_step();
    }
    Ok((sim, lead))
}

/// The simulators of `params` (the leader first) at the recording's first row. From rest at
/// the initial values; where the log starts with the rod in motion (`Recording::start`),
/// from the motion the first row's inputs hold: open loop, the first command held for
/// `LEAD_IN_S` from where the rod would have been; closed loop, the reference continued
/// backwards along its first slope for `LEAD_IN_S`, which the controller follows into the
/// first row; then the rod put where the first row says (the command kept:
/// `Simulator::move_rod_to`). What a mid-run log cannot give is the rig's controller integral
/// at its first row (the history of its errors; its difference decays with the integrator's
/// time constant kp / ki, 5 s for the paper's gains): the replay adds what the diagnosis
/// fitted (`fit_controller_integral`).
/// Returns the cohort and the time of the first row on its clock.
fn start(
    rec: &Recording,
    params: &[&Parameters],
    held: &[f64; N_INPUTS],
    controller_integral_v: f64,
    jacobians: Jacobians,
) -> Result<(Cohort, f64), SimError> {
    let (leader, lead) = member(rec, params[0], held, jacobians)?;
    let dt = leader.sample_time();
    let mut leads = vec![lead];
    let mut followers = Vec::with_capacity(params.len() - 1);
    for p in &params[1..] {
        let follower = member(rec, p, held, jacobians).ok();
        let follower = follower.filter(|(sim, _)| sim.sample_time().to_bits() == dt.to_bits());
        let (sim, lead) = follower.unzip();
        followers.push(sim);
        leads.push(lead.flatten());
    }
    let mut cohort = Cohort::new(leader, followers);
    if rec.start.moving_m_s.is_none() {
        return Ok((cohort, 0.0));
    }
    let samples = (LEAD_IN_S / dt).round() as usize;
    for k in 0..samples {
        let t_before = (samples - k) as f64 * dt;
        cohort.each(|i, sim| match &leads[i] {
            Some(LeadIn {
                reference: Some((r0, s)),
                ..
            }) => sim.set_input(input::POSITION_REFERENCE, r0 - s * t_before),
            _ => Ok(()),
        })?;
        cohort.step_to((k + 1) as f64 * dt)?;
    }
    cohort.each(|i, sim| {
        if let Some(l) = &leads[i] {
            sim.move_rod_to(l.to_m);
        }
        sim.add_to_controller_integral(controller_integral_v);
        for (i, &v) in held.iter().enumerate() {
            sim.set_input(i, v)?;
        }
        Ok(())
    })?;
    Ok((cohort, samples as f64 * dt))
}

/// How long a closed-loop log started in motion takes to forget how the replay's lead-in
/// differs from the rig's history: five of the loop's fast time constants (the command limit
/// over kp times the rig's velocity capacity; 0.10 s for the paper's rig), s from the first
/// row. None for a log that starts at rest or in open loop.
pub fn settling_s(rec: &Recording) -> Option<f64> {
    if rec.start.moving_m_s.is_none() || rec.mode != Mode::ClosedLoop {
        return None;
    }
    let p = &rec.params;
    let v_cap = crate::model::Rig::new(p.clone())
        .ok()?
        .velocity_capacity_m_s();
    let tau = p.get(param::VALVE_COMMAND_LIMIT) / (p.get(param::CONTROLLER_KP) * v_cap).max(1e-9);
    Some(5.0 * tau)
}

/// A closed-loop log that starts with the rod moving: the rig controller's integral at the first
/// row fitted under `params`, and the settling that history still shapes left out of every
/// measured channel. Returns the seconds left out (None: the log starts at rest or in open loop).
pub fn settle_moving_start(rec: &mut Recording, params: &Parameters) -> Option<f64> {
    let window = settling_s(rec)?;
    rec.start.controller_integral_v = fit_controller_integral(rec, params, window).unwrap_or(0.0);
    crate::recording::quality::leave_out_start(rec, window);
    Some(window)
}

/// The controller integral at a closed-loop log's first row that brings the nominal model's
/// position nearest the measured one over the rows from `from_s` on, by Gauss-Newton (the
/// position is nearly linear in it: a few steps of two replays each). A start value, like the
/// position: every hypothesis replays from it.
pub fn fit_controller_integral(rec: &Recording, params: &Parameters, from_s: f64) -> Option<f64> {
    const PROBE_V: f64 = 0.05;
    const STEPS: usize = 5;
    const SMALL_V: f64 = 1e-4;
    let measured = rec.channel("position")?;
    let how = Replayed::unbounded(Jacobians::EveryStep);
    let with = |volts: f64| {
        replay_with_integral(rec, params, rec.len(), volts, how)
            .ok()
            .map(|t| t.position)
    };
    let mut volts = 0.0;
    for _ in 0..STEPS {
        let (base, probed) = (with(volts)?, with(volts + PROBE_V)?);
        let (mut gg, mut gr) = (0.0, 0.0);
        let rows = measured.iter().zip(&base).zip(&probed).zip(&rec.time);
        for (((m, b), p), t) in rows {
            if m.is_finite() && t - rec.time[0] >= from_s {
                let g = (p - b) / PROBE_V;
                gg += g * g;
                gr += g * (m - b);
            }
        }
        if gg <= 0.0 {
            break;
        }
        let step = gr / gg;
        volts += step;
        if step.abs() < SMALL_V {
            break;
        }
    }
    Some(volts)
}

/// The reference's first finite value, m, and its slope to the next one, m/s.
fn reference_start(time: &[f64], r: &[f64]) -> Option<(f64, f64)> {
    let mut rows = time.iter().zip(r).filter(|(_, v)| v.is_finite());
    let (t0, r0) = rows.next()?;
    let (t1, r1) = rows.next()?;
    Some((*r0, (r1 - r0) / (t1 - t0)))
}

/// Simulates `params` over the first `rows` rows of `rec`.
pub fn replay(rec: &Recording, params: &Parameters, rows: usize) -> Result<Trace, SimError> {
    replay_by(rec, params, rows, Jacobians::EveryStep)
}

/// `replay` with the integrator's Jacobians as given.
pub fn replay_by(
    rec: &Recording,
    params: &Parameters,
    rows: usize,
    jacobians: Jacobians,
) -> Result<Trace, SimError> {
    replay_with_integral(
        rec,
        params,
        rows,
        rec.start.controller_integral_v,
        Replayed::unbounded(jacobians),
    )
}

/// `replay_by`, refused (`TooManySteps`) once it has taken more than `work_limit` integrator
/// steps in all (`Simulator::limit_work`).
pub fn replay_within(
    rec: &Recording,
    params: &Parameters,
    rows: usize,
    jacobians: Jacobians,
    work_limit: u64,
) -> Result<Trace, SimError> {
    let how = Replayed {
        jacobians,
        work_limit: Some(work_limit),
    };
    replay_with_integral(rec, params, rows, rec.start.controller_integral_v, how)
}

/// How the simulators of a replay integrate: their Jacobians, and the work each may take.
#[derive(Clone, Copy, Debug)]
struct Replayed {
    jacobians: Jacobians,
    work_limit: Option<u64>,
}

impl Replayed {
    /// With `jacobians`, each simulator bounded only by its own `step_to` bound.
    fn unbounded(jacobians: Jacobians) -> Self {
        Replayed {
            jacobians,
            work_limit: None,
        }
    }
}

/// `replay` with the rig controller's integral at the first row given (a mid-run closed-loop
/// log's), not the recording's.
fn replay_with_integral(
    rec: &Recording,
    params: &Parameters,
    rows: usize,
    controller_integral_v: f64,
    how: Replayed,
) -> Result<Trace, SimError> {
    let mut traces = replay_cohort(rec, &[params], rows, controller_integral_v, how)?;
    Ok(traces.swap_remove(0).unwrap_or_default())
}

/// `replay_by` of `leader` and of each of `others`, the others taken along the leader's
/// integration steps (`Cohort`): the leader's trace is `replay_by`'s bit for bit; each other
/// one's is None where it could not be taken along (its own timing differs), to
/// be replayed alone. For finite differences of a fit's parameters: their differences then
/// carry the parameters' effect alone, at the cost of the integration stages only.
pub fn replay_along(
    rec: &Recording,
    leader: &Parameters,
    others: &[&Parameters],
    rows: usize,
    jacobians: Jacobians,
) -> Result<(Trace, Vec<Option<Trace>>), SimError> {
    let mut all = vec![leader];
    all.extend_from_slice(others);
    let how = Replayed::unbounded(jacobians);
    let mut traces = replay_cohort(rec, &all, rows, rec.start.controller_integral_v, how)?;
    let lead = traces.remove(0).unwrap_or_default();
    Ok((lead, traces))
}

/// The traces of `params` replayed as one cohort (the leader first, always Some).
fn replay_cohort(
    rec: &Recording,
    params: &[&Parameters],
    rows: usize,
    controller_integral_v: f64,
    how: Replayed,
) -> Result<Vec<Option<Trace>>, SimError> {
    let t0 = rec.time[0];
    let inputs = InputChannels::of(rec);
    let mut held = [0.0; N_INPUTS];
    inputs.held_at(0, &mut held);
    let (mut cohort, first_row_at) =
        start(rec, params, &held, controller_integral_v, how.jacobians)?;
    if let Some(limit) = how.work_limit {
        cohort.each(|_, sim| {
            sim.limit_work(limit);
            Ok(())
        })?;
    }
    let n = rows.min(rec.len());
    // Each simulator's trace and its inputs held from row to row (a missing cell keeps the row
    // before's value): the simulators walk the rows apart (`Cohort::run_rows`).
    let mut states = vec![(Trace::with_capacity(n), held); params.len()];
    // A transducer at the valve's port reads the line, not the chamber (model.md 12.3).
    let sensed = |channel: &str, chamber: usize, port: usize| {
        if rec.sensed_at_port(channel) {
            port
        } else {
            chamber
        }
    };
    let sensed_a = sensed("pressure_a", output::PRESSURE_A, output::PORT_PRESSURE_A);
    let sensed_b = sensed("pressure_b", output::PRESSURE_B, output::PORT_PRESSURE_B);
    let time_of = |k: usize| first_row_at + (rec.time[k] - t0);
    cohort.run_rows(n, &mut states, time_of, |(trace, held), k, sim| {
        inputs.held_at(k, held);
        for (i, &v) in held.iter().enumerate() {
            sim.set_input(i, v)?;
        }
        sim.latch_valve_command_now();
        trace.push(&sim.sensed_outputs(), sensed_a, sensed_b);
        trace.work = sim.work_done();
        Ok(())
    })?;
    Ok(states
        .into_iter()
        .enumerate()
        .map(|(i, (tr, _))| cohort.is_in(i).then_some(tr))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    const SIDECAR: &str = r#"{"format": "hydrowave-recording/1", "mode": "open_loop",
        "parameters": {"supply.pressure": 1.0e7},
        "initial": {"position": 0.0, "pressure_a": 5.0e6, "pressure_b": 5.0e6},
        "sensors": {"position": {"noise_std": 1e-5}}}"#;

    /// 0.6 s at 1 kHz of a command stepping between +-2 V every 0.1 s, `holes` rows of it empty.
    fn recording(holes: &[usize]) -> Recording {
        let n = 600;
        let time: Vec<f64> = (0..n).map(|k| k as f64 * 1e-3).collect();
        let mut command: Vec<f64> = (0..n)
            .map(|k| if (k / 100) % 2 == 0 { 2.0 } else { -2.0 })
            .collect();
        for &k in holes {
            command[k] = f64::NAN;
        }
        let columns = vec![
            ("time".to_string(), time),
            ("position".to_string(), vec![0.0; n]),
            ("valve_command".to_string(), command),
        ];
        Recording::from_columns("held", SIDECAR, columns).expect("a valid recording")
    }

    /// An empty command cell holds the row before's command, in a replay alone and in each
    /// replay taken along: the cells just after each step (where the held value is the old
    /// side's) replay exactly as that value written in.
    #[test]
    fn an_empty_input_cell_holds_the_row_before_alone_and_taken_along() {
        let holes = [100, 101, 300];
        let (holed, mut filled) = (recording(&holes), recording(&[]));
        let command = filled.channels.get_mut("valve_command").expect("a column");
        for &k in &holes {
            command[k] = command[k - 1];
        }
        let lead = holed.params.clone();
        let mut other = lead.clone();
        other
            .set_by_name("load.mass", 1.01 * lead.get_by_name("load.mass").unwrap())
            .unwrap();
        let rows = holed.len();
        let run = |rec: &Recording| {
            let (l, o) = replay_along(rec, &lead, &[&other], rows, Jacobians::EveryStep).unwrap();
            let o = o.into_iter().next().flatten().expect("taken along");
            (
                l.position,
                o.position,
                replay(rec, &other, rows).unwrap().position,
            )
        };
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let (h, f) = (run(&holed), run(&filled));
        assert_eq!(bits(&h.0), bits(&f.0), "leader");
        assert_eq!(bits(&h.1), bits(&f.1), "follower");
        assert_eq!(bits(&h.2), bits(&f.2), "alone");
        let moved = f.0.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        assert!(moved > 1e-3, "the rod moves: {moved} m");
    }

    /// A replay within a work bound above its own work is the replay unbounded, bit for bit;
    /// below it, refused as too many steps, and no sooner than the bound.
    #[test]
    fn a_replay_within_its_work_bound_is_unchanged_and_beyond_it_refused() {
        let rec = recording(&[]);
        let rows = rec.len();
        let free = replay(&rec, &rec.params, rows).unwrap();
        assert!(
            free.work > rows as u64,
            "steps: {} over {rows} rows",
            free.work
        );
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let within = replay_within(&rec, &rec.params, rows, Jacobians::EveryStep, free.work);
        let within = within.unwrap();
        assert_eq!(bits(&within.position), bits(&free.position));
        assert_eq!(within.work, free.work);
        let short = free.work / 2;
        match replay_within(&rec, &rec.params, rows, Jacobians::EveryStep, short) {
            Err(SimError::Solver(crate::solver::SolverError::TooManySteps { .. })) => {}
            other => panic!("expected too many steps, got {other:?}"),
        }
        let part = replay(&rec, &rec.params, rows / 2).unwrap();
        let half = replay_within(&rec, &rec.params, rows / 2, Jacobians::EveryStep, part.work);
        assert!(half.is_ok(), "the first half takes its own work: {half:?}");
    }
}
