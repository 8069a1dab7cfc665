//! Rint pack: constant open-circuit voltage (the nominal voltage) behind
//! the internal resistance, or either read from its table over (pack
//! temperature, SoC).

use super::solve::{current_for_power, power_limits, PackLimits};
use super::tables::{or_table, PackTables};
use vehron_core::lanes::Real;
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
    /// Without tables: the source and the limits every lookup then
    /// returns, read once (see [`Rint::refresh`]), so a step skips the
    /// lookups.
    untabled: Option<RintCore>,
}

/// The untabled Rint's constants (one case, or one lane per case): the
/// source and the limits, which at any point are what the lookups of an
/// untabled pack return. Its [`RintCore::step`] is the untabled
/// [`Rint`]'s step, operation for operation, so a lane runner that holds
/// the SoC in lanes steps four packs as each would step itself.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RintCore<T = f64> {
    pub ocv_v: T,
    pub r_ohm: T,
    /// The limits as `PackTables::limits_at` returns them without tables
    /// (its capacity and SoC window are the pack's, copied bit for bit).
    pub lim: PackLimits<T>,
}

/// What one untabled step gives: a [`BatteryOutput`] without the heat
/// (an Rint states none), over one case or lanes.
#[derive(Debug, Clone, Copy)]
pub struct RintOutput<T = f64> {
    pub current_a: T,
    pub terminal_voltage_v: T,
    pub soc: T,
    pub ocv_v: T,
    pub loss_power_w: T,
    pub max_discharge_power_w: T,
    pub max_charge_power_w: T,
}

impl<T: Real> RintCore<T> {
    /// One window from `soc` at the window-mean demand `p_w` over `dt_s`.
    #[inline(always)]
    pub fn step(&self, soc: T, p_w: T, dt_s: T) -> RintOutput<T> {
        let i = current_for_power(p_w, self.ocv_v, self.r_ohm, soc, dt_s, &self.lim);
        let soc = (soc - i * dt_s / self.lim.capacity_as).clamp(self.lim.soc_min, self.lim.soc_max);
        self.output(i, soc)
    }

    /// The output of a step that carried `i` and left the pack at `soc`,
    /// with the limits of the next window there.
    #[inline(always)]
    pub fn output(&self, i: T, soc: T) -> RintOutput<T> {
        let (e, r) = (self.ocv_v, self.r_ohm);
        let no_ceiling_w = T::splat(f64::INFINITY);
        let (dis, chg) = stated_limits(e, r, soc, &self.lim, (no_ceiling_w, no_ceiling_w));
        RintOutput { current_a: i, terminal_voltage_v: e - r * i, soc, ocv_v: e, loss_power_w: r * i * i, max_discharge_power_w: dis, max_charge_power_w: chg }
    }
}

impl RintOutput {
    fn battery_output(self) -> BatteryOutput {
        let RintOutput { current_a, terminal_voltage_v, soc, ocv_v, loss_power_w, max_discharge_power_w, max_charge_power_w } = self;
        BatteryOutput { current_a, terminal_voltage_v, soc, ocv_v, loss_power_w, max_discharge_power_w, max_charge_power_w, heat_w: None }
    }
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
        self.untabled = self.tables.is_empty().then(|| RintCore { ocv_v: self.ocv_v, r_ohm: self.r_ohm, lim: self.tables.limits_at(&self.lim, self.limit_temp_k, self.soc) });
        self
    }

    /// The constants an untabled pack steps on, for a runner that holds
    /// the SoC itself (`None` with tables).
    pub fn untabled_core(&self) -> Option<RintCore> {
        self.untabled
    }

    /// The state after windows stepped outside the pack through
    /// [`RintCore::step`]: the SoC reached and the pack temperature of
    /// the last window, as [`BatteryModel::step`] would have left them.
    pub fn resume_at(&mut self, soc: f64, pack_temp_k: f64) {
        (self.soc, self.limit_temp_k) = (soc, pack_temp_k);
    }

    /// OCV and resistance at the present SoC and `temp_k`.
    fn source(&self, temp_k: f64) -> (f64, f64) {
        (or_table(self.ocv_v, &self.tables.ocv_v, temp_k, self.soc), or_table(self.r_ohm, &self.tables.r0_ohm, temp_k, self.soc))
    }

    /// The output of a step that carried `i` from a source `ocv_v`, `r_ohm`,
    /// with the limits of the next window at the new SoC.
    fn output(&self, i: f64, ocv_v: f64, r_ohm: f64) -> BatteryOutput {
        let (e, r) = self.source(self.limit_temp_k);
        let lim = self.tables.limits_at(&self.lim, self.limit_temp_k, self.soc);
        let (dis, chg) = stated_limits(e, r, self.soc, &lim, self.tables.power_ceilings_w(self.limit_temp_k, self.soc));
        BatteryOutput { current_a: i, terminal_voltage_v: ocv_v - r_ohm * i, soc: self.soc, ocv_v, loss_power_w: r_ohm * i * i, max_discharge_power_w: dis, max_charge_power_w: chg, heat_w: None }
    }
}

/// [`power_limits`] under the power tables' ceilings (discharge, charge),
/// as [`PackTables::power_ceilings_w`] reads them.
#[inline]
pub(crate) fn stated_limits<T: Real>(e: T, r: T, soc: T, lim: &PackLimits<T>, (dis_cap, chg_cap): (T, T)) -> (T, T) {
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
        if let Some(core) = &self.untabled {
            return core.output(0.0, self.soc).battery_output();
        }
        let (ocv, r) = self.source(self.limit_temp_k);
        self.output(0.0, ocv, r)
    }

    fn step(&mut self, input: &BatteryInput, _channels: &mut [f64]) -> Result<BatteryOutput, SlotError> {
        // Untabled: clamping to (−∞, ∞) would return the demand itself,
        // bit for bit, and every lookup its scalar, so the core steps on
        // the demand and the constants directly.
        if let Some(core) = &self.untabled {
            let out = core.step(self.soc, input.power_demand_w, input.dt_s);
            (self.soc, self.limit_temp_k) = (out.soc, input.pack_temp_k);
            return Ok(out.battery_output());
        }
        let p_w = within_power_tables(input.power_demand_w, &self.tables, self.limit_temp_k, self.soc);
        let lim = self.tables.limits_at(&self.lim, self.limit_temp_k, self.soc);
        let (ocv, r) = self.source(input.pack_temp_k);
        let i = current_for_power(p_w, ocv, r, self.soc, input.dt_s, &lim);
        self.soc = (self.soc - i * input.dt_s / self.lim.capacity_as).clamp(self.lim.soc_min, self.lim.soc_max);
        self.limit_temp_k = input.pack_temp_k;
        Ok(self.output(i, ocv, r))
    }
}
