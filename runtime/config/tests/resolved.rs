//! The resolved view states every value a run uses: derived defaults are
//! filled by the config layer (`defaults.rs`), so `*_resolved.yaml` has no
//! `null` where the run used a number, and each derived default reads
//! back as its rule says.

use serde_json::Value as Json;
use std::path::{Path, PathBuf};
use vehron_config::*;

fn resources() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../resources")
}

fn fs() -> Filesystem<'static> {
    Filesystem { packaged: None }
}

/// Keys whose `null` means "none in this run", not a missing number: an
/// absent optional file or class name, an unset limit, the efficiency
/// formula (no fixed generating efficiency), no distance stop.
const NULL_MEANS_NONE: &[&str] = &[
    "battery.wasm_file",
    "battery.external_module_path",
    "battery.external_class_name",
    "battery.max_voltage_v",
    "battery.min_voltage_v",
    "battery.cells_in_series",
    "battery.max_cell_voltage_v",
    "battery.min_cell_voltage_v",
    "hvac.wasm_file",
    "hvac.external_module_path",
    "hvac.external_class_name",
    "motor.wasm_file",
    "motor.map_file",
    "motor.generating_efficiency",
    "charging.max_charge_current_a",
    "charging.temp_min_charge_c",
    "charging.temp_max_charge_c",
    "route.distance_km",
    "route.drive_cycle_file",
    "route.repeat",
    // No derating unless the continuous rating is given.
    "motor.continuous_power_kw",
    "motor.continuous_torque_nm",
    "charging.dc_curve_file",
    "road_load.f0_n",
    "road_load.f1_n_per_kmh",
    "road_load.f2_n_per_kmh2",
    "environment.pressure_kpa",
    // No pin unless the vehicle insists on one file.
    "battery.wasm_sha256",
    "hvac.wasm_sha256",
    "motor.wasm_sha256",
];

fn nulls(json: &Json) -> Vec<String> {
    let mut out = Vec::new();
    for (section, fields) in json.as_object().unwrap() {
        for (key, value) in fields.as_object().unwrap() {
            let path = format!("{section}.{key}");
            if value.is_null() && !NULL_MEANS_NONE.contains(&path.as_str()) {
                out.push(path);
            }
        }
    }
    out
}

fn packaged(folder: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(resources().join(folder)).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|e| e == "yaml")).collect();
    files.sort();
    assert!(!files.is_empty());
    files
}

#[test]
fn every_packaged_vehicle_and_testcase_resolves_without_null_numbers() {
    let testcases: Vec<TestcaseConfig> = packaged("testcases").iter().map(|p| load_testcase(p, &fs()).unwrap_or_else(|e| panic!("{e}"))).collect();
    for path in packaged("vehicles") {
        let v = load_vehicle(&path, &fs()).unwrap_or_else(|e| panic!("{e}"));
        let yaml = emit::to_yaml(&v.resolved_json());
        assert_eq!(nulls(&v.resolved_json()), Vec::<String>::new(), "{}:\n{yaml}", path.display());
        for t in &testcases {
            let json = t.resolved_json_for(&v);
            assert_eq!(nulls(&json), Vec::<String>::new(), "{} with {}", t.identity.name, path.display());
            assert!(json["charging"]["target_soc"].is_f64());
        }
    }
}

const VEHICLE: &str = "vehicle:\n  name: car\n  mass_kg: 1500\n  frontal_area_m2: 2.2\n  drag_coefficient: 0.28\n  wheel_radius_m: 0.32\n  primary_reduction_ratio: 9\n\
    battery:\n  model: ecm_2rc\n  capacity_kwh: 60\n  nominal_voltage_v: 400\n  internal_resistance_ohm: 0.05\n  soc_max: 0.75\n\
    motor:\n  peak_power_kw: 150\n  peak_torque_nm: 300\n  max_speed_rpm: 15000\n";

fn vehicle(extra: &str) -> VehicleConfig {
    // `extra` is appended lines `section.key: value`, so one default at a
    // time can be overridden.
    let mut text = VEHICLE.to_string();
    for line in extra.lines() {
        let (path, value) = line.split_once(": ").unwrap();
        let (section, key) = path.split_once('.').unwrap();
        let at = text.find(&format!("{section}:\n")).map(|i| i + section.len() + 2).unwrap_or_else(|| {
            text.push_str(&format!("{section}:\n"));
            text.len()
        });
        text.insert_str(at, &format!("  {key}: {value}\n"));
    }
    parse_vehicle(text.as_bytes(), "v.yaml", Path::new("."), &fs()).unwrap_or_else(|e| panic!("{e}"))
}

