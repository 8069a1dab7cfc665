//! Python exceptions for every way a call can fail, each carrying the
//! located message the command prints and, as attributes, where the
//! problem is: `file`, `line`, `column`, `yaml_path`, `hint` (None when
//! not known) and, for a configuration, every finding in `diagnostics`.

use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use vehron_cli::CliError;
use vehron_config::{Diagnostic, Severity};

pyo3::create_exception!(vehron, VehronError, PyException, "Base class of every error the engine raises.");
pyo3::create_exception!(vehron, ConfigError, VehronError, "A vehicle, testcase, sweep file or data file is wrong (the CLI's exit code 2).");
pyo3::create_exception!(vehron, ModelError, VehronError, "A model failed while loading or during the run: a guest trap, an error it returned, an invalid output (exit code 1).");
pyo3::create_exception!(vehron, OutputError, VehronError, "A case package or sweep table could not be written (exit code 3).");

/// Where an error points, when it points somewhere.
#[derive(Default)]
struct Location<'a> {
    file: Option<&'a str>,
    line: Option<u32>,
    column: Option<u32>,
    yaml_path: Option<&'a str>,
    hint: Option<&'a str>,
}

impl<'a> Location<'a> {
    fn of(d: &'a Diagnostic) -> Self {
        Self { file: Some(&d.file), line: d.pos.map(|p| p.line), column: d.pos.map(|p| p.col), yaml_path: Some(d.yaml_path.as_str()).filter(|p| !p.is_empty()), hint: d.hint.as_deref() }
    }
}

/// The exception of class `E` with `message` and the location attributes.
fn raise<E: pyo3::PyTypeInfo>(py: Python<'_>, message: String, at: Location<'_>, diagnostics: Option<&[Diagnostic]>) -> PyErr {
    let err = PyErr::new::<E, _>(message);
    let value = err.value(py);
    let set = |name: &str, v: Bound<'_, PyAny>| {
        let _ = value.setattr(name, v);
    };
    set("file", at.file.into_pyobject(py).expect("str").into_any());
    set("line", at.line.into_pyobject(py).expect("int").into_any());
    set("column", at.column.into_pyobject(py).expect("int").into_any());
    set("yaml_path", at.yaml_path.into_pyobject(py).expect("str").into_any());
    set("hint", at.hint.into_pyobject(py).expect("str").into_any());
    let list: Vec<Bound<'_, PyDict>> = diagnostics.unwrap_or(&[]).iter().filter_map(|d| diagnostic_dict(py, d).ok()).collect();
    if let Ok(l) = list.into_pyobject(py) {
        set("diagnostics", l.into_any());
    }
    err
}

fn diagnostic_dict<'py>(py: Python<'py>, d: &Diagnostic) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("severity", if d.severity == Severity::Error { "error" } else { "warning" })?;
    let at = Location::of(d);
    out.set_item("file", at.file)?;
    out.set_item("line", at.line)?;
    out.set_item("column", at.column)?;
    out.set_item("yaml_path", at.yaml_path)?;
    out.set_item("message", &d.message)?;
    out.set_item("hint", at.hint)?;
    Ok(out)
}

/// A configuration refused at load: located at its first error, every
/// finding in `diagnostics`, the whole report as the message.
pub fn config_error(py: Python<'_>, e: &vehron_config::ConfigError) -> PyErr {
    let first = e.errors().next();
    raise::<ConfigError>(py, e.to_string(), first.map(Location::of).unwrap_or_default(), Some(&e.diagnostics))
}

/// An error as the command reports it, by the exit code it maps to.
pub fn cli_error(py: Python<'_>, e: &CliError) -> PyErr {
    let at = Location { hint: e.hint.as_deref(), ..Default::default() };
    let message = e.message.strip_prefix("error: ").unwrap_or(&e.message).to_string();
    match e.code {
        vehron_cli::embed::EXIT_INPUT => raise::<ConfigError>(py, message, at, None),
        vehron_cli::embed::EXIT_OUTPUT => raise::<OutputError>(py, message, at, None),
        _ => raise::<ModelError>(py, message, at, None),
    }
}

/// Something the caller passed that is not a vehicle, testcase or path.
pub fn bad_argument(py: Python<'_>, what: &str, message: String, hint: &str) -> PyErr {
    raise::<ConfigError>(py, format!("{what}: {message}"), Location { file: Some(what), hint: Some(hint), ..Default::default() }, None)
}

/// A failure the engine reports for a run or a model.
pub fn model_error(py: Python<'_>, message: String) -> PyErr {
    raise::<ModelError>(py, message, Location::default(), None)
}
