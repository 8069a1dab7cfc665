//! First-order temperature trends (explicit Euler over the module's own
//! step): battery and motor relax to ambient and warm with their losses;
//! the coolant relaxes toward the mean of the two. They feed back into
//! the charger's temperature guard and, where a native pack reads a table
//! over temperature, into its OCV, resistances and limits. The pack may
//! instead be a [`LumpedPack`] (heat capacity, conductances, optional
//! [`PackConditioning`]).
//!
//! Each trend is `T ← T + (T∞ − T)·w/τ + forcing`, so the distance to the
//! target is multiplied by `1 − w/τ` per window `w`: it decays without
//! overshoot for `w ≤ τ`, oscillates for `τ < w < 2τ` and grows without
//! bound for `w ≥ 2τ` (coolant_tau_s 4 s over a 10 s window gave −7e17 °C).
//! [`ThermalParams::unstable_taus`] lists the time constants not strictly
//! above their window, so a pair is refused before it runs. The heat
//! gains only force the trends (no temperature feeds back into a loss,
//! unless a pack's R0 table does: a weak feedback, a few per cent of the
//! loss per kelvin), so they cannot destabilise them; their load-time
//! ceilings bound the steady rise.

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThermalParams {
    pub battery_tau_s: f64,
    pub motor_tau_s: f64,
    pub coolant_tau_s: f64,
    pub battery_loss_w_per_a: f64,
    pub battery_heat_gain_k_per_j: f64,
    pub motor_heat_gain_k_per_j: f64,
}

/// A time constant that is too short for the window its trend steps over.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShortTau {
    /// The `thermal:` key that sets it.
    pub key: &'static str,
    pub tau_s: f64,
    pub window_s: f64,
}

impl ThermalParams {
    /// The time constants that do not exceed their update window: the
    /// battery and motor trends step every `thermal_window_s`, the coolant
    /// every `coolant_window_s`.
    pub fn unstable_taus(&self, thermal_window_s: f64, coolant_window_s: f64) -> Vec<ShortTau> {
        [("battery_tau_s", self.battery_tau_s, thermal_window_s), ("motor_tau_s", self.motor_tau_s, thermal_window_s), ("coolant_tau_s", self.coolant_tau_s, coolant_window_s)]
            .into_iter()
            .filter(|&(_, tau_s, window_s)| tau_s <= window_s)
            .map(|(key, tau_s, window_s)| ShortTau { key, tau_s, window_s })
            .collect()
    }

    /// The pack over a window with mean heat generation `heat_w` (the
    /// model's own, or the engine's `battery_loss_w_per_a · |I|`).
    #[inline]
    pub fn battery_k(&self, t_batt_k: f64, t_amb_k: f64, heat_w: f64, dt_s: f64) -> f64 {
        t_batt_k + (t_amb_k - t_batt_k) * dt_s / self.battery_tau_s + heat_w * self.battery_heat_gain_k_per_j * dt_s
    }

    #[inline]
    pub fn motor_k(&self, t_motor_k: f64, t_amb_k: f64, mean_loss_w: f64, dt_s: f64) -> f64 {
        t_motor_k + (t_amb_k - t_motor_k) * dt_s / self.motor_tau_s + mean_loss_w * self.motor_heat_gain_k_per_j * dt_s
    }

    #[inline]
    pub fn coolant_k(&self, t_coolant_k: f64, t_batt_k: f64, t_motor_k: f64, dt_s: f64) -> f64 {
        let target = 0.5 * (t_batt_k + t_motor_k);
        t_coolant_k + (target - t_coolant_k) * dt_s / self.coolant_tau_s
    }
}

/// Lumped pack (`thermal.battery_model: lumped`): one heat capacity `C`
/// warmed by the battery model's stated loss `Q` (I²R and polarisation)
/// and linked by conductances to the coolant and to ambient air:
/// `C dT/dt = Q − UA_c (T − T_c) − UA_a (T − T_a)`. Over a window with
/// constant `Q` and sink temperatures this is integrated exactly, so any
/// window is stable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LumpedPack {
    pub heat_capacity_j_per_k: f64,
    pub coolant_ua_w_per_k: f64,
    pub ambient_ua_w_per_k: f64,
}

impl LumpedPack {
    /// Pack temperature after `dt_s` from `t_k`, K.
    #[inline]
    pub fn step_k(&self, t_k: f64, heat_w: f64, coolant_k: f64, ambient_k: f64, dt_s: f64) -> f64 {
        let ua = self.coolant_ua_w_per_k + self.ambient_ua_w_per_k;
        if ua <= 0.0 {
            return t_k + heat_w * dt_s / self.heat_capacity_j_per_k;
        }
        let sink_k = (self.coolant_ua_w_per_k * coolant_k + self.ambient_ua_w_per_k * ambient_k) / ua;
        let steady_k = sink_k + heat_w / ua;
        steady_k + (t_k - steady_k) * (-ua * dt_s / self.heat_capacity_j_per_k).exp()
    }
}

/// Pack conditioning of the lumped pack: a heater below a temperature,
/// a cooler above another, each at full power for a thermal window when
/// the window opens outside its threshold. Its electrical power is drawn
/// from the HV bus.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PackConditioning {
    /// Heat put in (electric heater: thermal = electrical), W.
    pub heater_w: f64,
    /// Heat taken out, W; it draws `cooler_w / cooler_cop`.
    pub cooler_w: f64,
    pub cooler_cop: f64,
    pub heat_below_k: f64,
    pub cool_above_k: f64,
}