fn resolved(v: &VehicleConfig, path: &str) -> Json {
    let (section, key) = path.split_once('.').unwrap();
    v.resolved_json()[section][key].clone()
}

#[test]
fn a_lumped_pack_defaults_to_a_realistic_heat_capacity() {
    // 60 kWh at 6.5 kJ/K per kWh: 390 kJ/K (about a 400 kg pack), not VEHRON's 25.
    assert_eq!(resolved(&vehicle("thermal.battery_model: lumped"), "battery.thermal_mass_kjk"), serde_json::json!(6.5 * 60.0));
    assert_eq!(resolved(&vehicle(""), "battery.thermal_mass_kjk"), serde_json::json!(25.0));
    assert_eq!(resolved(&vehicle("thermal.battery_model: lumped\nbattery.thermal_mass_kjk: 80"), "battery.thermal_mass_kjk"), serde_json::json!(80.0));
}

#[test]
fn regen_ceiling_defaults_to_045_of_peak_power_and_torque_to_peak_torque() {
    let v = vehicle("");
    assert_eq!(resolved(&v, "motor.max_regen_power_kw"), serde_json::json!(0.45 * 150.0));
    assert_eq!(resolved(&v, "motor.max_regen_torque_nm"), serde_json::json!(300.0));
    assert_eq!(resolved(&vehicle("motor.max_regen_power_kw: 50"), "motor.max_regen_power_kw"), serde_json::json!(50.0));
}

#[test]
fn regen_efficiency_defaults_to_07_without_replacing_the_motor_formula() {
    let v = vehicle("");
    assert_eq!(resolved(&v, "motor.regen_efficiency"), serde_json::json!(0.7));
    assert_eq!(resolved(&v, "motor.generating_efficiency"), Json::Null, "the default leaves the motor's formula in place");
    let given = vehicle("motor.regen_efficiency: 0.85");
    assert_eq!(resolved(&given, "motor.generating_efficiency"), serde_json::json!(0.85), "a given one also fixes the generating efficiency");
    let both = vehicle("motor.regen_efficiency: 0.85\nmotor.generating_efficiency: 0.9");
    assert_eq!(resolved(&both, "motor.generating_efficiency"), serde_json::json!(0.9));
}

#[test]
fn corner_speed_defaults_to_peak_power_over_peak_torque_clipped_to_max_speed() {
    let rpm = resolved(&vehicle(""), "motor.base_speed_rpm").as_f64().unwrap();
    assert!((rpm - 150_000.0 / 300.0 * 30.0 / std::f64::consts::PI).abs() < 1e-9, "{rpm}");
    let weak = parse_vehicle(VEHICLE.replace("peak_torque_nm: 300", "peak_torque_nm: 10").as_bytes(), "v.yaml", Path::new("."), &fs()).unwrap();
    let clipped = resolved(&weak, "motor.base_speed_rpm").as_f64().unwrap();
    assert!((clipped - 15_000.0).abs() < 1e-9, "{clipped}");
}

#[test]
fn ecm_values_default_from_the_pack_data() {
    let v = vehicle("");
    for (key, expected) in
        [("r0_ohm", 0.05), ("r1_ohm", 0.6 * 0.05), ("c1_f", 8000.0), ("r2_ohm", 0.9 * 0.05), ("c2_f", 35_000.0), ("ocv_empty_v", 0.90 * 400.0), ("ocv_full_v", 1.08 * 400.0), ("ocv_shape_gain", 0.08)]
    {
        assert_eq!(resolved(&v, &format!("battery.{key}")), serde_json::json!(expected), "{key}");
    }
    // R1 and R2 follow a given R0.
    let v = vehicle("battery.r0_ohm: 0.1");
    assert_eq!((v.battery.r1_ohm, v.battery.r2_ohm), (0.6 * 0.1, 0.9 * 0.1));
}

