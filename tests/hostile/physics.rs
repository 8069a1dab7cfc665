//! Physically absurd but well-formed inputs: numbers past any vehicle, and
//! time constants the explicit thermal updates cannot follow at the
//! testcase's windows. Each once ran: a 1e155 m/s wind or a 1e200 km/h
//! trace row put infinities on the bus and plotting hung on them; a 4 s
//! coolant time constant over its 10 s window wrote −7e17 °C and `null`s
//! into summary.json with exit 0. Now each is refused at load, located.

use crate::common::{repo, vehron, visible_dirs, write, Run};
use std::path::Path;
use std::time::Duration;

/// Generous: a refusal takes milliseconds; only a hang gets near this.
const DEADLINE: Duration = Duration::from_secs(120);

fn sedan() -> String {
    std::fs::read_to_string(repo().join("tests/fixtures/bench_sedan.yaml")).expect("bench sedan fixture")
}

/// A 0.3 km parametric run at 40 km/h, with `extra` appended.
fn short_testcase(extra: &str) -> String {
    format!("testcase:\n  name: \"Short parametric\"\nroute:\n  mode: parametric\n  distance_km: 0.3\n  target_speed_kmh: 40\n{extra}")
}

fn run_pair(dir: &Path, vehicle: &str, testcase: &str) -> Run {
    write(dir, "vehicle.yaml", vehicle);
    write(dir, "testcase.yaml", testcase);
    vehron(dir, &["run", "--vehicle", "vehicle.yaml", "--testcase", "testcase.yaml", "--output", "out", "--quiet"], DEADLINE)
}

#[track_caller]
fn assert_no_package(dir: &Path) {
    assert!(visible_dirs(&dir.join("out")).is_empty(), "a case package was written under {}", dir.display());
}

/// No message may carry a number written out in hundreds of digits.
#[track_caller]
fn assert_short_numbers(text: &str) {
    let longest = text.split(|c: char| !c.is_ascii_digit()).map(str::len).max().unwrap_or(0);
    assert!(longest < 20, "a {longest}-digit number in:\n{text}");
}

#[test]
fn a_wind_of_1e155_is_refused_at_load() {
    let dir = tempfile::tempdir().unwrap();
    let r = run_pair(dir.path(), &sedan(), &short_testcase("environment:\n  wind_speed_ms: 1e155\n"));
    r.assert_refused().assert_stderr_contains("testcase.yaml:8:18: environment.wind_speed_ms: expected a number in 0..=60, found 1e155");
    assert_short_numbers(&r.stderr);
    assert_no_package(dir.path());
}

#[test]
fn a_cycle_row_at_1e200_kmh_is_refused_at_load() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "cycle.csv", "time_s,speed_kmh\n0,0\n10,50\n20,1e200\n30,0\n");
    let testcase = "testcase:\n  name: \"Fast trace\"\nroute:\n  mode: drive_cycle\n  drive_cycle_file: cycle.csv\n";
    let r = run_pair(dir.path(), &sedan(), testcase);
    r.assert_refused().assert_stderr_contains("cycle.csv:4:4: speed 1e200 km/h is above 500 km/h");
    assert_short_numbers(&r.stderr);
    assert_no_package(dir.path());
}

#[test]
fn a_coolant_tau_below_its_window_is_refused_with_the_limit() {
    let dir = tempfile::tempdir().unwrap();
    let vehicle = format!("{}thermal:\n  coolant_tau_s: 4\n", sedan());
    let r = run_pair(dir.path(), &vehicle, &short_testcase(""));
    r.assert_refused()
        .assert_stderr_contains("vehicle.yaml:24:3: thermal.coolant_tau_s: must be > 10 s, found 4 s: the coolant temperature steps explicitly every 100 × 0.1 s = 10 s")
        .assert_stderr_contains("hint: raise thermal.coolant_tau_s above 10 s, or lower simulation.rate_divisors.coolant in testcase.yaml from 100 to 39 or less");
    assert_no_package(dir.path());
}

#[test]
fn battery_and_motor_taus_below_the_thermal_window_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    // The thermal trends step every 20 × 0.1 s = 2 s by default.
    let vehicle = format!("{}thermal:\n  battery_tau_s: 1.5\n  motor_tau_s: 2\n", sedan());
    let r = run_pair(dir.path(), &vehicle, &short_testcase(""));
    r.assert_refused()
        .assert_stderr_contains("vehicle.yaml:24:3: thermal.battery_tau_s: must be > 2 s, found 1.5 s: the battery temperature steps explicitly every 20 × 0.1 s = 2 s")
        .assert_stderr_contains("vehicle.yaml:25:3: thermal.motor_tau_s: must be > 2 s, found 2 s")
        .assert_stderr_contains("2 errors");
    assert_no_package(dir.path());
}

