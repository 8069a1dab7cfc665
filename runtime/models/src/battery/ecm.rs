//! Two-RC equivalent-circuit pack: a shaped OCV(SoC) curve, a series
//! resistance and two RC polarisation branches updated with their exact
//! exponential discretisation; any of them may instead be read from a
//! table over (pack temperature, SoC).

use super::rint::{limits, stated_limits, within_power_tables};
use super::solve::{current_for_power, PackLimits};
use super::tables::{or_table, PackTables};
use vehron_core::{BatteryInput, BatteryModel, BatteryOutput, BatterySetup, ChannelSpec, ModelInfo, SlotError};

/// ECM parameters, every one given: the config layer fills VEHRON's
/// defaults (`vehron_config::defaults`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EcmParams {
    pub r0_ohm: f64,
    pub r1_ohm: f64,
    pub c1_f: f64,
    pub r2_ohm: f64,
    pub c2_f: f64,
    pub ocv_empty_v: f64,
    pub ocv_full_v: f64,
    pub ocv_shape_gain: f64,
}

impl EcmParams {
    pub fn ocv_v(&self, soc: f64) -> f64 {
        let s = soc.clamp(0.0, 1.0);
        let span = self.ocv_full_v - self.ocv_empty_v;
        self.ocv_empty_v + span * s + self.ocv_shape_gain * span * (4.0 * (s - 0.5)).tanh()
    }
}

#[derive(Debug, Clone)]
pub struct Ecm2Rc {
    info: ModelInfo,
    p: EcmParams,
    lim: PackLimits,
    soc: f64,
    v1: f64,
    v2: f64,
    /// `(dt, τ1, τ2, a1, a2)` of the last exponentials: the step length is
    /// constant in a run and the time constants are too without RC
    /// tables, so they are computed once.
    alphas: (f64, f64, f64, f64, f64),
    tables: PackTables,
    /// Pack temperature the last stated limits were read at, K.
    limit_temp_k: f64,
}

impl Ecm2Rc {
    pub fn new(s: &BatterySetup, p: EcmParams) -> Self {
        let info = ModelInfo {
            name: "ecm_2rc".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            description: "Two-RC equivalent-circuit pack".into(),
            channels: vec![ChannelSpec::new("v_rc1", "V"), ChannelSpec::new("v_rc2", "V")],
            kind: "native".into(),
            ..ModelInfo::default()
        };
        Self { info, p, lim: limits(s), soc: s.soc_init, v1: 0.0, v2: 0.0, alphas: (f64::NAN, 0.0, 0.0, 0.0, 0.0), tables: PackTables::default(), limit_temp_k: s.ambient_temp_k }
    }

    /// Keeps the terminal voltage within `[min_v, max_v]`.
    pub fn with_voltage_window(mut self, min_v: f64, max_v: f64) -> Self {
        (self.lim.min_voltage_v, self.lim.max_voltage_v) = (min_v, max_v);
        self
    }

    /// Reads the OCV, the resistances and capacitances and the power
    /// ceilings from their tables where given.
    pub fn with_tables(mut self, tables: PackTables) -> Self {
        self.tables = tables;
        self
    }

    /// One step at a prescribed current, for tests of the RC dynamics.
    pub fn step_current(&mut self, i: f64, dt_s: f64) -> BatteryOutput {
        let (ocv, q) = self.point(self.limit_temp_k);
        let (a1, a2) = self.alphas(dt_s, &q);
        self.advance(ocv, &q, i, a1, a2, dt_s)
    }

    /// OCV and circuit at the present SoC and `temp_k`: the scalars, or
    /// their tables' values.
    fn point(&self, temp_k: f64) -> (f64, EcmParams) {
        let (t, soc) = (&self.tables, self.soc);
        let ocv = t.ocv_v.as_ref().map_or_else(|| self.p.ocv_v(soc), |tab| tab.at(temp_k, soc));
        let q = EcmParams {
            r0_ohm: or_table(self.p.r0_ohm, &t.r0_ohm, temp_k, soc),
            r1_ohm: or_table(self.p.r1_ohm, &t.r1_ohm, temp_k, soc),
            c1_f: or_table(self.p.c1_f, &t.c1_f, temp_k, soc),
            r2_ohm: or_table(self.p.r2_ohm, &t.r2_ohm, temp_k, soc),
            c2_f: or_table(self.p.c2_f, &t.c2_f, temp_k, soc),
            ..self.p
        };
        (ocv, q)
    }

