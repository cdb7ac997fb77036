//! The hypotheses: each effect of docs/diagnosis.md's vocabulary with the parameters that
//! express it and the ranges a fit may explore.

use crate::model::{param, ModelError, Parameters};

/// The share of the cylinder's full force (supply pressure on the larger piston area) up to which
/// dry friction is searched: a healthy cylinder's seals drag a few percent of it, a worn one's
/// ten.
pub const FRICTION_FULL_FORCE_SHARE: f64 = 0.1;

/// How a fitted parameter maps from the optimiser's unbounded coordinate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Scale {
    Linear,
    Log,
}

/// One fitted coordinate. `ratio_to` makes it a multiple of another parameter (applied after
/// it), which is how a physical order such as `friction.static >= friction.coulomb` holds in
/// every fit: the static level is fitted as a ratio in [1, 4] of the Coulomb level.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitParameter {
    pub index: usize,
    pub lo: f64,
    pub hi: f64,
    pub scale: Scale,
    /// Starting points of the coarse scan before the local fit.
    pub scan: &'static [f64],
    pub ratio_to: Option<usize>,
}

impl FitParameter {
    pub fn new(index: usize, lo: f64, hi: f64, scale: Scale, scan: &'static [f64]) -> Self {
        FitParameter {
            index,
            lo,
            hi,
            scale,
            scan,
            ratio_to: None,
        }
    }

    /// The parameter value this coordinate value gives, once `p` holds the others.
    pub fn parameter_value(&self, p: &Parameters, coordinate: f64) -> f64 {
        match self.ratio_to {
            Some(base) => coordinate * p.get(base),
            None => coordinate,
        }
    }

    /// The coordinate value that reproduces parameter value `value` in `p`.
    pub fn coordinate_of(&self, p: &Parameters) -> f64 {
        match self.ratio_to {
            Some(base) if p.get(base) > 0.0 => p.get(self.index) / p.get(base),
            Some(_) => self.lo,
            None => p.get(self.index),
        }
    }
}

/// Dry friction whose contact deflects before it slides (LuGre bristles, `model::rod`): from
/// rigid (model.md's Stribeck form, the weak end) to 10 mm of travel per 100 N, and the
/// bristles' micro-damping.
pub const BRISTLE_PARAMETERS: [FitParameter; 2] = [
    FitParameter {
        index: param::FRICTION_BRISTLE_COMPLIANCE,
        lo: 1e-9,
        hi: 1e-4,
        scale: Scale::Log,
        scan: &[],
        ratio_to: None,
    },
    FitParameter {
        index: param::FRICTION_BRISTLE_DAMPING,
        lo: 10.0,
        hi: 1e5,
        scale: Scale::Log,
        scan: &[],
        ratio_to: None,
    },
];

