//! The vehicle and testcase files a sweep names: read and parsed once,
//! then loaded per case from a copy of the tree with the case's values.

use crate::overrides::{relocate, set, Origin};
use crate::reads::Reads;
use crate::spec::{Listed, Parameter};
use crate::sweep::{input, SweepInput};
use crate::target::Target;
use serde_json::{json, Value as Json};
use std::borrow::Cow;
use std::path::{Path, PathBuf};
use vehron_config::yaml::{Node, Value};
use vehron_config::{ConfigError, Diagnostic, Diags, FileSource, TestcaseConfig, VehicleConfig};

/// A config type the sweep loads per case.
pub trait Loaded: Clone {
    const TARGET: Target;
    fn load_tree(tree: &Node, bytes: &[u8], display: &str, base_dir: &Path, files: &dyn FileSource) -> Result<Self, ConfigError>;
    fn warnings(&self) -> &[Diagnostic];
    fn warnings_mut(&mut self) -> &mut Vec<Diagnostic>;
}

impl Loaded for VehicleConfig {
    const TARGET: Target = Target::Vehicle;
    fn load_tree(tree: &Node, bytes: &[u8], display: &str, base_dir: &Path, files: &dyn FileSource) -> Result<Self, ConfigError> {
        vehron_config::parse_vehicle_tree(tree, bytes, display, base_dir, files)
    }
    fn warnings(&self) -> &[Diagnostic] {
        &self.warnings
    }
    fn warnings_mut(&mut self) -> &mut Vec<Diagnostic> {
        &mut self.warnings
    }
}

impl Loaded for TestcaseConfig {
    const TARGET: Target = Target::Testcase;
    fn load_tree(tree: &Node, bytes: &[u8], display: &str, base_dir: &Path, files: &dyn FileSource) -> Result<Self, ConfigError> {
        vehron_config::parse_testcase_tree(tree, bytes, display, base_dir, files)
    }
    fn warnings(&self) -> &[Diagnostic] {
        &self.warnings
    }
    fn warnings_mut(&mut self) -> &mut Vec<Diagnostic> {
        &mut self.warnings
    }
}

/// A base file, read and parsed.
pub struct BaseFile {
    /// As the sweep file names it.
    pub label: String,
    pub display: String,
    /// The folder its references are resolved from.
    pub base_dir: PathBuf,
    pub bytes: Vec<u8>,
    pub tree: Node,
    pub target: Target,
    pub input: SweepInput,
}

pub struct Base<T> {
    pub file: BaseFile,
    /// The config, loaded once, when no parameter sets this kind of file.
    fixed: Option<Result<T, ConfigError>>,
}

impl<T: Loaded> Base<T> {
    pub fn load_fixed(&mut self, parameters: &[Parameter], files: &dyn FileSource) {
        if !parameters.iter().any(|p| p.target == T::TARGET) {
            let f = &self.file;
            self.fixed = Some(T::load_tree(&f.tree, &f.bytes, &f.display, &f.base_dir, files));
        }
    }

    /// The config with `values` set at their key paths; findings about a
    /// set key are moved to the sweep file (`origins`).
    pub fn load<'a>(&self, values: impl Iterator<Item = (&'a [String], Value)>, files: &dyn FileSource, sweep: &str, origins: &[Origin]) -> Result<Cow<'_, T>, ConfigError> {
        if let Some(fixed) = &self.fixed {
            return fixed.as_ref().map(Cow::Borrowed).map_err(Clone::clone);
        }
        let f = &self.file;
        let mut tree = f.tree.clone();
        for (path, value) in values {
            // Every path was tried on this tree when the sweep was read.
            set(&mut tree, path, value).map_err(|m| ConfigError::single(sweep, None, "sweep.parameters", m, None))?;
        }
        match T::load_tree(&tree, &f.bytes, &f.display, &f.base_dir, files) {
            Ok(mut config) => {
                relocate(config.warnings_mut(), &f.display, sweep, origins);
                Ok(Cow::Owned(config))
            }
            Err(mut e) => {
                relocate(&mut e.diagnostics, &f.display, sweep, origins);
                Err(e)
            }
        }
    }
}

/// Reads and parses the files `listed` names, relative to `folder`.
/// A bare name (no folder, no extension) that is not a file is tried
/// with `.yaml`, so a packaged testcase reads as `wltc_class3b`.
pub fn read_bases<T>(listed: &[Listed], target: Target, folder: &Path, fs: &dyn FileSource, reads: &mut Reads, d: &mut Diags) -> Vec<Base<T>> {
    let kind = target.as_str();
    let at = format!("sweep.{kind}s");
    let mut out = Vec::new();
    for l in listed {
        let bare = !l.text.contains(['/', '\\']) && Path::new(&l.text).extension().is_none();
        let found = fs.resolve(folder, &l.text, kind).or_else(|e| if bare { fs.resolve(folder, &format!("{}.yaml", l.text), kind).map_err(|_| e) } else { Err(e) });
        let r = match found {
            Ok(r) => r,
            Err(e) => {
                let hint = e.hint.unwrap_or_else(|| format!("paths are relative to the sweep file's folder; a packaged {kind} is named without a folder (`vehron list-examples` lists them)"));
                d.error(Some(l.pos), &at, e.message, Some(hint));
                continue;
            }
        };
        let packaged = r.display.starts_with("packaged:");
        if r.lookup.is_fallback() && !(packaged && bare) {
            d.warn(Some(l.pos), &at, format!("`{}` not found next to the sweep file; using {}", l.text, r.display), Some("correct the path to name that file".into()));
        }
        let tree = match vehron_config::parse_config_tree(&r.bytes, &r.display) {
            Ok(tree) => tree,
            Err(e) => {
                d.items.extend(e.diagnostics);
                continue;
            }
        };
        reads.note_record(&r.display, &r.path);
        // A packaged file's references are packaged files: a folder that
        // cannot exist leaves them to the packaged lookup.
        let base_dir = if packaged { PathBuf::from("packaged:") } else { Path::new(&r.display).parent().unwrap_or(Path::new("")).to_path_buf() };
        let input = input(kind, &r.display, &r.path, &r.bytes);
        out.push(Base { file: BaseFile { label: l.text.clone(), display: r.display, base_dir, bytes: r.bytes, tree, target, input }, fixed: None });
    }
    out
}

/// Refuses a parameter whose key path runs through a value of a base
/// file (`battery: 80` where `battery.capacity_kwh` is swept).
pub fn check_settable<'a>(p: &Parameter, files: impl Iterator<Item = &'a BaseFile>, d: &mut Diags) {
    for f in files.filter(|f| f.target == p.target) {
        let mut tree = f.tree.clone();
        if let Err(m) = set(&mut tree, &p.path, Value::Null) {
            d.error(Some(p.key_pos), &format!("sweep.parameters.{}", p.name), format!("cannot be set in {}: {m}", f.display), Some("fix the base file, or sweep a key that lies in a mapping".into()));
        }
    }
}

/// A listed value as `sweep.json` records it.
pub fn node_json(n: &Node) -> Json {
    match &n.value {
        Value::Number(x) => json!(x),
        Value::Bool(b) => json!(b),
        Value::Str { text, .. } => json!(text),
        _ => Json::Null,
    }
}
