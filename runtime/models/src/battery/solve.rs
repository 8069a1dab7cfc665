//! The current a Thevenin source `E_eff`, `R_eff` must carry to deliver a
//! power, and the limits that clip it.

/// Window limits and current limits of a pack.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PackLimits {
    pub capacity_as: f64,
    pub soc_min: f64,
    pub soc_max: f64,
    pub max_charge_current_a: f64,
    pub max_discharge_current_a: f64,
    /// The battery window the limits are stated for, s: the SoC headroom
    /// left is spread over it.
    pub window_s: f64,
    /// Terminal voltage window, V (`±∞` when the vehicle states none): the
    /// charge current falls as the terminal voltage reaches the maximum,
    /// the discharge current as it reaches the minimum.
    pub max_voltage_v: f64,
    pub min_voltage_v: f64,
}

impl PackLimits {
    /// Highest discharge and charge current (both >= 0) a source `e_eff`
    /// behind `r_eff` may carry: the current limits and the terminal
    /// voltage window `e − r·i ∈ [min_voltage_v, max_voltage_v]`. Without
    /// a window the voltage terms are `+∞` and leave the limits as they
    /// were, bit for bit.
    #[inline]
    fn current_ceilings_a(&self, e_eff: f64, r_eff: f64) -> (f64, f64) {
        // No window (the common case): skip the two divisions per call,
        // which cost a tenth of a native battery step.
        if self.min_voltage_v == f64::NEG_INFINITY && self.max_voltage_v == f64::INFINITY {
            return (self.max_discharge_current_a, self.max_charge_current_a);
        }
        let dis = self.max_discharge_current_a.min(((e_eff - self.min_voltage_v) / r_eff).max(0.0));
        let chg = self.max_charge_current_a.min(((self.max_voltage_v - e_eff) / r_eff).max(0.0));
        (dis, chg)
    }
}

/// Current (+ discharge) for demand `p_w` over `dt_s`, clipped to the
/// current limits and the terminal voltage window, to no discharge at
/// soc_min / no charge at soc_max, and to the SoC headroom left in this
/// step.
#[inline]
pub fn current_for_power(p_w: f64, e_eff: f64, r_eff: f64, soc: f64, dt_s: f64, lim: &PackLimits) -> f64 {
    let disc = e_eff * e_eff - 4.0 * r_eff * p_w;
    let mut i = if disc < 0.0 { e_eff / (2.0 * r_eff) } else { 2.0 * p_w / (e_eff + disc.sqrt()) };
    let (dis_a, chg_a) = lim.current_ceilings_a(e_eff, r_eff);
    i = i.clamp(-chg_a, dis_a);
    if soc <= lim.soc_min && i > 0.0 {
        i = 0.0;
    }
    if soc >= lim.soc_max && i < 0.0 {
        i = 0.0;
    }
    if i > 0.0 {
        i = i.min((soc - lim.soc_min) * lim.capacity_as / dt_s);
    } else if i < 0.0 {
        i = i.max((soc - lim.soc_max) * lim.capacity_as / dt_s);
    }
    i
}

