//! Rod motion (model.md section 5, paper eq. 28): viscous and Stribeck friction, PTO damper
//! and spring, end stops; and, beyond model.md, friction whose contact deflects before it
//! slides (LuGre bristles).
//!
//! ```text
//! m dv/dt = A_B p_B - A_A p_A - f_v v - F_fric(v) - F_L - F_g - F_stop(y, v)
//! F_L    = pto.damping v + pto.stiffness y + pto_force
//! F_g    = m g sin(load.inclination)
//! F_fric = [F_C + (F_S - F_C) exp(-(v / v_S)^2)] tanh(v / v_eps)
//! F_stop = max(0, k (y - L/2) + c v)   for y > L/2
//!        = min(0, k (y + L/2) + c v)   for y < -L/2
//! ```
//!
//! With `friction.bristle_compliance` c above 0 the Stribeck curve g(v) = F_C + (F_S - F_C)
//! exp(-(v/v_S)^2) is what the bristles settle to, not the force itself (the LuGre model of
//! Canudas de Wit, Olsson, Astrom and Lischinsky, IEEE TAC 40(3), 1995, with sigma_0 = 1/c):
//!
//! ```text
//! dz/dt  = v - |v| z / (c g(v))
//! F_fric = z / c + sigma_1 dz/dt
//! ```
//!
//! A reversal then passes through a pre-sliding spring of stiffness 1/c over a deflection of
//! about c F_C, where the tanh form switches over a velocity band; at steady sliding both give
//! g(v) sign(v). c = 0 (rigid bristles) is model.md's form exactly.

use super::params::{param, Parameters};

/// Standard gravity (model.md section 5), m/s2.
pub const STANDARD_GRAVITY_M_S2: f64 = 9.80665;

#[derive(Clone, Debug, PartialEq)]
pub struct Rod {
    pub mass_kg: f64,
    /// The load's weight along +y's opposite, F_g = m g sin(load.inclination), N.
    pub weight_n: f64,
    pub viscous_friction: f64,
    pub coulomb_n: f64,
    pub static_n: f64,
    pub stribeck_velocity: f64,
    pub smoothing_velocity: f64,
    /// The bristles' compliance c, m/N (0: rigid, model.md's friction).
    pub bristle_compliance_m_n: f64,
    /// The bristles' micro-damping sigma_1, N s/m.
    pub bristle_damping: f64,
    pub half_stroke_m: f64,
    pub stop_stiffness: f64,
    pub stop_damping: f64,
}

/// The PTO emulated on the rig: damper and spring, plus a co-simulated force.
#[derive(Clone, Debug, PartialEq)]
pub struct Pto {
    pub damping: f64,
    pub stiffness: f64,
}

impl Pto {
    pub fn new(p: &Parameters) -> Self {
        Pto {
            damping: p.get(param::PTO_DAMPING),
            stiffness: p.get(param::PTO_STIFFNESS),
        }
    }

    /// F_L, positive opposing positive motion.
    pub fn load(&self, y: f64, v: f64, pto_force: f64) -> f64 {
        self.damping * v + self.stiffness * y + pto_force
    }
}

impl Rod {
    pub fn new(p: &Parameters) -> Self {
        Rod {
            mass_kg: p.get(param::LOAD_MASS),
            weight_n: p.get(param::LOAD_MASS)
                * STANDARD_GRAVITY_M_S2
                * p.get(param::LOAD_INCLINATION).sin(),
            viscous_friction: p.get(param::LOAD_VISCOUS_FRICTION),
            coulomb_n: p.get(param::FRICTION_COULOMB),
            static_n: p.get(param::FRICTION_STATIC),
            stribeck_velocity: p.get(param::FRICTION_STRIBECK_VELOCITY),
            smoothing_velocity: p.get(param::FRICTION_SMOOTHING_VELOCITY),
            bristle_compliance_m_n: p.get(param::FRICTION_BRISTLE_COMPLIANCE),
            bristle_damping: p.get(param::FRICTION_BRISTLE_DAMPING),
            half_stroke_m: p.get(param::CYLINDER_STROKE) / 2.0,
            stop_stiffness: p.get(param::CYLINDER_END_STOP_STIFFNESS),
            stop_damping: p.get(param::CYLINDER_END_STOP_DAMPING),
        }
    }

    /// Whether the friction has bristles (its deflection z is a state).
    pub fn has_bristles(&self) -> bool {
        self.bristle_compliance_m_n > 0.0 && self.coulomb_n.min(self.static_n) > 0.0
    }

    /// The Stribeck curve g(v) and its slope dg/dv.
    fn stribeck(&self, v: f64) -> (f64, f64) {
        let r = v / self.stribeck_velocity;
        let e = (-r * r).exp();
        let g = self.coulomb_n + (self.static_n - self.coulomb_n) * e;
        let dg = (self.static_n - self.coulomb_n) * e * (-2.0 * r / self.stribeck_velocity);
        (g, dg)
    }

    /// Friction F_fric at velocity `v` and bristle deflection `z`, without the viscous part,
    /// and dz/dt (0 without bristles).
    pub fn friction(&self, v: f64, z: f64) -> (f64, f64) {
        if self.coulomb_n == 0.0 && self.static_n == 0.0 {
            return (0.0, 0.0);
        }
        let (g, _) = self.stribeck(v);
        if !self.has_bristles() {
            return (g * (v / self.smoothing_velocity).tanh(), 0.0);
        }
        let c = self.bristle_compliance_m_n;
        let dz = v - v.abs() * z / (c * g);
        (z / c + self.bristle_damping * dz, dz)
    }

    /// The friction's slopes, for the Jacobian: (dF/dv, dF/dz, d(dz/dt)/dv, d(dz/dt)/dz).
    pub fn friction_slopes(&self, v: f64, z: f64) -> [f64; 4] {
        if self.coulomb_n == 0.0 && self.static_n == 0.0 {
            return [0.0; 4];
        }
        let (g, dg) = self.stribeck(v);
        if !self.has_bristles() {
            let th = (v / self.smoothing_velocity).tanh();
            let slope = dg * th + g * (1.0 - th * th) / self.smoothing_velocity;
            return [slope, 0.0, 0.0, 0.0];
        }
        let c = self.bristle_compliance_m_n;
        let dz_dv = 1.0 - v.signum() * z / (c * g) + v.abs() * z * dg / (c * g * g);
        let dz_dz = -v.abs() / (c * g);
        let s1 = self.bristle_damping;
        [s1 * dz_dv, 1.0 / c + s1 * dz_dz, dz_dv, dz_dz]
    }

    /// (dF_stop/dy, dF_stop/dv), for the Jacobian.
    pub fn end_stop_slopes(&self, y: f64, v: f64) -> (f64, f64) {
        let l2 = self.half_stroke_m;
        let f = if y > l2 {
            self.stop_stiffness * (y - l2) + self.stop_damping * v
        } else if y < -l2 {
            -(self.stop_stiffness * (y + l2) + self.stop_damping * v)
        } else {
            return (0.0, 0.0);
        };
        if f > 0.0 {
            (self.stop_stiffness, self.stop_damping)
        } else {
            (0.0, 0.0)
        }
    }

    /// End-stop force: only pushes the piston back into the stroke.
    pub fn end_stop(&self, y: f64, v: f64) -> f64 {
        let l2 = self.half_stroke_m;
        if y > l2 {
            (self.stop_stiffness * (y - l2) + self.stop_damping * v).max(0.0)
        } else if y < -l2 {
            (self.stop_stiffness * (y + l2) + self.stop_damping * v).min(0.0)
        } else {
            0.0
        }
    }
}
