//! The native heat pump (`hvac.model: heat_pump`) through the real binary,
//! on the packaged cold WLTC (−7 °C, no sun). The heat pump shares
//! cabin_load's cabin and controller, so both deliver the same heat; only
//! its price differs, and at a fixed ambient the COP is one number for the
//! whole run: HVAC energy scales exactly with the ratio of the COPs.

use crate::common::{repo, resource, vehron, visible_dirs, write, Run};
use serde_json::Value;
use std::path::Path;
use std::time::Duration;

const DEADLINE: Duration = Duration::from_secs(300);

/// Case A's `hvac:` lines that set its model and fixed COPs.
const CASE_A_HVAC: &str = "  model: cabin_load\n  rated_power_kw: 5.0\n  cop_cooling: 2.5\n  cop_heating: 2.0\n";

/// Case A with its `hvac:` model and COPs replaced by `hvac`.
fn case_a_hvac(hvac: &str) -> String {
    let v = resource("vehicles/case_a_compact_fastback_84kwh.yaml");
    assert_eq!(v.matches(CASE_A_HVAC).count(), 1, "case A's hvac section changed");
    v.replace(CASE_A_HVAC, hvac)
}

/// Runs `vehicle` on the packaged −7 °C WLTC in folder `name`.
fn cold_wltc(root: &Path, name: &str, vehicle: &str) -> (Run, Value, std::path::PathBuf) {
    let dir = root.join(name);
    write(&dir, "vehicle.yaml", vehicle);
    let testcase = repo().join("resources/testcases/wltc_class3b_cold_minus7c.yaml");
    let r = vehron(&dir, &["run", "--vehicle", "vehicle.yaml", "--testcase", testcase.to_str().unwrap(), "--output", "out", "--quiet"], DEADLINE);
    r.assert_ok();
    let package = visible_dirs(&dir.join("out")).into_iter().next().expect("a package");
    let summary = serde_json::from_str(&std::fs::read_to_string(package.join("summary.json")).unwrap()).unwrap();
    (r, summary, package)
}

fn hvac_wh(s: &Value) -> f64 {
    s["energy_breakdown_wh"]["hvac"].as_f64().expect("hvac energy")
}

#[test]
fn the_packaged_heat_pump_uses_less_hvac_energy_at_minus_7c_than_case_a() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let cold = |name: &str, vehicle: &str| {
        let r = vehron(dir, &["run-example", vehicle, "wltc_class3b_cold_minus7c", "--output", name, "--quiet"], DEADLINE);
        r.assert_ok();
        let package = visible_dirs(&dir.join(name)).into_iter().next().expect("a package");
        let s: Value = serde_json::from_str(&std::fs::read_to_string(package.join("summary.json")).unwrap()).unwrap();
        (s, package)
    };
    let (hp, hp_pkg) = cold("hp", "case_a_heat_pump");
    let (fixed, _) = cold("fixed", "case_a_compact_fastback_84kwh");
    // COP 3.0 − 0.07 × 14 = 2.02 at −7 °C against case A's fixed 2.0.
    let ratio = hvac_wh(&hp) / hvac_wh(&fixed);
    assert!((ratio - 2.0 / 2.02).abs() < 1e-9, "{ratio}");
    assert!(hp["energy_wh"].as_f64() < fixed["energy_wh"].as_f64());
    assert_eq!(hp["energy_breakdown_wh"]["drive"], fixed["energy_breakdown_wh"]["drive"], "only the HVAC changed");
    let models = hp["models"].as_array().unwrap();
    assert!(models.iter().any(|m| m["slot"] == "hvac" && m["name"] == "heat_pump" && m["kind"] == "native"), "{models:?}");
    // The COP channel: 2.02 while heating, 0 while off.
    let text = std::fs::read_to_string(hp_pkg.join("timeseries.csv")).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let at = header.iter().position(|h| *h == "hvac.cop").expect("an hvac.cop column");
    let cops: Vec<f64> = text.lines().skip(1).map(|l| l.split(',').nth(at).unwrap().parse().unwrap()).collect();
    assert!(cops.iter().all(|c| *c == 0.0 || (c - 2.02).abs() < 1e-12) && cops.iter().any(|c| *c > 0.0));
}

