//! Per slot kind, what `model test` needs: the trace's columns and how a
//! row becomes the WIT input record, the output record's fields as CSV
//! columns, the reference setup and its fields, loading the component,
//! and the native twins to compare with.

use super::setup;
use super::trace::{Cell, Fallback, InputCol};
use vehron_core::slots::{BatteryInput, BatteryModel, BatteryOutput, BatterySetup, HvacInput, HvacModel, HvacOutput, HvacSetup, ModelInfo, MotorInput, MotorModel, MotorOutput, MotorSetup, SlotError};
use vehron_core::ParamValue;
use vehron_wasm_host::{Host, LoadError};

/// One slot kind as `model test` drives it.
pub(super) trait Kind {
    type Setup;
    type Input;
    type Output;
    type Model: ?Sized + 'static;
    const SLOT: &'static str;
    /// The trace's columns, in the WIT input record's order.
    const INPUTS: &'static [InputCol];
    /// The output record's fields, nested limits flattened.
    const OUTPUTS: &'static [&'static str];
    /// The native twins by name; the first is the one `native` means.
    const NATIVE: &'static [&'static str];
    fn reference_setup() -> Self::Setup;
    fn setup_fields(s: &mut Self::Setup) -> Vec<(&'static str, &mut f64)>;
    /// The input of one row (`cells` in [`Self::INPUTS`] order; `prev`:
    /// the model's output of the row before, for fed-back columns).
    fn input(cells: &[Option<f64>], s: &Self::Setup, prev: Option<&Self::Output>) -> Self::Input;
    /// The output's fields in [`Self::OUTPUTS`] order; `None`: an absent option.
    fn outputs(o: &Self::Output) -> Vec<Option<f64>>;
    fn load(host: &Host, bytes: &[u8], display: &str, s: &Self::Setup, params: &[(String, ParamValue)]) -> Result<Box<Self::Model>, LoadError>;
    /// The native twin `name` (one of [`Self::NATIVE`]) on this setup.
    fn native(name: &str, s: &Self::Setup) -> Result<Box<Self::Model>, String>;
    fn info(m: &Self::Model) -> &ModelInfo;
    fn step(m: &mut Self::Model, input: &Self::Input, channels: &mut [f64]) -> Result<Self::Output, SlotError>;
}

const fn col(name: &'static str, cell: Cell, fallback: Fallback) -> InputCol {
    InputCol { name, cell, fallback }
}

/// A cell of a row, or its fallback: the setup's value given.
fn or(cell: Option<f64>, fallback: f64) -> f64 {
    cell.unwrap_or(fallback)
}

/// The packaged Case A vehicle, whose native model parameters (ECM
/// resistances, cabin, motor efficiencies) the twins use where the WIT
/// setup record has no such field.
fn case_a() -> Result<vehron_config::VehicleConfig, String> {
    let (name, bytes) = crate::packaged::find("vehicles", "case_a_compact_fastback_84kwh").ok_or("the packaged Case A vehicle is missing")?;
    vehron_config::parse_vehicle(bytes, &format!("packaged:{name}"), std::path::Path::new("."), &crate::packaged::PackagedOnly).map_err(|e| e.to_string())
}

pub(super) struct Battery;

