//! The packaged examples and model inspection.

use crate::{errors, to_py};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// `{"vehicles": [...], "testcases": [...]}`, as `vehron list-examples`.
#[pyfunction]
pub fn list_examples(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("vehicles", vehron_cli::embed::packaged_stems("vehicles"))?;
    d.set_item("testcases", vehron_cli::embed::packaged_stems("testcases"))?;
    Ok(d)
}

/// A packaged vehicle or testcase as a dict (an editable copy).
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

/// What `vehron model inspect --json` prints, as a dict.
#[pyfunction]
pub fn inspect_model(py: Python<'_>, path: PathBuf) -> PyResult<Bound<'_, PyAny>> {
    let v = py.detach(|| vehron_cli::embed::inspect_model(&path)).map_err(|e| errors::cli_error(py, &e))?;
    to_py::json_to_py(py, &v)
}
