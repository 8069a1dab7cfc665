//! Running the binary with a deadline and watching its memory.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// What one bounded run of the binary did.
#[derive(Debug)]
pub struct Run {
    /// `None` when it was killed (timeout or signal).
    pub code: Option<i32>,
    pub stdout: String,
    pub stderr: String,
    /// The run was killed because it passed its deadline.
    pub timed_out: bool,
    /// Highest resident set seen while polling (Linux `VmHWM`), bytes.
    pub peak_rss_bytes: u64,
    pub wall: Duration,
}

impl Run {
    /// Asserts a refusal as bad input: exit 2, no panic text, quick.
    #[track_caller]
    pub fn assert_refused(&self) -> &Self {
        assert!(!self.timed_out, "timed out after {:?}\nstderr: {}", self.wall, self.stderr);
        assert_eq!(self.code, Some(2), "expected exit 2\nstdout: {}\nstderr: {}", self.stdout, self.stderr);
        self.assert_no_panic()
    }

    #[track_caller]
    pub fn assert_ok(&self) -> &Self {
        assert!(!self.timed_out, "timed out after {:?}\nstderr: {}", self.wall, self.stderr);
        assert_eq!(self.code, Some(0), "expected success\nstdout: {}\nstderr: {}", self.stdout, self.stderr);
        self.assert_no_panic()
    }

    #[track_caller]
    pub fn assert_no_panic(&self) -> &Self {
        assert!(!self.stderr.contains("panicked"), "panic:\n{}", self.stderr);
        assert_ne!(self.code, Some(101), "exit 101 (panic):\n{}", self.stderr);
        assert_ne!(self.code, Some(134), "exit 134 (abort):\n{}", self.stderr);
        self
    }

    #[track_caller]
    pub fn assert_peak_below_mb(&self, mb: u64) -> &Self {
        assert!(self.peak_rss_bytes < mb << 20, "peak RSS {} MB >= {mb} MB", self.peak_rss_bytes >> 20);
        self
    }

    #[track_caller]
    pub fn assert_stderr_contains(&self, needle: &str) -> &Self {
        assert!(self.stderr.contains(needle), "stderr lacks {needle:?}:\n{}", self.stderr);
        self
    }
}

pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A command for the real binary, run in `dir` with no stdin and a
/// private compiled-code cache.
pub fn command(dir: &Path, args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_vehron"));
    c.args(args).current_dir(dir).stdin(Stdio::null()).env("XDG_CACHE_HOME", dir.join(".cache"));
    c
}

/// Runs `vehron ARGS` in `dir`, killed after `deadline`.
pub fn vehron(dir: &Path, args: &[&str], deadline: Duration) -> Run {
    run_command(command(dir, args), deadline)
}

/// Output kept per stream; anything past it is counted, not stored, so a
/// runaway message cannot exhaust the test's own memory.
const KEEP_BYTES: usize = 1 << 20;

pub fn run_command(mut cmd: Command, deadline: Duration) -> Run {
    let start = Instant::now();
    let mut child = cmd.stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().expect("the binary starts");
    let out = drain(child.stdout.take().expect("piped"));
    let err = drain(child.stderr.take().expect("piped"));
    let (code, timed_out, peak) = wait_watching(&mut child, deadline);
    Run { code, stdout: out.join().expect("reader thread"), stderr: err.join().expect("reader thread"), timed_out, peak_rss_bytes: peak, wall: start.elapsed() }
}

fn drain(mut r: impl Read + Send + 'static) -> std::thread::JoinHandle<String> {
    std::thread::spawn(move || {
        let mut kept = Vec::new();
        let mut buf = [0u8; 64 << 10];
        let mut dropped = 0usize;
        while let Ok(n) = r.read(&mut buf) {
            if n == 0 {
                break;
            }
            let room = KEEP_BYTES.saturating_sub(kept.len()).min(n);
            kept.extend_from_slice(&buf[..room]);
            dropped += n - room;
        }
        let mut s = String::from_utf8_lossy(&kept).into_owned();
        if dropped > 0 {
            s.push_str(&format!("\n[... {dropped} more bytes]"));
        }
        s
    })
}

fn wait_watching(child: &mut Child, deadline: Duration) -> (Option<i32>, bool, u64) {
    let start = Instant::now();
    let mut peak = 0;
    loop {
        peak = peak.max(peak_rss(child.id()));
        match child.try_wait().expect("wait on the child") {
            Some(status) => return (status.code(), false, peak),
            None if start.elapsed() > deadline => {
                let _ = child.kill();
                let _ = child.wait();
                return (None, true, peak);
            }
            None => std::thread::sleep(Duration::from_millis(20)),
        }
    }
}

/// `VmHWM` of a live process in bytes (0 where /proc is unavailable).
fn peak_rss(pid: u32) -> u64 {
    let Ok(s) = std::fs::read_to_string(format!("/proc/{pid}/status")) else { return 0 };
    s.lines().find_map(|l| l.strip_prefix("VmHWM:")).and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok()).map_or(0, |kb| kb * 1024)
}

/// Writes `text` to `dir/name`, creating folders, and returns the path.
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    if let Some(parent) = p.parent() {
        std::fs::create_dir_all(parent).expect("create folder");
    }
    std::fs::write(&p, text).expect("write file");
    p
}

/// A packaged resource's text (vehicles, testcases), for building cases.
pub fn resource(rel: &str) -> String {
    std::fs::read_to_string(repo().join("resources").join(rel)).expect("packaged resource")
}

/// Every folder directly under `dir` whose name does not start with `.`.
pub fn visible_dirs(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|r| r.filter_map(|e| e.ok()).map(|e| e.path()).filter(|p| p.is_dir() && !p.file_name().is_some_and(|n| n.to_string_lossy().starts_with('.'))).collect())
        .unwrap_or_default();
    v.sort();
    v
}
