//! Road-load options through the real binary (issue 12): each is opt-in,
//! changes the wheel figures by its closed-form amount, and a bad
//! combination is refused at load with the file, line:col and YAML path.
//! A VEHRON file's `road_load: {model: steady_state}` is read, not dropped.

use crate::common::{repo, vehron, visible_dirs, write, Run};
use serde_json::Value;
use std::path::Path;
use std::time::Duration;

/// Generous: each run takes well under a second; only a hang gets near this.
const DEADLINE: Duration = Duration::from_secs(180);
/// As the engine (`vehron_core::G_MS2`).
const G_MS2: f64 = 9.81;
const MASS_KG: f64 = 1500.0;
const CD_A_M2: f64 = 0.3 * 2.0;
const CRR: f64 = 0.01;
/// 90 km/h.
const SPEED_MS: f64 = 25.0;

/// A plain vehicle with `extra` appended (whole sections, or keys of a
/// section the base leaves out).
fn vehicle(vehicle_keys: &str, extra: &str) -> String {
    format!(
        "vehicle:\n  name: \"Road-load probe\"\n  mass_kg: {MASS_KG}\n  frontal_area_m2: 2.0\n  drag_coefficient: 0.3\n  wheel_radius_m: 0.3\n  primary_reduction_ratio: 9.0\n{vehicle_keys}\
battery:\n  capacity_kwh: 60\n  nominal_voltage_v: 400\n  internal_resistance_ohm: 0.05\n\
motor:\n  peak_power_kw: 150\n  peak_torque_nm: 300\n  max_speed_rpm: 15000\n\
tyre:\n  rolling_resistance_coeff: {CRR}\n{extra}"
    )
}

/// 10 km at a constant 90 km/h on the flat, no wind; `extra` appended.
fn cruise(extra: &str) -> String {
    format!("testcase:\n  name: cruise\nroute:\n  mode: parametric\n  distance_km: 10\n  target_speed_kmh: 90\n{extra}")
}

fn run_pair(dir: &Path, vehicle: &str, testcase: &str) -> Run {
    write(dir, "vehicle.yaml", vehicle);
    write(dir, "testcase.yaml", testcase);
    vehron(dir, &["run", "--vehicle", "vehicle.yaml", "--testcase", "testcase.yaml", "--output", "out", "--json", "--quiet"], DEADLINE)
}

/// Runs the pair in a fresh folder and returns its summary.
fn summary(vehicle: &str, testcase: &str) -> Value {
    summary_in(tempfile::tempdir().unwrap().path(), vehicle, testcase)
}

fn summary_in(dir: &Path, vehicle: &str, testcase: &str) -> Value {
    let _ = std::fs::remove_dir_all(dir.join("out"));
    let r = run_pair(dir, vehicle, testcase);
    r.assert_ok();
    serde_json::from_str(&r.stdout).expect("summary JSON on stdout")
}

fn wh(s: &Value, term: &str) -> f64 {
    s["energy_breakdown_wh"][term].as_f64().unwrap_or_else(|| panic!("no {term} in {s}"))
}

/// Metres driven at the cruise speed (the run starts at speed).
fn cruise_distance_m(s: &Value) -> f64 {
    SPEED_MS * s["sim_time_s"].as_f64().unwrap()
}

#[track_caller]
fn assert_close(found: f64, exact: f64, what: &str) {
    assert!((found - exact).abs() <= 1e-9 * exact.abs().max(1.0), "{what}: {found} vs closed form {exact}");
}

#[track_caller]
fn assert_refused_at(vehicle: &str, testcase: &str, needle: &str) {
    let dir = tempfile::tempdir().unwrap();
    let r = run_pair(dir.path(), vehicle, testcase);
    r.assert_refused().assert_stderr_contains(needle);
    assert!(visible_dirs(&dir.path().join("out")).is_empty(), "bad input left a case package");
}

#[test]
fn coastdown_replaces_aero_and_rolling_by_f_times_d() {
    let (f0, f1, f2) = (140.0, 0.6, 0.032);
    let road = format!("road_load:\n  model: coastdown\n  f0_n: {f0}\n  f1_n_per_kmh: {f1}\n  f2_n_per_kmh2: {f2}\n");
    let s = summary(&vehicle("", &road), &cruise(""));
    let d_m = cruise_distance_m(&s);
    let v_kmh = 90.0;
    assert_close(wh(&s, "aero"), f2 * v_kmh * v_kmh * d_m / 3600.0, "f2 v² is booked as aero");
    assert_close(wh(&s, "rolling"), (f0 + f1 * v_kmh) * d_m / 3600.0, "f0 + f1 v is booked as rolling");
    assert_close(wh(&s, "wheel_traction"), (f0 + f1 * v_kmh + f2 * v_kmh * v_kmh) * d_m / 3600.0, "E = F d");
}

