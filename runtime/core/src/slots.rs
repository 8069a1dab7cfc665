//! Model slots: the traits a battery or HVAC model implements, whether it
//! is native Rust or a WebAssembly component behind `vehron-wasm-host`.
//! The records mirror `wit/since_v0.1.0` field for field, in SI units.
//! Further slots (motor, aux, charger) follow the same shape: `info`,
//! a fallible `step` on a window-averaged input record, and `channels`.

use std::fmt;

/// A parameter a model accepts, as it describes itself.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamSpec {
    pub name: String,
    pub unit: String,
    pub default_value: f64,
    pub description: String,
}

/// An extra output channel a model reports every step.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelSpec {
    pub name: String,
    pub unit: String,
}

impl ChannelSpec {
    pub fn new(name: &str, unit: &str) -> Self {
        Self { name: name.into(), unit: unit.into() }
    }

    /// Column name in timeseries.csv: `<slot>.<name>_<unit>`.
    pub fn column(&self, slot: &str) -> String {
        if self.unit.is_empty() || self.unit == "1" {
            format!("{slot}.{}", self.name)
        } else {
            format!("{slot}.{}_{}", self.name, self.unit)
        }
    }
}

/// What a model says about itself, plus where it came from.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelInfo {
    pub name: String,
    pub version: String,
    pub description: String,
    pub params: Vec<ParamSpec>,
    pub channels: Vec<ChannelSpec>,
    /// `native`, or `wasm` for a component.
    pub kind: String,
    /// For a component: file, size and sha256 of the `.wasm`.
    pub source: Option<ModelSource>,
    /// Parameter values the model was initialised with.
    pub param_values: Vec<(String, f64)>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ModelSource {
    pub path: String,
    pub size_bytes: u64,
    pub sha256: String,
    pub wit_package: String,
    pub world: String,
}

/// A model failed. `Guest` is the model's own error value; `Trap` is a
/// fault of the sandbox (panic, fuel, memory, deadline) — after a trap the
/// instance is never used again.
#[derive(Debug, Clone, PartialEq)]
pub enum SlotError {
    Guest(String),
    Trap(String),
    /// The model returned something physically impossible.
    BadOutput(String),
}

impl fmt::Display for SlotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SlotError::Guest(m) => write!(f, "the model returned an error: {m}"),
            SlotError::Trap(m) => write!(f, "the model trapped: {m}"),
            SlotError::BadOutput(m) => write!(f, "the model returned an invalid output: {m}"),
        }
    }
}

impl std::error::Error for SlotError {}

/// Pack data every battery model receives, from the vehicle YAML.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatterySetup {
    pub capacity_ah: f64,
    pub nominal_voltage_v: f64,
    pub internal_resistance_ohm: f64,
    pub soc_init: f64,
    pub soc_min: f64,
    pub soc_max: f64,
    pub max_charge_current_a: f64,
    pub max_discharge_current_a: f64,
    pub ambient_temp_k: f64,
    pub dt_s: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BatteryInput {
    pub dt_s: f64,
    /// Window-mean net power asked of the terminals; + discharges.
    pub power_demand_w: f64,
    pub ambient_temp_k: f64,
    pub pack_temp_k: f64,
    pub plugged_in: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BatteryOutput {
    /// + discharge.
    pub current_a: f64,
    pub terminal_voltage_v: f64,
    pub soc: f64,
    pub ocv_v: f64,
    /// Chemical minus terminal power, W.
    pub loss_power_w: f64,
    pub max_discharge_power_w: f64,
    pub max_charge_power_w: f64,
}

pub trait BatteryModel {
    fn info(&self) -> &ModelInfo;
    /// State before the first step (SoC, OCV and voltage at rest).
    fn initial(&self) -> BatteryOutput;
    fn step(&mut self, input: &BatteryInput) -> Result<BatteryOutput, SlotError>;
    /// Values of `info().channels`, same order, into `out`.
    fn channels(&mut self, out: &mut [f64]) -> Result<(), SlotError>;
    /// What the model printed (stdout then stderr), for the case package;
    /// only sandboxed guests with WASI have any.
    fn captured_output(&self) -> Option<String> {
        None
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HvacSetup {
    pub cabin_temp_init_k: f64,
    pub setpoint_k: f64,
    pub ambient_temp_k: f64,
    pub dt_s: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HvacInput {
    pub dt_s: f64,
    pub ambient_temp_k: f64,
    pub cabin_temp_k: f64,
    pub vehicle_speed_ms: f64,
    pub solar_irradiance_wm2: f64,
    pub occupants: u32,
    pub setpoint_k: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HvacOutput {
    /// Drawn from the HV bus, >= 0.
    pub electrical_power_w: f64,
    /// Heat added to the cabin: + heating, - cooling.
    pub thermal_power_w: f64,
    pub cabin_temp_k: f64,
}

pub trait HvacModel {
    fn info(&self) -> &ModelInfo;
    fn step(&mut self, input: &HvacInput) -> Result<HvacOutput, SlotError>;
    fn channels(&mut self, out: &mut [f64]) -> Result<(), SlotError>;
    /// As [`BatteryModel::captured_output`].
    fn captured_output(&self) -> Option<String> {
        None
    }
}

/// Checks a battery output is finite and physically possible; the host
/// applies it to every model so a bad guest cannot corrupt the books.
pub fn check_battery_output(o: &BatteryOutput) -> Result<(), SlotError> {
    let fields = [
        ("current-a", o.current_a),
        ("terminal-voltage-v", o.terminal_voltage_v),
        ("soc", o.soc),
        ("ocv-v", o.ocv_v),
        ("loss-power-w", o.loss_power_w),
        ("max-discharge-power-w", o.max_discharge_power_w),
        ("max-charge-power-w", o.max_charge_power_w),
    ];
    for (name, v) in fields {
        if !v.is_finite() {
            return Err(SlotError::BadOutput(format!("{name} is {v}, expected a finite number")));
        }
    }
    if !(0.0..=1.0).contains(&o.soc) {
        return Err(SlotError::BadOutput(format!("soc is {}, expected 0..=1", o.soc)));
    }
    if o.terminal_voltage_v < 0.0 || o.ocv_v <= 0.0 {
        return Err(SlotError::BadOutput(format!("terminal-voltage-v {} / ocv-v {}: voltages must be positive", o.terminal_voltage_v, o.ocv_v)));
    }
    Ok(())
}

/// Same for HVAC outputs.
pub fn check_hvac_output(o: &HvacOutput) -> Result<(), SlotError> {
    for (name, v) in [("electrical-power-w", o.electrical_power_w), ("thermal-power-w", o.thermal_power_w), ("cabin-temp-k", o.cabin_temp_k)] {
        if !v.is_finite() {
            return Err(SlotError::BadOutput(format!("{name} is {v}, expected a finite number")));
        }
    }
    if o.electrical_power_w < 0.0 {
        return Err(SlotError::BadOutput(format!("electrical-power-w is {}, expected >= 0", o.electrical_power_w)));
    }
    if !(150.0..=450.0).contains(&o.cabin_temp_k) {
        return Err(SlotError::BadOutput(format!("cabin-temp-k is {}, expected 150..=450 K", o.cabin_temp_k)));
    }
    Ok(())
}
