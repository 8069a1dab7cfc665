//! Model slots: the traits a battery, HVAC or traction-motor model
//! implements, whether it is native Rust or a WebAssembly component behind
//! `vehron-wasm-host`. The records mirror `wit/since_v0.2.0` (the newest
//! WIT) in SI units; older WIT versions are adapted to them by the host.
//! Every slot has the same shape: `info`, and one fallible `step` on a
//! window-averaged input record that also fills the model's channels.

use std::fmt;

use crate::lanes::Real;
use crate::params::{ParamShape, ParamValue};

/// A parameter a model accepts, as it describes itself.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamSpec {
    pub name: String,
    pub unit: String,
    /// A number or a table over declared axes.
    pub shape: ParamShape,
    /// The default of a scalar; a table parameter has none.
    pub default_value: Option<f64>,
    /// The vehicle YAML must give it (only tables can be required; an
    /// optional table left out is not passed and the model uses its own
    /// default).
    pub required: bool,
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
    /// Author, licence and URL, when the model states them (WIT 0.2.0).
    pub provenance: Option<Provenance>,
    /// `native`, or `wasm` for a component.
    pub kind: String,
    /// For a component: file, size and sha256 of the `.wasm`.
    pub source: Option<ModelSource>,
    /// Parameter values the model was initialised with.
    pub param_values: Vec<(String, ParamValue)>,
}

/// Who made a model and under which terms it is shared.
#[derive(Debug, Clone, PartialEq)]
pub struct Provenance {
    pub author: String,
    /// SPDX licence expression.
    pub license: String,
    pub url: Option<String>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ModelSource {
    pub path: String,
    pub size_bytes: u64,
    pub sha256: String,
    pub wit_package: String,
    pub world: String,
    /// Who signed the file, when it carries a signature that holds (an
    /// invalid one is refused at load, so there is no "invalid" here).
    pub signer: Option<ModelSigner>,
}

/// The signer of a component, as summary.json records it.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelSigner {
    /// First 16 hex digits of the sha256 of the public key bytes.
    pub fingerprint: String,
    /// `ed25519:<64 hex>`.
    pub public_key: String,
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

/// Why a slot could not be filled before the run; the kind decides the
/// exit code (`Input`: 2, the others: 1).
#[derive(Debug, Clone, PartialEq)]
pub struct SlotLoadError {
    pub kind: SlotLoadKind,
    pub message: String,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SlotLoadKind {
    /// The file, its WIT version or world, or the parameters given to it
    /// are wrong: the user can fix the input.
    Input,
    /// The model itself failed while describing or initialising itself
    /// (trap, error value, invalid description).
    Model,
    /// This program could not host the model (engine start-up).
    Host,
}

impl SlotLoadError {
    pub fn input(message: impl Into<String>) -> Self {
        Self { kind: SlotLoadKind::Input, message: message.into() }
    }
    pub fn model(message: impl Into<String>) -> Self {
        Self { kind: SlotLoadKind::Model, message: message.into() }
    }
    pub fn host(message: impl Into<String>) -> Self {
        Self { kind: SlotLoadKind::Host, message: message.into() }
    }
}

impl fmt::Display for SlotLoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for SlotLoadError {}

/// One kind of model slot, declared once: what the config loader, the
/// wasm host, `vehron model inspect/check`, the resolved YAML and the
/// summary need to know about it. Adding a slot kind is its WIT
/// interface, one entry in [`SLOTS`], the host's binding and the engine's
/// use of it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SlotDef {
    /// Slot name: the column prefix (`battery.soc`), the `slot` of the
    /// summary's module record and the CLI's `--slot` value.
    pub name: &'static str,
    /// The vehicle YAML section holding `model: wasm`, `wasm_file:` and
    /// `params:` for it.
    pub yaml_section: &'static str,
    /// The role of its component among the case package's inputs.
    pub input_role: &'static str,
    /// Interface and world names inside the `vehron:models` package.
    pub wit_interface: &'static str,
    pub wit_world: &'static str,
    /// The first WIT minor version (of 0.x) that has this slot.
    pub since_minor: u32,
}

pub const BATTERY_SLOT: SlotDef = SlotDef { name: "battery", yaml_section: "battery", input_role: "battery_model", wit_interface: "battery", wit_world: "battery-model", since_minor: 1 };
pub const HVAC_SLOT: SlotDef = SlotDef { name: "hvac", yaml_section: "hvac", input_role: "hvac_model", wit_interface: "hvac", wit_world: "hvac-model", since_minor: 1 };
pub const MOTOR_SLOT: SlotDef = SlotDef { name: "motor", yaml_section: "motor", input_role: "motor_model", wit_interface: "motor", wit_world: "motor-model", since_minor: 2 };

/// Every slot kind, in the order their channels appear in timeseries.csv.
pub const SLOTS: [SlotDef; 3] = [BATTERY_SLOT, HVAC_SLOT, MOTOR_SLOT];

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
    /// What the pack can deliver / accept over the next window at its
    /// terminals (both >= 0): the engine bounds its demand by them.
    pub max_discharge_power_w: f64,
    pub max_charge_power_w: f64,
    /// Heat generated in the pack over the window, when the model says;
    /// `None` keeps the engine's own estimate.
    pub heat_w: Option<f64>,
}

