//! `vehron sweep` through the binary: a packaged vehicle against two
//! packaged testcases over a 3 × 2 grid; the tables do not depend on the
//! thread count; four shards merged equal the one-machine run byte for
//! byte; a rerun on a finished folder runs nothing and changes nothing;
//! a hostile sweep file is refused, located, before any case runs.

use std::path::Path;
use std::process::{Command, Output};

const SPEC: &str = "sweep:
  name: mass-and-adas
  vehicles: [case_d_city_hatchback_52kwh]
  testcases: [midc, flat_highway_100kmh_25km]
  parameters:
    vehicle.mass_kg: [1400, 1600, 1800]
    aux_loads.adas_w: {from: 0, to: 300, step: 300}
";

fn vehron(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_vehron")).args(args).current_dir(dir).env("XDG_CACHE_HOME", dir.join("cache")).output().unwrap()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// The cells of one CSV line (quoted cells may hold commas; the tables
/// quote only text cells, which hold no quotes here).
fn cells(line: &str) -> Vec<String> {
    let (mut out, mut cell, mut quoted) = (Vec::new(), String::new(), false);
    for c in line.chars() {
        match c {
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut cell)),
            _ => cell.push(c),
        }
    }
    out.push(cell);
    out
}

fn tables(dir: &Path) -> Vec<Vec<u8>> {
    ["results.csv", "results.parquet", "sweep.json"].iter().map(|f| std::fs::read(dir.join(f)).unwrap_or_else(|e| panic!("{}/{f}: {e}", dir.display()))).collect()
}

#[test]
fn a_sweep_runs_shards_merge_and_threads_do_not_matter() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("study.yaml"), SPEC).unwrap();
    let o = vehron(d, &["sweep", "study.yaml", "--output", "one", "--jobs", "1", "-q"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert_eq!(text(&o.stdout).trim(), "one");
    let csv = std::fs::read_to_string(d.join("one/results.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows.len(), 1 + 12, "a header and 1 vehicle × 2 testcases × 3 × 2 cases");
    let header = cells(rows[0]);
    for col in ["case_id", "vehicle.mass_kg", "aux_loads.adas_w", "energy_wh", "kwh_per_100km", "energy_breakdown_wh.aero", "status", "error"] {
        assert!(header.iter().any(|h| h == col), "no column {col}: {header:?}");
    }
    let at = |row: &str, col: &str| cells(row)[header.iter().position(|h| h == col).unwrap()].clone();
    assert!(rows[1..].iter().all(|r| at(r, "status") == "ok"), "{csv}");
    // Heavier cars use more energy on the same cycle and aux load.
    let energy = |i: usize| at(rows[1 + i], "energy_wh").parse::<f64>().unwrap();
    assert!(energy(0) < energy(2) && energy(2) < energy(4), "mass 1400 < 1600 < 1800 at adas 0 W on MIDC");
    assert!(energy(0) < energy(1), "300 W more ADAS load costs energy");

    let o = vehron(d, &["sweep", "study.yaml", "--output", "two", "--jobs", "2", "-q"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert_eq!(tables(&d.join("one")), tables(&d.join("two")), "1 and 2 threads give the same bytes");

    let mut shards = Vec::new();
    for i in 0..4 {
        let out = format!("s{i}");
        let o = vehron(d, &["sweep", "study.yaml", "--output", &out, "--shard", &format!("{i}/4"), "-q"]);
        assert!(o.status.success(), "{}", text(&o.stderr));
        shards.push(out);
    }
    let mut args = vec!["sweep", "merge"];
    args.extend(shards.iter().rev().map(String::as_str));
    args.extend(["--output", "merged", "-q"]);
    let o = vehron(d, &args);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let (one, merged) = (tables(&d.join("one")), tables(&d.join("merged")));
    assert_eq!(one[0], merged[0], "merged results.csv");
    assert_eq!(one[1], merged[1], "merged results.parquet");

    let before = tables(&d.join("one"));
    let o = vehron(d, &["sweep", "study.yaml", "--output", "one"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(text(&o.stderr).contains("(12 already in the journal)"), "{}", text(&o.stderr));
    assert_eq!(tables(&d.join("one")), before, "a finished sweep rerun changes nothing");

    // A merge missing a shard is refused.
    let o = vehron(d, &["sweep", "merge", "s0", "s1", "s2", "--output", "partial"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
}

#[test]
fn a_hostile_sweep_file_is_refused_before_any_case_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    for (spec, want) in [
        (SPEC.replace("vehicle.mass_kg: [1400, 1600, 1800]", "vehicle.mass_kg: [1400, heavy]"), "study.yaml:6:"),
        (SPEC.replace("vehicle.mass_kg", "vehicle.mass_kgs"), "did you mean `vehicle.mass_kg`"),
        (SPEC.replace("[1400, 1600, 1800]", "[]"), "study.yaml:6:"),
        (SPEC.replace("{from: 0, to: 300, step: 300}", "{from: 0, to: 300, step: 0}"), "study.yaml:7:"),
    ] {
        std::fs::write(d.join("study.yaml"), &spec).unwrap();
        let o = vehron(d, &["sweep", "study.yaml", "--output", "out"]);
        assert_eq!(o.status.code(), Some(2), "{spec}\n{}", text(&o.stderr));
        assert!(text(&o.stderr).contains(want), "{spec}\nwanted {want:?} in:\n{}", text(&o.stderr));
        assert!(!d.join("out").exists(), "nothing is written for a refused sweep");
    }
}
