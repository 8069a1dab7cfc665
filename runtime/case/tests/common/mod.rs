//! Shared fixtures: a small vehicle and testcases, simulated for real.
#![allow(dead_code)]

use std::path::Path;
use vehron_config::{parse_testcase, parse_vehicle, Filesystem, TestcaseConfig, VehicleConfig};
use vehron_engine::{NativeSlots, RunResult, Simulation};

pub const VEHICLE: &str = r#"
vehicle:
  name: "Test Hatch"
  archetype: Compact Car
  mass_kg: 1350
  frontal_area_m2: 2.1
  drag_coefficient: 0.27
  wheel_radius_m: 0.30
  primary_reduction_ratio: 8.5
battery:
  model: rint
  capacity_kwh: 40.0
  nominal_voltage_v: 350
  internal_resistance_ohm: 0.1
  soc_init: 0.9
  soc_min: 0.1
  soc_max: 0.95
motor:
  model: analytical
  peak_power_kw: 100
  peak_torque_nm: 250
  max_speed_rpm: 12000
hvac:
  model: cabin_load
  rated_power_kw: 3.0
  cabin_setpoint_c: 21
aux_loads:
  headlights_w: 50
  infotainment_w: 40
"#;

pub fn testcase_yaml(name: &str, duration_s: f64, dt: f64) -> String {
    format!(
        r#"
testcase:
  name: "{name}"
  description: "steady cruise for the case-package tests"
environment:
  ambient_temp_c: 5.0
route:
  mode: parametric
  distance_km: 500
  target_speed_kmh: 90
simulation:
  dt_s: {dt}
  max_duration_s: {duration_s}
"#
    )
}

pub fn load(name: &str, duration_s: f64, dt: f64) -> (VehicleConfig, TestcaseConfig) {
    let fs = Filesystem { packaged: None };
    let v = parse_vehicle(VEHICLE.as_bytes(), "vehicle.yaml", Path::new("."), &fs).expect("vehicle parses");
    let t = parse_testcase(testcase_yaml(name, duration_s, dt).as_bytes(), "testcase.yaml", Path::new("."), &fs).expect("testcase parses");
    (v, t)
}

pub fn simulate(v: &VehicleConfig, t: &TestcaseConfig) -> RunResult {
    Simulation::new(v, t, &NativeSlots).expect("simulation builds").run(vehron_engine::Recorder::in_memory(), &mut |_, _| {}).expect("run succeeds")
}
