//! The emitted Slurm driver run by bash, with `sbatch` and `vehron`
//! replaced by recorders: every path, however hostile, must arrive as the
//! one argument it was (the real Slurm run is scripts/slurm-test.sh).

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::Command;
use vehron_sweep::emit::{slurm_script, Plan, SlurmOptions};

/// Spaces, both quotes, `$(…)`, backquotes, a glob, `%` (a Slurm
/// filename pattern) and a newline: nothing here may run, expand or
/// split. (A backslash, which turns Slurm's log patterns off, is refused
/// in the results folder and tried in the other paths.)
const HOSTILE: &str = "st udy/it's \"$(touch PWNED)\" $HOME `touch PWNED` *?[a] %a %%\nVEHRON_SHARD\n";

fn write_program(path: &Path, body: &str) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, body).unwrap();
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755)).unwrap();
}

/// Records each call's arguments (NUL-separated) and standard input, and
/// answers as `sbatch --parsable` does, with a cluster name the first time.
const FAKE_SBATCH: &str = r#"#!/bin/bash
set -eu
n=$(( $(cat "$FAKE_LOG/count" 2>/dev/null || echo 0) + 1 ))
echo "$n" > "$FAKE_LOG/count"
printf '%s\0' "$@" > "$FAKE_LOG/sbatch-args-$n"
cat > "$FAKE_LOG/sbatch-script-$n"
if [ "$n" = 1 ]; then echo "4711;vehrontest"; else echo 4712; fi
"#;

const FAKE_VEHRON: &str = r#"#!/bin/bash
printf '%s\0' "$@" > "$FAKE_LOG/vehron-args"
"#;

struct Setup {
    _tmp: tempfile::TempDir,
    root: PathBuf,
    log: PathBuf,
    fakes: PathBuf,
    plan: Plan,
}

fn setup() -> Setup {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join(HOSTILE);
    let (log, fakes) = (tmp.path().join("log"), tmp.path().join("bin"));
    std::fs::create_dir_all(&log).unwrap();
    write_program(&fakes.join("sbatch"), FAKE_SBATCH);
    let vehron = root.join("bin/veh\\ ron");
    write_program(&vehron, FAKE_VEHRON);
    let s = |p: PathBuf| p.to_str().unwrap().to_owned();
    let plan = Plan { name: "pack".into(), vehron: s(vehron), spec: s(root.join("pack\\n.yaml")), results: s(root.join("results")), shards: 3, cpus_per_shard: 2 };
    Setup { root, log, fakes, plan, _tmp: tmp }
}

fn bash(s: &Setup, script: &Path, env: &[(&str, &str)]) -> std::process::Output {
    let path = format!("{}:{}", s.fakes.display(), std::env::var("PATH").unwrap_or_default());
    let mut c = Command::new("bash");
    c.arg(script).env("PATH", path).env("FAKE_LOG", &s.log).env_remove("SLURM_JOB_ID").current_dir(s.log.parent().unwrap());
    c.envs(env.iter().copied()).output().expect("bash runs")
}

fn nul_list(path: &Path) -> Vec<String> {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let text = String::from_utf8(bytes).unwrap();
    text.strip_suffix('\0').unwrap_or(&text).split('\0').map(str::to_owned).collect()
}

