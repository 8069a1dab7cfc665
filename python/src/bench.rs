//! The Rust side of the Python benchmark (python/bench/bench.py): the
//! same load and in-memory run `vehron.run` makes, timed in Rust with no
//! Python object made, so the two are measured in one process.

use crate::inputs::{self, Given, Kind};
use crate::run::{self, Failure};
use pyo3::prelude::*;
use std::time::Instant;
use vehron_engine::Recorder;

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
                let loaded = inputs::load(&vehicle, &testcase, root.as_deref()).map_err(Failure::Load)?;
                // Each result is dropped after the clock is read, as a
                // `Run` outlives the call that made it.
                let (kept_columns, kept_rows);
                if columns {
                    kept_columns = Some(run::run_with_columns(&loaded.vehicle, &loaded.testcase)?);
                    kept_rows = None;
                } else {
                    let sim = run::simulation(&loaded.vehicle, &loaded.testcase)?;
                    kept_rows = Some(sim.run(Recorder::in_memory(), &mut |_, _| {}).map_err(|e| Failure::Model(e.to_string()))?);
                    kept_columns = None;
                }
                let took = start.elapsed().as_secs_f64();
                std::hint::black_box((&kept_columns, &kept_rows));
                Ok(took)
            })
            .collect::<Result<Vec<f64>, Failure>>()
    })
    .map_err(|e| e.into_py(py))
}
