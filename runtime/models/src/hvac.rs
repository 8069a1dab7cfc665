//! Lumped cabin with an HVAC system (`cabin_load`). Passive gains
//! (envelope, solar, ventilation, occupants) act on one thermal mass; the
//! controller asks for the heat that makes the cabin relax to the
//! set-point with time constant τ, clipped to the rated thermal power.
//! Heating is allowed below `set-point + band`, cooling above
//! `set-point − band` (both inside the band), so the cabin never drifts
//! past the set-point the way VEHRON's one-sided branches let it.
//!
//! [`Cabin`] is that cabin and controller; `cabin_load` prices its heat
//! at fixed COPs, the heat pump ([`crate::heat_pump`]) at COPs that follow
//! the ambient temperature.

use vehron_core::{HvacInput, HvacModel, HvacOutput, ModelInfo, SlotError, CP_AIR_JKGK, RHO_AIR_KGM3};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CabinParams {
    pub rated_power_w: f64,
    pub cabin_volume_m3: f64,
    pub cop_cooling: f64,
    pub cop_heating: f64,
    pub interior_thermal_mass_jk: f64,
    pub body_ua_wk: f64,
    pub speed_ua_per_ms_wk: f64,
    pub glazed_area_m2: f64,
    pub solar_transmittance: f64,
    pub fresh_air_ach: f64,
    pub occupant_sensible_w: f64,
    pub control_tau_s: f64,
    pub deadband_k: f64,
}

impl CabinParams {
    /// Heat capacity of air plus interior, J/K.
    pub fn heat_capacity_jk(&self) -> f64 {
        (RHO_AIR_KGM3 * self.cabin_volume_m3 * CP_AIR_JKGK + self.interior_thermal_mass_jk).max(1.0)
    }

    /// Time constant of the cabin left to itself at `speed_ms`: heat
    /// capacity over envelope plus ventilation conductance, s. The cabin
    /// update is explicit over the HVAC window, so that window must stay
    /// below this (when heating or cooling is off or saturated) and below
    /// the control time constant (when the controller is in charge), or
    /// the cabin overshoots and, past twice the constant, diverges.
    pub fn passive_tau_s(&self, speed_ms: f64) -> f64 {
        let ua = self.body_ua_wk + self.speed_ua_per_ms_wk * speed_ms.max(0.0);
        let vent = RHO_AIR_KGM3 * self.cabin_volume_m3 * self.fresh_air_ach / 3600.0 * CP_AIR_JKGK;
        self.heat_capacity_jk() / (ua + vent)
    }

    /// The control time constant the update uses (at least 1 s).
    pub fn effective_control_tau_s(&self) -> f64 {
        self.control_tau_s.max(1.0)
    }
}

/// The lumped cabin and its controller, shared by the native HVAC models:
/// what heat the HVAC must add this window and where the cabin ends up.
/// The models differ only in what that heat costs electrically.
#[derive(Debug, Clone, Copy)]
pub struct Cabin {
    pub p: CabinParams,
    /// Heat capacity of air plus interior, J/K.
    c_jk: f64,
}

/// One window of the cabin under control.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conditioned {
    /// Heat the HVAC adds to the cabin, W (+ heating, − cooling).
    pub q_hvac_w: f64,
    /// Cabin temperature at the end of the window, K.
    pub cabin_temp_k: f64,
}

impl Cabin {
    pub fn new(p: CabinParams) -> Self {
        Self { p, c_jk: p.heat_capacity_jk() }
    }

    /// Passive heat flow into the cabin, W.
    pub fn passive_w(&self, x: &HvacInput) -> f64 {
        let p = &self.p;
        let dt_air = x.ambient_temp_k - x.cabin_temp_k;
        let ua = p.body_ua_wk + p.speed_ua_per_ms_wk * x.vehicle_speed_ms.max(0.0);
        let m_dot = RHO_AIR_KGM3 * p.cabin_volume_m3 * p.fresh_air_ach / 3600.0;
        ua * dt_air + x.solar_irradiance_wm2 * p.glazed_area_m2 * p.solar_transmittance + m_dot * CP_AIR_JKGK * dt_air + f64::from(x.occupants) * p.occupant_sensible_w
    }

    /// The controller's heat, clipped to the rated power and the band,
    /// and the explicit cabin update over the window.
    pub fn condition(&self, x: &HvacInput) -> Conditioned {
        let p = &self.p;
        let q_pass = self.passive_w(x);
        let q_ctl = self.c_jk * (x.setpoint_k - x.cabin_temp_k) / p.effective_control_tau_s();
        let want = q_ctl - q_pass;
        let heat_ok = x.cabin_temp_k <= x.setpoint_k + p.deadband_k;
        let cool_ok = x.cabin_temp_k >= x.setpoint_k - p.deadband_k;
        let q_hvac = if want > 0.0 && heat_ok {
            want.min(p.rated_power_w)
        } else if want < 0.0 && cool_ok {
            want.max(-p.rated_power_w)
        } else {
            0.0
        };
        Conditioned { q_hvac_w: q_hvac, cabin_temp_k: x.cabin_temp_k + (q_pass + q_hvac) * x.dt_s / self.c_jk }
    }
}

/// The cabin with heating and cooling at fixed COPs.
#[derive(Debug, Clone)]
pub struct CabinLoad {
    info: ModelInfo,
    cabin: Cabin,
}

