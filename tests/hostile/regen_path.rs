//! `motor.regen_path: components` routes braking through the reducer, the
//! motor's generating output and the inverter, each loss booked (and the
//! motor heated) where it occurs. Without the key a file keeps VEHRON's
//! single factor, whose one `regen_efficiency` stood for all three and
//! heated the motor with all three losses.

use crate::common::{repo, vehron, write};
use crate::overspeed::{assert_sound_books, read_summary, term};
use serde_json::Value;
use std::path::Path;
use std::time::Duration;

const DEADLINE: Duration = Duration::from_secs(120);

const BETA: f64 = 0.8;
const ETA_REDUCER: f64 = 0.96;
const ETA_GEN: f64 = 0.9;
const ETA_INV: f64 = 0.95;

/// A sedan with round efficiencies and ceilings well above this braking.
fn vehicle(regen_path: &str) -> String {
    format!(
        "vehicle:\n  name: \"Regen bench\"\n  mass_kg: 1500\n  frontal_area_m2: 2.2\n  drag_coefficient: 0.28\n  wheel_radius_m: 0.32\n  primary_reduction_ratio: 9.0\n  transmission_efficiency: {ETA_REDUCER}\n\
battery:\n  model: rint\n  capacity_kwh: 60\n  nominal_voltage_v: 400\n  internal_resistance_ohm: 0.05\n  soc_init: 0.6\n\
motor:\n  peak_power_kw: 150\n  peak_torque_nm: 300\n  max_speed_rpm: 16000\n  generating_efficiency: {ETA_GEN}\n  inverter_efficiency: {ETA_INV}\n  regen_blend_factor: {BETA}\n  max_regen_power_kw: 150\n{regen_path}"
    )
}

/// 100 → 20 km/h at a constant 0.56 m/s² on the level: braking throughout.
fn run_deceleration(dir: &Path, vehicle_text: &str, tag: &str) -> (Value, String) {
    write(dir, "slow.csv", "time_s,speed_kmh\n0,100\n40,20\n");
    write(dir, "slow.yaml", "testcase:\n  name: \"Slowing\"\nroute:\n  mode: drive_cycle\n  drive_cycle_file: slow.csv\n");
    let v = format!("{tag}.yaml");
    write(dir, &v, vehicle_text);
    let out = format!("out/{tag}");
    vehron(dir, &["run", "--vehicle", &v, "--testcase", "slow.yaml", "--output", &out, "--quiet"], DEADLINE).assert_ok();
    let case = std::fs::read_dir(dir.join(&out)).unwrap().map(|e| e.unwrap().path()).find(|p| p.is_dir()).unwrap();
    (read_summary(&dir.join(&out)), std::fs::read_to_string(case.join("timeseries.csv")).unwrap())
}

#[track_caller]
fn close(what: &str, got: f64, want: f64) {
    assert!((got - want).abs() <= 1e-9 * want.abs().max(1.0), "{what}: {got} Wh, closed form {want} Wh");
}

/// (wheel power, motor loss) of a timeseries row, W.
fn wheel_and_motor_loss(csv: &str, row: usize) -> (f64, f64) {
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no {name} column"));
    let cells: Vec<f64> = lines.nth(row).unwrap().split(',').map(|c| c.parse().unwrap_or(f64::NAN)).collect();
    (cells[col("wheel_power_w")], cells[col("motor_loss_w")])
}

#[test]
fn components_book_dc_regen_and_each_loss_in_closed_form() {
    let dir = tempfile::tempdir().unwrap();
    let (s, csv) = run_deceleration(dir.path(), &vehicle("  regen_path: components\n"), "components");
    assert_sound_books(&s, "components");
    let braking = term(&s, "wheel_braking");
    assert!(braking > 50.0 && term(&s, "wheel_traction") == 0.0, "braking {braking} Wh, traction {}", term(&s, "wheel_traction"));
    let shaft = braking * BETA * ETA_REDUCER;
    close("DC regen", term(&s, "regen") + term(&s, "regen_refused"), braking * BETA * ETA_REDUCER * ETA_GEN * ETA_INV);
    close("friction", term(&s, "friction_brake"), braking * (1.0 - BETA));
    close("reducer", term(&s, "transmission_loss"), braking * BETA * (1.0 - ETA_REDUCER));
    close("motor", term(&s, "motor_loss"), shaft * (1.0 - ETA_GEN));
    close("inverter", term(&s, "inverter_loss"), shaft * ETA_GEN * (1.0 - ETA_INV));
    assert_eq!(term(&s, "regen_path_loss"), 0.0, "each loss is booked where it occurs");
    let regen_model = s["models"].as_array().unwrap().iter().find(|m| m["slot"] == "regen").unwrap();
    assert_eq!(regen_model["name"], "blended_components", "the summary names the path");
    // The motor heats with its own loss only.
    let (wheel_w, motor_loss_w) = wheel_and_motor_loss(&csv, 200);
    assert!(wheel_w < 0.0);
    assert!((motor_loss_w - -wheel_w * BETA * ETA_REDUCER * (1.0 - ETA_GEN)).abs() < 1e-6, "motor heat {motor_loss_w} W at {wheel_w} W");
}

