//! Motor thermal derating (`motor.continuous_power_kw`) through the real
//! binary: a long climb on a hot day warms the motor until the envelope
//! falls below what the climb asks, and the torque withheld is booked as
//! traction shortfall; keys that never bite, or no keys, leave the energy
//! results alone; inconsistent ratings are refused, located.

use crate::common::{resource, vehron, visible_dirs, write, Run};
use serde_json::Value;
use std::path::Path;
use std::time::Duration;

/// Generous: the climb runs in seconds; only a hang gets near this.
const DEADLINE: Duration = Duration::from_secs(300);

/// Case A's motor section ends with this line; derating keys go after it.
const MOTOR_LAST: &str = "  inverter_efficiency: 0.985\n";

/// Case A with `keys` added to `motor:`.
fn case_a_with(keys: &str) -> String {
    let v = resource("vehicles/case_a_compact_fastback_84kwh.yaml");
    assert_eq!(v.matches(MOTOR_LAST).count(), 1, "case A's motor section changed");
    v.replace(MOTOR_LAST, &format!("{MOTOR_LAST}{keys}"))
}

/// 40 km at 100 km/h up a 10 % grade at 40 °C: about 63 kW at the shaft
/// (73 N·m at 866 rad/s) for 24 minutes, three motor time constants.
const CLIMB: &str = "testcase:\n  name: \"Long climb at 40 C\"\nroute:\n  mode: parametric\n  distance_km: 40\n  target_speed_kmh: 100\n  grade_pct: 10\nenvironment:\n  ambient_temp_c: 40\n";

/// Runs `vehicle` on the climb in its own folder `name`; returns the run and its package.
fn climb(root: &Path, name: &str, vehicle: &str) -> (Run, std::path::PathBuf) {
    let dir = root.join(name);
    write(&dir, "vehicle.yaml", vehicle);
    write(&dir, "testcase.yaml", CLIMB);
    let r = vehron(&dir, &["run", "--vehicle", "vehicle.yaml", "--testcase", "testcase.yaml", "--output", "out", "--quiet"], DEADLINE);
    let package = visible_dirs(&dir.join("out")).into_iter().next().unwrap_or_default();
    (r, package)
}

fn summary(package: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(package.join("summary.json")).expect("summary.json")).expect("summary is JSON")
}

/// The named columns of timeseries.csv, row by row.
fn columns(package: &Path, names: &[&str]) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(package.join("timeseries.csv")).expect("timeseries.csv");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let at: Vec<usize> = names.iter().map(|n| header.iter().position(|h| h == n).unwrap_or_else(|| panic!("no column {n}"))).collect();
    lines.map(|l| l.split(',').collect::<Vec<_>>()).map(|cells| at.iter().map(|&i| cells[i].parse().expect("a number")).collect()).collect()
}

#[test]
fn a_long_hot_climb_derates_the_motor_and_books_the_traction_shortfall() {
    let tmp = tempfile::tempdir().unwrap();
    // Continuous 40 kW: 46 N·m at 866 rad/s, below the climb's 73 N·m.
    let (hot, hot_pkg) = climb(tmp.path(), "hot", &case_a_with("  continuous_power_kw: 40.0\n  derate_start_c: 50.0\n  derate_end_c: 80.0\n"));
    let (peak, peak_pkg) = climb(tmp.path(), "peak", &case_a_with(""));
    hot.assert_ok();
    peak.assert_ok();
    let (s_hot, s_peak) = (summary(&hot_pkg), summary(&peak_pkg));
    // On the peak envelope (168 kW) the climb is served in full.
    assert_eq!(s_peak["trace_shortfall"]["seconds"].as_f64(), Some(0.0));
    let short_s = s_hot["trace_shortfall"]["seconds"].as_f64().unwrap();
    let short_wh = s_hot["trace_shortfall"]["wheel_energy_wh"].as_f64().unwrap();
    assert!(short_s > 300.0 && short_wh > 500.0, "{short_s} s, {short_wh} Wh");
    // Withheld traction is not drawn from the battery.
    assert!(s_hot["energy_wh"].as_f64().unwrap() < s_peak["energy_wh"].as_f64().unwrap());
    let rows = columns(&hot_pkg, &["t_motor_c", "motor.derate", "motor.derated_torque_limit_nm", "motor_torque_limit_nm", "motor_torque_nm", "traction_short_w"]);
    for (before, r) in rows.iter().zip(&rows[1..]) {
        let (f, derated, limit, torque, short_w) = (r[1], r[2], r[3], r[4], r[5]);
        // The fraction is the closed-form line of the motor temperature the
        // step started from (a row records the temperature after its step).
        assert!((f - ((before[0] - 50.0) / 30.0).clamp(0.0, 1.0)).abs() < 1e-9, "{before:?} {r:?}");
        assert_eq!(derated, limit, "the stated limit is the derated one");
        assert!(torque <= derated + 1e-9, "{r:?}");
        assert!(short_w == 0.0 || (torque - derated).abs() < 1e-9, "short only at the limit: {r:?}");
    }
    // The motor warms past the start of the band and the limit falls below the climb's torque.
    let last = rows.last().unwrap();
    assert!(last[0] > 70.0 && last[1] > 0.6 && last[2] < 73.0, "{last:?}");
}

