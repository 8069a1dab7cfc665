//! Adapter for guests built against `vehron:models@0.1.x`
//! (`wit/since_v0.1.0`). One module per supported WIT version, Zed-style
//! (`since_v0_2_0.rs` is the next): its own bindings and conversions to
//! the core records, and a [`crate::slot::WitAdapter`] variant.
//!
//! What 0.1 lacks is filled in as "unknown": no provenance; scalar
//! parameters only (the host refuses a table before `init`); a 0.1
//! battery has no rest state or limits of its own (`WasmBattery` reports
//! the setup's rest state with both limits `f64::MAX`, so the engine does
//! not bound the first window, as before 0.2); channel values come from a
//! second guest call, `channels()`, after each `step`, as the 0.1
//! contract says.
//!
//! The two worlds are generated separately because each `bindgen!` emits
//! one world struct.

use vehron_core::slots::{self as core, SlotError};
use vehron_core::ParamValue;
use wasmtime::component::InstancePre;
use wasmtime::Store;

use crate::instance::State;
use crate::slot::{fill_channels, Battery, Guest, GuestPre, Hvac};

/// The exact WIT version the bindings are generated from (wasmtime
/// matches semver-compatible 0.1.x exports against it).
pub const VERSION: &str = "0.1.0";
/// Interface names this adapter implements.
pub const BATTERY_INTERFACE: &str = "vehron:models/battery@0.1.0";
pub const HVAC_INTERFACE: &str = "vehron:models/hvac@0.1.0";
pub const TYPES_INTERFACE: &str = "vehron:models/types@0.1.0";

pub mod battery_world {
    wasmtime::component::bindgen!({
        path: "../../wit/since_v0.1.0",
        world: "battery-model",
    });
}

pub mod hvac_world {
    wasmtime::component::bindgen!({
        path: "../../wit/since_v0.1.0",
        world: "hvac-model",
    });
}

pub use battery_world::exports::vehron::models::battery as wit_battery;
pub use hvac_world::exports::vehron::models::hvac as wit_hvac;

/// `describe`'s record and `init`'s parameters, the same in both worlds
/// but generated once per world.
macro_rules! types_conv {
    ($info:ident, $params:ident, $world:ident) => {
        fn $info(i: $world::vehron::models::types::ModelInfo) -> core::ModelInfo {
            core::ModelInfo {
                name: i.name,
                version: i.version,
                description: i.description,
                params: i
                    .params
                    .into_iter()
                    .map(|p| core::ParamSpec { name: p.name, unit: p.unit, shape: vehron_core::ParamShape::Scalar, default_value: Some(p.default_value), required: false, description: p.description })
                    .collect(),
                channels: i.channels.into_iter().map(|c| core::ChannelSpec { name: c.name, unit: c.unit }).collect(),
                provenance: None,
                kind: "wasm".into(),
                source: None,
                param_values: Vec::new(),
            }
        }

        /// Scalars only: tables were refused before `init`.
        fn $params(p: &[(String, ParamValue)]) -> Vec<$world::vehron::models::types::Param> {
            p.iter().filter_map(|(n, v)| Some($world::vehron::models::types::Param { name: n.clone(), value: v.as_scalar()? })).collect()
        }
    };
}

types_conv!(battery_info, battery_params, battery_world);
types_conv!(hvac_info, hvac_params, hvac_world);