    fn alphas(&mut self, dt_s: f64, q: &EcmParams) -> (f64, f64) {
        let (tau1, tau2) = (q.r1_ohm * q.c1_f, q.r2_ohm * q.c2_f);
        let (dt, t1, t2, ..) = self.alphas;
        if dt != dt_s || t1 != tau1 || t2 != tau2 {
            self.alphas = (dt_s, tau1, tau2, (-dt_s / tau1).exp(), (-dt_s / tau2).exp());
        }
        (self.alphas.3, self.alphas.4)
    }

    fn thevenin(&self, ocv: f64, q: &EcmParams, a1: f64, a2: f64) -> (f64, f64) {
        let e = ocv - a1 * self.v1 - a2 * self.v2;
        let r = q.r0_ohm + (1.0 - a1) * q.r1_ohm + (1.0 - a2) * q.r2_ohm;
        (e, r)
    }

    fn advance(&mut self, ocv: f64, q: &EcmParams, i: f64, a1: f64, a2: f64, dt_s: f64) -> BatteryOutput {
        self.v1 = a1 * self.v1 + (1.0 - a1) * q.r1_ohm * i;
        self.v2 = a2 * self.v2 + (1.0 - a2) * q.r2_ohm * i;
        let v = ocv - q.r0_ohm * i - self.v1 - self.v2;
        self.soc = (self.soc - i * dt_s / self.lim.capacity_as).clamp(self.lim.soc_min, self.lim.soc_max);
        let (dis, chg) = self.next_limits(dt_s);
        BatteryOutput { current_a: i, terminal_voltage_v: v, soc: self.soc, ocv_v: ocv, loss_power_w: (ocv - v) * i, max_discharge_power_w: dis, max_charge_power_w: chg, heat_w: None }
    }

    /// The limits of a next window of `dt_s` from the present state.
    fn next_limits(&mut self, dt_s: f64) -> (f64, f64) {
        let (ocv, q) = self.point(self.limit_temp_k);
        let (a1, a2) = self.alphas(dt_s, &q);
        let (e, r) = self.thevenin(ocv, &q, a1, a2);
        let lim = self.tables.limits_at(&self.lim, self.limit_temp_k, self.soc);
        stated_limits(e, r, self.soc, &lim, self.tables.power_ceilings_w(self.limit_temp_k, self.soc))
    }
}

impl BatteryModel for Ecm2Rc {
    fn info(&self) -> &ModelInfo {
        &self.info
    }

    /// At rest, with the limits of the first window (the RC branches
    /// start relaxed, so the Thevenin source is the OCV).
    fn initial(&self) -> BatteryOutput {
        let (ocv, _) = self.point(self.limit_temp_k);
        let (dis, chg) = self.clone().next_limits(self.lim.window_s);
        BatteryOutput { current_a: 0.0, terminal_voltage_v: ocv, soc: self.soc, ocv_v: ocv, max_discharge_power_w: dis, max_charge_power_w: chg, ..BatteryOutput::default() }
    }

