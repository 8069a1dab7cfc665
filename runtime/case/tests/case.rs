mod common;

use sha2::{Digest, Sha256};
use std::path::Path;
use vehron_case::{case_name, summary_json, write_case, write_timeseries, CaseInputs, WriteOptions};

/// VEHRON 0.2.2's columns, in its order: the compatibility contract the
/// declared columns must keep (a fixture, not a second declaration).
const VEHRON_0_2_2_COLUMNS: [&str; 49] = [
    "t",
    "step_count",
    "v_ms",
    "v_kmh",
    "a_ms2",
    "distance_m",
    "distance_km",
    "grade_rad",
    "throttle",
    "brake",
    "target_v_ms",
    "target_v_kmh",
    "soc",
    "v_batt_v",
    "i_batt_a",
    "p_batt_w",
    "motor_torque_nm",
    "motor_speed_rads",
    "motor_efficiency",
    "engine_speed_rads",
    "fuel_flow_kgs",
    "fuel_consumed_kg",
    "fc_power_w",
    "h2_consumed_kg",
    "t_batt_k",
    "t_batt_c",
    "t_motor_k",
    "t_motor_c",
    "t_coolant_k",
    "t_coolant_c",
    "t_cabin_k",
    "t_cabin_c",
    "t_ambient_k",
    "t_ambient_c",
    "p_drive_w",
    "p_regen_w",
    "p_hvac_w",
    "p_aux_w",
    "p_thermal_mgmt_w",
    "p_external_charge_w",
    "charger_input_power_w",
    "is_plugged_in",
    "charger_mode",
    "charge_state",
    "e_drive_wh",
    "e_regen_wh",
    "e_hvac_wh",
    "e_aux_wh",
    "total_energy_wh",
];

fn opts() -> WriteOptions {
    WriteOptions { created: Some("2026-01-01T00:00:00Z".into()), no_plots: false }
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn timeseries_header_and_rows() {
    let (v, t) = common::load("Cruise 90", 60.0, 0.1);
    let run = common::simulate(&v, &t);
    let mut out = Vec::new();
    write_timeseries(&run, &mut out).unwrap();
    let text = String::from_utf8(out).unwrap();
    assert!(!text.contains('\r'));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(&header[..49], &VEHRON_0_2_2_COLUMNS[..]);
    assert_eq!(vehron_case::columns::VEHRON_COLUMN_COUNT, 49);
    assert_eq!(header[49], "wheel_power_w");
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), run.rows.len());
    assert_eq!(run.rows.len() as u64, run.steps);
    let first: Vec<&str> = rows[0].split(',').collect();
    assert_eq!(first.len(), header.len());
    assert_eq!(first[0], "0.1");
    assert_eq!(first[1], "1");
    assert_eq!(first[19], "0.0"); // engine_speed_rads placeholder
    assert!(first[41] == "False" || first[41] == "True");
    let last: Vec<&str> = rows.last().unwrap().split(',').collect();
    assert_eq!(last[1], run.steps.to_string());
    // t_cabin_c = t_cabin_k - 273.15
    let k: f64 = last[30].parse().unwrap();
    let c: f64 = last[31].parse().unwrap();
    assert!((k - 273.15 - c).abs() < 1e-9);
    // values round-trip exactly
    let soc: f64 = last[12].parse().unwrap();
    assert_eq!(soc, run.rows.last().unwrap().bus.soc);
}