#[test]
fn single_factor_is_the_default_and_heats_the_motor_with_the_whole_path_loss() {
    let dir = tempfile::tempdir().unwrap();
    let (absent, csv) = run_deceleration(dir.path(), &vehicle(""), "absent");
    let (explicit, _) = run_deceleration(dir.path(), &vehicle("  regen_path: single_factor\n"), "explicit");
    assert_eq!(absent["energy_breakdown_wh"], explicit["energy_breakdown_wh"]);
    assert_sound_books(&absent, "single factor");
    // generating_efficiency is not the single factor's path efficiency:
    // regen_efficiency (default 0.7) is, capped by nothing here.
    let braking = term(&absent, "wheel_braking");
    close("DC regen", term(&absent, "regen") + term(&absent, "regen_refused"), braking * BETA * 0.7);
    close("path loss", term(&absent, "regen_path_loss"), braking * BETA * 0.3);
    let (wheel_w, motor_loss_w) = wheel_and_motor_loss(&csv, 200);
    assert!((motor_loss_w - -wheel_w * BETA * 0.3).abs() < 1e-6, "motor heat {motor_loss_w} W at {wheel_w} W");
}

#[test]
fn the_dc_ceiling_caps_components_regen_and_friction_takes_the_rest() {
    let dir = tempfile::tempdir().unwrap();
    let text = vehicle("  regen_path: components\n").replace("max_regen_power_kw: 150", "max_regen_power_kw: 2");
    let (s, csv) = run_deceleration(dir.path(), &text, "capped");
    assert_sound_books(&s, "components, capped");
    // DC regen held at 2 kW for the whole 40 s.
    close("DC regen", term(&s, "regen") + term(&s, "regen_refused"), 2.0 * 40.0 / 3.6);
    assert!(term(&s, "friction_brake") > term(&s, "wheel_braking") * (1.0 - BETA) + 1.0);
    let (_, motor_loss_w) = wheel_and_motor_loss(&csv, 200);
    close("motor heat at the cap", motor_loss_w, 2000.0 / (ETA_GEN * ETA_INV) * (1.0 - ETA_GEN));
}

/// A file in VEHRON's format keeps the figures the engine gave it before
/// the components path existed (measured then, on the town loop).
#[test]
fn a_vehron_format_file_keeps_its_regen_figures() {
    let dir = tempfile::tempdir().unwrap();
    let ex = repo().join("tests/fixtures/vehron_format");
    let path = |f: &str| ex.join(f).to_str().unwrap().to_owned();
    vehron(dir.path(), &["run", "--vehicle", &path("midsize_sedan.yaml"), "--testcase", &path("town_loop.yaml"), "--output", "out", "--quiet"], DEADLINE).assert_ok();
    let s = read_summary(&dir.path().join("out"));
    for (key, wh) in [("net", 141.68917707990926), ("regen", 59.325797299738475), ("regen_path_loss", 25.425341699887934), ("friction_brake", 0.13020336851729242), ("motor_loss", 19.74459034134984)] {
        assert!((term(&s, key) - wh).abs() <= 1e-12 * wh, "{key}: {} Wh, was {wh} Wh", term(&s, key));
    }
}

/// Every packaged vehicle, switched to the components path, still books
/// no negative loss on the WLTC, and its books close.
#[test]
fn packaged_vehicles_on_the_components_path_book_no_negative_loss() {
    let dir = tempfile::tempdir().unwrap();
    let wltc = repo().join("resources/testcases/wltc_class3b.yaml");
    let mut names: Vec<_> = std::fs::read_dir(repo().join("resources/vehicles")).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|e| e == "yaml")).collect();
    names.sort();
    let resources = repo().join("resources");
    let models = format!("{}/", resources.join("models").display());
    let r0_table = resources.join("vehicles/case_a_r0_table.csv").display().to_string();
    for v in names {
        let name = v.file_stem().unwrap().to_string_lossy().into_owned();
        // A copy in the temporary folder, its relative paths made absolute.
        let text = std::fs::read_to_string(&v).unwrap().replacen("\nmotor:\n", "\nmotor:\n  regen_path: components\n", 1).replace("../models/", &models).replace("case_a_r0_table.csv", &r0_table);
        assert!(text.contains("regen_path: components"), "{name}: no motor section found");
        let copy = write(dir.path(), &format!("{name}.yaml"), &text);
        let out = dir.path().join(&name);
        let r = vehron(dir.path(), &["run", "--vehicle", copy.to_str().unwrap(), "--testcase", wltc.to_str().unwrap(), "--output", out.to_str().unwrap(), "--quiet"], DEADLINE);
        r.assert_ok();
        let s = read_summary(&out);
        assert_sound_books(&s, &format!("{name} (components) × WLTC"));
        assert!(term(&s, "regen") > 0.0 && term(&s, "regen_path_loss") == 0.0, "{name}");
    }
}
