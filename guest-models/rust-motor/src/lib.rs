//! `traction-motor-rust`: the traction motor and inverter of the native
//! `runtime/models/src/motor.rs` as a component of the WIT world
//! `vehron:models/motor-model@0.2.0`.
//!
//! - [`params`]: the setup and parameter checks.
//! - [`model`]: the envelope, the efficiency (formula or map), the inverter.
//! - this file: the glue between the generated bindings and the model.
//!
//! The component imports nothing (no WASI).

pub mod model;
pub mod params;

#[cfg(test)]
mod tests;

use std::cell::RefCell;

use exports::vehron::models::motor::{Guest, MotorInput, MotorOutput, MotorSetup};
use vehron::models::types::{
    AxisSpec, ChannelSpec, ModelInfo, Param, ParamKind, ParamSpec, ParamValue, Provenance, TableSpec,
};

use model::Motor;
use params::Value;

wit_bindgen::generate!({
    path: "../../wit/since_v0.2.0",
    world: "motor-model",
});

thread_local! {
    static MOTOR: RefCell<Option<Motor>> = const { RefCell::new(None) };
}

struct Component;

fn param_specs() -> Vec<ParamSpec> {
    let mut specs: Vec<ParamSpec> = params::SCALARS
        .iter()
        .map(|(name, default, description)| ParamSpec {
            name: (*name).into(),
            unit: "1".into(),
            kind: ParamKind::Scalar(*default),
            description: (*description).into(),
        })
        .collect();
    specs.push(ParamSpec {
        name: params::MAP.into(),
        unit: "1".into(),
        kind: ParamKind::Table(TableSpec {
            axes: params::MAP_AXES.iter().map(|(n, u)| AxisSpec { name: (*n).into(), unit: (*u).into() }).collect(),
            required: false,
        }),
        description: params::MAP_DESCRIPTION.into(),
    });
    specs
}

impl Guest for Component {
    fn describe() -> ModelInfo {
        ModelInfo {
            name: "traction-motor-rust".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            description: "Traction motor and inverter: constant torque to the base speed, constant \
                          power above, separate generating limits; analytical efficiency or a \
                          bilinear speed × torque map; the native motor's twin."
                .into(),
            provenance: Provenance {
                author: "VEHRON-rs example models".into(),
                license: "Apache-2.0 OR MIT".into(),
                url: None,
            },
            params: param_specs(),
            channels: vec![
                ChannelSpec { name: "shaft_power".into(), unit: "W".into() },
                ChannelSpec { name: "unmet_shaft_power".into(), unit: "W".into() },
            ],
        }
    }

    fn init(setup: MotorSetup, params: Vec<Param>) -> Result<(), String> {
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
        let given = params
            .into_iter()
            .map(|p| {
                let value = match p.value {
                    ParamValue::Scalar(v) => Value::Scalar(v),
                    ParamValue::Table(t) => Value::Table {
                        axes: t.axes.into_iter().map(|a| (a.name, a.unit, a.points)).collect(),
                        values: t.values,
                    },
                };
                (p.name, value)
            })
            .collect();
        let motor = params::resolve(&setup, given)?;
        MOTOR.with(|m| *m.borrow_mut() = Some(motor));
        Ok(())
    }

    fn step(input: MotorInput) -> Result<MotorOutput, String> {
        for (name, value) in [
            ("dt-s", input.dt_s),
            ("shaft-speed-rad-per-s", input.shaft_speed_rad_per_s),
            ("torque-request-nm", input.torque_request_nm),
        ] {
            if !value.is_finite() {
                return Err(format!("input {name} must be finite, got {value}"));
            }
        }
        MOTOR.with(|m| {
            let m = m.borrow();
            let motor = m.as_ref().ok_or("step called before a successful init")?;
            let o = motor.step(input.torque_request_nm, input.shaft_speed_rad_per_s);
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
        })
    }
}

export!(Component);
