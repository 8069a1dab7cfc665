//! Fixed-ratio reducer. Speeds use the step's mean vehicle speed, the same
//! one the wheel power uses, so shaft power and wheel power agree.
//! Generic over [`Real`], so one case (`f64`) or lanes of cases use it.

use vehron_core::lanes::Real;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reducer<T = f64> {
    pub ratio: T,
    pub efficiency: T,
    pub wheel_radius_m: T,
}

impl<T: Real> Reducer<T> {
    #[inline(always)]
    pub fn motor_speed_rads(&self, v_ms: T) -> T {
        v_ms / self.wheel_radius_m * self.ratio
    }

    /// Motor torque for a wheel force: losses add to traction and reduce
    /// what braking returns to the shaft.
    #[inline(always)]
    pub fn motor_torque_nm(&self, wheel_force_n: T) -> T {
        let wheel_torque = wheel_force_n * self.wheel_radius_m;
        T::pick(wheel_torque.ge(T::splat(0.0)), || wheel_torque / (self.ratio * self.efficiency), || wheel_torque * self.efficiency / self.ratio)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shaft_power_is_wheel_power_over_efficiency() {
        let r = Reducer { ratio: 9.8325, efficiency: 0.96, wheel_radius_m: 0.316 };
        let (f, v) = (600.0, 27.0);
        let p_shaft = r.motor_torque_nm(f) * r.motor_speed_rads(v);
        assert!((p_shaft - f * v / 0.96).abs() < 1e-9);
        let p_brake = r.motor_torque_nm(-f) * r.motor_speed_rads(v);
        assert!((p_brake + f * v * 0.96).abs() < 1e-9);
    }
}
