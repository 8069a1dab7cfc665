//! Traction motor: a torque-speed envelope (constant torque up to the base
//! speed, constant power above it; separate generating limits), a scalar
//! efficiency model or a bilinear efficiency map, and the inverter.

use vehron_core::params::{bracket, grid_at};

/// Envelope and efficiency parameters, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct MotorParams {
    pub peak_power_w: f64,
    pub peak_torque_nm: f64,
    pub max_speed_rads: f64,
    pub base_speed_rads: f64,
    pub regen_power_w: f64,
    pub regen_torque_nm: f64,
    pub base_efficiency: f64,
    pub min_efficiency: f64,
    pub max_efficiency: f64,
    /// Replaces the efficiency formula while generating, when set.
    pub regen_efficiency: Option<f64>,
    pub inverter_efficiency: f64,
    pub map: Option<EfficiencyMap>,
}

/// Efficiency on a speed × torque grid, row-major by speed.
#[derive(Debug, Clone, PartialEq)]
pub struct EfficiencyMap {
    pub speeds_rads: Vec<f64>,
    pub torques_nm: Vec<f64>,
    pub efficiency: Vec<f64>,
}

/// What the motor and inverter do in one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MotorOut {
    /// Delivered torque after the envelope clamp (+ motoring).
    pub torque_nm: f64,
    pub speed_rads: f64,
    pub torque_limit_nm: f64,
    pub efficiency: f64,
    /// Shaft power, W (negative when generating).
    pub mech_power_w: f64,
    /// DC power drawn through the inverter while motoring, W (>= 0).
    pub dc_power_w: f64,
    pub motor_loss_w: f64,
    pub inverter_loss_w: f64,
    /// Shaft power asked for but beyond the envelope, W (>= 0).
    pub short_mech_power_w: f64,
}

impl MotorParams {
    /// Corner speed: the configured one, or P/T, never above max speed.
    pub fn derive_base_speed(peak_power_w: f64, peak_torque_nm: f64, max_speed_rads: f64, base_speed_rads: Option<f64>) -> f64 {
        match base_speed_rads {
            Some(w) => w.min(max_speed_rads),
            None => (peak_power_w / peak_torque_nm.max(1e-9)).clamp(1e-9, max_speed_rads),
        }
    }

    /// Torque limit at speed `w` for motoring or generating.
    #[inline]
    pub fn torque_limit_nm(&self, w: f64, generating: bool) -> f64 {
        let (t, p) = if generating { (self.regen_torque_nm, self.regen_power_w) } else { (self.peak_torque_nm, self.peak_power_w) };
        if w <= self.base_speed_rads {
            t
        } else {
            t.min(p / w)
        }
    }

    /// Analytical efficiency: η_base − 0.06 (1 − λ_T) − 0.03 λ_ω, clipped.
    #[inline]
    pub fn analytical_efficiency(&self, torque_nm: f64, w: f64) -> f64 {
        let lt = (torque_nm.abs() / self.peak_torque_nm).min(1.0);
        let lw = (w / self.max_speed_rads).min(1.0);
        (self.base_efficiency - 0.06 * (1.0 - lt) - 0.03 * lw).clamp(self.min_efficiency, self.max_efficiency)
    }

    #[inline(always)]
    pub fn step(&self, torque_req_nm: f64, speed_rads: f64) -> MotorOut {
        let w = speed_rads.clamp(0.0, self.max_speed_rads);
        let generating = torque_req_nm < 0.0;
        let limit = self.torque_limit_nm(w, generating);
        let t = if generating { torque_req_nm.max(-limit) } else { torque_req_nm.min(limit) };
        let p_mech = t * w;
        let mut eta = match &self.map {
            Some(m) => m.lookup(w, t).clamp(self.min_efficiency, self.max_efficiency),
            None => self.analytical_efficiency(t, w),
        };
        if generating {
            if let Some(e) = self.regen_efficiency {
                eta = e;
            }
        }
        let short = if generating { 0.0 } else { (torque_req_nm - t) * w };
        if p_mech > 0.0 {
            let p_elec = p_mech / eta;
            let p_dc = p_elec / self.inverter_efficiency;
            MotorOut {
                torque_nm: t,
                speed_rads: w,
                torque_limit_nm: limit,
                efficiency: eta,
                mech_power_w: p_mech,
                dc_power_w: p_dc,
                motor_loss_w: p_elec - p_mech,
                inverter_loss_w: p_dc - p_elec,
                short_mech_power_w: short,
            }
        } else {
            MotorOut {
                torque_nm: t,
                speed_rads: w,
                torque_limit_nm: limit,
                efficiency: eta,
                mech_power_w: p_mech,
                dc_power_w: 0.0,
                motor_loss_w: -p_mech * (1.0 - eta),
                inverter_loss_w: 0.0,
                short_mech_power_w: short,
            }
        }
    }
}

