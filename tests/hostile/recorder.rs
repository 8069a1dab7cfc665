//! The recorder: a run's memory does not grow with its length, an
//! oversized time series is refused before anything is written, plots
//! cannot hang on wild values, and the summary's step counts count steps.

use crate::common::{self, vehron, visible_dirs};
use std::path::Path;
use std::time::Duration;

const DEADLINE: Duration = Duration::from_secs(180);

fn case(dir: &Path, testcase: &str) {
    common::write(dir, "v.yaml", &common::resource("vehicles/case_d_city_hatchback_52kwh.yaml"));
    common::write(dir, "t.yaml", testcase);
}

fn run(dir: &Path) -> common::Run {
    vehron(dir, &["run", "--vehicle", "v.yaml", "--testcase", "t.yaml", "--quiet", "--output", "out"], DEADLINE)
}

fn summary(pkg: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(pkg.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn a_time_series_beyond_the_limit_is_refused_up_front() {
    let tmp = tempfile::tempdir().unwrap();
    // 36 M steps at the default 3600 s: used to abort (SIGABRT) out of memory.
    case(tmp.path(), "testcase:\n  name: Tiny steps\nroute:\n  mode: parametric\n  target_speed_kmh: 50\n  distance_km: 100\nsimulation:\n  dt_s: 0.0001\n");
    let r = vehron(tmp.path(), &["run", "--vehicle", "v.yaml", "--testcase", "t.yaml", "--output", "out"], Duration::from_secs(30));
    r.assert_refused().assert_stderr_contains("t.yaml:8:9: simulation.dt_s:").assert_stderr_contains("36000001 rows").assert_stderr_contains("at most 20000000 rows").assert_stderr_contains("hint:");
    assert!(!tmp.path().join("out").exists(), "a refused run left an output folder");
}

#[test]
fn a_long_run_streams_its_time_series_in_bounded_memory() {
    let tmp = tempfile::tempdir().unwrap();
    // 200 000 rows: kept in memory (rows and the CSV) they peaked at about
    // 380 MB; streamed, the run's peak is 20-30 MB whatever its length.
    case(tmp.path(), "testcase:\n  name: Long cruise\nroute:\n  mode: parametric\n  target_speed_kmh: 80\n  distance_km: 10000\nsimulation:\n  dt_s: 0.01\n  max_duration_s: 2000\n");
    let r = run(tmp.path());
    r.assert_ok().assert_peak_below_mb(100);
    let pkg = visible_dirs(&tmp.path().join("out")).pop().unwrap();
    assert_eq!(summary(&pkg)["steps"], 200_000);
    let lines = std::io::BufRead::lines(std::io::BufReader::new(std::fs::File::open(pkg.join("timeseries.csv")).unwrap())).count();
    assert_eq!(lines, 200_001);
    assert!(pkg.join("plots/power.png").is_file());
}

#[test]
fn a_huge_wind_speed_does_not_hang_the_run() {
    let tmp = tempfile::tempdir().unwrap();
    case(tmp.path(), "testcase:\n  name: Storm\nenvironment:\n  wind_speed_ms: 1e155\nroute:\n  mode: parametric\n  target_speed_kmh: 50\n  distance_km: 1\nsimulation:\n  max_duration_s: 120\n");
    let r = vehron(tmp.path(), &["run", "--vehicle", "v.yaml", "--testcase", "t.yaml", "--quiet", "--output", "out"], Duration::from_secs(60));
    assert!(!r.timed_out, "the run hung (plots of non-finite data):\n{}", r.stderr);
    r.assert_no_panic();
}

#[test]
fn charge_steps_count_only_steps_with_charging_power() {
    let tmp = tempfile::tempdir().unwrap();
    // A drive cycle with regen (negative battery current) and no charger.
    let r = vehron(tmp.path(), &["run-example", "case_d_city_hatchback_52kwh", "midc", "--quiet", "--output", "out"], DEADLINE);
    r.assert_ok();
    let pkg = visible_dirs(&tmp.path().join("out")).pop().unwrap();
    assert_eq!(summary(&pkg)["charge_steps"], 0, "regen is not charging");

    // Constant-power charging from 100 s to 400 s while parked.
    let tmp = tempfile::tempdir().unwrap();
    case(
        tmp.path(),
        "testcase:\n  name: Parked\nroute:\n  mode: parametric\n  target_speed_kmh: 0\n  distance_km: 1\nsimulation:\n  dt_s: 0.1\n  max_duration_s: 600\n  external_charging_power_kw: 3\n  external_charging_start_s: 100\n  external_charging_end_s: 400\n",
    );
    run(tmp.path()).assert_ok();
    let pkg = visible_dirs(&tmp.path().join("out")).pop().unwrap();
    let csv = std::fs::read_to_string(pkg.join("timeseries.csv")).unwrap();
    let charging_rows = csv.lines().skip(1).filter(|l| l.split(',').nth(39).and_then(|v| v.parse::<f64>().ok()).is_some_and(|p| p > 0.0)).count();
    let s = summary(&pkg);
    assert!(charging_rows > 2000, "{charging_rows}");
    assert_eq!(s["charge_steps"], charging_rows as u64);
    assert_eq!(s["idle_time_s"], 600.0, "parked all along: every step idle, as a whole number of steps");
}

#[test]
fn idle_time_is_a_whole_number_of_steps() {
    let tmp = tempfile::tempdir().unwrap();
    for (vehicle, testcase) in [("case_a_compact_fastback_84kwh", "wltc_class3b"), ("case_d_city_hatchback_52kwh", "midc")] {
        vehron(tmp.path(), &["run-example", vehicle, testcase, "--quiet", "--output", testcase], DEADLINE).assert_ok();
        let pkg = visible_dirs(&tmp.path().join(testcase)).pop().unwrap();
        let text = std::fs::read_to_string(pkg.join("summary.json")).unwrap();
        let idle = text.lines().find(|l| l.contains("\"idle_time_s\"")).unwrap();
        let value = idle.trim().trim_start_matches("\"idle_time_s\":").trim().trim_end_matches(',');
        let decimals = value.split_once('.').map_or(0, |(_, f)| f.len());
        assert!(decimals <= 1, "idle_time_s {value} is not a multiple of dt 0.1 s as written");
    }
}
