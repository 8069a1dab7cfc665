//! The traction-motor slot (`vehron:models/motor-model@0.2.0`): the records
//! in plain Rust, the [`Motor`] trait and [`export_motor!`](crate::export_motor).

use crate::{ModelInfo, Params};

/// The motor rating every motor model gets from the vehicle YAML, in SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorSetup {
    /// Peak motoring power, W.
    pub peak_power_w: f64,
    /// Peak motoring torque, N·m.
    pub peak_torque_nm: f64,
    /// Maximum shaft speed, rad/s.
    pub max_speed_rad_per_s: f64,
    /// Speed where constant torque gives way to constant power, rad/s.
    pub base_speed_rad_per_s: f64,
    /// Peak generating power, W.
    pub max_regen_power_w: f64,
    /// Peak generating torque, N·m.
    pub max_regen_torque_nm: f64,
    /// In (0, 1].
    pub inverter_efficiency: f64,
    /// Ambient temperature, K.
    pub ambient_temp_k: f64,
    /// The model's own step: rate divisor × master dt.
    pub dt_s: f64,
}

/// What the drive asks of the shaft over one motor window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorInput {
    /// Length of this window, s.
    pub dt_s: f64,
    /// >= 0 and at most the setup's max speed.
    pub shaft_speed_rad_per_s: f64,
    /// + motoring, - generating.
    pub torque_request_nm: f64,
    /// DC bus voltage, V.
    pub dc_bus_voltage_v: f64,
    /// Motor temperature, K.
    pub motor_temp_k: f64,
    /// Coolant temperature, K.
    pub coolant_temp_k: f64,
    /// Ambient temperature, K.
    pub ambient_temp_k: f64,
}

/// One operating point.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MotorOutput {
    /// Same sign as the request and no larger in magnitude.
    pub torque_nm: f64,
    /// In (0, 1].
    pub efficiency: f64,
    /// At the inverter's DC terminals: + drawn while motoring, - fed back.
    pub dc_power_w: f64,
    /// Both >= 0.
    pub motor_loss_power_w: f64,
    /// Inverter loss, W (>= 0).
    pub inverter_loss_power_w: f64,
    /// The torque envelope at this speed, both >= 0.
    pub max_motoring_torque_nm: f64,
    /// Largest generating torque at this speed, N·m.
    pub max_generating_torque_nm: f64,
    /// The channels declared in [`ModelInfo::channels`], same order.
    pub channels: Vec<f64>,
}

/// A traction motor and its inverter. The host calls `describe`, then
/// `init` once, then `step` every motor window.
pub trait Motor: Sized + 'static {
    /// Name, version, provenance, parameters and channels.
    fn describe() -> ModelInfo;
    /// `params` has been checked against `describe().params`.
    fn init(setup: &MotorSetup, params: &Params) -> Result<Self, String>;
    /// An `Err` stops the run with its message.
    fn step(&mut self, input: &MotorInput) -> Result<MotorOutput, String>;
}

/// Exports a [`Motor`] as the component's `motor` interface:
/// `vehron_guest::export_motor!(MyMotor);` once, in the crate root.
#[macro_export]
macro_rules! export_motor {
    ($model:ty) => {
        // Checked on every target, so a host `cargo test` catches a type
        // that does not implement the trait.
        const _: fn() = || {
            fn implements<T: $crate::Motor>() {}
            implements::<$model>();
        };
        // The exports exist only in the wasm module: a host cdylib cannot
        // carry their names (`vehron:models/...#step`) in a linker script.
        #[cfg(target_arch = "wasm32")]
        const _: () = {
            use $crate::__private::motor_bindings::exports::vehron::models::motor as __wit;
            struct __VehronMotor;
            ::std::thread_local! {
                static __MODEL: ::core::cell::RefCell<::core::option::Option<$model>> =
                    const { ::core::cell::RefCell::new(::core::option::Option::None) };
            }
            impl __wit::Guest for __VehronMotor {
                fn describe() -> $crate::__private::motor_bindings::vehron::models::types::ModelInfo {
                    $crate::__private::motor_types::model_info(<$model as $crate::Motor>::describe())
                }
                fn init(setup: __wit::MotorSetup, params: ::std::vec::Vec<$crate::__private::motor_bindings::vehron::models::types::Param>) -> ::core::result::Result<(), ::std::string::String> {
                    let model = $crate::__private::motor_init::<$model>(setup, params)?;
                    __MODEL.with(|m| *m.borrow_mut() = ::core::option::Option::Some(model));
                    ::core::result::Result::Ok(())
                }
                fn step(input: __wit::MotorInput) -> ::core::result::Result<__wit::MotorOutput, ::std::string::String> {
                    __MODEL.with(|m| match m.borrow_mut().as_mut() {
                        ::core::option::Option::Some(model) => $crate::__private::motor_step(model, input),
                        ::core::option::Option::None => ::core::result::Result::Err($crate::__private::NOT_INITIALISED.into()),
                    })
                }
            }
    $crate::__private::motor_bindings::export_world!(__VehronMotor with_types_in $crate::__private::motor_bindings);
        };
    };
}

/// Field-by-field mapping between the generated records and the SDK's.
pub(crate) mod glue {
    use super::{Motor, MotorInput, MotorSetup};
    use crate::__private::motor_bindings::exports::vehron::models::motor as wit;
    use crate::__private::motor_bindings::vehron::models::types::Param;
    use crate::Params;

    /// `init` as the export macro calls it: records in, checked params, records out.
    pub fn motor_init<T: Motor>(setup: wit::MotorSetup, given: Vec<Param>) -> Result<T, String> {
        let setup = MotorSetup {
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
        let params = Params::new(&T::describe().params, crate::__private::motor_types::params(given))?;
        T::init(&setup, &params)
    }

    /// `step` as the export macro calls it.
    pub fn motor_step<T: Motor>(model: &mut T, input: wit::MotorInput) -> Result<wit::MotorOutput, String> {
        let input = MotorInput {
            dt_s: input.dt_s,
            shaft_speed_rad_per_s: input.shaft_speed_rad_per_s,
            torque_request_nm: input.torque_request_nm,
            dc_bus_voltage_v: input.dc_bus_voltage_v,
            motor_temp_k: input.motor_temp_k,
            coolant_temp_k: input.coolant_temp_k,
            ambient_temp_k: input.ambient_temp_k,
        };
        let o = model.step(&input)?;
        Ok(wit::MotorOutput {
            torque_nm: o.torque_nm,
            efficiency: o.efficiency,
            dc_power_w: o.dc_power_w,
            motor_loss_power_w: o.motor_loss_power_w,
            inverter_loss_power_w: o.inverter_loss_power_w,
            max_motoring_torque_nm: o.max_motoring_torque_nm,
            max_generating_torque_nm: o.max_generating_torque_nm,
            channels: o.channels,
        })
    }
}
