//! The plug-in charger (`ac_basic` on the on-board AC charger, `dc_basic`
//! at a DC fast charger): one state machine per plug-in window.
//!
//! IDLE (unplugged) → CC (constant current/power: the AC limit × efficiency,
//! or the DC limit × efficiency × the SoC taper, capped by a current limit)
//! → CV once the terminal voltage reaches the CV voltage (the current that
//! holds it, from a resistance-based OCV estimate) → DONE at the target SoC
//! or below the termination current. CV holds until DONE: when the voltage
//! sags (aux drain, a stale battery window) the CV law itself asks more
//! current, capped at the CC power, so there is no CC↔CV chatter. DONE is
//! latched until unplug; like an EVSE top-up it restarts only when the SoC
//! has fallen [`RESTART_SOC_DROP`] below the target. Outside the battery
//! temperature band the charger faults to 0 W (not latched: it resumes in
//! CC when the pack is back in band).

use vehron_core::ChargeState;

/// A latched DONE restarts the charge when the SoC falls this far below
/// the target (a parked car's aux drain takes hours to get there).
pub const RESTART_SOC_DROP: f64 = 0.05;

/// Where the energy comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum Supply {
    /// The on-board AC charger: `power_limit_w` is its grid input.
    Ac,
    /// A DC fast charger: `power_limit_w` is the vehicle's inlet limit,
    /// scaled by the taper.
    Dc(DcTaper),
    /// A DC fast charger following a charging curve (inlet power by SoC).
    DcCurve(PowerCurve),
}

impl Supply {
    pub fn is_dc(&self) -> bool {
        !matches!(self, Supply::Ac)
    }
}

/// Inlet power by SoC: linear between points, flat beyond the ends. At
/// least two points, SoC strictly increasing (checked at load).
#[derive(Debug, Clone, PartialEq)]
pub struct PowerCurve {
    pub soc: Vec<f64>,
    pub power_w: Vec<f64>,
}

impl PowerCurve {
    pub fn at(&self, soc: f64) -> f64 {
        // The same clamped lookup as the tables' (vehron-core).
        let (i, f) = vehron_core::params::bracket(&self.soc, soc);
        let y = &self.power_w;
        y[i] + (y[i + 1] - y[i]) * f
    }
}

/// The DC power limit as a share of its nominal value, by SoC: 1 up to
/// `start_soc`, then linear down to `min_fraction` at SoC 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DcTaper {
    pub start_soc: f64,
    pub min_fraction: f64,
}

