//! `vehron model check`: initialise a component on the reference setup of
//! its slot (with the parameters given), drive the standard load profile,
//! check every output.

use super::{read, setup};
use crate::error::CliError;
use crate::slots;
use std::path::Path;
use std::time::Instant;
use vehron_core::slots::{MotorInput, MotorModel, MotorOutput, SlotDef, SlotError, SLOTS};
use vehron_core::{BatteryInput, BatteryModel, HvacInput, HvacModel, ParamValue};

/// What a standard drive of one slot kind reports: steps run and the load time.
type Drive = Result<(usize, std::time::Duration), CliError>;

/// Loads a component into one slot kind and drives it.
type DriveFn = fn(&vehron_wasm_host::Host, &[u8], &str, &[(String, ParamValue)]) -> Drive;

/// The standard drive of each slot kind, by slot definition.
const DRIVES: [(&SlotDef, DriveFn); 3] = [(&vehron_core::slots::BATTERY_SLOT, drive_battery), (&vehron_core::slots::HVAC_SLOT, drive_hvac), (&vehron_core::slots::MOTOR_SLOT, drive_motor)];

pub(super) fn check(file: &Path, slot: Option<&str>, param_flags: &[String], params_file: Option<&Path>) -> Result<(), CliError> {
    let (bytes, display) = read(file)?;
    let host = slots::new_host().map_err(CliError::run)?;
    let inspected = host.inspect(&bytes, &display).map_err(refused)?;
    let slot = super::slot_of(&inspected, slot);
    let given = super::params::gather(param_flags, params_file)?;
    given.check(&inspected.info.params, &inspected.version, &display)?;
    let def = SLOTS.iter().find(|d| d.name == slot).ok_or_else(|| CliError::input(format!("no slot named {slot}"), None))?;
    let drive = DRIVES.iter().find(|(d, _)| d.name == def.name).map(|(_, f)| *f).ok_or_else(|| CliError::run(format!("no standard drive for the {slot} slot")))?;
    let t0 = Instant::now();
    let (steps, load) = drive(&host, &bytes, &display, &given.values)?;
    let total = t0.elapsed() - load;
    let with = if given.values.is_empty() { String::new() } else { format!(" with {} parameter(s) given", given.values.len()) };
    println!("ok: {} passed {steps} steps of the standard {slot} profile{with}; outputs finite and in range", display);
    println!("load {:.1} ms, {:.0} ns per step (including the output check)", load.as_secs_f64() * 1e3, total.as_secs_f64() * 1e9 / steps as f64);
    Ok(())
}

fn refused(e: vehron_wasm_host::LoadError) -> CliError {
    CliError::input(e.to_string(), None)
}

fn failed(display: &str, step: usize, e: SlotError) -> CliError {
    CliError::run(format!("{display}: step {step} of the standard profile: {e}"))
}

fn drive_battery(host: &vehron_wasm_host::Host, bytes: &[u8], display: &str, params: &[(String, ParamValue)]) -> Drive {
    let t0 = Instant::now();
    let mut b = host.load_battery(bytes, display, &setup::battery(), params).map_err(refused)?;
    let load = t0.elapsed();
    // 20 kW, -15 kW regen, 0 W rest, 250 kW beyond peak, in a loop.
    let profile = [20e3, -15e3, 0.0, 250e3];
    let mut extra = vec![0.0; b.info().channels.len()];
    for k in 0..4000 {
        let input = BatteryInput { dt_s: 0.5, power_demand_w: profile[(k / 100) % 4], ambient_temp_k: 298.15, pack_temp_k: 298.15, plugged_in: false };
        BatteryModel::step(&mut b, &input, &mut extra).map_err(|e| failed(display, k, e))?;
    }
    Ok((4000, load))
}

