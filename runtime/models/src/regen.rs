//! Blended regenerative braking (paper §5): of the kinetic braking power
//! at the wheel, a share β goes to the motor, capped by the hardware
//! ceiling; the path efficiency turns it into DC power. The rest is
//! friction. Suppressed at low speed and when the engine blocks it (a
//! full pack, a motor above its top speed).

use vehron_core::lanes::Real;

/// Generic over [`Real`] for the single-factor step, so one case (`f64`)
/// or lanes of cases run the same code.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegenParams<T = f64> {
    pub blend_factor: T,
    /// The single factor's path efficiency (unused by the components path).
    pub efficiency: T,
    /// Policy ceiling: on the motor's share of braking (single factor), on
    /// the DC regen power (components).
    pub max_power_w: T,
    pub min_speed_ms: T,
    pub routing: Routing,
}

/// How braking power reaches the battery.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Routing {
    /// VEHRON's: one path efficiency stands for reducer × motor ×
    /// inverter, its whole loss booked as regen path loss.
    #[default]
    SingleFactor,
    /// Through the reducer, the motor slot's generating output and the
    /// inverter, each loss booked where it occurs ([`RegenParams::step_components`]).
    Components,
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RegenOut<T = f64> {
    /// DC power offered to the battery, W (>= 0).
    pub regen_w: T,
    pub friction_w: T,
    /// The single factor's loss (0 on the components path).
    pub path_loss_w: T,
    /// Components path: loss in the reducer, the motor and the inverter.
    pub reducer_loss_w: T,
    pub motor_loss_w: T,
    pub inverter_loss_w: T,
}

impl<T: Real> RegenOut<T> {
    /// The braking loss that heats the motor: the single factor's whole
    /// path loss (as VEHRON), or the motor's own loss on the components
    /// path. The other is 0, so this is exactly the one that applies.
    #[inline(always)]
    pub fn motor_heat_w(&self) -> T {
        self.path_loss_w + self.motor_loss_w
    }

    /// Every loss between the wheels and the DC bus.
    pub fn losses_w(&self) -> T {
        self.path_loss_w + self.reducer_loss_w + self.motor_loss_w + self.inverter_loss_w
    }
}

/// What the motor slot did while generating (components path), W, >= 0.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Generating {
    /// Mechanical power into the motor's shaft.
    pub shaft_w: f64,
    /// DC power the inverter feeds back.
    pub dc_w: f64,
    pub motor_loss_w: f64,
    pub inverter_loss_w: f64,
}

impl<T: Real> RegenParams<T> {
    /// `blocked`: the motor cannot take braking this step (the pack is
    /// full, or the shaft is above the motor's top speed); the friction
    /// brakes take it all. The three outcomes (no braking: all +0;
    /// suppressed: friction only; blended) are selected per lane.
    #[inline(always)]
    pub fn step(&self, wheel_power_w: T, v_ms: T, blocked: T::Mask) -> RegenOut<T> {
        let zero = T::splat(0.0);
        let kinetic = (-wheel_power_w).max(zero);
        let none = kinetic.eq(zero);
        let suppressed = v_ms.lt(self.min_speed_ms) | blocked;
        let only = |regen_w, friction_w, path_loss_w| RegenOut { regen_w, friction_w, path_loss_w, reducer_loss_w: zero, motor_loss_w: zero, inverter_loss_w: zero };
        // One case returns early, as it always did (the selects below then
        // fold to the blended branch).
        if let (Some(none), Some(suppressed)) = (T::one_truth(none), T::one_truth(suppressed)) {
            if none {
                return only(zero, zero, zero);
            }
            if suppressed {
                return only(zero, kinetic, zero);
            }
        }
        let hw = (self.blend_factor * kinetic).min(self.max_power_w);
        let regen = self.efficiency * hw;
        let off = none | suppressed;
        RegenOut {
            regen_w: T::select(off, zero, regen),
            friction_w: T::select(none, zero, T::select(suppressed, kinetic, kinetic - hw)),
            path_loss_w: T::select(off, zero, hw - regen),
            reducer_loss_w: zero,
            motor_loss_w: zero,
            inverter_loss_w: zero,
        }
    }
}

