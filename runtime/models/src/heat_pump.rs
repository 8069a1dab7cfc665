//! The native heat pump (`hvac.model: heat_pump`): the lumped cabin and
//! controller of `cabin_load` ([`Cabin`]), with heat priced at COPs that
//! follow the ambient temperature instead of fixed ones.
//!
//! Each COP is a straight line through a rating point, floored:
//!
//! ```text
//! heating  COP_h(T_a) = max(COP_h,7  − s_h · (7 °C − T_a), COP_min)    for T_a ≥ T_res
//!                     = 1                                              for T_a < T_res
//! cooling  COP_c(T_a) = max(COP_c,35 − s_c · (T_a − 35 °C), COP_min)
//! ```
//!
//! The lines are the usual first-order reading of rating data (EN 14511
//! rates heating at A7 and cooling at A35): the lift the compressor must
//! make grows with the gap between ambient and cabin, so the COP falls as
//! the ambient gets colder when heating and hotter when cooling. Below
//! `T_res` the heat pump cannot evaporate usefully and a resistive heater
//! (COP 1) takes over. Electrical power is thermal power over the COP.
//!
//! The shipped wasm heat pump (`guest-models/rust-heat-pump-hvac`) takes
//! a Carnot fraction of `T_sink / (T_sink − T_a)` instead; both share the
//! cabin, and both hand over to a COP-1 heater below a cut-off.

use crate::hvac::{Cabin, CabinParams};
use vehron_core::{ChannelSpec, HvacInput, HvacModel, HvacOutput, ModelInfo, SlotError, ZERO_C_K};

/// The heating rating point, K (7 °C).
pub const HEATING_RATING_K: f64 = 7.0 + ZERO_C_K;
/// The cooling rating point, K (35 °C).
pub const COOLING_RATING_K: f64 = 35.0 + ZERO_C_K;

/// The two COP lines and the resistive cut-off, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeatPumpParams {
    pub cop_heating_at_7c: f64,
    /// COP lost per kelvin of colder ambient, 1/K.
    pub cop_heating_slope_per_k: f64,
    pub cop_cooling_at_35c: f64,
    /// COP lost per kelvin of hotter ambient, 1/K.
    pub cop_cooling_slope_per_k: f64,
    pub cop_min: f64,
    /// Below this ambient a resistive heater heats, K.
    pub resistive_below_k: f64,
}

impl HeatPumpParams {
    /// Heating COP at ambient `t_amb_k`: the heat pump's line, or 1 on
    /// the resistive heater below the cut-off.
    #[inline]
    pub fn heating_cop(&self, t_amb_k: f64) -> f64 {
        if t_amb_k < self.resistive_below_k {
            return 1.0;
        }
        (self.cop_heating_at_7c - self.cop_heating_slope_per_k * (HEATING_RATING_K - t_amb_k)).max(self.cop_min)
    }

    /// Cooling COP at ambient `t_amb_k`.
    #[inline]
    pub fn cooling_cop(&self, t_amb_k: f64) -> f64 {
        (self.cop_cooling_at_35c - self.cop_cooling_slope_per_k * (t_amb_k - COOLING_RATING_K)).max(self.cop_min)
    }
}

/// The cabin conditioned by a heat pump.
#[derive(Debug, Clone)]
pub struct HeatPump {
    info: ModelInfo,
    cabin: Cabin,
    hp: HeatPumpParams,
}

impl HeatPump {
    /// `cabin`'s fixed COPs are not used.
    pub fn new(cabin: CabinParams, hp: HeatPumpParams) -> Self {
        let info = ModelInfo {
            name: "heat_pump".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            description: "Lumped cabin (as cabin_load) with a heat pump whose COPs fall linearly as the ambient gets colder (heating) or hotter (cooling), and a resistive heater below a cut-off"
                .into(),
            channels: vec![ChannelSpec::new("cop", "1")],
            kind: "native".into(),
            ..ModelInfo::default()
        };
        Self { info, cabin: Cabin::new(cabin), hp }
    }
}

impl HvacModel for HeatPump {
    fn info(&self) -> &ModelInfo {
        &self.info
    }

