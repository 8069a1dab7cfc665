//! The native half of the `vehron` Python package: the engine, loaders
//! and case writer of the command line, called in-process. The Python
//! half (`vehron/__init__.py`) wraps these in `Run`, lazy pyarrow /
//! pandas / polars conversion and docstrings.

mod bench;
mod columns;
mod errors;
mod examples;
mod inputs;
mod run;
mod sweep;
mod to_py;

use pyo3::prelude::*;

#[pymodule]
fn _vehron(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(examples::list_examples, m)?)?;
    m.add_function(wrap_pyfunction!(examples::example, m)?)?;
    m.add_function(wrap_pyfunction!(examples::inspect_model, m)?)?;
    m.add_function(wrap_pyfunction!(bench::_time_rust_run, m)?)?;
    m.add_class::<run::RunCore>()?;
    m.add_class::<sweep::SweepCore>()?;
    m.add("VehronError", py.get_type::<errors::VehronError>())?;
    m.add("ConfigError", py.get_type::<errors::ConfigError>())?;
    m.add("ModelError", py.get_type::<errors::ModelError>())?;
    m.add("OutputError", py.get_type::<errors::OutputError>())?;
    Ok(())
}
