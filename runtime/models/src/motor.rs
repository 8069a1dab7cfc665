//! Traction motor: a torque-speed envelope (constant torque up to the base
//! speed, constant power above it; separate generating limits), a scalar
//! efficiency model or a bilinear efficiency map, and the inverter.

use vehron_core::lanes::Real;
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
pub struct MotorOut<T = f64> {
    /// Delivered torque after the envelope clamp (+ motoring).
    pub torque_nm: T,
    pub speed_rads: T,
    pub torque_limit_nm: T,
    pub efficiency: T,
    /// Shaft power, W (negative when generating).
    pub mech_power_w: T,
    /// DC power drawn through the inverter while motoring, W (>= 0).
    pub dc_power_w: T,
    pub motor_loss_w: T,
    pub inverter_loss_w: T,
    /// Shaft power asked for but beyond the envelope, W (>= 0).
    pub short_mech_power_w: T,
}

impl MotorParams {
    /// Corner speed: the configured one, or P/T, never above max speed.
    pub fn derive_base_speed(peak_power_w: f64, peak_torque_nm: f64, max_speed_rads: f64, base_speed_rads: Option<f64>) -> f64 {
        match base_speed_rads {
            Some(w) => w.min(max_speed_rads),
            None => (peak_power_w / peak_torque_nm.max(1e-9)).clamp(1e-9, max_speed_rads),
        }
    }

    /// The analytical motor's numbers (no map), for [`MotorCore`]'s
    /// generic step: copied field by field, so free once inlined.
    #[inline(always)]
    pub fn core(&self) -> MotorCore {
        MotorCore {
            peak_power_w: self.peak_power_w,
            peak_torque_nm: self.peak_torque_nm,
            max_speed_rads: self.max_speed_rads,
            base_speed_rads: self.base_speed_rads,
            regen_power_w: self.regen_power_w,
            regen_torque_nm: self.regen_torque_nm,
            base_efficiency: self.base_efficiency,
            min_efficiency: self.min_efficiency,
            max_efficiency: self.max_efficiency,
            regen_efficiency: self.regen_efficiency.unwrap_or(0.0),
            regen_efficiency_set: self.regen_efficiency.is_some(),
            inverter_efficiency: self.inverter_efficiency,
        }
    }

    /// Torque limit at speed `w` for motoring or generating.
    #[inline]
    pub fn torque_limit_nm(&self, w: f64, generating: bool) -> f64 {
        self.core().torque_limit_nm(w, generating)
    }

    /// Analytical efficiency: η_base − 0.06 (1 − λ_T) − 0.03 λ_ω, clipped.
    #[inline]
    pub fn analytical_efficiency(&self, torque_nm: f64, w: f64) -> f64 {
        self.core().analytical_efficiency(torque_nm, w)
    }

    #[inline(always)]
    pub fn step(&self, torque_req_nm: f64, speed_rads: f64) -> MotorOut {
        let core = self.core();
        match &self.map {
            Some(m) => core.step_with(torque_req_nm, speed_rads, |t, w| m.lookup(w, t).clamp(self.min_efficiency, self.max_efficiency)),
            None => core.step_with(torque_req_nm, speed_rads, |t, w| core.analytical_efficiency(t, w)),
        }
    }
}

/// The motor's numbers without its efficiency map, for one case (`f64`)
/// or lanes of cases ([`Real`]): the envelope, the analytical efficiency
/// and the inverter, each branch a per-lane select.
#[derive(Clone, Copy)]
pub struct MotorCore<T: Real = f64> {
    pub peak_power_w: T,
    pub peak_torque_nm: T,
    pub max_speed_rads: T,
    pub base_speed_rads: T,
    pub regen_power_w: T,
    pub regen_torque_nm: T,
    pub base_efficiency: T,
    pub min_efficiency: T,
    pub max_efficiency: T,
    /// Replaces the efficiency while generating where `regen_efficiency_set`.
    pub regen_efficiency: T,
    pub regen_efficiency_set: T::Mask,
    pub inverter_efficiency: T,
}

impl<T: Real> MotorCore<T> {
    /// Torque limit at speed `w` for motoring or generating.
    #[inline(always)]
    pub fn torque_limit_nm(&self, w: T, generating: T::Mask) -> T {
        let t = T::select(generating, self.regen_torque_nm, self.peak_torque_nm);
        let p = T::select(generating, self.regen_power_w, self.peak_power_w);
        T::pick(w.le(self.base_speed_rads), || t, || t.min(p / w))
    }

    /// Analytical efficiency: η_base − 0.06 (1 − λ_T) − 0.03 λ_ω, clipped.
    #[inline(always)]
    pub fn analytical_efficiency(&self, torque_nm: T, w: T) -> T {
        let one = T::splat(1.0);
        let lt = (torque_nm.abs() / self.peak_torque_nm).min(one);
        let lw = (w / self.max_speed_rads).min(one);
        (self.base_efficiency - T::splat(0.06) * (one - lt) - T::splat(0.03) * lw).clamp(self.min_efficiency, self.max_efficiency)
    }

    /// One step with the efficiency `eta_at(torque, speed)` of the
    /// delivered operating point (the analytical one, or a map's).
    #[inline(always)]
    pub fn step_with(&self, torque_req_nm: T, speed_rads: T, eta_at: impl FnOnce(T, T) -> T) -> MotorOut<T> {
        let zero = T::splat(0.0);
        let w = speed_rads.clamp(zero, self.max_speed_rads);
        let generating = torque_req_nm.lt(zero);
        let limit = self.torque_limit_nm(w, generating);
        let t = T::select(generating, torque_req_nm.max(-limit), torque_req_nm.min(limit));
        let p_mech = t * w;
        let eta = T::select(generating & self.regen_efficiency_set, self.regen_efficiency, eta_at(t, w));
        let short = T::select(generating, zero, (torque_req_nm - t) * w);
        let motoring = p_mech.gt(zero);
        let out = |dc_power_w, motor_loss_w, inverter_loss_w| MotorOut {
            torque_nm: t,
            speed_rads: w,
            torque_limit_nm: limit,
            efficiency: eta,
            mech_power_w: p_mech,
            dc_power_w,
            motor_loss_w,
            inverter_loss_w,
            short_mech_power_w: short,
        };
        if let Some(motoring) = T::one_truth(motoring) {
            // One case: only the branch taken is computed, as it always was.
            return if motoring {
                let p_elec = p_mech / eta;
                let p_dc = p_elec / self.inverter_efficiency;
                out(p_dc, p_elec - p_mech, p_dc - p_elec)
            } else {
                out(zero, -p_mech * (T::splat(1.0) - eta), zero)
            };
        }
        let p_elec = p_mech / eta;
        let p_dc = p_elec / self.inverter_efficiency;
        out(T::select(motoring, p_dc, zero), T::select(motoring, p_elec - p_mech, -p_mech * (T::splat(1.0) - eta)), T::select(motoring, p_dc - p_elec, zero))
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
