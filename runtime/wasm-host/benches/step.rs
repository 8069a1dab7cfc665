//! ns per guest call and load times for the shipped ECM battery and heat-pump
//! HVAC components.
//!
//!     cargo bench -p vehron-wasm-host
//!
//! Needs the guests built (`cargo run --release --locked --manifest-path
//! guest-models/Cargo.toml -p vehron-guest-build -- all`).

use std::path::PathBuf;
use std::time::Instant;

use vehron_core::slots::{BatteryInput, BatteryModel, BatterySetup, HvacInput, HvacModel, HvacSetup, MotorInput, MotorModel};
use vehron_wasm_host::Host;

#[path = "../tests/common/mod.rs"]
mod common;

/// A shipped or built component's bytes (the tests' lookup and message).
fn component(name: &str) -> Vec<u8> {
    common::guest(name).0
}

/// ns per HVAC step over `n` calls, feeding the cabin temperature back;
/// also the final cabin temperature, printed so the loop is not elided.
fn hvac_ns_per_call(h: &mut impl HvacModel, n: u32) -> (f64, f64) {
    let mut cabin = 283.15;
    let mut ch = vec![0.0; h.info().channels.len()];
    let t = Instant::now();
    for _ in 0..n {
        let inp = HvacInput { dt_s: 0.1, ambient_temp_k: 273.15, cabin_temp_k: cabin, vehicle_speed_ms: 15.0, solar_irradiance_wm2: 100.0, occupants: 1, setpoint_k: 295.15 };
        cabin = h.step(&inp, &mut ch).unwrap().cabin_temp_k;
    }
    (t.elapsed().as_nanos() as f64 / f64::from(n), cabin)
}

/// ns per battery window (one step, channels included) over `n` calls,
/// alternating ±20 kW; also a checksum so the loop is not elided.
fn battery_ns_per_call(m: &mut impl BatteryModel, n: u32) -> (f64, f64) {
    let mut ch = vec![0.0; m.info().channels.len()];
    let t = Instant::now();
    let mut acc = 0.0;
    for i in 0..n {
        let inp = BatteryInput { dt_s: 0.1, power_demand_w: if i % 2 == 0 { 20_000.0 } else { -20_000.0 }, ambient_temp_k: 298.15, pack_temp_k: 298.15, plugged_in: false };
        acc += m.step(&inp, &mut ch).unwrap().soc;
    }
    (t.elapsed().as_nanos() as f64 / f64::from(n), acc)
}

/// ns per motor window over `n` calls sweeping speed and both quadrants.
fn motor_ns_per_call(m: &mut impl MotorModel, n: u32) -> (f64, f64) {
    let mut ch = vec![0.0; m.info().channels.len()];
    let t = Instant::now();
    let mut acc = 0.0;
    for i in 0..n {
        let inp = MotorInput {
            dt_s: 0.1,
            speed_rads: f64::from(i % 1000) * 0.9,
            torque_request_nm: if i % 2 == 0 { 150.0 } else { -80.0 },
            dc_bus_voltage_v: 400.0,
            motor_temp_k: 330.0,
            coolant_temp_k: 310.0,
            ambient_temp_k: 298.15,
        };
        acc += m.step(&inp, &mut ch).unwrap().dc_power_w;
    }
    (t.elapsed().as_nanos() as f64 / f64::from(n), acc)
}

