//! Running cases: rows equal single runs, failures are rows, threads
//! change nothing.

use crate::common::{self, Grid};
use vehron_case::CaseInputs;
use vehron_engine::{NativeSlots, Recorder, Simulation};
use vehron_sweep::{CaseSource, Shard};

fn read_csv(dir: &std::path::Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(dir.join("results.csv")).unwrap();
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r.records().map(|rec| rec.unwrap().iter().map(String::from).collect()).collect();
    (header, rows)
}

#[test]
fn each_row_holds_the_summary_of_its_case_run_alone() {
    let grid = Grid::new(vec![1800.0, 2100.0], vec![0.0, 500.0, 1500.0], common::highway(3.0, 0.5));
    let dir = tempfile::tempdir().unwrap();
    let report = common::run(&grid, dir.path(), &common::identity("exact"), 2, Shard::ALL).unwrap();
    assert_eq!((report.counts.total, report.counts.ok, report.counts.failed, report.ran), (6, 6, 0, 6));
    let (header, rows) = read_csv(dir.path());
    let col = |name: &str| header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name}"));
    assert_eq!(rows.len(), 6);
    for (i, row) in rows.iter().enumerate() {
        // the same case, run on its own with the inputs kept
        let case = grid.prepare(i as u64).unwrap();
        let run = Simulation::new(&case.vehicle, &case.testcase, &NativeSlots).unwrap().run(Recorder::none(), &mut |_, _| {}).unwrap();
        let summary = vehron_case::summary_json(&CaseInputs { vehicle: &case.vehicle, testcase: &case.testcase, program_version: "0.1.0" }, &run);
        assert_eq!(row[col("case_id")], format!("case-{i:05}"));
        assert_eq!(row[col("case_index")], i.to_string());
        let (m, a) = grid.values(i as u64);
        assert_eq!(row[col("vehicle.mass_kg")], ryu::Buffer::new().format(m));
        assert_eq!(row[col("aux_loads.other_w")], ryu::Buffer::new().format(a));
        for key in ["energy_wh", "kwh_per_100km", "soc_final", "distance_km", "wall_energy_wh"] {
            let want = summary[key].as_f64().unwrap();
            assert_eq!(row[col(key)].parse::<f64>().unwrap().to_bits(), want.to_bits(), "case {i} {key}");
        }
        assert_eq!(row[col("steps")], summary["steps"].to_string());
        assert_eq!(row[col("stop_reason")], "distance_reached");
        assert_eq!(row[col("energy_breakdown_wh.aero")].parse::<f64>().unwrap(), summary["energy_breakdown_wh"]["aero"].as_f64().unwrap());
        assert_eq!(row[col("balance.dc_bus_rel_residual")].parse::<f64>().unwrap(), summary["balance"]["dc_bus_rel_residual"].as_f64().unwrap());
        assert_eq!((row[col("status")].as_str(), row[col("error")].as_str()), ("ok", ""));
        // no cycle on a parametric route, and no range test
        assert_eq!((row[col("cycle_passes")].as_str(), row[col("range_km")].as_str()), ("", ""));
    }
    // more aux load, more energy; more mass, more energy
    let e = |i: usize| rows[i][col("energy_wh")].parse::<f64>().unwrap();
    assert!(e(0) < e(1) && e(1) < e(2) && e(0) < e(3), "{:?}", (0..6).map(e).collect::<Vec<_>>());
}

#[test]
fn a_drive_cycle_fills_every_summary_column_it_has() {
    // the drift check: a summary key with no column fails the case
    let grid = Grid::new(vec![1925.0], vec![0.0], common::wltc(1.0));
    let dir = tempfile::tempdir().unwrap();
    let report = common::run(&grid, dir.path(), &common::identity("wltc"), 1, Shard::ALL).unwrap();
    let (header, rows) = read_csv(dir.path());
    assert_eq!(report.counts.ok, 1, "{:?}", rows[0].last());
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    assert_eq!(rows[0][col("cycle_passes")], "1.0");
    assert_eq!(rows[0][col("stop_reason")], "cycle_complete");
    assert_eq!(rows[0][col("route_mode")], "drive_cycle");
    let empty: Vec<&str> = header.iter().zip(&rows[0]).filter(|(_, v)| v.is_empty()).map(|(h, _)| h.as_str()).collect();
    assert_eq!(empty, ["route_distance_km_target", "range_km", "warnings", "error"]);
}