impl CabinLoad {
    pub fn new(p: CabinParams) -> Self {
        let info = ModelInfo {
            name: "cabin_load".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            description: "Lumped cabin with heating and cooling at fixed COPs".into(),
            kind: "native".into(),
            ..ModelInfo::default()
        };
        Self { info, cabin: Cabin::new(p) }
    }

    /// Passive heat flow into the cabin, W.
    pub fn passive_w(&self, x: &HvacInput) -> f64 {
        self.cabin.passive_w(x)
    }
}

impl HvacModel for CabinLoad {
    fn info(&self) -> &ModelInfo {
        &self.info
    }

    fn step(&mut self, x: &HvacInput, _channels: &mut [f64]) -> Result<HvacOutput, SlotError> {
        let p = &self.cabin.p;
        let c = self.cabin.condition(x);
        let q_hvac = c.q_hvac_w;
        let electrical = if q_hvac > 0.0 { q_hvac / p.cop_heating.max(0.1) } else { -q_hvac / p.cop_cooling.max(0.1) };
        Ok(HvacOutput { electrical_power_w: electrical, thermal_power_w: q_hvac, cabin_temp_k: c.cabin_temp_k })
    }
}

/// A sedan cabin (4.5 kW) that unit tests across the crate start from.
#[cfg(test)]
pub(crate) fn test_cabin() -> CabinParams {
    CabinParams {
        rated_power_w: 4500.0,
        cabin_volume_m3: 2.8,
        cop_cooling: 2.5,
        cop_heating: 2.0,
        interior_thermal_mass_jk: 75e3,
        body_ua_wk: 120.0,
        speed_ua_per_ms_wk: 3.0,
        glazed_area_m2: 2.2,
        solar_transmittance: 0.55,
        fresh_air_ach: 8.0,
        occupant_sensible_w: 75.0,
        control_tau_s: 240.0,
        deadband_k: 0.25,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sedan() -> CabinParams {
        super::test_cabin()
    }

    #[test]
    fn vehron_first_window_check_values() {
        // VEHRON sedan, 30 °C, 750 W/m², 2 occupants, 100 km/h, first step.
        let mut h = CabinLoad::new(sedan());
        assert!((h.cabin.c_jk - 78_447.09).abs() < 0.1, "{}", h.cabin.c_jk);
        let x = HvacInput { dt_s: 2.0, ambient_temp_k: 303.15, cabin_temp_k: 303.15, vehicle_speed_ms: 27.7778, solar_irradiance_wm2: 750.0, occupants: 2, setpoint_k: 295.15 };
        let o = h.step(&x, &mut []).unwrap();
        assert!((o.thermal_power_w + 3672.40).abs() < 0.01, "{}", o.thermal_power_w);
        assert!((o.electrical_power_w - 1468.962).abs() < 1e-3);
    }

    #[test]
    fn steady_state_holds_the_set_point() {
        let mut h = CabinLoad::new(sedan());
        let mut x = HvacInput { dt_s: 2.0, ambient_temp_k: 278.15, cabin_temp_k: 278.15, vehicle_speed_ms: 20.0, solar_irradiance_wm2: 0.0, occupants: 1, setpoint_k: 295.15 };
        let mut last = HvacOutput::default();
        for _ in 0..20_000 {
            last = h.step(&x, &mut []).unwrap();
            x.cabin_temp_k = last.cabin_temp_k;
        }
        assert!((x.cabin_temp_k - 295.15).abs() < 1e-6, "{}", x.cabin_temp_k);
        let loss = -h.passive_w(&x);
        assert!((last.thermal_power_w - loss).abs() < 1e-3);
        assert!((last.electrical_power_w - loss / 2.0).abs() < 1e-3);
    }

    #[test]
    fn passive_time_constant_bounds_the_explicit_update() {
        let mut p = sedan();
        // The sedan at 40 m/s: 78 kJ/K over (120 + 120 + 7.5) W/K, over five minutes.
        let tau = p.passive_tau_s(40.0);
        assert!((tau - 78_447.09 / (240.0 + 1.2 * 2.8 * 8.0 / 3600.0 * 1005.0)).abs() < 0.5, "{tau}");
        // A cabin with almost no heat capacity relaxes within a second; a
        // 2 s window past twice that runs away, switched off or saturated.
        p.interior_thermal_mass_jk = 1.0;
        p.cabin_volume_m3 = 0.01;
        p.rated_power_w = 1.0;
        let mut h = CabinLoad::new(p);
        assert!(p.passive_tau_s(0.0) < 1.0);
        let mut x = HvacInput { dt_s: 2.0, ambient_temp_k: 303.15, cabin_temp_k: 293.15, vehicle_speed_ms: 0.0, solar_irradiance_wm2: 0.0, occupants: 0, setpoint_k: 295.15 };
        for _ in 0..50 {
            x.cabin_temp_k = h.step(&x, &mut []).unwrap().cabin_temp_k;
        }
        assert!((x.cabin_temp_k - 303.15).abs() > 1e6, "{}", x.cabin_temp_k);
    }

    #[test]
    fn saturated_heating_is_pinned_at_rated_power() {
        let mut h = CabinLoad::new(sedan());
        let x = HvacInput { dt_s: 2.0, ambient_temp_k: 263.15, cabin_temp_k: 263.15, vehicle_speed_ms: 10.0, solar_irradiance_wm2: 0.0, occupants: 1, setpoint_k: 295.15 };
        let o = h.step(&x, &mut []).unwrap();
        assert_eq!(o.thermal_power_w, 4500.0);
        assert_eq!(o.electrical_power_w, 2250.0);
    }
}