impl Kind for Battery {
    type Setup = BatterySetup;
    type Input = BatteryInput;
    type Output = BatteryOutput;
    type Model = dyn BatteryModel;
    const SLOT: &'static str = "battery";
    const INPUTS: &'static [InputCol] = &[
        col("dt_s", Cell::Positive, Fallback::Setup),
        col("power_demand_w", Cell::Number, Fallback::Required),
        col("ambient_temp_k", Cell::Kelvin, Fallback::Setup),
        col("pack_temp_k", Cell::Kelvin, Fallback::Setup),
        col("plugged_in", Cell::Flag, Fallback::Value(0.0)),
    ];
    const OUTPUTS: &'static [&'static str] = &["current_a", "terminal_voltage_v", "soc", "ocv_v", "loss_power_w", "max_discharge_power_w", "max_charge_power_w", "heat_power_w"];
    const NATIVE: &'static [&'static str] = &["rint", "ecm_2rc", "ecm"];
    fn reference_setup() -> BatterySetup {
        setup::battery()
    }
    fn setup_fields(s: &mut BatterySetup) -> Vec<(&'static str, &mut f64)> {
        setup::battery_fields(s)
    }
    fn input(c: &[Option<f64>], s: &BatterySetup, _: Option<&BatteryOutput>) -> BatteryInput {
        BatteryInput { dt_s: or(c[0], s.dt_s), power_demand_w: or(c[1], 0.0), ambient_temp_k: or(c[2], s.ambient_temp_k), pack_temp_k: or(c[3], s.ambient_temp_k), plugged_in: or(c[4], 0.0) != 0.0 }
    }
    fn outputs(o: &BatteryOutput) -> Vec<Option<f64>> {
        vec![Some(o.current_a), Some(o.terminal_voltage_v), Some(o.soc), Some(o.ocv_v), Some(o.loss_power_w), Some(o.max_discharge_power_w), Some(o.max_charge_power_w), o.heat_w]
    }
    fn load(host: &Host, bytes: &[u8], display: &str, s: &BatterySetup, params: &[(String, ParamValue)]) -> Result<Box<dyn BatteryModel>, LoadError> {
        Ok(Box::new(host.load_battery(bytes, display, s, params)?))
    }
    fn native(name: &str, s: &BatterySetup) -> Result<Box<dyn BatteryModel>, String> {
        match name {
            "rint" => Ok(Box::new(vehron_models::battery::Rint::new(s))),
            _ => Ok(Box::new(vehron_models::battery::Ecm2Rc::new(s, vehron_engine::plan::ecm_params(&case_a()?.battery)))),
        }
    }
    fn info(m: &Self::Model) -> &ModelInfo {
        m.info()
    }
    fn step(m: &mut Self::Model, input: &BatteryInput, channels: &mut [f64]) -> Result<BatteryOutput, SlotError> {
        m.step(input, channels)
    }
}

pub(super) struct Hvac;

impl Kind for Hvac {
    type Setup = HvacSetup;
    type Input = HvacInput;
    type Output = HvacOutput;
    type Model = dyn HvacModel;
    const SLOT: &'static str = "hvac";
    const INPUTS: &'static [InputCol] = &[
        col("dt_s", Cell::Positive, Fallback::Setup),
        col("ambient_temp_k", Cell::Kelvin, Fallback::Setup),
        col("cabin_temp_k", Cell::Kelvin, Fallback::FedBack),
        col("vehicle_speed_m_per_s", Cell::NonNegative, Fallback::Value(0.0)),
        col("solar_irradiance_w_per_m2", Cell::NonNegative, Fallback::Value(0.0)),
        col("occupants", Cell::Count, Fallback::Value(1.0)),
        col("setpoint_k", Cell::Kelvin, Fallback::Setup),
    ];
    const OUTPUTS: &'static [&'static str] = &["electrical_power_w", "thermal_power_w", "cabin_temp_k"];
    const NATIVE: &'static [&'static str] = &["cabin_load", "cabin", "heat_pump"];
    fn reference_setup() -> HvacSetup {
        setup::hvac()
    }
    fn setup_fields(s: &mut HvacSetup) -> Vec<(&'static str, &mut f64)> {
        setup::hvac_fields(s)
    }
    fn input(c: &[Option<f64>], s: &HvacSetup, prev: Option<&HvacOutput>) -> HvacInput {
        let cabin = c[2].unwrap_or_else(|| prev.map_or(s.cabin_temp_init_k, |o| o.cabin_temp_k));
        HvacInput {
            dt_s: or(c[0], s.dt_s),
            ambient_temp_k: or(c[1], s.ambient_temp_k),
            cabin_temp_k: cabin,
            vehicle_speed_ms: or(c[3], 0.0),
            solar_irradiance_wm2: or(c[4], 0.0),
            // A count 0..=1000, checked by the trace reader.
            occupants: or(c[5], 1.0) as u32,
            setpoint_k: or(c[6], s.setpoint_k),
        }
    }
    fn outputs(o: &HvacOutput) -> Vec<Option<f64>> {
        vec![Some(o.electrical_power_w), Some(o.thermal_power_w), Some(o.cabin_temp_k)]
    }
    fn load(host: &Host, bytes: &[u8], display: &str, s: &HvacSetup, params: &[(String, ParamValue)]) -> Result<Box<dyn HvacModel>, LoadError> {
        Ok(Box::new(host.load_hvac(bytes, display, s, params)?))
    }
    fn native(name: &str, _: &HvacSetup) -> Result<Box<dyn HvacModel>, String> {
        let v = case_a()?;
        let cabin = vehron_engine::plan::cabin_params(&v);
        match name {
            "heat_pump" => Ok(Box::new(vehron_models::heat_pump::HeatPump::new(cabin, vehron_engine::plan::heat_pump_params(&v)))),
            _ => Ok(Box::new(vehron_models::hvac::CabinLoad::new(cabin))),
        }
    }
    fn info(m: &Self::Model) -> &ModelInfo {
        m.info()
    }
    fn step(m: &mut Self::Model, input: &HvacInput, channels: &mut [f64]) -> Result<HvacOutput, SlotError> {
        m.step(input, channels)
    }
}