#[test]
fn summary_keys_in_order() {
    let (v, t) = common::load("Cruise 90", 60.0, 0.1);
    let run = common::simulate(&v, &t);
    let inputs = CaseInputs { vehicle: &v, testcase: &t, program_version: "0.1.0-test" };
    let s = summary_json(&inputs, &run);
    let keys: Vec<&str> = s.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    let vehron = [
        "vehicle_name",
        "testcase_name",
        "route_mode",
        "route_distance_km_target",
        "steps",
        "sim_time_s",
        "distance_km",
        "soc_initial",
        "soc_final",
        "soc_drop",
        "energy_wh",
        "regen_wh",
        "charge_steps",
        "idle_time_s",
        "ambient_temp_c",
        "battery_temp_c",
        "motor_temp_c",
        "coolant_temp_c",
        "cabin_temp_c",
    ];
    assert_eq!(&keys[..19], &vehron[..]);
    for k in ["kwh_per_100km", "stop_reason", "energy_breakdown_wh", "balance", "trace_shortfall", "models", "inputs", "program_version", "dt_s", "warnings"] {
        assert!(keys.contains(&k), "missing {k}");
    }
    assert_eq!(s["steps"], 600);
    assert_eq!(s["vehicle_name"], "Test Hatch");
    let net = s["energy_breakdown_wh"]["net"].as_f64().unwrap();
    assert_eq!(net, s["energy_wh"].as_f64().unwrap());
    assert!(net > 0.0);
    assert_eq!(s["inputs"].as_array().unwrap().len(), 2);
    assert!((s["ambient_temp_c"].as_f64().unwrap() - 5.0).abs() < 1e-9);
    assert!(s["balance"]["road_load_rel_residual"].as_f64().unwrap() < 1e-6);
}

#[test]
fn case_name_slug() {
    let (v, t) = common::load("Flat highway 100 km/h", 1.0, 0.1);
    let inputs = CaseInputs { vehicle: &v, testcase: &t, program_version: "x" };
    assert_eq!(case_name(&inputs), "case_bev_compact_car_flat_highway_100_km_h");
}

#[test]
fn package_is_deterministic_and_never_overwrites() {
    let (v, t) = common::load("Cruise 90", 120.0, 0.1);
    let run = common::simulate(&v, &t);
    let inputs = CaseInputs { vehicle: &v, testcase: &t, program_version: "0.1.0-test" };
    let parent = tempfile::tempdir().unwrap();
    let a = write_case(parent.path(), &inputs, &run, &opts()).unwrap();
    let b = write_case(parent.path(), &inputs, &run, &opts()).unwrap();
    assert_ne!(a, b);
    assert!(a.file_name().unwrap().to_str().unwrap().ends_with("_001"));
    assert!(b.file_name().unwrap().to_str().unwrap().ends_with("_002"));
    for f in [
        "summary.json",
        "timeseries.csv",
        "README.md",
        "vehicle.yaml",
        "testcase.yaml",
        "vehicle_resolved.yaml",
        "testcase_resolved.yaml",
        "plots/motion.svg",
        "plots/soc.svg",
        "plots/power.svg",
        "plots/temperatures.svg",
        "plots/energy_budget.svg",
        "manifest.json",
    ] {
        assert_eq!(read(&a.join(f)), read(&b.join(f)), "{f} differs between two writes");
    }
    for p in ["motion", "soc", "power", "temperatures", "energy_budget"] {
        let png = read(&a.join(format!("plots/{p}.png")));
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    }
    assert_eq!(read(&a.join("vehicle.yaml")), common::VEHICLE.as_bytes());
    // no temporary folders left
    let names: Vec<String> = std::fs::read_dir(parent.path()).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert_eq!(names.len(), 2, "{names:?}");
    assert!(names.iter().all(|n| !n.starts_with('.')));
    // summary: 2-space indent, no trailing newline
    let s = String::from_utf8(read(&a.join("summary.json"))).unwrap();
    assert!(s.starts_with("{\n  \"vehicle_name\": \"Test Hatch\","));
    assert!(!s.ends_with('\n'));
}

