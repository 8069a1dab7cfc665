//! `vehron sweep emit slurm|k8s SPEC`: a sharded sweep as the input of a
//! cluster scheduler (see `vehron_sweep::emit`). This file owns the
//! arguments too, so the run and merge forms of `vehron sweep` can grow
//! beside it without touching it.
//!
//! Paths are settled here, once: for Slurm they become absolute (login
//! and compute nodes share a file system, and the jobs start in another
//! folder); for Kubernetes they stay relative, as paths inside the volume.

use crate::error::CliError;
use clap::{Args, Subcommand};
use std::io::Write;
use std::path::{Path, PathBuf};
use vehron_sweep::emit::{self, EmitError, K8sOptions, Plan, SlurmOptions};

const SLURM_HELP: &str = "\
Writes a bash driver; run it on a login node (`bash FILE`, not sbatch). It submits the
shards as one job array (`--array=0-(N-1)`, task I runs `vehron sweep SPEC --shard I/N
--jobs C --output RESULTS/shard-I`) and then `vehron sweep merge` as a job that waits
for the whole array (`--dependency=afterok`) and writes RESULTS/merged. Logs go to
RESULTS/logs. Paths are made absolute: the nodes must see the same file system.

Example:
  vehron sweep emit slurm study/pack.yaml --shards 8 --cpus-per-task 16 --time 02:00:00 \\
      --partition compute --output pack.slurm.sh
  bash pack.slurm.sh";

const K8S_HELP: &str = "\
Writes one manifest (a v1 List): an Indexed Job whose completion index is the shard
(`completions: N`), and a merge Job created suspended, since Kubernetes Jobs cannot wait
for each other; the manifest's header lists the kubectl commands that resume it. Both
mount one PersistentVolumeClaim that holds the sweep file, the files it names and the
results; SPEC and --results are paths inside that volume, relative to its root.

Example:
  vehron sweep emit k8s study/pack.yaml --shards 8 --cpus-per-task 4 \\
      --image registry.example.org/vehron:0.1.0 --claim vehron-sweep --output pack.k8s.yaml
  kubectl apply -f pack.k8s.yaml";

/// `vehron sweep emit`.
#[derive(Subcommand, Debug)]
pub enum EmitCommand {
    /// A bash driver that submits the shards as a Slurm job array, then the merge after them.
    #[command(after_help = SLURM_HELP)]
    Slurm(SlurmArgs),
    /// A Kubernetes manifest: an Indexed Job (completion index = shard), then a merge Job.
    #[command(after_help = K8S_HELP)]
    K8s(K8sArgs),
}

/// What both schedulers take.
#[derive(Args, Debug)]
pub struct CommonArgs {
    /// The sweep file.
    pub spec: PathBuf,
    /// How many shards (Slurm array tasks, Kubernetes completion indices).
    #[arg(long, default_value_t = 4, value_name = "N")]
    pub shards: u32,
    /// CPUs each shard is given; it runs that many threads (`vehron sweep --jobs`).
    #[arg(long, default_value_t = 1, value_name = "N")]
    pub cpus_per_task: u32,
    /// Folder the shards (shard-I/) and the merge (merged/) write to (default: SPEC's name + `-results`, beside SPEC).
    #[arg(long, value_name = "DIR")]
    pub results: Option<PathBuf>,
    /// Job name: lower-case letters, digits and dashes (default: from SPEC's file name).
    #[arg(long)]
    pub name: Option<String>,
    /// Write the script or manifest to this file (whole, then renamed into place) instead of stdout.
    #[arg(long, value_name = "FILE")]
    pub output: Option<PathBuf>,
}

/// `vehron sweep emit slurm`.
#[derive(Args, Debug)]
pub struct SlurmArgs {
    #[command(flatten)]
    pub common: CommonArgs,
    /// The vehron program the jobs run (default: this one, by its absolute path).
    #[arg(long, value_name = "PATH")]
    pub vehron: Option<PathBuf>,
    /// Time limit of each job, as sbatch takes it (90, 01:30:00, 2-00:00:00; default: the partition's).
    #[arg(long)]
    pub time: Option<String>,
    /// Partition for both jobs (default: the cluster's).
    #[arg(long)]
    pub partition: Option<String>,
    /// A further sbatch option for both jobs, one per flag (`--sbatch-option=--account=proj`).
    #[arg(long = "sbatch-option", value_name = "OPTION", allow_hyphen_values = true)]
    pub sbatch_options: Vec<String>,
}

