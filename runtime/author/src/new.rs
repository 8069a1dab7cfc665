//! `vehron model new NAME --slot S --lang L`: a self-contained model
//! project from the templates and SDKs built into the binary.
//!
//! The project is planned in memory (every file and its bytes), written to
//! a temporary folder beside the target and renamed into place, so a failed
//! `model new` leaves nothing behind.

use std::collections::BTreeMap;
use std::path::{Component, Path, PathBuf};

use crate::embedded;
use crate::error::AuthorError;
use crate::project::{check_name, Language, Slot, PROJECT_FILE};
use crate::vehicle::vehicle_yaml;

/// The version `{{vehron_version}}` stands for.
pub const VEHRON_VERSION: &str = env!("CARGO_PKG_VERSION");

/// What to write.
pub struct NewProject<'a> {
    pub name: &'a str,
    pub slot: Slot,
    pub language: Language,
    /// The folder to create (it may exist if empty).
    pub dir: &'a Path,
    /// The packaged Case A vehicle YAML, which `vehicle.yaml` is made from.
    pub case_a_yaml: &'a str,
}

/// Why `model new` wrote nothing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NewErrorKind {
    /// The request is refused: a bad name, a folder that is in use.
    Refused,
    /// This binary lacks a part the project needs (a template, an SDK).
    Incomplete,
    /// The files could not be written.
    Io,
}

/// A failed `model new`: nothing was written.
#[derive(Debug, Clone)]
pub struct NewError {
    pub kind: NewErrorKind,
    pub error: AuthorError,
}

impl std::fmt::Display for NewError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.error.fmt(f)
    }
}

impl std::error::Error for NewError {}

fn kind(kind: NewErrorKind) -> impl Fn(AuthorError) -> NewError {
    move |error| NewError { kind, error }
}

/// What `model new` wrote.
#[derive(Debug)]
pub struct Written {
    pub dir: PathBuf,
    /// The project's own files (relative, `/`-separated, sorted).
    pub files: Vec<String>,
    /// Vendored SDK folders (relative) and how many files each holds.
    pub vendored: Vec<(String, usize)>,
}

/// One SDK folder a project of a language carries, copied verbatim.
struct Vendoring {
    /// The embedded folder, e.g. `sdk/rust`.
    from: &'static str,
    /// Where it goes in the project, e.g. `vendor/vehron-guest`.
    to: &'static str,
}

/// The SDK folders of a language (the WIT copy is separate: `wit_folder`).
fn vendorings(language: Language) -> &'static [Vendoring] {
    match language {
        Language::Rust => &[Vendoring { from: "sdk/rust", to: "vendor/vehron-guest" }],
        Language::C => &[Vendoring { from: "sdk/c", to: "vendor/vehron" }],
        Language::Go => &[Vendoring { from: "sdk/go", to: "vehron" }],
    }
}

/// Whether an SDK file (path relative to its SDK folder) belongs in a
/// project of `slot`: the tools that regenerate the SDK stay behind, and a
/// C project gets only its own world's generated bindings.
fn vendored_file_wanted(language: Language, slot: Slot, rel: &str) -> bool {
    match language {
        Language::C => {
            let first = rel.split('/').next().unwrap_or("");
            if first == "bindgen" || rel == "gen-bindings.sh" {
                return false;
            }
            match rel.strip_prefix("gen/") {
                Some(gen) => {
                    let world_dir = gen.split('/').next().unwrap_or("");
                    !gen.contains('/') || world_dir == slot.world().replace('-', "_") || world_dir == slot.world()
                }
                None => true,
            }
        }
        Language::Rust | Language::Go => true,
    }
}

/// Where the WIT copy goes: C and Go projects embed it at build time from
/// `wit/`; a Rust project reaches it inside its vendored SDK crate.
fn wit_folder(language: Language) -> Option<&'static str> {
    match language {
        Language::Rust => None,
        Language::C | Language::Go => Some("wit"),
    }
}

/// `{{name}}`, `{{ident}}` and `{{vehron_version}}` replaced; nothing else.
pub fn substitute(text: &str, name: &str, ident: &str) -> String {
    text.replace("{{name}}", name).replace("{{ident}}", ident).replace("{{vehron_version}}", VEHRON_VERSION)
}

/// A file of the plan: relative path → bytes, and whether it is vendored.
struct Planned {
    bytes: Vec<u8>,
    vendored_in: Option<&'static str>,
}

