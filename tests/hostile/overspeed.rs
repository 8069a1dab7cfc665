//! Above the motor's top speed a fixed reducer cannot follow the trace.
//! The engine once clamped the shaft speed and booked `torque × clamped ω`
//! as shaft power while the wheels took `F·v` at the real speed: case A at
//! a constant 200 km/h (top speed 193.7 km/h) booked a negative
//! transmission loss — shaft energy from nothing — and warned of nothing.
//! Now the controller cuts torque above top speed: the traction asked
//! there is booked as not delivered (its own term and warning) and
//! braking there goes to the friction brakes.
//!
//! The sweeps hold every packaged vehicle to the guarantee that no
//! component loss is ever negative and that the drivetrain's books close.

use crate::common::{repo, vehron, write, Run};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Generous: each run takes well under a second; only a hang gets near.
const DEADLINE: Duration = Duration::from_secs(300);

/// Terms that are losses or energy spent: none may be negative.
const NEVER_NEGATIVE: &[&str] = &[
    "transmission_loss",
    "motor_loss",
    "inverter_loss",
    "regen_path_loss",
    "battery_loss",
    "friction_brake",
    "drive",
    "regen",
    "regen_refused",
    "traction_battery_limited",
    "traction_overspeed",
    "unserved",
];

fn packaged_vehicles() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> =
        std::fs::read_dir(repo().join("resources/vehicles")).expect("packaged vehicles").map(|e| e.expect("entry").path()).filter(|p| p.extension().is_some_and(|e| e == "yaml")).collect();
    v.sort();
    v
}

fn constant_speed(kmh: u32, km: f64) -> String {
    format!("testcase:\n  name: \"Constant {kmh}\"\nroute:\n  mode: parametric\n  distance_km: {km}\n  target_speed_kmh: {kmh}\n")
}

fn cycle_testcase(csv: &str) -> String {
    format!("testcase:\n  name: \"Sweep cycle\"\nroute:\n  mode: drive_cycle\n  drive_cycle_file: {csv}\n")
}

/// Runs `vehicle` on the testcase text in `dir` (packages under `out/TAG`)
/// and returns the package's summary.
fn summary_of(dir: &Path, vehicle: &Path, testcase: &str, tag: &str) -> (Run, Value) {
    let tc = format!("{tag}.yaml");
    write(dir, &tc, testcase);
    let out = format!("out/{tag}");
    let r = vehron(dir, &["run", "--vehicle", vehicle.to_str().unwrap(), "--testcase", &tc, "--output", &out, "--quiet"], DEADLINE);
    r.assert_ok();
    let s = read_summary(&dir.join(&out));
    (r, s)
}

pub(crate) fn read_summary(out: &Path) -> Value {
    let case = std::fs::read_dir(out).expect("package folder").map(|e| e.unwrap().path()).find(|p| p.is_dir()).expect("one case package");
    serde_json::from_str(&std::fs::read_to_string(case.join("summary.json")).expect("summary.json")).expect("summary is JSON")
}

pub(crate) fn term(s: &Value, key: &str) -> f64 {
    s["energy_breakdown_wh"][key].as_f64().unwrap_or_else(|| panic!("energy_breakdown_wh.{key} missing"))
}

/// Every loss is >= 0, and the books close: the DC energy the traction
/// path drew less the regen it offered equals the wheel work delivered
/// plus every drivetrain loss on both paths.
#[track_caller]
pub(crate) fn assert_sound_books(s: &Value, what: &str) {
    for key in NEVER_NEGATIVE {
        assert!(term(s, key) >= 0.0, "{what}: {key} = {} Wh is negative", term(s, key));
    }
    let short = &s["trace_shortfall"];
    let delivered = term(s, "wheel_traction") - term(s, "wheel_braking") - short["wheel_energy_wh"].as_f64().unwrap() - term(s, "traction_battery_limited") - term(s, "traction_overspeed");
    let losses = ["transmission_loss", "motor_loss", "inverter_loss", "friction_brake", "regen_path_loss"].iter().map(|k| term(s, k)).sum::<f64>();
    let dc = term(s, "drive") - term(s, "regen") - term(s, "regen_refused");
    let scale = term(s, "wheel_traction") + term(s, "wheel_braking") + 1.0;
    assert!((dc - (delivered + losses)).abs() <= 1e-9 * scale, "{what}: books do not close: DC {dc} Wh vs wheel {delivered} + losses {losses} Wh");
    for k in ["road_load_rel_residual", "dc_bus_rel_residual"] {
        assert!(s["balance"][k].as_f64().unwrap() < 1e-9, "{what}: {k} = {}", s["balance"][k]);
    }
}

