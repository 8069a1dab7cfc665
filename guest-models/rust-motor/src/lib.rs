//! `traction-motor-rust`: the traction motor and inverter of the native
//! `runtime/models/src/motor.rs` as a component of the WIT world
//! `vehron:models/motor-model@0.2.0`, built on the `vehron-guest` SDK.
//!
//! - [`params`]: the setup and parameter checks.
//! - [`model`]: the envelope, the efficiency (formula or map), the inverter.
//! - this file: the model's description and the SDK trait.
//!
//! The component imports nothing (no WASI).

pub mod model;
pub mod params;

#[cfg(test)]
mod tests;

use vehron_guest::{ChannelSpec, ModelInfo, MotorInput, MotorOutput, ParamSpec, Params, Provenance};

use model::Motor;
use params::Value;

fn param_specs() -> Vec<ParamSpec> {
    let mut specs: Vec<ParamSpec> = params::SCALARS.iter().map(|(name, default, description)| ParamSpec::scalar(name, "1", *default, description)).collect();
    specs.push(ParamSpec::table(params::MAP, "1", &params::MAP_AXES, false, params::MAP_DESCRIPTION));
    specs
}

impl vehron_guest::Motor for Motor {
    fn describe() -> ModelInfo {
        ModelInfo {
            name: "traction-motor-rust".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            description: "Traction motor and inverter: constant torque to the base speed, constant \
                          power above, separate generating limits; analytical efficiency or a \
                          bilinear speed × torque map; the native motor's twin."
                .into(),
            provenance: Provenance { author: "VEHRON-rs example models".into(), license: "Apache-2.0 OR MIT".into(), url: None },
            params: param_specs(),
            channels: vec![ChannelSpec::new("shaft_power", "W"), ChannelSpec::new("unmet_shaft_power", "W")],
        }
    }

    fn init(setup: &vehron_guest::MotorSetup, given: &Params) -> Result<Self, String> {
        let setup = params::MotorSetup {
            peak_power_w: setup.peak_power_w,
            peak_torque_nm: setup.peak_torque_nm,
            max_speed_rad_per_s: setup.max_speed_rad_per_s,
            base_speed_rad_per_s: setup.base_speed_rad_per_s,
            max_regen_power_w: setup.max_regen_power_w,
            max_regen_torque_nm: setup.max_regen_torque_nm,
            inverter_efficiency: setup.inverter_efficiency,
            ambient_temp_k: setup.ambient_temp_k,
            dt_s: setup.dt_s,
        };
        setup.validate()?;
        // The SDK has checked names, kinds and table shapes; `resolve`
        // checks the values (efficiencies within (0, 1], ...).
        let mut values: Vec<(String, Value)> = params::SCALARS.iter().filter_map(|(name, ..)| given.given(name).map(|v| (name.to_string(), Value::Scalar(v)))).collect();
        if let Some(t) = given.table(params::MAP) {
            let axes = t.axes().iter().map(|a| (a.name.clone(), a.unit.clone(), a.points.clone())).collect();
            values.push((params::MAP.into(), Value::Table { axes, values: t.values().to_vec() }));
        }
        params::resolve(&setup, values)
    }

    fn step(&mut self, input: &MotorInput) -> Result<MotorOutput, String> {
        for (name, value) in [("dt-s", input.dt_s), ("shaft-speed-rad-per-s", input.shaft_speed_rad_per_s), ("torque-request-nm", input.torque_request_nm)] {
            if !value.is_finite() {
                return Err(format!("input {name} must be finite, got {value}"));
            }
        }
        let o = Motor::step(self, input.torque_request_nm, input.shaft_speed_rad_per_s);
        Ok(MotorOutput {
            torque_nm: o.torque_nm,
            efficiency: o.efficiency,
            dc_power_w: o.dc_power_w,
            motor_loss_power_w: o.motor_loss_w,
            inverter_loss_power_w: o.inverter_loss_w,
            max_motoring_torque_nm: o.max_motoring_torque_nm,
            max_generating_torque_nm: o.max_generating_torque_nm,
            channels: vec![o.shaft_power_w, o.unmet_shaft_power_w],
        })
    }
}

vehron_guest::export_motor!(Motor);
