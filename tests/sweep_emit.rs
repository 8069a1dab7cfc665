//! `vehron sweep emit` as a user runs it: stdout or an atomically written
//! file, paths made absolute for Slurm and kept inside the volume for
//! Kubernetes, and bad input (a sweep that cannot run among it) refused
//! with exit 2 before anything is written.

use std::path::Path;
use std::process::{Command, Output};

fn vehron(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_vehron")).args(args).current_dir(dir).stdin(std::process::Stdio::null()).output().expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Packaged vehicle and testcase, so the sweep loads where it is written.
const STUDY: &str =
    "sweep:\n  name: pack\n  vehicles: [case_d_city_hatchback_52kwh]\n  testcases: [midc]\n  parameters:\n    vehicle.mass_kg: [1400, 1600]\n    aux_loads.adas_w: {from: 0, to: 300, step: 100}\n";

fn study() -> tempfile::TempDir {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::create_dir(tmp.path().join("my study")).unwrap();
    std::fs::write(tmp.path().join("my study/Pack Sweep.yaml"), STUDY).unwrap();
    tmp
}

#[test]
fn slurm_script_goes_to_stdout_with_absolute_paths() {
    let tmp = study();
    let o = vehron(tmp.path(), &["sweep", "emit", "slurm", "my study/Pack Sweep.yaml", "--shards", "3", "--cpus-per-task", "8", "--vehron", "vehron"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let script = stdout(&o);
    let root = std::fs::canonicalize(tmp.path()).unwrap();
    let root = root.to_str().unwrap();
    for line in [
        "vehron=vehron".to_owned(),
        format!("spec='{root}/my study/Pack Sweep.yaml'"),
        format!("results='{root}/my study/Pack Sweep-results'"),
        "exec \"$vehron\" sweep \"$spec\" --shard \"$SLURM_ARRAY_TASK_ID/3\" --jobs 8 --output \"$results/shard-$SLURM_ARRAY_TASK_ID\"".to_owned(),
    ] {
        assert!(script.lines().any(|l| l == line), "no line `{line}` in:\n{script}");
    }
    assert!(script.contains(" --job-name=pack-sweep --array=0-2 --ntasks=1 --cpus-per-task=8 "), "{script}");
    assert!(stderr(&o).is_empty(), "stdout mode prints nothing else: {}", stderr(&o));
}

#[test]
fn the_default_program_is_this_one() {
    let tmp = study();
    let o = vehron(tmp.path(), &["sweep", "emit", "slurm", "my study/Pack Sweep.yaml"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let exe = std::fs::canonicalize(env!("CARGO_BIN_EXE_vehron")).unwrap();
    assert!(stdout(&o).lines().any(|l| l == format!("vehron={}", exe.display())), "{}", stdout(&o));
}

#[test]
fn output_file_is_written_whole_executable_and_replaced() {
    let tmp = study();
    let out = tmp.path().join("submit.sh");
    std::fs::write(&out, "old").unwrap();
    let o = vehron(tmp.path(), &["sweep", "emit", "slurm", "my study/Pack Sweep.yaml", "--output", "submit.sh", "--name", "pack-2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(o.stdout.is_empty());
    assert_eq!(stderr(&o).trim(), "wrote submit.sh; submit it from a login node with: bash submit.sh");
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.starts_with("#!/bin/bash\n# Sweep `pack-2` on Slurm: 4 shards"), "{text}");
    use std::os::unix::fs::PermissionsExt;
    assert_eq!(std::fs::metadata(&out).unwrap().permissions().mode() & 0o777, 0o755);
    let leftovers: Vec<_> = std::fs::read_dir(tmp.path()).unwrap().flatten().filter(|e| e.file_name().to_string_lossy().starts_with('.')).collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

#[test]
fn k8s_manifest_keeps_paths_inside_the_volume() {
    let tmp = study();
    let o = vehron(
        tmp.path(),
        &["sweep", "emit", "k8s", "my study/Pack Sweep.yaml", "--shards", "2", "--image", "reg.example/vehron:1", "--mount-path", "/work", "--parallelism", "1", "--output", "m.yaml"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let m = std::fs::read_to_string(tmp.path().join("m.yaml")).unwrap();
    for line in [
        "      name: \"pack-sweep-shards\"",
        "      completions: 2",
        "      parallelism: 1",
        "                - \"/work/my study/Pack Sweep.yaml\"",
        "                - \"/work/my study/Pack Sweep-results/shard-$(JOB_COMPLETION_INDEX)\"",
        "                - \"/work/my study/Pack Sweep-results/merged\"",
        "              image: \"reg.example/vehron:1\"",
    ] {
        assert!(m.lines().any(|l| l == line), "no line `{line}` in:\n{m}");
    }
}

#[test]
fn bad_input_exits_2_and_writes_nothing() {
    let tmp = study();
    let cases: [(&[&str], &str); 7] = [
        (&["slurm", "missing.yaml", "--output", "x"], "error: cannot read the sweep file missing.yaml: "),
        (&["slurm", "my study", "--output", "x"], "error: the sweep file my study is not a file"),
        (&["slurm", "my study/Pack Sweep.yaml", "--shards", "0", "--output", "x"], "error: --shards 0 is out of range: expected 1 to 10000"),
        (&["slurm", "my study/Pack Sweep.yaml", "--time", "2h", "--output", "x"], "error: `2h` is not a Slurm time limit"),
        (&["slurm", "my study/Pack Sweep.yaml", "--name", "Pack", "--output", "x"], "error: `Pack` is not a job name"),
        (&["k8s", "/abs/pack.yaml", "--image", "i", "--output", "x"], "error: the sweep file `/abs/pack.yaml` is not a path inside the volume"),
        (&["k8s", "pack.yaml", "--image", "i", "--parallelism", "9", "--output", "x"], "error: --parallelism 9 is out of range"),
    ];
    for (args, expected) in cases {
        let o = vehron(tmp.path(), &[&["sweep", "emit"], args].concat());
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).starts_with(expected), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("\n  hint: "), "{args:?}: {}", stderr(&o));
        assert!(!tmp.path().join("x").exists(), "{args:?} wrote its output");
    }
}

#[test]
fn an_unwritable_output_exits_3() {
    let tmp = study();
    let o = vehron(tmp.path(), &["sweep", "emit", "slurm", "my study/Pack Sweep.yaml", "--output", "no/such/dir/x.sh"]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(stderr(&o).starts_with("error: cannot write beside no/such/dir/x.sh: "), "{}", stderr(&o));
}

#[test]
fn a_sweep_that_cannot_run_is_not_sent_to_a_cluster() {
    let tmp = study();
    std::fs::write(tmp.path().join("my study/Pack Sweep.yaml"), STUDY.replace("[1400, 1600]", "[1400, -5]")).unwrap();
    for args in [&["slurm", "my study/Pack Sweep.yaml", "--output", "x"][..], &["k8s", "my study/Pack Sweep.yaml", "--image", "i", "--output", "x"]] {
        let o = vehron(tmp.path(), &[&["sweep", "emit"], args].concat());
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("Pack Sweep.yaml:6:") && stderr(&o).contains("mass_kg"), "{args:?}: {}", stderr(&o));
        assert!(!tmp.path().join("x").exists(), "{args:?} wrote its output");
    }
    // more shards than cases: written, with a warning
    std::fs::write(tmp.path().join("my study/Pack Sweep.yaml"), STUDY).unwrap();
    let o = vehron(tmp.path(), &["sweep", "emit", "slurm", "my study/Pack Sweep.yaml", "--shards", "9"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("warning: 9 shards for 8 case(s): 1 shard(s) will have nothing to run"), "{}", stderr(&o));
}
