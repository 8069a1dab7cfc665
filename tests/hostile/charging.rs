//! Charging through the real binary: the AC charger is a state machine
//! (CC → CV → DONE, latched until unplug), its default CV voltage is
//! derived from the battery model's OCV so the target SoC is reachable,
//! and a given CV voltage that cannot reach the target is refused.

use crate::common::{self, vehron, visible_dirs};
use std::path::Path;
use std::time::Duration;

const DEADLINE: Duration = Duration::from_secs(240);

/// Case A (rint, 697 V, 84 kWh) with its battery lines replaced.
fn vehicle(dir: &Path, edits: &[(&str, &str)], extra: &str) {
    let mut v = common::resource("vehicles/case_a_compact_fastback_84kwh.yaml");
    for (from, to) in edits {
        assert!(v.contains(from), "{from} not in case A");
        v = v.replacen(from, to, 1);
    }
    v.push_str(extra);
    common::write(dir, "v.yaml", &v);
}

/// Parked, plugged in from 0 s to `end_s`, at 1 s steps.
fn parked_charge(dir: &Path, end_s: u32, charging_extra: &str) {
    let t = format!(
        "testcase:\n  name: Parked charge\nroute:\n  mode: parametric\n  target_speed_kmh: 0\n  distance_km: 1\nsimulation:\n  dt_s: 1\n  max_duration_s: {end_s}\ncharging:\n  enabled: true\n  mode: ac\n  start_s: 0\n  end_s: {end_s}\n{charging_extra}"
    );
    common::write(dir, "t.yaml", &t);
}

fn run(dir: &Path) -> common::Run {
    vehron(dir, &["run", "--vehicle", "v.yaml", "--testcase", "t.yaml", "--quiet", "--output", "out"], DEADLINE)
}

/// (charge_state, soc) of every row of the one package under `out`.
fn states(dir: &Path) -> Vec<(String, f64)> {
    let pkg = visible_dirs(&dir.join("out")).pop().expect("a package");
    let csv = std::fs::read_to_string(pkg.join("timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no column {name}"));
    let (cs, soc) = (col("charge_state"), col("soc"));
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[cs].to_string(), f[soc].parse().unwrap())
        })
        .collect()
}

/// Consecutive runs of one state, collapsed: the state machine's path.
fn path(rows: &[(String, f64)]) -> Vec<String> {
    let mut p: Vec<String> = Vec::new();
    for (s, _) in rows {
        if p.last() != Some(s) {
            p.push(s.clone());
        }
    }
    p
}

fn soc_at_first(rows: &[(String, f64)], state: &str) -> f64 {
    rows.iter().find(|(s, _)| s == state).map(|r| r.1).unwrap_or_else(|| panic!("never {state}: {:?}", path(rows)))
}

#[test]
fn ac_charge_on_rint_ends_once_at_the_target_and_stays_done() {
    let tmp = tempfile::tempdir().unwrap();
    vehicle(tmp.path(), &[("soc_init: 0.95", "soc_init: 0.75")], "");
    // The aux keeps draining the parked pack after the end: DONE must hold.
    parked_charge(tmp.path(), 6000, "");
    run(tmp.path()).assert_ok();
    let rows = states(tmp.path());
    let p = path(&rows);
    assert_eq!(p.last().map(String::as_str), Some("DONE"), "{p:?}");
    assert_eq!(p.iter().filter(|s| *s == "DONE").count(), 1, "DONE is latched until unplug: {p:?}");
    assert!(p.len() <= 3, "CC and CV do not chatter: {p:?}");
    assert!(soc_at_first(&rows, "DONE") >= 0.8 - 1e-9, "{}", soc_at_first(&rows, "DONE"));
}

#[test]
fn ac_charge_on_ecm_reaches_a_high_target_with_the_derived_cv_voltage() {
    let tmp = tempfile::tempdir().unwrap();
    // 1.05 × 697 V = 731.9 V (the old default) lies below this OCV curve
    // from SoC 0.77 up, so the charge stalled there.
    vehicle(tmp.path(), &[("model: rint", "model: ecm_2rc"), ("soc_init: 0.95", "soc_init: 0.9")], "");
    parked_charge(tmp.path(), 6000, "  target_soc: 0.97\n");
    run(tmp.path()).assert_ok();
    let rows = states(tmp.path());
    let p = path(&rows);
    assert_eq!(p.last().map(String::as_str), Some("DONE"), "{p:?}");
    assert_eq!(p.iter().filter(|s| *s == "DONE").count(), 1, "{p:?}");
    assert!(p.len() <= 3, "CC and CV do not chatter: {p:?}");
    assert!(soc_at_first(&rows, "DONE") >= 0.97 - 1e-6, "stalled at {}", soc_at_first(&rows, "DONE"));
    let resolved = std::fs::read_to_string(visible_dirs(&tmp.path().join("out")).pop().unwrap().join("vehicle_resolved.yaml")).unwrap();
    assert!(!resolved.contains("target_voltage_v: 731.85"), "{resolved}");
}

