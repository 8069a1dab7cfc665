//! Reading input files: devices, FIFOs and sparse giants are refused
//! without being read; a shared case cannot reach files outside its root;
//! results and `summary.json` do not depend on the working folder.

use crate::common::{resource, vehron, write, Run};
use std::path::Path;
use std::time::Duration;

/// Long enough for a debug build under load, short enough to catch a hang.
const DEADLINE: Duration = Duration::from_secs(120);
/// A refusal prints a few lines, not the file.
const SHORT_STDERR: usize = 2000;

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().expect("temporary folder")
}

/// A parametric testcase: needs no referenced file.
const PARAMETRIC: &str = "testcase:\n  name: flat\nroute:\n  mode: parametric\n  distance_km: 1\n  target_speed_kmh: 50\n";

fn cycle_testcase(cycle: &str) -> String {
    format!("testcase:\n  name: t\nroute:\n  mode: drive_cycle\n  drive_cycle_file: {cycle}\n")
}

fn vehicle() -> String {
    resource("vehicles/case_d_city_hatchback_52kwh.yaml")
}

fn run_pair(dir: &Path, vehicle: &str, testcase: &str, extra: &[&str]) -> Run {
    let mut args = vec!["run", "--vehicle", vehicle, "--testcase", testcase, "--output", "out", "--quiet"];
    args.extend_from_slice(extra);
    vehron(dir, &args, DEADLINE)
}

#[track_caller]
fn assert_short_refusal(r: &Run, needle: &str) {
    r.assert_refused().assert_stderr_contains(needle).assert_peak_below_mb(200);
    assert!(r.stderr.len() < SHORT_STDERR, "stderr is {} bytes:\n{}", r.stderr.len(), &r.stderr[..SHORT_STDERR.min(r.stderr.len())]);
    assert!(!r.stderr.contains('\0'), "raw NUL bytes on stderr");
}

fn no_package(dir: &Path) {
    assert!(!dir.join("out").exists(), "bad input left an output folder");
}

#[test]
fn dev_zero_as_a_vehicle_or_a_drive_cycle_is_refused_unread() {
    let t = tmp();
    write(t.path(), "t.yaml", PARAMETRIC);
    write(t.path(), "v.yaml", &vehicle());
    assert_short_refusal(&run_pair(t.path(), "/dev/zero", "t.yaml", &[]), "/dev/zero: is a character device, not a regular file");
    assert_short_refusal(&vehron(t.path(), &["validate", "/dev/zero"], DEADLINE), "is a character device");
    // Allowed by --root, the drive cycle still meets the bounded reader.
    write(t.path(), "zero.yaml", &cycle_testcase("/dev/zero"));
    assert_short_refusal(&run_pair(t.path(), "v.yaml", "zero.yaml", &["--root", "/"]), "/dev/zero: is a character device");
    no_package(t.path());
}

#[test]
fn a_fifo_is_refused_instead_of_waiting_for_a_writer() {
    let t = tmp();
    write(t.path(), "v.yaml", &vehicle());
    write(t.path(), "t.yaml", &cycle_testcase("pipe.csv"));
    for name in ["pipe.yaml", "pipe.csv"] {
        let ok = std::process::Command::new("mkfifo").arg(t.path().join(name)).status().expect("mkfifo runs");
        assert!(ok.success());
    }
    assert_short_refusal(&run_pair(t.path(), "pipe.yaml", "t.yaml", &[]), "pipe.yaml: is a named pipe (FIFO), not a regular file");
    assert_short_refusal(&run_pair(t.path(), "v.yaml", "t.yaml", &[]), "pipe.csv: is a named pipe (FIFO), not a regular file");
    assert_short_refusal(&vehron(t.path(), &["validate", "pipe.csv"], DEADLINE), "is a named pipe");
    no_package(t.path());
}

