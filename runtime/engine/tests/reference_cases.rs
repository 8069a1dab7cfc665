//! The reference vehicles A–F in resources/vehicles/ with their cycles in
//! resources/testcases/: files load, the energy books close, A–D meet the
//! published WLTP figure with the β written in their files, and the
//! calibration finds that β again.

use std::path::{Path, PathBuf};
use vehron_config::*;
use vehron_engine::calibrate::{calibrate, read_value, CalibrateError, BETA_BOUNDS};
use vehron_engine::*;

fn resources() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../resources")
}

/// (file, testcase, target kWh/100 km, must land within 2.5 %)
const CASES: &[(&str, &str, f64, bool)] = &[
    ("case_a_compact_fastback_84kwh", "wltc_class3b", 13.5, true),
    ("case_b_large_fastback_82kwh", "wltc_class3b", 14.3, true),
    ("case_c_compact_suv_65kwh_awd", "wltc_class3b", 18.0, true),
    ("case_d_city_hatchback_52kwh", "wltc_class3b", 13.9, true),
    ("case_e_suv_coupe_59kwh", "midc", 59.0 / 535.0 * 100.0, false),
    ("case_f_compact_suv_40kwh", "midc", 40.5 / 465.0 * 100.0, false),
];

fn vehicle_path(file: &str) -> PathBuf {
    resources().join("vehicles").join(format!("{file}.yaml"))
}

fn testcase(name: &str) -> TestcaseConfig {
    load_testcase(&resources().join("testcases").join(format!("{name}.yaml")), &Filesystem { packaged: None }).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn run(v: &VehicleConfig, t: &TestcaseConfig) -> RunResult {
    Simulation::new(v, t, &NativeSlots).unwrap().run(vehron_engine::Recorder::in_memory(), &mut |_, _| {}).unwrap()
}

fn books_close(label: &str, r: &RunResult) {
    let [road, dc] = r.ledger.balance_residuals();
    assert!(road < 1e-9 && dc < 1e-9, "{label}: residuals {road:e} {dc:e}");
}

#[test]
fn cases_load_books_close_and_a_to_d_meet_published_wltp() {
    let fs = Filesystem { packaged: None };
    for &(file, tc, target, strict) in CASES {
        let v = load_vehicle(&vehicle_path(file), &fs).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert!(v.warnings.is_empty(), "{file}: {:?}", v.warnings);
        let t = testcase(tc);
        let r = run(&v, &t);
        books_close(file, &r);
        assert_eq!(r.stop, StopReason::CycleComplete, "{file}");
        let k = r.kwh_per_100km();
        let gap = (k - target) / target;
        println!("{file}: {k:.3} kWh/100 km vs {target:.3} ({:+.2} %), β {}", gap * 100.0, v.motor.regen_blend_factor);
        if strict {
            assert!(gap.abs() <= 0.025, "{file}: {k:.3} kWh/100 km is {:+.2} % from {target}", gap * 100.0);
        } else {
            // E and F: the ARAI-implied figures are below what this physics allows (docs/validation.md).
            assert!(k > target, "{file}: {k:.3} unexpectedly below the ARAI-implied {target:.3}");
        }
    }
}

#[test]
fn calibrate_recovers_case_a_beta() {
    let fs = Filesystem { packaged: None };
    let path = vehicle_path("case_a_compact_fastback_84kwh");
    let yaml = std::fs::read_to_string(&path).unwrap();
    let t = testcase("wltc_class3b");
    let c = calibrate(&yaml, "case_a.yaml", path.parent().unwrap(), &t, &fs, "motor.regen_blend_factor", 13.5, BETA_BOUNDS, 1e-4).unwrap();
    println!("β = {} → {} kWh/100 km in {} runs", c.value, c.achieved_kwh_per_100km, c.iterations);
    assert!(c.residual.abs() <= 1e-4 * 13.5 + 1e-12);
    assert!((0.0..=1.0).contains(&c.value));
    let in_file = read_value(&yaml, "motor.regen_blend_factor").unwrap();
    assert!((c.value - in_file).abs() < 2e-3, "calibrated {} vs file {in_file}", c.value);
    assert!(c.iterations <= 12, "{} runs", c.iterations);
    // the patched text keeps the file's comments and loads
    assert!(c.patched_yaml.starts_with("# Compact fastback sedan"));
    assert_eq!(c.patched_yaml.lines().count(), yaml.lines().count());
    let v = parse_vehicle(c.patched_yaml.as_bytes(), "patched", path.parent().unwrap(), &fs).unwrap();
    assert_eq!(v.motor.regen_blend_factor, c.value);
}

#[test]
fn calibrate_reports_unreachable_target_and_bad_paths() {
    let fs = Filesystem { packaged: None };
    let path = vehicle_path("case_f_compact_suv_40kwh");
    let yaml = std::fs::read_to_string(&path).unwrap();
    let t = testcase("midc");
    match calibrate(&yaml, "case_f.yaml", path.parent().unwrap(), &t, &fs, "motor.regen_blend_factor", 8.71, BETA_BOUNDS, 1e-3) {
        Err(CalibrateError::Unreachable { kwh_at_lo, kwh_at_hi, .. }) => {
            assert!(kwh_at_lo > kwh_at_hi && kwh_at_hi > 8.71, "{kwh_at_lo} {kwh_at_hi}");
        }
        other => panic!("expected unreachable, got {other:?}"),
    }
    let e = calibrate(&yaml, "f", path.parent().unwrap(), &t, &fs, "motor.no_such_key", 10.0, BETA_BOUNDS, 1e-3).unwrap_err();
    assert!(matches!(e, CalibrateError::PathNotFound(_)), "{e:?}");
    let e = calibrate(&yaml, "f", path.parent().unwrap(), &t, &fs, "tyre.tyre_size", 10.0, BETA_BOUNDS, 1e-3).unwrap_err();
    assert!(matches!(e, CalibrateError::NotNumeric { .. }), "{e:?}");
}

#[test]
fn other_testcases_load_and_books_close() {
    let fs = Filesystem { packaged: None };
    let v = load_vehicle(&vehicle_path("case_d_city_hatchback_52kwh"), &fs).unwrap();
    let base = run(&v, &testcase("wltc_class3b"));
    let hvac_23 = base.ledger.hvac_j;
    for tc in ["flat_highway_100kmh_25km", "wltc_class3b_cold_minus7c", "wltc_class3b_hot_35c"] {
        let t = testcase(tc);
        let r = run(&v, &t);
        books_close(tc, &r);
        println!("{tc}: {:.2} kWh/100 km, HVAC {:.0} Wh", r.kwh_per_100km(), r.ledger.hvac_j / 3600.0);
        if tc != "flat_highway_100kmh_25km" {
            assert!(r.ledger.hvac_j > 5.0 * hvac_23, "{tc}: HVAC {} J vs {} J at 23 °C", r.ledger.hvac_j, hvac_23);
        } else {
            assert!((r.distance_km() - 25.0).abs() < 0.01);
            assert_eq!(r.ledger.regen_j, 0.0);
        }
    }
    let range = testcase("wltc_class3b_range");
    assert!(range.route.range_test);
}

/// A full range test (≈ 20 cycle passes); slow in debug builds.
#[test]
#[ignore]
fn range_test_reaches_soc_min() {
    let fs = Filesystem { packaged: None };
    let v = load_vehicle(&vehicle_path("case_d_city_hatchback_52kwh"), &fs).unwrap();
    let r = run(&v, &testcase("wltc_class3b_range"));
    books_close("range", &r);
    assert_eq!(r.stop, StopReason::SocMin);
    println!("range {:.0} km", r.distance_km());
}
