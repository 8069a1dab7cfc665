//! Rint pack: constant open-circuit voltage (the nominal voltage) behind
//! the internal resistance, or either read from its table over (pack
//! temperature, SoC).

use super::solve::{current_for_power, power_limits, PackLimits};
use super::tables::{or_table, PackTables};
use vehron_core::{BatteryInput, BatteryModel, BatteryOutput, BatterySetup, ModelInfo, SlotError};

#[derive(Debug, Clone)]
pub struct Rint {
    info: ModelInfo,
    ocv_v: f64,
    r_ohm: f64,
    lim: PackLimits,
    soc: f64,
    tables: PackTables,
    /// Pack temperature the last stated limits were read at, K.
    limit_temp_k: f64,
    /// Without tables: the limits every lookup then returns, read once
    /// (see [`Rint::refresh`]), so a step skips the lookups.
    untabled: Option<PackLimits>,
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
        let pack =
            Self { info, ocv_v: s.nominal_voltage_v, r_ohm: s.internal_resistance_ohm, lim: limits(s), soc: s.soc_init, tables: PackTables::default(), limit_temp_k: s.ambient_temp_k, untabled: None };
        pack.refresh()
    }

    /// Reads `ocv_table_v`, `r0_table_ohm` and the power tables in place of
    /// the scalars (the RC tables have no branch to act on here).
    pub fn with_tables(mut self, tables: PackTables) -> Self {
        self.tables = tables;
        self.refresh()
    }

    /// Keeps the terminal voltage within `[min_v, max_v]`.
    pub fn with_voltage_window(mut self, min_v: f64, max_v: f64) -> Self {
        (self.lim.min_voltage_v, self.lim.max_voltage_v) = (min_v, max_v);
        self.refresh()
    }

    /// Without tables every lookup returns the same value at any point:
    /// the scalars, the power unbounded, and the limits `limits_at`
    /// computes here (the same operations, once instead of per step).
    fn refresh(mut self) -> Self {
        self.untabled = self.tables.is_empty().then(|| self.tables.limits_at(&self.lim, self.limit_temp_k, self.soc));
        self
    }

    /// OCV and resistance at the present SoC and `temp_k`.
    fn source(&self, temp_k: f64) -> (f64, f64) {
        (or_table(self.ocv_v, &self.tables.ocv_v, temp_k, self.soc), or_table(self.r_ohm, &self.tables.r0_ohm, temp_k, self.soc))
    }

    /// The output of a step that carried `i` from a source `ocv_v`, `r_ohm`,
    /// with the limits of the next window at the new SoC.
    fn output(&self, i: f64, ocv_v: f64, r_ohm: f64) -> BatteryOutput {
        let (dis, chg) = match &self.untabled {
            Some(lim) => stated_limits(self.ocv_v, self.r_ohm, self.soc, lim, PackTables::NO_CEILINGS_W),
            None => {
                let (e, r) = self.source(self.limit_temp_k);
                let lim = self.tables.limits_at(&self.lim, self.limit_temp_k, self.soc);
                stated_limits(e, r, self.soc, &lim, self.tables.power_ceilings_w(self.limit_temp_k, self.soc))
            }
        };
        BatteryOutput { current_a: i, terminal_voltage_v: ocv_v - r_ohm * i, soc: self.soc, ocv_v, loss_power_w: r_ohm * i * i, max_discharge_power_w: dis, max_charge_power_w: chg, heat_w: None }
    }
}

/// [`power_limits`] under the power tables' ceilings (discharge, charge),
/// as [`PackTables::power_ceilings_w`] reads them.
#[inline]
pub(crate) fn stated_limits(e: f64, r: f64, soc: f64, lim: &PackLimits, (dis_cap, chg_cap): (f64, f64)) -> (f64, f64) {
    let (dis, chg) = power_limits(e, r, soc, lim);
    (dis.min(dis_cap), chg.min(chg_cap))
}

/// The demand within the power tables' ceilings as last stated (at the
/// SoC the step starts from and the temperature they were read at), so a
/// demand at a stated limit is met in full.
#[inline]
pub(crate) fn within_power_tables(p_w: f64, tables: &PackTables, temp_k: f64, soc: f64) -> f64 {
    let (dis_cap, chg_cap) = tables.power_ceilings_w(temp_k, soc);
    p_w.clamp(-chg_cap, dis_cap)
}

pub(crate) fn limits(s: &BatterySetup) -> PackLimits {
    PackLimits {
        capacity_as: s.capacity_ah * 3600.0,
        soc_min: s.soc_min,
        soc_max: s.soc_max,
        max_charge_current_a: s.max_charge_current_a,
        max_discharge_current_a: s.max_discharge_current_a,
        window_s: s.dt_s,
        max_voltage_v: f64::INFINITY,
        min_voltage_v: f64::NEG_INFINITY,
    }
}

impl BatteryModel for Rint {
    fn info(&self) -> &ModelInfo {
        &self.info
    }

    fn initial(&self) -> BatteryOutput {
        let (ocv, r) = self.source(self.limit_temp_k);
        self.output(0.0, ocv, r)
    }

    fn step(&mut self, input: &BatteryInput, _channels: &mut [f64]) -> Result<BatteryOutput, SlotError> {
        let (p_w, lim, (ocv, r)) = match self.untabled {
            // Clamping to (−∞, ∞) returns the demand itself, bit for bit.
            Some(lim) => (input.power_demand_w, lim, (self.ocv_v, self.r_ohm)),
            None => {
                (within_power_tables(input.power_demand_w, &self.tables, self.limit_temp_k, self.soc), self.tables.limits_at(&self.lim, self.limit_temp_k, self.soc), self.source(input.pack_temp_k))
            }
        };
        let i = current_for_power(p_w, ocv, r, self.soc, input.dt_s, &lim);
        self.soc = (self.soc - i * input.dt_s / self.lim.capacity_as).clamp(self.lim.soc_min, self.lim.soc_max);
        self.limit_temp_k = input.pack_temp_k;
        Ok(self.output(i, ocv, r))
    }
}
