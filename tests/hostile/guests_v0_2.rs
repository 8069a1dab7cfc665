//! The shipped `vehron:models@0.2.0` example models through the real
//! binary: `model inspect` shows their WIT version, provenance and table
//! parameters, and `model check` passes them (the conformance with their
//! native twins is `tests/conformance_v0_2.rs`).

use crate::common::*;
use std::time::Duration;

const DEADLINE: Duration = Duration::from_secs(300);

fn shipped(name: &str) -> String {
    let p = repo().join("resources/models").join(name);
    assert!(p.is_file(), "{} is missing: build the guests with `cargo run --release --locked --manifest-path guest-models/Cargo.toml -p vehron-guest-build -- all`", p.display());
    p.display().to_string()
}

const PROVENANCE: &str = "provenance VEHRON-rs example models; licence Apache-2.0 OR MIT";

#[test]
fn inspect_shows_the_0_2_examples_with_provenance_and_their_tables() {
    let t = tempfile::tempdir().unwrap();
    let cases: [(&str, &str, &[&str]); 5] = [
        (
            "ecm_2rc_battery_v0_2.wasm",
            "battery",
            &["ecm-2rc-rust 0.2.0", "report_heat", "ocv_table_v", "table over soc [1]; optional", "r0_table_ohm", "table over temperature [K] × soc [1]; optional", "v_rc1 [V]"],
        ),
        ("rint_c_battery_v0_2.wasm", "battery", &["rint-c 0.2.0", "loss [W]"]),
        ("heat_pump_hvac_v0_2.wasm", "hvac", &["heat-pump-rust 0.2.0", "carnot_fraction", "cop [1]"]),
        ("thermostat_go_hvac_v0_2.wasm", "hvac", &["thermostat-go", "cop_heating"]),
        ("traction_motor.wasm", "motor", &["traction-motor-rust 0.2.0", "efficiency_map", "table over speed [rad/s] × torque [N*m]; optional", "shaft_power [W]"]),
    ];
    for (file, slot, needles) in cases {
        let r = vehron(t.path(), &["model", "inspect", &shipped(file)], DEADLINE);
        r.assert_ok();
        let slot_line = format!("slot       {slot} (WIT vehron:models@0.2.0)");
        for needle in needles.iter().copied().chain([PROVENANCE, slot_line.as_str()]) {
            assert!(r.stdout.contains(needle), "{file}: missing {needle:?} in\n{}", r.stdout);
        }
    }
    // The 0.1.0 builds are still shipped beside them, and still 0.1.0.
    let r = vehron(t.path(), &["model", "inspect", &shipped("ecm_2rc_battery.wasm")], DEADLINE);
    r.assert_ok();
    assert!(r.stdout.contains("(WIT vehron:models@0.1.0)"), "{}", r.stdout);
}

#[test]
fn check_passes_the_0_2_examples_of_every_slot() {
    let t = tempfile::tempdir().unwrap();
    // The motor twin draws no DC power at standstill, as the native motor;
    // the check used to call that a fault.
    let r = vehron(t.path(), &["model", "check", &shipped("traction_motor.wasm"), "--slot", "motor"], DEADLINE);
    r.assert_ok();
    for (file, slot) in [("ecm_2rc_battery_v0_2.wasm", "battery"), ("rint_c_battery_v0_2.wasm", "battery"), ("heat_pump_hvac_v0_2.wasm", "hvac"), ("thermostat_go_hvac_v0_2.wasm", "hvac")] {
        let r = vehron(t.path(), &["model", "check", &shipped(file), "--slot", slot], DEADLINE);
        r.assert_ok();
        assert!(r.stdout.contains(&format!("passed 4000 steps of the standard {slot} profile")), "{file}: {}", r.stdout);
    }
}

#[test]
fn the_packaged_table_vehicle_records_who_made_each_component() {
    let t = tempfile::tempdir().unwrap();
    let r = vehron(t.path(), &["run-example", "case_a_wasm_tables_motor", "midc", "--quiet", "--output", "out"], DEADLINE);
    r.assert_ok();
    let package = std::path::PathBuf::from(r.stdout.trim().lines().last().unwrap());
    let package = if package.is_absolute() { package } else { t.path().join(package) };
    let readme = std::fs::read_to_string(package.join("README.md")).unwrap();
    for slot_model in ["battery model `ecm-2rc-rust`", "hvac model `heat-pump-rust`", "motor model `traction-motor-rust`"] {
        assert!(readme.contains(&format!("- {slot_model}: by VEHRON-rs example models, licence Apache-2.0 OR MIT")), "{slot_model} in\n{readme}");
    }
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(package.join("summary.json")).unwrap()).unwrap();
    let motor = summary["models"].as_array().unwrap().iter().find(|m| m["slot"] == "motor").unwrap();
    assert_eq!(motor["provenance"]["license"], "Apache-2.0 OR MIT");
    assert_eq!(motor["kind"], "wasm");
    assert!(std::fs::read_dir(package.join("inputs")).unwrap().any(|e| e.unwrap().file_name() == "case_a_r0_table.csv"), "the R0 table is among the inputs");
}
