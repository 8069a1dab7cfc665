//! Rint pack: constant open-circuit voltage (the nominal voltage) behind
//! the internal resistance.

use super::solve::{current_for_power, power_limits, PackLimits};
use vehron_core::{BatteryInput, BatteryModel, BatteryOutput, BatterySetup, ModelInfo, SlotError};

#[derive(Debug, Clone)]
pub struct Rint {
    info: ModelInfo,
    ocv_v: f64,
    r_ohm: f64,
    lim: PackLimits,
    soc: f64,
}

impl Rint {
    pub fn new(s: &BatterySetup) -> Self {
        let info = ModelInfo {
            name: "rint".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            description: "Rint pack: constant OCV behind the internal resistance".into(),
            kind: "native".into(),
            ..ModelInfo::default()
        };
        Self { info, ocv_v: s.nominal_voltage_v, r_ohm: s.internal_resistance_ohm, lim: limits(s), soc: s.soc_init }
    }

    fn output(&self, i: f64) -> BatteryOutput {
        let (dis, chg) = power_limits(self.ocv_v, self.r_ohm, self.soc, &self.lim);
        BatteryOutput {
            current_a: i,
            terminal_voltage_v: self.ocv_v - self.r_ohm * i,
            soc: self.soc,
            ocv_v: self.ocv_v,
            loss_power_w: self.r_ohm * i * i,
            max_discharge_power_w: dis,
            max_charge_power_w: chg,
            heat_w: None,
        }
    }
}

pub(crate) fn limits(s: &BatterySetup) -> PackLimits {
    PackLimits {
        capacity_as: s.capacity_ah * 3600.0,
        soc_min: s.soc_min,
        soc_max: s.soc_max,
        max_charge_current_a: s.max_charge_current_a,
        max_discharge_current_a: s.max_discharge_current_a,
        window_s: s.dt_s,
    }
}

impl BatteryModel for Rint {
    fn info(&self) -> &ModelInfo {
        &self.info
    }

    fn initial(&self) -> BatteryOutput {
        self.output(0.0)
    }

    fn step(&mut self, input: &BatteryInput, _channels: &mut [f64]) -> Result<BatteryOutput, SlotError> {
        let i = current_for_power(input.power_demand_w, self.ocv_v, self.r_ohm, self.soc, input.dt_s, &self.lim);
        self.soc = (self.soc - i * input.dt_s / self.lim.capacity_as).clamp(self.lim.soc_min, self.lim.soc_max);
        Ok(self.output(i))
    }
}
