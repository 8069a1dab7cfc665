//! Adapter for guests built against `vehron:models@0.2.x`
//! (`wit/since_v0.2.0`): table parameters, provenance, the battery's
//! limits and heat in its state, channel values in every step result, and
//! the motor slot.
//!
//! Each world gets its own `bindgen!` (one world struct each); the hvac
//! and motor worlds reuse the battery world's `types` so the conversions
//! below exist once.

use vehron_core::slots::{self as core, SlotError};
use vehron_core::{AxisSpec, ParamShape, ParamValue, Table, TableAxis};
use wasmtime::component::InstancePre;
use wasmtime::Store;

use crate::instance::State;
use crate::slot::{fill_channels, Battery, Guest, GuestPre, Hvac, Motor, SlotKind};

/// The exact WIT version the bindings are generated from (wasmtime
/// matches semver-compatible 0.2.x exports against it).
pub const VERSION: &str = "0.2.0";
pub const TYPES_INTERFACE: &str = "vehron:models/types@0.2.0";

pub mod battery_world {
    wasmtime::component::bindgen!({
        path: "../../wit/since_v0.2.0",
        world: "battery-model",
    });
}

pub mod hvac_world {
    wasmtime::component::bindgen!({
        path: "../../wit/since_v0.2.0",
        world: "hvac-model",
        with: { "vehron:models/types": super::battery_world::vehron::models::types },
    });
}

pub mod motor_world {
    wasmtime::component::bindgen!({
        path: "../../wit/since_v0.2.0",
        world: "motor-model",
        with: { "vehron:models/types": super::battery_world::vehron::models::types },
    });
}

use battery_world::exports::vehron::models::battery as wit_battery;
use battery_world::vehron::models::types as wit;
use hvac_world::exports::vehron::models::hvac as wit_hvac;
use motor_world::exports::vehron::models::motor as wit_motor;

fn model_info(i: wit::ModelInfo) -> core::ModelInfo {
    core::ModelInfo {
        name: i.name,
        version: i.version,
        description: i.description,
        params: i.params.into_iter().map(param_spec).collect(),
        channels: i.channels.into_iter().map(|c| core::ChannelSpec { name: c.name, unit: c.unit }).collect(),
        provenance: Some(core::Provenance { author: i.provenance.author, license: i.provenance.license, url: i.provenance.url }),
        kind: "wasm".into(),
        source: None,
        param_values: Vec::new(),
    }
}

fn param_spec(p: wit::ParamSpec) -> core::ParamSpec {
    let (shape, default_value, required) = match p.kind {
        wit::ParamKind::Scalar(d) => (ParamShape::Scalar, Some(d), false),
        wit::ParamKind::Table(t) => (ParamShape::Table(t.axes.into_iter().map(|a| AxisSpec { name: a.name, unit: a.unit }).collect()), None, t.required),
    };
    core::ParamSpec { name: p.name, unit: p.unit, shape, default_value, required, description: p.description }
}

fn params(given: &[(String, ParamValue)]) -> Vec<wit::Param> {
    given.iter().map(|(name, v)| wit::Param { name: name.clone(), value: param_value(v) }).collect()
}

fn param_value(v: &ParamValue) -> wit::ParamValue {
    match v {
        ParamValue::Scalar(x) => wit::ParamValue::Scalar(*x),
        ParamValue::Table(t) => wit::ParamValue::Table(table(t)),
    }
}

fn table(t: &Table) -> wit::Table {
    let axis = |a: &TableAxis| wit::TableAxis { name: a.name.clone(), unit: a.unit.clone(), points: a.points.clone() };
    wit::Table { axes: t.axes.iter().map(axis).collect(), values: t.values.clone() }
}

/// The `GuestPre` of one world, and its `bind` function.
macro_rules! world_pre {
    ($kind:ty, $bind:ident, $pre:ty) => {
        pub(crate) fn $bind(pre: InstancePre<State>) -> wasmtime::Result<Box<dyn GuestPre<$kind>>> {
            Ok(Box::new(<$pre>::new(pre)?))
        }

        impl GuestPre<$kind> for $pre {
            fn instantiate(&self, store: &mut Store<State>) -> wasmtime::Result<Box<dyn Guest<$kind>>> {
                Ok(Box::new(<$pre>::instantiate(self, store)?))
            }
        }
    };
}

world_pre!(Battery, bind_battery, battery_world::BatteryModelPre<State>);
world_pre!(Hvac, bind_hvac, hvac_world::HvacModelPre<State>);
world_pre!(Motor, bind_motor, motor_world::MotorModelPre<State>);

type Setup<S> = <S as SlotKind>::Setup;
type Input<S> = <S as SlotKind>::Input;
type Output<S> = <S as SlotKind>::Output;

impl Guest<Battery> for battery_world::BatteryModel {
    fn describe(&self, store: &mut Store<State>) -> wasmtime::Result<core::ModelInfo> {
        self.vehron_models_battery().call_describe(store).map(model_info)
    }

    /// A 0.2 battery states its rest state (and the first window's limits)
    /// itself; its channel values at rest are not recorded.
    fn init(&self, store: &mut Store<State>, setup: &Setup<Battery>, given: &[(String, ParamValue)]) -> wasmtime::Result<Result<Option<Output<Battery>>, String>> {
        let r = self.vehron_models_battery().call_init(store, battery_setup(setup), &params(given))?;
        Ok(r.map(|s| Some(battery_state(&s))))
    }