#[test]
fn steady_state_defaults_are_the_paper_road_load() {
    // No key: the figures of before, ρ 1.225 and the (1 + 0.01 v) factor.
    let s = summary(&vehicle("", ""), &cruise(""));
    let d_m = cruise_distance_m(&s);
    assert_close(wh(&s, "aero"), 0.5 * 1.225 * CD_A_M2 * SPEED_MS * SPEED_MS * d_m / 3600.0, "default aero");
    assert_close(wh(&s, "rolling"), MASS_KG * G_MS2 * CRR * (1.0 + 0.01 * SPEED_MS) * d_m / 3600.0, "default rolling");
    // The explicit VEHRON spelling changes nothing.
    let explicit = summary(&vehicle("", "road_load:\n  model: steady_state\n"), &cruise(""));
    assert_eq!(explicit["energy_breakdown_wh"], s["energy_breakdown_wh"]);
    assert_eq!(explicit["energy_wh"], s["energy_wh"]);
}

#[test]
fn a_zero_rolling_speed_coefficient_drops_the_speed_factor() {
    let base = summary(&vehicle("", ""), &cruise(""));
    let s = summary(&vehicle("", "  rolling_speed_coeff_s_per_m: 0\n"), &cruise(""));
    let d_m = cruise_distance_m(&s);
    assert_close(wh(&s, "rolling"), MASS_KG * G_MS2 * CRR * d_m / 3600.0, "rolling without the speed factor");
    assert_close(wh(&base, "rolling") - wh(&s, "rolling"), MASS_KG * G_MS2 * CRR * 0.01 * SPEED_MS * d_m / 3600.0, "the move is the factor's share");
    assert_eq!(wh(&s, "aero"), wh(&base, "aero"));
}

#[test]
fn density_from_pressure_at_0_c_is_1_2922() {
    let env = "environment:\n  ambient_temp_c: 0\n  pressure_kpa: 101.325\n";
    let dir = tempfile::tempdir().unwrap();
    let r = run_pair(dir.path(), &vehicle("", ""), &cruise(env));
    r.assert_ok();
    let s: Value = serde_json::from_str(&r.stdout).unwrap();
    let rho: f64 = 101_325.0 / (287.05 * 273.15);
    assert!((rho - 1.2922).abs() < 1e-4, "{rho}");
    let d_m = cruise_distance_m(&s);
    assert_close(wh(&s, "aero"), 0.5 * rho * CD_A_M2 * SPEED_MS * SPEED_MS * d_m / 3600.0, "aero at the derived density");
    // The package states the density the run used.
    let case = visible_dirs(&dir.path().join("out")).pop().expect("a case package");
    let resolved = std::fs::read_to_string(case.join("testcase_resolved.yaml")).unwrap();
    assert!(resolved.contains("air_density_kg_m3: 1.2922"), "{resolved}");
    // A given density is used as such.
    let s = summary(&vehicle("", ""), &cruise("environment:\n  air_density_kg_m3: 1.1\n"));
    assert_close(wh(&s, "aero"), 0.5 * 1.1 * CD_A_M2 * SPEED_MS * SPEED_MS * cruise_distance_m(&s) / 3600.0, "aero at a given density");
}

#[test]
fn rotating_mass_factor_scales_the_kinetic_energy_put_in() {
    // 0 -> 72 km/h at a constant 1 m/s², then 10 s at speed.
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "ramp.csv", "time_s,speed_kmh\n0,0\n20,72\n30,72\n");
    let testcase = "testcase:\n  name: ramp\nroute:\n  mode: drive_cycle\n  drive_cycle_file: ramp.csv\n";
    let k = 1.04;
    let s = summary_in(dir.path(), &vehicle(&format!("  rotating_mass_factor: {k}\n"), ""), testcase);
    assert_close(wh(&s, "inertia_accel"), 0.5 * k * MASS_KG * 20.0 * 20.0 / 3600.0, "½ k m v²");
    let base = summary_in(dir.path(), &vehicle("", ""), testcase);
    assert_close(wh(&base, "inertia_accel"), 0.5 * MASS_KG * 20.0 * 20.0 / 3600.0, "½ m v² by default");
    // Rolling (and grade) stay on the plain mass.
    assert_eq!(wh(&s, "rolling"), wh(&base, "rolling"));
}