#[test]
fn manifest_hashes_match() {
    let (v, t) = common::load("Cruise 90", 30.0, 0.1);
    let run = common::simulate(&v, &t);
    let inputs = CaseInputs { vehicle: &v, testcase: &t, program_version: "0.1.0-test" };
    let parent = tempfile::tempdir().unwrap();
    let dir = write_case(parent.path(), &inputs, &run, &opts()).unwrap();
    let m: serde_json::Value = serde_json::from_slice(&read(&dir.join("manifest.json"))).unwrap();
    assert_eq!(m["created"], "2026-01-01T00:00:00Z");
    let files = m["files"].as_array().unwrap();
    // every file except the manifest is listed, and nothing else
    let mut on_disk = Vec::new();
    fn walk(root: &Path, d: &Path, out: &mut Vec<String>) {
        for e in std::fs::read_dir(d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                out.push(p.strip_prefix(root).unwrap().to_string_lossy().replace('\\', "/"));
            }
        }
    }
    walk(&dir, &dir, &mut on_disk);
    on_disk.retain(|p| p != "manifest.json");
    on_disk.sort();
    let listed: Vec<String> = files.iter().map(|f| f["path"].as_str().unwrap().to_string()).collect();
    assert_eq!(listed, on_disk);
    for f in files {
        let bytes = read(&dir.join(f["path"].as_str().unwrap()));
        assert_eq!(f["size_bytes"].as_u64().unwrap(), bytes.len() as u64);
        let hex: String = Sha256::digest(&bytes).iter().map(|b| format!("{b:02x}")).collect();
        assert_eq!(f["sha256"].as_str().unwrap(), hex);
    }
    // no wall-clock time outside the manifest
    let summary = String::from_utf8(read(&dir.join("summary.json"))).unwrap();
    assert!(!summary.contains("2026-01-01"));
}

#[test]
fn unwritable_parent_gives_error_and_leaves_nothing() {
    let (v, t) = common::load("Cruise 90", 5.0, 0.1);
    let run = common::simulate(&v, &t);
    let inputs = CaseInputs { vehicle: &v, testcase: &t, program_version: "0.1.0-test" };
    let tmp = tempfile::tempdir().unwrap();
    // a parent that is a file cannot hold folders (works even as root)
    let file = tmp.path().join("not_a_folder");
    std::fs::write(&file, b"x").unwrap();
    let err = write_case(&file, &inputs, &run, &opts()).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("not_a_folder"), "{msg}");
    let names: Vec<_> = std::fs::read_dir(tmp.path()).unwrap().collect();
    assert_eq!(names.len(), 1);

    // read-only folder (only meaningful when not root)
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let ro = tmp.path().join("ro");
        std::fs::create_dir(&ro).unwrap();
        std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o555)).unwrap();
        let probe = ro.join("probe");
        let is_root = std::fs::create_dir(&probe).is_ok();
        if !is_root {
            let err = write_case(&ro, &inputs, &run, &opts()).unwrap_err();
            assert!(err.to_string().contains("permission denied"), "{err}");
            assert_eq!(std::fs::read_dir(&ro).unwrap().count(), 0);
        }
        std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
}

