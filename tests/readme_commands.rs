//! The README's commands work as written: every line between
//! `<!-- readme-commands:start -->` and `<!-- readme-commands:end -->`
//! runs, in order, through `sh` in one empty temporary folder, with the
//! built `vehron` first on PATH and `EDITOR=true` (the edit step is the
//! reader's). `cargo run --release -- ARGS` is the same program as
//! `vehron ARGS`, so it runs the built binary instead of building again.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Generous: only there so a hang fails instead of stalling the suite.
const DEADLINE: Duration = Duration::from_secs(600);
const START: &str = "<!-- readme-commands:start -->";
const END: &str = "<!-- readme-commands:end -->";
const CARGO_RUN: &str = "cargo run --release -- ";

fn readme_commands() -> Vec<String> {
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).expect("README.md");
    let mut out = Vec::new();
    let mut rest = readme.as_str();
    while let Some(a) = rest.find(START) {
        let after = &rest[a + START.len()..];
        let b = after.find(END).expect("every readme-commands:start has an end marker");
        out.extend(after[..b].lines().map(str::trim).filter(|l| !l.is_empty()).map(str::to_owned));
        rest = &after[b + END.len()..];
    }
    out
}

fn run_line(dir: &Path, line: &str) -> (Option<i32>, String) {
    let bin = PathBuf::from(env!("CARGO_BIN_EXE_vehron"));
    let path = format!("{}:{}", bin.parent().unwrap().display(), std::env::var("PATH").unwrap_or_default());
    let script = line.strip_prefix(CARGO_RUN).map_or_else(|| line.to_owned(), |args| format!("vehron {args}"));
    let mut child = Command::new("sh")
        .args(["-c", &script])
        .current_dir(dir)
        .env("PATH", path)
        .env("EDITOR", "true")
        .env("XDG_CACHE_HOME", dir.join(".cache"))
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("sh runs");
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().expect("wait") {
            let mut err = String::new();
            let _ = std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err);
            return (status.code(), err);
        }
        if start.elapsed() > DEADLINE {
            let _ = child.kill();
            let _ = child.wait();
            return (None, format!("killed after {DEADLINE:?}"));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn every_readme_command_works_as_written() {
    let lines = readme_commands();
    assert!(lines.len() >= 8, "the README's command blocks were not found: {lines:?}");
    let tmp = tempfile::tempdir().unwrap();
    for line in &lines {
        let (code, stderr) = run_line(tmp.path(), line);
        assert_eq!(code, Some(0), "README command failed: {line}\n{stderr}");
        assert!(!stderr.contains("panicked"), "{line}: {stderr}");
    }
    // The files the commands say they write are there and readable.
    let summary: serde_json::Value = serde_json::from_slice(&std::fs::read(tmp.path().join("summary.json")).unwrap()).expect("summary.json is JSON");
    assert!(summary["kwh_per_100km"].as_f64().is_some_and(|x| x > 0.0), "{summary}");
    let schema: serde_json::Value = serde_json::from_slice(&std::fs::read(tmp.path().join("vehicle.schema.json")).unwrap()).unwrap();
    assert_eq!(schema["title"], "VEHRON vehicle");
    assert!(tmp.path().join("my-study/vehicle.calibrated.yaml").is_file(), "calibrate writes next to the vehicle");
}
