//! Whole-program tests: the real `vehron` binary, as a user runs it.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn vehron(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_vehron")).args(args).current_dir(dir).stdin(std::process::Stdio::null()).env("XDG_CACHE_HOME", dir.join(".cache")).output().expect("the binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn case_dirs(parent: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(parent).map(|r| r.filter_map(|e| e.ok()).map(|e| e.path()).filter(|p| p.is_dir()).collect()).unwrap_or_default();
    v.sort();
    v
}

#[test]
fn init_then_run_writes_a_complete_package() {
    let tmp = tempfile::tempdir().unwrap();
    let o = vehron(tmp.path(), &["init", "study", "--vehicle", "case_d_city_hatchback_52kwh", "--testcase", "midc"]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [".vehron-case", "README.md", "vehicle.yaml", "testcase.yaml"] {
        assert!(tmp.path().join("study").join(f).is_file(), "{f}");
    }
    // init refuses to clobber without --force, and never waits for input in a pipe
    let again = vehron(tmp.path(), &["init", "study"]);
    assert_eq!(again.status.code(), Some(2));
    assert!(stderr(&again).contains("already a VEHRON case"), "{}", stderr(&again));

    let o = vehron(tmp.path(), &["run", "--case", "study", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let cases = case_dirs(&tmp.path().join("study/output"));
    assert_eq!(cases.len(), 1, "{cases:?}");
    let c = &cases[0];
    for f in [
        "summary.json",
        "timeseries.csv",
        "vehicle.yaml",
        "testcase.yaml",
        "vehicle_resolved.yaml",
        "testcase_resolved.yaml",
        "README.md",
        "manifest.json",
        "plots/motion.png",
        "plots/motion.svg",
        "plots/soc.png",
        "plots/power.png",
        "plots/temperatures.png",
        "plots/energy_budget.svg",
    ] {
        assert!(c.join(f).is_file(), "missing {f}");
    }
    assert_eq!(std::fs::read(c.join("vehicle.yaml")).unwrap(), std::fs::read(tmp.path().join("study/vehicle.yaml")).unwrap());
    let s: serde_json::Value = serde_json::from_slice(&std::fs::read(c.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["steps"], 11_800);
    assert!((s["distance_km"].as_f64().unwrap() - 10.67).abs() < 0.01);
    let csv = std::fs::read_to_string(c.join("timeseries.csv")).unwrap();
    assert_eq!(csv.lines().count(), 11_801);
    assert!(csv.starts_with("t,step_count,v_ms,v_kmh,a_ms2,distance_m,distance_km,grade_rad,throttle,brake,"));
    // manifest hashes every other file
    let m: serde_json::Value = serde_json::from_slice(&std::fs::read(c.join("manifest.json")).unwrap()).unwrap();
    assert!(m.to_string().contains("timeseries.csv"));
    // the resolved vehicle is itself a loadable vehicle
    let v = vehron(c, &["validate", "vehicle_resolved.yaml", "testcase.yaml"]);
    assert!(v.status.success(), "{}", stderr(&v));
}

#[test]
fn two_runs_give_two_folders_with_identical_results() {
    let tmp = tempfile::tempdir().unwrap();
    for _ in 0..2 {
        let o = vehron(tmp.path(), &["run-example", "case_a_compact_fastback_84kwh", "wltc_class3b", "--quiet"]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let cases = case_dirs(&tmp.path().join("output/cases"));
    assert_eq!(cases.len(), 2);
    for f in ["summary.json", "timeseries.csv", "plots/power.svg", "plots/energy_budget.svg"] {
        assert_eq!(std::fs::read(cases[0].join(f)).unwrap(), std::fs::read(cases[1].join(f)).unwrap(), "{f} differs");
    }
}

#[test]
fn json_summary_goes_to_stdout() {
    let tmp = tempfile::tempdir().unwrap();
    let o = vehron(tmp.path(), &["run-example", "--vehicle", "case_b_large_fastback_82kwh", "--testcase", "wltc_class3b", "--json", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(s["kwh_per_100km"].as_f64().unwrap() > 10.0);
    assert!(o.stderr.is_empty(), "quiet means quiet: {}", stderr(&o));
}

/// Closed-form DC drive power of a constant, level, windless cruise
/// (VEHRON's road load, reducer, analytical motor and inverter), from the
/// figures in the fixture files.
fn fixture_cruise_drive_power_w() -> f64 {
    let (rho, g) = (1.225, 9.81);
    let speed_ms = 110.0 / 3.6;
    let mass_kg = 1720.0 + 40.0 + 3.0 * 80.0 + 25.0;
    let force_n = 0.5 * rho * 0.27 * 2.31 * speed_ms * speed_ms + mass_kg * g * 0.0085 * (1.0 + 0.01 * speed_ms);
    let (ratio, wheel_radius_m) = (3.2 * 2.9, 0.33);
    let shaft_w = force_n * speed_ms / 0.965;
    let motor_speed_rads = speed_ms / wheel_radius_m * ratio;
    let motor_efficiency = 0.94 - 0.06 * (1.0 - shaft_w / motor_speed_rads / 310.0) - 0.03 * motor_speed_rads / (13500.0 * std::f64::consts::PI / 30.0);
    shaft_w / motor_efficiency / 0.97
}

#[test]
fn vehron_format_files_run_unchanged() {
    let ex = repo().join("tests/fixtures/vehron_format");
    let tmp = tempfile::tempdir().unwrap();
    let path = |f: &str| ex.join(f).to_str().unwrap().to_owned();
    let o = vehron(tmp.path(), &["run", "--vehicle", &path("midsize_sedan.yaml"), "--testcase", &path("motorway_110kmh.yaml"), "--json", "--output", "out"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let e = &s["energy_breakdown_wh"];
    let time_s = s["sim_time_s"].as_f64().unwrap();
    let drive_wh = fixture_cruise_drive_power_w() * time_s / 3600.0;
    let aux_wh = (60.0 + 120.0 + 45.0 + 90.0) * time_s / 3600.0;
    assert!((e["drive"].as_f64().unwrap() - drive_wh).abs() / drive_wh < 1e-6, "drive {} Wh vs closed form {drive_wh} Wh", e["drive"]);
    assert!((e["aux"].as_f64().unwrap() - aux_wh).abs() / aux_wh < 1e-6, "aux {} Wh vs {aux_wh} Wh", e["aux"]);
    let net = s["energy_wh"].as_f64().unwrap();
    assert!((net - (e["drive"].as_f64().unwrap() + e["aux"].as_f64().unwrap() + e["hvac"].as_f64().unwrap())).abs() < 1e-6, "VEHRON's net energy is drive + aux + hvac − regen");
    let err = stderr(&o);
    for key in ["battery.thermal_mass_kjk", "hvac.setpoint_c", "metadata"] {
        assert!(err.contains("warning:") && err.contains(key), "inert key {key} is named:\n{err}");
    }
    assert!(!err.contains("road_load"), "road_load: {{model: steady_state}} is read, not dropped:\n{err}");

    let o = vehron(tmp.path(), &["run", "--vehicle", &path("midsize_sedan.yaml"), "--testcase", &path("town_loop.yaml"), "--json", "--output", "out"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(s["distance_km"].as_f64().unwrap() >= 1.0 && s["regen_wh"].as_f64().unwrap() > 0.0, "{s}");
    assert_eq!(case_dirs(&tmp.path().join("out")).len(), 2);

    let o = vehron(tmp.path(), &["validate", &path("python_battery.yaml")]);
    assert_input_error(&o, "is not a WebAssembly component");
    assert!(stderr(&o).contains("python_battery.yaml:"), "the file is named: {}", stderr(&o));
}

fn assert_input_error(o: &Output, needle: &str) {
    assert_eq!(o.status.code(), Some(2), "{}", stderr(o));
    let e = stderr(o);
    assert!(e.contains(needle), "expected `{needle}` in:\n{e}");
    assert!(!e.contains("panicked"), "{e}");
}

#[test]
fn bad_input_paths_give_one_clear_message_and_no_package() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    assert_input_error(&vehron(d, &["run", "--vehicle", "nope.yaml", "--testcase", "nope.yaml"]), "nope.yaml: cannot open: no such file");
    std::fs::create_dir(d.join("plain")).unwrap();
    assert_input_error(&vehron(d, &["run", "--case", "plain"]), "is not a VEHRON case folder");
    assert_input_error(&vehron(d, &["run-example", "no_such_car", "wltc_class3b"]), "no packaged vehicle named `no_such_car`");
    std::fs::write(d.join("bad.yaml"), "vehicle:\n  name: x\n  mass_kg: -5\n  mas_kg: 3\n").unwrap();
    let o = vehron(d, &["validate", "bad.yaml"]);
    assert_input_error(&o, "bad.yaml:3:12: vehicle.mass_kg: expected a number in 50..=100000, found -5");
    assert!(stderr(&o).contains("did you mean `mass_kg`?"), "{}", stderr(&o));
    assert!(stderr(&o).contains("required section `battery:` is missing"));
    assert!(!d.join("output").exists(), "no output for bad input");
}

#[test]
fn unwritable_output_folder_is_exit_3() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("blocker"), "a file where a folder should be").unwrap();
    let o = vehron(tmp.path(), &["run-example", "case_a_compact_fastback_84kwh", "wltc_class3b", "--output", "blocker/cases", "--quiet"]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(stderr(&o).contains("blocker"), "{}", stderr(&o));
}

#[test]
fn schema_and_help() {
    let tmp = tempfile::tempdir().unwrap();
    let o = vehron(tmp.path(), &["schema", "vehicle"]);
    let s: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(s["$schema"], "http://json-schema.org/draft-07/schema#");
    let committed: serde_json::Value = serde_json::from_slice(&std::fs::read(repo().join("resources/schemas/vehicle.schema.json")).unwrap()).unwrap();
    assert_eq!(s, committed);
    let h = vehron(tmp.path(), &["--help"]);
    assert!(String::from_utf8_lossy(&h.stdout).contains("Exit status:"));
    let v = vehron(tmp.path(), &["--version"]);
    assert!(String::from_utf8_lossy(&v.stdout).starts_with("vehron "));
}

#[test]
fn a_run_killed_midway_leaves_no_finished_looking_package() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    for delay_ms in [50u64, 400, 1200] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_vehron"))
            .args(["run-example", "case_a_compact_fastback_84kwh", "wltc_class3b_range", "--quiet", "--output"])
            .arg(&out)
            .current_dir(tmp.path())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(delay_ms));
        let _ = child.kill(); // SIGKILL
        let _ = child.wait();
        for entry in std::fs::read_dir(&out).into_iter().flatten().flatten() {
            let p = entry.path();
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            if name.starts_with('.') {
                continue; // a private partial folder, never taken for a result
            }
            // a visible folder exists only once complete (renamed into place)
            assert!(p.join("manifest.json").is_file() && p.join("summary.json").is_file(), "half-written {name}");
        }
    }
}

#[test]
fn two_runs_started_together_never_collide() {
    let tmp = tempfile::tempdir().unwrap();
    let spawn = || Command::new(env!("CARGO_BIN_EXE_vehron")).args(["run-example", "case_d_city_hatchback_52kwh", "midc", "--quiet", "--output", "out"]).current_dir(tmp.path()).spawn().unwrap();
    let (mut a, mut b) = (spawn(), spawn());
    assert!(a.wait().unwrap().success() && b.wait().unwrap().success());
    let cases = case_dirs(&tmp.path().join("out"));
    assert_eq!(cases.len(), 2, "{cases:?}");
    assert_ne!(cases[0], cases[1]);
    for c in &cases {
        assert!(c.join("manifest.json").is_file());
    }
    assert_eq!(std::fs::read(cases[0].join("summary.json")).unwrap(), std::fs::read(cases[1].join("summary.json")).unwrap());
}

#[test]
fn run_help_explains_every_flag() {
    let tmp = tempfile::tempdir().unwrap();
    let o = vehron(tmp.path(), &["run", "--help"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let help = String::from_utf8_lossy(&o.stdout);
    for flag in ["--case", "--vehicle", "--testcase", "--output", "--quiet", "--json"] {
        let line = help.lines().find(|l| l.contains(&format!("{flag} ")) || l.trim_end().ends_with(flag)).unwrap_or_else(|| panic!("{flag} missing:\n{help}"));
        let after = line.split_once(flag).map_or("", |(_, rest)| rest.trim_start());
        // Skip the value placeholder (`<VEHICLE>`); what follows is the help.
        let text = if after.starts_with('<') { after.split_once('>').map_or("", |(_, t)| t.trim()) } else { after.trim() };
        assert!(!text.is_empty(), "{flag} has no help text: `{line}`\n{help}");
    }
}

/// A vehicle file against a packaged testcase named on the command line
/// gives the same package as `run-example` with both packaged; a name
/// that is neither a file nor a packaged testcase is the loader's
/// missing-file error.
#[test]
fn run_takes_a_packaged_testcase_by_name() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::copy(repo().join("resources/vehicles/case_d_city_hatchback_52kwh.yaml"), tmp.path().join("vehicle.yaml")).unwrap();
    let o = vehron(tmp.path(), &["run", "--vehicle", "vehicle.yaml", "--testcase", "midc", "--json", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mine: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let o = vehron(tmp.path(), &["run", "vehicle.yaml", "midc", "--json", "--quiet"]);
    assert!(o.status.success(), "the positional form: {}", stderr(&o));
    let positional: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(mine["energy_wh"], positional["energy_wh"]);
    let o = vehron(tmp.path(), &["run-example", "case_d_city_hatchback_52kwh", "midc", "--json", "--quiet"]);
    let packaged: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(mine["energy_wh"], packaged["energy_wh"]);
    assert!(mine["energy_wh"].as_f64().unwrap() > 0.0);
    let o = vehron(tmp.path(), &["run", "--vehicle", "vehicle.yaml", "--testcase", "no_such_cycle"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("no_such_cycle"), "{}", stderr(&o));
}

/// A reader that stops early (`vehron list-examples | head -1`) ends the
/// command quietly, as it ends `cat`: no "Broken pipe" panic on stderr.
#[test]
fn a_closed_stdout_pipe_is_not_a_panic() {
    use std::io::Read;
    let tmp = tempfile::tempdir().unwrap();
    for args in [&["list-examples"][..], &["schema", "vehicle"], &["model", "inspect", "ecm_2rc_battery_v0_2", "--json"]] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_vehron"))
            .args(args)
            .current_dir(tmp.path())
            .env("XDG_CACHE_HOME", tmp.path().join(".cache"))
            .stdin(std::process::Stdio::null())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let mut first = [0u8; 1];
        child.stdout.take().unwrap().read_exact(&mut first).unwrap();
        let mut err = String::new();
        child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
        child.wait().unwrap();
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}
