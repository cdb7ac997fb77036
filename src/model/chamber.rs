//! Cylinder chambers (model.md section 4, paper eq. 13-27): volumes, leakage, pressure build-up
//! with the entrained-air bulk modulus, and the vapour floor.
//!
//! ```text
//! V_A = V_0 + A_p (L/2 - y),   V_B = V_0 + A_p (L/2 + y)
//! Q_i = G_i (p_B - p_A),  Q_eA = G_e p_A,  Q_eB = G_e p_B
//! dp_A/dt = beta_e(p_A) / V_A (Q_A + A_p v + Q_i - Q_eA)
//! dp_B/dt = beta_e(p_B) / V_B (Q_B - A_p v - Q_i - Q_eB)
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

#[derive(Clone, Debug, PartialEq)]
pub struct Chambers {
    /// Annulus area A_p = pi/4 (bore^2 - rod^2).
    pub piston_area_m2: f64,
    pub half_stroke_m: f64,
    pub dead_volume_m3: f64,
    pub internal_leakage: f64,
    pub external_leakage: f64,
}

impl Chambers {
    pub fn new(p: &Parameters) -> Self {
        let bore = p.get(param::CYLINDER_BORE);
        let rod = p.get(param::CYLINDER_ROD);
        Chambers {
            piston_area_m2: std::f64::consts::FRAC_PI_4 * (bore * bore - rod * rod),
            half_stroke_m: p.get(param::CYLINDER_STROKE) / 2.0,
            dead_volume_m3: p.get(param::CYLINDER_DEAD_VOLUME),
            internal_leakage: p.get(param::CYLINDER_INTERNAL_LEAKAGE),
            external_leakage: p.get(param::CYLINDER_EXTERNAL_LEAKAGE),
        }
    }

    /// (V_A, V_B) at piston position `y`.
    pub fn volumes(&self, y: f64) -> (f64, f64) {
        let a = self.piston_area_m2;
        (
            self.dead_volume_m3 + a * (self.half_stroke_m - y),
            self.dead_volume_m3 + a * (self.half_stroke_m + y),
        )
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