#[test]
fn a_failing_case_is_a_row_and_the_others_run() {
    let grid = Grid::new(vec![1800.0, -5.0, 2000.0], vec![0.0], common::highway(2.0, 1.0));
    let dir = tempfile::tempdir().unwrap();
    let report = common::run(&grid, dir.path(), &common::identity("fail"), 2, Shard::ALL).unwrap();
    assert_eq!((report.counts.ok, report.counts.failed), (2, 1));
    assert!(!report.all_ok());
    let (header, rows) = read_csv(dir.path());
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    assert_eq!(rows.iter().map(|r| r[col("status")].as_str()).collect::<Vec<_>>(), ["ok", "failed", "ok"]);
    let err = &rows[1][col("error")];
    assert!(err.contains("mass_kg"), "{err}");
    // a case that could not be built has no id, values or figures
    assert_eq!((rows[1][col("case_id")].as_str(), rows[1][col("case_index")].as_str(), rows[1][col("energy_wh")].as_str()), ("", "1", ""));
    let sweep: serde_json::Value = serde_json::from_slice(&std::fs::read(dir.path().join("sweep.json")).unwrap()).unwrap();
    assert_eq!(sweep["counts"], serde_json::json!({"total": 3, "shard": 3, "ok": 2, "failed": 1}));
}

#[test]
fn tables_do_not_depend_on_the_thread_count() {
    let grid = Grid::new(vec![1700.0, 1900.0, 2100.0, 2300.0, -1.0], vec![0.0, 300.0, 900.0], common::highway(2.0, 1.0));
    let id = common::identity("threads");
    let outs: Vec<_> = [1, 2, 5]
        .into_iter()
        .map(|jobs| {
            let dir = tempfile::tempdir().unwrap();
            common::run(&grid, dir.path(), &id, jobs, Shard::ALL).unwrap();
            common::outputs(dir.path())
        })
        .collect();
    assert!(outs[0] == outs[1] && outs[1] == outs[2], "tables differ between 1, 2 and 5 threads");
}

#[test]
fn an_empty_sweep_writes_empty_tables() {
    let grid = Grid::new(vec![], vec![0.0], common::highway(2.0, 1.0));
    let dir = tempfile::tempdir().unwrap();
    let report = common::run(&grid, dir.path(), &common::identity("empty"), 2, Shard::ALL).unwrap();
    assert_eq!(report.counts.total, 0);
    let text = std::fs::read_to_string(dir.path().join("results.csv")).unwrap();
    assert_eq!(text.lines().count(), 1);
    assert!(text.starts_with("case_id,case_index,vehicle,testcase,vehicle.mass_kg,aux_loads.other_w,vehicle_name,"), "{text}");
}

#[test]
fn progress_counts_every_case_of_the_shard_once() {
    let grid = Grid::new(vec![1800.0, 1900.0, 2000.0], vec![0.0, 100.0, 200.0], common::highway(2.0, 1.0));
    let dir = tempfile::tempdir().unwrap();
    let opts = vehron_sweep::RunOptions {
        output: dir.path(),
        jobs: 2,
        shard: Shard { index: 1, count: 2 },
        identity: &common::identity("p"),
        sync: Default::default(),
        packages: vehron_sweep::Packages::None,
        timeseries: false,
    };
    let mut seen = Vec::new();
    let report = vehron_sweep::run(&grid, &opts, &common::native, &mut |done, of| seen.push((done, of))).unwrap();
    assert_eq!(seen, [(0, 4), (1, 4), (2, 4), (3, 4), (4, 4)]);
    assert_eq!((report.counts.shard, report.ran), (4, 4));
    // shard 1/2 holds the odd cases
    let text = std::fs::read_to_string(dir.path().join("results.csv")).unwrap();
    let idx: Vec<&str> = text.lines().skip(1).map(|l| l.split(',').nth(1).unwrap()).collect();
    assert_eq!(idx, ["1", "3", "5", "7"]);
}

#[test]
fn results_without_a_journal_are_not_overwritten() {
    let grid = Grid::new(vec![1800.0], vec![0.0], common::highway(2.0, 1.0));
    let dir = tempfile::tempdir().unwrap();
    common::run(&grid, dir.path(), &common::identity("j"), 1, Shard::ALL).unwrap();
    std::fs::remove_file(dir.path().join("journal.jsonl")).unwrap();
    let before = common::outputs(dir.path());
    let e = common::run(&grid, dir.path(), &common::identity("j"), 1, Shard::ALL).unwrap_err();
    assert!(e.message.contains("holds sweep results but no journal"), "{e}");
    assert!(common::outputs(dir.path()) == before);
}

#[test]
fn packages_hold_the_summary_the_row_was_made_from() {
    let grid = Grid::new(vec![1800.0, -2.0], vec![0.0, 600.0], common::highway(2.0, 1.0));
    let dir = tempfile::tempdir().unwrap();
    let id = common::identity("pkg");
    let opts = vehron_sweep::RunOptions { output: dir.path(), jobs: 2, shard: Shard::ALL, identity: &id, sync: Default::default(), packages: vehron_sweep::Packages::All, timeseries: true };
    let report = vehron_sweep::run(&grid, &opts, &common::native, &mut |_, _| {}).unwrap();
    assert_eq!((report.counts.ok, report.counts.failed), (2, 2));
    let mut names: Vec<String> = std::fs::read_dir(dir.path().join("cases")).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    assert_eq!(names, ["case_00000_001", "case_00001_001"], "one package per case that ran, none for the failed");
    let (header, rows) = read_csv(dir.path());
    let k = header.iter().position(|h| h == "energy_wh").unwrap();
    for (i, name) in names.iter().enumerate() {
        let pkg = dir.path().join("cases").join(name);
        let s: serde_json::Value = serde_json::from_slice(&std::fs::read(pkg.join("summary.json")).unwrap()).unwrap();
        assert_eq!(rows[i][k].parse::<f64>().unwrap(), s["energy_wh"].as_f64().unwrap());
        let ts = std::fs::read_to_string(pkg.join("timeseries.csv")).unwrap();
        assert_eq!(ts.lines().count() as u64, s["steps"].as_u64().unwrap() / s["record_stride"].as_u64().unwrap() + 1, "a header and a row per recorded step");
    }
    // the tables are those of a sweep without packages
    let plain = tempfile::tempdir().unwrap();
    common::run(&grid, plain.path(), &id, 1, Shard::ALL).unwrap();
    assert!(common::outputs(plain.path()) == common::outputs(dir.path()));
}

