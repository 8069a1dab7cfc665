//! AC charger (`ac_basic`): while plugged in, asks for constant battery-
//! side power (AC limit × efficiency), optionally capped by a current
//! limit; at the target voltage it tapers the current from a resistance-
//! based OCV estimate (constant voltage) and stops below the termination
//! current. Outside the battery temperature band it faults to 0 W.

use vehron_core::ChargeState;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChargerParams {
    pub start_s: f64,
    pub end_s: f64,
    pub ac_power_limit_w: f64,
    pub efficiency: f64,
    pub target_soc: f64,
    pub target_voltage_v: f64,
    pub termination_current_a: f64,
    pub max_charge_current_a: Option<f64>,
    pub temp_min_k: Option<f64>,
    pub temp_max_k: Option<f64>,
    pub cv_enabled: bool,
    pub resistance_ohm: f64,
    pub nominal_voltage_v: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ChargerOut {
    pub plugged_in: bool,
    pub state: ChargeState,
    /// Battery-side power offered, W (>= 0).
    pub battery_w: f64,
    /// Drawn from the grid, W (>= 0).
    pub grid_w: f64,
}

impl ChargerParams {
    /// `t_s` is the time at the start of the step; `v`, `i` the battery's
    /// last terminal voltage and current (+ discharge).
    #[inline]
    pub fn step(&self, t_s: f64, soc: f64, v_batt_v: f64, i_batt_a: f64, t_batt_k: f64) -> ChargerOut {
        if !(self.end_s > self.start_s && t_s >= self.start_s && t_s <= self.end_s) {
            return ChargerOut::default();
        }
        let off = |state| ChargerOut { plugged_in: true, state, battery_w: 0.0, grid_w: 0.0 };
        if self.temp_min_k.is_some_and(|lo| t_batt_k < lo) || self.temp_max_k.is_some_and(|hi| t_batt_k > hi) {
            return off(ChargeState::Fault);
        }
        if soc >= self.target_soc {
            return off(ChargeState::Done);
        }
        let p_limit = self.ac_power_limit_w * self.efficiency;
        let v = if v_batt_v > 0.0 { v_batt_v } else { self.nominal_voltage_v };
        let mut p = p_limit;
        let mut state = ChargeState::AcCp;
        if self.cv_enabled && v >= self.target_voltage_v {
            state = ChargeState::AcCv;
            let ocv_est = (v + i_batt_a * self.resistance_ohm).max(1.0);
            let mut i_cv = ((self.target_voltage_v - ocv_est) / self.resistance_ohm.max(1e-9)).max(0.0);
            if let Some(imax) = self.max_charge_current_a {
                i_cv = i_cv.min(imax);
            }
            if i_cv <= self.termination_current_a {
                return off(ChargeState::Done);
            }
            p = (self.target_voltage_v * i_cv).min(p_limit);
        } else if let Some(imax) = self.max_charge_current_a {
            p = p.min(v * imax);
        }
        ChargerOut { plugged_in: true, state, battery_w: p, grid_w: p / self.efficiency }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ch() -> ChargerParams {
        ChargerParams {
            start_s: 10.0,
            end_s: 100.0,
            ac_power_limit_w: 7200.0,
            efficiency: 0.95,
            target_soc: 0.8,
            target_voltage_v: 378.0,
            termination_current_a: 5.0,
            max_charge_current_a: None,
            temp_min_k: Some(273.15),
            temp_max_k: Some(318.15),
            cv_enabled: true,
            resistance_ohm: 0.08,
            nominal_voltage_v: 360.0,
        }
    }

    #[test]
    fn window_cp_cv_done_and_fault() {
        let c = ch();
        assert!(!c.step(5.0, 0.5, 360.0, 0.0, 298.15).plugged_in);
        let cp = c.step(10.0, 0.5, 360.0, 0.0, 298.15);
        assert_eq!((cp.state, cp.battery_w), (ChargeState::AcCp, 6840.0));
        assert!((cp.grid_w - 7200.0).abs() < 1e-9);
        let cv = c.step(20.0, 0.5, 378.2, -10.0, 298.15);
        assert_eq!(cv.state, ChargeState::AcCv);
        assert!((cv.battery_w - 378.0 * (378.0 - (378.2 - 0.8)) / 0.08).abs() < 1e-6, "{}", cv.battery_w);
        assert_eq!(c.step(20.0, 0.5, 380.0, -1.0, 298.15).state, ChargeState::Done);
        assert_eq!(c.step(20.0, 0.85, 360.0, 0.0, 298.15).state, ChargeState::Done);
        assert_eq!(c.step(20.0, 0.5, 360.0, 0.0, 263.15).state, ChargeState::Fault);
    }
}
