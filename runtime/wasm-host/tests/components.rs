//! The shipped example components: load, run, determinism, cache, inspect.
//! Needs the guests built:
//! `cargo run --release --locked --manifest-path guest-models/Cargo.toml -p vehron-guest-build -- all`

mod common;
use common::*;

use vehron_core::slots::{BatteryModel, HvacModel};
use vehron_wasm_host::{CodeSource, Host};

const ECM: &str = "ecm_2rc_battery.wasm";
const HP: &str = "heat_pump_hvac.wasm";

#[test]
fn ecm_battery_loads_and_runs() {
    let host = host();
    let (b, p) = guest(ECM);
    let mut m = host.load_battery(&b, &p, &battery_setup(), &[]).unwrap();
    let info = m.info().clone();
    assert_eq!(info.kind, "wasm");
    assert_eq!(info.name, "ecm-2rc-rust");
    let src = info.source.as_ref().unwrap();
    assert_eq!(src.size_bytes, b.len() as u64);
    assert_eq!(src.sha256.len(), 64);
    assert_eq!(src.wit_package, "vehron:models@0.1.0");
    assert_eq!(src.world, "battery-model");
    assert_eq!(info.param_values.len(), info.params.len());
    let init = m.initial();
    assert_eq!(init.soc, 0.8);
    assert_eq!(init.current_a, 0.0);
    // A 0.1 battery states no limits: "unknown", the first window unbounded.
    assert_eq!((init.max_discharge_power_w, init.max_charge_power_w), (f64::MAX, f64::MAX));
    let mut soc = 0.8;
    let mut ch = vec![0.0; info.channels.len()];
    for i in 0..600 {
        let o = m.step(&battery_input(demand(i)), &mut ch).unwrap();
        assert!(o.soc > 0.0 && o.soc < 1.0);
        soc = o.soc;
    }
    assert!(soc != 0.8);
    assert_eq!(m.calls(), 600);
    assert!(ch.iter().all(|v| v.is_finite()));
    assert!(ch.iter().any(|v| *v != 0.0), "{ch:?}");
}

#[test]
fn ecm_params_are_passed_and_checked() {
    let host = host();
    let (b, p) = guest(ECM);
    let m = host.load_battery(&b, &p, &battery_setup(), &[scalar("c1_f", 9000.0)]).unwrap();
    assert!(m.info().param_values.contains(&("c1_f".to_string(), vehron_core::ParamValue::Scalar(9000.0))));
    // Refused by the host before init, naming what the model declares.
    let e = host.load_battery(&b, &p, &battery_setup(), &[scalar("nope", 1.0)]).err().unwrap();
    assert_eq!(e.kind, vehron_wasm_host::LoadErrorKind::BadParams, "{e}");
    assert!(e.to_string().contains("unknown parameter `nope`; the model declares: r0_ohm, r1_ohm, c1_f"), "{e}");
}

#[test]
fn heat_pump_hvac_loads_and_runs() {
    let host = host();
    let (b, p) = guest(HP);
    let mut m = host.load_hvac(&b, &p, &hvac_setup(), &[]).unwrap();
    assert_eq!(m.info().kind, "wasm");
    let mut cabin = 283.15;
    let mut ch = vec![0.0; m.info().channels.len()];
    for _ in 0..600 {
        let o = m.step(&hvac_input(cabin), &mut ch).unwrap();
        assert!(o.electrical_power_w >= 0.0);
        cabin = o.cabin_temp_k;
    }
    assert!(cabin > 283.15, "cabin {cabin}");
    assert!(ch.iter().all(|v| v.is_finite()), "{ch:?}");
}

#[test]
fn two_fresh_instances_are_bit_identical() {
    let host = host();
    let (b, p) = guest(ECM);
    let mut a = host.load_battery(&b, &p, &battery_setup(), &[]).unwrap();
    let mut c = host.load_battery(&b, &p, &battery_setup(), &[]).unwrap();
    let mut ca = vec![0.0; a.info().channels.len()];
    let mut cc = ca.clone();
    for i in 0..2000 {
        let x = a.step(&battery_input(demand(i)), &mut ca).unwrap();
        let y = c.step(&battery_input(demand(i)), &mut cc).unwrap();
        let bits = |o: &vehron_core::slots::BatteryOutput| [o.current_a, o.terminal_voltage_v, o.soc, o.ocv_v, o.loss_power_w, o.max_discharge_power_w, o.max_charge_power_w].map(f64::to_bits);
        assert_eq!(bits(&x), bits(&y), "step {i}");
        assert_eq!(ca.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), cc.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
    }
    // And a second host gives the same bits as the first.
    let host2 = Host::new().unwrap().with_cache_dir(None);
    let mut d = host2.load_battery(&b, &p, &battery_setup(), &[]).unwrap();
    let mut e = host.load_battery(&b, &p, &battery_setup(), &[]).unwrap();
    for i in 0..100 {
        assert_eq!(bstep(&mut d, &battery_input(demand(i))).unwrap().soc.to_bits(), bstep(&mut e, &battery_input(demand(i))).unwrap().soc.to_bits());
    }
}

