//! Checks of the opt-in thermal options of a vehicle: the motor's
//! derating (`motor.continuous_*`, `derate_*_c`) and the native heat
//! pump's keys (`hvac.cop_*_at_*`, ...), which only mean something
//! together with the model they belong to.

use crate::choice::{HvacKind, MotorKind};
use crate::diag::Diags;
use crate::schema::compact;
use crate::vehicle::{Hvac, Motor};
use crate::yaml::Node;

/// The `hvac:` keys only the native heat pump reads.
pub const HEAT_PUMP_KEYS: &[&str] = &["cop_heating_at_7c", "cop_heating_slope_per_k", "cop_cooling_at_35c", "cop_cooling_slope_per_k", "cop_min", "resistive_below_c"];
/// The `motor:` keys that shape the derating once it is on.
const DERATE_SHAPE_KEYS: &[&str] = &["continuous_torque_nm", "derate_start_c", "derate_end_c"];

/// Continuous ratings must not exceed the peak ones, the two derating
/// temperatures must be in order, and the shape keys need the switch.
pub(crate) fn check_derate(m: &Motor, d: &mut Diags, node: Option<&Node>) {
    let pos = |k| crate::key_pos(node, k);
    let Some(p_c_kw) = m.continuous_power_kw else {
        for key in DERATE_SHAPE_KEYS.iter().filter(|k| pos(k).is_some()) {
            d.warn(pos(key), &format!("motor.{key}"), "has no effect without motor.continuous_power_kw", Some("add `continuous_power_kw:` to derate the motor as it warms".into()));
        }
        return;
    };
    if m.model == MotorKind::Wasm {
        d.warn(
            pos("continuous_power_kw"),
            "motor.continuous_power_kw",
            "has no effect on a wasm motor",
            Some("a component states its own envelope; derating applies to the analytical and efficiency_map motors".into()),
        );
    }
    if p_c_kw > m.peak_power_kw {
        d.error(
            pos("continuous_power_kw"),
            "motor.continuous_power_kw",
            format!("must be <= peak_power_kw ({}), found {}", compact(m.peak_power_kw), compact(p_c_kw)),
            Some("the continuous rating is what the motor sustains hot; it cannot exceed the peak".into()),
        );
    }
    if let Some(t_c) = m.continuous_torque_nm.filter(|t| *t > m.peak_torque_nm) {
        d.error(pos("continuous_torque_nm"), "motor.continuous_torque_nm", format!("must be <= peak_torque_nm ({}), found {}", compact(m.peak_torque_nm), compact(t_c)), None);
    }
    if m.derate_end_c <= m.derate_start_c {
        let at = pos("derate_end_c").or_else(|| pos("derate_start_c"));
        d.error(
            at,
            "motor.derate_end_c",
            format!("must be > derate_start_c ({} °C), found {} °C", compact(m.derate_start_c), compact(m.derate_end_c)),
            Some("the envelope falls from peak to continuous between the two".into()),
        );
    }
}

/// The heat pump's keys on another model, and the fixed COPs on the heat
/// pump, are said to have no effect.
pub(crate) fn check_heat_pump_keys(h: &Hvac, d: &mut Diags, node: Option<&Node>) {
    let pos = |k| crate::key_pos(node, k);
    if h.model == HvacKind::HeatPump {
        for key in ["cop_heating", "cop_cooling"].iter().filter(|k| pos(k).is_some()) {
            d.warn(pos(key), &format!("hvac.{key}"), "has no effect when model is `heat_pump`", Some("its COPs follow the ambient: cop_heating_at_7c, cop_cooling_at_35c and their slopes".into()));
        }
        return;
    }
    for key in HEAT_PUMP_KEYS.iter().filter(|k| pos(k).is_some()) {
        d.warn(pos(key), &format!("hvac.{key}"), format!("has no effect when model is `{}`", h.model), Some("set `model: heat_pump` to use it".into()));
    }
}
