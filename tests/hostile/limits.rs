//! The engine's slots through the real binary: every command that runs
//! the engine builds them the same way, so `vehron calibrate` solves on a
//! vehicle whose battery and HVAC are WebAssembly components (it once
//! failed with "this program was built without the WebAssembly host").

use crate::common::{repo, vehron, visible_dirs, write};
use std::time::Duration;

/// Generous: three runs of a WLTC take seconds; only a hang gets near this.
const DEADLINE: Duration = Duration::from_secs(300);

#[test]
fn calibrate_runs_a_vehicle_with_wasm_slots() {
    let dir = tempfile::tempdir().unwrap();
    let vehicle = repo().join("resources/vehicles/case_a_wasm_ecm_heat_pump.yaml");
    let testcase = repo().join("resources/testcases/wltc_class3b.yaml");
    let out = dir.path().join("calibrated.yaml");
    let args = ["calibrate", "--vehicle", vehicle.to_str().unwrap(), "--testcase", testcase.to_str().unwrap(), "--target", "14", "--write", out.to_str().unwrap()];
    let run = vehron(dir.path(), &args, DEADLINE);
    run.assert_ok().assert_stderr_contains("gives 14.0000 kWh/100 km");
    let beta: f64 = run.stdout.trim().parse().unwrap_or_else(|_| panic!("stdout is not the value: {:?}", run.stdout));
    assert!((0.0..=1.0).contains(&beta), "{beta}");
    let written = std::fs::read_to_string(&out).unwrap();
    assert!(written.contains(&format!("regen_blend_factor: {beta}")), "{written}");
}

/// A range test ends at soc_min: the pack states the SoC headroom left in
/// its limits, so the last window cuts traction before the battery is
/// asked (booked and warned as a battery limit) instead of the battery
/// failing to serve the demand.
#[test]
fn a_range_test_ends_on_the_batterys_stated_limit_not_on_unserved_demand() {
    let dir = tempfile::tempdir().unwrap();
    let sedan = std::fs::read_to_string(repo().join("tests/fixtures/bench_sedan.yaml")).unwrap();
    write(dir.path(), "vehicle.yaml", &sedan.replace("capacity_kwh: 70", "capacity_kwh: 5"));
    std::fs::copy(repo().join("resources/drive_cycles/wltc_class3b.csv"), dir.path().join("wltc.csv")).unwrap();
    write(dir.path(), "testcase.yaml", "testcase:\n  name: range\nroute:\n  mode: drive_cycle\n  drive_cycle_file: wltc.csv\n  range_test: true\n");
    let run = vehron(dir.path(), &["run", "--vehicle", "vehicle.yaml", "--testcase", "testcase.yaml", "--output", "out", "--quiet"], DEADLINE);
    run.assert_ok();
    let package = visible_dirs(&dir.path().join("out")).pop().expect("a case package");
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(package.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["energy_breakdown_wh"]["unserved"], 0.0, "{:#}", summary["energy_breakdown_wh"]);
    let warnings = summary["warnings"].to_string();
    assert!(warnings.contains("the battery's discharge limit cut traction"), "{warnings}");
}

/// The motor slot answers every master step's torque request; a slower
/// motor is refused, located, before anything runs (by the loader while
/// it does not know the key, by the engine's plan once it does).
#[test]
fn a_motor_rate_divisor_above_one_is_refused_at_its_line() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "vehicle.yaml", &std::fs::read_to_string(repo().join("tests/fixtures/bench_sedan.yaml")).unwrap());
    write(dir.path(), "testcase.yaml", "testcase:\n  name: m\nroute:\n  mode: parametric\n  distance_km: 1\n  target_speed_kmh: 50\nsimulation:\n  rate_divisors:\n    motor: 2\n");
    let run = vehron(dir.path(), &["run", "--vehicle", "vehicle.yaml", "--testcase", "testcase.yaml", "--output", "out", "--quiet"], DEADLINE);
    run.assert_refused().assert_stderr_contains("testcase.yaml:9:").assert_stderr_contains("simulation.rate_divisors.motor");
    assert!(visible_dirs(&dir.path().join("out")).is_empty());
}