#[test]
fn second_load_comes_from_the_cache() {
    let dir = tempfile::tempdir().unwrap();
    let (b, p) = guest(ECM);
    let host = Host::new().unwrap().with_cache_dir(Some(dir.path().to_path_buf()));
    let m1 = host.load_battery(&b, &p, &battery_setup(), &[]).unwrap();
    assert_eq!(m1.load_stats().code, CodeSource::Compiled);
    let files: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().path()).collect();
    assert_eq!(files.len(), 1, "{files:?}");
    assert!(files[0].extension().unwrap() == "cwasm");
    let m2 = host.load_battery(&b, &p, &battery_setup(), &[]).unwrap();
    assert_eq!(m2.load_stats().code, CodeSource::Cache);
    // A new host (new process, same settings) hits too.
    let host2 = Host::new().unwrap().with_cache_dir(Some(dir.path().to_path_buf()));
    let mut m3 = host2.load_battery(&b, &p, &battery_setup(), &[]).unwrap();
    assert_eq!(m3.load_stats().code, CodeSource::Cache);
    eprintln!("cold {:?}, cached {:?}, cached (new host) {:?}", m1.load_stats(), m2.load_stats(), m3.load_stats());
    bstep(&mut m3, &battery_input(1000.0)).unwrap();
    // A corrupt cache file is ignored and rewritten.
    std::fs::write(&files[0], b"corrupt").unwrap();
    let m4 = host2.load_battery(&b, &p, &battery_setup(), &[]).unwrap();
    assert_eq!(m4.load_stats().code, CodeSource::Compiled);
    let m5 = host2.load_battery(&b, &p, &battery_setup(), &[]).unwrap();
    assert_eq!(m5.load_stats().code, CodeSource::Cache);
}

#[test]
fn inspect_reports_world_and_describe() {
    let (b, p) = guest(ECM);
    let i = vehron_wasm_host::inspect(&b, &p).unwrap();
    assert_eq!(i.world, "battery-model");
    assert_eq!(i.package, "vehron:models");
    assert_eq!(i.version, "0.1.0");
    assert_eq!(i.interface, "vehron:models/battery@0.1.0");
    assert!(i.exports.contains(&"vehron:models/battery@0.1.0".to_string()));
    assert!(!i.uses_wasi);
    assert_eq!(i.size_bytes, b.len() as u64);
    assert_eq!(i.info.name, "ecm-2rc-rust");
    assert!(!i.info.params.is_empty());
    let (b, p) = guest(HP);
    let i = vehron_wasm_host::inspect(&b, &p).unwrap();
    assert_eq!(i.world, "hvac-model");
    eprintln!("{i:#?}");
}

/// `cargo test --release -p vehron-wasm-host --test components -- --ignored --nocapture`
#[test]
#[ignore]
fn ns_per_call() {
    let host = host();
    let (b, p) = guest(ECM);
    let mut m = host.load_battery(&b, &p, &battery_setup(), &[]).unwrap();
    let n = 200_000;
    let t = std::time::Instant::now();
    let mut acc = 0.0;
    for i in 0..n {
        let mut inp = battery_input(if i % 2 == 0 { 20_000.0 } else { -20_000.0 });
        inp.dt_s = 0.1;
        acc += bstep(&mut m, &inp).unwrap().soc;
    }
    let ns = t.elapsed().as_nanos() as f64 / n as f64;
    println!("ECM step: {ns:.0} ns/call ({acc})");
}

#[test]
fn shipped_models_are_well_inside_the_code_caps() {
    for name in ["ecm_2rc_battery.wasm", "heat_pump_hvac.wasm", "rint_c_battery.wasm", "thermostat_go_hvac.wasm"] {
        let (b, _) = guest(name);
        let size = vehron_wasm_host::measure_code(&b).expect("parses");
        eprintln!("{name}: {} bytes, {size:?}", b.len());
        assert!(b.len() * 4 < vehron_wasm_host::MAX_COMPONENT_BYTES, "{name}");
        assert!(size.code_bytes * 4 < vehron_wasm_host::MAX_CODE_BYTES, "{name}: {size:?}");
        assert!(size.functions * 4 < vehron_wasm_host::MAX_FUNCTIONS, "{name}: {size:?}");
        assert!(size.largest_function_bytes * 4 < vehron_wasm_host::MAX_FUNCTION_BODY_BYTES, "{name}: {size:?}");
    }
}