/// `Any` lets the lane engine recognise the native untabled pack behind
/// the trait object and step four of them at once on its constants.
pub trait BatteryModel: std::any::Any {
    fn info(&self) -> &ModelInfo;
    /// State before the first step (SoC, OCV and voltage at rest, and the
    /// limits that bound the first window).
    fn initial(&self) -> BatteryOutput;
    /// One window; writes the values of `info().channels`, same order,
    /// into `channels` (whose length is the number declared).
    fn step(&mut self, input: &BatteryInput, channels: &mut [f64]) -> Result<BatteryOutput, SlotError>;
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
    /// One window; fills `channels` as [`BatteryModel::step`] does.
    fn step(&mut self, input: &HvacInput, channels: &mut [f64]) -> Result<HvacOutput, SlotError>;
    /// As [`BatteryModel::captured_output`].
    fn captured_output(&self) -> Option<String> {
        None
    }
}

/// The motor rating every motor model receives, from the vehicle YAML.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorSetup {
    pub peak_power_w: f64,
    pub peak_torque_nm: f64,
    pub max_speed_rads: f64,
    pub base_speed_rads: f64,
    pub max_regen_power_w: f64,
    pub max_regen_torque_nm: f64,
    pub inverter_efficiency: f64,
    pub ambient_temp_k: f64,
    pub dt_s: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MotorInput {
    pub dt_s: f64,
    /// >= 0, at most the setup's max speed.
    pub speed_rads: f64,
    /// + motoring, − generating.
    pub torque_request_nm: f64,
    pub dc_bus_voltage_v: f64,
    pub motor_temp_k: f64,
    pub coolant_temp_k: f64,
    pub ambient_temp_k: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MotorOutput {
    /// Delivered shaft torque: same sign as the request, no larger.
    pub torque_nm: f64,
    /// Motor efficiency at this operating point.
    pub efficiency: f64,
    /// + drawn from the DC bus (motoring), − fed back (generating).
    pub dc_power_w: f64,
    pub motor_loss_w: f64,
    pub inverter_loss_w: f64,
    /// Torque envelope at this speed, both >= 0.
    pub max_motoring_torque_nm: f64,
    pub max_generating_torque_nm: f64,
}

/// `Any` lets the engine recognise its own native twin behind the trait
/// object and call it directly, inlined, once per master step.
pub trait MotorModel: std::any::Any {
    fn info(&self) -> &ModelInfo;
    /// One window; fills `channels` as [`BatteryModel::step`] does.
    fn step(&mut self, input: &MotorInput, channels: &mut [f64]) -> Result<MotorOutput, SlotError>;
    /// As [`BatteryModel::captured_output`].
    fn captured_output(&self) -> Option<String> {
        None
    }
}

/// Checks a battery output is finite and physically possible; the host
/// applies it to every model so a bad guest cannot corrupt the books.
#[inline]
pub fn check_battery_output(o: &BatteryOutput) -> Result<(), SlotError> {
    // The engine checks every output it takes: the usual good one passes
    // on a few compares; anything else gets the detailed check and its words.
    let heat_w = o.heat_w.unwrap_or(0.0);
    if battery_output_passes(o.current_a, o.terminal_voltage_v, o.soc, o.ocv_v, o.loss_power_w, o.max_discharge_power_w, o.max_charge_power_w, heat_w) {
        Ok(())
    } else {
        battery_output_error(o)
    }
}

/// The test [`check_battery_output`] passes an output on, for one case or
/// lanes of cases (the lane engine's battery window checks four packs at
/// once): every number finite (a NaN or infinity survives the sum and
/// fails it), the SoC in [0, 1], terminal voltage and both limits >= 0,
/// the OCV > 0. `heat_w` is +0 where the model states none.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn battery_output_passes<T: Real>(current_a: T, terminal_voltage_v: T, soc: T, ocv_v: T, loss_power_w: T, max_discharge_power_w: T, max_charge_power_w: T, heat_w: T) -> T::Mask {
    let zero = T::splat(0.0);
    let sum = current_a + terminal_voltage_v + soc + ocv_v + loss_power_w + max_discharge_power_w + max_charge_power_w + heat_w;
    sum.is_finite() & soc.ge(zero) & soc.le(T::splat(1.0)) & terminal_voltage_v.ge(zero) & ocv_v.gt(zero) & max_discharge_power_w.ge(zero) & max_charge_power_w.ge(zero)
}

