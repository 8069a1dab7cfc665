//! No NaN or infinity may reach an output: the time series, the summary
//! and the plots all read the bus and the books, and a non-finite value
//! there once made plotting loop forever. After every master step the
//! state is checked; the run stops with a [`RunError`] naming the channel,
//! the model that writes it, the step and the simulated time.
//!
//! The check must not slow the loop: the fast path sums every value and
//! tests the sum once; the culprit is looked for only when that fails.

use crate::plan::Plan;
use crate::sim::{Calls, RunError};
use vehron_core::{Bus, EnergyLedger, ModelInfo, SlotError};

/// A non-finite value found after a step.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct NonFinite {
    /// Slot of the model that writes it (`battery`, `coolant_loop`, ...).
    pub slot: &'static str,
    pub channel: String,
    pub value: f64,
}

/// Declares the checked fields once: their names for the message, a
/// plain array of their values, and its sum for the fast path
/// ([`lanes_sum`]: four chains side by side, not one 40-add chain, which
/// was the longest latency of a step). The `;` groups only break up the
/// list for a reader.
macro_rules! channels {
    ($names:ident, $values:ident, $sum:ident, $T:ty, [$($($field:ident => $slot:expr),+);+ $(;)?]) => {
        const $names: &[(&str, &str)] = &[$($((stringify!($field), $slot)),+),+];
        #[inline(always)]
        fn $values(x: &$T) -> [f64; $names.len()] {
            [$($(x.$field),+),+]
        }
        /// Summed four lanes wide: neighbouring fields lie side by
        /// side in memory, so each group of four is one vector load and
        /// add where the CPU has them (the array is never built).
        #[inline(always)]
        fn $sum(x: &$T) -> f64 {
            lanes_sum(&$values(x))
        }
    };
}

