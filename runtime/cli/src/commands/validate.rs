//! `vehron validate`: load each file the way a run would, report all.

use crate::args::ValidateArgs;
use crate::error::CliError;
use crate::{packaged, report};
use std::path::{Path, PathBuf};
use vehron_config::{ConfigError, Diagnostic, InputKind, RootedFilesystem};

pub fn validate(a: ValidateArgs) -> Result<(), CliError> {
    let named: Vec<&Path> = a.files.iter().map(PathBuf::as_path).collect();
    let root = crate::root::for_files(a.root.as_deref(), &named)?;
    let fs = RootedFilesystem { root, packaged: Some(&packaged::lookup) };
    crate::slots::require_signed(&a.trust.require_signed)?;
    let mut failed = 0;
    for path in &a.files {
        let display = path.display().to_string();
        match check_one(path, &display, &fs) {
            Ok((what, warnings)) => {
                for w in warnings {
                    report::say(&w);
                }
                report::say(&format!("ok: {display}: {what}"));
            }
            Err(e) => {
                report::say(&e);
                failed += 1;
            }
        }
    }
    if failed > 0 {
        return Err(CliError::input(format!("{failed} of {} file(s) did not validate", a.files.len()), None));
    }
    Ok(())
}

/// What the file is, and its warnings; every file is read once, bounded.
fn check_one(path: &Path, display: &str, fs: &RootedFilesystem) -> Result<(String, Vec<Diagnostic>), ConfigError> {
    let base = path.parent().unwrap_or(Path::new("."));
    if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv")) {
        let bytes = vehron_config::read_bounded(path, InputKind::DriveCycle).map_err(|e| ConfigError::single(display, None, "", e.message, e.hint))?;
        let name = path.file_stem().map_or(String::new(), |s| s.to_string_lossy().into_owned());
        let c = vehron_config::parse_cycle(&String::from_utf8_lossy(&bytes), display, &name)?;
        return Ok((format!("drive cycle, {} rows, {:.0} s, {:.3} km, top {:.1} km/h", c.time_s.len(), c.duration_s(), c.distance_m() / 1000.0, c.max_speed_ms() * 3.6), Vec::new()));
    }
    let bytes = vehron_config::read_config_file(path, display)?;
    if looks_like_testcase(&bytes) {
        vehron_config::parse_testcase(&bytes, display, base, fs).map(|t| (format!("testcase `{}`", t.identity.name), t.warnings))
    } else {
        let v = vehron_config::parse_vehicle(&bytes, display, base, fs)?;
        check_wasm_params(&v, display)?;
        Ok((format!("vehicle `{}`", v.body.name), v.warnings))
    }
}

/// Each wasm slot's `params:` against what its component declares, as a
/// run checks them before `init`: the component is loaded (through the
/// compiled-code cache, as a run does) and asked to describe itself, and
/// a fault is reported at its key in the vehicle file.
fn check_wasm_params(v: &vehron_config::VehicleConfig, display: &str) -> Result<(), ConfigError> {
    use vehron_config::{BatteryChoice, HvacChoice, MotorChoice};
    use vehron_core::slots::{BATTERY_SLOT, HVAC_SLOT, MOTOR_SLOT};
    let wasm = [
        (BATTERY_SLOT, if let BatteryChoice::Wasm(w) = &v.battery_choice { Some(w) } else { None }, &v.battery.params),
        (HVAC_SLOT, if let HvacChoice::Wasm(w) = &v.hvac_choice { Some(w) } else { None }, &v.hvac.params),
        (MOTOR_SLOT, if let MotorChoice::Wasm(w) = &v.motor_choice { Some(w) } else { None }, &v.motor.params),
    ];
    let mut host = None;
    for (def, w, params) in wasm {
        let (Some(w), Some(bytes)) = (w, v.wasm_bytes(def.input_role)) else { continue };
        if host.is_none() {
            host = Some(crate::slots::new_host().map_err(|m| ConfigError::single(display, None, "", format!("cannot start the WebAssembly host: {m}"), None))?);
        }
        let Some(h) = host.as_ref() else { continue };
        crate::slots::check_trust(v, bytes, &w.display).map_err(|e| ConfigError::single(display, None, "", format!("{}: {e}", w.named_at), None))?;
        let i = h.inspect(bytes, &w.display).map_err(|e| ConfigError::single(display, None, "", format!("{}: {e}", w.named_at), None))?;
        let Err(p) = vehron_wasm_host::check_params(&i.info.params, params, &i.version) else { continue };
        let hint = crate::commands::model::params::problem_hint(&p, &i.info.params, &format!("`{}.params:`", def.yaml_section));
        let (pos, path) = crate::commands::model::params::vehicle_position(&v.inputs[0], def.yaml_section, &p);
        return Err(ConfigError::single(display, pos, &path, format!("model {} (`{}` {}): {}", w.display, crate::report::shown(&i.info.name), crate::report::shown(&i.info.version), p.message), hint));
    }
    Ok(())
}

/// A testcase has a `testcase:` or `route:` section at the top level.
fn looks_like_testcase(bytes: &[u8]) -> bool {
    String::from_utf8_lossy(bytes).lines().any(|l| l.starts_with("testcase:") || l.starts_with("route:"))
}
