//! `ecm-2rc-rust`: the two-RC-branch equivalent-circuit battery of
//! `guest-models/SPEC.md` as a component of the WIT world
//! `vehron:models/battery-model@0.1.0`.
//!
//! - [`params`]: the setup and parameter checks (`PackSetup`, `EcmParams`).
//! - [`model`]: the physics (`Ecm2Rc`, `solve_current`).
//! - this file: the glue between the generated bindings and the model.
//!
//! The component imports nothing (no WASI): it is a pure function of its
//! parameters, its state and its inputs.

#[allow(unexpected_cfgs)] pub mod model;
pub mod params;

#[cfg(test)]
mod tests;

use std::cell::RefCell;

use exports::vehron::models::battery::{BatteryInput, BatteryOutput, BatterySetup, Guest};
use vehron::models::types::{ChannelSpec, ModelInfo, Param, ParamSpec};

use model::{Ecm2Rc, StepInput};
use params::{EcmParams, PackSetup};

wit_bindgen::generate!({
    path: "../../wit/since_v0.1.0",
    world: "battery-model",
});

thread_local! {
    /// The pack, once `init` has succeeded.
    static PACK: RefCell<Option<Ecm2Rc>> = const { RefCell::new(None) };
}

struct Component;

impl Guest for Component {
    fn describe() -> ModelInfo {
        ModelInfo {
            name: "ecm-2rc-rust".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            description: "Two-RC-branch equivalent-circuit pack (OCV(SoC) with a tanh shape, \
                          series R0, two RC polarisation branches), per VEHRON guest-models/SPEC.md."
                .into(),
            params: params::param_infos()
                .into_iter()
                .map(|p| ParamSpec {
                    name: p.name.into(),
                    unit: p.unit.into(),
                    default_value: p.default_value,
                    description: p.description.into(),
                })
                .collect(),
            channels: vec![
                ChannelSpec { name: "v_rc1".into(), unit: "V".into() },
                ChannelSpec { name: "v_rc2".into(), unit: "V".into() },
            ],
        }
    }

    fn init(setup: BatterySetup, params: Vec<Param>) -> Result<(), String> {
        let setup = PackSetup {
            capacity_ah: setup.capacity_ah,
            nominal_voltage_v: setup.nominal_voltage_v,
            internal_resistance_ohm: setup.internal_resistance_ohm,
            soc_init: setup.soc_init,
            soc_min: setup.soc_min,
            soc_max: setup.soc_max,
            max_charge_current_a: setup.max_charge_current_a,
            max_discharge_current_a: setup.max_discharge_current_a,
            ambient_temp_k: setup.ambient_temp_k,
            dt_s: setup.dt_s,
        };
        setup.validate()?;
        let given: Vec<(String, f64)> = params.into_iter().map(|p| (p.name, p.value)).collect();
        let params = EcmParams::resolve(&setup, &given)?;
        PACK.with(|pack| *pack.borrow_mut() = Some(Ecm2Rc::new(setup, params)));
        Ok(())
    }

    fn step(input: BatteryInput) -> Result<BatteryOutput, String> {
        for (name, value) in [
            ("ambient-temp-k", input.ambient_temp_k),
            ("pack-temp-k", input.pack_temp_k),
        ] {
            if !value.is_finite() {
                return Err(format!("input {name} must be finite, got {value}"));
            }
        }
        let input = StepInput {
            dt_s: input.dt_s,
            power_demand_w: input.power_demand_w,
        };
        PACK.with(|pack| {
            let mut pack = pack.borrow_mut();
            let pack = pack
                .as_mut()
                .ok_or("step called before a successful init")?;
            let out = pack.step(&input)?;
            Ok(BatteryOutput {
                current_a: out.current_a,
                terminal_voltage_v: out.terminal_voltage_v,
                soc: out.soc,
                ocv_v: out.ocv_v,
                loss_power_w: out.loss_power_w,
                max_discharge_power_w: out.max_discharge_power_w,
                max_charge_power_w: out.max_charge_power_w,
            })
        })
    }

    fn channels() -> Vec<f64> {
        PACK.with(|pack| match pack.borrow().as_ref() {
            Some(pack) => {
                let (v1, v2) = pack.rc_voltages();
                vec![v1, v2]
            }
            None => vec![0.0, 0.0],
        })
    }
}

export!(Component);
