//! The trailing stages: the battery window (and the check that the model
//! delivered what it promised), then the thermal trends.

use super::stages::Limits;
use vehron_core::lanes::Real;
use vehron_core::*;
use vehron_models::thermal::ThermalParams;

#[derive(Clone, Copy, Default)]
pub(super) struct BatterySample {
    pub demand_w: f64,
    pub regen_w: f64,
    pub charge_w: f64,
}

vehron_core::impl_mean!(BatterySample { demand_w, regen_w, charge_w });

/// Per-step thermal inputs. The pack's heat is the model's own when it
/// states one (`model_heat_w`), else the engine's `loss_w_per_a · |I|`
/// estimate from `abs_current_a`; keeping the two apart keeps the
/// estimate's arithmetic (and so native results) exactly as before.
#[derive(Clone, Copy, Default)]
pub(super) struct HeatSample {
    pub abs_current_a: f64,
    pub model_heat_w: f64,
    /// The lumped pack's heat: the model's stated heat, else its stated
    /// internal loss (I²R and polarisation).
    pub pack_heat_w: f64,
    pub motor_loss_w: f64,
    pub t_batt_k: f64,
    pub t_motor_k: f64,
}

vehron_core::impl_mean!(HeatSample { abs_current_a, model_heat_w, pack_heat_w, motor_loss_w, t_batt_k, t_motor_k });

/// Per-step coolant-loop inputs: the two temperatures it relaxes toward
/// (its window need not sum the heat terms it never reads).
#[derive(Clone, Copy, Default)]
pub(super) struct CoolSample {
    pub t_batt_k: f64,
    pub t_motor_k: f64,
}

vehron_core::impl_mean!(CoolSample { t_batt_k, t_motor_k });

/// The pack's part of a [`HeatSample`]: it changes only where the
/// battery steps, so it is formed there rather than every step.
#[derive(Clone, Copy)]
pub(super) struct PackHeat {
    abs_current_a: f64,
    model_heat_w: f64,
    pack_heat_w: f64,
}

impl PackHeat {
    /// From the battery's outputs on the bus and the heat it stated.
    pub fn of(b: &Bus, model_heat_w: Option<f64>) -> Self {
        let pack_heat_w = model_heat_w.unwrap_or(b.p_batt_loss_w);
        let (abs_current_a, model_heat_w) = match model_heat_w {
            Some(q) => (0.0, q),
            None => (b.i_batt_a.abs(), 0.0),
        };
        Self { abs_current_a, model_heat_w, pack_heat_w }
    }
}

impl HeatSample {
    pub fn of(b: &Bus, pack: &PackHeat) -> Self {
        let PackHeat { abs_current_a, model_heat_w, pack_heat_w } = *pack;
        Self { abs_current_a, model_heat_w, pack_heat_w, motor_loss_w: b.motor_loss_w, t_batt_k: b.t_batt_k, t_motor_k: b.t_motor_k }
    }

    /// Mean pack heat over the window, W.
    pub fn battery_heat_w(&self, th: &ThermalParams) -> f64 {
        th.battery_loss_w_per_a * self.abs_current_a + self.model_heat_w
    }
}

/// Books one battery window: terminal energy and loss, and what the pack
/// did not take or give, off the books of the loads that asked for it
/// (refused charge first from regen, then from the charger; unserved
/// discharge on its own).
pub(super) fn book_window(l: &mut EnergyLedger, mean: &BatterySample, out: &BatteryOutput, dtw: f64) {
    let delivered_w = out.terminal_voltage_v * out.current_a;
    l.battery_terminal_j += delivered_w * dtw;
    l.battery_loss_j += out.loss_power_w * dtw;
    // Below 1e-9 of the demand the gap is rounding in the current solve,
    // not a refusal; booking it would leave -0.0 Wh terms and warnings.
    let mut gap_j = (mean.demand_w - delivered_w) * dtw;
    if gap_j.abs() <= 1e-9 * (mean.demand_w.abs() * dtw) {
        gap_j = 0.0;
    }
    if gap_j > 0.0 {
        l.unserved_j += gap_j;
    } else if gap_j < 0.0 {
        let refused = -gap_j;
        let from_regen = refused.min(mean.regen_w * dtw);
        l.regen_j -= from_regen;
        l.regen_refused_j += from_regen;
        let rest = refused - from_regen;
        l.charge_j -= rest;
        l.charge_refused_j += rest;
    }
}

