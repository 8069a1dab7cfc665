//! What `vehron.run` accepts for a vehicle or a testcase: a path, YAML
//! text, a dict, or the name of a packaged example; and how each is
//! loaded through the same loader as a file named on the command line.

use crate::errors;
use crate::to_py;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use std::path::{Path, PathBuf};
use vehron_config::{ConfigError, FileSource, RootedFilesystem, TestcaseConfig, VehicleConfig};

/// One input, read off the Python object while the GIL is held.
pub enum Given {
    File(PathBuf),
    /// YAML text (a `str` with a line break, or a dict written as YAML);
    /// `display` names it in messages (`<vehicle dict>`).
    Text {
        display: String,
        yaml: String,
    },
    /// A bare name that is no file here but a packaged example.
    Packaged {
        name: &'static str,
        bytes: &'static [u8],
    },
}

#[derive(Clone, Copy, PartialEq)]
pub enum Kind {
    Vehicle,
    Testcase,
}

impl Kind {
    pub fn word(self) -> &'static str {
        match self {
            Kind::Vehicle => "vehicle",
            Kind::Testcase => "testcase",
        }
    }

    fn folder(self) -> &'static str {
        match self {
            Kind::Vehicle => "vehicles",
            Kind::Testcase => "testcases",
        }
    }
}

impl Given {
    /// Reads `obj`: a dict, a `str` (YAML text when it has a line break,
    /// else a path or a packaged name) or an `os.PathLike`.
    pub fn from_py(obj: &Bound<'_, PyAny>, kind: Kind) -> PyResult<Self> {
        let py = obj.py();
        let what = kind.word();
        if let Ok(d) = obj.cast::<PyDict>() {
            let tree = to_py::dict_to_json(d, what)?;
            return Ok(Given::Text { display: format!("<{what} dict>"), yaml: vehron_config::emit::to_yaml(&tree) });
        }
        if let Ok(s) = obj.cast::<PyString>() {
            let s = s.to_cow()?;
            if s.contains('\n') {
                return Ok(Given::Text { display: format!("<{what} text>"), yaml: s.to_string() });
            }
            return Ok(Self::named(Path::new(s.as_ref()), kind));
        }
        match obj.extract::<PathBuf>() {
            Ok(p) => Ok(Given::File(p)),
            Err(_) => Err(errors::bad_argument(
                py,
                what,
                format!("expected a path, YAML text or a dict, got {}", obj.get_type().name().map_or_else(|_| "?".into(), |n| n.to_string())),
                "pass a file path, a dict as yaml.safe_load gives, or vehron.example(NAME)",
            )),
        }
    }

    /// A path, or the packaged example of that name when it is a bare
    /// name (no folder, no `.yaml`) and no such file exists.
    fn named(p: &Path, kind: Kind) -> Self {
        let bare = p.to_str().filter(|n| !n.contains(['/', '\\']) && !n.ends_with(".yaml") && !n.ends_with(".yml"));
        if let Some(name) = bare {
            if std::fs::symlink_metadata(p).is_err() {
                if let Some((name, bytes)) = vehron_cli::embed::find_packaged(kind.folder(), name) {
                    return Given::Packaged { name, bytes };
                }
            }
        }
        Given::File(p.to_path_buf())
    }

    fn file(&self) -> Option<&Path> {
        match self {
            Given::File(p) => Some(p),
            _ => None,
        }
    }
}

/// A loaded pair, as `vehron run` would load it.
pub struct Loaded {
    pub vehicle: VehicleConfig,
    pub testcase: TestcaseConfig,
}

/// An error of loading, before it becomes a Python exception (which
/// needs the GIL the load runs without).
pub enum LoadError {
    Config(ConfigError),
    Cli(vehron_cli::CliError),
}

impl LoadError {
    pub fn into_py(self, py: Python<'_>) -> PyErr {
        match self {
            LoadError::Config(e) => errors::config_error(py, &e),
            LoadError::Cli(e) => errors::cli_error(py, &e),
        }
    }
}

/// Loads both inputs. Referenced files must lie under the root: `root`
/// when given, else the nearest folder holding the named files and, for
/// text and dicts, the current folder their references resolve against.
pub fn load(vehicle: &Given, testcase: &Given, root: Option<&Path>) -> Result<Loaded, LoadError> {
    let here = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
    let texts_resolve_in = root.map_or_else(|| here.clone(), Path::to_path_buf);
    let placeholder = here.join("<text>");
    let mut named: Vec<&Path> = [vehicle, testcase].iter().filter_map(|g| g.file()).collect();
    let has_text = [vehicle, testcase].iter().any(|g| matches!(g, Given::Text { .. }));
    if has_text && root.is_none() {
        named.push(&placeholder);
    }
    let root = vehron_cli::embed::root_for_files(root, &named).map_err(LoadError::Cli)?;
    let fs = RootedFilesystem { root, packaged: Some(&vehron_cli::embed::packaged_lookup) };
    let vehicle = match vehicle {
        Given::File(p) => vehron_config::load_vehicle(p, &fs),
        Given::Text { display, yaml } => vehron_config::parse_vehicle(yaml.as_bytes(), display, &texts_resolve_in, &fs),
        Given::Packaged { name, bytes } => vehron_config::parse_vehicle(bytes, &format!("packaged:{name}"), Path::new(""), packaged_only()),
    }
    .map_err(LoadError::Config)?;
    let testcase = match testcase {
        Given::File(p) => vehron_config::load_testcase(p, &fs),
        Given::Text { display, yaml } => vehron_config::parse_testcase(yaml.as_bytes(), display, &texts_resolve_in, &fs),
        Given::Packaged { name, bytes } => vehron_config::parse_testcase(bytes, &format!("packaged:{name}"), Path::new(""), packaged_only()),
    }
    .map_err(LoadError::Config)?;
    Ok(Loaded { vehicle, testcase })
}

/// A packaged example reads its data from the package only, as
/// `vehron run-example` does.
fn packaged_only() -> &'static dyn FileSource {
    &vehron_cli::embed::PackagedOnly
}
