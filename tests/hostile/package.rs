//! The case package's lifecycle: a run only ever removes folders it
//! provably made and provably abandoned, never recreates a vanished
//! folder, never nests a package inside another, and says on stdout
//! where its package went.

use crate::common::{self, vehron, visible_dirs, Run};
use std::fs::File;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

const DEADLINE: Duration = Duration::from_secs(120);

fn quick_run(dir: &Path, out: &str) -> Run {
    vehron(dir, &["run-example", "case_d_city_hatchback_52kwh", "midc", "--quiet", "--output", out], DEADLINE)
}

/// The marker a live run keeps in its partial folder (see
/// `runtime/case/src/package.rs`), for planting folders of "other runs".
fn plant_partial(parent: &Path, name: &str, run_id: &str) -> PathBuf {
    let dir = parent.join(format!(".{name}.partial-{run_id}"));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join(".vehron-partial"), format!("vehron-rs partial case package\nprogram: vehron 0.0.0\nrun: {run_id}\n")).unwrap();
    std::fs::write(dir.join("timeseries.csv"), "t,step_count\n").unwrap();
    dir
}

#[test]
fn folders_this_program_did_not_make_survive_a_run() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    // A pid that no process has here: the old sweep took it for a dead run.
    let thesis = out.join(".thesis.partial-4000000");
    std::fs::create_dir_all(&thesis).unwrap();
    std::fs::write(thesis.join("chapter1.tex"), "precious").unwrap();
    let look_alike = out.join(".case_bev_car_midc.partial-4000001");
    std::fs::create_dir_all(&look_alike).unwrap();
    quick_run(tmp.path(), "out").assert_ok();
    assert_eq!(std::fs::read_to_string(thesis.join("chapter1.tex")).unwrap(), "precious");
    assert!(look_alike.is_dir(), "a folder without our marker was removed");
    assert_eq!(visible_dirs(&out).len(), 1);
}

#[test]
fn an_abandoned_partial_folder_of_ours_is_swept() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let dead = plant_partial(&out, "case_bev_car_midc", "18f00d-4000000-0");
    quick_run(tmp.path(), "out").assert_ok();
    assert!(!dead.exists(), "an abandoned folder (our marker, no lock) was left behind");
}

#[test]
fn a_live_runs_partial_folder_survives_a_concurrent_run() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    // Another live run (here: this test process, in effect another PID
    // namespace for the binary) holds the lock on its marker. The pid in
    // its run id does not exist here, which fooled the old sweep.
    let live = plant_partial(&out, "case_bev_car_midc", "4000000");
    let lock = File::open(live.join(".vehron-partial")).unwrap();
    lock.lock().unwrap();
    quick_run(tmp.path(), "out").assert_ok();
    assert!(live.join("timeseries.csv").is_file(), "a live run's folder was deleted");
    drop(lock);
}

#[test]
fn a_package_folder_deleted_mid_write_fails_and_is_not_recreated() {
    let tmp = tempfile::tempdir().unwrap();
    common::write(tmp.path(), "v.yaml", &common::resource("vehicles/case_d_city_hatchback_52kwh.yaml"));
    // Long enough (100 000 steps) to be caught while it writes.
    common::write(tmp.path(), "t.yaml", "testcase:\n  name: Long cruise\nroute:\n  mode: parametric\n  target_speed_kmh: 60\n  distance_km: 1000\nsimulation:\n  dt_s: 0.01\n  max_duration_s: 1000\n");
    let mut child = common::command(tmp.path(), &["run", "--vehicle", "v.yaml", "--testcase", "t.yaml", "--quiet", "--output", "out"]).stderr(std::process::Stdio::piped()).spawn().unwrap();
    let out = tmp.path().join("out");
    let start = Instant::now();
    let mut deleted = None;
    while deleted.is_none() && start.elapsed() < DEADLINE {
        if let Some(p) = std::fs::read_dir(&out).into_iter().flatten().flatten().map(|e| e.path()).find(|p| p.to_string_lossy().contains(".partial-")) {
            // The run keeps creating files in it, so one pass of
            // remove_dir_all can meet a file born after it listed the
            // folder ("directory not empty"): try again until it is gone.
            // NotFound means the run published it first; keep looking.
            match remove_while_written(&p) {
                Ok(()) => deleted = Some(p),
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                Err(e) => panic!("could not remove {}: {e}", p.display()),
            }
        }
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    let done = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&done.stderr);
    let deleted = deleted.expect("the run's partial folder was seen");
    assert_eq!(done.status.code(), Some(3), "a run whose folder vanished must fail with exit 3:\n{stderr}");
    assert!(stderr.contains("removed or replaced while the run was writing it"), "{stderr}");
    assert!(!deleted.exists(), "the vanished folder was recreated");
    assert!(visible_dirs(&out).is_empty(), "a half package was published: {:?}", visible_dirs(&out));
}

#[test]
fn output_inside_a_package_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    quick_run(tmp.path(), "out").assert_ok();
    let pkg = visible_dirs(&tmp.path().join("out")).pop().unwrap();
    let before = common_files(&pkg);
    let nested = pkg.join("plots/more");
    let r = quick_run(tmp.path(), nested.to_str().unwrap());
    r.assert_refused().assert_stderr_contains("is inside the case package").assert_stderr_contains("hint:");
    // The package's own "run it again" line works from inside it and
    // writes beside it.
    let again = vehron(&pkg, &["run", "--vehicle", "vehicle.yaml", "--testcase", "testcase.yaml", "--quiet"], DEADLINE);
    again.assert_refused().assert_stderr_contains("--output");
    vehron(&pkg, &["run", "--vehicle", "vehicle.yaml", "--testcase", "testcase.yaml", "--quiet", "--output", ".."], DEADLINE).assert_ok();
    assert_eq!(common_files(&pkg), before, "the package was changed");
    assert_eq!(visible_dirs(&tmp.path().join("out")).len(), 2);
}

fn remove_while_written(p: &Path) -> std::io::Result<()> {
    let mut last = None;
    for _ in 0..200 {
        match std::fs::remove_dir_all(p) {
            Ok(()) => return Ok(()),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return if last.is_some() { Ok(()) } else { Err(e) },
            Err(e) => last = Some(e),
        }
    }
    Err(last.expect("at least one attempt failed"))
}

fn common_files(dir: &Path) -> Vec<PathBuf> {
    let mut v = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p.clone());
            }
            v.push(p);
        }
    }
    v.sort();
    v
}

#[test]
fn run_prints_the_package_path_as_the_last_stdout_line() {
    let tmp = tempfile::tempdir().unwrap();
    for args in [&["run-example", "case_d_city_hatchback_52kwh", "midc", "--output", "out"][..], &["run-example", "case_d_city_hatchback_52kwh", "midc", "--quiet", "--output", "out"][..]] {
        let r = vehron(tmp.path(), args, DEADLINE);
        r.assert_ok();
        let last = r.stdout.lines().last().expect("a line on stdout");
        let dir = tmp.path().join(last);
        assert!(dir.join("manifest.json").is_file(), "stdout's last line {last:?} is not the package");
    }
    let r = vehron(tmp.path(), &["run-example", "case_d_city_hatchback_52kwh", "midc", "--quiet", "--json", "--output", "out"], DEADLINE);
    r.assert_ok();
    assert!(serde_json::from_str::<serde_json::Value>(&r.stdout).is_ok(), "--json keeps stdout pure JSON");
}
