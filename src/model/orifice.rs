//! Orifice areas (model.md section 2, paper eq. 9-11, Fig. 6) and regularised orifice flow
//! (model.md section 3, paper eq. 2-8, 12); the valves of other rigs (section 12.1-12.2): edges
//! from a datasheet, a pressure compensator on the supply edges, a float centre.
//!
//! ```text
//! A_g(s) = 0                                  s <= 0
//!        = w s                                0 < s <= s1
//!        = w s + (s - s1)^2 tan(phi)          s > s1
//!        = A_N s / (x_max - overlap)          s > 0, datasheet valve (rated_flow Q_N > 0),
//!                                             A_N = Q_N / (C_d sqrt(2 dp_N / rho))
//! A(s)   = A_g(s) + A_leak,   A_leak = pi d_s c_r
//! Q(A, dp) = C_d A sqrt(2 / rho) dp / (dp^2 + dp_tr^2)^(1/4)
//! compensated supply edges: Q_PA = Q(A_PA, smin(p_S - p_A, dp_c)), likewise Q_PB
//! float centre: A_FT(x) = A_f max(0, 1 - |x| / (0.1 x_max)),  Q_FA = Q(A_FT, p_A - p_T)
//! ```

use super::params::{param, Parameters};
use wide::{f64x2, f64x4};

/// Width of the compensator's smooth minimum (model.md 12.2), Pa.
pub const COMPENSATOR_SMOOTHING_PA: f64 = 1.0e4;
/// The float centre's edges close at this share of the stroke (model.md 12.2).
pub const FLOAT_CENTRE_SHARE: f64 = 0.1;

#[derive(Clone, Debug, PartialEq)]
pub struct Orifices {
    pub overlap_m: f64,
    pub notch_width_m: f64,
    pub notch_length_m: f64,
    tan_phi: f64,
    pub leak_area_m2: f64,
    /// A datasheet valve's area slope A_N / (x_max - overlap), m2/m: its edges are linear
    /// (model.md 12.1); `None`: the notched edges of section 2.
    pub linear_slope_m2_per_m: Option<f64>,
    /// The pressure compensator's margin dp_c on the supply edges, Pa (model.md 12.2).
    pub compensator_margin_pa: Option<f64>,
    /// The float centre: each port's edge to tank, (A_f, the opening where it closes).
    pub float_centre: Option<(f64, f64)>,
    /// C_d sqrt(2 / rho), the constant of every edge.
    flow_constant: f64,
    dp_tr_sq: f64,
}

/// The metering-edge flows, each positive in its nominal direction; `q_fa` and `q_fb` are the
/// float centre's port-to-tank edges (0 with a closed centre).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ValveFlows {
    pub q_pa: f64,
    pub q_at: f64,
    pub q_pb: f64,
    pub q_bt: f64,
    pub q_fa: f64,
    pub q_fb: f64,
}

/// smin(a, b) = (a + b - sqrt((a - b)^2 + w^2)) / 2 of model.md 12.2 and d smin / da.
pub fn smooth_min(a: f64, b: f64) -> (f64, f64) {
    let d = a - b;
    let r = (d * d + COMPENSATOR_SMOOTHING_PA * COMPENSATOR_SMOOTHING_PA).sqrt();
    ((a + b - r) / 2.0, (1.0 - d / r) / 2.0)
}

/// Per edge (P->A, A->T, P->B, B->T): the flow, dQ/dA and dQ/d dp.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeSlopes {
    pub flow: [f64; 4],
    pub per_area: [f64; 4],
    pub per_drop: [f64; 4],
}

impl ValveFlows {
    /// Net flow out of the valve's A port (into chamber A, or into its counterbalance line).
    pub fn q_a(&self) -> f64 {
        self.q_pa - self.q_at - self.q_fa
    }
    /// Net flow out of the valve's B port.
    pub fn q_b(&self) -> f64 {
        self.q_pb - self.q_bt - self.q_fb
    }
}

