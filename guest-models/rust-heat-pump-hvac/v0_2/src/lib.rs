//! `heat-pump-rust` 0.2: the heat pump of `../src` (same `model.rs` and
//! `params.rs`, same physics as the 0.1.0 build) as a component of
//! `vehron:models/hvac-model@0.2.0`: provenance in `describe`, every
//! parameter a scalar, and the channels (`cop`, `q_hvac`) in each output.

#[path = "../../src/model.rs"]
pub mod model;
#[path = "../../src/params.rs"]
pub mod params;

#[cfg(test)]
#[path = "../../src/tests.rs"]
mod tests_v0_1;

use std::cell::RefCell;

use exports::vehron::models::hvac::{Guest, HvacInput, HvacOutput, HvacSetup};
use vehron::models::types::{ChannelSpec, ModelInfo, Param, ParamKind, ParamSpec, ParamValue, Provenance};

use params::HvacParams;

wit_bindgen::generate!({
    path: "../../../wit/since_v0.2.0",
    world: "hvac-model",
});

thread_local! {
    static PARAMS: RefCell<Option<HvacParams>> = const { RefCell::new(None) };
}

struct Component;

impl Guest for Component {
    fn describe() -> ModelInfo {
        ModelInfo {
            name: "heat-pump-rust".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            description: "Lumped cabin (as the native cabin_load) conditioned by a heat pump whose \
                          heating COP is a fraction of the Carnot COP, clipped to [cop_min, \
                          cop_max], with a PTC heater (COP 1) below ptc_cutoff_c."
                .into(),
            provenance: Provenance {
                author: "VEHRON-rs example models".into(),
                license: "Apache-2.0 OR MIT".into(),
                url: None,
            },
            params: params::param_infos()
                .into_iter()
                .map(|p| ParamSpec {
                    name: p.name.into(),
                    unit: p.unit.into(),
                    kind: ParamKind::Scalar(p.default_value),
                    description: p.description.into(),
                })
                .collect(),
            channels: vec![
                ChannelSpec { name: "cop".into(), unit: "1".into() },
                ChannelSpec { name: "q_hvac".into(), unit: "W".into() },
            ],
        }
    }

    fn init(setup: HvacSetup, params: Vec<Param>) -> Result<(), String> {
        for (name, value) in [
            ("cabin-temp-init-k", setup.cabin_temp_init_k),
            ("setpoint-k", setup.setpoint_k),
            ("ambient-temp-k", setup.ambient_temp_k),
            ("dt-s", setup.dt_s),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(format!("setup {name} must be finite and > 0, got {value}"));
            }
        }
        let mut given = Vec::with_capacity(params.len());
        for p in params {
            match p.value {
                ParamValue::Scalar(v) => given.push((p.name, v)),
                ParamValue::Table(_) => return Err(format!("parameter '{}' is a number, not a table", p.name)),
            }
        }
        let params = HvacParams::resolve(&given)?;
        PARAMS.with(|s| *s.borrow_mut() = Some(params));
        Ok(())
    }

    fn step(input: HvacInput) -> Result<HvacOutput, String> {
        let input = model::StepInput {
            dt_s: input.dt_s,
            ambient_temp_k: input.ambient_temp_k,
            cabin_temp_k: input.cabin_temp_k,
            vehicle_speed_m_per_s: input.vehicle_speed_m_per_s,
            solar_irradiance_w_per_m2: input.solar_irradiance_w_per_m2,
            occupants: input.occupants,
            setpoint_k: input.setpoint_k,
        };
        PARAMS.with(|s| {
            let s = s.borrow();
            let params = s.as_ref().ok_or("step called before a successful init")?;
            let out = model::step(params, &input)?;
            Ok(HvacOutput {
                electrical_power_w: out.electrical_power_w,
                thermal_power_w: out.thermal_power_w,
                cabin_temp_k: out.cabin_temp_k,
                channels: vec![out.cop, out.thermal_power_w],
            })
        })
    }
}

export!(Component);