#[test]
fn sparse_giant_csv_and_wasm_are_refused_by_size_without_being_read() {
    let t = tmp();
    let set_len = |name: &str, len: u64| std::fs::File::create(t.path().join(name)).and_then(|f| f.set_len(len)).expect("sparse file");
    set_len("cycle.csv", 2 << 30);
    set_len("model.wasm", 1 << 30);
    write(t.path(), "t.yaml", &cycle_testcase("cycle.csv"));
    write(t.path(), "p.yaml", PARAMETRIC);
    let v = vehicle().replace("battery:\n  model: rint\n", "battery:\n  model: wasm\n  wasm_file: model.wasm\n");
    write(t.path(), "v.yaml", &vehicle());
    write(t.path(), "vw.yaml", &v);
    let r = run_pair(t.path(), "v.yaml", "t.yaml", &[]);
    assert_short_refusal(&r, "cycle.csv: file is 2147483648 bytes; drive-cycle CSV files are limited to 33554432 bytes (32 MiB)");
    r.assert_stderr_contains("t.yaml:5:3: route.drive_cycle_file");
    assert_short_refusal(&vehron(t.path(), &["validate", "cycle.csv"], DEADLINE), "limited to 33554432 bytes");
    assert_short_refusal(&run_pair(t.path(), "vw.yaml", "p.yaml", &[]), "model.wasm: file is 1073741824 bytes; `.wasm` model files are limited to 16777216 bytes (16 MiB)");
    no_package(t.path());
}

#[test]
fn proc_self_environ_as_a_drive_cycle_prints_no_environment() {
    let t = tmp();
    write(t.path(), "v.yaml", &vehicle());
    write(t.path(), "t.yaml", &cycle_testcase("/proc/self/environ"));
    let secret = "VEHRON_TEST_SECRET=hunter2-do-not-print";
    let run = |extra: &[&str]| {
        let mut args = vec!["run", "--vehicle", "v.yaml", "--testcase", "t.yaml", "--output", "out"];
        args.extend_from_slice(extra);
        let mut c = crate::common::command(t.path(), &args);
        c.env_clear().env("VEHRON_TEST_SECRET", "hunter2-do-not-print");
        crate::common::run_command(c, DEADLINE)
    };
    let outside = run(&[]);
    assert_short_refusal(&outside, "`/proc/self/environ` lies outside the root folder");
    outside.assert_stderr_contains("pass --root DIR to allow files outside");
    // Even allowed, a file with NUL bytes is not text: nothing is quoted.
    let allowed = run(&["--root", "/"]);
    assert_short_refusal(&allowed, "is not a text file: it contains a NUL byte");
    let calibrate = crate::common::run_command(
        {
            let mut c = crate::common::command(t.path(), &["calibrate", "--vehicle", "v.yaml", "--testcase", "t.yaml", "--target", "14"]);
            c.env_clear().env("VEHRON_TEST_SECRET", "hunter2-do-not-print");
            c
        },
        DEADLINE,
    );
    assert_short_refusal(&calibrate, "`/proc/self/environ` lies outside the root folder");
    for r in [&outside, &allowed, &calibrate] {
        assert!(!r.stderr.contains("hunter2") && !r.stderr.contains(secret), "environment leaked:\n{}", r.stderr);
    }
    no_package(t.path());
}

#[test]
fn a_symlink_in_the_case_pointing_outside_the_root_is_refused() {
    let t = tmp();
    let outside = write(t.path(), "private/secret.csv", "0,0\n10,36\n20,0\n");
    let case = t.path().join("case");
    write(&case, "v.yaml", &vehicle());
    write(&case, "t.yaml", &cycle_testcase("cycle.csv"));
    std::os::unix::fs::symlink(&outside, case.join("cycle.csv")).expect("symlink");
    let r = run_pair(&case, "v.yaml", "t.yaml", &[]);
    assert_short_refusal(&r, "`cycle.csv` lies outside the root folder `.` (it resolves to ");
    r.assert_stderr_contains("t.yaml:5:3: route.drive_cycle_file");
    no_package(&case);
    // The user can widen the root on purpose.
    run_pair(&case, "v.yaml", "t.yaml", &["--root", ".."]).assert_ok();
    // A root that does not hold the named files is refused.
    let r = run_pair(&case, "v.yaml", "t.yaml", &["--root", "../private"]);
    r.assert_refused().assert_stderr_contains("lies outside the root folder ../private given with --root");
}