#[test]
fn case_a_at_200_kmh_books_the_overspeed_shortfall_not_a_negative_loss() {
    let dir = tempfile::tempdir().unwrap();
    let vehicle = repo().join("resources/vehicles/case_a_compact_fastback_84kwh.yaml");
    let (_, s) = summary_of(dir.path(), &vehicle, &constant_speed(200, 2.0), "fast");
    assert_sound_books(&s, "case A at 200 km/h");
    assert_eq!(term(&s, "transmission_loss"), 0.0, "no shaft power, no reducer loss");
    // All the traction asked went undelivered, for the whole run (36 s).
    assert_eq!(term(&s, "traction_overspeed"), term(&s, "wheel_traction"));
    assert!(term(&s, "traction_overspeed") > 500.0, "{}", term(&s, "traction_overspeed"));
    let seconds = s["trace_shortfall"]["overspeed_seconds"].as_f64().unwrap();
    assert!((seconds - 36.0).abs() < 1e-9, "{seconds}");
    let warnings = s["warnings"].to_string();
    assert!(warnings.contains("above its top speed (motor.max_speed_rpm) for 36.0 s"), "{warnings}");
}

#[test]
fn braking_above_top_speed_goes_to_the_friction_brakes() {
    let dir = tempfile::tempdir().unwrap();
    // Case A tops out at 193.7 km/h; this slows from 240 to 200 km/h in 4 s.
    write(dir.path(), "slow.csv", "time_s,speed_kmh\n0,240\n4,200\n");
    let vehicle = repo().join("resources/vehicles/case_a_compact_fastback_84kwh.yaml");
    let (_, s) = summary_of(dir.path(), &vehicle, &cycle_testcase("slow.csv"), "slow");
    assert_sound_books(&s, "case A braking above top speed");
    assert!(term(&s, "wheel_braking") > 0.0);
    assert_eq!(term(&s, "regen"), 0.0);
    assert_eq!(term(&s, "friction_brake"), term(&s, "wheel_braking"));
}

#[test]
fn below_top_speed_nothing_is_cut() {
    let dir = tempfile::tempdir().unwrap();
    let vehicle = repo().join("resources/vehicles/case_a_compact_fastback_84kwh.yaml");
    let (_, s) = summary_of(dir.path(), &vehicle, &constant_speed(190, 1.0), "near");
    assert_sound_books(&s, "case A at 190 km/h");
    assert_eq!(term(&s, "traction_overspeed"), 0.0);
    assert_eq!(s["trace_shortfall"]["overspeed_seconds"].as_f64(), Some(0.0));
    assert!(!s["warnings"].to_string().contains("top speed"));
}

/// Every packaged vehicle at constant speeds 10..=250 km/h (every 30), then on a
/// ramp to 300 km/h and back (braking above and below top speed; the
/// FASTSim Tesla tops out at 252 km/h).
#[test]
fn no_packaged_vehicle_books_a_negative_loss_from_10_to_250_kmh() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "ramp.csv", "time_s,speed_kmh\n0,0\n48,300\n58,300\n82,0\n");
    for (i, vehicle) in packaged_vehicles().iter().enumerate() {
        let name = vehicle.file_stem().unwrap().to_string_lossy().into_owned();
        for kmh in (10..=250).step_by(30) {
            let (_, s) = summary_of(dir.path(), vehicle, &constant_speed(kmh, 0.2), &format!("v{i}_{kmh}"));
            assert_sound_books(&s, &format!("{name} at {kmh} km/h"));
        }
        let (_, s) = summary_of(dir.path(), vehicle, &cycle_testcase("ramp.csv"), &format!("v{i}_ramp"));
        assert_sound_books(&s, &format!("{name} on the ramp to 300 km/h"));
        assert!(term(&s, "traction_overspeed") > 0.0, "{name}: every packaged vehicle tops out below 300 km/h");
    }
}

/// Runs every packaged vehicle on each packaged testcase named.
fn scan_packaged_pairs(testcases: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    for vehicle in packaged_vehicles() {
        let vname = vehicle.file_stem().unwrap().to_string_lossy().into_owned();
        for tname in testcases {
            let out = format!("out/{vname}_{tname}");
            let r = vehron(dir.path(), &["run-example", &vname, tname, "--output", &out, "--quiet"], DEADLINE);
            r.assert_ok();
            assert_sound_books(&read_summary(&dir.path().join(&out)), &format!("{vname} × {tname}"));
        }
    }
}

/// Every packaged vehicle on the three traces at their own testcases.
#[test]
fn every_packaged_vehicle_on_each_trace_books_no_negative_loss() {
    scan_packaged_pairs(&["flat_highway_100kmh_25km", "midc", "wltc_class3b"]);
}

/// The rest of the packaged pairs, so every vehicle × testcase is held to
/// the books (two tests, so the harness runs them beside the others).
#[test]
fn every_packaged_vehicle_hot_and_cold_books_no_negative_loss() {
    scan_packaged_pairs(&["wltc_class3b_cold_minus7c", "wltc_class3b_hot_35c"]);
}

#[test]
fn every_packaged_range_test_books_no_negative_loss() {
    scan_packaged_pairs(&["wltc_class3b_range"]);
}
