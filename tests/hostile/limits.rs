//! The engine's slots through the real binary: every command that runs
//! the engine builds them the same way, so `vehron calibrate` solves on a
//! vehicle whose battery and HVAC are WebAssembly components (it once
//! failed with "this program was built without the WebAssembly host").

use crate::common::{repo, vehron};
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