fn summary(dir: &Path) -> Vec<u8> {
    let cases = crate::common::visible_dirs(dir);
    assert_eq!(cases.len(), 1, "{cases:?}");
    std::fs::read(cases[0].join("summary.json")).expect("summary.json")
}

fn summary_json(dir: &Path) -> serde_json::Value {
    serde_json::from_slice(&summary(dir)).expect("summary.json parses")
}

#[test]
fn the_working_folder_does_not_change_which_cycle_runs() {
    let t = tmp();
    let study = t.path().join("study");
    let v = write(&study, "vehicle.yaml", &vehicle());
    let tc = write(&study, "testcase.yaml", &cycle_testcase("data/drive_cycles/midc.csv"));
    // A different trace where the VEHRON-style path would find it from
    // the current folder: it must not be used.
    write(t.path(), "decoy/data/drive_cycles/midc.csv", "0,0\n100,120\n200,120\n300,0\n");
    std::fs::create_dir_all(t.path().join("elsewhere")).unwrap();
    let (vs, ts) = (v.to_str().unwrap(), tc.to_str().unwrap());
    for (cwd, out) in [("decoy", "out-decoy"), ("elsewhere", "out-elsewhere")] {
        let out = t.path().join(out);
        let r = vehron(&t.path().join(cwd), &["run", "--vehicle", vs, "--testcase", ts, "--output", out.to_str().unwrap()], DEADLINE);
        r.assert_ok().assert_stderr_contains("route.drive_cycle_file: `data/drive_cycles/midc.csv` not found next to testcase.yaml; using packaged:midc.csv");
    }
    let (a, b) = (summary(&t.path().join("out-decoy")), summary(&t.path().join("out-elsewhere")));
    assert!(a == b, "summary.json differs between working folders");
    let s: serde_json::Value = serde_json::from_slice(&a).unwrap();
    let cycle = s["inputs"].as_array().unwrap().iter().find(|i| i["role"] == "drive_cycle").unwrap().clone();
    assert_eq!((cycle["path"].as_str(), cycle["resolved_by"].as_str()), (Some("packaged:midc.csv"), Some("packaged_by_name")));
    assert!(s["warnings"].to_string().contains("not found next to testcase.yaml"), "the lookup is recorded");
}

/// A study folder as the README describes: vehicles, testcases and
/// cycles side by side.
fn make_study(dir: &Path) {
    write(dir, "vehicles/car.yaml", &vehicle());
    write(dir, "testcases/midc.yaml", &resource("testcases/midc.yaml").replace("../drive_cycles/midc.csv", "../cycles/midc.csv"));
    write(dir, "cycles/midc.csv", &resource("drive_cycles/midc.csv"));
}

#[test]
fn a_study_folder_gives_the_same_summary_bytes_wherever_it_is() {
    let t = tmp();
    for copy in ["a/study", "b/deeper/study"] {
        make_study(&t.path().join(copy));
    }
    for (copy, out) in [("a/study", "out-a"), ("b/deeper/study", "out-b")] {
        let s = t.path().join(copy);
        let (v, tc, o) = (s.join("vehicles/car.yaml"), s.join("testcases/midc.yaml"), t.path().join(out));
        vehron(t.path(), &["run", "--vehicle", v.to_str().unwrap(), "--testcase", tc.to_str().unwrap(), "--output", o.to_str().unwrap(), "--quiet"], DEADLINE).assert_ok();
    }
    let (a, b) = (summary(&t.path().join("out-a")), summary(&t.path().join("out-b")));
    assert!(a == b, "summary.json depends on where the study folder is");
    let s: serde_json::Value = serde_json::from_slice(&a).unwrap();
    let paths: Vec<&str> = s["inputs"].as_array().unwrap().iter().map(|i| i["path"].as_str().unwrap()).collect();
    assert_eq!(paths, ["vehicles/car.yaml", "testcases/midc.yaml", "cycles/midc.csv"]);
}