/// Every file of the project, by relative path, from a set of
/// `(logical path, bytes)` (the files built in, or a test's).
fn plan_from(source: &[(&str, &[u8])], p: &NewProject<'_>) -> Result<BTreeMap<String, Planned>, AuthorError> {
    let ident = p.name.replace('-', "_");
    let mut files: BTreeMap<String, Planned> = BTreeMap::new();
    let mut add = |path: String, bytes: Vec<u8>, vendored_in: Option<&'static str>| -> Result<(), AuthorError> {
        check_relative(&path)?;
        if files.insert(path.clone(), Planned { bytes, vendored_in }).is_some() {
            return Err(AuthorError::new(format!("the built-in {} {} template writes {path} twice", p.language.name(), p.slot.name())));
        }
        Ok(())
    };

    let template = format!("templates/{}/{}", p.language.name(), p.slot.name());
    let mut any = false;
    for (rel, bytes) in embedded::under_in(source, &template) {
        any = true;
        let path = substitute(rel, p.name, &ident);
        let bytes = match std::str::from_utf8(bytes) {
            Ok(text) => substitute(text, p.name, &ident).into_bytes(),
            Err(_) => bytes.to_vec(),
        };
        add(path, bytes, None)?;
    }
    if !any {
        return Err(missing_part(&format!("the {} template for the {} slot", p.language.name(), p.slot.name())));
    }
    for v in vendorings(p.language) {
        if embedded::under_in(source, v.from).next().is_none() {
            return Err(missing_part(&format!("the {} SDK ({})", p.language.name(), v.from)));
        }
        for (rel, bytes) in embedded::under_in(source, v.from).filter(|(rel, _)| vendored_file_wanted(p.language, p.slot, rel)) {
            add(format!("{}/{rel}", v.to), bytes.to_vec(), Some(v.to))?;
        }
    }
    if let Some(wit) = wit_folder(p.language) {
        for (name, bytes) in embedded::under_in(source, "wit") {
            add(format!("{wit}/{name}"), bytes.to_vec(), Some(wit))?;
        }
    }
    let trace = embedded::under_in(source, "templates/traces")
        .find(|(rel, _)| *rel == format!("{}.csv", p.slot.name()))
        .ok_or_else(|| missing_part(&format!("the canned {} trace (templates/traces/{}.csv)", p.slot.name(), p.slot.name())))?;
    add("traces/input.csv".into(), trace.1.to_vec(), None)?;
    add(PROJECT_FILE.into(), project_file(p).into_bytes(), None)?;
    add("vehicle.yaml".into(), vehicle_yaml(p.case_a_yaml, p.name, p.slot, &ident)?.into_bytes(), None)?;
    Ok(files)
}

fn missing_part(what: &str) -> AuthorError {
    AuthorError::new(format!("this vehron binary was built without {what}")).with_hint("build vehron from a checkout that has guest-models/templates and guest-models/sdk")
}

/// A planned path must stay inside the project folder.
fn check_relative(path: &str) -> Result<(), AuthorError> {
    let p = Path::new(path);
    if path.is_empty() || !p.components().all(|c| matches!(c, Component::Normal(_))) {
        return Err(AuthorError::new(format!("a built-in template file would be written outside the project: {path}")));
    }
    Ok(())
}

fn project_file(p: &NewProject<'_>) -> String {
    format!(
        "# A VEHRON model project, written by `vehron model new`; `vehron model build`\n\
         # reads it. The component is out/{ident}.wasm.\n\
         [model]\n\
         name = \"{name}\"\n\
         slot = \"{slot}\"\n\
         language = \"{lang}\"\n\
         wit = \"0.2.0\"\n",
        ident = p.name.replace('-', "_"),
        name = p.name,
        slot = p.slot.name(),
        lang = p.language.name(),
    )
}

/// Writes the project. Refuses a bad name and a folder that exists and is
/// not empty; writes nothing unless everything can be written.
pub fn new_project(p: &NewProject<'_>) -> Result<Written, NewError> {
    new_project_from(embedded::EMBEDDED, p)
}

fn new_project_from(source: &[(&str, &[u8])], p: &NewProject<'_>) -> Result<Written, NewError> {
    check_name(p.name).map_err(|e| NewError { kind: NewErrorKind::Refused, error: AuthorError::new(e) })?;
    let dir = p.dir;
    if let Ok(meta) = std::fs::symlink_metadata(dir) {
        let empty = meta.is_dir() && std::fs::read_dir(dir).map(|mut d| d.next().is_none()).unwrap_or(false);
        if !empty {
            return Err(NewError {
                kind: NewErrorKind::Refused,
                error: AuthorError::new(format!("{} already exists and is not an empty folder; nothing written", dir.display()))
                    .with_hint("choose another name, or pass --dir with a new or empty folder"),
            });
        }
    }
    let files = plan_from(source, p).map_err(kind(NewErrorKind::Incomplete))?;
    let parent = match dir.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let io = |what: &str, path: &Path, e: std::io::Error| NewError { kind: NewErrorKind::Io, error: AuthorError::new(format!("could not {what} {}: {e}; nothing written", path.display())) };
    std::fs::create_dir_all(&parent).map_err(|e| io("create", &parent, e))?;
    let staging = tempfile::Builder::new().prefix(".vehron-model-new-").tempdir_in(&parent).map_err(|e| io("create a folder in", &parent, e))?;
    for (rel, f) in &files {
        let path = staging.path().join(rel);
        if let Some(folder) = path.parent() {
            std::fs::create_dir_all(folder).map_err(|e| io("create", folder, e))?;
        }
        std::fs::write(&path, &f.bytes).map_err(|e| io("write", &path, e))?;
        if rel.ends_with(".sh") {
            make_executable(&path).map_err(|e| io("make executable", &path, e))?;
        }
    }
    if dir.is_dir() {
        // An empty folder the user made: replace it (rename cannot).
        std::fs::remove_dir(dir).map_err(|e| io("replace the empty folder", dir, e))?;
    }
    std::fs::rename(staging.path(), dir).map_err(|e| io("move the project to", dir, e))?;
    let _ = staging.keep();
    let mut vendored: BTreeMap<String, usize> = BTreeMap::new();
    let mut own = Vec::new();
    for (rel, f) in &files {
        match f.vendored_in {
            Some(folder) => *vendored.entry(folder.to_string()).or_default() += 1,
            None => own.push(rel.clone()),
        }
    }
    Ok(Written { dir: dir.to_path_buf(), files: own, vendored: vendored.into_iter().collect() })
}

#[cfg(unix)]
fn make_executable(path: &Path) -> std::io::Result<()> {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755))
}

#[cfg(not(unix))]
fn make_executable(_path: &Path) -> std::io::Result<()> {
    Ok(())
}

#[cfg(test)]
mod tests;