impl Orifices {
    pub fn new(p: &Parameters) -> Self {
        let cd = p.get(param::VALVE_DISCHARGE_COEFFICIENT);
        let rho = p.get(param::FLUID_DENSITY);
        let dp_tr = p.get(param::VALVE_TRANSITION_PRESSURE);
        let flow_constant = cd * (2.0 / rho).sqrt();
        let (q_n, x_max) = (
            p.get(param::VALVE_RATED_FLOW),
            p.get(param::VALVE_MAX_STROKE),
        );
        let rated_area = q_n / (cd * (2.0 * p.get(param::VALVE_RATED_PRESSURE_DROP) / rho).sqrt());
        let positive = |v: f64| (v > 0.0).then_some(v);
        let float_area = p.get(param::VALVE_FLOAT_CENTRE_AREA);
        Orifices {
            overlap_m: p.get(param::VALVE_OVERLAP),
            notch_width_m: p.get(param::VALVE_NOTCH_WIDTH),
            notch_length_m: p.get(param::VALVE_NOTCH_LENGTH),
            tan_phi: p.get(param::VALVE_CHAMFER_ANGLE).tan(),
            leak_area_m2: std::f64::consts::PI
                * p.get(param::VALVE_SPOOL_DIAMETER)
                * p.get(param::VALVE_RADIAL_CLEARANCE),
            linear_slope_m2_per_m: positive(q_n)
                .map(|_| rated_area / (x_max - p.get(param::VALVE_OVERLAP))),
            compensator_margin_pa: positive(p.get(param::VALVE_COMPENSATOR_MARGIN)),
            float_centre: positive(float_area).map(|a| (a, FLOAT_CENTRE_SHARE * x_max)),
            flow_constant,
            dp_tr_sq: dp_tr * dp_tr,
        }
    }

    /// Geometric area A_g of an edge with opening `s` (m), before the leak area.
    pub fn geometric_area(&self, s: f64) -> f64 {
        if s <= 0.0 {
            0.0
        } else if let Some(k) = self.linear_slope_m2_per_m {
            k * s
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
        } else if let Some(k) = self.linear_slope_m2_per_m {
            k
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

    /// The drops the two supply edges meter, (P->A, P->B), with their slopes d drop / d (p_S -
    /// p_port): the pressure differences themselves, or the compensator's smooth minimum of
    /// each with its margin.
    pub fn supply_drops(&self, p_s: f64, p_a: f64, p_b: f64) -> ([f64; 2], [f64; 2]) {
        match self.compensator_margin_pa {
            None => ([p_s - p_a, p_s - p_b], [1.0, 1.0]),
            Some(dp_c) => {
                let (da, sa) = smooth_min(p_s - p_a, dp_c);
                let (db, sb) = smooth_min(p_s - p_b, dp_c);
                ([da, db], [sa, sb])
            }
        }
    }

    /// The float centre's area A_FT at the clamped opening `x` and dA_FT/dx (0 and 0 with a
    /// closed centre).
    pub fn float_area(&self, x: f64) -> (f64, f64) {
        match self.float_centre {
            Some((area, closes_at)) if x.abs() < closes_at => (
                area * (1.0 - x.abs() / closes_at),
                -area * x.signum() / closes_at,
            ),
            _ => (0.0, 0.0),
        }
    }

    /// Flows of the edges with (clamped) opening `x`, the valve's port pressures `p_a`, `p_b`
    /// already floored: `flow` of each edge, bit for bit.
    pub fn valve_flows(&self, x: f64, p_s: f64, p_t: f64, p_a: f64, p_b: f64) -> ValveFlows {
        let [a_pa, a_at, a_pb, a_bt] = self.areas(x);
        let ([dp_pa, dp_pb], _) = self.supply_drops(p_s, p_a, p_b);
        let [q_pa, q_at] = self.two_flows([a_pa, a_at], [dp_pa, p_a - p_t]);
        let [q_pb, q_bt] = self.two_flows([a_pb, a_bt], [dp_pb, p_b - p_t]);
        let (q_fa, q_fb) = match self.float_area(x) {
            (a_f, _) if a_f > 0.0 => {
                let [qa, qb] = self.two_flows([a_f; 2], [p_a - p_t, p_b - p_t]);
                (qa, qb)
            }
            _ => (0.0, 0.0),
        };
        ValveFlows {
            q_pa,
            q_at,
            q_pb,
            q_bt,
            q_fa,
            q_fb,
        }
    }

    /// `flow` of one edge with its slopes (flow, dQ/dA, dQ/d dp), in the forms of `edge_slopes`.
    pub fn flow_slopes(&self, a: f64, dp: f64) -> (f64, f64, f64) {
        let k = self.flow_constant;
        let s = dp * dp + self.dp_tr_sq;
        let r = s.sqrt().sqrt();
        (
            k * a * dp / r,
            k * dp / r,
            k * a * (1.0 / r - 0.5 * dp * dp / (r * s)),
        )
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
        o.flow_slopes(1.0, dp).1
    }

    /// d Q / d dp of `flow` at one edge, in scalars.
    fn flow_ddp(o: &Orifices, a: f64, dp: f64) -> f64 {
        o.flow_slopes(a, dp).2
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
