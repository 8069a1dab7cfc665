//! `vehron.run`: load a pair, run it with the rows kept in memory, and
//! hold the result for Python (summary, warnings, the time series as an
//! Arrow batch, the case package on demand).

use crate::columns::ColumnSink;
use crate::inputs::{self, Given, Kind, LoadError};
use crate::{errors, to_py};
use arrow_array::RecordBatch;
use arrow_pyarrow::ToPyArrow;
use pyo3::prelude::*;
use std::path::{Path, PathBuf};
use vehron_case::CaseInputs;
use vehron_config::{TestcaseConfig, VehicleConfig};
use vehron_engine::{Recorder, RunResult, Simulation, IN_MEMORY_ROW_CAP};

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
pub(crate) enum Failure {
    Load(LoadError),
    Model(String),
}

impl Failure {
    pub(crate) fn into_py(self, py: Python<'_>) -> PyErr {
        match self {
            Failure::Load(e) => e.into_py(py),
            Failure::Model(m) => errors::model_error(py, m),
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
    let (run, batch) = run_with_columns(&v, &t)?;
    let mut core = RunCore { vehicle: v, testcase: t, run, batch, package: None };
    if let Some(dir) = output {
        core.package = Some(write(&core, dir)?);
    }
    Ok(core)
}

/// The engine for a loaded pair, its slots filled as the command fills them.
pub(crate) fn simulation(v: &VehicleConfig, t: &TestcaseConfig) -> Result<Simulation, Failure> {
    let slots = vehron_cli::slots::Slots::new();
    Simulation::new(v, t, &slots).map_err(|e| Failure::Load(LoadError::Cli(vehron_cli::CliError::slot_load(e))))
}

/// Runs a loaded pair with its time series gathered into Arrow columns.
pub(crate) fn run_with_columns(v: &VehicleConfig, t: &TestcaseConfig) -> Result<(RunResult, RecordBatch), Failure> {
    let sim = simulation(v, t)?;
    let mut sink = ColumnSink::new(sim.plan().dt_s, sim.extra_columns().len(), sim.max_rows(), IN_MEMORY_ROW_CAP);
    let mut run = sim.run(Recorder::streamed(&mut sink), &mut |_, _| {}).map_err(|e| Failure::Model(e.to_string()))?;
    if sink.truncated() {
        run.warnings.push(format!("the time series in memory holds the first {IN_MEMORY_ROW_CAP} rows only (the summary covers the whole run; write_package writes every row)"));
    }
    let batch = sink.finish(&run).map_err(|e| Failure::Model(format!("cannot build the time-series table: {e}")))?;
    Ok((run, batch))
}

/// The case package, written as `vehron run` writes it: the pair is run
/// again (the same bytes: runs are deterministic) with its time series
/// streamed into the package, so no row needs to be kept in memory.
fn write(core: &RunCore, parent: &Path) -> Result<PathBuf, Failure> {
    vehron_cli::embed::run_and_package(&core.vehicle, &core.testcase, parent, &mut |_, _| {}).map(|(_, dir)| dir).map_err(|e| Failure::Load(LoadError::Cli(e)))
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
    fn write_package(&self, py: Python<'_>, parent: PathBuf) -> PyResult<PathBuf> {
        py.detach(|| write(self, &parent)).map_err(|f| f.into_py(py))
    }
}