#[test]
fn bad_road_load_combinations_are_refused_located() {
    let t = cruise("");
    assert_refused_at(
        &vehicle("", "road_load:\n  model: coastdown\n  f0_n: 120\n"),
        &t,
        "vehicle.yaml:19:3: road_load.f1_n_per_kmh: required when model is `coastdown` (missing: f1_n_per_kmh, f2_n_per_kmh2)",
    );
    assert_refused_at(&vehicle("", "road_load:\n  model: steady_state\n  f2_n_per_kmh2: 0.03\n"), &t, "vehicle.yaml:20:3: road_load.f2_n_per_kmh2: only applies to `model: coastdown`");
    assert_refused_at(&vehicle("", "road_load:\n  model: coast_down\n"), &t, "road_load.model: expected one of");
    assert_refused_at(&vehicle("  rotating_mass_factor: 0.5\n", ""), &t, "vehicle.rotating_mass_factor: expected a number in 1..=3, found 0.5");
    assert_refused_at(&vehicle("", "  rolling_speed_coeff_s_per_m: -0.01\n"), &t, "tyre.rolling_speed_coeff_s_per_m:");
    assert_refused_at(
        &vehicle("", ""),
        &cruise("environment:\n  air_density_kg_m3: 1.2\n  pressure_kpa: 95\n"),
        "testcase.yaml:9:3: environment.pressure_kpa: cannot be given together with air_density_kg_m3",
    );
    assert_refused_at(&vehicle("", ""), &cruise("environment:\n  air_density_kg_m3: 12\n"), "environment.air_density_kg_m3: expected a number in 0.3..=2, found 12");
}

#[test]
fn a_vehron_road_load_section_is_read_without_a_warning_and_keeps_its_numbers() {
    let fixtures = repo().join("tests/fixtures/vehron_format");
    let sedan = std::fs::read_to_string(fixtures.join("midsize_sedan.yaml")).unwrap();
    assert!(sedan.contains("road_load:\n  model: steady_state\n"), "the fixture carries VEHRON's road_load section");
    let without = sedan.replace("road_load:\n  model: steady_state\n", "");
    let testcase = std::fs::read_to_string(fixtures.join("motorway_110kmh.yaml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "vehicle.yaml", &sedan);
    let r = vehron(dir.path(), &["validate", "vehicle.yaml"], DEADLINE);
    assert!(!r.stderr.contains("road_load"), "road_load is no longer dropped:\n{}", r.stderr);
    let with_section = summary(&sedan, &testcase);
    let without_section = summary(&without, &testcase);
    assert_eq!(with_section["energy_breakdown_wh"], without_section["energy_breakdown_wh"]);
    assert_eq!(with_section["kwh_per_100km"], without_section["kwh_per_100km"]);
}

/// The figures docs/validation-fastsim.md states for our side of the
/// FASTSim cross-check still come out of the committed vehicle, without
/// FASTSim: the same testcase the script writes (1 s steps, FASTSim's
/// drag density), read back from the generated table.
#[test]
fn the_fastsim_crosscheck_vehicle_still_gives_the_documented_figures() {
    let doc = std::fs::read_to_string(repo().join("docs/validation-fastsim.md")).unwrap();
    let rho: f64 = doc.split("air density ").nth(1).and_then(|s| s.split(' ').next()).and_then(|s| s.parse().ok()).expect("the density in the report");
    let vehicle = std::fs::read_to_string(repo().join("resources/vehicles/fastsim_tesla_model3_rwd.yaml")).unwrap();
    let map = std::fs::read_to_string(repo().join("resources/vehicles/fastsim_tesla_model3_rwd_motor_map.csv")).unwrap();
    for (label, cycle) in [("WLTC 3b", "wltc_class3b.csv"), ("UDDS", "udds.csv"), ("HWFET", "hwfet.csv")] {
        let row = doc.lines().find(|l| l.starts_with(&format!("| {label} |"))).unwrap_or_else(|| panic!("no {label} row"));
        let ours: f64 = row.split('|').nth(3).unwrap().trim().parse().unwrap();
        let dir = tempfile::tempdir().unwrap();
        write(dir.path(), "fastsim_tesla_model3_rwd_motor_map.csv", &map);
        let testcase = format!(
            "testcase:\n  name: x\nenvironment:\n  ambient_temp_c: 23\n  air_density_kg_m3: {rho}\nroute:\n  mode: drive_cycle\n  drive_cycle_file: {cycle}\n\
simulation:\n  dt_s: 1.0\n  rate_divisors:\n    battery: 1\n    hvac: 1\n    aux: 1\n    thermal: 1\n    coolant: 1\n"
        );
        let s = summary_in(dir.path(), &vehicle, &testcase);
        let kwh_per_100km = wh(&s, "battery_terminal") / s["distance_km"].as_f64().unwrap() / 10.0;
        // The report rounds the density to 4 places and the figure to 3.
        assert!((kwh_per_100km - ours).abs() < 2e-3, "{label}: {kwh_per_100km:.4} vs the report's {ours}");
    }
}