fn drive_hvac(host: &vehron_wasm_host::Host, bytes: &[u8], display: &str, params: &[(String, ParamValue)]) -> Drive {
    let t0 = Instant::now();
    let mut h = host.load_hvac(bytes, display, &setup::hvac(), params).map_err(refused)?;
    let load = t0.elapsed();
    let mut extra = vec![0.0; h.info().channels.len()];
    let mut cabin = 263.15;
    for k in 0..4000 {
        let ambient = if k < 2000 { 263.15 } else { 308.15 };
        let input =
            HvacInput { dt_s: 2.0, ambient_temp_k: ambient, cabin_temp_k: cabin, vehicle_speed_ms: 15.0, solar_irradiance_wm2: if k < 2000 { 0.0 } else { 800.0 }, occupants: 2, setpoint_k: 295.15 };
        let o = HvacModel::step(&mut h, &input, &mut extra).map_err(|e| failed(display, k, e))?;
        cabin = o.cabin_temp_k;
    }
    Ok((4000, load))
}

/// Speeds from standstill to the rated maximum × torque requests from
/// full regen to beyond peak, both quadrants: every output passes the
/// slot's check and respects the envelope it states.
fn drive_motor(host: &vehron_wasm_host::Host, bytes: &[u8], display: &str, params: &[(String, ParamValue)]) -> Drive {
    let setup = setup::motor();
    let t0 = Instant::now();
    let mut m = host.load_motor(bytes, display, &setup, params).map_err(refused)?;
    let load = t0.elapsed();
    let mut extra = vec![0.0; m.info().channels.len()];
    let torques = [-250.0, -120.0, -20.0, 0.0, 20.0, 120.0, 250.0, 400.0];
    let mut k = 0;
    for s in 0..=60 {
        let speed = setup.max_speed_rads * f64::from(s) / 60.0;
        for t in torques {
            let input = MotorInput { dt_s: setup.dt_s, speed_rads: speed, torque_request_nm: t, dc_bus_voltage_v: 400.0, motor_temp_k: 330.0, coolant_temp_k: 310.0, ambient_temp_k: 298.15 };
            let o = MotorModel::step(&mut m, &input, &mut extra).map_err(|e| failed(display, k, e))?;
            check_envelope(&o, t, speed).map_err(|e| failed(display, k, e))?;
            k += 1;
        }
    }
    Ok((k, load))
}

/// The delivered torque lies within the envelope the model states, and
/// DC power has the sign of the quadrant (losses come from the bus): a
/// motor putting out shaft power draws from the bus; at standstill it may
/// draw nothing (the native twin books no DC power without shaft power).
fn check_envelope(o: &MotorOutput, request_nm: f64, speed_rads: f64) -> Result<(), SlotError> {
    let tol = 1e-9 * o.max_motoring_torque_nm.max(o.max_generating_torque_nm).max(1.0);
    if o.torque_nm > o.max_motoring_torque_nm + tol || -o.torque_nm > o.max_generating_torque_nm + tol {
        return Err(SlotError::BadOutput(format!("torque-nm {} lies outside the stated envelope (-{} ..= {})", o.torque_nm, o.max_generating_torque_nm, o.max_motoring_torque_nm)));
    }
    let within = request_nm.clamp(-o.max_generating_torque_nm, o.max_motoring_torque_nm);
    if (o.torque_nm - within).abs() > tol.max(1e-6 * within.abs()) {
        return Err(SlotError::BadOutput(format!("torque-nm {} for a request of {request_nm} N·m within an envelope that allows {within}", o.torque_nm)));
    }
    if o.torque_nm > 0.0 && speed_rads > 0.0 && o.dc_power_w <= 0.0 {
        return Err(SlotError::BadOutput(format!("dc-power-w {} while motoring at {speed_rads} rad/s; expected > 0", o.dc_power_w)));
    }
    if o.torque_nm > 0.0 && o.dc_power_w < 0.0 {
        return Err(SlotError::BadOutput(format!("dc-power-w {} while motoring at standstill; expected >= 0", o.dc_power_w)));
    }
    Ok(())
}