impl EfficiencyMap {
    /// Bilinear interpolation, clamped to the grid's edges. Torque is
    /// looked up by magnitude unless the map itself has negative torques.
    #[inline]
    pub fn lookup(&self, speed_rads: f64, torque_nm: f64) -> f64 {
        let t = if self.torques_nm[0] >= 0.0 { torque_nm.abs() } else { torque_nm };
        grid_at(&self.efficiency, self.torques_nm.len(), bracket(&self.speeds_rads, speed_rads), bracket(&self.torques_nm, t))
    }
}

/// A 160 kW, 320 N·m, 14 000 rpm motor that unit tests across the crate
/// start from (struct update syntax changes what a test needs).
#[cfg(test)]
pub(crate) fn test_motor() -> MotorParams {
    let max = 14_000.0 * vehron_core::RPM_TO_RADS;
    MotorParams {
        peak_power_w: 160e3,
        peak_torque_nm: 320.0,
        max_speed_rads: max,
        base_speed_rads: MotorParams::derive_base_speed(160e3, 320.0, max, None),
        regen_power_w: 160e3,
        regen_torque_nm: 320.0,
        base_efficiency: 0.93,
        min_efficiency: 0.7,
        max_efficiency: 0.98,
        regen_efficiency: None,
        inverter_efficiency: 0.97,
        map: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sedan() -> MotorParams {
        super::test_motor()
    }

    #[test]
    fn envelope_corners() {
        let m = sedan();
        assert_eq!(m.base_speed_rads, 500.0);
        assert_eq!(m.torque_limit_nm(100.0, false), 320.0);
        assert_eq!(m.torque_limit_nm(500.0, false), 320.0);
        assert_eq!(m.torque_limit_nm(1000.0, false), 160.0);
        let out = m.step(400.0, 1000.0);
        assert_eq!(out.torque_nm, 160.0);
        assert!((out.short_mech_power_w - 240.0 * 1000.0).abs() < 1e-9);
        assert_eq!(m.step(-400.0, 100.0).torque_nm, -320.0);
        // beyond max speed the shaft is held at max speed
        assert_eq!(m.step(10.0, 2000.0).speed_rads, m.max_speed_rads);
    }

    #[test]
    fn vehron_sedan_check_values() {
        // VEHRON 0.2.2 sedan at 100 km/h: T = 17.046 N·m, ω = 864.32 rad/s,
        // η = 0.85551, DC drive power 17 754.45 W.
        let m = sedan();
        let out = m.step(17.04628, 864.31962);
        assert!((out.efficiency - 0.85551).abs() < 5e-6, "{}", out.efficiency);
        assert!((out.dc_power_w - 17_754.45).abs() < 0.05, "{}", out.dc_power_w);
    }

    #[test]
    fn bilinear_map_is_exact_on_planes_and_clamps_outside() {
        // e = 0.7 + 1e-4·ω + 2e-4·T is bilinear, so interpolation is exact.
        let speeds = vec![0.0, 100.0, 300.0];
        let torques = vec![0.0, 50.0, 200.0];
        let efficiency = speeds.iter().flat_map(|s| torques.iter().map(move |t| 0.7 + 1e-4 * s + 2e-4 * t)).collect();
        let map = EfficiencyMap { speeds_rads: speeds, torques_nm: torques, efficiency };
        assert!((map.lookup(150.0, 120.0) - (0.7 + 0.015 + 0.024)).abs() < 1e-12);
        assert!((map.lookup(150.0, -120.0) - (0.7 + 0.015 + 0.024)).abs() < 1e-12);
        assert!((map.lookup(1000.0, 1000.0) - (0.7 + 0.03 + 0.04)).abs() < 1e-12);
    }
}
