//! `vehron.sweep`: a sweep file (a path or a dict) through the same
//! loader, checks and runner as `vehron sweep`, into an output folder.

use crate::inputs::LoadError;
use crate::{errors, to_py};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::{Path, PathBuf};
use vehron_engine::SlotFactory;
use vehron_sweep::{RunOptions, Shard, Sweep};

/// What the Python side gets back: the folder and the counts.
#[pyclass(frozen, module = "vehron._vehron", name = "SweepCore", get_all)]
pub struct SweepCore {
    output: PathBuf,
    total: u64,
    ok: u64,
    failed: u64,
    resumed: u64,
    warnings: Vec<String>,
}

enum Spec {
    File(PathBuf),
    Text(String),
}

#[pyfunction]
#[pyo3(signature = (spec, output, *, jobs = 0, root = None, shard = None))]
pub fn sweep(py: Python<'_>, spec: &Bound<'_, PyAny>, output: PathBuf, jobs: usize, root: Option<PathBuf>, shard: Option<String>) -> PyResult<SweepCore> {
    let spec = if let Ok(d) = spec.cast::<PyDict>() {
        Spec::Text(vehron_config::emit::to_yaml(&to_py::dict_to_json(d, "sweep")?))
    } else {
        Spec::File(
            spec.extract::<PathBuf>()
                .map_err(|_| errors::bad_argument(py, "sweep", "expected a sweep file path or a dict".into(), "pass the path of a sweep YAML file, or a dict with a top-level `sweep:` key"))?,
        )
    };
    py.detach(|| execute(&spec, &output, jobs, root.as_deref(), shard.as_deref())).map_err(|e| e.into_py(py))
}

fn execute(spec: &Spec, output: &Path, jobs: usize, root: Option<&Path>, shard: Option<&str>) -> Result<SweepCore, LoadError> {
    let cli = LoadError::Cli;
    let shard = shard.map_or(Ok(Shard::ALL), Shard::parse).map_err(|e| cli(vehron_cli::CliError::input(format!("shard: {e}"), Some("shard=\"0/4\" runs the first of four shards".into()))))?;
    let sweep: Sweep = match spec {
        Spec::File(p) => vehron_cli::embed::load_sweep(p, root).map_err(cli)?,
        Spec::Text(yaml) => {
            let here = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
            vehron_cli::embed::parse_sweep(yaml.as_bytes(), "<sweep dict>", root.unwrap_or(&here)).map_err(cli)?
        }
    };
    let outputs = sweep.outputs();
    let identity = sweep.identity(env!("CARGO_PKG_VERSION"));
    let opts = RunOptions { jobs, shard, packages: outputs.packages, timeseries: outputs.timeseries, ..RunOptions::new(output, &identity) };
    let factory = || Box::new(vehron_cli::slots::Slots::new()) as Box<dyn SlotFactory>;
    let r = vehron_sweep::run(&sweep, &opts, &factory, &mut |_, _| {}).map_err(|e| cli(vehron_cli::embed::sweep_error(e)))?;
    Ok(SweepCore { output: r.output, total: r.counts.shard, ok: r.counts.ok, failed: r.counts.failed, resumed: r.resumed, warnings: sweep.warnings().iter().map(ToString::to_string).collect() })
}