impl RegenParams {
    /// The components path: the motor was asked β × the braking torque
    /// through the reducer and stated what it generated (`gen`, within its
    /// own generating envelope). The DC ceiling scales the whole chain
    /// down; the reducer's loss is the wheel power it took less the shaft
    /// power; the friction brakes take the rest of the braking.
    #[inline]
    pub fn step_components(&self, wheel_power_w: f64, v_ms: f64, blocked: bool, reducer_efficiency: f64, gen: Generating) -> RegenOut {
        let kinetic = (-wheel_power_w).max(0.0);
        if kinetic == 0.0 {
            return RegenOut::default();
        }
        if v_ms < self.min_speed_ms || blocked {
            return RegenOut { friction_w: kinetic, ..RegenOut::default() };
        }
        let keep = if gen.dc_w > self.max_power_w { self.max_power_w / gen.dc_w } else { 1.0 };
        let shaft_w = gen.shaft_w * keep;
        let wheel_w = (shaft_w / reducer_efficiency).min(kinetic);
        RegenOut {
            regen_w: gen.dc_w * keep,
            friction_w: kinetic - wheel_w,
            path_loss_w: 0.0,
            reducer_loss_w: wheel_w - shaft_w,
            motor_loss_w: gen.motor_loss_w * keep,
            inverter_loss_w: gen.inverter_loss_w * keep,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blend_ceiling_and_guards() {
        let r = RegenParams { blend_factor: 0.8, efficiency: 0.7, max_power_w: 50e3, min_speed_ms: 0.5, routing: Routing::SingleFactor };
        let o = r.step(-20e3, 10.0, false);
        assert!((o.regen_w - 0.7 * 16e3).abs() < 1e-9);
        assert!((o.friction_w - 4e3).abs() < 1e-9);
        assert!((o.regen_w + o.friction_w + o.path_loss_w - 20e3).abs() < 1e-9);
        assert_eq!(r.step(-100e3, 10.0, false).regen_w, 0.7 * 50e3);
        assert_eq!(r.step(-20e3, 0.4, false).friction_w, 20e3);
        assert_eq!(r.step(-20e3, 10.0, true).regen_w, 0.0);
        assert_eq!(r.step(5e3, 10.0, false), RegenOut::default());
    }

    #[test]
    fn components_book_each_loss_where_it_occurs_and_cap_dc_regen() {
        let r = RegenParams { blend_factor: 0.8, efficiency: 0.7, max_power_w: 50e3, min_speed_ms: 0.5, routing: Routing::Components };
        // 20 kW of braking, β 0.8, reducer 0.96: 15 360 W on the shaft;
        // motor 0.9, inverter 0.95.
        let shaft_w = 20e3 * 0.8 * 0.96;
        let gen = Generating { shaft_w, dc_w: shaft_w * 0.9 * 0.95, motor_loss_w: shaft_w * 0.1, inverter_loss_w: shaft_w * 0.9 * 0.05 };
        let o = r.step_components(-20e3, 10.0, false, 0.96, gen);
        assert!((o.regen_w - 20e3 * 0.8 * 0.96 * 0.9 * 0.95).abs() < 1e-9);
        assert!((o.friction_w - 4e3).abs() < 1e-9);
        assert!((o.reducer_loss_w - 16e3 * 0.04).abs() < 1e-9);
        assert_eq!((o.path_loss_w, o.motor_heat_w()), (0.0, o.motor_loss_w));
        assert!((o.regen_w + o.friction_w + o.losses_w() - 20e3).abs() < 1e-9);
        // The DC ceiling scales the chain; the friction brakes take the rest.
        let capped = RegenParams { max_power_w: 5e3, ..r }.step_components(-20e3, 10.0, false, 0.96, gen);
        assert!((capped.regen_w - 5e3).abs() < 1e-9);
        assert!((capped.regen_w + capped.friction_w + capped.losses_w() - 20e3).abs() < 1e-9);
        assert_eq!(r.step_components(-20e3, 10.0, true, 0.96, gen).friction_w, 20e3);
        assert_eq!(r.step_components(-20e3, 0.4, false, 0.96, gen).regen_w, 0.0);
    }
}
