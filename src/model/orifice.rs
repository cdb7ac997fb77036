//! Orifice areas (model.md section 2, paper eq. 9-11, Fig. 6) and regularised orifice flow
//! (model.md section 3, paper eq. 2-8, 12).
//!
//! ```text
//! A_g(s) = 0                                  s <= 0
//!        = w s                                0 < s <= s1
//!        = w s + (s - s1)^2 tan(phi)          s > s1
//! A(s)   = A_g(s) + A_leak,   A_leak = pi d_s c_r
//! Q(A, dp) = C_d A sqrt(2 / rho) dp / (dp^2 + dp_tr^2)^(1/4)
//! ```

use super::params::{param, Parameters};
use wide::{f64x2, f64x4};

#[derive(Clone, Debug, PartialEq)]
pub struct Orifices {
    pub overlap_m: f64,
    pub notch_width_m: f64,
    pub notch_length_m: f64,
    tan_phi: f64,
    pub leak_area_m2: f64,
    /// C_d sqrt(2 / rho), the constant of every edge.
    flow_constant: f64,
    dp_tr_sq: f64,
}

/// The four metering-edge flows, each positive in its nominal direction.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ValveFlows {
    pub q_pa: f64,
    pub q_at: f64,
    pub q_pb: f64,
    pub q_bt: f64,
}

/// Per edge (P->A, A->T, P->B, B->T): the flow, dQ/dA and dQ/d dp.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeSlopes {
    pub flow: [f64; 4],
    pub per_area: [f64; 4],
    pub per_drop: [f64; 4],
}

impl ValveFlows {
    /// Net flow into chamber A.
    pub fn q_a(&self) -> f64 {
        self.q_pa - self.q_at
    }
    /// Net flow into chamber B.
    pub fn q_b(&self) -> f64 {
        self.q_pb - self.q_bt
    }
}

impl Orifices {
    pub fn new(p: &Parameters) -> Self {
        let cd = p.get(param::VALVE_DISCHARGE_COEFFICIENT);
        let rho = p.get(param::FLUID_DENSITY);
        let dp_tr = p.get(param::VALVE_TRANSITION_PRESSURE);
        Orifices {
            overlap_m: p.get(param::VALVE_OVERLAP),
            notch_width_m: p.get(param::VALVE_NOTCH_WIDTH),
            notch_length_m: p.get(param::VALVE_NOTCH_LENGTH),
            tan_phi: p.get(param::VALVE_CHAMFER_ANGLE).tan(),
            leak_area_m2: std::f64::consts::PI
                * p.get(param::VALVE_SPOOL_DIAMETER)
                * p.get(param::VALVE_RADIAL_CLEARANCE),
            flow_constant: cd * (2.0 / rho).sqrt(),
            dp_tr_sq: dp_tr * dp_tr,
        }
    }

    /// Geometric area A_g of an edge with opening `s` (m), before the leak area.
    pub fn geometric_area(&self, s: f64) -> f64 {
        if s <= 0.0 {
            0.0
        } else if s <= self.notch_length_m {
            self.notch_width_m * s
        } else {
            let c = s - self.notch_length_m;
            self.notch_width_m * s + c * c * self.tan_phi
        }
    }

    /// dA/ds of an edge, for the Jacobian.
    pub fn area_slope(&self, s: f64) -> f64 {
        if s <= 0.0 {
            0.0
        } else if s <= self.notch_length_m {
            self.notch_width_m
        } else {
            self.notch_width_m + 2.0 * (s - self.notch_length_m) * self.tan_phi
        }
    }

    /// Area of an edge with opening `s`, leak included.
    pub fn area(&self, s: f64) -> f64 {
        self.geometric_area(s) + self.leak_area_m2
    }

    /// Areas (A_PA, A_AT, A_PB, A_BT) at the clamped opening `x`.
    pub fn areas(&self, x: f64) -> [f64; 4] {
        let pos = self.area(x - self.overlap_m);
        let neg = self.area(-x - self.overlap_m);
        [neg, pos, pos, neg]
    }

    /// The flow of one edge of a valve whose spool is at its stroke `max_stroke_m`, under `dp`:
    /// the most a metering edge passes.
    pub fn full_open_flow(&self, max_stroke_m: f64, dp: f64) -> f64 {
        self.flow(self.area(max_stroke_m - self.overlap_m), dp)
    }

    /// Regularised orifice flow through area `a` under pressure drop `dp`.
    pub fn flow(&self, a: f64, dp: f64) -> f64 {
        self.flow_constant * a * dp / (dp * dp + self.dp_tr_sq).sqrt().sqrt()
    }

