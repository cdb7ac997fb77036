//! The rig behind a synthetic recording: the nominal parameters with the hidden effects' true
//! values, at two magnitudes each.

use super::physics::LuGre;
use super::spec::Spec;
use crate::effects::Effect;
use crate::files::FileError;
use crate::model::params::param;
use crate::model::Parameters;

/// The true values each effect is generated with, at the two magnitudes.
pub(super) fn apply_truth(effect: Effect, magnitude: usize, p: &mut Parameters) -> Option<LuGre> {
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

/// The PTO damping of the synthetic rigs unless a spec's rig says otherwise, N s/m: lighter
/// than model.md's default, so that the rig's own dynamics show in every test.
pub(super) const SYNTHETIC_PTO_DAMPING: f64 = 4000.0;

/// The rig's true parameters and the LuGre friction of `spec`'s hidden effects.
pub(super) fn truth(spec: &Spec) -> Result<(Parameters, Option<LuGre>), FileError> {
    let mut p = Parameters::default();
    let closed = spec.closed();
    let e = |e: crate::model::ModelError| FileError::Content(format!("synthetic rig: {e}"));
    p.set(param::CONTROLLER_MODE, if closed { 1.0 } else { 0.0 })
        .map_err(e)?;
    p.set(param::REFERENCE_KIND, 0.0).map_err(e)?;
    p.set(param::PTO_DAMPING, SYNTHETIC_PTO_DAMPING)
        .map_err(e)?;
    for &(index, value) in &spec.rig {
        p.set(index, value).map_err(e)?;
    }
    for (index, value) in spec.hidden.iter().flat_map(|h| h.hardware()) {
        p.set(index, value).map_err(e)?;
    }
    if spec.uncertain_viscous {
        p.set(param::LOAD_VISCOUS_FRICTION, 1800.0).map_err(e)?;
    }
    for d in &spec.declared {
        p.set(d.index, d.truth).map_err(e)?;
    }
    let mut lugre = None;
    for effect in &spec.effects {
        lugre = apply_truth(*effect, spec.magnitude, &mut p).or(lugre);
    }
    Ok((p, lugre))
}
