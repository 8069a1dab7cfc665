//! `heat-pump-rust`: a cabin heat pump with a PTC back-up heater, as a
//! component of the WIT world `vehron:models/hvac-model@0.2.0`, built on
//! the `vehron-guest` SDK.
//!
//! - [`params`]: the parameter table and checks (`HvacParams`).
//! - [`model`]: the cabin and the heat pump (`step`, `heating_cop`).
//! - this file: the description and the SDK's `Hvac` trait.
//!
//! The cabin is the lumped one of the native `cabin_load` model; the
//! controller asks for `C*(T_set - T_cab)/tau - Q_pass`, clipped to the
//! rated thermal power (no dead band). Heating runs on the heat pump, with
//! `COP = clamp(carnot_fraction * T_sink/(T_sink - T_amb), cop_min, cop_max)`
//! and `T_sink = T_cab + condenser_approach_k`, or on a PTC heater (COP 1)
//! when the ambient is below `ptc_cutoff_c`. Cooling has a constant COP.
//! The component imports nothing (no WASI).

pub mod model;
pub mod params;

#[cfg(test)]
mod tests;

use vehron_guest::{ChannelSpec, HvacInput, HvacOutput, HvacSetup, ModelInfo, ParamSpec, Params, Provenance};

use params::HvacParams;

/// The resolved parameters are the whole state: the cabin temperature
/// comes with every input.
pub struct HeatPump(HvacParams);

impl vehron_guest::Hvac for HeatPump {
    fn describe() -> ModelInfo {
        ModelInfo {
            name: "heat-pump-rust".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            description: "Lumped cabin (as the native cabin_load) conditioned by a heat pump whose \
                          heating COP is a fraction of the Carnot COP, clipped to [cop_min, \
                          cop_max], with a PTC heater (COP 1) below ptc_cutoff_c."
                .into(),
            provenance: Provenance { author: "VEHRON-rs example models".into(), license: "Apache-2.0 OR MIT".into(), url: None },
            params: params::param_infos().into_iter().map(|p| ParamSpec::scalar(p.name, p.unit, p.default_value, p.description)).collect(),
            channels: vec![ChannelSpec::new("cop", "1"), ChannelSpec::new("q_hvac", "W")],
        }
    }

    fn init(setup: &HvacSetup, params: &Params) -> Result<Self, String> {
        for (name, value) in [("cabin-temp-init-k", setup.cabin_temp_init_k), ("setpoint-k", setup.setpoint_k), ("ambient-temp-k", setup.ambient_temp_k), ("dt-s", setup.dt_s)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(format!("setup {name} must be finite and > 0, got {value}"));
            }
        }
        // The SDK has checked the names; `resolve` checks the ranges.
        let given: Vec<(String, f64)> = params::param_infos().into_iter().filter_map(|p| params.given(p.name).map(|v| (p.name.to_string(), v))).collect();
        HvacParams::resolve(&given).map(HeatPump)
    }

    fn step(&mut self, input: &HvacInput) -> Result<HvacOutput, String> {
        let input = model::StepInput {
            dt_s: input.dt_s,
            ambient_temp_k: input.ambient_temp_k,
            cabin_temp_k: input.cabin_temp_k,
            vehicle_speed_m_per_s: input.vehicle_speed_m_per_s,
            solar_irradiance_w_per_m2: input.solar_irradiance_w_per_m2,
            occupants: input.occupants,
            setpoint_k: input.setpoint_k,
        };
        let out = model::step(&self.0, &input)?;
        Ok(HvacOutput { electrical_power_w: out.electrical_power_w, thermal_power_w: out.thermal_power_w, cabin_temp_k: out.cabin_temp_k, channels: vec![out.cop, out.thermal_power_w] })
    }
}

vehron_guest::export_hvac!(HeatPump);
