//! Thermal derating of the motoring envelope (opt-in by
//! `motor.continuous_power_kw`).
//!
//! A traction motor can deliver its peak envelope only while the winding
//! is cool; as it warms, the drive cuts the envelope back towards what it
//! can sustain indefinitely (the continuous rating). The law here is a
//! linear blend of the two envelopes in the winding temperature:
//!
//! ```text
//! f(T)    = clamp((T − T_start) / (T_end − T_start), 0, 1)
//! T_lim(ω) = (1 − f) · T_peak(ω) + f · T_cont(ω)
//! T_cont(ω) = min(T_c, P_c / ω)
//! ```
//!
//! `T_peak(ω)` is the motor's own peak envelope (constant torque to the
//! base speed, constant power above it), `T_c` and `P_c` the continuous
//! torque and power. Below `T_start` the envelope is the peak one, bit for
//! bit; above `T_end` it is the continuous one. Because `T_c ≤ T_pk` and
//! `P_c ≤ P_pk`, the continuous envelope never exceeds the peak one, so
//! the blend only ever lowers the limit as the winding warms.
//!
//! Only motoring is derated: the generating limit already sits at the
//! regen ceiling, well below the peak, and braking energy flows through
//! the regen blend.

/// The continuous rating and the temperatures between which the envelope
/// falls from peak to continuous, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorDerate {
    pub continuous_power_w: f64,
    pub continuous_torque_nm: f64,
    /// Winding temperature where the envelope starts to fall, K.
    pub start_k: f64,
    /// Winding temperature where it reaches the continuous one, K (> start).
    pub end_k: f64,
}

impl MotorDerate {
    /// How far the envelope has fallen towards continuous, 0..1.
    #[inline]
    pub fn fraction(&self, motor_temp_k: f64) -> f64 {
        ((motor_temp_k - self.start_k) / (self.end_k - self.start_k)).clamp(0.0, 1.0)
    }

    /// The continuous motoring envelope at shaft speed `w`, N·m.
    #[inline]
    pub fn continuous_limit_nm(&self, w: f64) -> f64 {
        if w > 0.0 {
            self.continuous_torque_nm.min(self.continuous_power_w / w)
        } else {
            self.continuous_torque_nm
        }
    }

    /// The derated motoring limit, given the peak limit at the same speed.
    /// Below the start temperature this is `peak_limit_nm` itself.
    #[inline]
    pub fn limit_nm(&self, peak_limit_nm: f64, w: f64, motor_temp_k: f64) -> f64 {
        let f = self.fraction(motor_temp_k);
        if f <= 0.0 {
            return peak_limit_nm;
        }
        (1.0 - f) * peak_limit_nm + f * self.continuous_limit_nm(w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motor::MotorParams;
    use vehron_core::ZERO_C_K;

    fn derate() -> MotorDerate {
        // 160 kW / 320 N·m peak, 80 kW / 200 N·m continuous, 120 → 160 °C.
        MotorDerate { continuous_power_w: 80e3, continuous_torque_nm: 200.0, start_k: 120.0 + ZERO_C_K, end_k: 160.0 + ZERO_C_K }
    }

    fn peak() -> MotorParams {
        MotorParams { regen_power_w: 72e3, regen_torque_nm: 250.0, ..crate::motor::test_motor() }
    }

    #[test]
    fn fraction_is_linear_between_the_two_temperatures() {
        let d = derate();
        for (c, f) in [(-40.0, 0.0), (120.0, 0.0), (130.0, 0.25), (140.0, 0.5), (150.0, 0.75), (160.0, 1.0), (400.0, 1.0)] {
            assert!((d.fraction(c + ZERO_C_K) - f).abs() < 1e-12, "{c} °C");
        }
    }

    #[test]
    fn envelope_at_each_temperature_in_closed_form() {
        let (d, m) = (derate(), peak());
        // Base speed 500 rad/s; continuous corner 80e3 / 200 = 400 rad/s.
        for w in [0.0, 100.0, 400.0, 500.0, 800.0, 1000.0, 1400.0] {
            let pk = m.torque_limit_nm(w, false);
            let cont = if w > 0.0 { (200.0_f64).min(80e3 / w) } else { 200.0 };
            // Cool: the peak envelope to the bit.
            assert_eq!(d.limit_nm(pk, w, 25.0 + ZERO_C_K).to_bits(), pk.to_bits());
            assert_eq!(d.limit_nm(pk, w, 120.0 + ZERO_C_K).to_bits(), pk.to_bits());
            // Half way and hot.
            assert!((d.limit_nm(pk, w, 140.0 + ZERO_C_K) - 0.5 * (pk + cont)).abs() < 1e-9, "{w}");
            assert!((d.limit_nm(pk, w, 170.0 + ZERO_C_K) - cont).abs() < 1e-9, "{w}");
        }
        // Spot values: at 1000 rad/s the peak is 160 N·m, continuous 80 N·m.
        assert!((d.limit_nm(160.0, 1000.0, 130.0 + ZERO_C_K) - (0.75 * 160.0 + 0.25 * 80.0)).abs() < 1e-9);
        // At 100 rad/s: 320 N·m peak, 200 N·m continuous: 290 N·m a quarter way.
        assert!((d.limit_nm(320.0, 100.0, 130.0 + ZERO_C_K) - 290.0).abs() < 1e-9);
    }

    #[test]
    fn the_limit_never_rises_as_the_winding_warms() {
        let (d, m) = (derate(), peak());
        for i in 0..=70 {
            let w = 20.0 * f64::from(i);
            let pk = m.torque_limit_nm(w, false);
            let mut last = f64::INFINITY;
            for c in (0..=200).step_by(5) {
                let lim = d.limit_nm(pk, w, f64::from(c) + ZERO_C_K);
                assert!(lim <= last + 1e-12 && lim <= pk, "{w} rad/s {c} °C");
                last = lim;
            }
        }
    }
}
