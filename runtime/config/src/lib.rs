//! Loading VEHRON configuration: vehicle and testcase YAML, drive cycles
//! and motor maps, each checked at load time with located diagnostics.
//!
//! - [`load_vehicle`] / [`load_testcase`] give a [`VehicleConfig`] and a
//!   [`TestcaseConfig`], or a [`ConfigError`] listing every problem.
//! - [`yaml`] is the bounded YAML tree (duplicate keys, alias budget,
//!   depth and size limits); [`schema`] declares fields once for reading,
//!   resolved output and JSON Schema ([`json_schema`]).
//! - [`cycle`] and [`motor_map`] read the CSV inputs.

pub mod cycle;
pub mod diag;
pub mod emit;
pub mod files;
pub mod json_schema;
pub mod load_testcase;
pub mod load_vehicle;
pub mod motor_map;
pub mod schema;
pub mod testcase;
pub mod text_rules;
pub mod vehicle;
pub mod yaml;

pub use cycle::{parse_cycle, DriveCycle, GradeProfile};
pub use diag::{ConfigError, Diagnostic, Diags, Severity};
pub use files::{FileSource, Filesystem, InputFile};
pub use load_testcase::{load_testcase, parse_testcase, TestcaseConfig};
pub use load_vehicle::{load_vehicle, parse_vehicle, BatteryChoice, HvacChoice, VehicleConfig, WasmRef};
pub use motor_map::{parse_motor_map, MotorMap};

use yaml::{Limits, Node, Pos, Value};

/// Reads a config file, refusing what is too large before reading it all.
pub(crate) fn read_config_file(path: &std::path::Path, display: &str) -> Result<Vec<u8>, ConfigError> {
    let meta = std::fs::metadata(path).map_err(|e| ConfigError::single(display, None, "", format!("cannot open: {}", io_reason(&e)), None))?;
    if meta.is_dir() {
        return Err(ConfigError::single(display, None, "", "is a folder, not a YAML file", None));
    }
    let limit = Limits::default().max_bytes as u64;
    if meta.len() > limit {
        return Err(ConfigError::single(
            display,
            None,
            "",
            format!("file is {} bytes; configuration files are limited to {limit} bytes", meta.len()),
            Some("a vehicle or testcase file is a few kilobytes; is this the right file?".into()),
        ));
    }
    std::fs::read(path).map_err(|e| ConfigError::single(display, None, "", format!("cannot read: {}", io_reason(&e)), None))
}

pub fn io_reason(e: &std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::NotFound => "no such file".into(),
        std::io::ErrorKind::PermissionDenied => "permission denied".into(),
        _ => e.to_string(),
    }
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