/// A fixture's bytes, when the fixtures are built.
fn fixture(name: &str) -> Option<Vec<u8>> {
    std::fs::read(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../guest-models/out/fixtures").join(name)).ok()
}

fn main() {
    let setup = BatterySetup { dt_s: 0.1, ..common::battery_setup() };
    let ecm = component("ecm_2rc_battery.wasm");
    let cache = tempfile::tempdir().unwrap();

    let t = Instant::now();
    let host = Host::new().unwrap().with_cache_dir(Some(cache.path().to_path_buf()));
    println!("Host::new: {:.1} ms", t.elapsed().as_secs_f64() * 1e3);
    let cold = host.load_battery(&ecm, "ecm", &setup, &[]).unwrap();
    let warm = host.load_battery(&ecm, "ecm", &setup, &[]).unwrap();
    println!(
        "ECM load: cold {:.1} ms (compile {:.1} ms, {:?}), cached {:.2} ms (deserialize {:.2} ms, {:?})",
        cold.load_stats().total_time.as_secs_f64() * 1e3,
        cold.load_stats().code_time.as_secs_f64() * 1e3,
        cold.load_stats().code,
        warm.load_stats().total_time.as_secs_f64() * 1e3,
        warm.load_stats().code_time.as_secs_f64() * 1e3,
        warm.load_stats().code,
    );
    drop(cold);
    let mut m = warm;
    let n = 1_000_000;
    for round in 0..3 {
        let (ns, acc) = battery_ns_per_call(&mut m, n);
        println!("ECM 0.1 window, step + channels (round {round}): {ns:.0} ns/call  [checksum {acc:.6}]");
    }

    // A trivial Rint guest (mostly call overhead), when the fixtures exist.
    if let Some(rint) = fixture("battery_well_behaved.wasm") {
        let mut r = host.load_battery(&rint, "rint", &setup, &[]).unwrap();
        println!("Rint 0.1 fixture window: {:.0} ns/call", battery_ns_per_call(&mut r, n).0);
    }
    if let Some(b) = fixture("v0_2_battery_table.wasm") {
        let table = vehron_core::Table { axes: vec![vehron_core::TableAxis { name: "soc".into(), unit: "1".into(), points: vec![0.0, 0.5, 1.0] }], values: vec![0.09, 0.08, 0.07] };
        let mut r = host.load_battery(&b, "rint-0.2", &setup, &[("r0_ohm".into(), vehron_core::ParamValue::Table(table))]).unwrap();
        for round in 0..3 {
            println!("Rint 0.2 fixture window, channels in the result (round {round}): {:.0} ns/call", battery_ns_per_call(&mut r, n).0);
        }
    }
    if let Some(b) = fixture("v0_2_motor.wasm") {
        let mut mo = host.load_motor(&b, "motor", &common::motor_setup(), &[]).unwrap();
        for round in 0..3 {
            println!("motor 0.2 fixture window (round {round}): {:.0} ns/call", motor_ns_per_call(&mut mo, n).0);
        }
    }

    // The Go thermostat (WASI sandbox), when built.
    if let Some(go) = std::env::var_os("VEHRON_GUEST_DIR")
        .map(|d| PathBuf::from(d).join("thermostat_go_hvac.wasm"))
        .or_else(|| Some(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../guest-models/out/thermostat_go_hvac.wasm")))
        .and_then(|p| std::fs::read(p).ok())
    {
        let hsetup = HvacSetup { cabin_temp_init_k: 283.15, setpoint_k: 295.15, ambient_temp_k: 273.15, dt_s: 0.1 };
        let g1 = host.load_hvac(&go, "go", &hsetup, &[]).unwrap();
        let mut g = host.load_hvac(&go, "go", &hsetup, &[]).unwrap();
        println!(
            "Go thermostat load: cold {:.1} ms (compile {:.1} ms), cached {:.2} ms (deserialize {:.2} ms)",
            g1.load_stats().total_time.as_secs_f64() * 1e3,
            g1.load_stats().code_time.as_secs_f64() * 1e3,
            g.load_stats().total_time.as_secs_f64() * 1e3,
            g.load_stats().code_time.as_secs_f64() * 1e3,
        );
        let (ns, _) = hvac_ns_per_call(&mut g, n);
        println!("Go thermostat step: {ns:.0} ns/call");
    }

    let hp = component("heat_pump_hvac.wasm");
    let hsetup = HvacSetup { cabin_temp_init_k: 283.15, setpoint_k: 295.15, ambient_temp_k: 273.15, dt_s: 0.1 };
    let mut h = host.load_hvac(&hp, "hp", &hsetup, &[]).unwrap();
    let (ns, cabin) = hvac_ns_per_call(&mut h, n);
    println!("heat-pump step: {ns:.0} ns/call  [cabin {cabin:.3} K]");
}
