//! Hostile-input corpus: every folder under `tests/bad_input/` is one case,
//! run through the real `vehron` binary.
//!
//! A case folder holds
//! - `cmd`: the arguments, one per line, run with the case folder as the
//!   current directory (so paths are relative to it); `$TMP` is a fresh
//!   temporary folder, and is written back as `$TMP` in the snapshot;
//! - `expected_stderr`: the exact text the binary writes to stderr;
//! - `expected_exit`: the exit code (2 bad input, 1 a model failure at run
//!   time, 0 for the few inputs that must be accepted);
//! - `offending`: text the message must contain, naming the offending file;
//! - optionally `generate`: files made at run time (`big_yaml PATH BYTES`),
//!   for inputs too large to commit;
//! - the input files themselves.
//!
//! Every case also checks: no panic text, a non-zero exit unless 0 is
//! expected, the offending file named, and no case package (`summary.json`)
//! left anywhere under `$TMP`.
//!
//! `UPDATE_SNAPSHOTS=1 cargo test --test bad_input` rewrites
//! `expected_stderr` and `expected_exit` from the real output (review the
//! diff!). Cases that use the hostile `.wasm` fixtures fail, never skip,
//! when the fixtures have not been built.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const FIXTURE_BUILD: &str = "cd guest-models && cargo run --release --locked -p vehron-guest-build -- fixtures";
const FIXTURE_DIR: &str = "guest-models/out/fixtures/";
/// Files of a case folder that are not inputs.
const META: &[&str] = &["cmd", "expected_stderr", "expected_exit", "offending", "generate"];
/// Longest one case may run (the fuel-limited infinite loop is the slowest).
const CASE_TIMEOUT: Duration = Duration::from_secs(300);

fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_input")
}

fn case_dirs() -> Vec<PathBuf> {
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(corpus_dir()).expect("tests/bad_input exists").map(|e| e.expect("readable entry").path()).filter(|p| p.join("cmd").is_file()).collect();
    dirs.sort();
    dirs
}

fn read(p: &Path) -> Option<String> {
    std::fs::read_to_string(p).ok()
}

/// Every `guest-models/out/fixtures/NAME.wasm` named by a file of the case.
fn referenced_fixtures(case: &Path) -> Vec<(String, PathBuf)> {
    let mut out = Vec::new();
    for entry in walk(case) {
        if entry.parent() == Some(case) && entry.file_name().is_some_and(|n| META.contains(&n.to_string_lossy().as_ref())) {
            continue;
        }
        let Ok(bytes) = std::fs::read(&entry) else { continue };
        let text = String::from_utf8_lossy(&bytes);
        for line in text.lines() {
            let Some(i) = line.find(FIXTURE_DIR) else { continue };
            let start = line[..i].rfind(|c: char| c.is_whitespace()).map_or(0, |s| s + 1);
            let rest = &line[start..];
            let rel = rest.split(|c: char| c.is_whitespace() || c == '"' || c == '\'').next().unwrap_or(rest);
            out.push((rel.to_string(), case.join(rel)));
        }
    }
    out
}

fn walk(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(rd) = std::fs::read_dir(&d) else { continue };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p);
            }
        }
    }
    out
}

/// Makes the inputs listed in `generate`, with `$TMP` already substituted.
fn generate(spec: &str, tmp: &Path) {
    for line in spec.lines().filter(|l| !l.trim().is_empty()) {
        let parts: Vec<String> = line.split_whitespace().map(|s| s.replace("$TMP", &tmp.display().to_string())).collect();
        match parts.first().map(String::as_str) {
            Some("big_yaml") => {
                let [_, path, bytes] = &parts[..] else { panic!("generate: `big_yaml PATH BYTES`, found `{line}`") };
                let n: usize = bytes.parse().expect("generate: BYTES is a number");
                // A valid-looking vehicle file padded with comments.
                let mut text = String::from("vehicle:\n  name: big\n");
                let filler = "# padding padding padding padding padding padding padding padding\n";
                text.reserve(n);
                while text.len() + filler.len() <= n {
                    text.push_str(filler);
                }
                std::fs::write(path, text).expect("write generated file");
            }
            _ => panic!("generate: unknown directive `{line}`"),
        }
    }
}

struct Outcome {
    name: String,
    problems: Vec<String>,
}