impl PackConditioning {
    /// (heat into the pack, DC power drawn), W, for a window that opens at
    /// pack temperature `t_k`.
    #[inline]
    pub fn at(&self, t_k: f64) -> (f64, f64) {
        if t_k < self.heat_below_k && self.heater_w > 0.0 {
            (self.heater_w, self.heater_w)
        } else if t_k > self.cool_above_k && self.cooler_w > 0.0 {
            (-self.cooler_w, self.cooler_w / self.cooler_cop)
        } else {
            (0.0, 0.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conditioning_heats_below_and_cools_above_its_window() {
        let c = PackConditioning { heater_w: 3000.0, cooler_w: 4000.0, cooler_cop: 2.5, heat_below_k: 283.15, cool_above_k: 308.15 };
        assert_eq!(c.at(270.0), (3000.0, 3000.0));
        assert_eq!(c.at(295.0), (0.0, 0.0));
        assert_eq!(c.at(283.15), (0.0, 0.0));
        assert_eq!(c.at(310.0), (-4000.0, 1600.0));
        assert_eq!(PackConditioning { heater_w: 0.0, ..c }.at(270.0), (0.0, 0.0));
    }

    #[test]
    fn lumped_pack_follows_the_exponential_and_stores_the_heat() {
        let p = LumpedPack { heat_capacity_j_per_k: 400e3, coolant_ua_w_per_k: 80.0, ambient_ua_w_per_k: 20.0 };
        // Constant 1 kW into C with UA 100 W/K to 300 K sinks: T(t) = 310 − 10 e^(−t/4000 s).
        let (mut t, dt) = (300.0, 2.0);
        for k in 1..=10_000 {
            t = p.step_k(t, 1000.0, 300.0, 300.0, dt);
            let exact = 310.0 - 10.0 * (-(k as f64) * dt / 4000.0).exp();
            assert!((t - exact).abs() < 1e-9, "step {k}: {t} vs {exact}");
        }
        // The sink is the conductance-weighted mean of coolant and ambient.
        let steady = (0..100_000).fold(300.0, |t, _| p.step_k(t, 0.0, 290.0, 340.0, 60.0));
        assert!((steady - (0.8 * 290.0 + 0.2 * 340.0)).abs() < 1e-9, "{steady}");
        // With no link, all the heat stays: Q·t / C.
        let adiabatic = LumpedPack { coolant_ua_w_per_k: 0.0, ambient_ua_w_per_k: 0.0, ..p };
        assert!((adiabatic.step_k(300.0, 4000.0, 0.0, 0.0, 100.0) - 301.0).abs() < 1e-12);
        // A window far longer than C/UA lands on the steady state, never past it.
        assert!((p.step_k(300.0, 1000.0, 300.0, 300.0, 1e7) - 310.0).abs() < 1e-9);
    }

    #[test]
    fn relaxation_and_heating() {
        let p = ThermalParams { battery_tau_s: 600.0, motor_tau_s: 450.0, coolant_tau_s: 900.0, battery_loss_w_per_a: 3.0, battery_heat_gain_k_per_j: 2e-5, motor_heat_gain_k_per_j: 1e-5 };
        assert_eq!(p.battery_k(300.0, 300.0, 0.0, 2.0), 300.0);
        assert!((p.battery_k(310.0, 300.0, 0.0, 2.0) - (310.0 - 10.0 * 2.0 / 600.0)).abs() < 1e-12);
        assert!((p.battery_k(300.0, 300.0, 3.0 * 100.0, 2.0) - (300.0 + 300.0 * 2e-5 * 2.0)).abs() < 1e-12);
        assert!((p.coolant_k(300.0, 310.0, 320.0, 10.0) - (300.0 + 15.0 * 10.0 / 900.0)).abs() < 1e-12);
        // steady state of the motor: loss balances relaxation
        let mut t = 300.0;
        for _ in 0..100_000 {
            t = p.motor_k(t, 300.0, 1000.0, 2.0);
        }
        assert!((t - (300.0 + 1000.0 * 1e-5 * 450.0)).abs() < 1e-9);
    }

    fn params(coolant_tau_s: f64) -> ThermalParams {
        ThermalParams { battery_tau_s: 600.0, motor_tau_s: 450.0, coolant_tau_s, battery_loss_w_per_a: 3.0, battery_heat_gain_k_per_j: 2e-5, motor_heat_gain_k_per_j: 1e-5 }
    }

    #[test]
    fn a_tau_at_or_below_its_window_is_listed_and_diverges() {
        assert!(params(900.0).unstable_taus(2.0, 10.0).is_empty());
        assert_eq!(params(10.0).unstable_taus(2.0, 10.0), vec![ShortTau { key: "coolant_tau_s", tau_s: 10.0, window_s: 10.0 }]);
        let short = params(4.0).unstable_taus(600.0, 10.0);
        assert_eq!(short.iter().map(|s| s.key).collect::<Vec<_>>(), ["battery_tau_s", "motor_tau_s", "coolant_tau_s"]);
        // Why the limit: 4 s over a 10 s window multiplies the error by -1.5 per window.
        let p = params(4.0);
        let mut t = 300.0;
        for _ in 0..100 {
            t = p.coolant_k(t, 310.0, 310.0, 10.0);
        }
        assert!((t - 310.0).abs() > 1e15, "{t}");
        // Just above the window it settles.
        let p = params(10.001);
        let mut t = 300.0;
        for _ in 0..100_000 {
            t = p.coolant_k(t, 310.0, 310.0, 10.0);
        }
        assert!((t - 310.0).abs() < 1e-9, "{t}");
    }
}