/// `vehron sweep emit k8s`.
#[derive(Args, Debug)]
pub struct K8sArgs {
    #[command(flatten)]
    pub common: CommonArgs,
    /// Container image holding vehron.
    #[arg(long)]
    pub image: String,
    /// The vehron program in the image (a name on its PATH, or a path).
    #[arg(long, default_value = "vehron", value_name = "PATH")]
    pub vehron: String,
    /// PersistentVolumeClaim holding the sweep file, its inputs and the results (ReadWriteMany across nodes).
    #[arg(long, default_value = "vehron-sweep")]
    pub claim: String,
    /// Where the claim is mounted in the containers.
    #[arg(long, default_value = "/data", value_name = "DIR")]
    pub mount_path: String,
    /// Pods running at once (default: one per shard).
    #[arg(long, value_name = "N")]
    pub parallelism: Option<u32>,
    /// Memory each pod requests and is limited to (`2Gi`; default: the namespace's).
    #[arg(long, value_name = "QUANTITY")]
    pub memory: Option<String>,
}

pub fn emit(command: EmitCommand) -> Result<(), CliError> {
    match command {
        EmitCommand::Slurm(a) => {
            let text = slurm(&a)?;
            deliver(&text, a.common.output.as_deref(), 0o755, "submit it from a login node with: bash")
        }
        EmitCommand::K8s(a) => {
            let text = k8s(&a)?;
            deliver(&text, a.common.output.as_deref(), 0o644, "start it with: kubectl apply -f")
        }
    }
}

fn slurm(a: &SlurmArgs) -> Result<String, CliError> {
    let c = &a.common;
    let spec = std::fs::canonicalize(&c.spec).map_err(|e| {
        CliError::input(format!("cannot read the sweep file {}: {}", c.spec.display(), vehron_config::io_reason(&e)), Some("give the path of a sweep file (YAML with a `sweep:` section)".into()))
    })?;
    if !spec.is_file() {
        return Err(CliError::input(format!("the sweep file {} is not a file", c.spec.display()), Some("give the path of a sweep file, not a folder".into())));
    }
    let results = match &c.results {
        Some(r) => absolute(r)?,
        None => default_results(&spec),
    };
    let vehron = match &a.vehron {
        // A bare name is looked up on the nodes' PATH, as the shell does.
        Some(v) if v.components().count() == 1 && !v.is_absolute() => v.clone(),
        Some(v) => absolute(v)?,
        None => {
            std::env::current_exe().map_err(|e| CliError::input(format!("cannot tell where this vehron program is: {}", vehron_config::io_reason(&e)), Some("name it with --vehron PATH".into())))?
        }
    };
    // The nodes read the same files: a sweep that cannot run is refused
    // here, not after the jobs waited in the queue.
    checked(&super::sweep::load(&spec, None)?, c.shards);
    let plan = plan(c, &spec, utf8("--vehron", &vehron)?, utf8("the sweep file", &spec)?, utf8("--results", &results)?)?;
    let options = SlurmOptions { time_limit: a.time.clone(), partition: a.partition.clone(), sbatch_args: a.sbatch_options.clone() };
    emit::slurm_script(&plan, &options).map_err(refused)
}

fn k8s(a: &K8sArgs) -> Result<String, CliError> {
    let c = &a.common;
    let results = c.results.clone().unwrap_or_else(|| default_results(&c.spec));
    let plan = plan(c, &c.spec, a.vehron.clone(), utf8("the sweep file", &c.spec)?, utf8("--results", &results)?)?;
    let options = K8sOptions { image: a.image.clone(), claim: a.claim.clone(), mount_path: a.mount_path.clone(), parallelism: a.parallelism.unwrap_or(c.shards), memory: a.memory.clone() };
    let manifest = emit::k8s_manifest(&plan, &options).map_err(refused)?;
    // SPEC is a path inside the volume; where the volume is at hand (the
    // command is run from its root) the sweep is checked before it is sent.
    if c.spec.is_file() {
        checked(&super::sweep::load(&c.spec, None)?, c.shards);
    } else {
        eprintln!("note: {} is not here, so the sweep was not checked; it is read inside the volume when the jobs start", c.spec.display());
    }
    Ok(manifest)
}

