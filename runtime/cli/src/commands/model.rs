//! `vehron model inspect|check`.

use crate::args::{ModelCommand, Slot};
use crate::error::CliError;
use crate::report::shown;
use crate::{packaged, slots};
use std::path::Path;
use std::time::Instant;
use vehron_core::{BatteryInput, BatteryModel, BatterySetup, HvacInput, HvacModel, HvacSetup};

pub fn model(m: ModelCommand) -> Result<(), CliError> {
    match m {
        ModelCommand::Inspect { file } => inspect(&file),
        ModelCommand::Check { file, slot } => check(&file, slot),
    }
}

/// The component's bytes and the name to show: the file when it exists
/// (read bounded: a device, FIFO or sparse giant is refused before it is
/// read), else a packaged model named by its file name (`ecm_2rc_battery`,
/// with or without `.wasm`, or the repository path `resources/models/NAME`).
fn read(file: &Path) -> Result<(Vec<u8>, String), CliError> {
    let display = file.display().to_string();
    if std::fs::symlink_metadata(file).is_err() {
        return packaged_model(file).ok_or_else(|| {
            let models = packaged::of_kind("models").map(|(n, _)| n).filter(|n| n.ends_with(".wasm")).collect::<Vec<_>>().join(", ");
            CliError::input(format!("{display}: cannot read: no such file"), Some(format!("give a component file, or a packaged model by name: {models}")))
        });
    }
    vehron_config::read_bounded(file, vehron_config::InputKind::Wasm).map(|b| (b, display.clone())).map_err(|e| CliError::input(format!("{display}: {}", e.message), e.hint))
}

fn packaged_model(file: &Path) -> Option<(Vec<u8>, String)> {
    let parent = file.parent().map(Path::to_path_buf).unwrap_or_default();
    if !(parent.as_os_str().is_empty() || parent.ends_with("resources/models")) {
        return None;
    }
    let name = file.file_name()?.to_str()?;
    let name = if name.ends_with(".wasm") { name.to_string() } else { format!("{name}.wasm") };
    packaged::lookup("wasm", &name).map(|(n, b)| (b.to_vec(), format!("packaged:{n}")))
}

fn inspect(file: &Path) -> Result<(), CliError> {
    let (bytes, display) = read(file)?;
    let host = slots::new_host().map_err(CliError::run)?;
    let i = host.inspect(&bytes, &display).map_err(|e| CliError::input(e.to_string(), None))?;
    println!("file       {}", i.path);
    println!("sha256     {}", i.sha256);
    println!("size       {} bytes", i.size_bytes);
    println!("world      {}:{}@{} ({})", i.package, i.world, i.version, i.interface);
    println!("model      {} {} — {}", shown(&i.info.name), shown(&i.info.version), shown(&i.info.description));
    println!("wasi       {}", if i.uses_wasi { "imports WASI (runs in the locked-down deterministic WASI context)" } else { "none" });
    println!("exports    {}", i.exports.join(", "));
    println!("imports    {}", if i.imports.is_empty() { "(none)".to_string() } else { i.imports.join(", ") });
    println!("parameters");
    for p in &i.info.params {
        let default = p.default_value.map_or_else(|| "(table)".to_string(), |v| v.to_string());
        println!("  {:<24} {:>12} {:<6} {}", shown(&p.name), default, shown(&p.unit), shown(&p.description));
    }
    if !i.info.channels.is_empty() {
        println!("channels   {}", i.info.channels.iter().map(|c| format!("{} [{}]", shown(&c.name), shown(&c.unit))).collect::<Vec<_>>().join(", "));
    }
    Ok(())
}

/// A reference pack and cabin for the standard load profile.
fn battery_setup() -> BatterySetup {
    BatterySetup {
        capacity_ah: 150.0,
        nominal_voltage_v: 400.0,
        internal_resistance_ohm: 0.08,
        soc_init: 0.9,
        soc_min: 0.05,
        soc_max: 0.98,
        max_charge_current_a: 300.0,
        max_discharge_current_a: 600.0,
        ambient_temp_k: 298.15,
        dt_s: 0.5,
    }
}

fn check(file: &Path, slot: Slot) -> Result<(), CliError> {
    let (bytes, display) = read(file)?;
    let host = slots::new_host().map_err(CliError::run)?;
    let fail = |step: usize, e: vehron_core::SlotError| CliError::run(format!("{display}: step {step} of the standard profile: {e}"));
    let t0 = Instant::now();
    let (steps, load_ms) = match slot {
        Slot::Battery => {
            let mut b = host.load_battery(&bytes, &display, &battery_setup(), &[]).map_err(|e| CliError::input(e.to_string(), None))?;
            let load = t0.elapsed();
            // 20 kW, -15 kW regen, 0 W rest, 250 kW beyond peak, in a loop.
            let profile = [20e3, -15e3, 0.0, 250e3];
            let mut extra = vec![0.0; b.info().channels.len()];
            for k in 0..4000 {
                let input = BatteryInput { dt_s: 0.5, power_demand_w: profile[(k / 100) % 4], ambient_temp_k: 298.15, pack_temp_k: 298.15, plugged_in: false };
                let o = BatteryModel::step(&mut b, &input, &mut extra).map_err(|e| fail(k, e))?;
                vehron_core::slots::check_battery_output(&o).map_err(|e| fail(k, e))?;
            }
            (4000, load)
        }
        Slot::Hvac => {
            let setup = HvacSetup { cabin_temp_init_k: 263.15, setpoint_k: 295.15, ambient_temp_k: 263.15, dt_s: 2.0 };
            let mut h = host.load_hvac(&bytes, &display, &setup, &[]).map_err(|e| CliError::input(e.to_string(), None))?;
            let load = t0.elapsed();
            let mut extra = vec![0.0; h.info().channels.len()];
            let mut cabin = 263.15;
            for k in 0..4000 {
                let ambient = if k < 2000 { 263.15 } else { 308.15 };
                let input = HvacInput {
                    dt_s: 2.0,
                    ambient_temp_k: ambient,
                    cabin_temp_k: cabin,
                    vehicle_speed_ms: 15.0,
                    solar_irradiance_wm2: if k < 2000 { 0.0 } else { 800.0 },
                    occupants: 2,
                    setpoint_k: 295.15,
                };
                let o = HvacModel::step(&mut h, &input, &mut extra).map_err(|e| fail(k, e))?;
                vehron_core::slots::check_hvac_output(&o).map_err(|e| fail(k, e))?;
                cabin = o.cabin_temp_k;
            }
            (4000, load)
        }
    };
    let total = t0.elapsed() - load_ms;
    println!("ok: {display} passed {steps} steps of the standard {slot:?} profile; outputs finite and in range");
    println!("load {:.1} ms, {:.0} ns per step (including the output check)", load_ms.as_secs_f64() * 1e3, total.as_secs_f64() * 1e9 / steps as f64);
    Ok(())
}
