//! Supply (model.md section 6): ideal constant pressure, or a gear pump with relief valve
//! feeding a line volume.
//!
//! ```text
//! dp_S/dt = beta / V_line (Q_pump - Q_PA - Q_PB - Q_relief)
//! Q_relief = G_relief softplus(p_S - p_set),   softplus(d) = (d + sqrt(d^2 + w^2)) / 2
//! ```

use super::params::{param, Parameters};

/// Width of the softplus of the relief valve, Pa.
pub const RELIEF_SMOOTHING_PA: f64 = 1.0e4;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SupplyModel {
    Ideal,
    Pump,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Supply {
    pub model: SupplyModel,
    pub pressure_pa: f64,
    pub tank_pressure_pa: f64,
    pub pump_flow_m3s: f64,
    pub line_volume_m3: f64,
    pub relief_conductance: f64,
    /// The line holds no entrained air: its equation uses beta, not beta_e.
    pub bulk_modulus_pa: f64,
}

impl Supply {
    pub fn new(p: &Parameters) -> Self {
        Supply {
            model: if p.get(param::SUPPLY_MODEL) == 1.0 {
                SupplyModel::Pump
            } else {
                SupplyModel::Ideal
            },
            pressure_pa: p.get(param::SUPPLY_PRESSURE),
            tank_pressure_pa: p.get(param::SUPPLY_TANK_PRESSURE),
            pump_flow_m3s: p.get(param::SUPPLY_PUMP_FLOW),
            line_volume_m3: p.get(param::SUPPLY_LINE_VOLUME),
            relief_conductance: p.get(param::SUPPLY_RELIEF_CONDUCTANCE),
            bulk_modulus_pa: p.get(param::FLUID_BULK_MODULUS),
        }
    }

    pub fn relief_flow(&self, p_s: f64) -> f64 {
        let d = p_s - self.pressure_pa;
        self.relief_conductance
            * 0.5
            * (d + (d * d + RELIEF_SMOOTHING_PA * RELIEF_SMOOTHING_PA).sqrt())
    }

    /// dQ_relief/dp_S, for the Jacobian.
    pub fn relief_slope(&self, p_s: f64) -> f64 {
        let d = p_s - self.pressure_pa;
        self.relief_conductance
            * 0.5
            * (1.0 + d / (d * d + RELIEF_SMOOTHING_PA * RELIEF_SMOOTHING_PA).sqrt())
    }

    /// dp_S/dt for the valve's draw `q_valve = Q_PA + Q_PB` (0 for the ideal supply).
    pub fn pressure_rate(&self, p_s: f64, q_valve: f64) -> f64 {
        match self.model {
            SupplyModel::Ideal => 0.0,
            SupplyModel::Pump => {
                self.bulk_modulus_pa / self.line_volume_m3
                    * (self.pump_flow_m3s - q_valve - self.relief_flow(p_s))
            }
        }
    }
}