/// The `GuestPre` / `Guest` pair of one world.
macro_rules! world_adapter {
    ($kind:ty, $bind:ident, $pre:ty, $bindings:ty, $getter:ident, $info:ident, $params:ident, $setup:ident, $input:ident, $output:ident) => {
        pub(crate) fn $bind(pre: InstancePre<State>) -> wasmtime::Result<Box<dyn GuestPre<$kind>>> {
            Ok(Box::new(<$pre>::new(pre)?))
        }

        impl GuestPre<$kind> for $pre {
            fn instantiate(&self, store: &mut Store<State>) -> wasmtime::Result<Box<dyn Guest<$kind>>> {
                Ok(Box::new(<$pre>::instantiate(self, store)?))
            }
        }

        impl Guest<$kind> for $bindings {
            fn describe(&self, store: &mut Store<State>) -> wasmtime::Result<core::ModelInfo> {
                self.$getter().call_describe(store).map($info)
            }

            fn init(
                &self,
                store: &mut Store<State>,
                setup: &<$kind as crate::slot::SlotKind>::Setup,
                params: &[(String, ParamValue)],
            ) -> wasmtime::Result<Result<Option<<$kind as crate::slot::SlotKind>::Output>, String>> {
                Ok(self.$getter().call_init(store, $setup(setup), &$params(params))?.map(|()| None))
            }

            /// `step`, then (when the model declares any) `channels`.
            #[inline]
            fn step(
                &self,
                store: &mut Store<State>,
                input: &<$kind as crate::slot::SlotKind>::Input,
                channels: &mut [f64],
            ) -> wasmtime::Result<Result<<$kind as crate::slot::SlotKind>::Output, SlotError>> {
                let out = match self.$getter().call_step(&mut *store, $input(input))? {
                    Ok(o) => $output(o),
                    Err(m) => return Ok(Err(SlotError::Guest(m))),
                };
                if channels.is_empty() {
                    return Ok(Ok(out));
                }
                let values = self.$getter().call_channels(store)?;
                Ok(fill_channels(&values, channels).map(|()| out))
            }
        }
    };
}

world_adapter!(
    Battery,
    bind_battery,
    battery_world::BatteryModelPre<State>,
    battery_world::BatteryModel,
    vehron_models_battery,
    battery_info,
    battery_params,
    battery_setup,
    battery_input,
    battery_output
);
world_adapter!(Hvac, bind_hvac, hvac_world::HvacModelPre<State>, hvac_world::HvacModel, vehron_models_hvac, hvac_info, hvac_params, hvac_setup, hvac_input, hvac_output);

#[inline]
pub fn battery_setup(s: &core::BatterySetup) -> wit_battery::BatterySetup {
    wit_battery::BatterySetup {
        capacity_ah: s.capacity_ah,
        nominal_voltage_v: s.nominal_voltage_v,
        internal_resistance_ohm: s.internal_resistance_ohm,
        soc_init: s.soc_init,
        soc_min: s.soc_min,
        soc_max: s.soc_max,
        max_charge_current_a: s.max_charge_current_a,
        max_discharge_current_a: s.max_discharge_current_a,
        ambient_temp_k: s.ambient_temp_k,
        dt_s: s.dt_s,
    }
}

#[inline]
pub fn battery_input(i: &core::BatteryInput) -> wit_battery::BatteryInput {
    wit_battery::BatteryInput { dt_s: i.dt_s, power_demand_w: i.power_demand_w, ambient_temp_k: i.ambient_temp_k, pack_temp_k: i.pack_temp_k, plugged_in: i.plugged_in }
}

#[inline]
pub fn battery_output(o: wit_battery::BatteryOutput) -> core::BatteryOutput {
    core::BatteryOutput {
        current_a: o.current_a,
        terminal_voltage_v: o.terminal_voltage_v,
        soc: o.soc,
        ocv_v: o.ocv_v,
        loss_power_w: o.loss_power_w,
        max_discharge_power_w: o.max_discharge_power_w,
        max_charge_power_w: o.max_charge_power_w,
        heat_w: None,
    }
}

#[inline]
pub fn hvac_setup(s: &core::HvacSetup) -> wit_hvac::HvacSetup {
    wit_hvac::HvacSetup { cabin_temp_init_k: s.cabin_temp_init_k, setpoint_k: s.setpoint_k, ambient_temp_k: s.ambient_temp_k, dt_s: s.dt_s }
}

#[inline]
pub fn hvac_input(i: &core::HvacInput) -> wit_hvac::HvacInput {
    wit_hvac::HvacInput {
        dt_s: i.dt_s,
        ambient_temp_k: i.ambient_temp_k,
        cabin_temp_k: i.cabin_temp_k,
        vehicle_speed_m_per_s: i.vehicle_speed_ms,
        solar_irradiance_w_per_m2: i.solar_irradiance_wm2,
        occupants: i.occupants,
        setpoint_k: i.setpoint_k,
    }
}

#[inline]
pub fn hvac_output(o: wit_hvac::HvacOutput) -> core::HvacOutput {
    core::HvacOutput { electrical_power_w: o.electrical_power_w, thermal_power_w: o.thermal_power_w, cabin_temp_k: o.cabin_temp_k }
}
