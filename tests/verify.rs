//! `vehron verify` and self-contained packages, through the real binary:
//! packages verify after being moved and checked from another folder,
//! their resolved files rerun with nothing outside them, and a changed,
//! missing or extra file, a swapped model, an edited result or another
//! program version each get their own exit code and a named cause.

use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs the binary in `dir` with a private cache and temp folder.
fn vehron(dir: &Path, tmp: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_vehron"))
        .args(args)
        .current_dir(dir)
        .stdin(std::process::Stdio::null())
        .env("XDG_CACHE_HOME", tmp.join("cache"))
        .env("TMPDIR", tmp.join("tmp"))
        .output()
        .expect("the binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A study folder a user might have: vehicles with every kind of file
/// reference (wasm models, a parameter table CSV, a DC charging curve, a
/// motor map) and a short testcase with its own drive cycle.
fn study(root: &Path) -> PathBuf {
    let s = root.join("study");
    for d in ["vehicles", "models", "testcases"] {
        std::fs::create_dir_all(s.join(d)).unwrap();
    }
    std::fs::create_dir_all(root.join("tmp")).unwrap();
    let res = repo().join("resources");
    for m in ["ecm_2rc_battery_v0_2.wasm", "traction_motor.wasm", "heat_pump_hvac_v0_2.wasm", "thermostat_go_hvac_v0_2.wasm"] {
        std::fs::copy(res.join("models").join(m), s.join("models").join(m)).unwrap();
    }
    for v in ["case_a_compact_fastback_84kwh.yaml", "case_a_r0_table.csv", "fastsim_tesla_model3_rwd.yaml", "fastsim_tesla_model3_rwd_motor_map.csv"] {
        std::fs::copy(res.join("vehicles").join(v), s.join("vehicles").join(v)).unwrap();
    }
    let wasm = std::fs::read_to_string(res.join("vehicles/case_a_wasm_tables_motor.yaml")).unwrap();
    assert!(!wasm.contains("\ncharging:"), "the fixture adds the charging section");
    std::fs::write(s.join("vehicles/wasm_tables_dc.yaml"), format!("{wasm}\ncharging:\n  dc_curve_file: dc_curve.csv\n")).unwrap();
    let fx = repo().join("tests/fixtures/verify");
    std::fs::copy(fx.join("dc_curve.csv"), s.join("vehicles/dc_curve.csv")).unwrap();
    for t in ["short_cycle.yaml", "short_cycle.csv"] {
        std::fs::copy(fx.join(t), s.join("testcases").join(t)).unwrap();
    }
    s
}

/// Runs `vehicle` (in study/vehicles) on the short testcase; the package.
fn package(root: &Path, vehicle: &str, out: &str) -> PathBuf {
    let o = vehron(root, root, &["run", &format!("study/vehicles/{vehicle}"), "study/testcases/short_cycle.yaml", "--output", out, "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    root.join(String::from_utf8(o.stdout).unwrap().trim())
}

fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().flatten() {
        if e.file_type().unwrap().is_dir() {
            copy_tree(&e.path(), &to.join(e.file_name()));
        } else {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

/// Every file's path and bytes under `dir`, hashed together.
fn tree_hash(dir: &Path) -> String {
    fn walk(d: &Path, base: &Path, h: &mut Sha256) {
        let mut entries: Vec<_> = std::fs::read_dir(d).unwrap().flatten().map(|e| e.path()).collect();
        entries.sort();
        for p in entries {
            h.update(p.strip_prefix(base).unwrap().to_string_lossy().as_bytes());
            if p.is_dir() {
                walk(&p, base, h);
            } else {
                h.update(std::fs::read(&p).unwrap());
            }
        }
    }
    let mut h = Sha256::new();
    walk(dir, dir, &mut h);
    format!("{:x}", h.finalize())
}

/// Re-hashes every listed file into manifest.json, as a forger would.
fn rehash(pkg: &Path) {
    let path = pkg.join("manifest.json");
    let mut m: serde_json::Value = serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    for f in m["files"].as_array_mut().unwrap() {
        let bytes = std::fs::read(pkg.join(f["path"].as_str().unwrap())).unwrap();
        f["size_bytes"] = bytes.len().into();
        f["sha256"] = format!("{:x}", Sha256::digest(&bytes)).into();
    }
    std::fs::write(&path, serde_json::to_vec_pretty(&m).unwrap()).unwrap();
}

fn edit_json(path: &Path, edit: impl FnOnce(&mut serde_json::Value)) {
    let mut v: serde_json::Value = serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap();
    edit(&mut v);
    std::fs::write(path, serde_json::to_vec_pretty(&v).unwrap()).unwrap();
}

fn verify(root: &Path, pkg: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["verify", pkg.to_str().unwrap()];
    args.extend_from_slice(extra);
    vehron(root, root, &args)
}

fn assert_no_temp_left(root: &Path) {
    let left: Vec<_> = std::fs::read_dir(root.join("tmp")).unwrap().flatten().map(|e| e.file_name()).collect();
    assert!(left.is_empty(), "verify left {left:?} in the temp folder");
}

#[test]
fn packages_of_every_reference_kind_verify_after_moving_and_their_resolved_files_rerun_anywhere() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path();
    study(root);
    let elsewhere = root.join("elsewhere");
    std::fs::create_dir_all(&elsewhere).unwrap();
    let cases = [
        ("case_a_compact_fastback_84kwh.yaml", &["drive_cycle_file: \"inputs/short_cycle.csv\""][..]),
        ("wasm_tables_dc.yaml", &["wasm_file: \"inputs/ecm_2rc_battery_v0_2.wasm\"", "wasm_file: \"inputs/traction_motor.wasm\"", "dc_curve_file: \"inputs/dc_curve.csv\""][..]),
        ("fastsim_tesla_model3_rwd.yaml", &["map_file: \"inputs/fastsim_tesla_model3_rwd_motor_map.csv\""][..]),
    ];
    for (n, (vehicle, lines)) in cases.into_iter().enumerate() {
        let made = package(root, vehicle, "out");
        let pkg = root.join(format!("moved{n}")).join(made.file_name().unwrap());
        std::fs::create_dir_all(pkg.parent().unwrap()).unwrap();
        std::fs::rename(&made, &pkg).unwrap();
        let resolved = std::fs::read_to_string(pkg.join("vehicle_resolved.yaml")).unwrap() + &std::fs::read_to_string(pkg.join("testcase_resolved.yaml")).unwrap();
        for line in lines {
            assert!(resolved.contains(line), "{vehicle}: no `{line}` in the resolved files:\n{resolved}");
        }
        assert!(!resolved.contains("../"), "{vehicle}: a resolved file points outside the package");
        let before = tree_hash(&pkg);
        let o = vehron(&elsewhere, root, &["verify", pkg.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(0), "{vehicle}: {}", stderr(&o));
        let text = stderr(&o);
        assert!(text.contains("verified by  vehron ") && text.contains("summary      identical") && text.contains("timeseries   identical (900 rows)"), "{text}");
        assert_eq!(tree_hash(&pkg), before, "verify wrote into the package");
        assert_no_temp_left(root);
        // The resolved pair alone, from another folder, gives the same time series.
        let rr = elsewhere.join("rerun");
        let o =
            vehron(&elsewhere, root, &["run", pkg.join("vehicle_resolved.yaml").to_str().unwrap(), pkg.join("testcase_resolved.yaml").to_str().unwrap(), "--output", rr.to_str().unwrap(), "--quiet"]);
        assert!(o.status.success(), "{vehicle}: {}", stderr(&o));
        let again = PathBuf::from(String::from_utf8(o.stdout).unwrap().trim());
        assert!(std::fs::read(again.join("timeseries.csv")).unwrap() == std::fs::read(pkg.join("timeseries.csv")).unwrap(), "{vehicle}: the resolved files ran differently");
        std::fs::remove_dir_all(&rr).unwrap();
    }
}

#[test]
fn a_wasm_package_verifies_with_and_without_the_compiled_code_cache_and_as_json() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path();
    study(root);
    let pkg = package(root, "wasm_tables_dc.yaml", "out");
    for extra in [&["--no-cache"][..], &["--json"][..]] {
        let o = verify(root, &pkg, extra);
        assert_eq!(o.status.code(), Some(0), "{extra:?}: {}", stderr(&o));
    }
    let o = verify(root, &pkg, &["--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("--json prints one JSON object");
    assert_eq!((v["exit_code"].as_u64(), v["summary"]["identical"].as_bool(), v["timeseries"]["identical"].as_bool()), (Some(0), Some(true), Some(true)), "{v:#}");
    assert_eq!(v["written_by"], v["verified_by"]);
    assert_no_temp_left(root);
}

#[test]
fn a_changed_byte_a_missing_file_and_an_unlisted_file_are_each_named_with_exit_4() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path();
    study(root);
    let good = package(root, "case_a_compact_fastback_84kwh.yaml", "out");
    let fresh = |name: &str| {
        let p = root.join(name);
        copy_tree(&good, &p);
        p
    };
    let changed = fresh("changed");
    let mut csv = std::fs::read(changed.join("timeseries.csv")).unwrap();
    let at = csv.len() / 2;
    csv[at] = if csv[at] == b'1' { b'2' } else { b'1' };
    std::fs::write(changed.join("timeseries.csv"), csv).unwrap();
    let missing = fresh("missing");
    std::fs::remove_file(missing.join("inputs/short_cycle.csv")).unwrap();
    let extra = fresh("extra");
    std::fs::write(extra.join("plots/notes.txt"), "added later").unwrap();
    for (pkg, line) in [(&changed, "changed   timeseries.csv: sha256 "), (&missing, "missing   inputs/short_cycle.csv"), (&extra, "unlisted  plots/notes.txt")] {
        let o = verify(root, pkg, &[]);
        assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
        assert!(stderr(&o).contains(line) && stderr(&o).contains("does not match its manifest"), "{line}: {}", stderr(&o));
    }
    // All three at once: every one is named, not just the first.
    std::fs::remove_file(changed.join("inputs/short_cycle.csv")).unwrap();
    std::fs::write(changed.join("plots/notes.txt"), "x").unwrap();
    let o = verify(root, &changed, &[]);
    assert_eq!(o.status.code(), Some(4));
    assert!(stderr(&o).contains("1 changed, 1 missing, 1 unlisted"), "{}", stderr(&o));
    let o = verify(root, &root.join("study"), &[]);
    assert_eq!(o.status.code(), Some(2), "a folder that is no package is bad input: {}", stderr(&o));
    assert!(stderr(&o).contains("is not a case package"), "{}", stderr(&o));
}

#[test]
fn a_swapped_model_and_an_edited_summary_rerun_differently_with_exit_5() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path();
    study(root);
    let pkg = package(root, "wasm_tables_dc.yaml", "out");
    let swapped = root.join("swapped");
    copy_tree(&pkg, &swapped);
    std::fs::copy(root.join("study/models/thermostat_go_hvac_v0_2.wasm"), swapped.join("inputs/heat_pump_hvac_v0_2.wasm")).unwrap();
    rehash(&swapped);
    let o = verify(root, &swapped, &[]);
    assert_eq!(o.status.code(), Some(5), "{}", stderr(&o));
    let text = stderr(&o);
    assert!(text.contains("summary      differs in ") && text.contains("; first: ") && text.contains(" rerun"), "{text}");
    assert!(text.contains("timeseries   differs: ") && text.contains("first: row "), "{text}");
    assert!(text.contains("the rerun differs from the package"), "{text}");

    let edited = root.join("edited");
    copy_tree(&pkg, &edited);
    edit_json(&edited.join("summary.json"), |s| s["energy_breakdown_wh"]["aero_wh"] = serde_json::json!(1234.5));
    rehash(&edited);
    let o = verify(root, &edited, &[]);
    assert_eq!(o.status.code(), Some(5), "{}", stderr(&o));
    assert!(stderr(&o).contains("summary      differs in 1 key(s); first: energy_breakdown_wh.aero_wh: 1234.5 in the package, "), "{}", stderr(&o));
    assert!(stderr(&o).contains("timeseries   identical"), "{}", stderr(&o));
    assert_no_temp_left(root);
}

#[test]
fn a_package_of_another_version_or_from_before_format_versions_gets_a_field_report_with_exit_6() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path();
    study(root);
    let pkg = package(root, "case_a_compact_fastback_84kwh.yaml", "out");
    let older = root.join("older");
    copy_tree(&pkg, &older);
    edit_json(&older.join("manifest.json"), |m| m["program_version"] = "0.0.9".into());
    edit_json(&older.join("summary.json"), |s| s["program_version"] = "0.0.9".into());
    rehash(&older);
    let o = verify(root, &older, &[]);
    assert_eq!(o.status.code(), Some(6), "{}", stderr(&o));
    let text = stderr(&o);
    assert!(text.contains("written by   vehron 0.0.9, package format 1"), "{text}");
    assert!(text.contains("  program_version: \"0.0.9\" in the package, \"0.1.0\" rerun"), "{text}");
    assert!(text.contains("  v_kmh: matches") && text.contains("  soc: matches"), "every column is reported: {text}");

    // Format 0: no format keys, no record of the inputs in the manifest.
    let v0 = root.join("v0");
    copy_tree(&pkg, &v0);
    edit_json(&v0.join("manifest.json"), |m| {
        let m = m.as_object_mut().unwrap();
        for k in ["format_version", "formats", "inputs"] {
            m.remove(k);
        }
    });
    edit_json(&v0.join("summary.json"), |s| {
        s.as_object_mut().unwrap().remove("format_version");
    });
    rehash(&v0);
    let o = verify(root, &v0, &["--json"]);
    assert_eq!(o.status.code(), Some(6), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["written_by"]["format_version"], 0, "{v:#}");
    let diffs: Vec<&str> = v["summary"]["differences"].as_array().unwrap().iter().map(|d| d["path"].as_str().unwrap()).collect();
    assert_eq!(diffs, ["format_version"], "only the new key differs: {v:#}");
    assert_eq!(v["timeseries"]["identical"], true);
    assert_no_temp_left(root);
}

#[cfg(unix)]
#[test]
fn an_interrupted_verify_removes_its_rerun_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path();
    std::fs::create_dir_all(root.join("tmp")).unwrap();
    // A longer run (MIDC, 11 800 rows), so the signal lands mid-rerun.
    let o = vehron(root, root, &["run-example", "case_d_city_hatchback_52kwh", "midc", "--output", "out", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let pkg = root.join(String::from_utf8(o.stdout).unwrap().trim());
    let child = Command::new(env!("CARGO_BIN_EXE_vehron"))
        .args(["verify", pkg.to_str().unwrap()])
        .env("XDG_CACHE_HOME", root.join("cache"))
        .env("TMPDIR", root.join("tmp"))
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until the rerun folder exists, then interrupt.
    let started = std::time::Instant::now();
    while std::fs::read_dir(root.join("tmp")).unwrap().next().is_none() {
        assert!(started.elapsed().as_secs() < 60, "no rerun folder appeared");
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let kill = Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(kill.success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130), "{}", stderr(&out));
    assert!(stderr(&out).contains("interrupted: the rerun folder was removed"), "{}", stderr(&out));
    assert_no_temp_left(root);
}