    /// Flows of the four edges with (clamped) opening `x`, pressures already floored: `flow`
    /// of each edge, bit for bit.
    pub fn valve_flows(&self, x: f64, p_s: f64, p_t: f64, p_a: f64, p_b: f64) -> ValveFlows {
        let [a_pa, a_at, a_pb, a_bt] = self.areas(x);
        let [q_pa, q_at] = self.two_flows([a_pa, a_at], [p_s - p_a, p_a - p_t]);
        let [q_pb, q_bt] = self.two_flows([a_pb, a_bt], [p_s - p_b, p_b - p_t]);
        ValveFlows {
            q_pa,
            q_at,
            q_pb,
            q_bt,
        }
    }

    /// `flow` of the four edges and its slopes dQ/dA = C dp / r and dQ/d dp = C A (1 / r -
    /// dp^2 / (2 r s)), with s = dp^2 + dp_tr^2 and r = s^(1/4) (areas `a`, drops `dp`, in the
    /// order of `areas`), for the Jacobian. Each edge's root is taken once for the three (it
    /// was 24 square roots), in SIMD lanes, each lane in the scalar order (the tests hold it to
    /// the scalar forms bit for bit).
    pub fn edge_slopes(&self, a: [f64; 4], dp: [f64; 4]) -> EdgeSlopes {
        let (a, dp) = (f64x4::from(a), f64x4::from(dp));
        let k = f64x4::splat(self.flow_constant);
        let s = dp * dp + f64x4::splat(self.dp_tr_sq);
        let r = s.sqrt().sqrt();
        let ka = k * a;
        let ddp = ka * (f64x4::ONE / r - f64x4::splat(0.5) * dp * dp / (r * s));
        EdgeSlopes {
            flow: (ka * dp / r).to_array(),
            per_area: (k * dp / r).to_array(),
            per_drop: ddp.to_array(),
        }
    }

    /// `flow` of two edges in one pair of SIMD lanes (SSE2 is part of every x86-64 processor;
    /// `wide` falls back to scalars elsewhere). The eight square roots of an evaluation were a
    /// tenth of a 1 ms co-simulation step, and the compiler does not pair them itself. Each
    /// lane does the scalar operations in the scalar order, each correctly rounded: the same
    /// bits as `flow`.
    fn two_flows(&self, a: [f64; 2], dp: [f64; 2]) -> [f64; 2] {
        let (a, dp) = (f64x2::from(a), f64x2::from(dp));
        let root4 = (dp * dp + f64x2::splat(self.dp_tr_sq)).sqrt().sqrt();
        (f64x2::splat(self.flow_constant) * a * dp / root4).to_array()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// d Q / d A of `flow` at one edge, in scalars: what `edge_slopes` must give.
    fn flow_da(o: &Orifices, dp: f64) -> f64 {
        o.flow_constant * dp / (dp * dp + o.dp_tr_sq).sqrt().sqrt()
    }

    /// d Q / d dp of `flow` at one edge, in scalars.
    fn flow_ddp(o: &Orifices, a: f64, dp: f64) -> f64 {
        let s = dp * dp + o.dp_tr_sq;
        let r = s.sqrt().sqrt();
        o.flow_constant * a * (1.0 / r - 0.5 * dp * dp / (r * s))
    }

    /// The SIMD lanes give each edge's `flow` (and for the Jacobian its slopes) bit for bit, over openings across the stroke
    /// and pressures from the vapour floor to past the relief setting, both signs of drop.
    #[test]
    fn valve_flows_are_each_edges_flow_bit_for_bit() {
        let o = Orifices::new(&Parameters::default());
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        for _ in 0..200_000 {
            let x = rng.gen_range(-1.2e-3..1.2e-3);
            let [p_s, p_t, p_a, p_b] = [(); 4].map(|_| rng.gen_range(-0.99e5..3.2e7));
            let f = o.valve_flows(x, p_s, p_t, p_a, p_b);
            let [a_pa, a_at, a_pb, a_bt] = o.areas(x);
            let want = [
                o.flow(a_pa, p_s - p_a),
                o.flow(a_at, p_a - p_t),
                o.flow(a_pb, p_s - p_b),
                o.flow(a_bt, p_b - p_t),
            ];
            let got = [f.q_pa, f.q_at, f.q_pb, f.q_bt];
            let bits = |v: [f64; 4]| v.map(f64::to_bits);
            assert_eq!(bits(got), bits(want), "x {x} p {p_s} {p_t} {p_a} {p_b}");
            let a = o.areas(x);
            let dp = [p_s - p_a, p_a - p_t, p_s - p_b, p_b - p_t];
            let e = o.edge_slopes(a, dp);
            assert_eq!(bits(e.flow), bits(want));
            assert_eq!(
                bits(e.per_area),
                bits([0, 1, 2, 3].map(|i| flow_da(&o, dp[i])))
            );
            let per_drop = [0, 1, 2, 3].map(|i| flow_ddp(&o, a[i], dp[i]));
            assert_eq!(bits(e.per_drop), bits(per_drop));
        }
    }
}
