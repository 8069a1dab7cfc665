//! `vehron calibrate`: solve one numeric vehicle parameter so the net
//! consumption on a testcase hits a target, and write the patched YAML.

use crate::args::CalibrateArgs;
use crate::error::CliError;
use crate::packaged;
use std::path::Path;
use vehron_config::RootedFilesystem;

pub fn calibrate(a: CalibrateArgs) -> Result<(), CliError> {
    let root = crate::root::for_files(a.root.as_deref(), &[&a.vehicle, &a.testcase])?;
    let fs = RootedFilesystem { root, packaged: Some(&packaged::lookup) };
    let t = vehron_config::load_testcase(&a.testcase, &fs)?;
    let display = a.vehicle.display().to_string();
    let bytes = vehron_config::read_config_file(&a.vehicle, &display)?;
    let text = String::from_utf8(bytes).map_err(|_| CliError::input(format!("{display}: is not UTF-8 text"), Some("save the file as UTF-8".into())))?;
    // Loading once first reports config errors with their locations.
    vehron_config::load_vehicle(&a.vehicle, &fs)?;
    let bounds = match a.bounds.as_deref() {
        Some([lo, hi]) => (*lo, *hi),
        _ if a.param == "motor.regen_blend_factor" => (0.0, 1.0),
        _ => return Err(CliError::input(format!("give --bounds LO HI for `{}`", a.param), Some("only the blend factor has default bounds (0..1)".into()))),
    };
    let base = a.vehicle.parent().unwrap_or(Path::new("."));
    // The binary's own slots, so a WebAssembly model calibrates as it runs
    // (one host, its code compiled once for all the runs).
    let slots = crate::slots::Slots::new();
    let c = vehron_engine::calibrate::calibrate_with(&text, &display, base, &t, &fs, &a.param, a.target, bounds, 1e-4, a.basis.into(), &slots).map_err(calibrate_error)?;
    let out = a.write.clone().unwrap_or_else(|| a.vehicle.with_extension("calibrated.yaml"));
    std::fs::write(&out, &c.patched_yaml).map_err(|e| CliError::output(format!("cannot write {}: {}", out.display(), vehron_config::io_reason(&e))))?;
    let basis = match a.basis {
        crate::args::CalibrateBasis::Dc => "at the battery terminals",
        crate::args::CalibrateBasis::Wall => "at the wall",
    };
    eprintln!("{} = {:.6} gives {:.4} kWh/100 km {basis} (target {}, residual {:+.2e}, {} runs)", a.param, c.value, c.achieved_kwh_per_100km, a.target, c.residual, c.iterations);
    eprintln!("calibrated vehicle written to {}", out.display());
    println!("{}", c.value);
    Ok(())
}

/// A model failing during a run exits 1 as it does under `vehron run`;
/// a slot that cannot be filled follows its kind; the rest is bad input.
fn calibrate_error(e: vehron_engine::calibrate::CalibrateError) -> CliError {
    use vehron_engine::calibrate::CalibrateError;
    match e {
        CalibrateError::Setup(s) => CliError::slot_load(vehron_core::slots::SlotLoadError { message: format!("run could not start: {}", s.message), ..s }),
        CalibrateError::Run(_) => CliError::run(e.to_string()),
        e => CliError::input(e.to_string(), None),
    }
}