#[test]
fn with_case_a_rating_at_7c_the_heat_pump_pays_for_the_cold_by_the_cop_line() {
    // The same COP as case A, but at 7 °C: at −7 °C the line gives
    // 2.0 − 0.07 × 14 = 1.02, so the same heat costs 2.0 / 1.02 as much.
    let tmp = tempfile::tempdir().unwrap();
    let (_, hp, _) = cold_wltc(tmp.path(), "hp", &case_a_hvac("  model: heat_pump\n  rated_power_kw: 5.0\n  cop_heating_at_7c: 2.0\n"));
    let (_, fixed, _) = cold_wltc(tmp.path(), "fixed", &case_a_hvac(CASE_A_HVAC));
    let ratio = hvac_wh(&hp) / hvac_wh(&fixed);
    assert!((ratio - 2.0 / 1.02).abs() < 1e-9, "{ratio}");
    assert_eq!(hp["cabin_temp_c"], fixed["cabin_temp_c"], "the same cabin, the same heat");
}

#[test]
fn flat_cop_lines_reproduce_cabin_load_to_the_bit() {
    let tmp = tempfile::tempdir().unwrap();
    let flat = "  model: heat_pump\n  rated_power_kw: 5.0\n  cop_heating_at_7c: 2.0\n  cop_heating_slope_per_k: 0\n  cop_cooling_at_35c: 2.5\n  cop_cooling_slope_per_k: 0\n";
    let (_, hp, _) = cold_wltc(tmp.path(), "flat", &case_a_hvac(flat));
    let (_, fixed, _) = cold_wltc(tmp.path(), "fixed", &case_a_hvac(CASE_A_HVAC));
    for key in ["energy_wh", "kwh_per_100km", "energy_breakdown_wh", "cabin_temp_c"] {
        assert_eq!(hp[key], fixed[key], "{key}");
    }
}

#[test]
fn below_the_cut_off_the_resistive_heater_takes_over() {
    // Cut-off at 0 °C: at −7 °C the heat costs its own weight (COP 1).
    let tmp = tempfile::tempdir().unwrap();
    let (_, hp, _) = cold_wltc(tmp.path(), "ptc", &case_a_hvac("  model: heat_pump\n  rated_power_kw: 5.0\n  resistive_below_c: 0\n"));
    let (_, fixed, _) = cold_wltc(tmp.path(), "fixed", &case_a_hvac(CASE_A_HVAC));
    let ratio = hvac_wh(&hp) / hvac_wh(&fixed);
    assert!((ratio - 2.0).abs() < 1e-9, "{ratio}");
}

#[test]
fn fixed_cops_on_a_heat_pump_and_heat_pump_keys_on_cabin_load_are_said_to_do_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write(dir, "hp.yaml", &case_a_hvac("  model: heat_pump\n  cop_heating: 2.0\n"));
    write(dir, "fixed.yaml", &case_a_hvac(&format!("{CASE_A_HVAC}  cop_heating_at_7c: 3.5\n")));
    vehron(dir, &["validate", "hp.yaml"], DEADLINE).assert_ok().assert_stderr_contains("hp.yaml:90:3: hvac.cop_heating: has no effect when model is `heat_pump`");
    vehron(dir, &["validate", "fixed.yaml"], DEADLINE).assert_ok().assert_stderr_contains("fixed.yaml:93:3: hvac.cop_heating_at_7c: has no effect when model is `cabin_load`");
}

#[test]
fn a_heat_pump_cabin_too_fast_for_its_window_is_refused_like_cabin_load() {
    // The heat pump shares cabin_load's explicit cabin update, so it shares
    // its stability check: 1.5 s against the testcase's 2 s HVAC window
    // would overshoot and diverge.
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let v = resource("vehicles/case_a_heat_pump.yaml").replace("  cabin_setpoint_c: 22.0\n", "  cabin_setpoint_c: 22.0\n  control_tau_s: 1.5\n");
    write(dir, "vehicle.yaml", &v);
    let line = v.lines().position(|l| l == "  control_tau_s: 1.5").unwrap() + 1;
    let testcase = repo().join("resources/testcases/wltc_class3b_cold_minus7c.yaml");
    let r = vehron(dir, &["run", "--vehicle", "vehicle.yaml", "--testcase", testcase.to_str().unwrap(), "--output", "out", "--quiet"], DEADLINE);
    r.assert_refused().assert_stderr_contains(&format!("vehicle.yaml:{line}:3: hvac.control_tau_s: must be > 2 s, found 1.5 s"));
    assert!(visible_dirs(&dir.join("out")).is_empty(), "no package is written");
}