/// Says what the cluster will run, and warns of shards left empty.
fn checked(sweep: &vehron_sweep::Sweep, shards: u32) {
    let n = vehron_sweep::CaseSource::len(sweep);
    for w in sweep.warnings() {
        crate::report::say(w);
    }
    if u64::from(shards) > n {
        eprintln!("warning: {shards} shards for {n} case(s): {} shard(s) will have nothing to run", u64::from(shards) - n);
    }
}

fn plan(c: &CommonArgs, spec_path: &Path, vehron: String, spec: String, results: String) -> Result<Plan, CliError> {
    let name = match &c.name {
        Some(n) => n.clone(),
        None => emit::name_from(&spec_path.file_stem().map(|s| s.to_string_lossy()).unwrap_or_default()),
    };
    Ok(Plan { name, vehron, spec, results, shards: c.shards, cpus_per_shard: c.cpus_per_task })
}

/// `study/pack.yaml` → `study/pack-results`.
fn default_results(spec: &Path) -> PathBuf {
    let stem = spec.file_stem().map_or_else(|| "sweep".into(), |s| s.to_string_lossy().into_owned());
    spec.with_file_name(format!("{stem}-results"))
}

fn absolute(p: &Path) -> Result<PathBuf, CliError> {
    std::path::absolute(p).map_err(|e| CliError::input(format!("cannot make {} absolute: {}", p.display(), vehron_config::io_reason(&e)), None))
}

fn utf8(what: &str, p: &Path) -> Result<String, CliError> {
    p.to_str().map(str::to_owned).ok_or_else(|| CliError::input(format!("{what} {} is not valid UTF-8", p.display()), Some("rename it: the scripts carry paths as text".into())))
}

fn refused(e: EmitError) -> CliError {
    CliError::input(e.message, Some(e.hint))
}

/// To stdout, or to `file` whole: a temporary file beside it, renamed
/// into place, so a reader (or a scheduler) never sees half a script.
fn deliver(text: &str, file: Option<&Path>, mode: u32, next: &str) -> Result<(), CliError> {
    let Some(target) = file else {
        print!("{text}");
        return Ok(());
    };
    let dir = target.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = target.file_name().map_or_else(|| "emit".into(), |n| n.to_string_lossy().into_owned());
    let temp = dir.join(format!(".{name}.emit-{}", std::process::id()));
    let fail = |what: &str, e: std::io::Error| {
        let _ = std::fs::remove_file(&temp);
        CliError::output(format!("cannot {what} {}: {}", target.display(), vehron_config::io_reason(&e)))
    };
    let mut f = std::fs::OpenOptions::new().write(true).create_new(true).open(&temp).map_err(|e| fail("write beside", e))?;
    f.write_all(text.as_bytes()).and_then(|()| f.sync_all()).map_err(|e| fail("write", e))?;
    set_mode(&f, mode).map_err(|e| fail("set the mode of", e))?;
    drop(f);
    std::fs::rename(&temp, target).map_err(|e| fail("replace", e))?;
    let shown = crate::report::shown(&target.display().to_string());
    eprintln!("wrote {shown}; {next} {}", crate::report::shown(&emit::shell_word(&target.to_string_lossy())));
    Ok(())
}

#[cfg(unix)]
fn set_mode(f: &std::fs::File, mode: u32) -> std::io::Result<()> {
    use std::os::unix::fs::PermissionsExt;
    f.set_permissions(std::fs::Permissions::from_mode(mode))
}

#[cfg(not(unix))]
fn set_mode(_: &std::fs::File, _: u32) -> std::io::Result<()> {
    Ok(())
}
