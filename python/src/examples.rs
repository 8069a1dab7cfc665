//! The packaged examples and model inspection.

use crate::{errors, to_py};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// The packaged examples by name, as `vehron list-examples` lists them:
/// `{"vehicles": [...], "testcases": [...]}`. Each name runs as it is
/// (`vehron.run("case_a_compact_fastback_84kwh", "wltc_class3b")`).
#[pyfunction]
pub fn list_examples(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("vehicles", vehron_cli::embed::packaged_stems("vehicles"))?;
    d.set_item("testcases", vehron_cli::embed::packaged_stems("testcases"))?;
    Ok(d)
}

/// A packaged vehicle or testcase as a dict: an editable copy to pass
/// to `vehron.run`. Its file references (drive cycles, models, tables)
/// are found among the packaged files when no such file is on disk.
#[pyfunction]
pub fn example<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
    let found = vehron_cli::embed::find_packaged("vehicles", name).or_else(|| vehron_cli::embed::find_packaged("testcases", name));
    let Some((file, bytes)) = found else {
        let all: Vec<&str> = vehron_cli::embed::packaged_stems("vehicles").into_iter().chain(vehron_cli::embed::packaged_stems("testcases")).collect();
        return Err(errors::bad_argument(py, "example", format!("no packaged vehicle or testcase named `{name}`"), &format!("available: {}", all.join(", "))));
    };
    let tree = vehron_config::parse_config_tree(bytes, &format!("packaged:{file}")).map_err(|e| errors::config_error(py, &e))?;
    to_py::yaml_to_py(py, &tree)
}

/// What `vehron model inspect --json` prints for a `.wasm` model (a
/// path, or a packaged model's file name), as a dict: file, sha256,
/// size_bytes, package, world, version, slot, model, uses_wasi, exports,
/// imports, params, channels, signer (None when unsigned).
#[pyfunction]
pub fn inspect_model(py: Python<'_>, path: PathBuf) -> PyResult<Bound<'_, PyAny>> {
    let v = py.detach(|| vehron_cli::embed::inspect_model(&path)).map_err(|e| errors::cli_error(py, &e))?;
    to_py::json_to_py(py, &v)
}