fn run_case(case: &Path, update: bool) -> Outcome {
    let name = case.file_name().unwrap().to_string_lossy().into_owned();
    let mut problems = Vec::new();

    let missing: Vec<String> = referenced_fixtures(case).into_iter().filter(|(_, p)| !p.is_file()).map(|(rel, _)| rel).collect();
    if !missing.is_empty() {
        problems.push(format!("hostile wasm fixture(s) missing: {}; build them from the repository root with `{FIXTURE_BUILD}`", missing.join(", ")));
        return Outcome { name, problems };
    }

    let tmp = tempfile::tempdir().expect("temp dir");
    let tmp_str = tmp.path().display().to_string();
    let args: Vec<String> = read(&case.join("cmd")).expect("cmd").lines().filter(|l| !l.is_empty()).map(|l| l.replace("$TMP", &tmp_str)).collect();
    if let Some(spec) = read(&case.join("generate")) {
        generate(&spec, tmp.path());
    }

    let mut child = Command::new(env!("CARGO_BIN_EXE_vehron"))
        .args(&args)
        .current_dir(case)
        .env_remove("RUST_BACKTRACE")
        .env("NO_COLOR", "1")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn vehron");
    // Drain the pipes on threads so a chatty binary cannot block.
    let mut so = child.stdout.take().unwrap();
    let mut se = child.stderr.take().unwrap();
    let out_t = std::thread::spawn(move || {
        let mut b = Vec::new();
        std::io::Read::read_to_end(&mut so, &mut b).ok();
        b
    });
    let err_t = std::thread::spawn(move || {
        let mut b = Vec::new();
        std::io::Read::read_to_end(&mut se, &mut b).ok();
        b
    });
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break Some(s);
        }
        if start.elapsed() > CASE_TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let stdout = String::from_utf8_lossy(&out_t.join().unwrap()).into_owned();
    let stderr = String::from_utf8_lossy(&err_t.join().unwrap()).replace(&tmp_str, "$TMP");
    let Some(status) = status else {
        problems.push(format!("did not finish within {CASE_TIMEOUT:?}"));
        return Outcome { name, problems };
    };
    let code = status.code();

    // A host panic. A guest's own panic message may be quoted, but only
    // inside the host's report of the trap.
    for text in [&stderr, &stdout] {
        if text.contains("RUST_BACKTRACE") {
            problems.push(format!("output contains `RUST_BACKTRACE`:\n{text}"));
        }
        if text.lines().any(|l| l.contains("panicked") && !l.contains("the model trapped:")) {
            problems.push(format!("output contains `panicked`:\n{text}"));
        }
    }
    if code.is_none() {
        problems.push("killed by a signal".into());
    }
    if code == Some(101) {
        problems.push("exit code 101 (a Rust panic)".into());
    }
    if let Some(off) = read(&case.join("offending")) {
        let off = off.trim();
        if !stderr.contains(off) {
            problems.push(format!("stderr does not name the offending file (`{off}`):\n{stderr}"));
        }
    } else {
        problems.push("no `offending` file".into());
    }
    let leftovers: Vec<PathBuf> = walk(tmp.path()).into_iter().filter(|p| p.file_name().is_some_and(|n| n == "summary.json")).collect();
    if !leftovers.is_empty() {
        problems.push(format!("a case package was left in the output folder: {leftovers:?}"));
    }

    let exit_path = case.join("expected_exit");
    let stderr_path = case.join("expected_stderr");
    if update {
        std::fs::write(&exit_path, format!("{}\n", code.unwrap_or(-1))).unwrap();
        std::fs::write(&stderr_path, &stderr).unwrap();
    }
    let expected_exit: Option<i32> = read(&exit_path).and_then(|s| s.trim().parse().ok());
    match expected_exit {
        None => problems.push("no expected_exit (run with UPDATE_SNAPSHOTS=1)".into()),
        Some(e) => {
            if code != Some(e) {
                problems.push(format!("exit code {code:?}, expected {e}"));
            }
            // Warnings may come first; the verdict line must be there.
            if e == 0 && !stderr.lines().any(|l| l.starts_with("ok:")) {
                problems.push("an accepted input must print `ok:`".into());
            }
        }
    }
    if expected_exit != Some(0) && code == Some(0) {
        problems.push("exit code 0 for a hostile input".into());
    }
    match read(&stderr_path) {
        None => problems.push("no expected_stderr (run with UPDATE_SNAPSHOTS=1)".into()),
        Some(exp) if exp != stderr => problems.push(format!("stderr differs from expected_stderr\n--- expected\n{exp}\n--- actual\n{stderr}")),
        Some(_) => {}
    }
    Outcome { name, problems }
}

#[test]
fn corpus() {
    let update = std::env::var_os("UPDATE_SNAPSHOTS").is_some_and(|v| v == "1");
    let cases = case_dirs();
    assert!(cases.len() >= 60, "expected at least 60 cases, found {}", cases.len());
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get()).clamp(2, 8);
    let queue = std::sync::Mutex::new(cases.clone());
    let results = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| loop {
                let Some(case) = queue.lock().unwrap().pop() else { break };
                let outcome = run_case(&case, update);
                results.lock().unwrap().push(outcome);
            });
        }
    });
    let mut results = results.into_inner().unwrap();
    results.sort_by(|a, b| a.name.cmp(&b.name));
    let failed: Vec<String> = results.iter().filter(|o| !o.problems.is_empty()).map(|o| format!("== {}\n{}", o.name, o.problems.join("\n"))).collect();
    assert!(failed.is_empty(), "{} of {} case(s) failed:\n{}", failed.len(), results.len(), failed.join("\n\n"));
}

