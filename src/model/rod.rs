//! Rod motion (model.md section 5, paper eq. 28): viscous and Stribeck friction, PTO damper
//! and spring, end stops.
//!
//! ```text
//! m dv/dt = A_B p_B - A_A p_A - f_v v - F_fric(v) - F_L - F_g - F_stop(y, v)
//! F_L    = pto.damping v + pto.stiffness y + pto_force
//! F_g    = m g sin(load.inclination)
//! F_fric = [F_C + (F_S - F_C) exp(-(v / v_S)^2)] tanh(v / v_eps)
//! F_stop = max(0, k (y - L/2) + c v)   for y > L/2
//!        = min(0, k (y + L/2) + c v)   for y < -L/2
//! ```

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
            half_stroke_m: p.get(param::CYLINDER_STROKE) / 2.0,
            stop_stiffness: p.get(param::CYLINDER_END_STOP_STIFFNESS),
            stop_damping: p.get(param::CYLINDER_END_STOP_DAMPING),
        }
    }

    /// Stribeck friction F_fric(v), without the viscous part.
    pub fn friction(&self, v: f64) -> f64 {
        if self.coulomb_n == 0.0 && self.static_n == 0.0 {
            return 0.0;
        }
        let r = v / self.stribeck_velocity;
        (self.coulomb_n + (self.static_n - self.coulomb_n) * (-r * r).exp())
            * (v / self.smoothing_velocity).tanh()
    }

    /// dF_fric/dv, for the Jacobian.
    pub fn friction_slope(&self, v: f64) -> f64 {
        if self.coulomb_n == 0.0 && self.static_n == 0.0 {
            return 0.0;
        }
        let r = v / self.stribeck_velocity;
        let e = (-r * r).exp();
        let g = self.coulomb_n + (self.static_n - self.coulomb_n) * e;
        let dg = (self.static_n - self.coulomb_n) * e * (-2.0 * r / self.stribeck_velocity);
        let th = (v / self.smoothing_velocity).tanh();
        dg * th + g * (1.0 - th * th) / self.smoothing_velocity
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
