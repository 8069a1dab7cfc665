//! The two slot types the engine sees, thin wrappers over the generic
//! [`Loaded`] path.

use vehron_core::slots::{BatteryInput, BatteryModel, BatteryOutput, BatterySetup, HvacInput, HvacModel, HvacOutput, HvacSetup, ModelInfo, SlotError};

use crate::error::LoadError;
use crate::instance::output_text;
use crate::slot::{Battery, Hvac, Loaded};
use crate::{CapturedOutput, Host, LoadStats};

/// A battery component in the battery slot.
///
/// `initial()` is not a guest call: it reports the pack at rest from the
/// setup — `soc = soc_init`, `ocv = terminal = nominal_voltage_v`, zero
/// current, zero loss and (unknown) zero power limits. The first `step`
/// returns the model's own values.
pub struct WasmBattery {
    model: Loaded<Battery>,
    initial: BatteryOutput,
}

/// An HVAC component in the HVAC slot.
pub struct WasmHvac {
    model: Loaded<Hvac>,
}

/// What both slot types offer besides their slot trait.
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
        }
    };
}

common_methods!(WasmBattery);
common_methods!(WasmHvac);

// Transitional: the step and channels calls as two, for the host's own
// tests, until the 0.2.0 adapter folds channels into the step result.
impl WasmBattery {
    pub fn step(&mut self, input: &BatteryInput) -> Result<BatteryOutput, SlotError> {
        self.model.step(input)
    }
    pub fn channels(&mut self, out: &mut [f64]) -> Result<(), SlotError> {
        self.model.channels(out)
    }
}

impl WasmHvac {
    pub fn step(&mut self, input: &HvacInput) -> Result<HvacOutput, SlotError> {
        self.model.step(input)
    }
    pub fn channels(&mut self, out: &mut [f64]) -> Result<(), SlotError> {
        self.model.channels(out)
    }
}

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
        let out = self.model.step(input)?;
        self.model.channels(channels)?;
        Ok(out)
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
        let out = self.model.step(input)?;
        self.model.channels(channels)?;
        Ok(out)
    }
}

impl Host {
    /// Loads a battery component from bytes; `display_path` is used in
    /// messages and in `ModelInfo::source`.
    pub fn load_battery(&self, bytes: &[u8], display_path: &str, setup: &BatterySetup, params: &[(String, f64)]) -> Result<WasmBattery, LoadError> {
        let model = self.load_slot::<Battery>(bytes, display_path, setup, params)?;
        let initial = BatteryOutput {
            current_a: 0.0,
            terminal_voltage_v: setup.nominal_voltage_v,
            soc: setup.soc_init,
            ocv_v: setup.nominal_voltage_v,
            loss_power_w: 0.0,
            max_discharge_power_w: 0.0,
            max_charge_power_w: 0.0,
            heat_w: None,
        };
        Ok(WasmBattery { model, initial })
    }

    /// Loads an HVAC component from bytes.
    pub fn load_hvac(&self, bytes: &[u8], display_path: &str, setup: &HvacSetup, params: &[(String, f64)]) -> Result<WasmHvac, LoadError> {
        Ok(WasmHvac { model: self.load_slot::<Hvac>(bytes, display_path, setup, params)? })
    }
}
