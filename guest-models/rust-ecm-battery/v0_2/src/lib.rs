//! `ecm-2rc-rust` 0.2: the two-RC equivalent-circuit pack of
//! `guest-models/SPEC.md` as a component of `vehron:models/battery-model@0.2.0`.
//!
//! The model is the 0.1.0 crate's (`../src/model.rs`, `params.rs`,
//! `tables.rs`, compiled here with the `tables` feature); this crate is
//! only the 0.2.0 binding: the optional OCV and R0 tables, `report_heat`,
//! provenance, the rest state with its limits from `init`, and the channels
//! in every state. Without tables and with `report_heat` 0 every state
//! equals the 0.1.0 build's output.

#[path = "../../src/model.rs"]
pub mod model;
#[path = "../../src/params.rs"]
pub mod params;
pub mod params_v0_2;
#[path = "../../src/tables.rs"]
pub mod tables;

#[cfg(test)]
#[path = "../../src/tests.rs"]
mod tests_v0_1;
#[cfg(test)]
mod tests;

use std::cell::RefCell;

use exports::vehron::models::battery::{BatteryInput, BatteryLimits, BatterySetup, BatteryState, Guest};
use vehron::models::types::{
    AxisSpec, ChannelSpec, ModelInfo, Param, ParamKind, ParamSpec, ParamValue, Provenance, TableSpec,
};

use model::{Ecm2Rc, StepInput, StepOutput};
use params::PackSetup;
use params_v0_2::{Axis, Value};

wit_bindgen::generate!({
    path: "../../../wit/since_v0.2.0",
    world: "battery-model",
});

/// The pack, once `init` has succeeded, and whether it reports its heat.
struct Pack {
    ecm: Ecm2Rc,
    report_heat: bool,
}

thread_local! {
    static PACK: RefCell<Option<Pack>> = const { RefCell::new(None) };
}

struct Component;

fn table_spec(name: &str, unit: &str, axes: &[(&str, &str)], description: &str) -> ParamSpec {
    ParamSpec {
        name: name.into(),
        unit: unit.into(),
        kind: ParamKind::Table(TableSpec {
            axes: axes.iter().map(|(n, u)| AxisSpec { name: (*n).into(), unit: (*u).into() }).collect(),
            required: false,
        }),
        description: description.into(),
    }
}

fn param_specs() -> Vec<ParamSpec> {
    let mut specs: Vec<ParamSpec> = params::param_infos()
        .into_iter()
        .map(|p| ParamSpec {
            name: p.name.into(),
            unit: p.unit.into(),
            kind: ParamKind::Scalar(p.default_value),
            description: p.description.into(),
        })
        .collect();
    specs.push(ParamSpec {
        name: params_v0_2::REPORT_HEAT.into(),
        unit: "1".into(),
        kind: ParamKind::Scalar(0.0),
        description: params_v0_2::REPORT_HEAT_DESCRIPTION.into(),
    });
    let (n, u, a) = params_v0_2::OCV_TABLE;
    specs.push(table_spec(n, u, a, params_v0_2::OCV_TABLE_DESCRIPTION));
    let (n, u, a) = params_v0_2::R0_TABLE;
    specs.push(table_spec(n, u, a, params_v0_2::R0_TABLE_DESCRIPTION));
    specs
}

fn value_of(value: ParamValue) -> Value {
    match value {
        ParamValue::Scalar(v) => Value::Scalar(v),
        ParamValue::Table(t) => Value::Table {
            axes: t.axes.into_iter().map(|a| Axis { name: a.name, unit: a.unit, points: a.points }).collect(),
            values: t.values,
        },
    }
}

/// The WIT state of `out`, with the pack's heat and channels.
fn state(pack: &Pack, out: &StepOutput) -> BatteryState {
    let (v1, v2) = pack.ecm.rc_voltages();
    BatteryState {
        current_a: out.current_a,
        terminal_voltage_v: out.terminal_voltage_v,
        soc: out.soc,
        ocv_v: out.ocv_v,
        loss_power_w: out.loss_power_w,
        limits: BatteryLimits {
            max_discharge_power_w: out.max_discharge_power_w,
            max_charge_power_w: out.max_charge_power_w,
        },
        heat_power_w: pack.report_heat.then_some(out.loss_power_w),
        channels: vec![v1, v2],
    }
}

impl Guest for Component {
    fn describe() -> ModelInfo {
        ModelInfo {
            name: "ecm-2rc-rust".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            description: "Two-RC-branch equivalent-circuit pack (OCV(SoC) with a tanh shape or an \
                          OCV table, series R0 or an R0(temperature, SoC) table, two RC \
                          polarisation branches), per VEHRON guest-models/SPEC.md."
                .into(),
            provenance: Provenance {
                author: "VEHRON-rs example models".into(),
                license: "Apache-2.0 OR MIT".into(),
                url: None,
            },
            params: param_specs(),
            channels: vec![
                ChannelSpec { name: "v_rc1".into(), unit: "V".into() },
                ChannelSpec { name: "v_rc2".into(), unit: "V".into() },
            ],
        }
    }

    fn init(setup: BatterySetup, params: Vec<Param>) -> Result<BatteryState, String> {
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
        let given = params.into_iter().map(|p| (p.name, value_of(p.value))).collect();
        let resolved = params_v0_2::resolve(&setup, given)?;
        let mut ecm = Ecm2Rc::new(setup, resolved.params).with_tables(resolved.tables);
        ecm.update_r0(setup.ambient_temp_k);
        let pack = Pack { ecm, report_heat: resolved.report_heat };
        let rest = state(&pack, &pack.ecm.rest());
        PACK.with(|p| *p.borrow_mut() = Some(pack));
        Ok(rest)
    }

    fn step(input: BatteryInput) -> Result<BatteryState, String> {
        for (name, value) in [("ambient-temp-k", input.ambient_temp_k), ("pack-temp-k", input.pack_temp_k)] {
            if !value.is_finite() {
                return Err(format!("input {name} must be finite, got {value}"));
            }
        }
        let step = StepInput { dt_s: input.dt_s, power_demand_w: input.power_demand_w };
        PACK.with(|pack| {
            let mut pack = pack.borrow_mut();
            let pack = pack.as_mut().ok_or("step called before a successful init")?;
            pack.ecm.update_r0(input.pack_temp_k);
            let out = pack.ecm.step(&step)?;
            Ok(state(pack, &out))
        })
    }
}

export!(Component);