/// Each fuzz target's committed seeds (`fuzz/seeds/<target>/`, required)
/// and every input it once crashed on (`fuzz/regressions/<target>/`), fed
/// to the same function.
#[test]
fn fuzz_regressions() {
    let fuzz = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz");
    for target in ["config_loader", "drive_cycle", "motor_map", "component_signature"] {
        // Seeds are committed for every target, so an empty or missing
        // folder means something was lost, not that there is nothing to do.
        let seeds = replay_folder(target, &fuzz.join("seeds").join(target));
        assert!(seeds > 0, "fuzz/seeds/{target}/ is missing or empty; every fuzz target keeps a seed corpus there");
        let regressions = replay_folder(target, &fuzz.join("regressions").join(target));
        eprintln!("{target}: {seeds} seed(s), {regressions} regression input(s) replayed");
    }
}

/// Replays every input file of `dir` (none when it does not exist).
fn replay_folder(target: &str, dir: &Path) -> usize {
    let Ok(rd) = std::fs::read_dir(dir) else { return 0 };
    let mut count = 0;
    for e in rd.flatten() {
        let p = e.path();
        if !p.is_file() || p.extension().is_some_and(|x| x == "md") {
            continue;
        }
        let bytes = std::fs::read(&p).unwrap();
        let r = std::panic::catch_unwind(|| fuzz_body(target, &bytes));
        assert!(r.is_ok(), "{} panicked again", p.display());
        count += 1;
    }
    count
}

/// What each fuzz target does with one input (kept in step with fuzz/fuzz_targets/).
fn fuzz_body(target: &str, data: &[u8]) {
    match target {
        "config_loader" => {
            let src = FailingSource;
            let base = Path::new("fuzz-base");
            let _ = vehron_config::parse_vehicle(data, "fuzz.yaml", base, &src).map(|v| v.resolved_json());
            let _ = vehron_config::parse_testcase(data, "fuzz.yaml", base, &src).map(|t| t.resolved_json());
        }
        "drive_cycle" => {
            let text = String::from_utf8_lossy(data);
            if let Ok(c) = vehron_config::parse_cycle(&text, "fuzz.csv", "fuzz") {
                let _ = (c.duration_s(), c.distance_m(), c.max_speed_ms());
            }
        }
        "motor_map" => {
            let text = String::from_utf8_lossy(data);
            let _ = vehron_config::parse_motor_map(&text, "fuzz.csv");
        }
        "component_signature" => {
            let _ = (vehron_signing::verify(data), vehron_signing::strip(data));
            let key = vehron_signing::SigningKey::from_bytes(&[7; 32]);
            if let Ok(signed) = vehron_signing::sign(data, &key) {
                assert_eq!(vehron_signing::verify(&signed).unwrap().map(|s| s.public_key), Some(vehron_signing::public_key(&key)));
            }
        }
        _ => unreachable!(),
    }
}

/// A file source where every referenced file is missing or unreadable.
struct FailingSource;

impl vehron_config::FileSource for FailingSource {
    fn read(&self, _base: &Path, rel: &str, kind: &str) -> Result<(String, Vec<u8>), String> {
        Err(format!("fuzzing: {kind} `{rel}` is not available"))
    }
}

#[test]
fn fixture_reference_parsing() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("vehicle.yaml"), "battery:\n  wasm_file: ../../../guest-models/out/fixtures/x.wasm\n").unwrap();
    let refs = referenced_fixtures(tmp.path());
    assert_eq!(refs.len(), 1);
    assert_eq!(refs[0].0, "../../../guest-models/out/fixtures/x.wasm");
}

/// A case that needs the hostile fixtures fails, naming the build command,
/// when they are not there; it is never skipped.
#[test]
fn missing_fixtures_fail_with_the_build_command() {
    let tmp = tempfile::tempdir().unwrap();
    let case = tmp.path().join("wasm_case");
    std::fs::create_dir(&case).unwrap();
    std::fs::write(case.join("vehicle.yaml"), "battery:\n  model: wasm\n  wasm_file: ../../../guest-models/out/fixtures/no_such_fixture.wasm\n").unwrap();
    std::fs::write(case.join("cmd"), "validate\nvehicle.yaml\n").unwrap();
    let outcome = run_case(&case, false);
    assert_eq!(outcome.problems.len(), 1, "{:?}", outcome.problems);
    assert!(outcome.problems[0].contains("no_such_fixture.wasm") && outcome.problems[0].contains(FIXTURE_BUILD), "{}", outcome.problems[0]);
}
