//! The Rust side of the Python benchmark (python/bench/bench.py): the
//! same load and in-memory run `vehron.run` makes, timed in Rust with no
//! Python object made, so the two are measured in one process.

use crate::columns::ColumnSink;
use crate::inputs::{self, Given, Kind};
use pyo3::prelude::*;
use std::time::Instant;
use vehron_engine::{Recorder, Simulation, IN_MEMORY_ROW_CAP};

/// Seconds of each of `repeats` load + run: with its rows kept in memory
/// (`Recorder::in_memory`), or with `columns` into the Arrow columns
/// `vehron.run` gathers (no row kept).
#[pyfunction]
#[pyo3(signature = (vehicle, testcase, repeats, *, root = None, columns = false))]
pub fn _time_rust_run(py: Python<'_>, vehicle: &Bound<'_, PyAny>, testcase: &Bound<'_, PyAny>, repeats: usize, root: Option<std::path::PathBuf>, columns: bool) -> PyResult<Vec<f64>> {
    let vehicle = Given::from_py(vehicle, Kind::Vehicle)?;
    let testcase = Given::from_py(testcase, Kind::Testcase)?;
    py.detach(|| {
        (0..repeats)
            .map(|_| {
                let start = Instant::now();
                let loaded = inputs::load(&vehicle, &testcase, root.as_deref())?;
                let slots = vehron_cli::slots::Slots::new();
                let sim = Simulation::new(&loaded.vehicle, &loaded.testcase, &slots).map_err(|e| inputs::LoadError::Cli(vehron_cli::CliError::slot_load(e)))?;
                let failed = |e: String| inputs::LoadError::Cli(vehron_cli::CliError::run(e));
                if columns {
                    let mut sink = ColumnSink::new(sim.plan().dt_s, sim.extra_columns().len(), sim.max_rows(), IN_MEMORY_ROW_CAP);
                    let run = sim.run(Recorder::streamed(&mut sink), &mut |_, _| {}).map_err(|e| failed(e.to_string()))?;
                    let batch = sink.finish(&run).map_err(|e| failed(e.to_string()))?;
                    std::hint::black_box(&batch);
                } else {
                    let run = sim.run(Recorder::in_memory(), &mut |_, _| {}).map_err(|e| failed(e.to_string()))?;
                    std::hint::black_box(&run);
                }
                Ok(start.elapsed().as_secs_f64())
            })
            .collect::<Result<Vec<f64>, inputs::LoadError>>()
    })
    .map_err(|e| e.into_py(py))
}
