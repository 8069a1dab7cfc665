//! The Rust side of the Python benchmark (python/bench/bench.py): the
//! same load and in-memory run `vehron.run` makes, timed in Rust with no
//! Python object made, so the two are measured in one process.

use crate::inputs::{self, Given, Kind};
use pyo3::prelude::*;
use std::time::Instant;
use vehron_engine::{Recorder, Simulation};

/// Seconds of each of `repeats` load + run (rows kept in memory), and
/// with `columns` also the Arrow arrays `vehron.run` builds from them.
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
                let run = sim.run(Recorder::in_memory(), &mut |_, _| {}).map_err(|e| inputs::LoadError::Cli(vehron_cli::CliError::run(e.to_string())))?;
                if columns {
                    let batch = crate::columns::record_batch(&run).map_err(|e| inputs::LoadError::Cli(vehron_cli::CliError::run(e.to_string())))?;
                    std::hint::black_box(&batch);
                }
                std::hint::black_box(&run);
                Ok(start.elapsed().as_secs_f64())
            })
            .collect::<Result<Vec<f64>, inputs::LoadError>>()
    })
    .map_err(|e| e.into_py(py))
}