/// Power the pack can deliver and accept over the next window at its
/// terminals (both >= 0): the same current limits [`current_for_power`]
/// applies — the current limit, the voltage window, the peak-power
/// current and the SoC headroom over `window_s` — so a demand within them
/// is met in full.
#[inline]
pub fn power_limits(e_eff: f64, r_eff: f64, soc: f64, lim: &PackLimits) -> (f64, f64) {
    let headroom_dis_a = ((soc - lim.soc_min) * lim.capacity_as / lim.window_s).max(0.0);
    let headroom_chg_a = ((lim.soc_max - soc) * lim.capacity_as / lim.window_s).max(0.0);
    let (dis_a, chg_a) = lim.current_ceilings_a(e_eff, r_eff);
    let id = dis_a.min(e_eff / (2.0 * r_eff)).min(headroom_dis_a);
    let dis = if soc <= lim.soc_min { 0.0 } else { (e_eff - r_eff * id) * id };
    let ic = chg_a.min(headroom_chg_a);
    let chg = if soc >= lim.soc_max { 0.0 } else { (e_eff + r_eff * ic) * ic };
    (dis, chg)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lim() -> PackLimits {
        PackLimits {
            capacity_as: 150.0 * 3600.0,
            soc_min: 0.05,
            soc_max: 0.98,
            max_charge_current_a: 300.0,
            max_discharge_current_a: 750.0,
            window_s: 0.5,
            max_voltage_v: f64::INFINITY,
            min_voltage_v: f64::NEG_INFINITY,
        }
    }

    #[test]
    fn the_voltage_window_caps_both_currents_at_its_edges() {
        let l = PackLimits { max_voltage_v: 380.0, min_voltage_v: 340.0, ..lim() };
        // Charging: V = 360 + 0.08·|i| reaches 380 V at 250 A (below the 300 A limit).
        let i = current_for_power(-1e6, 360.0, 0.08, 0.5, 0.5, &l);
        assert!((i + 250.0).abs() < 1e-9 && (360.0 - 0.08 * i - 380.0).abs() < 1e-9, "{i}");
        // Discharging: V = 360 − 0.08·i falls to 340 V at 250 A (below 750 A and the 2250 A peak).
        assert!((current_for_power(1e6, 360.0, 0.08, 0.5, 0.5, &l) - 250.0).abs() < 1e-9);
        // The stated limits are the powers at those currents, and are met in full.
        let (dis, chg) = power_limits(360.0, 0.08, 0.5, &l);
        assert!((dis - 340.0 * 250.0).abs() < 1e-6 && (chg - 380.0 * 250.0).abs() < 1e-6, "{dis} {chg}");
        for p in [dis, -chg] {
            let i = current_for_power(p, 360.0, 0.08, 0.5, 0.5, &l);
            assert!(((360.0 - 0.08 * i) * i - p).abs() < 1e-6 * p.abs());
        }
        // An OCV at or above the maximum accepts no charge; at or below the minimum, gives none.
        assert_eq!(power_limits(380.0, 0.08, 0.5, &l).1, 0.0);
        assert_eq!(current_for_power(-5e3, 385.0, 0.08, 0.5, 0.5, &l), 0.0);
        assert_eq!(power_limits(340.0, 0.08, 0.5, &l).0, 0.0);
        assert_eq!(current_for_power(5e3, 335.0, 0.08, 0.5, 0.5, &l), 0.0);
        // A demand inside the window is untouched.
        assert_eq!(current_for_power(20e3, 360.0, 0.08, 0.5, 0.5, &l), current_for_power(20e3, 360.0, 0.08, 0.5, 0.5, &lim()));
    }

    #[test]
    fn terminal_power_equals_demand() {
        for p in [20e3, -15e3, 1.0, 0.0] {
            let i = current_for_power(p, 360.0, 0.08, 0.5, 0.5, &lim());
            assert!(((360.0 - 0.08 * i) * i - p).abs() < 1e-9 * p.abs().max(1.0), "{p}");
        }
    }

    #[test]
    fn beyond_peak_power_delivers_the_peak_within_limits() {
        let i = current_for_power(1e9, 360.0, 0.08, 0.5, 0.5, &lim());
        assert_eq!(i, 750.0);
        let mut l = lim();
        l.max_discharge_current_a = 1e6;
        assert_eq!(current_for_power(1e9, 360.0, 0.08, 0.5, 0.5, &l), 360.0 / 0.16);
    }

    #[test]
    fn a_demand_at_the_stated_limits_is_met_in_full() {
        for soc in [0.5, 0.050001, 0.97999, 0.98, 0.05] {
            let (dis, chg) = power_limits(360.0, 0.08, soc, &lim());
            for p in [dis, -chg] {
                let i = current_for_power(p, 360.0, 0.08, soc, 0.5, &lim());
                let delivered = (360.0 - 0.08 * i) * i;
                assert!((delivered - p).abs() <= 1e-6 * p.abs().max(1.0), "soc {soc}: {delivered} of {p}");
            }
        }
    }

    #[test]
    fn window_is_never_crossed() {
        let i = current_for_power(-50e3, 360.0, 0.08, 0.9799999, 0.5, &lim());
        let soc_after = 0.9799999 - i * 0.5 / lim().capacity_as;
        assert!(soc_after <= 0.98 + 1e-15, "{soc_after}");
        assert_eq!(current_for_power(-5e3, 360.0, 0.08, 0.98, 0.5, &lim()), 0.0);
        assert_eq!(current_for_power(5e3, 360.0, 0.08, 0.05, 0.5, &lim()), 0.0);
    }
}