#[test]
fn concurrent_writes_get_distinct_folders() {
    let (v, t) = common::load("Cruise 90", 5.0, 0.1);
    let run = common::simulate(&v, &t);
    let inputs = CaseInputs { vehicle: &v, testcase: &t, program_version: "0.1.0-test" };
    let parent = tempfile::tempdir().unwrap();
    let o = WriteOptions { created: None, no_plots: true };
    let dirs: Vec<_> = std::thread::scope(|s| {
        let hs: Vec<_> = (0..6).map(|_| s.spawn(|| write_case(parent.path(), &inputs, &run, &o).unwrap())).collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let mut names: Vec<_> = dirs.iter().map(|d| d.file_name().unwrap().to_owned()).collect();
    names.sort();
    names.dedup();
    assert_eq!(names.len(), 6);
    for d in &dirs {
        assert!(d.join("manifest.json").is_file());
    }
    assert_eq!(std::fs::read_dir(parent.path()).unwrap().count(), 6);
}

#[test]
fn a_guest_s_captured_output_is_kept_in_the_package() {
    let (v, t) = common::load("Cruise 90", 10.0, 0.1);
    let mut run = common::simulate(&v, &t);
    run.modules[0].output = Some("--- stderr ---\ncell balancing active\n".into());
    let tmp = tempfile::tempdir().unwrap();
    let inputs = CaseInputs { vehicle: &v, testcase: &t, program_version: "test" };
    let dir = write_case(tmp.path(), &inputs, &run, &WriteOptions { no_plots: true, ..Default::default() }).unwrap();
    assert_eq!(std::fs::read_to_string(dir.join("models/battery_output.txt")).unwrap(), "--- stderr ---\ncell balancing active\n");
    assert!(std::fs::read_to_string(dir.join("manifest.json")).unwrap().contains("models/battery_output.txt"));
}

#[test]
fn partial_folders_of_dead_runs_are_swept_and_others_kept() {
    let (v, t) = common::load("Cruise 90", 5.0, 0.1);
    let run = common::simulate(&v, &t);
    let tmp = tempfile::tempdir().unwrap();
    // Ours, abandoned: our marker naming this folder's run id, unlocked.
    let stale = tmp.path().join(".case_bev_car_x.partial-18f-4194304-0");
    std::fs::create_dir_all(stale.join("plots")).unwrap();
    std::fs::write(stale.join(".vehron-partial"), "vehron-rs partial case package\nprogram: vehron 0.1.0\nrun: 18f-4194304-0\n").unwrap();
    // Not ours: the old pid-named form, without a marker.
    let foreign = tmp.path().join(".case_bev_car_x.partial-4194304");
    std::fs::create_dir_all(&foreign).unwrap();
    let inputs = CaseInputs { vehicle: &v, testcase: &t, program_version: "test" };
    write_case(tmp.path(), &inputs, &run, &WriteOptions { no_plots: true, ..Default::default() }).unwrap();
    assert!(!stale.exists());
    assert!(foreign.exists());
}

/// The header, the README's column list and energy budget and the
/// summary's energy keys are the declared tables, each entry once.
#[test]
fn outputs_come_from_the_declared_tables() {
    use vehron_case::energy_terms::{by_section, Section};
    use vehron_case::{COLUMNS, ENERGY_TERMS};
    let (v, t) = common::load("Cruise 90", 30.0, 0.1);
    let run = common::simulate(&v, &t);
    let inputs = CaseInputs { vehicle: &v, testcase: &t, program_version: "0.1.0-test" };

    let header = vehron_case::timeseries::header(&run);
    let names: Vec<&str> = COLUMNS.iter().map(|c| c.name).collect();
    assert_eq!(&header[..names.len()], &names[..]);
    for (i, c) in COLUMNS.iter().enumerate() {
        assert!(!c.unit.is_empty(), "{}: a unit, or 1", c.name);
        assert_eq!(header.iter().filter(|h| **h == c.name).count(), 1, "{} once in the header", c.name);
        assert!(COLUMNS[..i].iter().all(|d| d.name != c.name));
    }

    let readme = vehron_case::readme::readme(&inputs, &run, false);
    let rows = |heading: &str| -> Vec<String> {
        let start = readme.find(heading).expect("a README section") + heading.len();
        let lines = readme[start..].lines().take_while(|l| !l.starts_with("## "));
        lines.filter(|l| l.starts_with("| ") && !l.starts_with("|---")).skip(1).map(|l| l[2..].split(" | ").next().unwrap_or("").trim_matches('`').to_string()).collect()
    };
    assert_eq!(rows("## Columns of `timeseries.csv`"), header);
    let labels: Vec<String> = by_section().iter().map(|t| if t.section == Section::Total { format!("**{}** ({})", t.label, t.about) } else { t.label.to_string() }).collect();
    assert_eq!(rows("## Energy budget"), labels);
    assert_eq!(labels.len(), ENERGY_TERMS.len());

    let s = summary_json(&inputs, &run);
    let keys: Vec<&str> = s["energy_breakdown_wh"].as_object().unwrap().keys().map(|k| k.as_str()).collect();
    assert_eq!(keys, ENERGY_TERMS.iter().map(|t| t.key).collect::<Vec<_>>());
}
