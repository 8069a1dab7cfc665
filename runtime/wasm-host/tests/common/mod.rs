#![allow(dead_code)]
use std::path::PathBuf;

use vehron_core::slots::{BatteryInput, BatteryModel, BatteryOutput, BatterySetup, HvacInput, HvacModel, HvacOutput, HvacSetup, MotorSetup, SlotError};
use vehron_wasm_host::Host;

pub const BUILD_CMD: &str = "cargo run --release --locked --manifest-path guest-models/Cargo.toml -p vehron-guest-build -- all";

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A guest component; panics (fails the test) when it has not been built.
pub fn guest(rel: &str) -> (Vec<u8>, String) {
    let mut candidates = vec![root().join("guest-models/out").join(rel), root().join("resources/models").join(rel)];
    // Extra place to look, e.g. `vehron-guest-build -- examples --out DIR`.
    if let Some(d) = std::env::var_os("VEHRON_GUEST_DIR") {
        candidates.insert(0, PathBuf::from(d).join(rel));
    }
    for p in &candidates {
        if let Ok(b) = std::fs::read(p) {
            return (b, p.display().to_string());
        }
    }
    panic!("missing guest component {rel} (looked in $VEHRON_GUEST_DIR, guest-models/out/ and resources/models/); build the guests and fixtures from the repository root with:\n    {BUILD_CMD}");
}

pub fn fixture(name: &str) -> (Vec<u8>, String) {
    guest(&format!("fixtures/{name}"))
}

/// A host with a compiled-code cache shared by the test binaries (in
/// cargo's per-target temp dir), so each fixture is compiled once.
pub fn host() -> Host {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("vehron-wasm-cache");
    Host::new().unwrap().with_cache_dir(Some(dir))
}

/// A host without cache.
pub fn uncached_host() -> Host {
    Host::new().unwrap().with_cache_dir(None)
}

pub fn battery_setup() -> BatterySetup {
    BatterySetup {
        capacity_ah: 60.0,
        nominal_voltage_v: 350.0,
        internal_resistance_ohm: 0.1,
        soc_init: 0.8,
        soc_min: 0.05,
        soc_max: 0.95,
        max_charge_current_a: 150.0,
        max_discharge_current_a: 300.0,
        ambient_temp_k: 298.15,
        dt_s: 1.0,
    }
}

pub fn battery_input(p: f64) -> BatteryInput {
    BatteryInput { dt_s: 1.0, power_demand_w: p, ambient_temp_k: 298.15, pack_temp_k: 298.15, plugged_in: false }
}

pub fn hvac_setup() -> HvacSetup {
    HvacSetup { cabin_temp_init_k: 283.15, setpoint_k: 295.15, ambient_temp_k: 273.15, dt_s: 1.0 }
}

pub fn hvac_input(cabin: f64) -> HvacInput {
    HvacInput { dt_s: 1.0, ambient_temp_k: 273.15, cabin_temp_k: cabin, vehicle_speed_ms: 15.0, solar_irradiance_wm2: 100.0, occupants: 1, setpoint_k: 295.15 }
}

/// A demand profile with discharge and regen.
pub fn demand(i: usize) -> f64 {
    let t = i as f64;
    30_000.0 * (t * 0.05).sin() + 5_000.0 * (t * 0.31).cos()
}

/// One battery step with a channel buffer of the declared size.
pub fn bstep(m: &mut impl BatteryModel, input: &BatteryInput) -> Result<BatteryOutput, SlotError> {
    let mut ch = vec![0.0; m.info().channels.len()];
    m.step(input, &mut ch)
}

/// One HVAC step with a channel buffer of the declared size.
pub fn hstep(m: &mut impl HvacModel, input: &HvacInput) -> Result<HvacOutput, SlotError> {
    let mut ch = vec![0.0; m.info().channels.len()];
    m.step(input, &mut ch)
}

/// A scalar parameter as the loader gives it.
pub fn scalar(name: &str, v: f64) -> (String, vehron_core::ParamValue) {
    (name.to_string(), vehron_core::ParamValue::Scalar(v))
}

/// A 150 kW / 310 N·m traction motor.
pub fn motor_setup() -> MotorSetup {
    MotorSetup {
        peak_power_w: 150e3,
        peak_torque_nm: 310.0,
        max_speed_rads: 1500.0,
        base_speed_rads: 480.0,
        max_regen_power_w: 80e3,
        max_regen_torque_nm: 200.0,
        inverter_efficiency: 0.97,
        ambient_temp_k: 298.15,
        dt_s: 0.1,
    }
}
