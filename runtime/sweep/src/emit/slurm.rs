//! The Slurm form: a driver script, run with `bash` on a login node, that
//! submits the shards as one job array and the merge as a second job that
//! waits for the whole array (`--dependency=afterok`).
//!
//! A driver rather than one `sbatch` file because the merge must be
//! submitted with the array's job id, which only `sbatch --parsable`
//! knows; submitting it from inside an array task would race with the
//! other tasks and repeat on a requeue. Both job scripts travel inside the
//! driver as quoted here-documents, so the driver is the one file to keep,
//! read and rerun.

use super::quote::shell_word;
use super::{EmitError, Plan};
use std::fmt::Write;

/// What Slurm needs beyond the [`Plan`].
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SlurmOptions {
    /// `--time` of each job, in a form sbatch reads (`90`, `01:30:00`, `2-00:00:00`); none: the partition's default.
    pub time_limit: Option<String>,
    /// `--partition`; none: the cluster's default.
    pub partition: Option<String>,
    /// Further sbatch options for both jobs, one word each (`--account=proj`, `--mem-per-cpu=2G`).
    pub sbatch_args: Vec<String>,
}

/// The driver script for `plan`. See the module doc for its shape.
pub fn slurm_script(plan: &Plan, options: &SlurmOptions) -> Result<String, EmitError> {
    plan.check()?;
    let mut common = String::new();
    if let Some(t) = &options.time_limit {
        check_time_limit(t)?;
        write!(common, " --time={}", shell_word(t)).unwrap();
    }
    if let Some(p) = &options.partition {
        if p.is_empty() || p.chars().any(|c| c.is_whitespace() || c.is_control()) {
            return Err(EmitError::new(format!("`{p}` is not a partition name"), "`sinfo -s` lists the partitions"));
        }
        write!(common, " --partition={}", shell_word(p)).unwrap();
    }
    for a in &options.sbatch_args {
        if !a.starts_with('-') {
            return Err(EmitError::new(format!("`{a}` is not an sbatch option"), "one option per --sbatch-option, for example --sbatch-option=--account=proj"));
        }
        write!(common, " {}", shell_word(a)).unwrap();
    }
    // The jobs start in another folder, perhaps on another node.
    // A program without a folder is looked up on the job's PATH instead.
    let program = Some(&plan.vehron).filter(|v| v.contains('/'));
    for (what, path) in [("the sweep file", Some(&plan.spec)), ("the results folder", Some(&plan.results)), ("the vehron program", program)] {
        let Some(path) = path else { continue };
        if !path.starts_with('/') {
            return Err(EmitError::new(
                format!("{what} `{path}` is not an absolute path"),
                "Slurm jobs start in another folder: give paths from / (the vehron program may also be a bare name on PATH)",
            ));
        }
    }
    let results = plan.results.trim_end_matches('/');
    if results.contains('\\') {
        return Err(EmitError::new(
            format!("the results folder `{results}` holds a backslash, which makes Slurm ignore the `%a` in the log file names"),
            "choose a results folder without a backslash (--results DIR)",
        ));
    }
    // Slurm expands `%` patterns over the whole log path: a literal `%` is `%%`.
    let log = |file: &str| shell_word(&format!("{}/logs/{file}", results.replace('%', "%%")));
    let (n, last) = (plan.shards, plan.shards - 1);
    let name = &plan.name;
    let mut s = String::new();
    let w = &mut s;
    writeln!(w, "#!/bin/bash").unwrap();
    writeln!(w, "# Sweep `{name}` on Slurm: {n} shard{} as one job array, then one merge job.", if n == 1 { "" } else { "s" }).unwrap();
    writeln!(w, "# Written by `vehron sweep emit slurm`. Submit it from a login node with").unwrap();
    writeln!(w, "#     bash THIS_FILE").unwrap();
    writeln!(w, "# (not with sbatch: it calls sbatch itself, twice). The merge starts when every").unwrap();
    writeln!(w, "# shard succeeded and is cancelled if one fails. Running this script again").unwrap();
    writeln!(w, "# submits every shard again; each continues from its journal in shard-I.").unwrap();
    writeln!(w, "# Results: $results/merged; per shard: $results/shard-I; logs: $results/logs.").unwrap();
    writeln!(w, "set -euo pipefail").unwrap();
    writeln!(w).unwrap();
    writeln!(w, "if [ -n \"${{SLURM_JOB_ID:-}}\" ]; then").unwrap();
    writeln!(w, "  echo \"error: this script submits jobs; run it with bash on a login node, not as a job\" >&2").unwrap();
    writeln!(w, "  exit 2").unwrap();
    writeln!(w, "fi").unwrap();
    writeln!(w).unwrap();
    let values = |w: &mut String| {
        writeln!(w, "vehron={}", shell_word(&plan.vehron)).unwrap();
        writeln!(w, "spec={}", shell_word(&plan.spec)).unwrap();
        writeln!(w, "results={}", shell_word(results)).unwrap();
    };
    values(w);
    writeln!(w).unwrap();
    // sbatch refuses nothing when the log folder is missing: the job just fails without a log.
    writeln!(w, "mkdir -p -- \"$results/logs\"").unwrap();
    writeln!(w).unwrap();
    writeln!(
        w,
        "array_job=$(sbatch --parsable --job-name={name} --array=0-{last} --ntasks=1 --cpus-per-task={cpus}{common} --chdir=\"$results\" --output={} <<'VEHRON_SHARD'",
        log("shard-%a.out"),
        cpus = plan.cpus_per_shard
    )
    .unwrap();
    writeln!(w, "#!/bin/bash").unwrap();
    writeln!(w, "set -euo pipefail").unwrap();
    values(w);
    writeln!(w, "exec \"$vehron\" sweep \"$spec\" --shard \"$SLURM_ARRAY_TASK_ID/{n}\" --jobs {} --output \"$results/shard-$SLURM_ARRAY_TASK_ID\"", plan.cpus_per_shard).unwrap();
    writeln!(w, "VEHRON_SHARD").unwrap();
    writeln!(w, ")").unwrap();
    // `--parsable` prints `id` or `id;cluster`.
    writeln!(w, "array_job=${{array_job%%;*}}").unwrap();
    writeln!(w).unwrap();
    writeln!(
        w,
        "merge_job=$(sbatch --parsable --job-name={name}-merge --dependency=afterok:\"$array_job\" --kill-on-invalid-dep=yes --ntasks=1 --cpus-per-task=1{common} --chdir=\"$results\" --output={} <<'VEHRON_MERGE'",
        log("merge.out")
    )
    .unwrap();
    writeln!(w, "#!/bin/bash").unwrap();
    writeln!(w, "set -euo pipefail").unwrap();
    writeln!(w, "vehron={}", shell_word(&plan.vehron)).unwrap();
    writeln!(w, "results={}", shell_word(results)).unwrap();
    writeln!(w, "shards=()").unwrap();
    writeln!(w, "for ((i = 0; i < {n}; i++)); do shards+=(\"$results/shard-$i\"); done").unwrap();
    writeln!(w, "exec \"$vehron\" sweep merge \"${{shards[@]}}\" --output \"$results/merged\"").unwrap();
    writeln!(w, "VEHRON_MERGE").unwrap();
    writeln!(w, ")").unwrap();
    writeln!(w, "merge_job=${{merge_job%%;*}}").unwrap();
    writeln!(w).unwrap();
    writeln!(w, "echo \"shards: job array $array_job (tasks 0-{last}); merge: job $merge_job, after all of them\"").unwrap();
    writeln!(w, "echo \"follow with: squeue -j $array_job,$merge_job; results in $results/merged\"").unwrap();
    Ok(s)
}

