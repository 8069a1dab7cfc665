//! Blended regenerative braking (paper §5): of the kinetic braking power
//! at the wheel, a share β goes to the motor, capped by the hardware
//! ceiling; the path efficiency turns it into DC power. The rest is
//! friction. Suppressed at low speed and when the engine blocks it (a
//! full pack, a motor above its top speed).

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegenParams {
    pub blend_factor: f64,
    pub efficiency: f64,
    pub max_power_w: f64,
    pub min_speed_ms: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RegenOut {
    /// DC power offered to the battery, W (>= 0).
    pub regen_w: f64,
    pub friction_w: f64,
    pub path_loss_w: f64,
}

impl RegenParams {
    /// `blocked`: the motor cannot take braking this step (the pack is
    /// full, or the shaft is above the motor's top speed); the friction
    /// brakes take it all.
    #[inline]
    pub fn step(&self, wheel_power_w: f64, v_ms: f64, blocked: bool) -> RegenOut {
        let kinetic = (-wheel_power_w).max(0.0);
        if kinetic == 0.0 {
            return RegenOut::default();
        }
        if v_ms < self.min_speed_ms || blocked {
            return RegenOut { regen_w: 0.0, friction_w: kinetic, path_loss_w: 0.0 };
        }
        let hw = (self.blend_factor * kinetic).min(self.max_power_w);
        let regen = self.efficiency * hw;
        RegenOut { regen_w: regen, friction_w: kinetic - hw, path_loss_w: hw - regen }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blend_ceiling_and_guards() {
        let r = RegenParams { blend_factor: 0.8, efficiency: 0.7, max_power_w: 50e3, min_speed_ms: 0.5 };
        let o = r.step(-20e3, 10.0, false);
        assert!((o.regen_w - 0.7 * 16e3).abs() < 1e-9);
        assert!((o.friction_w - 4e3).abs() < 1e-9);
        assert!((o.regen_w + o.friction_w + o.path_loss_w - 20e3).abs() < 1e-9);
        assert_eq!(r.step(-100e3, 10.0, false).regen_w, 0.7 * 50e3);
        assert_eq!(r.step(-20e3, 0.4, false).friction_w, 20e3);
        assert_eq!(r.step(-20e3, 10.0, true).regen_w, 0.0);
        assert_eq!(r.step(5e3, 10.0, false), RegenOut::default());
    }
}