/// The sum of `v` in four interleaved lanes. Only whether the sum is
/// finite is ever asked, and that holds in any order of adding: a NaN or
/// an infinity reaches the sum whichever lane carries it.
#[inline(always)]
fn lanes_sum<const N: usize>(v: &[f64; N]) -> f64 {
    let mut acc = [0.0f64; 4];
    let chunks = v.chunks_exact(4);
    let rest: f64 = chunks.remainder().iter().sum();
    for c in chunks {
        for (a, x) in acc.iter_mut().zip(c) {
            *a += x;
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + rest
}

// Every numeric bus channel with the slot that writes it.
channels!(BUS, bus_values, bus_sum, Bus, [
    v_ms => "dynamics",
    a_ms2 => "dynamics",
    distance_m => "dynamics",
    grade_rad => "dynamics",
    target_v_ms => "dynamics",
    throttle => "dynamics",
    brake => "dynamics",
    f_aero_n => "dynamics",
    f_roll_n => "dynamics",
    f_grade_n => "dynamics";
    f_inertia_n => "dynamics",
    wheel_torque_nm => "dynamics",
    wheel_power_w => "dynamics",
    motor_torque_nm => "motor",
    motor_speed_rads => "motor",
    motor_efficiency => "motor",
    motor_torque_limit_nm => "motor",
    motor_loss_w => "motor",
    inverter_efficiency => "inverter",
    traction_short_w => "motor";
    p_drive_w => "inverter",
    p_regen_w => "regen",
    p_friction_brake_w => "regen",
    p_hvac_w => "hvac",
    q_hvac_w => "hvac",
    p_aux_w => "aux_loads",
    p_external_charge_w => "charger",
    charger_input_power_w => "charger",
    soc => "battery",
    v_batt_v => "battery";
    i_batt_a => "battery",
    p_batt_w => "battery",
    v_ocv_v => "battery",
    p_batt_loss_w => "battery",
    t_batt_k => "battery_thermal",
    t_motor_k => "motor_thermal",
    t_coolant_k => "coolant_loop",
    t_cabin_k => "hvac",
    t_ambient_k => "environment",
    p_batt_conditioning_w => "battery_thermal"
]);

// Every account of the books.
channels!(LEDGER, ledger_values, ledger_sum, EnergyLedger, [
    aero_j => "ledger", rolling_j => "ledger", grade_j => "ledger", inertia_j => "ledger", inertia_accel_j => "ledger", wheel_traction_j => "ledger", wheel_braking_j => "ledger", traction_short_j => "ledger", traction_short_s => "ledger", traction_limited_j => "ledger", traction_limited_s => "ledger", transmission_loss_j => "ledger", motor_loss_j => "ledger", inverter_loss_j => "ledger", friction_brake_j => "ledger", regen_path_loss_j => "ledger", drive_j => "ledger", regen_j => "ledger", regen_refused_j => "ledger", regen_limited_j => "ledger", aux_j => "ledger", hvac_j => "ledger", charge_j => "ledger", charge_refused_j => "ledger", charge_limited_j => "ledger", charger_input_j => "ledger", unserved_j => "ledger", battery_terminal_j => "ledger", battery_loss_j => "ledger", battery_conditioning_j => "ledger",
    overspeed_short_j => "ledger", overspeed_short_s => "ledger"
]);

/// The first non-finite value: bus channels first (a bad book follows a
/// bad channel), then model channels, then the books themselves.
fn find(bus: &Bus, ledger: &EnergyLedger, extra: &[f64], extra_names: &dyn Fn(usize) -> (&'static str, String)) -> Option<NonFinite> {
    if let Some(((name, slot), value)) = BUS.iter().zip(bus_values(bus)).find(|c| !c.1.is_finite()) {
        return Some(NonFinite { slot, channel: (*name).into(), value });
    }
    if let Some((i, value)) = extra.iter().copied().enumerate().find(|(_, x)| !x.is_finite()) {
        let (slot, channel) = extra_names(i);
        return Some(NonFinite { slot, channel, value });
    }
    LEDGER.iter().zip(ledger_values(ledger)).find(|c| !c.1.is_finite()).map(|((name, _), value)| NonFinite { slot: "ledger", channel: format!("energy book {name}"), value })
}

/// The per-step fast path: NaN and infinities survive a sum, so one
/// finite sum clears every value. (Finite values can only sum to
/// infinity near 1e308, far past any bound; [`culprit`] then finds none.)
///
/// Each step checks what a row records: the bus, the model channels and
/// the running totals ([`crate::record::Cumulative`]: five figures in Wh
/// of the seven accounts read here, each finite exactly when its accounts
/// are, so the check holds whether or not the run builds rows). The books
/// are a sink of the bus (every account integrates a bus power), so a bad
/// account follows a bad channel in the same step; only an account
/// overflowing from finite inputs would not, and `books`, set when the
/// run ends, catches that before the summary is written.
#[inline(always)]
pub(crate) fn sum_is_finite(bus: &Bus, ledger: &EnergyLedger, extra: &[f64], books: bool) -> bool {
    let l = ledger;
    // Added as they are read, so nothing waits in a register (or spills).
    let mut sum = bus_sum(bus);
    sum += l.drive_j + l.regen_j + l.hvac_j + l.aux_j + l.battery_conditioning_j + l.charge_j + l.unserved_j;
    for x in extra {
        sum += x;
    }
    if books {
        sum += ledger_sum(ledger);
    }
    sum.is_finite()
}

/// The non-finite value, if any; `extra` holds the battery model's
/// channels, then the HVAC model's, then the motor model's.
#[cold]
#[inline(never)]
pub(crate) fn culprit(bus: &Bus, ledger: &EnergyLedger, extra: &[f64], infos: [&ModelInfo; 3]) -> Option<NonFinite> {
    // The running totals are the books in Wh, so the books name the culprit.
    let names = |i: usize| {
        let mut i = i;
        for (slot, info) in ["battery", "hvac", "motor"].into_iter().zip(infos) {
            if i < info.channels.len() {
                return (slot, info.channels[i].column(slot));
            }
            i -= info.channels.len();
        }
        ("motor", format!("motor channel {i}"))
    };
    find(bus, ledger, extra, &names)
}

/// The run error for `bad`, found after step `tick`. A slot's model is
/// named with its own call count; a built-in module's call is the
/// window of its rate that holds the step.
#[cold]
pub(crate) fn run_error(bad: NonFinite, tick: u64, plan: &Plan, infos: [&ModelInfo; 3], calls: Calls) -> RunError {
    let (info, call) = match bad.slot {
        "battery" => (infos[0].clone(), calls.battery),
        "hvac" => (infos[1].clone(), calls.hvac),
        "motor" => (infos[2].clone(), calls.motor),
        slot => {
            let m = crate::sim::builtin_modules(plan, infos[2], None).into_iter().find(|m| m.slot == slot);
            let divisor = m.as_ref().map_or(1, |m| u64::from(m.rate_divisor));
            (m.map_or_else(|| crate::sim::native_info(slot), |m| m.info), tick / divisor + 1)
        }
    };
    let model = crate::sim::model_label(&info);
    let error = SlotError::BadOutput(format!("{} became {}, expected a finite number; the run stops before it reaches an output", bad.channel, bad.value));
    RunError { slot: bad.slot, model, call, tick, time_s: tick as f64 * plan.dt_s, error }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn info() -> ModelInfo {
        ModelInfo::default()
    }

    fn sum_is_finite(bus: &Bus, ledger: &EnergyLedger, extra: &[f64]) -> bool {
        super::sum_is_finite(bus, ledger, extra, true)
    }

    #[test]
    fn finite_state_passes_and_each_kind_of_bad_value_is_found() {
        let (mut bus, mut ledger) = (Bus { soc: 0.5, t_batt_k: 300.0, ..Bus::default() }, EnergyLedger::default());
        assert!(sum_is_finite(&bus, &ledger, &[1.0, -2.0]));
        // The largest finite values are not mistaken for infinity.
        bus.distance_m = f64::MAX;
        ledger.aero_j = -f64::MAX;
        assert!(sum_is_finite(&bus, &ledger, &[f64::MIN_POSITIVE]));
        assert_eq!(culprit(&bus, &ledger, &[], [&info(), &info(), &info()]), None);
        bus.t_coolant_k = f64::NEG_INFINITY;
        assert!(!sum_is_finite(&bus, &ledger, &[]));
        let bad = culprit(&bus, &ledger, &[], [&info(), &info(), &info()]).unwrap();
        assert_eq!((bad.slot, bad.channel.as_str()), ("coolant_loop", "t_coolant_k"));
        bus.t_coolant_k = 300.0;
        ledger.hvac_j = f64::INFINITY;
        assert!(!sum_is_finite(&bus, &ledger, &[]));
        assert_eq!(culprit(&bus, &ledger, &[], [&info(), &info(), &info()]).unwrap().slot, "ledger");
        ledger.hvac_j = 0.0;
        assert!(!sum_is_finite(&bus, &ledger, &[0.0, f64::NAN]));
        let bad = culprit(&bus, &ledger, &[0.0, f64::NAN], [&info(), &info(), &info()]).unwrap();
        assert_eq!((bad.slot, bad.channel.as_str()), ("motor", "motor channel 1"));
    }
}
