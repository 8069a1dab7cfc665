//! `vehron sweep emit`: a sharded sweep as the input of an existing
//! scheduler — a Slurm job array ([`slurm_script`]) or a Kubernetes
//! Indexed Job ([`k8s_manifest`]) — each followed by one merge step.
//!
//! These are pure functions of a [`Plan`] (what every scheduler needs:
//! program, sweep file, results folder, shard count, CPUs per shard) and
//! the scheduler's own options; they read no file and look at no
//! environment, so the same arguments give the same text on every
//! machine. The caller decides how paths are seen by the jobs (absolute
//! on a shared file system for Slurm, inside a volume for Kubernetes).
//!
//! Every shard `I` of `N` runs `vehron sweep SPEC --shard I/N --jobs C
//! --output RESULTS/shard-I`; the merge runs `vehron sweep merge
//! RESULTS/shard-0 … RESULTS/shard-(N-1) --output RESULTS/merged`.

mod k8s;
mod quote;
mod slurm;

pub use k8s::{k8s_manifest, K8sOptions};
pub use quote::{kubelet_literal, shell_word, yaml_string};
pub use slurm::{slurm_script, SlurmOptions};

use std::fmt;

/// Most shards one emitted study may have. Kubernetes caps an Indexed
/// Job's completions at 100 000 and Slurm's default MaxArraySize allows
/// 1 001 tasks; far past either, a shard holds too few cases to pay for
/// its start-up.
pub const MAX_SHARDS: u32 = 10_000;
/// Most CPUs one shard may ask for (the sweep's `--jobs`).
pub const MAX_CPUS_PER_SHARD: u32 = 1024;
/// Longest job name: Kubernetes labels hold 63 characters, and the
/// emitters add `-shards` or `-merge`.
pub const MAX_NAME_CHARS: usize = 40;

/// A sharded sweep as the jobs will see it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Plan {
    /// Job name stem (see [`check_name`]); the emitters append `-shards` and `-merge` where a scheduler needs two names.
    pub name: String,
    /// The `vehron` program the jobs run: a path, or a name found on the job's PATH.
    pub vehron: String,
    /// The sweep file.
    pub spec: String,
    /// Folder under which each shard writes `shard-I/` and the merge writes `merged/`.
    pub results: String,
    pub shards: u32,
    /// CPUs each shard is given, and the threads it runs (`--jobs`).
    pub cpus_per_shard: u32,
}

impl Plan {
    /// Checks the counts and the name; paths are the caller's to shape.
    pub fn check(&self) -> Result<(), EmitError> {
        check_name(&self.name)?;
        if self.shards == 0 || self.shards > MAX_SHARDS {
            return Err(EmitError::new(
                format!("--shards {} is out of range: expected 1 to {MAX_SHARDS}", self.shards),
                "a shard should hold at least a few hundred cases; one shard per node is a good start",
            ));
        }
        if self.cpus_per_shard == 0 || self.cpus_per_shard > MAX_CPUS_PER_SHARD {
            return Err(EmitError::new(format!("--cpus-per-task {} is out of range: expected 1 to {MAX_CPUS_PER_SHARD}", self.cpus_per_shard), "ask for the cores of one node, or fewer"));
        }
        for (what, value) in [("the vehron program", &self.vehron), ("the sweep file", &self.spec), ("the results folder", &self.results)] {
            if value.is_empty() {
                return Err(EmitError::new(format!("{what} is an empty path"), "give a path"));
            }
        }
        Ok(())
    }

    /// The folder shard `index` writes, as the merge names it.
    fn shard_dir(&self, index: u32) -> String {
        format!("{}/shard-{index}", self.results.trim_end_matches('/'))
    }

    fn merged_dir(&self) -> String {
        format!("{}/merged", self.results.trim_end_matches('/'))
    }
}

/// A job name from a sweep file's name (`Pack & Climate.yaml` →
/// `pack-climate`): lower-case letters, digits and single dashes, at most
/// [`MAX_NAME_CHARS`], `sweep` when nothing is left.
pub fn name_from(stem: &str) -> String {
    let mut name = String::new();
    for c in stem.chars().flat_map(char::to_lowercase) {
        if c.is_ascii_lowercase() || c.is_ascii_digit() {
            name.push(c);
        } else if !name.is_empty() && !name.ends_with('-') {
            name.push('-');
        }
        if name.len() == MAX_NAME_CHARS {
            break;
        }
    }
    let name = name.trim_end_matches('-');
    if name.is_empty() {
        "sweep".to_owned()
    } else {
        name.to_owned()
    }
}

/// A name both schedulers take as it is: a DNS label (what Kubernetes
/// requires of a Job name) of at most [`MAX_NAME_CHARS`].
pub fn check_name(name: &str) -> Result<(), EmitError> {
    let fits = !name.is_empty() && name.len() <= MAX_NAME_CHARS && name.bytes().all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-') && !name.starts_with('-') && !name.ends_with('-');
    if fits {
        Ok(())
    } else {
        Err(EmitError::new(
            format!("`{name}` is not a job name: expected lower-case letters, digits and dashes, not starting or ending with a dash, at most {MAX_NAME_CHARS} characters"),
            format!("for example --name {}", name_from(name)),
        ))
    }
}

/// Why nothing could be emitted: the option at fault and a way out.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EmitError {
    pub message: String,
    pub hint: String,
}

impl EmitError {
    fn new(message: impl Into<String>, hint: impl Into<String>) -> Self {
        Self { message: message.into(), hint: hint.into() }
    }
}

impl fmt::Display for EmitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}\n  hint: {}", self.message, self.hint)
    }
}

impl std::error::Error for EmitError {}

#[cfg(test)]
mod tests;
