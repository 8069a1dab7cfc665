//! What `sweep.json` records, and files read once per sweep.

use crate::{fixture, load};
use serde_json::json;
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::path::Path;
use vehron_config::{FileError, FileSource, Filesystem, Resolved};
use vehron_sweep::{CaseSource, Sweep, SweptValue};

#[test]
fn the_spec_is_recorded_normalised_with_its_count() {
    let s = load("grid.yaml").unwrap();
    assert_eq!(s.name(), "pack-and-climate");
    assert_eq!((s.outputs().packages, s.outputs().timeseries), (vehron_sweep::spec::Packages::Failed, false));
    assert_eq!(
        s.spec_json(),
        json!({
            "name": "pack-and-climate",
            "description": "",
            "vehicles": ["../../../resources/vehicles/case_a_compact_fastback_84kwh.yaml"],
            "testcases": ["../../../resources/testcases/wltc_class3b.yaml"],
            "parameters": [
                {"name": "battery.capacity_kwh", "file": "vehicle", "key": "battery.capacity_kwh", "values": [60.0, 70.0, 80.0], "count": 3},
                {"name": "environment.ambient_temp_c", "file": "testcase", "key": "environment.ambient_temp_c", "values": {"from": -10.0, "to": 35.0, "step": 5.0}, "count": 10},
            ],
            "combine": "grid",
            "outputs": {"packages": "failed", "timeseries": false},
            "cases": 30,
        })
    );
    assert!(s.warnings().is_empty(), "{:?}", s.warnings());
}

#[test]
fn every_input_is_listed_once_with_its_hash_and_size() {
    let s = load("grid.yaml").unwrap();
    let got: Vec<(String, String)> = s.inputs().iter().map(|i| (i.role.clone(), i.path.clone())).collect();
    let dir = "../../tests/fixtures/sweep";
    assert_eq!(
        got,
        [
            ("sweep".to_string(), format!("{dir}/grid.yaml")),
            ("vehicle".into(), format!("{dir}/../../../resources/vehicles/case_a_compact_fastback_84kwh.yaml")),
            ("testcase".into(), format!("{dir}/../../../resources/testcases/wltc_class3b.yaml")),
            ("drive_cycle".into(), format!("{dir}/../../../resources/testcases/../drive_cycles/wltc_class3b.csv")),
        ]
    );
    for i in s.inputs() {
        let bytes = std::fs::read(&i.path).unwrap();
        assert_eq!((i.sha256.as_str(), i.size_bytes), (vehron_signing::sha256_hex(&bytes).as_str(), bytes.len() as u64), "{}", i.path);
        assert_eq!(i.sha256.len(), 64);
    }
}

/// Counts how often each path reaches the file system.
struct Counting<'a> {
    inner: Filesystem<'a>,
    reads: RefCell<BTreeMap<String, u32>>,
}

impl FileSource for Counting<'_> {
    fn read(&self, base_dir: &Path, rel: &str, kind: &str) -> Result<(String, Vec<u8>), String> {
        self.resolve(base_dir, rel, kind).map(|r| (r.display, r.bytes)).map_err(|e| e.message)
    }

    fn resolve(&self, base_dir: &Path, rel: &str, kind: &str) -> Result<Resolved, FileError> {
        let name = Path::new(rel).file_name().unwrap().to_string_lossy().into_owned();
        *self.reads.borrow_mut().entry(name).or_default() += 1;
        self.inner.resolve(base_dir, rel, kind)
    }
}

#[test]
fn referenced_files_are_read_once_per_sweep_not_per_case() {
    let fs = Counting { inner: Filesystem { packaged: None }, reads: RefCell::new(BTreeMap::new()) };
    // Every one of the 30 cases loads the testcase again (it is swept).
    let s = Sweep::load(&fixture("grid.yaml"), &fs).unwrap();
    let reads = fs.reads.borrow().clone();
    let expected: BTreeMap<String, u32> = [("case_a_compact_fastback_84kwh.yaml", 1), ("wltc_class3b.yaml", 1), ("wltc_class3b.csv", 1)].map(|(k, n)| (k.to_string(), n)).into();
    assert_eq!(reads, expected);
    // Cases prepared after loading need no file system at all.
    drop(fs);
    assert_eq!(s.prepare(29).unwrap().testcase.cycle.as_ref().unwrap().time_s.len(), s.prepare(0).unwrap().testcase.cycle.unwrap().time_s.len());
}

fn packaged(kind: &str, rel: &str) -> Option<(&'static str, &'static [u8])> {
    let name = Path::new(rel).file_name()?.to_str()?;
    match (kind, name) {
        ("testcase", "wltc_class3b.yaml") => Some(("wltc_class3b.yaml", include_bytes!("../../../../resources/testcases/wltc_class3b.yaml"))),
        ("drive_cycle", "wltc_class3b.csv") => Some(("wltc_class3b.csv", include_bytes!("../../../../resources/drive_cycles/wltc_class3b.csv"))),
        _ => None,
    }
}

#[test]
fn a_packaged_testcase_is_named_without_a_folder() {
    let dir = std::env::temp_dir().join(format!("vehron-sweep-packaged-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let vehicle = std::fs::canonicalize("../../resources/vehicles/case_a_compact_fastback_84kwh.yaml").unwrap();
    let spec = format!("sweep:\n  name: packaged\n  vehicles: [\"{}\"]\n  testcases: [wltc_class3b]\n  parameters:\n    environment.ambient_temp_c: [-7, 23]\n", vehicle.display());
    std::fs::write(dir.join("s.yaml"), spec).unwrap();
    let s = Sweep::load(&dir.join("s.yaml"), &Filesystem { packaged: Some(&packaged) }).unwrap();
    let c = s.prepare(1).unwrap();
    assert_eq!((c.testcase_label.as_str(), c.testcase.environment.ambient_temp_c), ("wltc_class3b", 23.0));
    let paths: Vec<String> = s.inputs().into_iter().map(|i| i.path).skip(2).collect();
    assert_eq!(paths, ["packaged:wltc_class3b.yaml", "packaged:wltc_class3b.csv"]);
    assert!(s.warnings().is_empty(), "{:?}", s.warnings());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_swept_path_is_read_from_the_base_files_folder_and_once() {
    let fs = Counting { inner: Filesystem { packaged: None }, reads: RefCell::new(BTreeMap::new()) };
    let s = Sweep::load(&fixture("cycles.yaml"), &fs).unwrap();
    assert_eq!(fs.reads.borrow().get("udds.csv"), Some(&1));
    let names: Vec<String> = (0..2).map(|i| s.prepare(i).unwrap().testcase.cycle.unwrap().name).collect();
    assert_eq!(names, ["wltc_class3b", "udds"]);
    assert_eq!(s.prepare(1).unwrap().values[0], SweptValue::Text("../drive_cycles/udds.csv".into()));
    let roles: Vec<String> = s.inputs().into_iter().map(|i| i.role).collect();
    assert_eq!(roles, ["sweep", "vehicle", "testcase", "drive_cycle", "drive_cycle"]);
    // The loader's warning about a set key is the sweep file's, once.
    let warnings: Vec<String> = s.warnings().iter().map(|w| w.to_string()).collect();
    assert_eq!(warnings, ["warning: ../../tests/fixtures/sweep/cycles.yaml:8:21: sweep.parameters.battery.r1_ohm: only affects the ecm_2rc model; this battery is `rint` (in all 2 cases)"]);
}
