//! `ecm-2rc-rust`: the two-RC equivalent-circuit pack of
//! `guest-models/SPEC.md` as a component of
//! `vehron:models/battery-model@0.2.0`, built on the `vehron-guest` SDK.
//!
//! - [`params`]: the setup and the scalar parameters (`PackSetup`, `EcmParams`).
//! - [`given`]: the tables and `report_heat` on top of the scalars.
//! - [`model`]: the physics (`Ecm2Rc`).
//! - this file: the description and the SDK's `Battery` trait.
//!
//! The component imports nothing (no WASI): it is a pure function of its
//! parameters, its state and its inputs.

pub mod given;
pub mod model;
pub mod params;
pub mod tables;

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_tables;

use vehron_guest::{BatteryInput, BatteryLimits, BatterySetup, BatteryState, ChannelSpec, ModelInfo, ParamSpec, Params, Provenance};

use given::{Axis, Value};
use model::{Ecm2Rc, StepInput, StepOutput};
use params::PackSetup;

/// The pack, once `init` has succeeded, and whether it reports its heat.
pub struct Pack {
    ecm: Ecm2Rc,
    report_heat: bool,
}

fn param_specs() -> Vec<ParamSpec> {
    let mut specs: Vec<ParamSpec> = params::param_infos().into_iter().map(|p| ParamSpec::scalar(p.name, p.unit, p.default_value, p.description)).collect();
    specs.push(ParamSpec::scalar(given::REPORT_HEAT, "1", 0.0, given::REPORT_HEAT_DESCRIPTION));
    let (n, u, a) = given::OCV_TABLE;
    specs.push(ParamSpec::table(n, u, a, false, given::OCV_TABLE_DESCRIPTION));
    let (n, u, a) = given::R0_TABLE;
    specs.push(ParamSpec::table(n, u, a, false, given::R0_TABLE_DESCRIPTION));
    specs
}

/// The given parameters in the form `given::resolve` takes.
fn given_values(params: &Params) -> Vec<(String, Value)> {
    let mut values: Vec<(String, Value)> = given::accepted_names().into_iter().filter_map(|name| params.given(name).map(|v| (name.to_string(), Value::Scalar(v)))).collect();
    for name in [given::OCV_TABLE.0, given::R0_TABLE.0] {
        if let Some(t) = params.table(name) {
            let axes = t.axes().iter().map(|a| Axis { name: a.name.clone(), unit: a.unit.clone(), points: a.points.clone() }).collect();
            values.push((name.to_string(), Value::Table { axes, values: t.values().to_vec() }));
        }
    }
    values
}

impl Pack {
    /// The state of `out`, with the pack's heat and channels.
    fn state(&self, out: &StepOutput) -> BatteryState {
        let (v1, v2) = self.ecm.rc_voltages();
        BatteryState {
            current_a: out.current_a,
            terminal_voltage_v: out.terminal_voltage_v,
            soc: out.soc,
            ocv_v: out.ocv_v,
            loss_power_w: out.loss_power_w,
            limits: BatteryLimits { max_discharge_power_w: out.max_discharge_power_w, max_charge_power_w: out.max_charge_power_w },
            heat_power_w: self.report_heat.then_some(out.loss_power_w),
            channels: vec![v1, v2],
        }
    }
}

impl vehron_guest::Battery for Pack {
    fn describe() -> ModelInfo {
        ModelInfo {
            name: "ecm-2rc-rust".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            description: "Two-RC-branch equivalent-circuit pack (OCV(SoC) with a tanh shape or an \
                          OCV table, series R0 or an R0(temperature, SoC) table, two RC \
                          polarisation branches), per VEHRON guest-models/SPEC.md."
                .into(),
            provenance: Provenance { author: "VEHRON-rs example models".into(), license: "Apache-2.0 OR MIT".into(), url: None },
            params: param_specs(),
            channels: vec![ChannelSpec::new("v_rc1", "V"), ChannelSpec::new("v_rc2", "V")],
        }
    }

    fn init(setup: &BatterySetup, params: &Params) -> Result<(Self, BatteryState), String> {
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
        let resolved = given::resolve(&setup, given_values(params))?;
        let mut ecm = Ecm2Rc::new(setup, resolved.params).with_tables(resolved.tables);
        ecm.update_r0(setup.ambient_temp_k);
        let pack = Pack { ecm, report_heat: resolved.report_heat };
        let rest = pack.state(&pack.ecm.rest());
        Ok((pack, rest))
    }

    fn step(&mut self, input: &BatteryInput) -> Result<BatteryState, String> {
        for (name, value) in [("ambient-temp-k", input.ambient_temp_k), ("pack-temp-k", input.pack_temp_k)] {
            if !value.is_finite() {
                return Err(format!("input {name} must be finite, got {value}"));
            }
        }
        self.ecm.update_r0(input.pack_temp_k);
        let out = self.ecm.step(&StepInput { dt_s: input.dt_s, power_demand_w: input.power_demand_w })?;
        Ok(self.state(&out))
    }
}

vehron_guest::export_battery!(Pack);