/// Native models, except that the battery of a car over 2 000 kg fails
/// on its 10th call: a case that loads and then fails while it runs.
struct FailingWhenHeavy;

struct Failing {
    inner: Box<dyn vehron_core::BatteryModel>,
    calls: u32,
}

impl vehron_core::BatteryModel for Failing {
    fn info(&self) -> &vehron_core::ModelInfo {
        self.inner.info()
    }
    fn initial(&self) -> vehron_core::BatteryOutput {
        self.inner.initial()
    }
    fn step(&mut self, input: &vehron_core::BatteryInput, channels: &mut [f64]) -> Result<vehron_core::BatteryOutput, vehron_core::SlotError> {
        self.calls += 1;
        if self.calls == 10 {
            return Err(vehron_core::SlotError::Guest("cell model diverged".into()));
        }
        self.inner.step(input, channels)
    }
}

impl vehron_engine::SlotFactory for FailingWhenHeavy {
    fn battery(&self, v: &vehron_config::VehicleConfig, setup: &vehron_core::BatterySetup) -> Result<Box<dyn vehron_core::BatteryModel>, vehron_core::slots::SlotLoadError> {
        let inner = NativeSlots.battery(v, setup)?;
        Ok(if v.body.mass_kg > 2000.0 { Box::new(Failing { inner, calls: 0 }) } else { inner })
    }
    fn hvac(&self, v: &vehron_config::VehicleConfig, setup: &vehron_core::HvacSetup, occupants: u32) -> Result<Box<dyn vehron_core::HvacModel>, vehron_core::slots::SlotLoadError> {
        NativeSlots.hvac(v, setup, occupants)
    }
}

#[test]
fn failed_cases_get_a_folder_to_rerun_them_from() {
    use vehron_engine::SlotFactory;
    let grid = Grid::new(vec![1800.0, 2100.0, -3.0], vec![0.0], common::highway(2.0, 1.0));
    let dir = tempfile::tempdir().unwrap();
    let id = common::identity("failed-pkgs");
    let opts = vehron_sweep::RunOptions { output: dir.path(), jobs: 2, shard: Shard::ALL, identity: &id, sync: Default::default(), packages: vehron_sweep::Packages::Failed, timeseries: false };
    let factory = || Box::new(FailingWhenHeavy) as Box<dyn SlotFactory>;
    let report = vehron_sweep::run(&grid, &opts, &factory, &mut |_, _| {}).unwrap();
    assert_eq!((report.counts.ok, report.counts.failed), (1, 2));
    // the case that ran and failed has a folder; the one that could not be built has none
    let names: Vec<String> = std::fs::read_dir(dir.path().join("cases")).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert_eq!(names, ["case_00001_001"]);
    let f = dir.path().join("cases/case_00001_001");
    let error = std::fs::read_to_string(f.join("error.txt")).unwrap();
    assert!(error.contains("cell model diverged") && error.contains("call 10"), "{error}");
    assert!(!f.join("summary.json").exists() && !f.join("manifest.json").exists(), "not a case package");
    // the resolved vehicle is the case's own, and loads as it was run
    let v = vehron_config::load_vehicle(&f.join("vehicle_resolved.yaml"), &vehron_config::Filesystem { packaged: None }).unwrap();
    assert_eq!(v.body.mass_kg, 2100.0);
    vehron_config::load_testcase(&f.join("testcase_resolved.yaml"), &vehron_config::Filesystem { packaged: None }).unwrap();
    // the row's error is the run's, whatever became of the folder
    let (header, rows) = read_csv(dir.path());
    let e = header.iter().position(|h| h == "error").unwrap();
    assert_eq!(rows[1][e].trim_end(), error.trim_end());
    // and the tables are those of a sweep that writes no folders
    let plain = tempfile::tempdir().unwrap();
    let opts = vehron_sweep::RunOptions { output: plain.path(), packages: vehron_sweep::Packages::None, ..opts };
    vehron_sweep::run(&grid, &opts, &factory, &mut |_, _| {}).unwrap();
    assert!(common::outputs(plain.path()) == common::outputs(dir.path()));
}
