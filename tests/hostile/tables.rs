//! The config layer through the real binary: the resolved YAML of a case
//! package states every value the run used (derived defaults included),
//! and table parameters given as a CSV file travel into the package like
//! every other input.

use crate::common::{vehron, visible_dirs, write};
use std::path::{Path, PathBuf};
use std::time::Duration;

const DEADLINE: Duration = Duration::from_secs(120);

/// A vehicle that leaves every derived default to the loader.
const BARE_VEHICLE: &str = "vehicle:\n  name: car\n  mass_kg: 1500\n  frontal_area_m2: 2.2\n  drag_coefficient: 0.28\n  wheel_radius_m: 0.32\n  primary_reduction_ratio: 9\n\
    battery:\n  model: ecm_2rc\n  capacity_kwh: 60\n  nominal_voltage_v: 400\n  internal_resistance_ohm: 0.05\n\
    motor:\n  peak_power_kw: 150\n  peak_torque_nm: 300\n  max_speed_rpm: 15000\n";

const TESTCASE: &str = "testcase:\n  name: t\nroute:\n  mode: parametric\n  distance_km: 0.5\n  target_speed_kmh: 60\n";

/// Runs the pair in `dir` and returns the one package folder.
fn run_pair(dir: &Path, vehicle_yaml: &str) -> (crate::common::Run, Option<PathBuf>) {
    write(dir, "v.yaml", vehicle_yaml);
    write(dir, "t.yaml", TESTCASE);
    let r = vehron(dir, &["run", "--vehicle", "v.yaml", "--testcase", "t.yaml", "--output", "out"], DEADLINE);
    let package = visible_dirs(&dir.join("out")).into_iter().next();
    (r, package)
}

/// The value of `key:` under `section:` in a resolved YAML file.
fn resolved_value(yaml: &str, section: &str, key: &str) -> String {
    let body = yaml.split(&format!("\n{section}:\n")).nth(1).or_else(|| yaml.strip_prefix(&format!("{section}:\n"))).unwrap_or_else(|| panic!("no {section}:"));
    let line = body.lines().take_while(|l| l.starts_with(' ')).find(|l| l.trim_start().starts_with(&format!("{key}:"))).unwrap_or_else(|| panic!("no {section}.{key}"));
    line.split_once(": ").unwrap().1.to_string()
}

#[test]
fn resolved_yaml_states_the_derived_defaults_the_run_used() {
    let t = tempfile::tempdir().unwrap();
    let (r, package) = run_pair(t.path(), BARE_VEHICLE);
    r.assert_ok();
    let package = package.expect("a case package");
    let v = std::fs::read_to_string(package.join("vehicle_resolved.yaml")).unwrap();
    // Each of these was `null` before the config layer resolved them.
    for (section, key, expected) in [
        ("motor", "max_regen_power_kw", "67.5"),
        ("motor", "max_regen_torque_nm", "300.0"),
        ("motor", "regen_efficiency", "0.7"),
        ("battery", "r0_ohm", "0.05"),
        ("battery", "r1_ohm", "0.03"),
        ("battery", "c1_f", "8000.0"),
        ("battery", "c2_f", "35000.0"),
        ("battery", "ocv_empty_v", "360.0"),
        ("battery", "ocv_full_v", "432.0"),
        ("battery", "ocv_shape_gain", "0.08"),
        ("charging", "charge_resistance_ohm", "0.05"),
    ] {
        assert_eq!(resolved_value(&v, section, key), expected, "{section}.{key} in\n{v}");
    }
    assert!(resolved_value(&v, "motor", "base_speed_rpm").starts_with("4774.64"), "{v}");
    // The ECM's OCV at soc_max 0.98 plus 0.05 ohm × 5 A (no longer 1.05 × nominal, which this curve passes at SoC 0.77).
    assert!(resolved_value(&v, "charging", "target_voltage_v").starts_with("436.3276"), "{v}");
    let tc = std::fs::read_to_string(package.join("testcase_resolved.yaml")).unwrap();
    assert_eq!(resolved_value(&tc, "charging", "target_soc"), "0.8", "{tc}");
    assert_eq!(resolved_value(&tc, "simulation", "max_duration_s"), "3600.0", "{tc}");
}

const R0_CSV: &str = "temperature[K]\\soc[1],0.0,0.5,1.0\n263.15,0.20,0.15,0.16\n298.15,0.10,0.08,0.09\n";
/// sha256 of [`R0_CSV`], computed once outside the program under test.
const R0_CSV_SHA256: &str = "791d5213d8ede295c557ce37b1af06f70bcabd269b9119e9760e809685428a76";