#[test]
fn the_same_tau_runs_when_the_testcase_steps_the_trend_more_often() {
    let dir = tempfile::tempdir().unwrap();
    let vehicle = format!("{}thermal:\n  coolant_tau_s: 4\n", sedan());
    let r = run_pair(dir.path(), &vehicle, &short_testcase("simulation:\n  rate_divisors:\n    coolant: 39\n"));
    r.assert_ok();
    let summary = visible_dirs(&dir.path().join("out")).pop().expect("a case package").join("summary.json");
    let text = std::fs::read_to_string(summary).unwrap();
    assert!(!text.contains("null") && !text.contains("NaN"), "{text}");
}

#[test]
fn a_cabin_too_light_for_the_hvac_window_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    // 12 J/K of air and 1 J/K of interior against 120 W/K: a 0.05 s time
    // constant stepped every 2 s.
    let vehicle = format!("{}hvac:\n  cabin_volume_m3: 0.01\n  interior_thermal_mass_kjk: 0.001\n", sedan());
    let r = run_pair(dir.path(), &vehicle, &short_testcase(""));
    r.assert_refused()
        .assert_stderr_contains("vehicle.yaml:25:3: hvac.interior_thermal_mass_kjk: leaves the cabin a time constant of 0.0")
        .assert_stderr_contains("which must be > 2 s: the cabin temperature steps explicitly every 20 × 0.1 s = 2 s");
    assert_no_package(dir.path());
}

#[test]
fn a_control_tau_at_the_hvac_window_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let vehicle = format!("{}hvac:\n  control_tau_s: 2\n", sedan());
    let r = run_pair(dir.path(), &vehicle, &short_testcase(""));
    r.assert_refused().assert_stderr_contains("vehicle.yaml:24:3: hvac.control_tau_s: must be > 2 s, found 2 s");
    assert_no_package(dir.path());
}

#[test]
fn a_rate_divisor_past_u32_names_the_real_range() {
    let dir = tempfile::tempdir().unwrap();
    let r = run_pair(dir.path(), &sedan(), &short_testcase("simulation:\n  rate_divisors:\n    coolant: 4294967296\n"));
    r.assert_refused().assert_stderr_contains("simulation.rate_divisors.coolant: expected a whole number in 1..=1000000, found 4294967296");
    assert!(!r.stderr.contains(">= 0"), "{}", r.stderr);
    let r = run_pair(dir.path(), &sedan(), &short_testcase("simulation:\n  rate_divisors:\n    hvac: 0\n"));
    r.assert_refused().assert_stderr_contains("simulation.rate_divisors.hvac: expected a whole number in 1..=1000000, found 0");
}

#[test]
fn a_warning_prints_a_tiny_number_short() {
    let dir = tempfile::tempdir().unwrap();
    // Valid (soc_min < soc_max), so it is only a warning; the number used
    // to print as 0.000…0001 with 300 zeros.
    let vehicle = sedan().replace("  soc_init: 0.9\n", "  soc_init: 0.9\n  soc_min: 0\n  soc_max: 1e-300\n");
    write(dir.path(), "vehicle.yaml", &vehicle);
    let r = vehron(dir.path(), &["validate", "vehicle.yaml"], DEADLINE);
    r.assert_ok().assert_stderr_contains("battery.soc_init: 0.9 lies outside [soc_min, soc_max] = [0, 1e-300]; the run starts at 1e-300");
    assert_short_numbers(&r.stderr);
}

#[test]
fn an_error_prints_a_huge_number_short() {
    let dir = tempfile::tempdir().unwrap();
    let vehicle = sedan().replace("mass_kg: 1700", "mass_kg: 1.5e300");
    write(dir.path(), "vehicle.yaml", &vehicle);
    let r = vehron(dir.path(), &["validate", "vehicle.yaml"], DEADLINE);
    r.assert_refused().assert_stderr_contains("vehicle.mass_kg: expected a number in 50..=100000, found 1.5e300");
    assert_short_numbers(&r.stderr);
}
