//! The battery slot (`vehron:models/battery-model@0.2.0`): the records in
//! plain Rust, the [`Battery`] trait and [`export_battery!`](crate::export_battery).

use crate::{ModelInfo, Params};

/// The pack data every battery model gets from the vehicle YAML, in SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatterySetup {
    /// Pack capacity, Ah.
    pub capacity_ah: f64,
    /// Nominal pack voltage, V.
    pub nominal_voltage_v: f64,
    /// Pack internal resistance from the vehicle file, ohm.
    pub internal_resistance_ohm: f64,
    /// SoC at the start of the run.
    pub soc_init: f64,
    /// Lower end of the usable SoC window.
    pub soc_min: f64,
    /// Upper end of the usable SoC window.
    pub soc_max: f64,
    /// Magnitudes, > 0.
    pub max_charge_current_a: f64,
    pub max_discharge_current_a: f64,
    /// Ambient temperature, K.
    pub ambient_temp_k: f64,
    /// The model's own step: rate divisor × master dt.
    pub dt_s: f64,
}

/// What the host asks of the pack over one window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatteryInput {
    /// Length of this window, s.
    pub dt_s: f64,
    /// Net power asked of the terminals: + discharges, - charges.
    pub power_demand_w: f64,
    /// Ambient temperature, K.
    pub ambient_temp_k: f64,
    /// Pack temperature from the host's thermal model, K.
    pub pack_temp_k: f64,
    /// Whether the vehicle is on a charger.
    pub plugged_in: bool,
}

/// What the pack can give and take over the next window at its
/// terminals, both >= 0. The engine never asks for more.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BatteryLimits {
    /// Largest power the pack can give, W.
    pub max_discharge_power_w: f64,
    /// Largest power the pack can take, W.
    pub max_charge_power_w: f64,
}

/// The pack after a window (or at rest, from `init`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BatteryState {
    /// + discharge.
    pub current_a: f64,
    /// Terminal voltage, V.
    pub terminal_voltage_v: f64,
    /// SoC after the window.
    pub soc: f64,
    /// Open-circuit voltage, V.
    pub ocv_v: f64,
    /// Internal loss power over the window.
    pub loss_power_w: f64,
    /// What the pack can give and take over the next window.
    pub limits: BatteryLimits,
    /// Heat generated in the pack, W; `None` keeps the host's estimate.
    pub heat_power_w: Option<f64>,
    /// The channels declared in [`ModelInfo::channels`], same order.
    pub channels: Vec<f64>,
}

/// A battery model. The host calls `describe`, then `init` once, then
/// `step` once per battery window with the window-averaged power demand.
/// It must deliver any demand within the limits its last state reported.
pub trait Battery: Sized + 'static {
    /// Name, version, provenance, parameters and channels.
    fn describe() -> ModelInfo;
    /// The model and the pack at rest (SoC, OCV, the limits of the first
    /// window). `params` has been checked against `describe().params`.
    fn init(setup: &BatterySetup, params: &Params) -> Result<(Self, BatteryState), String>;
    /// Advances one window. An `Err` stops the run with its message.
    fn step(&mut self, input: &BatteryInput) -> Result<BatteryState, String>;
}

/// Exports a [`Battery`] as the component's `battery` interface:
/// `vehron_guest::export_battery!(MyPack);` once, in the crate root.
#[macro_export]
macro_rules! export_battery {
    ($model:ty) => {
        // Checked on every target, so a host `cargo test` catches a type
        // that does not implement the trait.
        const _: fn() = || {
            fn implements<T: $crate::Battery>() {}
            implements::<$model>();
        };
        // The exports exist only in the wasm module: a host cdylib cannot
        // carry their names (`vehron:models/...#step`) in a linker script.
        #[cfg(target_arch = "wasm32")]
        const _: () = {
            use $crate::__private::battery_bindings::exports::vehron::models::battery as __wit;
            struct __VehronBattery;
            ::std::thread_local! {
                static __MODEL: ::core::cell::RefCell<::core::option::Option<$model>> =
                    const { ::core::cell::RefCell::new(::core::option::Option::None) };
            }
            impl __wit::Guest for __VehronBattery {
                fn describe() -> $crate::__private::battery_bindings::vehron::models::types::ModelInfo {
                    $crate::__private::battery_types::model_info(<$model as $crate::Battery>::describe())
                }
                fn init(
                    setup: __wit::BatterySetup,
                    params: ::std::vec::Vec<$crate::__private::battery_bindings::vehron::models::types::Param>,
                ) -> ::core::result::Result<__wit::BatteryState, ::std::string::String> {
                    let (model, state) = $crate::__private::battery_init::<$model>(setup, params)?;
                    __MODEL.with(|m| *m.borrow_mut() = ::core::option::Option::Some(model));
                    ::core::result::Result::Ok(state)
                }
                fn step(input: __wit::BatteryInput) -> ::core::result::Result<__wit::BatteryState, ::std::string::String> {
                    __MODEL.with(|m| match m.borrow_mut().as_mut() {
                        ::core::option::Option::Some(model) => $crate::__private::battery_step(model, input),
                        ::core::option::Option::None => ::core::result::Result::Err($crate::__private::NOT_INITIALISED.into()),
                    })
                }
            }
    $crate::__private::battery_bindings::export_world!(__VehronBattery with_types_in $crate::__private::battery_bindings);
        };
    };
}

/// Field-by-field mapping between the generated records and the SDK's.
pub(crate) mod glue {
    use super::{Battery, BatteryInput, BatterySetup, BatteryState};
    use crate::__private::battery_bindings::exports::vehron::models::battery as wit;
    use crate::__private::battery_bindings::vehron::models::types::Param;
    use crate::Params;

    /// `init` as the export macro calls it: records in, checked params, records out.
    pub fn battery_init<T: Battery>(setup: wit::BatterySetup, given: Vec<Param>) -> Result<(T, wit::BatteryState), String> {
        let setup = BatterySetup {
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
        let params = Params::new(&T::describe().params, crate::__private::battery_types::params(given))?;
        let (model, state) = T::init(&setup, &params)?;
        Ok((model, to_wit(state)))
    }

    /// `step` as the export macro calls it.
    pub fn battery_step<T: Battery>(model: &mut T, input: wit::BatteryInput) -> Result<wit::BatteryState, String> {
        let input = BatteryInput { dt_s: input.dt_s, power_demand_w: input.power_demand_w, ambient_temp_k: input.ambient_temp_k, pack_temp_k: input.pack_temp_k, plugged_in: input.plugged_in };
        model.step(&input).map(to_wit)
    }

    fn to_wit(s: BatteryState) -> wit::BatteryState {
        wit::BatteryState {
            current_a: s.current_a,
            terminal_voltage_v: s.terminal_voltage_v,
            soc: s.soc,
            ocv_v: s.ocv_v,
            loss_power_w: s.loss_power_w,
            limits: wit::BatteryLimits { max_discharge_power_w: s.limits.max_discharge_power_w, max_charge_power_w: s.limits.max_charge_power_w },
            heat_power_w: s.heat_power_w,
            channels: s.channels,
        }
    }
}