#[test]
fn cv_voltage_reaches_soc_max_on_the_ocv_curve() {
    // ECM: OCV(soc_max 0.75) + charge_resistance_ohm × termination_current_a.
    let ecm = vehicle("");
    let expected = vehron_config::defaults::pack_ocv_v(&ecm.battery, 0.75).unwrap() + 0.05 * 5.0;
    assert_eq!(resolved(&ecm, "charging.target_voltage_v"), serde_json::json!(expected));
    let ocv = 360.0 + 0.75 * 72.0 + 0.08 * 72.0 * 1f64.tanh();
    assert!((expected - (ocv + 0.25)).abs() < 1e-9, "{expected}");
    let given_full = vehicle("battery.ocv_full_v: 420");
    let expected = 360.0 + 0.75 * 60.0 + 0.08 * 60.0 * 1f64.tanh() + 0.25;
    assert!((resolved(&given_full, "charging.target_voltage_v").as_f64().unwrap() - expected).abs() < 1e-9, "an ECM follows its curve");
    assert_eq!(resolved(&vehicle("battery.ocv_full_v: 420\ncharging.target_voltage_v: 410"), "charging.target_voltage_v"), serde_json::json!(410.0));
    assert_eq!(resolved(&ecm, "charging.charge_resistance_ohm"), serde_json::json!(0.05));
}

#[test]
fn cv_voltage_of_a_flat_rint_ocv_stays_out_of_reach() {
    let rint = |extra: &str| {
        let text = format!("{}{extra}", VEHICLE.replace("model: ecm_2rc", "model: rint"));
        parse_vehicle(text.as_bytes(), "car.yaml", &resources().join("vehicles"), &fs()).unwrap_or_else(|e| panic!("{e}"))
    };
    // Nominal + R × the pack's 2 C charge limit (150 Ah × 2 = 300 A).
    assert_eq!(resolved(&rint(""), "charging.target_voltage_v"), serde_json::json!(400.0 + 0.05 * 300.0));
    assert_eq!(resolved(&rint("charging:\n  target_voltage_v: 401\n"), "charging.target_voltage_v"), serde_json::json!(401.0));
}

#[test]
fn a_null_asks_for_the_derived_value_like_an_absent_key() {
    let (null, absent) = (vehicle("motor.max_regen_power_kw: null"), vehicle(""));
    assert_eq!(null.resolved_json(), absent.resolved_json());
}

fn testcase(text: &str) -> TestcaseConfig {
    parse_testcase(text.as_bytes(), "t.yaml", &resources().join("testcases"), &fs()).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn testcase_defaults_duration_repeat_and_target_soc() {
    let cycle = "testcase:\n  name: t\nroute:\n  mode: drive_cycle\n  drive_cycle_file: ../drive_cycles/midc.csv\n";
    let t = testcase(cycle);
    let json = t.resolved_json_for(&vehicle(""));
    assert_eq!(json["simulation"]["max_duration_s"], serde_json::json!(3600.0));
    assert_eq!(json["route"]["repeat"], serde_json::json!(1));
    assert_eq!(json["charging"]["target_soc"], serde_json::json!(0.75), "min(soc_max 0.75, 0.8)");
    assert_eq!(json["simulation"]["rate_divisors"]["motor"], serde_json::json!(1));
    let range = testcase(&format!("{cycle}  range_test: true\n"));
    assert_eq!(range.resolved_json()["simulation"]["max_duration_s"], serde_json::json!(720_000.0));
    assert_eq!(range.route.repeat, None, "a range test repeats until soc_min");
    let target = testcase(&format!("{cycle}charging:\n  target_soc: 0.6\n"));
    assert_eq!(target.resolved_json_for(&vehicle(""))["charging"]["target_soc"], serde_json::json!(0.6));
}

#[test]
fn choices_load_as_enums() {
    let v = vehicle("");
    assert_eq!((v.battery.model, v.motor.model, v.hvac.model), (BatteryKind::Ecm2Rc, MotorKind::Analytical, HvacKind::CabinLoad));
    let e = parse_vehicle(VEHICLE.replace("ecm_2rc", "ecm2rc").as_bytes(), "v.yaml", Path::new("."), &fs()).unwrap_err().to_string();
    assert!(e.contains("battery.model: expected one of `rint`, `ecm_2rc`, `wasm`, `external`, found \"ecm2rc\"") && e.contains("did you mean `ecm_2rc`?"), "{e}");
}
