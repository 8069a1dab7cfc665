//! Loading VEHRON configuration: vehicle and testcase YAML, drive cycles
//! and motor maps, each checked at load time with located diagnostics.
//!
//! - [`load_vehicle`] / [`load_testcase`] give a [`VehicleConfig`] and a
//!   [`TestcaseConfig`], or a [`ConfigError`] listing every problem.
//! - [`yaml`] is the bounded YAML tree (duplicate keys, alias budget,
//!   depth and size limits); [`schema`] declares fields once for reading,
//!   resolved output and JSON Schema ([`json_schema`]).
//! - [`cycle`] and [`motor_map`] read the CSV inputs.
//! - [`pair`] locates errors that need both files (checked when a run is
//!   planned).

pub mod battery_checks;
pub mod bounded;
pub mod choice;
pub mod cycle;
pub mod dc_curve;
pub mod defaults;
pub mod diag;
pub mod emit;
pub mod files;
pub mod json_schema;
pub mod load_testcase;
pub mod load_vehicle;
pub mod motor_map;
pub mod pair;
pub mod params;
pub mod replay;
pub mod schema;
pub mod section_macro;
pub mod testcase;
pub mod text_rules;
pub mod thermo_check;
pub mod trust;
pub mod vehicle;
pub mod yaml;

pub use bounded::{read_bounded, InputKind, MAX_CYCLE_CSV_BYTES, MAX_MOTOR_MAP_BYTES, MAX_PARAM_TABLE_BYTES, MAX_WASM_BYTES, MAX_YAML_BYTES};
pub use choice::RegenPath;
pub use choice::{BatteryKind, ChargingMode, HvacKind, MotorKind, Powertrain, RoadLoadKind, RouteMode, TyreKind};
pub use cycle::{parse_cycle, DriveCycle, GradeProfile};
pub use dc_curve::{parse_dc_curve, DcCurve};
pub use diag::{ConfigError, Diagnostic, Diags, Severity};
pub use files::{FileError, FileSource, Filesystem, InputFile, Lookup, Resolved, Root, RootedFilesystem};
pub use load_testcase::{load_testcase, parse_testcase, parse_testcase_tree, TestcaseConfig};
pub use load_vehicle::{load_vehicle, parse_vehicle, parse_vehicle_tree, BatteryChoice, HvacChoice, MotorChoice, VehicleConfig, WasmRef};
pub use motor_map::{parse_motor_map, MotorMap};
pub use pair::PairCheck;
pub use params::{parse_param_file, parse_table_csv, ParamMap};
pub use replay::{Recorded, Replay};

use yaml::{Limits, Node, Pos, Value};

/// Reads a vehicle or testcase file: a regular file of at most
/// [`MAX_YAML_BYTES`], refused before it is read whole.
pub fn read_config_file(path: &std::path::Path, display: &str) -> Result<Vec<u8>, ConfigError> {
    read_bounded(path, InputKind::Yaml).map_err(|e| ConfigError::single(display, None, "", e.message, e.hint))
}

pub fn io_reason(e: &std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::NotFound => "no such file".into(),
        std::io::ErrorKind::PermissionDenied => "permission denied".into(),
        _ => e.to_string(),
    }
}

/// The YAML tree of a vehicle or testcase file, with the limits and
/// checks [`parse_vehicle`] applies before reading it: for callers that
/// load one file many times with edits ([`parse_vehicle_tree`]).
pub fn parse_config_tree(bytes: &[u8], display: &str) -> Result<Node, ConfigError> {
    parse_root(bytes, display, Limits::default())
}

pub(crate) fn parse_root(bytes: &[u8], display: &str, limits: Limits) -> Result<Node, ConfigError> {
    let text = std::str::from_utf8(bytes)
        .map_err(|e| ConfigError::single(display, None, "", format!("is not UTF-8 text (invalid byte at offset {})", e.valid_up_to()), Some("save the file as UTF-8".into())))?;
    let root = yaml::parse(text, limits).map_err(|e| ConfigError::single(display, Some(e.pos), "", e.message, e.hint))?;
    match root.value {
        Value::Map(_) => Ok(root),
        Value::Null => Err(ConfigError::single(display, None, "", "the file is empty", Some("a config file is a YAML mapping of sections; `vehron init` writes an example".into()))),
        _ => Err(ConfigError::single(display, Some(root.pos), "", format!("expected a mapping of sections at the top level, found {}", root.type_name()), None)),
    }
}

