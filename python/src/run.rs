//! `vehron.run`: load a pair, run it with the rows kept in memory, and
//! hold the result for Python (summary, warnings, the time series as an
//! Arrow batch, the case package on demand).

use crate::inputs::{self, Given, Kind, LoadError};
use crate::{columns, errors, to_py};
use arrow_array::RecordBatch;
use arrow_pyarrow::ToPyArrow;
use pyo3::prelude::*;
use std::path::{Path, PathBuf};
use vehron_case::{CaseInputs, WriteOptions};
use vehron_config::{TestcaseConfig, VehicleConfig};
use vehron_engine::{Recorder, RunResult, Simulation};

const PROGRAM_VERSION: &str = env!("CARGO_PKG_VERSION");

/// A finished run. Python's `vehron.Run` wraps it.
#[pyclass(frozen, module = "vehron._vehron", name = "RunCore")]
pub struct RunCore {
    vehicle: VehicleConfig,
    testcase: TestcaseConfig,
    run: RunResult,
    batch: RecordBatch,
    /// The case package written by `output=`, if any.
    #[pyo3(get)]
    package: Option<PathBuf>,
}

/// Why a run did not finish, before it becomes an exception.
enum Failure {
    Load(LoadError),
    Model(String),
    Output(vehron_case::CaseError),
    Input(String),
}

impl Failure {
    fn into_py(self, py: Python<'_>) -> PyErr {
        match self {
            Failure::Load(e) => e.into_py(py),
            Failure::Model(m) => errors::model_error(py, m),
            Failure::Output(e) => errors::output_error(py, &e),
            Failure::Input(m) => errors::cli_error(py, &vehron_cli::CliError::input(m, None)),
        }
    }
}

impl RunCore {
    fn inputs(&self) -> CaseInputs<'_> {
        CaseInputs { vehicle: &self.vehicle, testcase: &self.testcase, program_version: PROGRAM_VERSION }
    }
}

/// Loads and runs a pair without the GIL, writing the package when asked.
fn execute(vehicle: &Given, testcase: &Given, root: Option<&Path>, output: Option<&Path>) -> Result<RunCore, Failure> {
    let loaded = inputs::load(vehicle, testcase, root).map_err(Failure::Load)?;
    let (v, t) = (loaded.vehicle, loaded.testcase);
    let slots = vehron_cli::slots::Slots::new();
    let sim = Simulation::new(&v, &t, &slots).map_err(|e| Failure::Load(LoadError::Cli(vehron_cli::CliError::slot_load(e))))?;
    let run = sim.run(Recorder::in_memory(), &mut |_, _| {}).map_err(|e| Failure::Model(e.to_string()))?;
    let batch = columns::record_batch(&run).map_err(|e| Failure::Model(format!("cannot build the time-series table: {e}")))?;
    let mut core = RunCore { vehicle: v, testcase: t, run, batch, package: None };
    if let Some(dir) = output {
        core.package = Some(write(&core, dir, true)?);
    }
    Ok(core)
}

/// The case package, as `vehron run` writes it (the time series from the
/// rows in memory; the same bytes as the streamed file).
fn write(core: &RunCore, parent: &Path, plots: bool) -> Result<PathBuf, Failure> {
    if let Some(outer) = vehron_case::enclosing_package(parent) {
        return Err(Failure::Input(format!("the output folder {} is inside the case package {}; write new packages beside it", parent.display(), outer.display())));
    }
    if core.run.rows_truncated {
        return Err(Failure::Input(format!("the run kept only its first {} rows in memory; run it with the command line to write its whole time series", core.run.rows.len())));
    }
    let opts = WriteOptions { created: Some(vehron_cli::slots::now_rfc3339()), no_plots: !plots };
    vehron_case::write_case(parent, &core.inputs(), &core.run, &opts).map_err(Failure::Output)
}

#[pyfunction]
#[pyo3(signature = (vehicle, testcase, *, output = None, root = None))]
pub fn run(py: Python<'_>, vehicle: &Bound<'_, PyAny>, testcase: &Bound<'_, PyAny>, output: Option<PathBuf>, root: Option<PathBuf>) -> PyResult<RunCore> {
    let vehicle = Given::from_py(vehicle, Kind::Vehicle)?;
    let testcase = Given::from_py(testcase, Kind::Testcase)?;
    py.detach(|| execute(&vehicle, &testcase, root.as_deref(), output.as_deref())).map_err(|f| f.into_py(py))
}

#[pymethods]
impl RunCore {
    /// `summary.json` as a dict.
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py::json_to_py(py, &vehron_case::summary_json(&self.inputs(), &self.run))
    }

    /// The loaders' warnings (located, as the command prints them), then
    /// the run's own notes.
    fn warnings(&self) -> Vec<String> {
        self.vehicle.warnings.iter().chain(&self.testcase.warnings).map(ToString::to_string).chain(self.run.warnings.iter().cloned()).collect()
    }

    /// The time series as a `pyarrow.RecordBatch` (imports pyarrow).
    fn timeseries_batch<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.batch.to_pyarrow(py)
    }

    /// Rows of the time series.
    fn rows(&self) -> usize {
        self.batch.num_rows()
    }

    /// Writes the case package under `parent` and returns its folder.
    #[pyo3(signature = (parent, *, plots = true))]
    fn write_package(&self, py: Python<'_>, parent: PathBuf, plots: bool) -> PyResult<PathBuf> {
        py.detach(|| write(self, &parent, plots)).map_err(|f| f.into_py(py))
    }
}
