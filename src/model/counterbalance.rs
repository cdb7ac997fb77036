//! A counterbalance (load-holding) valve between one valve port and its chamber (model.md
//! section 12.3), with the pressure of the line between the two as a state. For line B (line A
//! is the mirror, A and B swapped):
//!
//! ```text
//! d_q  = p_L - p_B                                   (positive: flow towards the chamber)
//! pil  = (p_B + pilot_ratio p_A - cracking_pressure) / opening_range
//! o    = sclamp(pil),  sclamp(z) = (z + sqrt(z^2 + 1e-4)) / 2 - ((z - 1) + sqrt((z - 1)^2 + 1e-4)) / 2
//! c    = (1 + tanh((d_q - 2e5) / 0.5e5)) / 2         (the check valve)
//! A_cb = area (c + (1 - c) o),   Q_cb = Q(A_cb, d_q)
//! dp_L/dt = beta / volume (Q_port - Q_cb)
//! ```

use super::orifice::Orifices;
use super::params::{param, Parameters};

/// Where the check valve cracks, Pa, and the width of its opening, Pa (model.md 12.3).
const CHECK_CRACKING_PA: f64 = 2.0e5;
const CHECK_WIDTH_PA: f64 = 0.5e5;
/// The square of the smooth clamp's rounding (model.md 12.3's 1e-4).
const SCLAMP_ROUNDING: f64 = 1.0e-4;

/// Which line the counterbalance valve sits in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Line {
    A,
    B,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Counterbalance {
    pub line: Line,
    pub cracking_pa: f64,
    pub pilot_ratio: f64,
    pub opening_range_pa: f64,
    pub area_m2: f64,
    pub volume_m3: f64,
    /// The line holds no entrained air: its equation uses beta, as the pump line's does.
    pub bulk_modulus_pa: f64,
}

/// The counterbalance valve's flow towards its chamber and its slopes by the line pressure,
/// the chamber's pressure and the other chamber's (the pilot).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CounterbalanceFlow {
    pub flow: f64,
    pub per_line: f64,
    pub per_chamber: f64,
    pub per_pilot: f64,
}

/// sclamp(z) of model.md 12.3 (a smooth clamp to [0, 1]) and its slope.
fn smooth_clamp(z: f64) -> (f64, f64) {
    let r0 = (z * z + SCLAMP_ROUNDING).sqrt();
    let z1 = z - 1.0;
    let r1 = (z1 * z1 + SCLAMP_ROUNDING).sqrt();
    (
        (z + r0) / 2.0 - (z1 + r1) / 2.0,
        (1.0 + z / r0) / 2.0 - (1.0 + z1 / r1) / 2.0,
    )
}

impl Counterbalance {
    /// The valve of `p`, or `None` where `counterbalance.line` is 0.
    pub fn new(p: &Parameters) -> Option<Self> {
        let line = match p.get(param::COUNTERBALANCE_LINE) as i64 {
            1 => Line::A,
            2 => Line::B,
            _ => return None,
        };
        Some(Counterbalance {
            line,
            cracking_pa: p.get(param::COUNTERBALANCE_CRACKING_PRESSURE),
            pilot_ratio: p.get(param::COUNTERBALANCE_PILOT_RATIO),
            opening_range_pa: p.get(param::COUNTERBALANCE_OPENING_RANGE),
            area_m2: p.get(param::COUNTERBALANCE_AREA),
            volume_m3: p.get(param::COUNTERBALANCE_VOLUME),
            bulk_modulus_pa: p.get(param::FLUID_BULK_MODULUS),
        })
    }

