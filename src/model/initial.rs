//! Initial chamber pressures that hold the load (model.md section 8): where a scenario or a
//! recording states none, a differential or inclined rig starts at rest instead of sagging
//! under unbalanced areas and its weight.
//!
//! ```text
//! A_B p_B - A_A p_A = F_g + F_L(y_0, 0),   (p_A + p_B) / 2 = p_S / 2
//! ```

use super::chamber::piston_areas;
use super::params::{param, Parameters};
use super::rod::STANDARD_GRAVITY_M_S2;

/// The pressures (p_A, p_B) that hold the piston at rest at `initial.position`, and whether
/// the supply can hold it there at all (if not, the nearest pair within [p_T, p_S]).
pub fn holding_pressures(p: &Parameters) -> ((f64, f64), bool) {
    let (a_a, a_b) = piston_areas(p);
    let weight =
        p.get(param::LOAD_MASS) * STANDARD_GRAVITY_M_S2 * p.get(param::LOAD_INCLINATION).sin();
    let force = weight + p.get(param::PTO_STIFFNESS) * p.get(param::INITIAL_POSITION);
    let (p_s, p_t) = (
        p.get(param::SUPPLY_PRESSURE),
        p.get(param::SUPPLY_TANK_PRESSURE),
    );
    let p_b = (force + a_a * p_s) / (a_a + a_b);
    let held = (p_t..=p_s).contains(&p_b) && (p_t..=p_s).contains(&(p_s - p_b));
    let p_b = p_b.clamp(p_t.max(0.0), p_s);
    ((p_s - p_b, p_b), held)
}

/// Sets `initial.pressure_a` and `initial.pressure_b` to the holding pressures unless the
/// caller `stated` either; returns what it did in words when that differs from the defaults.
pub fn hold_the_load_unless_stated(p: &mut Parameters, stated: bool) -> Option<String> {
    if stated {
        return None;
    }
    let ((p_a, p_b), held) = holding_pressures(p);
    let unchanged = (p_a - p.get(param::INITIAL_PRESSURE_A)).abs() < 1.0
        && (p_b - p.get(param::INITIAL_PRESSURE_B)).abs() < 1.0;
    if unchanged {
        return None;
    }
    p.set(param::INITIAL_PRESSURE_A, p_a).ok()?;
    p.set(param::INITIAL_PRESSURE_B, p_b).ok()?;
    let how = if held {
        "the pressures that hold the piston at rest against the load's weight and the PTO spring"
    } else {
        "as near as the supply allows to holding the load: it is heavier than the rig can hold at rest, and the rod will move"
    };
    Some(format!(
        "no initial pressures were stated: the rig starts from p_A = {:.2} bar, p_B = {:.2} bar, {how} (state initial.pressure_a and initial.pressure_b to choose others)",
        p_a / 1e5,
        p_b / 1e5
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_rig_keeps_its_defaults() {
        let mut p = Parameters::default();
        assert_eq!(hold_the_load_unless_stated(&mut p, false), None);
        assert_eq!(p, Parameters::default());
    }

    #[test]
    fn a_standing_differential_cylinder_is_held_at_rest() {
        let mut p = Parameters::default();
        p.set(param::CYLINDER_ROD_A, 0.0).unwrap();
        p.set(param::LOAD_INCLINATION, std::f64::consts::FRAC_PI_2)
            .unwrap();
        p.set(param::LOAD_MASS, 100.0).unwrap();
        let note = hold_the_load_unless_stated(&mut p, false).unwrap();
        assert!(note.contains("hold the piston at rest"), "{note}");
        let (a_a, a_b) = piston_areas(&p);
        let (p_a, p_b) = (
            p.get(param::INITIAL_PRESSURE_A),
            p.get(param::INITIAL_PRESSURE_B),
        );
        let weight = 100.0 * STANDARD_GRAVITY_M_S2;
        assert!((a_b * p_b - a_a * p_a - weight).abs() < 1e-6);
        assert!((p_a + p_b - 100e5).abs() < 1e-6);
        // Stated pressures are kept.
        let mut q = Parameters::default();
        assert_eq!(hold_the_load_unless_stated(&mut q, true), None);
    }
}