/// The forms `sbatch --time` reads: `M`, `M:S`, `H:M:S`, `D-H`, `D-H:M`,
/// `D-H:M:S`, or `UNLIMITED`/`INFINITE`. Checked here so a typo fails on
/// the login node now, not at submission of the second job.
fn check_time_limit(t: &str) -> Result<(), EmitError> {
    let digits = |p: &str| !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit());
    let ok = match t.split_once('-') {
        _ if matches!(t, "UNLIMITED" | "INFINITE" | "unlimited" | "infinite") => true,
        Some((days, rest)) => digits(days) && rest.split(':').count() <= 3 && rest.split(':').all(digits),
        None => t.split(':').count() <= 3 && t.split(':').all(digits),
    };
    if ok {
        Ok(())
    } else {
        Err(EmitError::new(format!("`{t}` is not a Slurm time limit"), "minutes (90), hours:minutes:seconds (01:30:00) or days-hours:minutes:seconds (2-00:00:00)"))
    }
}

#[cfg(test)]
mod tests {
    use super::check_time_limit;

    #[test]
    fn time_limits_in_sbatch_forms_pass_and_others_fail() {
        for good in ["90", "30:00", "01:30:00", "2-00", "2-12:00", "2-12:00:00", "UNLIMITED"] {
            assert!(check_time_limit(good).is_ok(), "{good}");
        }
        for bad in ["", "1h", "1:2:3:4", "-5", "2-", "2-1:2:3:4", "01:30:00 --wrap=x", "1-2-3"] {
            assert!(check_time_limit(bad).is_err(), "{bad}");
        }
    }
}
