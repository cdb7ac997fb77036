//! The hypotheses: each effect of spec/measurement.md's vocabulary with the parameters that
//! express it and the ranges a fit may explore.

use crate::model::{param, ModelError, Parameters};

/// How a fitted parameter maps from the optimiser's unbounded coordinate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Scale {
    Linear,
    Log,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitParameter {
    pub index: usize,
    pub lo: f64,
    pub hi: f64,
    pub scale: Scale,
    /// Starting points of the coarse scan before the local fit.
    pub scan: &'static [f64],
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

    /// The parameters fitted for this effect (model.md names), with their search ranges.
    pub fn parameters(self) -> Vec<FitParameter> {
        let p = |index, lo, hi, scale, scan| FitParameter {
            index,
            lo,
            hi,
            scale,
            scan,
        };
        match self {
            Effect::CoulombFriction => vec![
                p(
                    param::FRICTION_COULOMB,
                    1.0,
                    3000.0,
                    Scale::Log,
                    &[20.0, 80.0, 300.0, 1000.0],
                ),
                p(
                    param::FRICTION_STATIC,
                    1.0,
                    4000.0,
                    Scale::Log,
                    &[30.0, 100.0, 400.0, 1300.0],
                ),
            ],
            Effect::ValveDeadTime => {
                vec![p(
                    param::VALVE_DEAD_TIME,
                    1e-4,
                    0.05,
                    Scale::Log,
                    &[0.5e-3, 2e-3, 6e-3, 15e-3, 35e-3],
                )]
            }
            Effect::SpoolOverlap => {
                vec![p(
                    param::VALVE_OVERLAP,
                    1e-6,
                    0.5e-3,
                    Scale::Log,
                    &[10e-6, 30e-6, 80e-6, 200e-6, 400e-6],
                )]
            }
            Effect::InternalLeakage => {
                vec![p(
                    param::CYLINDER_INTERNAL_LEAKAGE,
                    1e-13,
                    1e-10,
                    Scale::Log,
                    &[3e-13, 2e-12, 1e-11, 5e-11],
                )]
            }
            Effect::EntrainedAir => {
                vec![p(
                    param::FLUID_AIR_FRACTION,
                    1e-4,
                    0.3,
                    Scale::Log,
                    &[1e-3, 5e-3, 0.02, 0.08],
                )]
            }
            Effect::SupplyPressureDroop => {
                vec![p(
                    param::SUPPLY_PUMP_FLOW,
                    1e-5,
                    4e-4,
                    Scale::Log,
                    &[2e-5, 5e-5, 1e-4, 2e-4, 3.5e-4],
                )]
            }
        }
    }

    /// Switches the effect's structure on (the pump model for droop) before its values are set.
    pub fn enable(self, p: &mut Parameters) -> Result<(), ModelError> {
        if self == Effect::SupplyPressureDroop {
            p.set(param::SUPPLY_MODEL, 1.0)?;
        }
        Ok(())
    }

    /// Which extra channel or excitation separates this effect from a look-alike.
    pub fn confusable_with(self, other: Effect) -> Option<&'static str> {
        use Effect::*;
        let pair = |a, b| (self == a && other == b) || (self == b && other == a);
        if pair(SpoolOverlap, CoulombFriction) {
            Some("chamber pressures across a slow triangle command: a dead band holds the pressures still around centre, Coulomb friction makes them jump at each reversal")
        } else if pair(ValveDeadTime, SpoolOverlap) || pair(ValveDeadTime, CoulombFriction) {
            Some("the spool_feedback channel or a large command step: a dead time shifts the spool itself, a dead band or friction only the rod")
        } else if pair(InternalLeakage, EntrainedAir)
            || pair(InternalLeakage, SupplyPressureDroop)
            || pair(EntrainedAir, SupplyPressureDroop)
        {
            Some("the supply_pressure channel (droop shows there) and a pressure-holding test with the valve centred (leakage lets the chamber pressures equalise, air only softens transients)")
        } else {
            None
        }
    }
}