/// Refuses a testcase passed as a vehicle and vice versa, with the fix.
pub(crate) fn check_file_kind(root: &Node, d: &mut Diags, kind: &str, own: &[&str], other: &[&str], flag: &str) -> Result<(), ConfigError> {
    let Value::Map(entries) = &root.value else { return Ok(()) };
    let has = |names: &[&str]| entries.iter().any(|(k, _)| names.contains(&k.name.as_str()));
    if has(other) && !has(&own[..1]) {
        let found: Vec<&str> = entries.iter().map(|(k, _)| k.name.as_str()).filter(|k| other.contains(k)).collect();
        d.error(
            Some(Pos { line: 1, col: 1 }),
            "",
            format!("this is not a {kind} file: it has the section(s) {}", found.join(", ")),
            Some(format!("this looks like the other kind of file; pass it with {flag}")),
        );
        return Err(ConfigError { diagnostics: std::mem::take(&mut d.items) });
    }
    Ok(())
}

pub(crate) fn section_node<'a>(root: &'a Node, name: &str) -> Option<&'a Node> {
    match &root.value {
        Value::Map(entries) => entries.iter().find(|(k, _)| k.name == name).map(|(_, v)| v),
        _ => None,
    }
}

pub(crate) fn key_pos(node: Option<&Node>, key: &str) -> Option<Pos> {
    match node.map(|n| &n.value) {
        Some(Value::Map(entries)) => entries.iter().find(|(k, _)| k.name == key).map(|(k, _)| k.pos),
        _ => None,
    }
}

/// The YAML tree of a loaded config file, parsed again. Problems found
/// after loading (a vehicle and testcase together, a run's size) still
/// name a line this way, so loading keeps no position tables.
pub fn reparse(file: &InputFile) -> Option<Node> {
    yaml::parse(std::str::from_utf8(&file.bytes).ok()?, Limits::default()).ok()
}

/// The key and value at `path` (keys of nested mappings) under `root`.
pub fn entry<'a>(root: &'a Node, path: &[&str]) -> Option<(Pos, &'a Node)> {
    let (last, parents) = path.split_last()?;
    let mut node = root;
    for name in parents {
        node = section_node(node, name)?;
    }
    match &node.value {
        Value::Map(entries) => entries.iter().find(|(k, _)| k.name == *last).map(|(k, v)| (k.pos, v)),
        _ => None,
    }
}

/// A file a YAML key names, resolved and read: pushed onto `inputs`
/// (its index returned), with a warning when a compatibility lookup found
/// it, or an error at the key when it cannot be used.
pub(crate) struct Reference<'a> {
    pub files: &'a dyn FileSource,
    pub base_dir: &'a std::path::Path,
    /// `drive_cycle`, `motor_map`, `wasm` or `param_table`.
    pub kind: &'a str,
    pub role: String,
    pub pos: Option<Pos>,
    pub yaml_path: &'a str,
    /// Hint for a file that is not found.
    pub hint: &'a str,
}

impl Reference<'_> {
    /// [`Reference::read`], then `parse(text, display)` of the file's bytes;
    /// the parser's diagnostics join `d`.
    pub fn read_parsed<T>(self, rel: &str, d: &mut Diags, inputs: &mut Vec<InputFile>, parse: impl FnOnce(&str, &str) -> Result<T, ConfigError>) -> Option<T> {
        let at = self.read(rel, d, inputs)?;
        let input = &inputs[at];
        match parse(&String::from_utf8_lossy(&input.bytes), &input.display) {
            Ok(x) => Some(x),
            Err(e) => {
                d.items.extend(e.diagnostics);
                None
            }
        }
    }

    pub fn read(self, rel: &str, d: &mut Diags, inputs: &mut Vec<InputFile>) -> Option<usize> {
        match self.files.resolve(self.base_dir, rel, self.kind) {
            Ok(r) => {
                if let Some((message, hint)) = files::fallback_warning(rel, &d.file, &r) {
                    d.warn(self.pos, self.yaml_path, message, Some(hint));
                }
                inputs.push(InputFile { role: self.role, display: r.display, path: r.path, lookup: r.lookup, bytes: r.bytes });
                Some(inputs.len() - 1)
            }
            Err(e) => {
                d.error(self.pos, self.yaml_path, e.message, Some(e.hint.unwrap_or_else(|| self.hint.to_string())));
                None
            }
        }
    }
}

/// The record of a vehicle or testcase file itself.
pub(crate) fn named_input(role: &str, display: &str, bytes: &[u8], files: &dyn FileSource) -> InputFile {
    let lookup = if display.starts_with("packaged:") { files::Lookup::Packaged } else { files::Lookup::CommandLine };
    InputFile { role: role.into(), display: display.into(), path: files.record(std::path::Path::new(display)), lookup, bytes: bytes.to_vec() }
}
