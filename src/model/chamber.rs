//! Cylinder chambers (model.md section 4, paper eq. 13-27): volumes, leakage, pressure build-up
//! with the entrained-air bulk modulus, and the vapour floor.
//!
//! ```text
//! A_A = pi/4 (bore^2 - rod_a^2),  A_B = pi/4 (bore^2 - rod^2)
//! V_A = V_0 + A_A (L/2 - y),   V_B = V_0 + A_B (L/2 + y)
//! Q_i = G_i (p_B - p_A),  Q_eA = G_e p_A,  Q_eB = G_e p_B
//! dp_A/dt = beta_e(p_A) / V_A (Q_A + A_A v + Q_i - Q_eA)
//! dp_B/dt = beta_e(p_B) / V_B (Q_B - A_B v - Q_i - Q_eB)
//! beta_e(p) = beta (1 + eps theta) / (1 + eps theta beta / (kappa p_abs)),
//! theta = (p_atm / p_abs)^(1 / kappa)
//! ```

use super::params::{param, Parameters};

/// Atmospheric pressure, Pa (absolute = gauge + P_ATM).
pub const P_ATM_PA: f64 = 101_325.0;
/// Vapour floor (gauge): every equation sees at least this pressure.
pub const P_FLOOR_PA: f64 = -0.99e5;
/// Polytropic index of the entrained air.
pub const KAPPA_AIR: f64 = 1.4;

/// The pressure an equation uses for a pressure state.
pub fn floored(p: f64) -> f64 {
    p.max(P_FLOOR_PA)
}

/// A pressure state at the floor may rise but not fall.
pub fn floor_rate(p: f64, dp_dt: f64) -> f64 {
    if p <= P_FLOOR_PA && dp_dt < 0.0 {
        0.0
    } else {
        dp_dt
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Fluid {
    pub bulk_modulus_pa: f64,
    pub air_fraction: f64,
}

impl Fluid {
    pub fn new(p: &Parameters) -> Self {
        Fluid {
            bulk_modulus_pa: p.get(param::FLUID_BULK_MODULUS),
            air_fraction: p.get(param::FLUID_AIR_FRACTION),
        }
    }

    /// Effective bulk modulus beta_e at gauge pressure `p` (already floored).
    pub fn effective_bulk_modulus(&self, p: f64) -> f64 {
        let beta = self.bulk_modulus_pa;
        let eps = self.air_fraction;
        if eps == 0.0 {
            return beta;
        }
        let p_abs = p + P_ATM_PA;
        let theta = (P_ATM_PA / p_abs).powf(1.0 / KAPPA_AIR);
        beta * (1.0 + eps * theta) / (1.0 + eps * theta * beta / (KAPPA_AIR * p_abs))
    }
}

impl Fluid {
    /// d beta_e / dp at gauge pressure `p` (already floored), for the Jacobian.
    pub fn effective_bulk_modulus_slope(&self, p: f64) -> f64 {
        let (beta, eps) = (self.bulk_modulus_pa, self.air_fraction);
        if eps == 0.0 {
            return 0.0;
        }
        let p_abs = p + P_ATM_PA;
        let theta = (P_ATM_PA / p_abs).powf(1.0 / KAPPA_AIR);
        let d_theta = -theta / (KAPPA_AIR * p_abs);
        let num = 1.0 + eps * theta;
        let den = 1.0 + eps * theta * beta / (KAPPA_AIR * p_abs);
        let d_num = eps * d_theta;
        let d_den = eps * beta / KAPPA_AIR * (d_theta / p_abs - theta / (p_abs * p_abs));
        beta * (d_num * den - num * d_den) / (den * den)
    }
}

/// (A_A, A_B) of model.md section 4: each chamber's piston area from the bore and the rod that
/// passes through it (`cylinder.rod_a` = 0: a differential cylinder, the full bore in chamber A).
pub fn piston_areas(p: &Parameters) -> (f64, f64) {
    let bore = p.get(param::CYLINDER_BORE);
    let annulus = |rod: f64| std::f64::consts::FRAC_PI_4 * (bore * bore - rod * rod);
    (
        annulus(p.get(param::CYLINDER_ROD_A)),
        annulus(p.get(param::CYLINDER_ROD)),
    )
}

#[derive(Clone, Debug, PartialEq)]
pub struct Chambers {
    /// Piston area on the chamber-A side, A_A = pi/4 (bore^2 - rod_a^2).
    pub area_a_m2: f64,
    /// Piston area on the chamber-B side, A_B = pi/4 (bore^2 - rod^2).
    pub area_b_m2: f64,
    pub half_stroke_m: f64,
    pub dead_volume_m3: f64,
    pub internal_leakage: f64,
    pub external_leakage: f64,
}

impl Chambers {
    pub fn new(p: &Parameters) -> Self {
        let (area_a_m2, area_b_m2) = piston_areas(p);
        Chambers {
            area_a_m2,
            area_b_m2,
            half_stroke_m: p.get(param::CYLINDER_STROKE) / 2.0,
            dead_volume_m3: p.get(param::CYLINDER_DEAD_VOLUME),
            internal_leakage: p.get(param::CYLINDER_INTERNAL_LEAKAGE),
            external_leakage: p.get(param::CYLINDER_EXTERNAL_LEAKAGE),
        }
    }

    /// (V_A, V_B) at piston position `y`.
    pub fn volumes(&self, y: f64) -> (f64, f64) {
        (
            self.dead_volume_m3 + self.area_a_m2 * (self.half_stroke_m - y),
            self.dead_volume_m3 + self.area_b_m2 * (self.half_stroke_m + y),
        )
    }

    /// The piston force A_B p_B - A_A p_A (positive pushes towards +y), written as
    /// A_B (p_B - p_A) + (A_B - A_A) p_A so that a double-rod cylinder's force is the paper's
    /// A_p (p_B - p_A) to the last bit.
    pub fn piston_force(&self, p_a: f64, p_b: f64) -> f64 {
        self.area_b_m2 * (p_b - p_a) + (self.area_b_m2 - self.area_a_m2) * p_a
    }

    /// The larger of the two piston areas.
    pub fn larger_area_m2(&self) -> f64 {
        self.area_a_m2.max(self.area_b_m2)
    }

    /// Internal leakage B -> A.
    pub fn internal_leak(&self, p_a: f64, p_b: f64) -> f64 {
        self.internal_leakage * (p_b - p_a)
    }

    /// External leakage out of a chamber at pressure `p`.
    pub fn external_leak(&self, p: f64) -> f64 {
        self.external_leakage * p
    }
}