impl DcTaper {
    pub fn fraction(&self, soc: f64) -> f64 {
        if soc <= self.start_soc || self.start_soc >= 1.0 {
            return 1.0;
        }
        let x = ((soc - self.start_soc) / (1.0 - self.start_soc)).min(1.0);
        1.0 - (1.0 - self.min_fraction) * x
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct ChargerParams {
    pub start_s: f64,
    pub end_s: f64,
    pub supply: Supply,
    /// Input power limit, W (AC: grid side; DC: vehicle inlet; unused
    /// with a DC curve).
    pub power_limit_w: f64,
    /// Grid (or inlet) to battery.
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

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
enum Phase {
    #[default]
    Idle,
    Cc,
    Cv,
    Done,
    Fault,
}

/// A charger and its state over the run.
#[derive(Debug, Clone, PartialEq)]
pub struct Charger {
    pub params: ChargerParams,
    phase: Phase,
}

impl Charger {
    pub fn new(params: ChargerParams) -> Self {
        Self { params, phase: Phase::Idle }
    }

    /// One master step. `t_s` is the time at the start of the step; `v`,
    /// `i` the battery's last terminal voltage and current (+ discharge).
    #[inline]
    pub fn step(&mut self, t_s: f64, soc: f64, v_batt_v: f64, i_batt_a: f64, t_batt_k: f64) -> ChargerOut {
        let c = &self.params;
        if !(c.end_s > c.start_s && t_s >= c.start_s && t_s <= c.end_s) {
            self.phase = Phase::Idle;
            return ChargerOut::default();
        }
        let (nominal_v, efficiency) = (c.nominal_voltage_v, c.efficiency);
        self.phase = self.next_phase(soc, v_batt_v, t_batt_k);
        let v = if v_batt_v > 0.0 { v_batt_v } else { nominal_v };
        let p_cc = self.cc_power_w(soc, v);
        let p = match self.phase {
            Phase::Cc => p_cc,
            Phase::Cv => match self.cv_power_w(v, i_batt_a, p_cc) {
                Some(p) => p,
                None => {
                    self.phase = Phase::Done;
                    0.0
                }
            },
            _ => 0.0,
        };
        ChargerOut { plugged_in: true, state: self.state(), battery_w: p, grid_w: p / efficiency }
    }

    /// The transitions that need no power figure: plug-in, DONE (latched,
    /// top-up restart), FAULT (battery temperature band), CC → CV.
    fn next_phase(&self, soc: f64, v_batt_v: f64, t_batt_k: f64) -> Phase {
        let c = &self.params;
        if self.phase == Phase::Done && soc >= c.target_soc - RESTART_SOC_DROP {
            return Phase::Done;
        }
        if c.temp_min_k.is_some_and(|lo| t_batt_k < lo) || c.temp_max_k.is_some_and(|hi| t_batt_k > hi) {
            return Phase::Fault;
        }
        if soc >= c.target_soc {
            return Phase::Done;
        }
        match self.phase {
            Phase::Cv => Phase::Cv,
            _ if c.cv_enabled && v_batt_v >= c.target_voltage_v => Phase::Cv,
            _ => Phase::Cc,
        }
    }

    /// Battery-side power of the CC phase at SoC `soc` and voltage `v`, W.
    fn cc_power_w(&self, soc: f64, v: f64) -> f64 {
        let c = &self.params;
        let inlet_w = match &c.supply {
            Supply::Ac => c.power_limit_w,
            Supply::Dc(t) => c.power_limit_w * t.fraction(soc),
            Supply::DcCurve(curve) => curve.at(soc),
        };
        let p = inlet_w * c.efficiency;
        c.max_charge_current_a.map_or(p, |imax| p.min(v * imax))
    }

    /// Battery-side power that holds the CV voltage, at most `p_cc`; `None`
    /// once the current is down to the termination current.
    fn cv_power_w(&self, v: f64, i_batt_a: f64, p_cc: f64) -> Option<f64> {
        let c = &self.params;
        let ocv_est = (v + i_batt_a * c.resistance_ohm).max(1.0);
        let mut i_cv = ((c.target_voltage_v - ocv_est) / c.resistance_ohm.max(1e-9)).max(0.0);
        if let Some(imax) = c.max_charge_current_a {
            i_cv = i_cv.min(imax);
        }
        (i_cv > c.termination_current_a).then(|| (c.target_voltage_v * i_cv).min(p_cc))
    }

    fn state(&self) -> ChargeState {
        let dc = self.params.supply.is_dc();
        match self.phase {
            Phase::Idle => ChargeState::Idle,
            Phase::Cc if dc => ChargeState::DcCp,
            Phase::Cc => ChargeState::AcCp,
            Phase::Cv if dc => ChargeState::DcCv,
            Phase::Cv => ChargeState::AcCv,
            Phase::Done => ChargeState::Done,
            Phase::Fault => ChargeState::Fault,
        }
    }
}

/// Battery charge efficiency at a constant charging power: the share of the
/// terminal power a pack of open-circuit voltage `ocv_v` and resistance
/// `r_ohm` stores, OCV·I / (OCV·I + R·I²) with (OCV + R·I)·I = `p_w`.
pub fn battery_charge_efficiency(ocv_v: f64, r_ohm: f64, p_w: f64) -> f64 {
    if !(ocv_v > 0.0 && r_ohm > 0.0 && p_w > 0.0) {
        return 1.0;
    }
    let i = (-ocv_v + (ocv_v * ocv_v + 4.0 * r_ohm * p_w).sqrt()) / (2.0 * r_ohm);
    ocv_v / (ocv_v + r_ohm * i)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> ChargerParams {
        ChargerParams {
            start_s: 10.0,
            end_s: 100.0,
            supply: Supply::Ac,
            power_limit_w: 7200.0,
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
    fn window_cc_cv_done_and_fault() {
        let mut c = Charger::new(params());
        assert!(!c.step(5.0, 0.5, 360.0, 0.0, 298.15).plugged_in);
        let cp = c.step(10.0, 0.5, 360.0, 0.0, 298.15);
        assert_eq!((cp.state, cp.battery_w), (ChargeState::AcCp, 6840.0));
        assert!((cp.grid_w - 7200.0).abs() < 1e-9);
        let cv = c.step(20.0, 0.5, 378.2, -10.0, 298.15);
        assert_eq!(cv.state, ChargeState::AcCv);
        assert!((cv.battery_w - 378.0 * (378.0 - (378.2 - 0.8)) / 0.08).abs() < 1e-6, "{}", cv.battery_w);
        assert_eq!(c.step(20.0, 0.5, 380.0, -1.0, 298.15).state, ChargeState::Done);
        let mut c = Charger::new(params());
        assert_eq!(c.step(20.0, 0.5, 360.0, 0.0, 263.15).state, ChargeState::Fault);
        assert_eq!(c.step(21.0, 0.5, 360.0, 0.0, 298.15).state, ChargeState::AcCp, "a fault clears in band");
    }

    #[test]
    fn cv_holds_when_the_voltage_sags_and_asks_at_most_the_cc_power() {
        let mut c = Charger::new(params());
        assert_eq!(c.step(20.0, 0.7, 378.5, -15.0, 298.15).state, ChargeState::AcCv);
        // The voltage fell back below the CV voltage: still CV, at the CC cap.
        let o = c.step(21.0, 0.7, 370.0, 0.0, 298.15);
        assert_eq!((o.state, o.battery_w), (ChargeState::AcCv, 6840.0));
    }

    #[test]
    fn done_is_latched_until_unplug_or_a_top_up_drop() {
        let mut c = Charger::new(params());
        assert_eq!(c.step(20.0, 0.8, 360.0, 0.0, 298.15).state, ChargeState::Done);
        let held = c.step(21.0, 0.8 - RESTART_SOC_DROP + 1e-6, 360.0, 0.0, 400.0);
        assert_eq!((held.state, held.battery_w), (ChargeState::Done, 0.0), "held even out of the temperature band");
        assert_eq!(c.step(22.0, 0.8 - RESTART_SOC_DROP - 1e-6, 360.0, 0.0, 298.15).state, ChargeState::AcCp);
        c.step(23.0, 0.9, 360.0, 0.0, 298.15);
        assert_eq!(c.step(200.0, 0.5, 360.0, 0.0, 298.15).state, ChargeState::Idle);
        c.params.end_s = 300.0;
        assert_eq!(c.step(250.0, 0.5, 360.0, 0.0, 298.15).state, ChargeState::AcCp, "a new window starts afresh");
    }

    #[test]
    fn dc_power_follows_the_taper() {
        let mut p = params();
        p.supply = Supply::Dc(DcTaper { start_soc: 0.8, min_fraction: 0.15 });
        p.power_limit_w = 100e3;
        p.target_soc = 1.0;
        p.cv_enabled = false;
        let mut c = Charger::new(p);
        let o = c.step(20.0, 0.5, 360.0, 0.0, 298.15);
        assert_eq!((o.state, o.battery_w), (ChargeState::DcCp, 95e3));
        let o = c.step(21.0, 0.9, 360.0, 0.0, 298.15);
        assert!((o.battery_w - 95e3 * (1.0 - 0.85 * 0.5)).abs() < 1e-6, "{}", o.battery_w);
        let t = DcTaper { start_soc: 0.8, min_fraction: 0.15 };
        assert_eq!(t.fraction(0.8), 1.0);
        assert!((t.fraction(1.0) - 0.15).abs() < 1e-12 && t.fraction(1.5) == t.fraction(1.0));
    }

    #[test]
    fn dc_curve_is_linear_between_points_and_flat_beyond() {
        let curve = PowerCurve { soc: vec![0.1, 0.5, 0.9], power_w: vec![150e3, 100e3, 20e3] };
        assert_eq!((curve.at(0.0), curve.at(0.3), curve.at(0.5), curve.at(0.9), curve.at(1.0)), (150e3, 125e3, 100e3, 20e3, 20e3));
        assert!((curve.at(0.7) - 60e3).abs() < 1e-6);
        let mut p = params();
        p.supply = Supply::DcCurve(curve);
        let o = Charger::new(p).step(20.0, 0.3, 360.0, 0.0, 298.15);
        assert_eq!((o.state, o.battery_w, o.grid_w), (ChargeState::DcCp, 125e3 * 0.95, 125e3));
    }

    #[test]
    fn battery_charge_efficiency_closes_the_power() {
        let (ocv, r, p) = (697.0, 0.1, 6840.0);
        let eta = battery_charge_efficiency(ocv, r, p);
        let i = p * eta / ocv;
        assert!(((ocv + r * i) * i - p).abs() < 1e-9);
        assert_eq!(battery_charge_efficiency(697.0, 0.1, 0.0), 1.0);
    }
}
