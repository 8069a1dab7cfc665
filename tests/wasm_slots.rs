//! The WebAssembly slots end to end: guests in C, Rust and Go against
//! their native twins on the real WLTC class 3b, and the whole binary with
//! wasm models. Components come from resources/models/ (rebuilt from
//! guest-models/ by `bash scripts/test.sh`); a missing one fails loudly.

use std::path::{Path, PathBuf};
use vehron_cli::slots::Slots;
use vehron_config::{parse_vehicle, Filesystem, TestcaseConfig, VehicleConfig};
use vehron_engine::{RunResult, Simulation};
use vehron_wasm_host::Host;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn model(name: &str) -> PathBuf {
    let shipped = root().join("resources/models").join(name);
    let p = if shipped.is_file() { shipped } else { root().join("guest-models/out").join(name) };
    assert!(p.is_file(), "{} is missing: build the guests with `cargo run --release --locked --manifest-path guest-models/Cargo.toml -p vehron-guest-build -- all`", p.display());
    p
}

fn fs() -> Filesystem<'static> {
    Filesystem { packaged: None }
}

fn wltc() -> TestcaseConfig {
    vehron_config::load_testcase(&root().join("tests/fixtures/bench_wltc.yaml"), &fs()).unwrap()
}

fn vehicle(battery: &str, hvac: &str) -> VehicleConfig {
    let text = std::fs::read_to_string(root().join("tests/fixtures/bench_sedan.yaml")).unwrap().replace("  model: rint\n", battery) + hvac;
    parse_vehicle(text.as_bytes(), "bench_sedan.yaml", Path::new("/"), &fs()).unwrap()
}

fn run(v: &VehicleConfig, t: &TestcaseConfig) -> RunResult {
    // One compiled-code cache for the test binary: each component is
    // compiled once (debug-built cranelift is slow), then deserialised.
    let cache = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("wasm-cache");
    let host = Host::new().unwrap().with_cache_dir(Some(cache));
    Simulation::new(v, t, &Slots::with_host(host)).unwrap().run(vehron_engine::Recorder::in_memory(), &mut |_, _| {}).unwrap()
}

fn agree(label: &str, a: &RunResult, b: &RunResult) {
    let rel = |x: f64, y: f64| (x - y).abs() / y.abs().max(1e-300);
    let (la, lb) = (&a.ledger, &b.ledger);
    for (name, x, y) in [
        ("net energy", la.net_j(), lb.net_j()),
        ("battery terminal energy", la.battery_terminal_j, lb.battery_terminal_j),
        ("battery loss", la.battery_loss_j, lb.battery_loss_j),
        ("HVAC energy", la.hvac_j, lb.hvac_j),
        ("final SoC", a.last().soc, b.last().soc),
        ("final cabin temperature", a.last().t_cabin_k, b.last().t_cabin_k),
    ] {
        assert!(rel(x, y) <= 1e-9, "{label}: {name} {x} (wasm) vs {y} (native), {:e} relative", rel(x, y));
    }
    assert_eq!(a.steps, b.steps);
}

#[test]
fn c_rint_guest_matches_the_native_rint() {
    let t = wltc();
    let wasm = vehicle(&format!("  model: wasm\n  wasm_file: {}\n", model("rint_c_battery.wasm").display()), "");
    let native = vehicle("  model: rint\n", "");
    let (a, b) = (run(&wasm, &t), run(&native, &t));
    agree("C Rint", &a, &b);
    assert_eq!(a.modules[0].info.kind, "wasm");
    assert_eq!(a.modules[0].info.source.as_ref().unwrap().sha256.len(), 64);
}

#[test]
fn rust_ecm_guest_matches_the_native_ecm() {
    let t = wltc();
    let wasm = vehicle(&format!("  model: wasm\n  wasm_file: {}\n", model("ecm_2rc_battery.wasm").display()), "");
    // The guest counts charge on kWh / V_nom (70 kWh / 400 V); the native
    // ECM's default basis is its mean OCV, so pin it to the guest's.
    let native = vehicle("  model: ecm_2rc\n  capacity_ah: 175\n", "");
    let (a, b) = (run(&wasm, &t), run(&native, &t));
    agree("Rust ECM", &a, &b);
    assert_eq!(a.extra_columns, vec!["battery.v_rc1_V", "battery.v_rc2_V"]);
}