#[test]
fn a_csv_table_parameter_is_copied_into_the_package_and_hashed() {
    let t = tempfile::tempdir().unwrap();
    write(t.path(), "r0_table.csv", R0_CSV);
    // The native rint reads an R0 table over (temperature, SoC) since issue 12.
    let vehicle = BARE_VEHICLE.replace("  model: ecm_2rc\n", "  model: rint\n  params:\n    r0_table_ohm: { csv: r0_table.csv }\n");
    let (r, package) = run_pair(t.path(), &vehicle);
    r.assert_ok();
    assert!(!r.stderr.contains("battery.params"), "the table is read, not warned about:\n{}", r.stderr);
    let package = package.expect("a case package");
    assert_eq!(std::fs::read_to_string(package.join("inputs/r0_table.csv")).unwrap(), R0_CSV);
    let manifest: serde_json::Value = serde_json::from_slice(&std::fs::read(package.join("manifest.json")).unwrap()).unwrap();
    let entry = manifest["files"].as_array().unwrap().iter().find(|f| f["path"] == "inputs/r0_table.csv").unwrap_or_else(|| panic!("not in the manifest: {manifest}"));
    assert_eq!(entry["sha256"], R0_CSV_SHA256);
    let summary: serde_json::Value = serde_json::from_slice(&std::fs::read(package.join("summary.json")).unwrap()).unwrap();
    let input = summary["inputs"].as_array().unwrap().iter().find(|i| i["role"] == "param_table").unwrap_or_else(|| panic!("{}", summary["inputs"]));
    assert_eq!(input["path"], "r0_table.csv");
    // The resolved vehicle states the table the run was given, inline.
    let resolved = std::fs::read_to_string(package.join("vehicle_resolved.yaml")).unwrap();
    assert!(resolved.contains("        - [0.2, 0.15, 0.16]\n"), "{resolved}");
}

#[test]
fn a_bad_csv_table_is_refused_at_its_line_before_any_run() {
    let t = tempfile::tempdir().unwrap();
    write(t.path(), "r0_table.csv", &R0_CSV.replace("298.15,", "200.0,"));
    let vehicle = BARE_VEHICLE.replace("  model: ecm_2rc\n", "  model: rint\n  params:\n    r0_table_ohm: { csv: r0_table.csv }\n");
    let (r, package) = run_pair(t.path(), &vehicle);
    r.assert_refused().assert_stderr_contains("r0_table.csv:1:1: axis `temperature` is not strictly increasing at point 2 (263.15 then 200)");
    assert!(package.is_none(), "nothing written for bad input");
}

#[test]
fn a_battery_component_named_as_the_motor_is_refused_naming_the_motor_slot() {
    let t = tempfile::tempdir().unwrap();
    std::fs::copy(crate::common::repo().join("resources/models/rint_c_battery.wasm"), t.path().join("motor.wasm")).unwrap();
    let vehicle = BARE_VEHICLE.replace("motor:\n", "motor:\n  model: wasm\n  wasm_file: motor.wasm\n");
    write(t.path(), "v.yaml", &vehicle);
    vehron(t.path(), &["validate", "v.yaml"], DEADLINE).assert_ok();
    let (r, package) = run_pair(t.path(), &vehicle);
    r.assert_refused()
        .assert_stderr_contains("v.yaml:15:3: motor.wasm_file: model motor.wasm")
        .assert_stderr_contains("exports vehron:models/battery@0.1.0 but the motor slot needs vehron:models/motor@0.2.0");
    assert!(package.is_none());
}

#[test]
fn a_table_for_a_numbers_only_component_is_refused_naming_the_key() {
    let t = tempfile::tempdir().unwrap();
    let table = "    c1_f: 9000\n    ocv_v:\n      axes:\n        - { name: soc, unit: \"1\", points: [0.0, 1.0] }\n      values: [620.0, 790.0]\n";
    let vehicle = crate::common::resource("vehicles/case_a_wasm_ecm_heat_pump.yaml").replace("    c1_f: 9000\n", table);
    write(t.path(), "v.yaml", &vehicle);
    write(t.path(), "t.yaml", TESTCASE);
    let r = vehron(t.path(), &["run", "--vehicle", "v.yaml", "--testcase", "t.yaml", "--output", "out"], DEADLINE);
    r.assert_refused().assert_stderr_contains("parameter `ocv_v` is a table; table parameters need a vehron:models@0.2.0 model (this one is built against 0.1.0)");
    assert!(visible_dirs(&t.path().join("out")).is_empty(), "nothing written for bad input");
}