pub(super) struct Motor;

impl Kind for Motor {
    type Setup = MotorSetup;
    type Input = MotorInput;
    type Output = MotorOutput;
    type Model = dyn MotorModel;
    const SLOT: &'static str = "motor";
    const INPUTS: &'static [InputCol] = &[
        col("dt_s", Cell::Positive, Fallback::Setup),
        col("shaft_speed_rad_per_s", Cell::Number, Fallback::Required),
        col("torque_request_nm", Cell::Number, Fallback::Required),
        col("dc_bus_voltage_v", Cell::Positive, Fallback::Required),
        col("motor_temp_k", Cell::Kelvin, Fallback::Setup),
        col("coolant_temp_k", Cell::Kelvin, Fallback::Setup),
        col("ambient_temp_k", Cell::Kelvin, Fallback::Setup),
    ];
    const OUTPUTS: &'static [&'static str] = &["torque_nm", "efficiency", "dc_power_w", "motor_loss_power_w", "inverter_loss_power_w", "max_motoring_torque_nm", "max_generating_torque_nm"];
    const NATIVE: &'static [&'static str] = &["analytical"];
    fn reference_setup() -> MotorSetup {
        setup::motor()
    }
    fn setup_fields(s: &mut MotorSetup) -> Vec<(&'static str, &mut f64)> {
        setup::motor_fields(s)
    }
    fn input(c: &[Option<f64>], s: &MotorSetup, _: Option<&MotorOutput>) -> MotorInput {
        MotorInput {
            dt_s: or(c[0], s.dt_s),
            speed_rads: or(c[1], 0.0),
            torque_request_nm: or(c[2], 0.0),
            dc_bus_voltage_v: or(c[3], 0.0),
            motor_temp_k: or(c[4], s.ambient_temp_k),
            coolant_temp_k: or(c[5], s.ambient_temp_k),
            ambient_temp_k: or(c[6], s.ambient_temp_k),
        }
    }
    fn outputs(o: &MotorOutput) -> Vec<Option<f64>> {
        vec![Some(o.torque_nm), Some(o.efficiency), Some(o.dc_power_w), Some(o.motor_loss_w), Some(o.inverter_loss_w), Some(o.max_motoring_torque_nm), Some(o.max_generating_torque_nm)]
    }
    fn load(host: &Host, bytes: &[u8], display: &str, s: &MotorSetup, params: &[(String, ParamValue)]) -> Result<Box<dyn MotorModel>, LoadError> {
        Ok(Box::new(host.load_motor(bytes, display, s, params)?))
    }
    /// Case A's efficiency model on the setup's envelope and inverter.
    fn native(_: &str, s: &MotorSetup) -> Result<Box<dyn MotorModel>, String> {
        let mut p = vehron_engine::plan::motor_params(&case_a()?);
        p.peak_power_w = s.peak_power_w;
        p.peak_torque_nm = s.peak_torque_nm;
        p.max_speed_rads = s.max_speed_rads;
        p.base_speed_rads = s.base_speed_rads;
        p.regen_power_w = s.max_regen_power_w;
        p.regen_torque_nm = s.max_regen_torque_nm;
        p.inverter_efficiency = s.inverter_efficiency;
        p.map = None;
        Ok(Box::new(vehron_models::motor_slot::NativeMotor::new(p)))
    }
    fn info(m: &Self::Model) -> &ModelInfo {
        m.info()
    }
    fn step(m: &mut Self::Model, input: &MotorInput, channels: &mut [f64]) -> Result<MotorOutput, SlotError> {
        m.step(input, channels)
    }
}