#[test]
fn readme_layouts_work_unchanged_and_without_warnings() {
    let t = tmp();
    make_study(&t.path().join("study"));
    let r = run_pair(&t.path().join("study"), "vehicles/car.yaml", "testcases/midc.yaml", &[]);
    r.assert_ok();
    let both = vehron(t.path(), &["validate", "study/vehicles/car.yaml", "study/testcases/midc.yaml"], DEADLINE);
    both.assert_ok();
    assert!(!both.stderr.contains("warning:"), "{}", both.stderr);
    // Alone, the testcase's folder is the root: the sibling cycles folder
    // needs --root, and the message says so.
    let alone = vehron(t.path(), &["validate", "study/testcases/midc.yaml"], DEADLINE);
    alone.assert_refused().assert_stderr_contains("pass --root DIR to allow files outside study/testcases");
    vehron(t.path(), &["validate", "--root", "study", "study/testcases/midc.yaml"], DEADLINE).assert_ok();

    // A case made by `vehron init` finds its packaged cycle silently.
    vehron(t.path(), &["init", "case", "--vehicle", "case_d_city_hatchback_52kwh", "--testcase", "midc"], DEADLINE).assert_ok();
    let r = vehron(t.path(), &["run", "--case", "case"], DEADLINE);
    r.assert_ok();
    assert!(!r.stderr.contains("warning:"), "{}", r.stderr);
    let s = summary_json(&t.path().join("case/output"));
    let inputs = s["inputs"].as_array().unwrap();
    let cycle = inputs.iter().find(|i| i["role"] == "drive_cycle").unwrap();
    assert_eq!((cycle["path"].as_str(), cycle["resolved_by"].as_str()), (Some("packaged:midc.csv"), Some("packaged")));
    assert_eq!(inputs[0]["path"], "vehicle.yaml");
}

#[test]
fn messages_quote_file_content_short_and_escaped() {
    let t = tmp();
    write(t.path(), "v.yaml", &vehicle());
    let evil = format!("0,0\n1,\u{1b}[2J{}\n", "A".repeat(5000));
    write(t.path(), "evil.csv", &evil);
    write(t.path(), "t.yaml", &cycle_testcase("evil.csv"));
    let r = run_pair(t.path(), "v.yaml", "t.yaml", &[]);
    assert_short_refusal(&r, "evil.csv:2:3: `\\u{1b}[2JAAAA");
    assert!(!r.stderr.contains('\u{1b}'), "raw escape reached the terminal");
    assert!(r.stderr.contains("A…` is not a finite number"), "{}", r.stderr);
    // A million bad rows are a few dozen lines, not a million.
    let many: String = std::iter::once("0,0\n".to_string()).chain((1..200_000).map(|i| format!("{i},x\n"))).collect();
    write(t.path(), "many.csv", &many);
    let r = vehron(t.path(), &["validate", "many.csv"], DEADLINE);
    r.assert_refused().assert_stderr_contains("further errors in this file are not shown (the first 50 are above)");
    assert!(r.stderr.lines().count() < 200, "{} lines", r.stderr.lines().count());
    // A YAML key as long as the file is quoted short too.
    write(t.path(), "k.yaml", &format!("vehicle:\n  {}: 1\n", "k".repeat(100_000)));
    let r = vehron(t.path(), &["validate", "k.yaml"], DEADLINE);
    r.assert_refused();
    assert!(r.stderr.len() < 4000, "stderr is {} bytes", r.stderr.len());
}

#[test]
fn a_nul_byte_in_yaml_is_named_as_such() {
    let t = tmp();
    write(t.path(), "v.yaml", "vehicle:\n  name: a\0b\n  mass_kg: 1500\n");
    let r = vehron(t.path(), &["validate", "v.yaml"], DEADLINE);
    r.assert_refused().assert_stderr_contains("NUL byte (\\0) at line 2, column 10");
    assert!(!r.stderr.contains("contains a tab"), "{}", r.stderr);
}