    /// The flow from the line at `p_line` into the chamber at `p_chamber`, piloted by the
    /// other chamber at `p_pilot` (all floored), with its slopes.
    pub fn flow(
        &self,
        o: &Orifices,
        p_line: f64,
        p_chamber: f64,
        p_pilot: f64,
    ) -> CounterbalanceFlow {
        let d_q = p_line - p_chamber;
        let z = (p_chamber + self.pilot_ratio * p_pilot - self.cracking_pa) / self.opening_range_pa;
        let (open, d_open) = smooth_clamp(z);
        let t = ((d_q - CHECK_CRACKING_PA) / CHECK_WIDTH_PA).tanh();
        let check = (1.0 + t) / 2.0;
        let d_check = (1.0 - t * t) / (2.0 * CHECK_WIDTH_PA);
        let area = self.area_m2 * (check + (1.0 - check) * open);
        let (flow, per_area, per_drop) = o.flow_slopes(area, d_q);
        // dA/d d_q through the check valve; dA/dz through the pilot-opened poppet.
        let area_by_drop = self.area_m2 * d_check * (1.0 - open);
        let area_by_z = self.area_m2 * (1.0 - check) * d_open / self.opening_range_pa;
        let by_drop = per_drop + per_area * area_by_drop;
        CounterbalanceFlow {
            flow,
            per_line: by_drop,
            per_chamber: -by_drop + per_area * area_by_z,
            per_pilot: per_area * area_by_z * self.pilot_ratio,
        }
    }

    /// dp_L/dt's factor beta / volume.
    pub fn stiffness_pa_per_m3(&self) -> f64 {
        self.bulk_modulus_pa / self.volume_m3
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn valve() -> (Orifices, Counterbalance) {
        let mut p = Parameters::default();
        p.set(param::COUNTERBALANCE_LINE, 2.0).unwrap();
        (Orifices::new(&p), Counterbalance::new(&p).unwrap())
    }

    /// The slopes are those of the flow, by central differences, where the check valve
    /// switches, where the pilot cracks the valve, and where it holds.
    #[test]
    fn flow_slopes_match_differences() {
        let (o, cb) = valve();
        for (pl, pc, pp) in [
            (120e5, 118e5, 3e5),
            (50e5, 120e5, 3e5),
            (60e5, 120e5, 10e5),
            (20e5, 80e5, 25e5),
            (100e5, 100.5e5, 0.0),
        ] {
            let f = cb.flow(&o, pl, pc, pp);
            let h = 10.0;
            let d = |dl: f64, dc: f64, dp: f64| {
                (cb.flow(&o, pl + dl, pc + dc, pp + dp).flow
                    - cb.flow(&o, pl - dl, pc - dc, pp - dp).flow)
                    / (2.0 * h)
            };
            for (a, n) in [
                (f.per_line, d(h, 0.0, 0.0)),
                (f.per_chamber, d(0.0, h, 0.0)),
                (f.per_pilot, d(0.0, 0.0, h)),
            ] {
                assert!(
                    (a - n).abs() <= 1e-6 * a.abs().max(n.abs()) + 1e-18,
                    "{a:e} {n:e}"
                );
            }
        }
    }

    /// Closed below cracking but for its check valve, open a pilot span above it.
    #[test]
    fn holds_until_piloted_open() {
        let (o, cb) = valve();
        // Chamber 120 bar, line 50 bar, no pilot: below the 150 bar cracking, nearly shut.
        let shut = cb.flow(&o, 50e5, 120e5, 0.0).flow;
        // Pilot 30 bar x 3 lifts it past cracking + range: fully open.
        let open = cb.flow(&o, 50e5, 120e5, 30e5).flow;
        let orifice = o.flow(cb.area_m2, 50e5 - 120e5);
        assert!(shut.abs() < 1e-3 * orifice.abs(), "{shut:e} {orifice:e}");
        assert!((open / orifice - 1.0).abs() < 1e-2, "{open:e} {orifice:e}");
        // Inflow through the check valve.
        let inflow = cb.flow(&o, 130e5, 120e5, 0.0).flow;
        assert!((inflow / o.flow(cb.area_m2, 10e5) - 1.0).abs() < 1e-6);
    }
}
