//! The motor rating from the vehicle file (`MotorSetup`) and the model's
//! own parameters, with the checks `init` runs on both. Free of the
//! generated bindings so it is tested on the host.

use crate::model::{EfficiencyMap, Motor};

/// Mirror of the WIT `motor-setup` record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorSetup {
    pub peak_power_w: f64,
    pub peak_torque_nm: f64,
    pub max_speed_rad_per_s: f64,
    pub base_speed_rad_per_s: f64,
    pub max_regen_power_w: f64,
    pub max_regen_torque_nm: f64,
    pub inverter_efficiency: f64,
    pub ambient_temp_k: f64,
    pub dt_s: f64,
}

/// A parameter value as the host passes it.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Scalar(f64),
    /// Axes as (name, unit, points), then the row-major values.
    Table { axes: Vec<(String, String, Vec<f64>)>, values: Vec<f64> },
}

/// A scalar parameter: name, default, description (unit "1": efficiencies).
pub const SCALARS: [(&str, f64, &str); 4] = [
    ("base_efficiency", 0.93, "eta_base of the analytical efficiency eta_base - 0.06 (1 - T/T_peak) - 0.03 w/w_max."),
    ("min_efficiency", 0.70, "Lower clip of the motor efficiency (formula or map)."),
    ("max_efficiency", 0.98, "Upper clip of the motor efficiency (formula or map)."),
    (
        "regen_efficiency",
        0.0,
        "Fixed efficiency of the whole regen path while generating (motor and inverter). \
         Default (reported as 0): none, the formula or map applies while generating too.",
    ),
];

pub const MAP: &str = "efficiency_map";
/// The map's axes: name and unit.
pub const MAP_AXES: [(&str, &str); 2] = [("speed", "rad/s"), ("torque", "N*m")];
pub const MAP_DESCRIPTION: &str = "Optional motor efficiency over shaft speed × torque, \
    bilinear and held at the grid's edges, then clipped to [min_efficiency, max_efficiency]; \
    torque is looked up by magnitude unless the torque axis starts below 0. When given it \
    replaces the formula (base_efficiency is then unused).";

impl MotorSetup {
    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("peak-power-w", self.peak_power_w),
            ("peak-torque-nm", self.peak_torque_nm),
            ("max-speed-rad-per-s", self.max_speed_rad_per_s),
            ("base-speed-rad-per-s", self.base_speed_rad_per_s),
            ("max-regen-power-w", self.max_regen_power_w),
            ("max-regen-torque-nm", self.max_regen_torque_nm),
            ("ambient-temp-k", self.ambient_temp_k),
            ("dt-s", self.dt_s),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(format!("setup {name} must be finite and > 0, got {value}"));
            }
        }
        efficiency("setup inverter-efficiency", self.inverter_efficiency)
    }
}

fn efficiency(what: &str, v: f64) -> Result<(), String> {
    if !(v.is_finite() && v > 0.0 && v <= 1.0) {
        return Err(format!("{what} must be within (0, 1], got {v}"));
    }
    Ok(())
}

/// The motor of `setup` with the given parameters.
pub fn resolve(setup: &MotorSetup, given: Vec<(String, Value)>) -> Result<Motor, String> {
    let mut scalars: [Option<f64>; SCALARS.len()] = [None; SCALARS.len()];
    let mut map = None;
    for (name, value) in given {
        let index = SCALARS.iter().position(|s| s.0 == name);
        match (index, value) {
            (Some(i), Value::Scalar(v)) => {
                if scalars[i].replace(v).is_some() {
                    return Err(format!("parameter '{name}' is given more than once"));
                }
                efficiency(&format!("parameter '{name}'"), v)?;
            }
            (Some(_), Value::Table { .. }) => return Err(format!("parameter '{name}' is a number, not a table")),
            (None, Value::Table { axes, values }) if name == MAP => {
                if map.is_some() {
                    return Err(format!("parameter '{name}' is given more than once"));
                }
                map = Some(efficiency_map(axes, values)?);
            }
            (None, Value::Scalar(_)) if name == MAP => return Err(format!("parameter '{MAP}' is a table, not a number")),
            (None, _) => {
                let accepted: Vec<&str> = SCALARS.iter().map(|s| s.0).chain([MAP]).collect();
                return Err(format!("unknown parameter '{name}'; accepted: {}", accepted.join(", ")));
            }
        }
    }
    let get = |i: usize| scalars[i].unwrap_or(SCALARS[i].1);
    let (min, max) = (get(1), get(2));
    if min > max {
        return Err(format!("parameter 'min_efficiency' ({min}) must not be above 'max_efficiency' ({max})"));
    }
    Ok(Motor {
        peak_power_w: setup.peak_power_w,
        peak_torque_nm: setup.peak_torque_nm,
        max_speed_rad_per_s: setup.max_speed_rad_per_s,
        base_speed_rad_per_s: setup.base_speed_rad_per_s,
        regen_power_w: setup.max_regen_power_w,
        regen_torque_nm: setup.max_regen_torque_nm,
        inverter_efficiency: setup.inverter_efficiency,
        base_efficiency: get(0),
        min_efficiency: min,
        max_efficiency: max,
        regen_efficiency: scalars[3],
        map,
    })
}

/// Checks the map's axes (names, units, >= 2 increasing points) and values.
fn efficiency_map(axes: Vec<(String, String, Vec<f64>)>, values: Vec<f64>) -> Result<EfficiencyMap, String> {
    let got: Vec<(&str, &str)> = axes.iter().map(|(n, u, _)| (n.as_str(), u.as_str())).collect();
    if got != MAP_AXES {
        let show = |v: &[(&str, &str)]| v.iter().map(|(n, u)| format!("{n} [{u}]")).collect::<Vec<_>>().join(" × ");
        return Err(format!("table '{MAP}' must be over {}, got {}", show(&MAP_AXES), show(&got)));
    }
    let mut points = axes.into_iter().map(|(_, _, p)| p);
    let (speeds, torques) = (points.next().unwrap_or_default(), points.next().unwrap_or_default());
    for (name, p) in [("speed", &speeds), ("torque", &torques)] {
        if p.len() < 2 || p.iter().any(|x| !x.is_finite()) || p.windows(2).any(|w| w[1] <= w[0]) {
            return Err(format!("table '{MAP}' axis '{name}' needs at least 2 finite, strictly increasing points"));
        }
    }
    if values.len() != speeds.len() * torques.len() {
        return Err(format!("table '{MAP}': expected {} values, got {}", speeds.len() * torques.len(), values.len()));
    }
    if let Some(v) = values.iter().find(|v| !(v.is_finite() && **v > 0.0 && **v <= 1.0)) {
        return Err(format!("table '{MAP}': every efficiency must be within (0, 1], got {v}"));
    }
    EfficiencyMap::new(speeds, torques, values)
}
