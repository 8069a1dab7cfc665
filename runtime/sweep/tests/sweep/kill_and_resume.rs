//! A sweep killed with SIGKILL mid-run, rerun, ends with the tables of an
//! uninterrupted run. The test binary re-invokes itself as the child.

use crate::common::{self, Grid};
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};
use vehron_sweep::{RunOptions, Shard, SyncPolicy};

const CHILD_ENV: &str = "VEHRON_SWEEP_TEST_CHILD_DIR";

fn grid() -> Grid {
    let masses = (0..20).map(|k| 1600.0 + 25.0 * k as f64).collect();
    Grid::new(masses, vec![0.0, 150.0, 300.0, 450.0, 600.0, 750.0, 900.0, 1050.0, 1200.0, 1350.0], common::highway(1.0, 1.0))
}

/// The child: runs the sweep slowly into the folder it is given. Only
/// the parent below runs it (with `--ignored`).
#[test]
#[ignore = "the child process of a_killed_sweep_resumes_to_the_same_tables"]
fn child_sweep() {
    let Some(dir) = std::env::var_os(CHILD_ENV) else { return };
    let mut g = grid();
    g.delay = Duration::from_millis(10);
    let opts = RunOptions {
        output: Path::new(&dir),
        jobs: 2,
        shard: Shard::ALL,
        identity: &common::identity("kill"),
        sync: SyncPolicy { max_cases: 8, max_interval: Duration::from_millis(50) },
        packages: vehron_sweep::Packages::None,
        timeseries: false,
    };
    vehron_sweep::run(&g, &opts, &common::native, &mut |_, _| {}).unwrap();
}

fn records(dir: &Path) -> usize {
    std::fs::read(dir.join("journal.jsonl")).map_or(0, |b| b.iter().filter(|&&c| c == b'\n').count().saturating_sub(1))
}

#[test]
fn a_killed_sweep_resumes_to_the_same_tables() {
    let tmp = tempfile::tempdir().unwrap();
    let killed = tmp.path().join("killed");
    let mut child =
        Command::new(std::env::current_exe().unwrap()).args(["--exact", "kill_and_resume::child_sweep", "--ignored", "--nocapture", "--test-threads=1"]).env(CHILD_ENV, &killed).spawn().unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    while records(&killed) < 40 {
        assert!(Instant::now() < deadline, "the child journaled nothing in 60 s");
        assert!(child.try_wait().unwrap().is_none(), "the child ended before it was killed");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let at_kill = records(&killed);
    assert!(at_kill < 200, "the child had finished ({at_kill} records) before the kill");
    assert!(!killed.join("results.csv").exists() && !killed.join("sweep.json").exists());

    let report = common::run(&grid(), &killed, &common::identity("kill"), 2, Shard::ALL).unwrap();
    assert!(report.resumed >= 40 && report.resumed + report.ran == 200, "{report:?}");
    let whole = tmp.path().join("whole");
    common::run(&grid(), &whole, &common::identity("kill"), 1, Shard::ALL).unwrap();
    assert!(common::outputs(&killed) == common::outputs(&whole), "the resumed sweep's tables differ from an uninterrupted run's");
}