/// A model that did not deliver what it promised: the window-mean demand
/// was within the limits that bounded the window, yet the terminal power
/// is off it by more than max(1 % of the demand, 10 W).
///
/// "Outside the step where a limit changes", precisely: a window is
/// excused when the limit the model states with this very output, on the
/// demand's side, has dropped below what was asked (less the tolerance) —
/// the model says its capability changed within the window (it reached
/// soc_min, say), and the engine bounds the next window by the new limit.
/// Over-delivery is never excused.
pub(super) fn broken_promise(demand_w: f64, delivered_w: f64, bound: Limits, stated: Limits) -> Option<String> {
    if !promise_broken(demand_w, delivered_w, bound, stated) {
        return None;
    }
    let side = if demand_w >= 0.0 { "discharge" } else { "charge" };
    Some(format!(
        "delivered {:.0} W of the {:.0} W asked within its stated limits ({side} up to {:.0} W for this window), and its new limits do not explain it; a model must deliver what it states it can (within 1 % or 10 W)",
        delivered_w,
        demand_w,
        if demand_w >= 0.0 { bound.discharge_w } else { bound.charge_w }
    ))
}

/// The decision of [`broken_promise`], for one case or lanes of cases
/// (the lane engine's battery window takes it for every lane at once).
#[inline(always)]
pub(super) fn promise_broken<T: Real>(demand_w: T, delivered_w: T, bound: Limits<T>, stated: Limits<T>) -> T::Mask {
    let zero = T::splat(0.0);
    // A power that overflowed is the finiteness check's to name.
    let within = demand_w.le(bound.discharge_w) & demand_w.ge(-bound.charge_w) & delivered_w.is_finite();
    let tol_w = (T::splat(0.01) * demand_w.abs()).max(T::splat(10.0));
    let kept = (delivered_w - demand_w).abs().le(tol_w);
    let short = delivered_w.abs().lt(demand_w.abs());
    let now_limit_w = T::select(demand_w.ge(zero), stated.discharge_w, stated.charge_w);
    let excused = short & now_limit_w.lt(demand_w.abs() - tol_w);
    within & !kept & !excused
}

#[cfg(test)]
mod tests {
    use super::*;

    const WIDE: Limits = Limits { discharge_w: 50e3, charge_w: 30e3 };

    #[test]
    fn promise_rule() {
        // Delivered within tolerance: fine.
        assert_eq!(broken_promise(10e3, 9_950.0, WIDE, WIDE), None);
        assert_eq!(broken_promise(500.0, 491.0, WIDE, WIDE), None);
        // Half the demand within the limits: broken.
        assert!(broken_promise(10e3, 5e3, WIDE, WIDE).unwrap().contains("delivered 5000 W of the 10000 W asked"));
        assert!(broken_promise(-10e3, -4e3, WIDE, WIDE).is_some());
        // Demand beyond the bound: the engine could not bound it (aux alone), no promise.
        assert_eq!(broken_promise(60e3, 50e3, WIDE, WIDE), None);
        // The model states, with this output, a limit below the demand: excused.
        assert_eq!(broken_promise(10e3, 5e3, WIDE, Limits { discharge_w: 5e3, charge_w: 30e3 }), None);
        // Over-delivery is never excused.
        assert!(broken_promise(10e3, 20e3, WIDE, Limits { discharge_w: 0.0, charge_w: 0.0 }).is_some());
    }
}