#[test]
fn a_cv_voltage_below_the_ocv_at_the_target_is_refused_at_load() {
    let tmp = tempfile::tempdir().unwrap();
    vehicle(tmp.path(), &[("model: rint", "model: ecm_2rc"), ("soc_init: 0.95", "soc_init: 0.9")], "charging:\n  target_voltage_v: 731.9\n");
    parked_charge(tmp.path(), 600, "  target_soc: 0.97\n");
    let r = run(tmp.path());
    r.assert_refused().assert_stderr_contains("v.yaml:").assert_stderr_contains("charging.target_voltage_v").assert_stderr_contains("hint:");
    assert!(!tmp.path().join("out").exists(), "a refused run left an output folder");
}

fn summary(dir: &Path) -> serde_json::Value {
    let pkg = visible_dirs(&dir.join("out")).pop().expect("a package");
    serde_json::from_slice(&std::fs::read(pkg.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn calibrate_on_the_wall_basis_hits_the_wall_figure_of_the_summary() {
    let tmp = tempfile::tempdir().unwrap();
    common::write(tmp.path(), "v.yaml", &common::resource("vehicles/case_a_compact_fastback_84kwh.yaml"));
    common::write(tmp.path(), "t.yaml", &common::resource("testcases/wltc_class3b.yaml"));
    let cal = |basis: &str, out: &str| {
        let r = vehron(tmp.path(), &["calibrate", "--vehicle", "v.yaml", "--testcase", "t.yaml", "--target", "14.5", "--basis", basis, "--write", out], DEADLINE);
        r.assert_ok();
        r.stdout.trim().parse::<f64>().unwrap()
    };
    let beta_dc = cal("dc", "dc.yaml");
    let beta_wall = cal("wall", "wall.yaml");
    assert!(beta_wall > beta_dc, "the wall figure carries the recharge losses, so less braking is left to absorb: {beta_wall} vs {beta_dc}");
    let r = vehron(tmp.path(), &["run", "--vehicle", "wall.yaml", "--testcase", "t.yaml", "--output", "out"], DEADLINE);
    // The headline gives both bases, so a user compares with the published figure.
    r.assert_ok().assert_stderr_contains(" kWh/100 km at the battery terminals, 14.50 at the wall");
    let s = summary(tmp.path());
    let wall = s["kwh_per_100km_wall"].as_f64().unwrap();
    assert!((wall - 14.5).abs() < 14.5 * 1e-4, "{wall}");
    let readme = std::fs::read_to_string(visible_dirs(&tmp.path().join("out")).pop().unwrap().join("README.md")).unwrap();
    assert!(readme.contains(", 14.50 kWh/100 km at the wall (`kwh_per_100km_wall`)"), "{readme}");
    let from_wh = s["wall_energy_wh"].as_f64().unwrap() / 10.0 / s["distance_km"].as_f64().unwrap();
    assert!((wall - from_wh).abs() < 1e-6 * wall, "distance_km is rounded to 6 decimals");
    assert!(wall > s["kwh_per_100km"].as_f64().unwrap());
    let bad = vehron(tmp.path(), &["calibrate", "--vehicle", "v.yaml", "--testcase", "t.yaml", "--target", "13.5", "--basis", "grid"], DEADLINE);
    assert_eq!(bad.code, Some(2), "{}", bad.stderr);
}

#[test]
fn dc_fast_charge_runs_through_the_binary_and_books_the_grid() {
    let tmp = tempfile::tempdir().unwrap();
    vehicle(tmp.path(), &[("soc_init: 0.95", "soc_init: 0.2")], "charging:\n  dc_power_limit_kw: 100\n  charge_efficiency_dc: 0.93\n");
    let t = "testcase:\n  name: Fast charge\nroute:\n  mode: parametric\n  target_speed_kmh: 0\n  distance_km: 1\nsimulation:\n  dt_s: 1\n  max_duration_s: 4000\ncharging:\n  enabled: true\n  mode: dc\n  start_s: 0\n  end_s: 4000\n";
    common::write(tmp.path(), "t.yaml", t);
    let r = run(tmp.path());
    r.assert_ok();
    assert!(!r.stderr.contains("DC fast charging is not modelled"), "{}", r.stderr);
    let rows = states(tmp.path());
    assert_eq!(path(&rows), ["DC_CP", "DONE"]);
    assert!(soc_at_first(&rows, "DONE") >= 0.8 - 1e-9);
    let s = summary(tmp.path());
    let models = s["models"].as_array().unwrap();
    assert!(models.iter().any(|m| m["slot"] == "charger" && m["name"] == "dc_basic"), "{models:?}");
}

#[test]
fn a_target_soc_above_soc_max_is_refused_at_the_testcase_key() {
    let tmp = tempfile::tempdir().unwrap();
    vehicle(tmp.path(), &[("model: rint", "model: ecm_2rc")], "");
    parked_charge(tmp.path(), 600, "  target_soc: 0.99\n");
    let r = run(tmp.path());
    r.assert_refused().assert_stderr_contains("t.yaml:15:15: charging.target_soc: must not exceed the vehicle's battery.soc_max (0.98), found 0.99").assert_stderr_contains("hint:");
    assert!(!r.stderr.contains("target_voltage_v"), "the derived CV voltage is not to blame:\n{}", r.stderr);
    assert!(!tmp.path().join("out").exists());
}

/// (soc, battery-side charger power) of every row.
fn charge_power(dir: &Path) -> Vec<(f64, f64)> {
    let pkg = visible_dirs(&dir.join("out")).pop().expect("a package");
    let csv = std::fs::read_to_string(pkg.join("timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).unwrap();
    let (soc, p) = (col("soc"), col("p_external_charge_w"));
    lines.map(|l| l.split(',').collect::<Vec<_>>()).map(|f| (f[soc].parse().unwrap(), f[p].parse().unwrap())).collect()
}

fn dc_testcase(dir: &Path) {
    let t = "testcase:\n  name: Fast charge\nroute:\n  mode: parametric\n  target_speed_kmh: 0\n  distance_km: 1\nsimulation:\n  dt_s: 1\n  max_duration_s: 6000\ncharging:\n  enabled: true\n  mode: dc\n  start_s: 0\n  end_s: 6000\n";
    common::write(dir, "t.yaml", t);
}

#[test]
fn a_dc_charging_curve_file_sets_the_inlet_power_by_soc() {
    let tmp = tempfile::tempdir().unwrap();
    common::write(tmp.path(), "curve.csv", "soc,power_kw\n0.0,60\n0.5,60\n1.0,10\n");
    vehicle(tmp.path(), &[("soc_init: 0.95", "soc_init: 0.2")], "charging:\n  dc_curve_file: curve.csv\n  charge_efficiency_dc: 0.9\n");
    dc_testcase(tmp.path());
    run(tmp.path()).assert_ok();
    let rows = charge_power(tmp.path());
    assert_eq!(rows[0].1, 54_000.0, "60 kW × 0.9 on the flat part");
    let (soc, p) = *rows.iter().find(|(s, _)| *s > 0.7).unwrap();
    let expected = (60.0 - 50.0 * (soc - 0.5) / 0.5) * 900.0;
    assert!((p - expected).abs() < 0.01 * expected, "{p} W at SoC {soc}, curve gives {expected}");
    let s = summary(tmp.path());
    assert!(s["inputs"].as_array().unwrap().iter().any(|i| i["role"] == "dc_curve"), "the curve is recorded among the inputs");
    assert_eq!(path(&states(tmp.path())), ["DC_CP", "DONE"]);
}

#[test]
fn a_bad_dc_charging_curve_is_refused_with_its_line() {
    let tmp = tempfile::tempdir().unwrap();
    common::write(tmp.path(), "curve.csv", "soc,power_kw\n0.2,60\n0.1,50\n");
    vehicle(tmp.path(), &[], "charging:\n  dc_curve_file: curve.csv\n");
    dc_testcase(tmp.path());
    let r = run(tmp.path());
    r.assert_refused().assert_stderr_contains("curve.csv:3:1: SoC 0.1 does not increase (the row before has 0.2)").assert_stderr_contains("hint:");
    assert!(!tmp.path().join("out").exists());
}

#[test]
fn dc_charging_without_a_dc_limit_is_refused_at_the_vehicle_key() {
    let tmp = tempfile::tempdir().unwrap();
    vehicle(tmp.path(), &[], "charging:\n  dc_power_limit_kw: 0\n");
    dc_testcase(tmp.path());
    run(tmp.path()).assert_refused().assert_stderr_contains("v.yaml:102:3: charging.dc_power_limit_kw: is 0 but the testcase charges on DC").assert_stderr_contains("hint:");
}
