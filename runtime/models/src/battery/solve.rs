//! The current a Thevenin source `E_eff`, `R_eff` must carry to deliver a
//! power, and the limits that clip it. Written over [`Real`], so one case
//! (`f64`) runs exactly the operations it always has (each `if` a branch
//! through [`Real::pick`] or a two-way select of one value) and a lane
//! runner runs the same code on four packs at once.

use vehron_core::lanes::{Mask, Real};

/// Window limits and current limits of a pack (one case, or one lane per
/// case).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PackLimits<T = f64> {
    pub capacity_as: T,
    pub soc_min: T,
    pub soc_max: T,
    pub max_charge_current_a: T,
    pub max_discharge_current_a: T,
    /// The battery window the limits are stated for, s: the SoC headroom
    /// left is spread over it.
    pub window_s: T,
    /// Terminal voltage window, V (`±∞` when the vehicle states none): the
    /// charge current falls as the terminal voltage reaches the maximum,
    /// the discharge current as it reaches the minimum.
    pub max_voltage_v: T,
    pub min_voltage_v: T,
}

impl<T: Real> PackLimits<T> {
    /// Highest discharge and charge current (both >= 0) a source `e_eff`
    /// behind `r_eff` may carry: the current limits and the terminal
    /// voltage window `e − r·i ∈ [min_voltage_v, max_voltage_v]`. Without
    /// a window the voltage terms are `+∞` and leave the limits as they
    /// were, bit for bit.
    #[inline(always)]
    fn current_ceilings_a(&self, e_eff: T, r_eff: T) -> (T, T) {
        // No window (the common case): skip the two divisions per call,
        // which cost a tenth of a native battery step. Lanes skip them
        // when no lane has a window, and otherwise select per lane.
        let unwindowed = self.min_voltage_v.eq(T::splat(f64::NEG_INFINITY)) & self.max_voltage_v.eq(T::splat(f64::INFINITY));
        if !(!unwindowed).any() {
            return (self.max_discharge_current_a, self.max_charge_current_a);
        }
        let zero = T::splat(0.0);
        let dis = self.max_discharge_current_a.min(((e_eff - self.min_voltage_v) / r_eff).max(zero));
        let chg = self.max_charge_current_a.min(((self.max_voltage_v - e_eff) / r_eff).max(zero));
        // One case gets here only with a window (a select it folds away).
        (T::select(unwindowed, self.max_discharge_current_a, dis), T::select(unwindowed, self.max_charge_current_a, chg))
    }
}

/// Current (+ discharge) for demand `p_w` over `dt_s`, clipped to the
/// current limits and the terminal voltage window, to no discharge at
/// soc_min / no charge at soc_max, and to the SoC headroom left in this
/// step.
///
/// Lanes: the clamp skips `f64::clamp`'s order check, so a lane runner
/// takes only packs whose current limits are >= 0 (the bounds are then
/// `-chg <= 0 <= dis` at any operating point).
#[inline(always)]
pub fn current_for_power<T: Real>(p_w: T, e_eff: T, r_eff: T, soc: T, dt_s: T, lim: &PackLimits<T>) -> T {
    let (zero, two) = (T::splat(0.0), T::splat(2.0));
    let disc = e_eff * e_eff - T::splat(4.0) * r_eff * p_w;
    let mut i = T::pick(disc.lt(zero), || e_eff / (two * r_eff), || two * p_w / (e_eff + disc.sqrt()));
    let (dis_a, chg_a) = lim.current_ceilings_a(e_eff, r_eff);
    i = i.clamp(-chg_a, dis_a);
    i = T::select(soc.le(lim.soc_min) & i.gt(zero), zero, i);
    i = T::select(soc.ge(lim.soc_max) & i.lt(zero), zero, i);
    T::pick(i.gt(zero), || i.min((soc - lim.soc_min) * lim.capacity_as / dt_s), || T::pick(i.lt(zero), || i.max((soc - lim.soc_max) * lim.capacity_as / dt_s), || i))
}

/// Power the pack can deliver and accept over the next window at its
/// terminals (both >= 0): the same current limits [`current_for_power`]
/// applies — the current limit, the voltage window, the peak-power
/// current and the SoC headroom over `window_s` — so a demand within them
/// is met in full.
#[inline(always)]
pub fn power_limits<T: Real>(e_eff: T, r_eff: T, soc: T, lim: &PackLimits<T>) -> (T, T) {
    let zero = T::splat(0.0);
    let headroom_dis_a = ((soc - lim.soc_min) * lim.capacity_as / lim.window_s).max(zero);
    let headroom_chg_a = ((lim.soc_max - soc) * lim.capacity_as / lim.window_s).max(zero);
    let (dis_a, chg_a) = lim.current_ceilings_a(e_eff, r_eff);
    let id = dis_a.min(e_eff / (T::splat(2.0) * r_eff)).min(headroom_dis_a);
    let dis = T::pick(soc.le(lim.soc_min), || zero, || (e_eff - r_eff * id) * id);
    let ic = chg_a.min(headroom_chg_a);
    let chg = T::pick(soc.ge(lim.soc_max), || zero, || (e_eff + r_eff * ic) * ic);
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

    /// Four packs in lanes, one with a voltage window: each lane is that
    /// pack's scalar result, bit for bit, at the SoC edges and past the
    /// peak power (a negative discriminant).
    #[test]
    fn lanes_are_the_scalar_packs() {
        use vehron_core::lanes::F64x4;
        let packs = [lim(), PackLimits { max_voltage_v: 380.0, min_voltage_v: 340.0, ..lim() }, PackLimits { capacity_as: 60.0 * 3600.0, ..lim() }, PackLimits { max_charge_current_a: 0.0, ..lim() }];
        let l = |f: fn(&PackLimits) -> f64| F64x4::from_fn(|i| f(&packs[i]));
        let lanes = PackLimits {
            capacity_as: l(|p| p.capacity_as),
            soc_min: l(|p| p.soc_min),
            soc_max: l(|p| p.soc_max),
            max_charge_current_a: l(|p| p.max_charge_current_a),
            max_discharge_current_a: l(|p| p.max_discharge_current_a),
            window_s: l(|p| p.window_s),
            max_voltage_v: l(|p| p.max_voltage_v),
            min_voltage_v: l(|p| p.min_voltage_v),
        };
        let (e, r) = (F64x4([360.0, 360.0, 350.0, 370.0]), F64x4([0.08, 0.08, 0.05, 0.1]));
        for soc in [0.5, 0.05, 0.049, 0.98, 0.9799999] {
            for p_w in [20e3, -15e3, 0.0, 1e9, -1e9, 1.0] {
                let i = current_for_power(F64x4::splat(p_w), e, r, F64x4::splat(soc), F64x4::splat(0.5), &lanes);
                let (dis, chg) = power_limits(e, r, F64x4::splat(soc), &lanes);
                for (k, pack) in packs.iter().enumerate() {
                    let scalar_i = current_for_power(p_w, e.0[k], r.0[k], soc, 0.5, pack);
                    let (scalar_dis, scalar_chg) = power_limits(e.0[k], r.0[k], soc, pack);
                    assert_eq!([i.0[k], dis.0[k], chg.0[k]].map(f64::to_bits), [scalar_i, scalar_dis, scalar_chg].map(f64::to_bits), "pack {k} soc {soc} p {p_w}");
                }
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
