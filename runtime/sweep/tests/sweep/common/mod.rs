//! A small case source for the tests: the packaged case A vehicle with
//! its mass and one aux load varied by text substitution, against a
//! testcase made short so a debug build runs hundreds of cases quickly.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::time::Duration;
use vehron_config::{parse_testcase, parse_vehicle, Filesystem, TestcaseConfig};
use vehron_sweep::{CaseSource, InputRecord, PreparedCase, RunOptions, RunReport, Shard, SweepIdentity, SweptValue, SyncPolicy};

pub fn resources() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../resources")
}

const FS: Filesystem<'static> = Filesystem { packaged: None };
const VEHICLE: &str = "vehicles/case_a_compact_fastback_84kwh.yaml";

/// The flat highway testcase cut to `km` at a step of `dt_s`.
pub fn highway(km: f64, dt_s: f64) -> TestcaseConfig {
    let text = std::fs::read_to_string(resources().join("testcases/flat_highway_100kmh_25km.yaml")).unwrap();
    let text = text.replace("distance_km: 25.0", &format!("distance_km: {km:?}")).replace("dt_s: 0.1", &format!("dt_s: {dt_s:?}"));
    parse_testcase(text.as_bytes(), "flat_highway.yaml", &resources().join("testcases"), &FS).unwrap()
}

/// WLTC class 3b at a step of `dt_s`.
pub fn wltc(dt_s: f64) -> TestcaseConfig {
    let text = std::fs::read_to_string(resources().join("testcases/wltc_class3b.yaml")).unwrap();
    let text = text.replace("dt_s: 0.1", &format!("dt_s: {dt_s:?}"));
    parse_testcase(text.as_bytes(), "wltc_class3b.yaml", &resources().join("testcases"), &FS).unwrap()
}

/// `vehicle.mass_kg` × `aux_loads.other_w`, mass varying slowest.
pub struct Grid {
    vehicle: String,
    testcase: TestcaseConfig,
    masses_kg: Vec<f64>,
    aux_w: Vec<f64>,
    names: Vec<String>,
    /// Slows every case down (the kill test needs a sweep to outlast it).
    pub delay: Duration,
}

impl Grid {
    pub fn new(masses_kg: Vec<f64>, aux_w: Vec<f64>, testcase: TestcaseConfig) -> Grid {
        let vehicle = std::fs::read_to_string(resources().join(VEHICLE)).unwrap();
        Grid { vehicle, testcase, masses_kg, aux_w, names: vec!["vehicle.mass_kg".into(), "aux_loads.other_w".into()], delay: Duration::ZERO }
    }

    pub fn values(&self, index: u64) -> (f64, f64) {
        let n = self.aux_w.len() as u64;
        (self.masses_kg[(index / n) as usize], self.aux_w[(index % n) as usize])
    }

    pub fn vehicle_text(&self, index: u64) -> String {
        let (m, a) = self.values(index);
        self.vehicle.replace("mass_kg: 1925.0", &format!("mass_kg: {m:?}")).replace("other_w: 0.0", &format!("other_w: {a:?}"))
    }
}

impl CaseSource for Grid {
    fn len(&self) -> u64 {
        (self.masses_kg.len() * self.aux_w.len()) as u64
    }

    fn parameter_names(&self) -> &[String] {
        &self.names
    }

    fn prepare(&self, index: u64) -> Result<PreparedCase, String> {
        std::thread::sleep(self.delay);
        let (m, a) = self.values(index);
        let vehicle = parse_vehicle(self.vehicle_text(index).as_bytes(), "case_a.yaml", &resources().join("vehicles"), &FS).map_err(|e| e.to_string())?;
        Ok(PreparedCase {
            index,
            id: format!("case-{index:05}"),
            vehicle_label: VEHICLE.into(),
            testcase_label: "highway".into(),
            values: vec![SweptValue::Number(m), SweptValue::Number(a)],
            vehicle,
            testcase: self.testcase.clone(),
        })
    }
}

pub fn identity(tag: &str) -> SweepIdentity {
    SweepIdentity {
        spec: serde_json::json!({"sweep": {"name": tag}}),
        inputs: vec![InputRecord { role: "vehicle".into(), path: VEHICLE.into(), sha256: "00".repeat(32), size_bytes: 1 }],
        program_version: "0.1.0".into(),
    }
}

pub fn native() -> Box<dyn vehron_engine::SlotFactory> {
    Box::new(vehron_engine::NativeSlots)
}

pub fn run(source: &dyn CaseSource, dir: &Path, id: &SweepIdentity, jobs: usize, shard: Shard) -> Result<RunReport, vehron_sweep::SweepError> {
    let opts = RunOptions { output: dir, jobs, shard, identity: id, sync: SyncPolicy::default(), packages: vehron_sweep::Packages::None, timeseries: false };
    vehron_sweep::run(source, &opts, &native, &mut |_, _| {})
}

/// The three outputs whose bytes must match between runs.
pub fn outputs(dir: &Path) -> [Vec<u8>; 3] {
    ["results.csv", "results.parquet", "sweep.json"].map(|f| std::fs::read(dir.join(f)).unwrap_or_else(|e| panic!("{}: {e}", dir.join(f).display())))
}