#[test]
fn derating_that_never_bites_or_is_absent_leaves_the_energy_to_the_bit() {
    let tmp = tempfile::tempdir().unwrap();
    // The default band (120 → 160 °C) is far above the ~82 °C this climb reaches.
    let (keyed, keyed_pkg) = climb(tmp.path(), "keyed", &case_a_with("  continuous_power_kw: 40.0\n"));
    let (plain, plain_pkg) = climb(tmp.path(), "plain", &case_a_with(""));
    keyed.assert_ok();
    plain.assert_ok();
    let (a, b) = (summary(&keyed_pkg), summary(&plain_pkg));
    for key in ["energy_wh", "kwh_per_100km", "energy_breakdown_wh", "trace_shortfall", "motor_temp_c"] {
        assert_eq!(a[key], b[key], "{key}");
    }
    // No keys: no motor channels, the timeseries the engine always wrote.
    let header = std::fs::read_to_string(plain_pkg.join("timeseries.csv")).unwrap();
    assert!(!header.lines().next().unwrap().contains("motor.derate"));
    assert!(columns(&keyed_pkg, &["motor.derate"]).iter().all(|r| r[0] == 0.0));
}

#[test]
fn ratings_above_the_peak_and_a_reversed_band_are_refused_located() {
    let tmp = tempfile::tempdir().unwrap();
    let keys = "  continuous_power_kw: 200.0\n  continuous_torque_nm: 400\n  derate_start_c: 90.0\n  derate_end_c: 90.0\n";
    let (r, package) = climb(tmp.path(), "bad", &case_a_with(keys));
    r.assert_refused()
        .assert_stderr_contains("vehicle.yaml:79:3: motor.continuous_power_kw: must be <= peak_power_kw (168), found 200")
        .assert_stderr_contains("vehicle.yaml:80:3: motor.continuous_torque_nm: must be <= peak_torque_nm (350), found 400")
        .assert_stderr_contains("vehicle.yaml:82:3: motor.derate_end_c: must be > derate_start_c (90 °C), found 90 °C");
    assert_eq!(package, std::path::PathBuf::new(), "no package is written");
}

#[test]
fn a_derating_band_without_the_continuous_rating_is_said_to_do_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write(dir, "vehicle.yaml", &case_a_with("  derate_start_c: 90.0\n"));
    write(dir, "testcase.yaml", CLIMB);
    let r = vehron(dir, &["validate", "vehicle.yaml"], DEADLINE);
    r.assert_ok().assert_stderr_contains("vehicle.yaml:79:3: motor.derate_start_c: has no effect without motor.continuous_power_kw");
}

#[test]
fn a_continuous_rating_on_a_wasm_motor_is_said_to_do_nothing() {
    // A component states its own envelope; only the native twin derates.
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let resources = crate::common::repo().join("resources");
    for file in ["models/traction_motor.wasm", "models/ecm_2rc_battery_v0_2.wasm", "models/heat_pump_hvac_v0_2.wasm", "vehicles/case_a_r0_table.csv"] {
        std::fs::create_dir_all(dir.join(file).parent().unwrap()).unwrap();
        std::fs::copy(resources.join(file), dir.join(file)).unwrap();
    }
    let v = resource("vehicles/case_a_wasm_tables_motor.yaml").replace(MOTOR_LAST, &format!("{MOTOR_LAST}  continuous_power_kw: 40.0\n"));
    write(dir, "vehicles/vehicle.yaml", &v);
    let line = v.lines().position(|l| l == "  continuous_power_kw: 40.0").unwrap() + 1;
    let r = vehron(dir, &["validate", "--root", ".", "vehicles/vehicle.yaml"], DEADLINE);
    r.assert_ok().assert_stderr_contains(&format!("vehicle.yaml:{line}:3: motor.continuous_power_kw: has no effect on a wasm motor"));
}
