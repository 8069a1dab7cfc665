//! Two-RC equivalent-circuit pack: a shaped OCV(SoC) curve, a series
//! resistance and two RC polarisation branches updated with their exact
//! exponential discretisation.

use super::rint::limits;
use super::solve::{current_for_power, power_limits, PackLimits};
use vehron_core::{BatteryInput, BatteryModel, BatteryOutput, BatterySetup, ChannelSpec, ModelInfo, SlotError};

/// ECM parameters with VEHRON's defaults filled.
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
    /// Defaults from the pack data; `Some` values override.
    #[allow(clippy::too_many_arguments)]
    pub fn with_defaults(s: &BatterySetup, r0: Option<f64>, r1: Option<f64>, c1: Option<f64>, r2: Option<f64>, c2: Option<f64>, empty: Option<f64>, full: Option<f64>, gain: Option<f64>) -> Self {
        let r0 = r0.unwrap_or(s.internal_resistance_ohm);
        Self {
            r0_ohm: r0,
            r1_ohm: r1.unwrap_or(0.6 * r0),
            c1_f: c1.unwrap_or(8000.0),
            r2_ohm: r2.unwrap_or(0.9 * r0),
            c2_f: c2.unwrap_or(35_000.0),
            ocv_empty_v: empty.unwrap_or(0.90 * s.nominal_voltage_v),
            ocv_full_v: full.unwrap_or(1.08 * s.nominal_voltage_v),
            ocv_shape_gain: gain.unwrap_or(0.08),
        }
    }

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
    /// `(dt, a1, a2)` of the last step; the step length is constant in a
    /// run, so the exponentials are computed once.
    alphas: (f64, f64, f64),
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
        Self { info, p, lim: limits(s), soc: s.soc_init, v1: 0.0, v2: 0.0, alphas: (f64::NAN, 0.0, 0.0) }
    }

    /// One step at a prescribed current, for tests of the RC dynamics.
    pub fn step_current(&mut self, i: f64, dt_s: f64) -> BatteryOutput {
        let ocv = self.p.ocv_v(self.soc);
        let (a1, a2) = self.alphas(dt_s);
        self.advance(ocv, i, a1, a2, dt_s)
    }

    fn alphas(&mut self, dt_s: f64) -> (f64, f64) {
        if self.alphas.0 != dt_s {
            self.alphas = (dt_s, (-dt_s / (self.p.r1_ohm * self.p.c1_f)).exp(), (-dt_s / (self.p.r2_ohm * self.p.c2_f)).exp());
        }
        (self.alphas.1, self.alphas.2)
    }

    fn thevenin(&self, ocv: f64, a1: f64, a2: f64) -> (f64, f64) {
        let e = ocv - a1 * self.v1 - a2 * self.v2;
        let r = self.p.r0_ohm + (1.0 - a1) * self.p.r1_ohm + (1.0 - a2) * self.p.r2_ohm;
        (e, r)
    }

    fn advance(&mut self, ocv: f64, i: f64, a1: f64, a2: f64, dt_s: f64) -> BatteryOutput {
        self.v1 = a1 * self.v1 + (1.0 - a1) * self.p.r1_ohm * i;
        self.v2 = a2 * self.v2 + (1.0 - a2) * self.p.r2_ohm * i;
        let v = ocv - self.p.r0_ohm * i - self.v1 - self.v2;
        self.soc = (self.soc - i * dt_s / self.lim.capacity_as).clamp(self.lim.soc_min, self.lim.soc_max);
        let (e, r) = self.thevenin(self.p.ocv_v(self.soc), a1, a2);
        let (dis, chg) = power_limits(e, r, self.soc, &self.lim);
        BatteryOutput { current_a: i, terminal_voltage_v: v, soc: self.soc, ocv_v: ocv, loss_power_w: (ocv - v) * i, max_discharge_power_w: dis, max_charge_power_w: chg, heat_w: None }
    }
}

impl BatteryModel for Ecm2Rc {
    fn info(&self) -> &ModelInfo {
        &self.info
    }

    /// At rest, with the limits of the first window (the RC branches
    /// start relaxed, so the Thevenin source is the OCV).
    fn initial(&self) -> BatteryOutput {
        let ocv = self.p.ocv_v(self.soc);
        let dt_s = self.lim.window_s;
        let (a1, a2) = ((-dt_s / (self.p.r1_ohm * self.p.c1_f)).exp(), (-dt_s / (self.p.r2_ohm * self.p.c2_f)).exp());
        let (e, r) = self.thevenin(ocv, a1, a2);
        let (dis, chg) = power_limits(e, r, self.soc, &self.lim);
        BatteryOutput { current_a: 0.0, terminal_voltage_v: ocv, soc: self.soc, ocv_v: ocv, max_discharge_power_w: dis, max_charge_power_w: chg, ..BatteryOutput::default() }
    }

    fn step(&mut self, input: &BatteryInput, channels: &mut [f64]) -> Result<BatteryOutput, SlotError> {
        let ocv = self.p.ocv_v(self.soc);
        let (a1, a2) = self.alphas(input.dt_s);
        let (e, r) = self.thevenin(ocv, a1, a2);
        let i = current_for_power(input.power_demand_w, e, r, self.soc, input.dt_s, &self.lim);
        let out = self.advance(ocv, i, a1, a2, input.dt_s);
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
        Ecm2Rc::new(&s, EcmParams::with_defaults(&s, None, None, None, None, None, None, None, None))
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

    #[test]
    fn ocv_curve_end_points() {
        let p = ecm().p;
        let over = 0.08 * (p.ocv_full_v - p.ocv_empty_v) * 2f64.tanh();
        assert!((p.ocv_v(0.0) - (p.ocv_empty_v - over)).abs() < 1e-12);
        assert!((p.ocv_v(1.0) - (p.ocv_full_v + over)).abs() < 1e-12);
    }
}