#[test]
fn driver_submits_the_array_then_the_merge_and_the_jobs_get_every_path_whole() {
    let s = setup();
    let options = SlurmOptions { time_limit: Some("2-00:00:00".into()), partition: Some("a'b".into()), sbatch_args: vec!["--comment=$(touch PWNED) x".into()] };
    let driver = s.log.join("driver.sh");
    std::fs::write(&driver, slurm_script(&s.plan, &options).unwrap()).unwrap();
    let out = bash(&s, &driver, &[]);
    assert!(out.status.success(), "driver failed:\n{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(String::from_utf8_lossy(&out.stdout).lines().next().unwrap(), "shards: job array 4711 (tasks 0-2); merge: job 4712, after all of them");
    assert!(Path::new(&s.plan.results).join("logs").is_dir(), "the log folder is made before submitting");

    let results = &s.plan.results;
    let array = nul_list(&s.log.join("sbatch-args-1"));
    let expected_common = ["--time=2-00:00:00".to_owned(), "--partition=a'b".into(), "--comment=$(touch PWNED) x".into(), format!("--chdir={results}")];
    let head = ["--parsable", "--job-name=pack", "--array=0-2", "--ntasks=1", "--cpus-per-task=2"];
    assert_eq!(array, head.iter().map(|a| a.to_string()).chain(expected_common.clone()).chain([format!("--output={}/logs/shard-%a.out", results.replace('%', "%%"))]).collect::<Vec<_>>());
    let merge = nul_list(&s.log.join("sbatch-args-2"));
    let head = ["--parsable", "--job-name=pack-merge", "--dependency=afterok:4711", "--kill-on-invalid-dep=yes", "--ntasks=1", "--cpus-per-task=1"];
    assert_eq!(merge, head.iter().map(|a| a.to_string()).chain(expected_common).chain([format!("--output={}/logs/merge.out", results.replace('%', "%%"))]).collect::<Vec<_>>());

    // Each job script as Slurm would run it.
    let shard_job = s.log.join("sbatch-script-1");
    let out = bash(&s, &shard_job, &[("SLURM_ARRAY_TASK_ID", "2")]);
    assert!(out.status.success(), "shard job failed:\n{}", String::from_utf8_lossy(&out.stderr));
    let argv = nul_list(&s.log.join("vehron-args"));
    assert_eq!(argv, ["sweep", &s.plan.spec, "--shard", "2/3", "--jobs", "2", "--output", &format!("{results}/shard-2")]);

    let out = bash(&s, &s.log.join("sbatch-script-2"), &[]);
    assert!(out.status.success(), "merge job failed:\n{}", String::from_utf8_lossy(&out.stderr));
    let argv = nul_list(&s.log.join("vehron-args"));
    let shards = (0..3).map(|i| format!("{results}/shard-{i}"));
    let expected: Vec<String> = ["sweep".to_owned(), "merge".into()].into_iter().chain(shards).chain(["--output".into(), format!("{results}/merged")]).collect();
    assert_eq!(argv, expected);

    let pwned = walk(s.log.parent().unwrap()).into_iter().filter(|p| p.file_name().is_some_and(|n| n == "PWNED")).collect::<Vec<_>>();
    assert!(pwned.is_empty(), "a path was run as a command: {pwned:?}");
    assert!(s.root.join("bin/veh\\ ron").is_file());
}

#[test]
fn driver_refuses_to_run_inside_a_job_and_submits_nothing() {
    let s = setup();
    let driver = s.log.join("driver.sh");
    std::fs::write(&driver, slurm_script(&s.plan, &SlurmOptions::default()).unwrap()).unwrap();
    let out = bash(&s, &driver, &[("SLURM_JOB_ID", "99")]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("run it with bash on a login node, not as a job"));
    assert!(!s.log.join("count").exists(), "sbatch was called");
}

#[test]
fn a_failed_submission_stops_the_driver_before_the_merge() {
    let s = setup();
    write_program(&s.fakes.join("sbatch"), "#!/bin/bash\necho 'sbatch: error: invalid partition specified' >&2\nexit 1\n");
    let driver = s.log.join("driver.sh");
    std::fs::write(&driver, slurm_script(&s.plan, &SlurmOptions::default()).unwrap()).unwrap();
    let out = bash(&s, &driver, &[]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("invalid partition specified") && !String::from_utf8_lossy(&out.stdout).contains("merge"), "{stderr}");
}

fn walk(dir: &Path) -> Vec<PathBuf> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let p = entry.path();
        if p.is_dir() {
            found.extend(walk(&p));
        }
        found.push(p);
    }
    found
}

#[test]
fn results_folders_slurm_would_misread_are_refused() {
    let s = setup();
    let backslash = Plan { results: format!("{}/a\\b", s.plan.results), ..s.plan.clone() };
    let e = slurm_script(&backslash, &SlurmOptions::default()).unwrap_err();
    assert!(e.message.contains("holds a backslash"), "{e}");
    let relative = Plan { results: "results".into(), ..s.plan.clone() };
    let e = slurm_script(&relative, &SlurmOptions::default()).unwrap_err();
    assert_eq!(e.message, "the results folder `results` is not an absolute path");
    let bare = Plan { vehron: "vehron".into(), ..s.plan.clone() };
    assert!(slurm_script(&bare, &SlurmOptions::default()).is_ok(), "a program name on PATH is fine");
}
