//! Reading one case package: its summary, manifest, resolved
//! configuration and (if present) the plotted columns of its time series.

use crate::series::{self, Series};
use crate::CompareError;
use serde_json::{Map, Value};
use std::path::{Path, PathBuf};
use vehron_config::yaml::{self, Limits, Node};

/// What a comparison needs of one package.
#[derive(Debug)]
pub struct Package {
    /// As given on the command line.
    pub path: PathBuf,
    /// The package folder's own name (`case_..._001`).
    pub name: String,
    /// `summary.json`, an object.
    pub summary: Map<String, Value>,
    /// `manifest.json`, an object.
    pub manifest: Map<String, Value>,
    /// The resolved vehicle and testcase trees (`None`: the file is absent).
    pub vehicle: Option<Node>,
    pub testcase: Option<Node>,
    /// The plotted columns (`None`: the package has no time series).
    pub series: Option<Series>,
}

impl Package {
    /// Reads the package at `path`. A folder without `summary.json` or
    /// `manifest.json` is not a package; a file that does not parse is
    /// named with its line and column.
    pub fn read(path: &Path) -> Result<Package, CompareError> {
        let shown = path.display().to_string();
        if !path.is_dir() {
            let what = if path.exists() { "is not a folder" } else { "does not exist" };
            return Err(not_a_package(format!("{shown} {what}; a case package is a folder")));
        }
        let missing: Vec<&str> = ["summary.json", "manifest.json"].into_iter().filter(|f| !path.join(f).is_file()).collect();
        if !missing.is_empty() {
            return Err(not_a_package(format!("{shown} is not a case package: it has no {}", missing.join(" and no "))));
        }
        let summary = json_object(&path.join("summary.json"))?;
        let manifest = json_object(&path.join("manifest.json"))?;
        let vehicle = yaml_tree(&path.join("vehicle_resolved.yaml"))?;
        let testcase = yaml_tree(&path.join("testcase_resolved.yaml"))?;
        let csv = path.join("timeseries.csv");
        let series = if csv.is_file() { Some(series::read(&csv)?) } else { None };
        let name = path.canonicalize().ok().and_then(|p| p.file_name().map(|n| n.to_string_lossy().into_owned())).unwrap_or(shown);
        Ok(Package { path: path.to_path_buf(), name, summary, manifest, vehicle, testcase, series })
    }

    /// A top-level summary value.
    pub fn get(&self, key: &str) -> Option<&Value> {
        self.summary.get(key)
    }

    /// A top-level summary string, or `""`.
    pub fn text(&self, key: &str) -> &str {
        self.get(key).and_then(Value::as_str).unwrap_or("")
    }
}

fn not_a_package(message: String) -> CompareError {
    CompareError::input(message, Some("`vehron run` and `vehron run-example` write case packages (folders under output/cases/)".into()))
}

fn read_text(path: &Path) -> Result<String, CompareError> {
    let bytes = std::fs::read(path).map_err(|e| CompareError::input(format!("cannot read {}: {}", path.display(), vehron_config::io_reason(&e)), None))?;
    String::from_utf8(bytes).map_err(|e| CompareError::input(format!("{}: not UTF-8 text (byte {})", path.display(), e.utf8_error().valid_up_to()), None))
}

fn json_object(path: &Path) -> Result<Map<String, Value>, CompareError> {
    let text = read_text(path)?;
    match serde_json::from_str::<Value>(&text) {
        Ok(Value::Object(map)) => Ok(map),
        Ok(other) => Err(CompareError::input(format!("{}:1:1: expected a JSON object, found {}", path.display(), json_type(&other)), Some("was the file replaced or cut short?".into()))),
        Err(e) => {
            // serde_json ends its message with the position we lead with.
            let text = e.to_string();
            let reason = text.strip_suffix(&format!(" at line {} column {}", e.line(), e.column())).unwrap_or(&text);
            Err(CompareError::input(format!("{}:{}:{}: invalid JSON: {reason}", path.display(), e.line(), e.column()), Some("a package's files are written by vehron; was this one edited?".into())))
        }
    }
}

fn json_type(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "a list",
        Value::Object(_) => "an object",
    }
}

/// The tree of a resolved YAML file, `None` when the package has none.
fn yaml_tree(path: &Path) -> Result<Option<Node>, CompareError> {
    if !path.is_file() {
        return Ok(None);
    }
    let text = read_text(path)?;
    yaml::parse(&text, Limits::default()).map(Some).map_err(|e| CompareError::input(format!("{}:{}:{}: {}", path.display(), e.pos.line, e.pos.col, e.message), e.hint.clone()))
}