    fn step(&mut self, x: &HvacInput, channels: &mut [f64]) -> Result<HvacOutput, SlotError> {
        let c = self.cabin.condition(x);
        let q = c.q_hvac_w;
        let cop = if q > 0.0 {
            self.hp.heating_cop(x.ambient_temp_k)
        } else if q < 0.0 {
            self.hp.cooling_cop(x.ambient_temp_k)
        } else {
            0.0
        };
        if let [slot] = channels {
            *slot = cop;
        }
        let electrical_power_w = if cop > 0.0 { q.abs() / cop } else { 0.0 };
        Ok(HvacOutput { electrical_power_w, thermal_power_w: q, cabin_temp_k: c.cabin_temp_k })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hvac::CabinLoad;

    fn cabin() -> CabinParams {
        CabinParams { rated_power_w: 5000.0, ..crate::hvac::test_cabin() }
    }

    fn hp() -> HeatPumpParams {
        HeatPumpParams { cop_heating_at_7c: 3.0, cop_heating_slope_per_k: 0.07, cop_cooling_at_35c: 2.5, cop_cooling_slope_per_k: 0.05, cop_min: 1.2, resistive_below_k: -20.0 + ZERO_C_K }
    }

    fn c(t: f64) -> f64 {
        t + ZERO_C_K
    }

    #[test]
    fn cop_lines_at_given_ambients() {
        let h = hp();
        let close = |a: f64, b: f64| (a - b).abs() < 1e-9;
        assert!(close(h.heating_cop(c(7.0)), 3.0));
        assert!(close(h.heating_cop(c(-7.0)), 3.0 - 0.07 * 14.0)); // 2.02
        assert!(close(h.heating_cop(c(17.0)), 3.7));
        // 3.0 − 0.07·27 = 1.11 is under the floor at −20 °C.
        assert!(close(h.heating_cop(c(-20.0)), 1.2));
        // Below the cut-off: the resistive heater.
        assert_eq!(h.heating_cop(c(-20.01)), 1.0);
        assert!(close(h.cooling_cop(c(35.0)), 2.5));
        assert!(close(h.cooling_cop(c(25.0)), 3.0));
        assert!(close(h.cooling_cop(c(45.0)), 2.0));
        assert!(close(h.cooling_cop(c(80.0)), 1.2));
    }

    #[test]
    fn steady_state_draws_the_loss_over_the_cop() {
        for (ambient_c, sun, want_cop) in [(-7.0, 0.0, 2.02), (0.0, 0.0, 2.51), (35.0, 800.0, 2.5)] {
            let mut m = HeatPump::new(cabin(), hp());
            let mut x = HvacInput { dt_s: 2.0, ambient_temp_k: c(ambient_c), cabin_temp_k: c(ambient_c), vehicle_speed_ms: 15.0, solar_irradiance_wm2: sun, occupants: 1, setpoint_k: c(22.0) };
            let mut ch = [0.0];
            let mut last = HvacOutput::default();
            for _ in 0..20_000 {
                last = m.step(&x, &mut ch).unwrap();
                x.cabin_temp_k = last.cabin_temp_k;
            }
            assert!((x.cabin_temp_k - c(22.0)).abs() < 1e-6, "{ambient_c}: {}", x.cabin_temp_k);
            let load_w = -m.cabin.passive_w(&x);
            assert!((last.thermal_power_w - load_w).abs() < 1e-3, "{ambient_c}");
            assert!((ch[0] - want_cop).abs() < 1e-9, "{ambient_c}: {}", ch[0]);
            assert!((last.electrical_power_w - load_w.abs() / want_cop).abs() < 1e-3, "{ambient_c}");
        }
    }

    #[test]
    fn flat_lines_price_heat_as_cabin_load_does_to_the_bit() {
        // Zero slopes, COPs equal to cabin_load's, no cut-off in range:
        // the same cabin, the same heat, the same electrical power.
        let flat = HeatPumpParams { cop_heating_at_7c: 2.0, cop_heating_slope_per_k: 0.0, cop_cooling_at_35c: 2.5, cop_cooling_slope_per_k: 0.0, cop_min: 1.0, resistive_below_k: 0.0 };
        let (mut a, mut b) = (HeatPump::new(cabin(), flat), CabinLoad::new(cabin()));
        for ambient_c in [-15.0, 5.0, 22.0, 38.0] {
            let mut x = HvacInput { dt_s: 2.0, ambient_temp_k: c(ambient_c), cabin_temp_k: c(ambient_c), vehicle_speed_ms: 10.0, solar_irradiance_wm2: 300.0, occupants: 2, setpoint_k: c(22.0) };
            for _ in 0..500 {
                let (oa, ob) = (a.step(&x, &mut [0.0]).unwrap(), b.step(&x, &mut []).unwrap());
                assert_eq!(oa, ob, "{ambient_c}");
                x.cabin_temp_k = oa.cabin_temp_k;
            }
        }
    }

    #[test]
    fn off_draws_nothing_and_reports_cop_zero() {
        let mut m = HeatPump::new(cabin(), hp());
        // At the set-point with gains that exactly cancel nothing: 22 °C out, no sun, nobody.
        let x = HvacInput { dt_s: 2.0, ambient_temp_k: c(22.0), cabin_temp_k: c(22.0), vehicle_speed_ms: 0.0, solar_irradiance_wm2: 0.0, occupants: 0, setpoint_k: c(22.0) };
        let mut ch = [9.0];
        let o = m.step(&x, &mut ch).unwrap();
        assert_eq!((o.electrical_power_w, o.thermal_power_w, ch[0]), (0.0, 0.0, 0.0));
    }
}