    fn step(&mut self, input: &BatteryInput, channels: &mut [f64]) -> Result<BatteryOutput, SlotError> {
        let p_w = within_power_tables(input.power_demand_w, &self.tables, self.limit_temp_k, self.soc);
        let (ocv, q) = self.point(input.pack_temp_k);
        let (a1, a2) = self.alphas(input.dt_s, &q);
        let (e, r) = self.thevenin(ocv, &q, a1, a2);
        let lim = self.tables.limits_at(&self.lim, self.limit_temp_k, self.soc);
        let i = current_for_power(p_w, e, r, self.soc, input.dt_s, &lim);
        self.limit_temp_k = input.pack_temp_k;
        let out = self.advance(ocv, &q, i, a1, a2, input.dt_s);
        channels[0] = self.v1;
        channels[1] = self.v2;
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn setup() -> BatterySetup {
        BatterySetup {
            capacity_ah: 150.0,
            nominal_voltage_v: 360.0,
            internal_resistance_ohm: 0.08,
            soc_init: 0.8,
            soc_min: 0.05,
            soc_max: 0.98,
            max_charge_current_a: 300.0,
            max_discharge_current_a: 750.0,
            ambient_temp_k: 298.15,
            dt_s: 0.5,
        }
    }

    fn ecm() -> Ecm2Rc {
        let s = setup();
        Ecm2Rc::new(&s, EcmParams { r0_ohm: 0.08, r1_ohm: 0.6 * 0.08, c1_f: 8000.0, r2_ohm: 0.9 * 0.08, c2_f: 35_000.0, ocv_empty_v: 0.90 * 360.0, ocv_full_v: 1.08 * 360.0, ocv_shape_gain: 0.08 })
    }

    #[test]
    fn rc_step_response_matches_the_exponential() {
        let mut b = ecm();
        let (i, dt) = (100.0, 0.5);
        let (r1, c1, r2, c2) = (0.048, 8000.0, 0.072, 35_000.0);
        for k in 1..=2000 {
            b.step_current(i, dt);
            let t = k as f64 * dt;
            let e1 = i * r1 * (1.0 - (-t / (r1 * c1)).exp());
            let e2 = i * r2 * (1.0 - (-t / (r2 * c2)).exp());
            assert!((b.v1 - e1).abs() < 1e-10 && (b.v2 - e2).abs() < 1e-10, "t={t}: {} vs {e1}, {} vs {e2}", b.v1, b.v2);
        }
    }

    #[test]
    fn terminal_power_equals_demand_and_loss_closes() {
        let mut b = ecm();
        for p in [30e3, 30e3, -20e3, 0.0, 50e3] {
            let o = b.step(&BatteryInput { dt_s: 0.5, power_demand_w: p, ..Default::default() }, &mut [0.0; 2]).unwrap();
            assert!((o.terminal_voltage_v * o.current_a - p).abs() < 1e-7 * p.abs().max(1.0), "{p}");
            assert!((o.ocv_v * o.current_a - o.terminal_voltage_v * o.current_a - o.loss_power_w).abs() < 1e-9);
        }
    }

    /// Defect 3: with the charge basis kWh / mean OCV (the config layer's
    /// default, `(ocv_empty_v + ocv_full_v) / 2` for this curve), a slow
    /// discharge from SoC 1 to 0 draws the stated energy from the cells.
    #[test]
    fn a_slow_full_discharge_draws_the_stated_kwh() {
        let kwh = 54.0;
        let p = ecm().p;
        let mean_ocv_v = 0.5 * (p.ocv_empty_v + p.ocv_full_v);
        // The tanh term is odd about SoC 0.5: fine quadrature agrees.
        let n = 1_000_000;
        let quad = (0..n).map(|k| p.ocv_v((k as f64 + 0.5) / n as f64)).sum::<f64>() / n as f64;
        assert!((quad - mean_ocv_v).abs() < 1e-9, "{quad} vs {mean_ocv_v}");
        let s = BatterySetup { capacity_ah: kwh * 1000.0 / mean_ocv_v, soc_init: 1.0, soc_min: 0.0, soc_max: 1.0, ..setup() };
        let mut b = Ecm2Rc::new(&s, p);
        let (i, dt) = (15.0, 10.0); // C/10
        let mut chemical_j = 0.0;
        while b.soc > 0.0 {
            let soc_before = b.soc;
            let o = b.step_current(i, dt);
            // The charge carried: i·dt, except in the last step, which
            // meets the empty pack (a prescribed current is not clipped).
            let carried_as = (soc_before - b.soc) * s.capacity_ah * 3600.0;
            assert!(b.soc == 0.0 || (carried_as - i * dt).abs() < 1e-6, "{carried_as}");
            chemical_j += o.ocv_v * carried_as;
        }
        let wh = chemical_j / 3600.0;
        assert!((wh - kwh * 1000.0).abs() < 1e-3 * kwh * 1000.0, "{wh} Wh of {} Wh", kwh * 1000.0);
        // The old basis, kWh / V_nom, held 1 % less.
        assert!((s.capacity_ah * 360.0 / 1000.0 - kwh / 0.99).abs() < 1e-9);
    }

    #[test]
    fn ocv_curve_end_points() {
        let p = ecm().p;
        let over = 0.08 * (p.ocv_full_v - p.ocv_empty_v) * 2f64.tanh();
        assert!((p.ocv_v(0.0) - (p.ocv_empty_v - over)).abs() < 1e-12);
        assert!((p.ocv_v(1.0) - (p.ocv_full_v + over)).abs() < 1e-12);
    }
}