#[cold]
#[inline(never)]
fn battery_output_error(o: &BatteryOutput) -> Result<(), SlotError> {
    let fields = [
        ("current-a", o.current_a),
        ("terminal-voltage-v", o.terminal_voltage_v),
        ("soc", o.soc),
        ("ocv-v", o.ocv_v),
        ("loss-power-w", o.loss_power_w),
        ("max-discharge-power-w", o.max_discharge_power_w),
        ("max-charge-power-w", o.max_charge_power_w),
        ("heat-power-w", o.heat_w.unwrap_or(0.0)),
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
    if o.max_discharge_power_w < 0.0 || o.max_charge_power_w < 0.0 {
        return Err(SlotError::BadOutput(format!("max-discharge-power-w {} / max-charge-power-w {}: limits must be >= 0", o.max_discharge_power_w, o.max_charge_power_w)));
    }
    Ok(())
}

/// Same for HVAC outputs.
#[inline]
pub fn check_hvac_output(o: &HvacOutput) -> Result<(), SlotError> {
    let sum = o.electrical_power_w + o.thermal_power_w + o.cabin_temp_k;
    if sum.is_finite() && o.electrical_power_w >= 0.0 && (150.0..=450.0).contains(&o.cabin_temp_k) {
        Ok(())
    } else {
        hvac_output_error(o)
    }
}

#[cold]
#[inline(never)]
fn hvac_output_error(o: &HvacOutput) -> Result<(), SlotError> {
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

/// Same for motor outputs: finite, delivered torque on the request's side
/// and no larger, efficiency in (0, 1], losses and envelope >= 0.
#[inline]
pub fn check_motor_output(o: &MotorOutput, request_nm: f64) -> Result<(), SlotError> {
    let sum = o.torque_nm + o.efficiency + o.dc_power_w + o.motor_loss_w + o.inverter_loss_w + o.max_motoring_torque_nm + o.max_generating_torque_nm;
    let ok = sum.is_finite()
        && o.efficiency > 0.0
        && o.efficiency <= 1.0
        && o.motor_loss_w >= 0.0
        && o.inverter_loss_w >= 0.0
        && o.max_motoring_torque_nm >= 0.0
        && o.max_generating_torque_nm >= 0.0
        && (o.torque_nm == 0.0 || (o.torque_nm > 0.0) == (request_nm > 0.0))
        && o.torque_nm.abs() <= request_nm.abs() * (1.0 + 1e-12);
    if ok {
        Ok(())
    } else {
        motor_output_error(o, request_nm)
    }
}

#[cold]
#[inline(never)]
fn motor_output_error(o: &MotorOutput, request_nm: f64) -> Result<(), SlotError> {
    let fields = [
        ("torque-nm", o.torque_nm),
        ("efficiency", o.efficiency),
        ("dc-power-w", o.dc_power_w),
        ("motor-loss-power-w", o.motor_loss_w),
        ("inverter-loss-power-w", o.inverter_loss_w),
        ("max-motoring-torque-nm", o.max_motoring_torque_nm),
        ("max-generating-torque-nm", o.max_generating_torque_nm),
    ];
    for (name, v) in fields {
        if !v.is_finite() {
            return Err(SlotError::BadOutput(format!("{name} is {v}, expected a finite number")));
        }
    }
    if !(o.efficiency > 0.0 && o.efficiency <= 1.0) {
        return Err(SlotError::BadOutput(format!("efficiency is {}, expected 0 < efficiency <= 1", o.efficiency)));
    }
    if o.motor_loss_w < 0.0 || o.inverter_loss_w < 0.0 || o.max_motoring_torque_nm < 0.0 || o.max_generating_torque_nm < 0.0 {
        return Err(SlotError::BadOutput("losses and the torque envelope must be >= 0".into()));
    }
    let same_side = o.torque_nm == 0.0 || (o.torque_nm > 0.0) == (request_nm > 0.0);
    if !same_side || o.torque_nm.abs() > request_nm.abs() * (1.0 + 1e-12) {
        return Err(SlotError::BadOutput(format!("torque-nm {} for a request of {request_nm} N·m: delivered torque must be on the request's side and no larger", o.torque_nm)));
    }
    Ok(())
}