/// Whether the stated friction is on bristles (the form the diagnosis chose or the sidecar
/// states): then every fit of friction moves them too.
pub fn on_bristles(stated: &Parameters) -> bool {
    stated.get(param::FRICTION_BRISTLE_COMPLIANCE) > 0.0
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Effect {
    CoulombFriction,
    ValveDeadTime,
    SpoolOverlap,
    InternalLeakage,
    EntrainedAir,
    SupplyPressureDroop,
}

pub const ALL: [Effect; 6] = [
    Effect::CoulombFriction,
    Effect::ValveDeadTime,
    Effect::SpoolOverlap,
    Effect::InternalLeakage,
    Effect::EntrainedAir,
    Effect::SupplyPressureDroop,
];

impl Effect {
    pub fn name(self) -> &'static str {
        match self {
            Effect::CoulombFriction => "coulomb_friction",
            Effect::ValveDeadTime => "valve_dead_time",
            Effect::SpoolOverlap => "spool_overlap",
            Effect::InternalLeakage => "internal_leakage",
            Effect::EntrainedAir => "entrained_air",
            Effect::SupplyPressureDroop => "supply_pressure_droop",
        }
    }

    /// The parameters fitted for this effect (model.md names), with their search ranges; the
    /// first is the main one (the effect is absent at one end, `absent_at_high`).
    pub fn parameters(self) -> Vec<FitParameter> {
        let p = FitParameter::new;
        match self {
            Effect::CoulombFriction => vec![
                p(
                    param::FRICTION_COULOMB,
                    1.0,
                    3000.0,
                    Scale::Log,
                    &[20.0, 80.0, 300.0, 1000.0],
                ),
                FitParameter {
                    ratio_to: Some(param::FRICTION_COULOMB),
                    ..p(
                        param::FRICTION_STATIC,
                        1.0,
                        4.0,
                        Scale::Linear,
                        &[1.3, 1.6, 1.3, 1.3],
                    )
                },
            ],
            Effect::ValveDeadTime => vec![p(
                param::VALVE_DEAD_TIME,
                1e-4,
                0.05,
                Scale::Log,
                &[0.5e-3, 2e-3, 6e-3, 15e-3, 35e-3],
            )],
            Effect::SpoolOverlap => vec![p(
                param::VALVE_OVERLAP,
                1e-6,
                0.5e-3,
                Scale::Log,
                &[10e-6, 30e-6, 80e-6, 200e-6, 400e-6],
            )],
            Effect::InternalLeakage => vec![p(
                param::CYLINDER_INTERNAL_LEAKAGE,
                1e-13,
                1e-10,
                Scale::Log,
                &[3e-13, 2e-12, 1e-11, 5e-11],
            )],
            Effect::EntrainedAir => vec![p(
                param::FLUID_AIR_FRACTION,
                1e-4,
                0.3,
                Scale::Log,
                &[1e-3, 5e-3, 0.02, 0.08],
            )],
            Effect::SupplyPressureDroop => vec![
                p(
                    param::SUPPLY_PUMP_FLOW,
                    1e-5,
                    4e-4,
                    Scale::Log,
                    &[2e-5, 5e-5, 1e-4, 2e-4, 3.5e-4],
                ),
                p(
                    param::SUPPLY_LINE_VOLUME,
                    1e-4,
                    0.05,
                    Scale::Log,
                    &[1e-3, 1e-3, 3e-3, 1e-2, 1e-3],
                ),
            ],
        }
    }

    /// `parameters` on the rig `stated`: the ranges that scale with the rig's size reach it (dry
    /// friction up to `FRICTION_FULL_FORCE_SHARE` of the full force), never below the ranges
    /// sized for the paper's rig.
    ///
    /// Friction on a rig whose stated friction has bristles (`friction.bristle_compliance` above
    /// 0, the form the diagnosis chose or the sidecar states) is fitted with them, started at
    /// the stated values.
    pub fn parameters_on(self, stated: &Parameters) -> Vec<FitParameter> {
        let mut ps = self.parameters();
        if self == Effect::CoulombFriction {
            let full = crate::model::consistency::full_force_n(stated);
            ps[0].hi = ps[0].hi.max(FRICTION_FULL_FORCE_SHARE * full);
            if on_bristles(stated) {
                ps.extend(BRISTLE_PARAMETERS);
            }
        }
        ps
    }

    /// Whether the effect is absent at the high end of its main parameter's range (a pump that
    /// delivers its full flow has no droop); the others are absent at the low end.
    pub fn absent_at_high(self) -> bool {
        self == Effect::SupplyPressureDroop
    }

    /// Switches the effect's structure on (the pump model for droop) before its values are set.
    pub fn enable(self, p: &mut Parameters) -> Result<(), ModelError> {
        if self == Effect::SupplyPressureDroop {
            p.set(param::SUPPLY_MODEL, 1.0)?;
        }
        Ok(())
    }

    /// The excitation and channel that show this effect most plainly (used when it has to be
    /// told apart from nothing at all, or from a wrong stated value).
    pub fn signature(self) -> &'static str {
        match self {
            Effect::CoulombFriction => "slow velocity reversals (a slow triangle): stick-slip and a pressure difference that jumps at each reversal",
            Effect::ValveDeadTime => "large command steps with spool_feedback recorded: the spool itself starts late",
            Effect::SpoolOverlap => "small commands around centre (a small multisine): nothing moves inside the dead band",
            Effect::InternalLeakage => "a hold under load with the valve centred: the chamber pressures equalise and the rod creeps",
            Effect::EntrainedAir => "fast steps with the chamber pressures recorded: the pressure rises slowly at low pressure and stiffens as it rises",
            Effect::SupplyPressureDroop => "large open-valve demands with supply_pressure recorded: the supply pressure sags while the flow is high",
        }
    }

    /// What tells this effect from another one of the vocabulary: every pair has a rule.
    pub fn separated_from(self, other: Effect) -> &'static str {
        use Effect::*;
        let (a, b) = if self <= other {
            (self, other)
        } else {
            (other, self)
        };
        match (a, b) {
            (CoulombFriction, ValveDeadTime) => "a large command step with spool_feedback: a dead time delays the spool itself, friction only the rod, and only until the force exceeds breakaway",
            (CoulombFriction, SpoolOverlap) => "chamber pressures across a slow triangle: a dead band holds the pressures still around centre, Coulomb friction makes them jump at each reversal",
            (CoulombFriction, InternalLeakage) => "a hold under load with the valve centred: friction holds a pressure difference at rest, leakage lets it decay and the rod creep",
            (CoulombFriction, EntrainedAir) => "pressure steps at rest: air makes the pressure rise slow and pressure-dependent, friction leaves it and only offsets the force at motion",
            (CoulombFriction, SupplyPressureDroop) => "supply_pressure at high flow: droop sags the supply, friction does not; at slow reversals friction sticks, droop is absent",
            (ValveDeadTime, SpoolOverlap) => "command steps of several sizes: a dead time delays every step by the same time, a dead band swallows small steps and barely delays large ones",
            (ValveDeadTime, InternalLeakage) => "a hold under load: leakage makes the rod creep with the valve centred, a dead time only delays responses to command changes",
            (ValveDeadTime, EntrainedAir) => "spool_feedback on a step: a dead time delays the spool, air delays only the pressure build-up after it",
            (ValveDeadTime, SupplyPressureDroop) => "supply_pressure at large openings: droop sags it, a dead time leaves it and shifts every response in time",
            (SpoolOverlap, InternalLeakage) => "a hold under load with the valve centred: overlap seals better than nominal (no creep), leakage creeps faster",
            (SpoolOverlap, EntrainedAir) => "small commands around centre: overlap gives no motion at all, air moves the rod with a softened start",
            (SpoolOverlap, SupplyPressureDroop) => "small versus large commands: overlap bites only near centre, droop only at large flow (supply_pressure sags)",
            (InternalLeakage, EntrainedAir) => "a pressure hold with the valve centred: leakage lets the chamber pressures equalise, air only softens transients",
            (InternalLeakage, SupplyPressureDroop) => "the supply_pressure channel at high flow (droop shows there) and a centred hold under load (leakage creeps)",
            (EntrainedAir, SupplyPressureDroop) => "supply_pressure at high flow: droop sags the supply, air softens the chambers at low pressure and leaves the supply",
            _ => "the same effect",
        }
    }
}
