//! Relations between parameters that no single range expresses. They live here, beside the
//! components whose facts they use, so that the parameter table (`params.rs`) imports none of
//! the components it describes.
//!
//! The limits follow the rig a parameter set describes (its bore, its supply), not a fixed size:
//! a 160 mm boom cylinder carries tonnes where the paper's 50 mm cylinder carries kilograms.

use super::chamber::{piston_areas, P_FLOOR_PA};
use super::correction::Corrections;
use super::params::{param::*, ModelError, Parameters};
use super::rod::STANDARD_GRAVITY_M_S2;

impl Parameters {
    /// Every relation below, first failure first; each error names the values that conflict.
    pub fn check_consistency(&self) -> Result<(), ModelError> {
        self.check_rods()?;
        self.check_valve_stroke()?;
        self.check_initial_position()?;
        self.check_load_mass()?;
        self.check_dead_volume()?;
        Corrections::new(self)?;
        self.check_tank_pressure()
    }

    fn check_rods(&self) -> Result<(), ModelError> {
        let bore = self.get(CYLINDER_BORE);
        for (rod, name, side) in [
            (CYLINDER_ROD, "cylinder.rod", "B"),
            (CYLINDER_ROD_A, "cylinder.rod_a", "A"),
        ] {
            if self.get(rod) >= bore {
                return Err(inconsistent(format!(
                    "{name} = {} m must be smaller than cylinder.bore = {bore} m (the rod through chamber {side} would leave it no piston area)",
                    self.get(rod)
                )));
            }
        }
        Ok(())
    }

    fn check_valve_stroke(&self) -> Result<(), ModelError> {
        if self.get(VALVE_OVERLAP) >= self.get(VALVE_MAX_STROKE) {
            return Err(inconsistent(format!(
                "valve.overlap = {} m must be smaller than valve.max_stroke = {} m (the valve would never open)",
                self.get(VALVE_OVERLAP),
                self.get(VALVE_MAX_STROKE)
            )));
        }
        Ok(())
    }

    fn check_initial_position(&self) -> Result<(), ModelError> {
        let half = self.get(CYLINDER_STROKE) / 2.0;
        if self.get(INITIAL_POSITION).abs() > half {
            return Err(inconsistent(format!(
                "initial.position = {} m is outside the stroke [-{half}, {half}] m (cylinder.stroke = {} m)",
                self.get(INITIAL_POSITION),
                self.get(CYLINDER_STROKE)
            )));
        }
        Ok(())
    }

    /// A rig whose supply cannot hold its load's weight on the larger piston area cannot be
    /// what a lab runs (model.md section 12.4); a horizontal rig is held to the same limit, since
    /// a mass beyond it is almost always a slip of unit (grams for kilograms) or of rig.
    fn check_load_mass(&self) -> Result<(), ModelError> {
        let limit = largest_load_mass_kg(self);
        if self.get(LOAD_MASS) > limit {
            let (a_a, a_b) = piston_areas(self);
            return Err(inconsistent(format!(
                "load.mass = {} kg weighs {:.1} kN, more than supply.pressure = {:.1} bar holds on the larger piston area {:.4e} m2 ({:.1} kN): at most {:.0} kg on this rig (raise supply.pressure or cylinder.bore)",
                self.get(LOAD_MASS),
                self.get(LOAD_MASS) * STANDARD_GRAVITY_M_S2 / 1e3,
                self.get(SUPPLY_PRESSURE) / 1e5,
                a_a.max(a_b),
                self.get(SUPPLY_PRESSURE) * a_a.max(a_b) / 1e3,
                limit.floor()
            )));
        }
        Ok(())
    }

    /// The end stops are springs: the piston may enter them. The chamber it closes must keep
    /// oil while it does, or its volume (and the pressure equation) turns negative.
    fn check_dead_volume(&self) -> Result<(), ModelError> {
        let swept = end_stop_swept_volume_m3(self);
        if self.get(CYLINDER_DEAD_VOLUME) <= swept {
            let (a_a, a_b) = piston_areas(self);
            return Err(inconsistent(format!(
                "cylinder.dead_volume = {} m3 is smaller than the {swept:.3e} m3 the piston sweeps when the highest pressure holds it {:.3e} m into an end stop (bore area {:.4e} m2, cylinder.end_stop_stiffness = {} N/m): raise the dead volume or the stop stiffness",
                self.get(CYLINDER_DEAD_VOLUME),
                swept / a_a.max(a_b),
                a_a.max(a_b),
                self.get(CYLINDER_END_STOP_STIFFNESS)
            )));
        }
        Ok(())
    }

    fn check_tank_pressure(&self) -> Result<(), ModelError> {
        if self.get(SUPPLY_TANK_PRESSURE) >= self.get(SUPPLY_PRESSURE) {
            return Err(inconsistent(format!(
                "supply.tank_pressure = {} Pa must be below supply.pressure = {} Pa",
                self.get(SUPPLY_TANK_PRESSURE),
                self.get(SUPPLY_PRESSURE)
            )));
        }
        Ok(())
    }
}

fn inconsistent(message: String) -> ModelError {
    ModelError::Inconsistent(message)
}

/// The cylinder's full force: the supply pressure on the larger piston area.
pub fn full_force_n(p: &Parameters) -> f64 {
    let (a_a, a_b) = piston_areas(p);
    p.get(SUPPLY_PRESSURE) * a_a.max(a_b)
}

/// The heaviest load the supply pressure holds on the larger piston area.
pub fn largest_load_mass_kg(p: &Parameters) -> f64 {
    full_force_n(p) / STANDARD_GRAVITY_M_S2
}

/// The oil the piston sweeps when the highest pressure of the rig (10 % above the supply, or an
/// initial pressure above that) holds it on an end stop: the static penetration A p / k, over
/// the larger area. Static, because the closing chamber's own oil cushions the approach.
pub fn end_stop_swept_volume_m3(p: &Parameters) -> f64 {
    let (a_a, a_b) = piston_areas(p);
    let area = a_a.max(a_b);
    let p_max = (1.1 * p.get(SUPPLY_PRESSURE))
        .max(p.get(INITIAL_PRESSURE_A))
        .max(p.get(INITIAL_PRESSURE_B));
    area * area * (p_max - P_FLOOR_PA) / p.get(CYLINDER_END_STOP_STIFFNESS)
}