    #[inline]
    fn step(&self, store: &mut Store<State>, input: &Input<Battery>, channels: &mut [f64]) -> wasmtime::Result<Result<Output<Battery>, SlotError>> {
        Ok(match self.vehron_models_battery().call_step(store, battery_input(input))? {
            Ok(s) => fill_channels(&s.channels, channels).map(|()| battery_state(&s)),
            Err(m) => Err(SlotError::Guest(m)),
        })
    }
}

impl Guest<Hvac> for hvac_world::HvacModel {
    fn describe(&self, store: &mut Store<State>) -> wasmtime::Result<core::ModelInfo> {
        self.vehron_models_hvac().call_describe(store).map(model_info)
    }

    fn init(&self, store: &mut Store<State>, setup: &Setup<Hvac>, given: &[(String, ParamValue)]) -> wasmtime::Result<Result<Option<Output<Hvac>>, String>> {
        let s = wit_hvac::HvacSetup { cabin_temp_init_k: setup.cabin_temp_init_k, setpoint_k: setup.setpoint_k, ambient_temp_k: setup.ambient_temp_k, dt_s: setup.dt_s };
        Ok(self.vehron_models_hvac().call_init(store, s, &params(given))?.map(|()| None))
    }

    #[inline]
    fn step(&self, store: &mut Store<State>, i: &Input<Hvac>, channels: &mut [f64]) -> wasmtime::Result<Result<Output<Hvac>, SlotError>> {
        let input = wit_hvac::HvacInput {
            dt_s: i.dt_s,
            ambient_temp_k: i.ambient_temp_k,
            cabin_temp_k: i.cabin_temp_k,
            vehicle_speed_m_per_s: i.vehicle_speed_ms,
            solar_irradiance_w_per_m2: i.solar_irradiance_wm2,
            occupants: i.occupants,
            setpoint_k: i.setpoint_k,
        };
        Ok(match self.vehron_models_hvac().call_step(store, input)? {
            Ok(o) => fill_channels(&o.channels, channels).map(|()| core::HvacOutput { electrical_power_w: o.electrical_power_w, thermal_power_w: o.thermal_power_w, cabin_temp_k: o.cabin_temp_k }),
            Err(m) => Err(SlotError::Guest(m)),
        })
    }
}

impl Guest<Motor> for motor_world::MotorModel {
    fn describe(&self, store: &mut Store<State>) -> wasmtime::Result<core::ModelInfo> {
        self.vehron_models_motor().call_describe(store).map(model_info)
    }

    fn init(&self, store: &mut Store<State>, setup: &Setup<Motor>, given: &[(String, ParamValue)]) -> wasmtime::Result<Result<Option<Output<Motor>>, String>> {
        Ok(self.vehron_models_motor().call_init(store, motor_setup(setup), &params(given))?.map(|()| None))
    }

    #[inline]
    fn step(&self, store: &mut Store<State>, i: &Input<Motor>, channels: &mut [f64]) -> wasmtime::Result<Result<Output<Motor>, SlotError>> {
        let input = wit_motor::MotorInput {
            dt_s: i.dt_s,
            shaft_speed_rad_per_s: i.speed_rads,
            torque_request_nm: i.torque_request_nm,
            dc_bus_voltage_v: i.dc_bus_voltage_v,
            motor_temp_k: i.motor_temp_k,
            coolant_temp_k: i.coolant_temp_k,
            ambient_temp_k: i.ambient_temp_k,
        };
        Ok(match self.vehron_models_motor().call_step(store, input)? {
            Ok(o) => fill_channels(&o.channels, channels).map(|()| motor_output(&o)),
            Err(m) => Err(SlotError::Guest(m)),
        })
    }
}

fn battery_setup(s: &core::BatterySetup) -> wit_battery::BatterySetup {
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
fn battery_input(i: &core::BatteryInput) -> wit_battery::BatteryInput {
    wit_battery::BatteryInput { dt_s: i.dt_s, power_demand_w: i.power_demand_w, ambient_temp_k: i.ambient_temp_k, pack_temp_k: i.pack_temp_k, plugged_in: i.plugged_in }
}

#[inline]
fn battery_state(s: &wit_battery::BatteryState) -> core::BatteryOutput {
    core::BatteryOutput {
        current_a: s.current_a,
        terminal_voltage_v: s.terminal_voltage_v,
        soc: s.soc,
        ocv_v: s.ocv_v,
        loss_power_w: s.loss_power_w,
        max_discharge_power_w: s.limits.max_discharge_power_w,
        max_charge_power_w: s.limits.max_charge_power_w,
        heat_w: s.heat_power_w,
    }
}

fn motor_setup(s: &core::MotorSetup) -> wit_motor::MotorSetup {
    wit_motor::MotorSetup {
        peak_power_w: s.peak_power_w,
        peak_torque_nm: s.peak_torque_nm,
        max_speed_rad_per_s: s.max_speed_rads,
        base_speed_rad_per_s: s.base_speed_rads,
        max_regen_power_w: s.max_regen_power_w,
        max_regen_torque_nm: s.max_regen_torque_nm,
        inverter_efficiency: s.inverter_efficiency,
        ambient_temp_k: s.ambient_temp_k,
        dt_s: s.dt_s,
    }
}

#[inline]
fn motor_output(o: &wit_motor::MotorOutput) -> core::MotorOutput {
    core::MotorOutput {
        torque_nm: o.torque_nm,
        efficiency: o.efficiency,
        dc_power_w: o.dc_power_w,
        motor_loss_w: o.motor_loss_power_w,
        inverter_loss_w: o.inverter_loss_power_w,
        max_motoring_torque_nm: o.max_motoring_torque_nm,
        max_generating_torque_nm: o.max_generating_torque_nm,
    }
}