#[test]
fn go_thermostat_guest_matches_the_native_cabin() {
    let t = vehron_config::load_testcase(&root().join("resources/testcases/wltc_class3b_cold_minus7c.yaml"), &fs()).unwrap();
    let wasm = vehicle("  model: rint\n", &format!("hvac:\n  model: wasm\n  wasm_file: {}\n", model("thermostat_go_hvac.wasm").display()));
    let native = vehicle("  model: rint\n", "");
    let (a, b) = (run(&wasm, &t), run(&native, &t));
    agree("Go thermostat", &a, &b);
    assert!(a.ledger.hvac_j > 1e6, "the cold run heats");
}

#[test]
fn heat_pump_uses_less_energy_than_a_fixed_cop_heater_in_the_cold() {
    let t = vehron_config::load_testcase(&root().join("resources/testcases/wltc_class3b_cold_minus7c.yaml"), &fs()).unwrap();
    let hp = vehicle("  model: rint\n", &format!("hvac:\n  model: wasm\n  wasm_file: {}\n", model("heat_pump_hvac.wasm").display()));
    let r = run(&hp, &t);
    let native = run(&vehicle("  model: rint\n", "hvac:\n  cop_heating: 1.0\n  rated_power_kw: 5\n"), &t);
    assert!(r.ledger.hvac_j < native.ledger.hvac_j, "{} vs {}", r.ledger.hvac_j, native.ledger.hvac_j);
    assert!(r.extra_columns.contains(&"hvac.cop".to_string()), "{:?}", r.extra_columns);
    let [a, b] = r.ledger.balance_residuals();
    assert!(a < 1e-9 && b < 1e-9);
}

#[test]
fn a_wasm_run_is_deterministic() {
    let t = wltc();
    let v =
        vehicle(&format!("  model: wasm\n  wasm_file: {}\n", model("ecm_2rc_battery.wasm").display()), &format!("hvac:\n  model: wasm\n  wasm_file: {}\n", model("thermostat_go_hvac.wasm").display()));
    let (a, b) = (run(&v, &t), run(&v, &t));
    assert_eq!(a.rows, b.rows);
    assert_eq!(a.extra.iter().map(|x| x.to_bits()).collect::<Vec<_>>(), b.extra.iter().map(|x| x.to_bits()).collect::<Vec<_>>());
}

#[test]
fn model_inspect_and_check_commands() {
    let bin = env!("CARGO_BIN_EXE_vehron");
    let o = std::process::Command::new(bin).args(["model", "inspect"]).arg(model("ecm_2rc_battery.wasm")).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    for needle in ["vehron:models:battery-model@0.1.0", "ecm-2rc-rust 0.1.0", "sha256", "r1_ohm", "v_rc1 [V]"] {
        assert!(text.contains(needle), "`{needle}` in\n{text}");
    }
    for (file, slot) in [("ecm_2rc_battery.wasm", "battery"), ("rint_c_battery.wasm", "battery"), ("heat_pump_hvac.wasm", "hvac"), ("thermostat_go_hvac.wasm", "hvac")] {
        let o = std::process::Command::new(bin).args(["model", "check"]).arg(model(file)).args(["--slot", slot]).env("XDG_CACHE_HOME", env!("CARGO_TARGET_TMPDIR")).output().unwrap();
        assert!(o.status.success(), "{file}: {}", String::from_utf8_lossy(&o.stderr));
        assert!(String::from_utf8_lossy(&o.stdout).contains("passed 4000 steps"));
    }
    // the wrong slot is refused with both names
    let o = std::process::Command::new(bin).args(["model", "check"]).arg(model("heat_pump_hvac.wasm")).args(["--slot", "battery"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("but the battery slot needs vehron:models/battery@0.1.0"), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn vehron_external_slot_pointing_at_a_wasm_file_is_a_wasm_slot() {
    let t = wltc();
    let ext = vehicle(&format!("  model: external\n  external_module_path: {}\n  external_class_name: Unused\n", model("rint_c_battery.wasm").display()), "");
    assert!(matches!(ext.battery_choice, vehron_config::BatteryChoice::Wasm(_)));
    let native = vehicle("  model: rint\n", "");
    agree("external → wasm", &run(&ext, &t), &run(&native, &t));
}
