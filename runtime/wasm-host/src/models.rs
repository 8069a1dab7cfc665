//! The slot types the engine sees, thin wrappers over the generic
//! [`Loaded`] path, and the typed `Host::load_*` entry points.

use vehron_core::slots::{BatteryInput, BatteryModel, BatteryOutput, BatterySetup, HvacInput, HvacModel, HvacOutput, HvacSetup, ModelInfo, MotorInput, MotorModel, MotorOutput, MotorSetup, SlotError};
use vehron_core::ParamValue;

use crate::error::LoadError;
use crate::instance::output_text;
use crate::slot::{Battery, Hvac, Loaded, Motor};
use crate::{CapturedOutput, Host, LoadStats};

/// A battery component in the battery slot.
///
/// `initial()` is the pack at rest as the model's `init` returned it
/// (0.2). A 0.1 battery states no rest state: it is taken from the setup
/// (`soc = soc_init`, `ocv = terminal = nominal_voltage_v`, no current or
/// loss) with both limits `f64::MAX` ("unknown": the engine does not
/// bound the first window, as before 0.2).
pub struct WasmBattery {
    model: Loaded<Battery>,
    initial: BatteryOutput,
}

/// An HVAC component in the HVAC slot.
pub struct WasmHvac {
    model: Loaded<Hvac>,
}

/// A traction-motor component in the motor slot (WIT 0.2 and later).
pub struct WasmMotor {
    model: Loaded<Motor>,
}

/// What every slot type offers besides its slot trait.
macro_rules! common_methods {
    ($t:ty) => {
        impl $t {
            pub fn captured_output(&self) -> CapturedOutput {
                self.model.inst.captured()
            }
            pub fn load_stats(&self) -> LoadStats {
                self.model.stats
            }
            /// True after a trap; every call then fails without entering the guest.
            pub fn is_dead(&self) -> bool {
                self.model.inst.dead
            }
            /// `step` calls so far, including a failed one: after a
            /// failure, the number of the call that failed.
            pub fn calls(&self) -> u64 {
                self.model.calls
            }
        }
    };
}

common_methods!(WasmBattery);
common_methods!(WasmHvac);
common_methods!(WasmMotor);

impl BatteryModel for WasmBattery {
    fn captured_output(&self) -> Option<String> {
        output_text(&self.model.inst.captured())
    }

    fn info(&self) -> &ModelInfo {
        &self.model.info
    }

    fn initial(&self) -> BatteryOutput {
        self.initial
    }

    #[inline]
    fn step(&mut self, input: &BatteryInput, channels: &mut [f64]) -> Result<BatteryOutput, SlotError> {
        self.model.step(input, channels)
    }
}

impl HvacModel for WasmHvac {
    fn captured_output(&self) -> Option<String> {
        output_text(&self.model.inst.captured())
    }

    fn info(&self) -> &ModelInfo {
        &self.model.info
    }

    #[inline]
    fn step(&mut self, input: &HvacInput, channels: &mut [f64]) -> Result<HvacOutput, SlotError> {
        self.model.step(input, channels)
    }
}

impl MotorModel for WasmMotor {
    fn captured_output(&self) -> Option<String> {
        output_text(&self.model.inst.captured())
    }

    fn info(&self) -> &ModelInfo {
        &self.model.info
    }

    #[inline]
    fn step(&mut self, input: &MotorInput, channels: &mut [f64]) -> Result<MotorOutput, SlotError> {
        self.model.step(input, channels)
    }
}

/// The rest state of a battery whose WIT has none (0.1).
fn rest_from_setup(setup: &BatterySetup) -> BatteryOutput {
    BatteryOutput {
        current_a: 0.0,
        terminal_voltage_v: setup.nominal_voltage_v,
        soc: setup.soc_init,
        ocv_v: setup.nominal_voltage_v,
        loss_power_w: 0.0,
        max_discharge_power_w: f64::MAX,
        max_charge_power_w: f64::MAX,
        heat_w: None,
    }
}

impl Host {
    /// Loads a battery component from bytes; `display_path` is used in
    /// messages and in `ModelInfo::source`. A rest state from `init` must
    /// pass the same output check as every step.
    pub fn load_battery(&self, bytes: &[u8], display_path: &str, setup: &BatterySetup, params: &[(String, ParamValue)]) -> Result<WasmBattery, LoadError> {
        let model = self.load_slot::<Battery>(bytes, display_path, setup, params)?;
        let initial = match model.initial {
            Some(rest) => {
                vehron_core::slots::check_battery_output(&rest).map_err(|e| model_error(&model.info, display_path, format!("init returned an invalid rest state: {e}")))?;
                rest
            }
            None => rest_from_setup(setup),
        };
        Ok(WasmBattery { model, initial })
    }

    /// Loads an HVAC component from bytes.
    pub fn load_hvac(&self, bytes: &[u8], display_path: &str, setup: &HvacSetup, params: &[(String, ParamValue)]) -> Result<WasmHvac, LoadError> {
        Ok(WasmHvac { model: self.load_slot::<Hvac>(bytes, display_path, setup, params)? })
    }

    /// Loads a traction-motor component from bytes (`vehron:models@0.2.x`).
    pub fn load_motor(&self, bytes: &[u8], display_path: &str, setup: &MotorSetup, params: &[(String, ParamValue)]) -> Result<WasmMotor, LoadError> {
        Ok(WasmMotor { model: self.load_slot::<Motor>(bytes, display_path, setup, params)? })
    }
}

fn model_error(info: &ModelInfo, path: &str, message: String) -> LoadError {
    let sha256 = info.source.as_ref().map(|s| s.sha256.clone());
    LoadError { kind: crate::LoadErrorKind::GuestInit, path: path.to_string(), sha256, message }
}
