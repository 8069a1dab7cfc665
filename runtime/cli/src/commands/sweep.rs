//! `vehron sweep SPEC --output DIR` and `vehron sweep merge`: the study
//! runs in the vehron-sweep crate; this file turns arguments into its
//! options and its outcome into messages and exit codes.

use crate::args::{SweepArgs, SweepCommand};
use crate::error::CliError;
use crate::{packaged, report, slots};
use std::path::Path;
use vehron_config::RootedFilesystem;
use vehron_engine::SlotFactory;
use vehron_sweep::{Progress, RunOptions, Shard, Sweep};

pub fn sweep(a: SweepArgs) -> Result<(), CliError> {
    match a.command {
        Some(SweepCommand::Emit(e)) => super::sweep_emit::emit(e),
        Some(SweepCommand::Merge { dirs, output, quiet }) => {
            let counts = vehron_sweep::merge(&dirs, &output).map_err(sweep_error)?;
            if !quiet {
                eprintln!("merged {} shard folder(s): {} cases, {} ok, {} failed", dirs.len(), counts.total, counts.ok, counts.failed);
            }
            println!("{}", output.display());
            failed_cases(counts.failed, counts.total)
        }
        None => {
            // clap requires both when there is no sub-command.
            let (Some(spec_path), Some(output)) = (a.spec, a.output) else { return Err(CliError::input("give a sweep file and --output DIR", None)) };
            let shard = a.shard.as_deref().map_or(Ok(Shard::ALL), Shard::parse).map_err(|e| CliError::input(e, Some("--shard 0/4 runs the first of four shards".into())))?;
            run(&spec_path, &output, a.root.as_deref(), a.jobs, shard, a.quiet)
        }
    }
}

fn run(spec_path: &Path, output: &Path, root: Option<&Path>, jobs: usize, shard: Shard, quiet: bool) -> Result<(), CliError> {
    let sweep = load(spec_path, root)?;
    if !quiet {
        for w in sweep.warnings() {
            report::say(w);
        }
    }
    let outputs = sweep.outputs();
    let identity = sweep.identity(env!("CARGO_PKG_VERSION"));
    let opts = RunOptions { jobs, shard, packages: outputs.packages, timeseries: outputs.timeseries, ..RunOptions::new(output, &identity) };
    let factory = || Box::new(slots::Slots::new()) as Box<dyn SlotFactory>;
    let mut bar = Progress::for_stderr(quiet);
    let result = vehron_sweep::run(&sweep, &opts, &factory, &mut |done, of| bar.update(done, of));
    bar.finish();
    let r = result.map_err(sweep_error)?;
    if !quiet {
        let resumed = if r.resumed > 0 { format!(" ({} already in the journal)", r.resumed) } else { String::new() };
        eprintln!("{} of {} case(s) ok, {} failed{resumed}; tables in {}", r.counts.ok, r.counts.shard, r.counts.failed, r.output.display());
    }
    println!("{}", r.output.display());
    failed_cases(r.counts.failed, r.counts.shard)
}

/// Loads a sweep file and checks every case it generates. Each case is
/// planned as the engine would, so a pair that cannot run is refused
/// with the others before anything runs (or is sent to a cluster).
pub(crate) fn load(spec_path: &Path, root: Option<&Path>) -> Result<Sweep, CliError> {
    let root = crate::root::for_files(root, &[spec_path])?;
    let fs = RootedFilesystem { root, packaged: Some(&packaged::lookup) };
    Ok(Sweep::load_checked(spec_path, &fs, &plans)?)
}

/// [`load`] of a sweep file's text that is not on disk (the Python
/// package's dict): its bases resolve against `root`, which they must
/// lie under, as for a file in that folder.
pub(crate) fn parse(bytes: &[u8], display: &str, root: &Path) -> Result<Sweep, CliError> {
    let root = crate::root::for_files(Some(root), &[])?;
    let folder = root.dir().to_path_buf();
    let fs = RootedFilesystem { root, packaged: Some(&packaged::lookup) };
    Ok(Sweep::parse_checked(bytes, display, display, &folder, &fs, &plans)?)
}

/// The check that needs both files of a case: the engine can plan it.
fn plans(v: &vehron_config::VehicleConfig, t: &vehron_config::TestcaseConfig) -> Result<(), String> {
    vehron_engine::Plan::new(v, t).map(|_| ())
}

fn failed_cases(failed: u64, of: u64) -> Result<(), CliError> {
    if failed == 0 {
        return Ok(());
    }
    Err(CliError::run(format!("{failed} of {of} case(s) failed; each row of results.csv with status `failed` gives its error")))
}

pub(crate) fn sweep_error(e: vehron_sweep::SweepError) -> CliError {
    if e.is_input {
        CliError::input(e.message, e.hint)
    } else {
        CliError::output(e.message)
    }
}
