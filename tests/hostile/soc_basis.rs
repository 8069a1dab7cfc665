//! Defect 3, the SoC basis, through the real binary: both native packs
//! counted charge on Ah = kWh / V_nom, so the ECM (mean OCV 0.99 × V_nom
//! with the default curve) held 1 % less energy from full to empty than
//! its `capacity_kwh` and every SoC step was 1 % too large. Now the charge
//! basis is `battery.capacity_ah`, by default kWh / mean OCV of the
//! chosen model, and the resolved YAML states it.

use crate::common::{resource, vehron, visible_dirs, write, Run};
use std::path::{Path, PathBuf};
use std::time::Duration;

const DEADLINE: Duration = Duration::from_secs(300);

/// A small ECM pack, so a parametric drive empties it in minutes.
const SMALL_ECM: &str = "vehicle:\n  name: small ecm\n  mass_kg: 1500\n  frontal_area_m2: 2.2\n  drag_coefficient: 0.28\n  wheel_radius_m: 0.32\n  primary_reduction_ratio: 9\n\
    battery:\n  model: ecm_2rc\n  capacity_kwh: 5\n  nominal_voltage_v: 400\n  internal_resistance_ohm: 0.05\n  soc_init: 1.0\n  soc_min: 0.0\n  soc_max: 1.0\n\
    motor:\n  peak_power_kw: 150\n  peak_torque_nm: 300\n  max_speed_rpm: 15000\n";

/// Drives on at 50 km/h until the pack is empty.
const TO_EMPTY: &str = "testcase:\n  name: to empty\nroute:\n  mode: parametric\n  distance_km: 1000\n  target_speed_kmh: 50\nsimulation:\n  stop_on_soc_min: true\n  max_duration_s: 20000\n";

fn run_pair(dir: &Path, vehicle: &str, testcase: &str) -> (Run, PathBuf) {
    write(dir, "v.yaml", vehicle);
    write(dir, "t.yaml", testcase);
    let r = vehron(dir, &["run", "--vehicle", "v.yaml", "--testcase", "t.yaml", "--output", "out", "--quiet"], DEADLINE);
    r.assert_ok();
    let package = visible_dirs(&dir.join("out")).into_iter().next().expect("a case package");
    (r, package)
}

fn summary(package: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(package.join("summary.json")).unwrap()).unwrap()
}

/// Chemical energy drawn, Wh: terminal energy plus internal loss.
fn chemical_wh(s: &serde_json::Value) -> f64 {
    let e = &s["energy_breakdown_wh"];
    e["battery_terminal"].as_f64().unwrap() + e["battery_loss"].as_f64().unwrap()
}

/// `battery.<key>` of the package's resolved vehicle.
fn resolved_battery(package: &Path, key: &str) -> f64 {
    let v = std::fs::read_to_string(package.join("vehicle_resolved.yaml")).unwrap();
    let body = v.split("\nbattery:\n").nth(1).expect("a battery section");
    let line = body.lines().take_while(|l| l.starts_with(' ')).find(|l| l.trim_start().starts_with(&format!("{key}:"))).unwrap_or_else(|| panic!("no battery.{key} in\n{v}"));
    line.split_once(": ").unwrap().1.trim().parse().unwrap()
}

/// ∫ OCV ds of the default ECM curve from `s0` to `s1`, in units of V_nom:
/// OCV = 0.90 + 0.18 s + 0.08 · 0.18 · tanh(4 (s − 0.5)).
fn ocv_integral_vnom(s0: f64, s1: f64) -> f64 {
    let f = |s: f64| 0.90 * s + 0.09 * s * s + 0.08 * 0.18 * (4.0 * (s - 0.5)).cosh().ln() / 4.0;
    f(s1) - f(s0)
}

#[test]
fn an_ecm_drained_from_full_to_empty_gives_its_stated_kwh() {
    let dir = tempfile::tempdir().unwrap();
    let (_, package) = run_pair(dir.path(), SMALL_ECM, TO_EMPTY);
    let s = summary(&package);
    assert!(s["soc_final"].as_f64().unwrap() < 1e-9, "the pack is emptied: {}", s["soc_final"]);
    // Before the fix: 4950 Wh, the OCV mean (0.99 V_nom) times kWh / V_nom.
    let wh = chemical_wh(&s);
    assert!((wh - 5000.0).abs() < 0.001 * 5000.0, "∫ OCV·I dt = {wh} Wh of 5000 Wh");
    // The basis is stated: 5 kWh over the mean OCV, (360 + 432) / 2 V.
    assert!((resolved_battery(&package, "capacity_ah") - 5000.0 / 396.0).abs() < 1e-9);
}

#[test]
fn on_a_cycle_the_chemical_energy_is_the_ocv_integral_over_the_soc_drop() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "wltc.csv", &resource("drive_cycles/wltc_class3b.csv"));
    let testcase = resource("testcases/wltc_class3b.yaml").replace("../drive_cycles/wltc_class3b.csv", "wltc.csv");
    let vehicle = resource("vehicles/case_a_compact_fastback_84kwh.yaml").replace("  model: rint\n", "  model: ecm_2rc\n");
    let (_, package) = run_pair(dir.path(), &vehicle, &testcase);
    let s = summary(&package);
    let (s0, s1) = (s["soc_initial"].as_f64().unwrap(), s["soc_final"].as_f64().unwrap());
    let capacity_ah = resolved_battery(&package, "capacity_ah");
    assert!((capacity_ah - 84_000.0 / (0.99 * 697.0)).abs() < 1e-9, "{capacity_ah}");
    // Chemical energy = charge basis × ∫ OCV ds over the SoC the run used.
    let expected_wh = capacity_ah * ocv_integral_vnom(s1, s0) * 697.0;
    let wh = chemical_wh(&s);
    assert!((wh - expected_wh).abs() < 0.001 * expected_wh, "chemical {wh} Wh vs {expected_wh} Wh from the SoC drop");
}

#[test]
fn an_explicit_capacity_ah_wins_and_the_rint_basis_is_unchanged() {
    let dir = tempfile::tempdir().unwrap();
    let rint = SMALL_ECM.replace("model: ecm_2rc", "model: rint");
    let (_, package) = run_pair(dir.path(), &rint, TO_EMPTY);
    assert_eq!(resolved_battery(&package, "capacity_ah"), 12.5, "rint: 5 kWh / 400 V");
    assert!((chemical_wh(&summary(&package)) - 5000.0).abs() < 0.001 * 5000.0);
    let dir = tempfile::tempdir().unwrap();
    let given = SMALL_ECM.replace("  soc_init: 1.0\n", "  capacity_ah: 10\n  soc_init: 1.0\n");
    let (_, package) = run_pair(dir.path(), &given, TO_EMPTY);
    assert_eq!(resolved_battery(&package, "capacity_ah"), 10.0);
    let wh = chemical_wh(&summary(&package));
    assert!((wh - 10.0 * 396.0).abs() < 0.001 * 3960.0, "10 Ah over the 396 V mean: {wh} Wh");
}
