//! The reference setup of each slot kind (what `model check` and `model
//! test` initialise a component with), and `--setup name=value` over it,
//! named after the WIT setup record's fields with `_`.

use crate::error::CliError;
use vehron_core::{BatterySetup, HvacSetup, MotorSetup};

/// A 150 A·h, 400 V pack.
pub(super) fn battery() -> BatterySetup {
    BatterySetup {
        capacity_ah: 150.0,
        nominal_voltage_v: 400.0,
        internal_resistance_ohm: 0.08,
        soc_init: 0.9,
        soc_min: 0.05,
        soc_max: 0.98,
        max_charge_current_a: 300.0,
        max_discharge_current_a: 600.0,
        ambient_temp_k: 298.15,
        dt_s: 0.5,
    }
}

/// A cabin at -10 °C heated towards 22 °C.
pub(super) fn hvac() -> HvacSetup {
    HvacSetup { cabin_temp_init_k: 263.15, setpoint_k: 295.15, ambient_temp_k: 263.15, dt_s: 2.0 }
}

/// A 150 kW traction motor.
pub(super) fn motor() -> MotorSetup {
    MotorSetup {
        peak_power_w: 150e3,
        peak_torque_nm: 310.0,
        max_speed_rads: 1500.0,
        base_speed_rads: 480.0,
        max_regen_power_w: 80e3,
        max_regen_torque_nm: 200.0,
        inverter_efficiency: 0.97,
        ambient_temp_k: 298.15,
        dt_s: 0.1,
    }
}

pub(super) fn battery_fields(s: &mut BatterySetup) -> Vec<(&'static str, &mut f64)> {
    vec![
        ("capacity_ah", &mut s.capacity_ah),
        ("nominal_voltage_v", &mut s.nominal_voltage_v),
        ("internal_resistance_ohm", &mut s.internal_resistance_ohm),
        ("soc_init", &mut s.soc_init),
        ("soc_min", &mut s.soc_min),
        ("soc_max", &mut s.soc_max),
        ("max_charge_current_a", &mut s.max_charge_current_a),
        ("max_discharge_current_a", &mut s.max_discharge_current_a),
        ("ambient_temp_k", &mut s.ambient_temp_k),
        ("dt_s", &mut s.dt_s),
    ]
}

pub(super) fn hvac_fields(s: &mut HvacSetup) -> Vec<(&'static str, &mut f64)> {
    vec![("cabin_temp_init_k", &mut s.cabin_temp_init_k), ("setpoint_k", &mut s.setpoint_k), ("ambient_temp_k", &mut s.ambient_temp_k), ("dt_s", &mut s.dt_s)]
}

pub(super) fn motor_fields(s: &mut MotorSetup) -> Vec<(&'static str, &mut f64)> {
    vec![
        ("peak_power_w", &mut s.peak_power_w),
        ("peak_torque_nm", &mut s.peak_torque_nm),
        ("max_speed_rad_per_s", &mut s.max_speed_rads),
        ("base_speed_rad_per_s", &mut s.base_speed_rads),
        ("max_regen_power_w", &mut s.max_regen_power_w),
        ("max_regen_torque_nm", &mut s.max_regen_torque_nm),
        ("inverter_efficiency", &mut s.inverter_efficiency),
        ("ambient_temp_k", &mut s.ambient_temp_k),
        ("dt_s", &mut s.dt_s),
    ]
}

/// Applies each `name=value` of `--setup` to `fields`: a known field, a
/// finite number (a positive one for `dt_s`), each field at most once.
pub(super) fn apply(overrides: &[String], slot: &str, mut fields: Vec<(&'static str, &mut f64)>) -> Result<(), CliError> {
    let names: Vec<&'static str> = fields.iter().map(|(n, _)| *n).collect();
    let mut seen: Vec<&str> = Vec::new();
    for o in overrides {
        let (name, value) = o
            .split_once('=')
            .map(|(n, v)| (n.trim(), v.trim()))
            .ok_or_else(|| CliError::input(format!("--setup `{o}`: expected NAME=VALUE"), Some(format!("the {slot} setup's fields are: {}", names.join(", ")))))?;
        let Some((_, slot_value)) = fields.iter_mut().find(|(n, _)| *n == name) else {
            let hint = match vehron_config::diag::did_you_mean(name, names.iter().copied()) {
                Some(s) => format!("did you mean `{s}`? the {slot} setup's fields are: {}", names.join(", ")),
                None => format!("the {slot} setup's fields are: {}", names.join(", ")),
            };
            return Err(CliError::input(format!("--setup `{o}`: the {slot} setup has no field `{name}`"), Some(hint)));
        };
        if seen.contains(&name) {
            return Err(CliError::input(format!("--setup `{o}`: `{name}` is given twice"), None));
        }
        seen.push(name);
        let x: f64 = value.parse().ok().filter(|x: &f64| x.is_finite()).ok_or_else(|| CliError::input(format!("--setup `{o}`: `{value}` is not a finite number"), None))?;
        if name == "dt_s" && x <= 0.0 {
            return Err(CliError::input(format!("--setup `{o}`: dt_s must be > 0 s"), None));
        }
        **slot_value = x;
    }
    Ok(())
}
