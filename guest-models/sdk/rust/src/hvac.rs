//! The HVAC slot (`vehron:models/hvac-model@0.2.0`): the records in plain
//! Rust, the [`Hvac`] trait and [`export_hvac!`](crate::export_hvac).

use crate::{ModelInfo, Params};

/// What every HVAC model gets from the vehicle YAML, in SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HvacSetup {
    /// Cabin temperature at the start of the run, K.
    pub cabin_temp_init_k: f64,
    /// Cabin temperature the driver asks for, K.
    pub setpoint_k: f64,
    /// Ambient temperature, K.
    pub ambient_temp_k: f64,
    /// The model's own step: rate divisor × master dt.
    pub dt_s: f64,
}

/// The conditions over one HVAC window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HvacInput {
    /// Length of this window, s.
    pub dt_s: f64,
    /// Ambient temperature, K.
    pub ambient_temp_k: f64,
    /// Cabin temperature, K.
    pub cabin_temp_k: f64,
    /// Vehicle speed, m/s.
    pub vehicle_speed_m_per_s: f64,
    /// Solar irradiance, W/m².
    pub solar_irradiance_w_per_m2: f64,
    /// People aboard.
    pub occupants: u32,
    /// Cabin temperature the driver asks for, K.
    pub setpoint_k: f64,
}

/// The HVAC system after a window.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HvacOutput {
    /// Drawn from the high-voltage bus, >= 0.
    pub electrical_power_w: f64,
    /// Heat added to the cabin: + heating, - cooling.
    pub thermal_power_w: f64,
    /// Cabin temperature, K.
    pub cabin_temp_k: f64,
    /// The channels declared in [`ModelInfo::channels`], same order.
    pub channels: Vec<f64>,
}

/// An HVAC model (the system and the cabin air it conditions). The host
/// calls `describe`, then `init` once, then `step` once per HVAC window.
pub trait Hvac: Sized + 'static {
    /// Name, version, provenance, parameters and channels.
    fn describe() -> ModelInfo;
    /// `params` has been checked against `describe().params`.
    fn init(setup: &HvacSetup, params: &Params) -> Result<Self, String>;
    /// An `Err` stops the run with its message.
    fn step(&mut self, input: &HvacInput) -> Result<HvacOutput, String>;
}

/// Exports an [`Hvac`] as the component's `hvac` interface:
/// `vehron_guest::export_hvac!(MyCabin);` once, in the crate root.
#[macro_export]
macro_rules! export_hvac {
    ($model:ty) => {
        // Checked on every target, so a host `cargo test` catches a type
        // that does not implement the trait.
        const _: fn() = || {
            fn implements<T: $crate::Hvac>() {}
            implements::<$model>();
        };
        // The exports exist only in the wasm module: a host cdylib cannot
        // carry their names (`vehron:models/...#step`) in a linker script.
        #[cfg(target_arch = "wasm32")]
        const _: () = {
            use $crate::__private::hvac_bindings::exports::vehron::models::hvac as __wit;
            struct __VehronHvac;
            ::std::thread_local! {
                static __MODEL: ::core::cell::RefCell<::core::option::Option<$model>> =
                    const { ::core::cell::RefCell::new(::core::option::Option::None) };
            }
            impl __wit::Guest for __VehronHvac {
                fn describe() -> $crate::__private::hvac_bindings::vehron::models::types::ModelInfo {
                    $crate::__private::hvac_types::model_info(<$model as $crate::Hvac>::describe())
                }
                fn init(setup: __wit::HvacSetup, params: ::std::vec::Vec<$crate::__private::hvac_bindings::vehron::models::types::Param>) -> ::core::result::Result<(), ::std::string::String> {
                    let model = $crate::__private::hvac_init::<$model>(setup, params)?;
                    __MODEL.with(|m| *m.borrow_mut() = ::core::option::Option::Some(model));
                    ::core::result::Result::Ok(())
                }
                fn step(input: __wit::HvacInput) -> ::core::result::Result<__wit::HvacOutput, ::std::string::String> {
                    __MODEL.with(|m| match m.borrow_mut().as_mut() {
                        ::core::option::Option::Some(model) => $crate::__private::hvac_step(model, input),
                        ::core::option::Option::None => ::core::result::Result::Err($crate::__private::NOT_INITIALISED.into()),
                    })
                }
            }
    $crate::__private::hvac_bindings::export_world!(__VehronHvac with_types_in $crate::__private::hvac_bindings);
        };
    };
}

/// Field-by-field mapping between the generated records and the SDK's.
pub(crate) mod glue {
    use super::{Hvac, HvacInput, HvacSetup};
    use crate::__private::hvac_bindings::exports::vehron::models::hvac as wit;
    use crate::__private::hvac_bindings::vehron::models::types::Param;
    use crate::Params;

    /// `init` as the export macro calls it: records in, checked params, records out.
    pub fn hvac_init<T: Hvac>(setup: wit::HvacSetup, given: Vec<Param>) -> Result<T, String> {
        let setup = HvacSetup { cabin_temp_init_k: setup.cabin_temp_init_k, setpoint_k: setup.setpoint_k, ambient_temp_k: setup.ambient_temp_k, dt_s: setup.dt_s };
        let params = Params::new(&T::describe().params, crate::__private::hvac_types::params(given))?;
        T::init(&setup, &params)
    }

    /// `step` as the export macro calls it.
    pub fn hvac_step<T: Hvac>(model: &mut T, input: wit::HvacInput) -> Result<wit::HvacOutput, String> {
        let input = HvacInput {
            dt_s: input.dt_s,
            ambient_temp_k: input.ambient_temp_k,
            cabin_temp_k: input.cabin_temp_k,
            vehicle_speed_m_per_s: input.vehicle_speed_m_per_s,
            solar_irradiance_w_per_m2: input.solar_irradiance_w_per_m2,
            occupants: input.occupants,
            setpoint_k: input.setpoint_k,
        };
        let o = model.step(&input)?;
        Ok(wit::HvacOutput { electrical_power_w: o.electrical_power_w, thermal_power_w: o.thermal_power_w, cabin_temp_k: o.cabin_temp_k, channels: o.channels })
    }
}
