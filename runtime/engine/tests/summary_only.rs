//! The summary-only path a sweep runs (`Recorder::none`) builds no rows
//! and skips the row's running totals, yet every figure a summary is made
//! of must be the recorded run's to the bit: the books, the final and
//! initial state, the counts, the stop and the warnings. Checked on every
//! packaged vehicle (native models) × packaged testcase (a range test
//! among them, whose rows are decimated to one a second) and on charging
//! runs (AC and DC, which step the charger every master step). The same
//! holds between the loop's two compiled copies (AVX2 and baseline).

use std::path::{Path, PathBuf};
use vehron_config::*;
use vehron_engine::*;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn fs() -> Filesystem<'static> {
    Filesystem { packaged: None }
}

fn yaml_files(dir: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join(dir)).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|x| x == "yaml")).collect();
    files.sort();
    files
}

/// Everything of a result but its rows, as text: `{:?}` prints each float
/// in its shortest round-trip form, so equal text is equal bits.
fn summary_figures(r: &RunResult) -> String {
    format!(
        "{:?}\n{:?}\n{:?}\n{:?}\n{} {} {} {} {:?} {}\n{:?}\n{:?}\n{:?}",
        r.ledger, r.initial, r.last, r.stop, r.soc_initial, r.steps, r.charge_steps, r.idle_steps, r.cycle_passes, r.record_stride, r.warnings, r.modules, r.extra_columns
    )
}

/// The same pair recorded in memory and summary-only; returns the steps run.
fn same_figures(label: &str, v: &VehicleConfig, t: &TestcaseConfig) -> u64 {
    let recorded = Simulation::new(v, t, &NativeSlots).unwrap().run(Recorder::in_memory(), &mut |_, _| {}).unwrap_or_else(|e| panic!("{label}: {e}"));
    let summary = Simulation::new(v, t, &NativeSlots).unwrap().run(Recorder::none(), &mut |_, _| {}).unwrap_or_else(|e| panic!("{label}: {e}"));
    assert!(!recorded.rows.is_empty() && summary.rows.is_empty() && summary.extra.is_empty(), "{label}");
    assert_eq!(summary_figures(&summary), summary_figures(&recorded), "{label}");
    // The loop compiled for the baseline CPU (`run` takes an AVX2 copy
    // where the CPU has it) makes the same rows and figures.
    let baseline = Simulation::new(v, t, &NativeSlots).unwrap().run_baseline(Recorder::in_memory(), &mut |_, _| {}).unwrap_or_else(|e| panic!("{label}: {e}"));
    assert!(baseline.rows == recorded.rows && baseline.extra == recorded.extra, "{label}: rows of the baseline loop");
    assert_eq!(summary_figures(&baseline), summary_figures(&recorded), "{label}: baseline loop");
    summary.steps
}

#[test]
fn every_packaged_native_pair_gives_the_recorded_figures_without_rows() {
    let mut pairs = 0;
    for vf in yaml_files("resources/vehicles") {
        let v = load_vehicle(&vf, &fs()).unwrap_or_else(|e| panic!("{}: {e}", vf.display()));
        let native = [matches!(v.battery_choice, BatteryChoice::Wasm { .. }), matches!(v.hvac_choice, HvacChoice::Wasm { .. }), matches!(v.motor_choice, MotorChoice::Wasm(_))];
        if native.contains(&true) {
            continue;
        }
        for tf in yaml_files("resources/testcases") {
            let t = load_testcase(&tf, &fs()).unwrap_or_else(|e| panic!("{}: {e}", tf.display()));
            let label = format!("{} × {}", vf.file_name().unwrap().to_string_lossy(), tf.file_name().unwrap().to_string_lossy());
            assert!(same_figures(&label, &v, &t) > 0, "{label}");
            pairs += 1;
        }
    }
    // 8 native vehicles × 6 testcases: a folder that lost files fails here.
    assert!(pairs >= 48, "only {pairs} pairs");
}

#[test]
fn charging_runs_give_the_recorded_figures_without_rows() {
    let car = "vehicle:\n  name: t\n  mass_kg: 1500\n  frontal_area_m2: 2.0\n  drag_coefficient: 0.3\n  wheel_radius_m: 0.3\nbattery:\n  model: ecm_2rc\n  capacity_kwh: 60\n  nominal_voltage_v: 400\n  internal_resistance_ohm: 0.05\n  soc_init: 0.2\nmotor:\n  peak_power_kw: 150\n  peak_torque_nm: 300\n  max_speed_rpm: 15000\ncharging:\n  ac_power_limit_kw: 11\n  dc_power_limit_kw: 50\n";
    let v = parse_vehicle(car.as_bytes(), "car.yaml", &root(), &fs()).unwrap();
    for (mode, extra) in [("ac", ""), ("dc", ""), ("dc", "  target_soc: 0.9\n")] {
        let body = format!("testcase:\n  name: t\nenvironment:\n  ambient_temp_c: 5\nroute:\n  mode: parametric\n  distance_km: 1\n  target_speed_kmh: 0\nsimulation:\n  max_duration_s: 3000\ncharging:\n  enabled: true\n  mode: {mode}\n  start_s: 100\n  end_s: 2900\n{extra}");
        let t = parse_testcase(body.as_bytes(), "t.yaml", &root().join("resources/testcases"), &fs()).unwrap();
        let label = format!("charging {mode} {extra}");
        same_figures(&label, &v, &t);
        let r = Simulation::new(&v, &t, &NativeSlots).unwrap().run(Recorder::none(), &mut |_, _| {}).unwrap();
        assert!(r.charge_steps > 1000 && r.ledger.charge_j > 0.0, "{label}: the charger ran");
    }
}
