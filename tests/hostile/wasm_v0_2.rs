//! `vehron:models@0.2.0` components through the real binary: inspect
//! shows the WIT version, provenance and table parameters; check drives
//! a motor and a battery; runs with hostile 0.2 guests fail in words.
//! Needs the fixtures built (`vehron-guest-build -- fixtures`).

use crate::common::*;
use std::path::{Path, PathBuf};
use std::time::Duration;

const DEADLINE: Duration = Duration::from_secs(180);

fn fixture(name: &str) -> String {
    let p = repo().join("guest-models/out/fixtures").join(name);
    assert!(p.is_file(), "{} is missing: build the fixtures with `cargo run --release --locked --manifest-path guest-models/Cargo.toml -p vehron-guest-build -- fixtures`", p.display());
    p.display().to_string()
}

/// A short case whose battery is (a copy of) the fixture `name`.
fn case(dir: &Path, name: &str) -> PathBuf {
    std::fs::create_dir_all(dir.join("models")).expect("create models/");
    std::fs::copy(fixture(name), dir.join("models").join(name)).expect("copy the component");
    let vehicle = std::fs::read_to_string(repo().join("tests/bad_input/wasm_infinite_loop/vehicle.yaml"))
        .expect("the template vehicle")
        .replace("../../../guest-models/out/fixtures/battery_infinite_loop.wasm", &format!("models/{name}"));
    write(dir, "vehicle.yaml", &vehicle);
    std::fs::copy(repo().join("tests/bad_input/wasm_infinite_loop/testcase.yaml"), dir.join("testcase.yaml")).expect("copy testcase");
    dir.join("out")
}

fn run(dir: &Path) -> Run {
    vehron(dir, &["run", "--vehicle", "vehicle.yaml", "--testcase", "testcase.yaml", "--output", "out", "--quiet"], DEADLINE)
}

#[test]
fn inspect_shows_wit_version_provenance_and_table_axes() {
    let t = tempfile::tempdir().unwrap();
    let r = vehron(t.path(), &["model", "inspect", &fixture("v0_2_battery_table.wasm")], DEADLINE);
    r.assert_ok();
    for needle in [
        "world      vehron:models:battery-model@0.2.0 (vehron:models/battery@0.2.0)",
        "slot       battery (WIT vehron:models@0.2.0)",
        "provenance VEHRON-rs test fixtures; licence Apache-2.0 OR MIT; https://example.org/vehron/fixtures",
        "(table over soc [1]; optional)",
        "channels   r0 [ohm], heat [W]",
    ] {
        assert!(r.stdout.contains(needle), "missing {needle:?} in\n{}", r.stdout);
    }
    let r = vehron(t.path(), &["model", "inspect", &fixture("v0_2_motor.wasm")], DEADLINE);
    r.assert_ok();
    assert!(r.stdout.contains("slot       motor (WIT vehron:models@0.2.0)"), "{}", r.stdout);
    assert!(r.stdout.contains("copper_loss_coeff"), "{}", r.stdout);
    // A 0.1 model says it states no provenance.
    let r = vehron(t.path(), &["model", "inspect", &fixture("battery_well_behaved.wasm")], DEADLINE);
    assert!(r.stdout.contains("provenance (not stated: WIT 0.1.0 has no provenance)"), "{}", r.stdout);
}

#[test]
fn check_drives_a_motor_in_both_quadrants_and_a_0_2_battery() {
    let t = tempfile::tempdir().unwrap();
    let r = vehron(t.path(), &["model", "check", &fixture("v0_2_motor.wasm"), "--slot", "motor"], DEADLINE);
    r.assert_ok();
    assert!(r.stdout.contains("passed 488 steps of the standard motor profile"), "{}", r.stdout);
    let r = vehron(t.path(), &["model", "check", &fixture("v0_2_battery_table.wasm"), "--slot", "battery"], DEADLINE);
    r.assert_ok();
    assert!(r.stdout.contains("passed 4000 steps of the standard battery profile"), "{}", r.stdout);
}

#[test]
fn check_refuses_a_0_1_battery_as_a_motor_and_a_motor_as_a_battery() {
    let t = tempfile::tempdir().unwrap();
    vehron(t.path(), &["model", "check", &fixture("battery_well_behaved.wasm"), "--slot", "motor"], DEADLINE).assert_refused().assert_stderr_contains("the motor slot needs vehron:models/motor@0.2.0");
    vehron(t.path(), &["model", "check", &fixture("v0_2_motor.wasm"), "--slot", "battery"], DEADLINE)
        .assert_refused()
        .assert_stderr_contains("exports vehron:models/motor@0.2.0 but the battery slot needs vehron:models/battery@0.2.0");
    vehron(t.path(), &["model", "check", &fixture("v0_2_motor.wasm"), "--slot", "gearbox"], DEADLINE).assert_refused().assert_stderr_contains("motor");
}

#[test]
fn a_run_with_a_0_2_battery_records_its_channels_once_each() {
    let t = tempfile::tempdir().unwrap();
    let out = case(t.path(), "v0_2_battery_table.wasm");
    run(t.path()).assert_ok();
    let dirs = visible_dirs(&out);
    let csv = std::fs::read_to_string(dirs[0].join("timeseries.csv")).expect("timeseries.csv");
    let header = csv.lines().next().unwrap();
    assert_eq!(header.matches("battery.r0_ohm").count(), 1, "{header}");
    assert_eq!(header.matches("battery.heat_W").count(), 1, "{header}");
}

#[test]
fn a_run_refuses_repeated_and_comma_channel_names_of_a_0_2_model() {
    for (name, needle) in
        [("v0_2_channels_repeated.wasm", "channels[2] name \"r0\" is declared twice"), ("v0_2_channel_with_comma.wasm", "channels[1] name \"soc,x\" is not 1 to 64 characters of [a-z0-9_]")]
    {
        let t = tempfile::tempdir().unwrap();
        let out = case(t.path(), name);
        let r = run(t.path());
        r.assert_no_panic().assert_stderr_contains(needle).assert_stderr_contains("invalid description");
        assert_ne!(r.code, Some(0), "{name}: {}", r.stderr);
        assert!(visible_dirs(&out).is_empty(), "{name}: a package was written");
    }
}

#[test]
fn a_run_reports_a_wrong_channel_count_and_a_stack_overflow_in_words() {
    for (name, needle) in [("v0_2_wrong_channel_count.wasm", "the step result carries 1 channel values; the model declares 2"), ("v0_2_stack_overflow.wasm", "stack overflow")] {
        let t = tempfile::tempdir().unwrap();
        case(t.path(), name);
        let r = run(t.path());
        r.assert_no_panic().assert_stderr_contains(needle);
        assert_eq!(r.code, Some(1), "{name}: {}", r.stderr);
        assert!(!r.stderr.contains("out-of-bounds"), "{name}: {}", r.stderr);
    }
}
