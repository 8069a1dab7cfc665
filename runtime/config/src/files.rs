//! Where referenced files come from. A config names drive cycles, motor
//! maps and `.wasm` models by path; the [`FileSource`] decides what that
//! means and reads them through the bounded reader.
//!
//! A relative path is first looked up against the referencing file's
//! folder. VEHRON's files name `data/...` paths relative to the project
//! they are run from, so further lookups stay for compatibility — the
//! root (see [`Root`]), then the file name beside the YAML, then a
//! packaged file of that name — but each use of one is reported as a
//! warning by the loaders and recorded as the input's [`Lookup`]. The
//! current working folder is never consulted on its own.

use crate::bounded::{read_bounded, InputKind};
use crate::diag::excerpt_n;
use std::path::{Component, Path, PathBuf};

/// Longest piece of a path a message shows, in characters.
const PATH_CHARS: usize = 160;

/// An input file as read, kept for hashing and copying into the case.
#[derive(Debug, Clone, PartialEq)]
pub struct InputFile {
    /// `vehicle`, `testcase`, `drive_cycle`, `motor_map`, `battery_model`, `hvac_model`.
    pub role: String,
    /// Path as shown to the user (or `packaged:<name>`).
    pub display: String,
    /// Path as recorded in `summary.json`: relative to the root (so it
    /// does not change with where the study folder is), or `packaged:<name>`.
    pub path: String,
    /// How the file was found.
    pub lookup: Lookup,
    pub bytes: Vec<u8>,
}

/// How a file was found. Every kind but the first three is a
/// compatibility lookup that the loaders announce as a warning.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Lookup {
    /// Named on the command line (the vehicle and testcase files).
    CommandLine,
    /// The path as written: absolute, or relative to the referencing file.
    AsWritten,
    /// A packaged file by its bare name, or referenced the way packaged
    /// files and `vehron init` copies write it (`../drive_cycles/NAME`).
    Packaged,
    /// The path taken relative to the root instead (VEHRON `data/...`).
    Root,
    /// A file of the same name beside the referencing file.
    BesideFile,
    /// The packaged file of the same name.
    PackagedName,
}

impl Lookup {
    pub fn as_str(self) -> &'static str {
        match self {
            Self::CommandLine => "command_line",
            Self::AsWritten => "as_written",
            Self::Packaged => "packaged",
            Self::Root => "root",
            Self::BesideFile => "file_name_beside_yaml",
            Self::PackagedName => "packaged_by_name",
        }
    }

    /// The inverse of [`Lookup::as_str`] (a package's record read back).
    pub fn parse(s: &str) -> Option<Self> {
        [Self::CommandLine, Self::AsWritten, Self::Packaged, Self::Root, Self::BesideFile, Self::PackagedName].into_iter().find(|l| l.as_str() == s)
    }

    pub fn is_fallback(self) -> bool {
        matches!(self, Self::Root | Self::BesideFile | Self::PackagedName)
    }
}

/// A referenced file, found and read.
#[derive(Debug, Clone, PartialEq)]
pub struct Resolved {
    pub display: String,
    pub path: String,
    pub bytes: Vec<u8>,
    pub lookup: Lookup,
}

/// Why a referenced file was not read; `hint` overrides the loader's.
#[derive(Debug, Clone, PartialEq)]
pub struct FileError {
    pub message: String,
    pub hint: Option<String>,
}

impl From<String> for FileError {
    fn from(message: String) -> Self {
        Self { message, hint: None }
    }
}

pub trait FileSource {
    /// Reads `rel` as referenced from a file in `base_dir`. `kind` is
    /// `drive_cycle`, `motor_map` or `wasm`, for packaged fallbacks.
    fn read(&self, base_dir: &Path, rel: &str, kind: &str) -> Result<(String, Vec<u8>), String>;

    /// Like [`FileSource::read`], saying how the file was found.
    fn resolve(&self, base_dir: &Path, rel: &str, kind: &str) -> Result<Resolved, FileError> {
        let (display, bytes) = self.read(base_dir, rel, kind)?;
        Ok(Resolved { path: display.clone(), display, bytes, lookup: Lookup::AsWritten })
    }

    /// How a file named on the command line is recorded in `summary.json`.
    fn record(&self, named: &Path) -> String {
        named.display().to_string()
    }
}

/// Looks up a packaged file by kind and referenced path: `(name, bytes)`.
pub type PackagedLookup = dyn Fn(&str, &str) -> Option<(&'static str, &'static [u8])>;

/// The folder referenced files must lie under (after resolving
/// symlinks), as Typst's `--root`: a shared case cannot make the run read
/// and copy `/proc/self/environ` or `~/.ssh/id_rsa` into its package.
#[derive(Debug, Clone, PartialEq)]
pub struct Root {
    dir: PathBuf,
    shown: String,
}

impl Root {
    /// `dir` must exist; `shown` is how messages name it.
    pub fn new(dir: &Path, shown: impl Into<String>) -> std::io::Result<Self> {
        Ok(Self { dir: std::fs::canonicalize(dir)?, shown: shown.into() })
    }

    /// The canonical folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    pub fn shown(&self) -> &str {
        &self.shown
    }

    /// `canonical` relative to the root with `/` separators (`.` for the
    /// root itself), or `None` when it lies outside.
    pub fn relative(&self, canonical: &Path) -> Option<String> {
        let rest = canonical.strip_prefix(&self.dir).ok()?;
        let parts: Vec<String> = rest.components().map(|c| c.as_os_str().to_string_lossy().into_owned()).collect();
        Some(if parts.is_empty() { ".".into() } else { parts.join("/") })
    }

    /// How messages show `rel` under the root.
    fn show_join(&self, rel: &Path) -> String {
        if self.shown == "." {
            rel.display().to_string()
        } else {
            Path::new(&self.shown).join(rel).display().to_string()
        }
    }
}

/// Every path is trusted: for tests and library use. The CLI uses
/// [`RootedFilesystem`].
pub struct Filesystem<'a> {
    pub packaged: Option<&'a PackagedLookup>,
}

impl FileSource for Filesystem<'_> {
    fn read(&self, base_dir: &Path, rel: &str, kind: &str) -> Result<(String, Vec<u8>), String> {
        self.resolve(base_dir, rel, kind).map(|r| (r.display, r.bytes)).map_err(|e| e.message)
    }

    fn resolve(&self, base_dir: &Path, rel: &str, kind: &str) -> Result<Resolved, FileError> {
        resolve(base_dir, rel, kind, None, self.packaged)
    }
}

/// Referenced files must lie under `root`; packaged files are always allowed.
pub struct RootedFilesystem<'a> {
    pub root: Root,
    pub packaged: Option<&'a PackagedLookup>,
}

impl FileSource for RootedFilesystem<'_> {
    fn read(&self, base_dir: &Path, rel: &str, kind: &str) -> Result<(String, Vec<u8>), String> {
        self.resolve(base_dir, rel, kind).map(|r| (r.display, r.bytes)).map_err(|e| e.message)
    }

    fn resolve(&self, base_dir: &Path, rel: &str, kind: &str) -> Result<Resolved, FileError> {
        resolve(base_dir, rel, kind, Some(&self.root), self.packaged)
    }

    fn record(&self, named: &Path) -> String {
        let canonical = canonical_folder(named).zip(named.file_name()).map(|(d, n)| d.join(n));
        canonical.and_then(|c| self.root.relative(&c)).unwrap_or_else(|| named.display().to_string())
    }
}

/// The folder a named file is in, canonical. The file itself is not
/// resolved: a symlinked vehicle file neither widens the root nor
/// changes the path recorded for it.
pub fn canonical_folder(named: &Path) -> Option<PathBuf> {
    let parent = named.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::canonicalize(parent).ok()
}

/// One place a referenced file may be: the path to open and how to show it.
struct Candidate {
    path: PathBuf,
    shown: String,
    lookup: Lookup,
}

fn candidates(base_dir: &Path, rel: &Path, root: Option<&Root>) -> Vec<Candidate> {
    let beside = |p: &Path, lookup| Candidate { path: base_dir.join(p), shown: base_dir.join(p).display().to_string(), lookup };
    if rel.is_absolute() {
        return vec![Candidate { path: rel.to_path_buf(), shown: rel.display().to_string(), lookup: Lookup::AsWritten }];
    }
    let mut c = vec![beside(rel, Lookup::AsWritten)];
    // `..` would leave the root; the path as written already covers it.
    if let Some(r) = root.filter(|_| !rel.components().any(|k| k == Component::ParentDir)) {
        c.push(Candidate { path: r.dir.join(rel), shown: r.show_join(rel), lookup: Lookup::Root });
    }
    // VEHRON files point at `data/drive_cycles/x.csv` under its
    // project root; a copy that sits beside the YAML is the same file.
    if let Some(name) = rel.file_name() {
        if rel.parent().is_some_and(|d| !d.as_os_str().is_empty()) {
            c.push(beside(Path::new(name), Lookup::BesideFile));
        }
    }
    // With the YAML in the root the first two name the same file; list
    // it once in the "looked for" message.
    let mut seen = Vec::new();
    c.retain(|k| {
        let new = !seen.contains(&k.shown);
        seen.push(k.shown.clone());
        new
    });
    c
}

fn resolve(base_dir: &Path, rel: &str, kind: &str, root: Option<&Root>, packaged: Option<&PackagedLookup>) -> Result<Resolved, FileError> {
    if rel.trim().is_empty() {
        return Err(FileError { message: "the path is empty".into(), hint: Some("name a file, relative to the YAML's folder".into()) });
    }
    let p = Path::new(rel);
    let mut tried = Vec::new();
    for c in candidates(base_dir, p, root) {
        match std::fs::metadata(&c.path) {
            Ok(_) => return read_candidate(&c, rel, kind, root),
            Err(e) if is_absent(&e) => tried.push(excerpt_n(&c.shown, PATH_CHARS)),
            Err(e) => return Err(format!("cannot open {}: {}", excerpt_n(&c.shown, PATH_CHARS), crate::io_reason(&e)).into()),
        }
    }
    if let Some(lookup) = packaged {
        if let Some((name, bytes)) = lookup(kind, rel) {
            let how = if is_packaged_layout(p, kind) { Lookup::Packaged } else { Lookup::PackagedName };
            let shown = format!("packaged:{name}");
            return Ok(Resolved { display: shown.clone(), path: shown, bytes: bytes.to_vec(), lookup: how });
        }
    }
    Err(format!("file `{}` not found (looked for {})", excerpt_n(rel, PATH_CHARS), tried.join(", ")).into())
}

/// Not there at all: missing, or a path through something that is not a folder.
fn is_absent(e: &std::io::Error) -> bool {
    const ENOTDIR: i32 = 20;
    e.kind() == std::io::ErrorKind::NotFound || e.raw_os_error() == Some(ENOTDIR)
}

/// A packaged file named the documented ways, found without a warning:
/// by bare name (`wltc_class3b.csv`, as `vehron list-examples` shows
/// them), or by the path packaged testcases and vehicles use, which a
/// case made by `vehron init` keeps.
fn is_packaged_layout(rel: &Path, kind: &str) -> bool {
    let folder = match kind {
        "drive_cycle" => "../drive_cycles",
        "wasm" => "../models",
        _ => return false,
    };
    rel.parent().is_some_and(|p| p.as_os_str().is_empty() || p == Path::new(folder))
}

fn read_candidate(c: &Candidate, rel: &str, kind: &str, root: Option<&Root>) -> Result<Resolved, FileError> {
    let shown = excerpt_n(&c.shown, PATH_CHARS);
    let canonical = std::fs::canonicalize(&c.path).map_err(|e| format!("cannot open {shown}: {}", crate::io_reason(&e)))?;
    let path = match root {
        Some(r) => r.relative(&canonical).ok_or_else(|| outside_root(rel, &c.shown, &canonical, r))?,
        None => c.shown.clone(),
    };
    // Open the checked path, so what was checked is what is read.
    let bytes = read_bounded(&canonical, InputKind::from_source_kind(kind)).map_err(|e| FileError { message: format!("{shown}: {}", e.message), hint: e.hint })?;
    Ok(Resolved { display: c.shown.clone(), path, bytes, lookup: c.lookup })
}

fn outside_root(rel: &str, shown: &str, canonical: &Path, root: &Root) -> FileError {
    // Name the target only when symlinks lead there; `..` alone is plain.
    let lexical = std::path::absolute(shown).map(|p| lexical_normal(&p));
    let via = if lexical.is_ok_and(|l| l == canonical) { String::new() } else { format!(" (it resolves to {})", excerpt_n(&canonical.display().to_string(), PATH_CHARS)) };
    FileError {
        message: format!("`{}` lies outside the root folder `{}`{via}", excerpt_n(rel, PATH_CHARS), root.shown),
        hint: Some(format!("referenced files must lie under the root; pass --root DIR to allow files outside {}", root.shown)),
    }
}

/// `p` with `.` and `..` removed by the text alone, as if no symlinks.
fn lexical_normal(p: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out
}

/// The warning for a file found by a compatibility lookup: what was not
/// found next to `yaml` and what was used instead.
pub(crate) fn fallback_warning(rel: &str, yaml: &str, r: &Resolved) -> Option<(String, String)> {
    let hint = match r.lookup {
        Lookup::Root => "found relative to the root folder, as VEHRON resolves `data/...` paths; write the path relative to the YAML's folder to make this explicit",
        Lookup::BesideFile => "found by its file name beside the YAML; correct the path to name that file",
        Lookup::PackagedName => "the packaged file of the same name was used; correct the path, or copy the file you mean next to the YAML",
        _ => return None,
    };
    let name = Path::new(yaml).file_name().map_or(yaml.to_string(), |n| n.to_string_lossy().into_owned());
    Some((format!("`{}` not found next to {name}; using {}", excerpt_n(rel, PATH_CHARS), excerpt_n(&r.display, PATH_CHARS)), hint.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("vehron-files-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(d.join("study/testcases")).unwrap();
        std::fs::create_dir_all(d.join("study/cycles")).unwrap();
        std::fs::write(d.join("study/cycles/c.csv"), "0,0\n1,1\n").unwrap();
        d
    }

    #[test]
    fn paths_resolve_next_to_the_referencing_file_and_are_recorded_under_the_root() {
        let d = tmp("rel");
        let fs = RootedFilesystem { root: Root::new(&d.join("study"), "study").unwrap(), packaged: None };
        let r = fs.resolve(&d.join("study/testcases"), "../cycles/c.csv", "drive_cycle").unwrap();
        assert_eq!((r.path.as_str(), r.lookup), ("cycles/c.csv", Lookup::AsWritten));
        let r = fs.resolve(&d.join("study/testcases"), "cycles/c.csv", "drive_cycle").unwrap();
        assert_eq!((r.display.as_str(), r.lookup), ("study/cycles/c.csv", Lookup::Root));
        assert_eq!(fs.record(&d.join("study/testcases/../testcases/t.yaml")), "testcases/t.yaml");
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn packaged_files_are_silent_by_bare_name_and_announced_by_a_folder_path() {
        let d = tmp("packaged");
        let lookup =
            |kind: &str, rel: &str| -> Option<(&'static str, &'static [u8])> { (kind == "drive_cycle" && Path::new(rel).file_name()? == "p.csv").then_some(("p.csv", b"0,0\n1,1\n".as_slice())) };
        let fs = RootedFilesystem { root: Root::new(&d.join("study"), "study").unwrap(), packaged: Some(&lookup) };
        let base = d.join("study/testcases");
        let how = |rel: &str| fs.resolve(&base, rel, "drive_cycle").map(|r| r.lookup);
        assert_eq!(how("p.csv"), Ok(Lookup::Packaged));
        assert_eq!(how("../drive_cycles/p.csv"), Ok(Lookup::Packaged));
        assert_eq!(how("data/drive_cycles/p.csv"), Ok(Lookup::PackagedName));
        assert!(how("q.csv").unwrap_err().message.contains("not found"));
        assert_eq!(how("").unwrap_err().message, "the path is empty");
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn files_outside_the_root_are_refused_with_the_flag_as_hint() {
        let d = tmp("outside");
        let fs = RootedFilesystem { root: Root::new(&d.join("study/testcases"), "study/testcases").unwrap(), packaged: None };
        let e = fs.resolve(&d.join("study/testcases"), "../cycles/c.csv", "drive_cycle").unwrap_err();
        assert!(e.message.contains("lies outside the root folder `study/testcases`"), "{e:?}");
        assert!(e.hint.unwrap().contains("pass --root DIR"));
        let e = fs.resolve(&d, "/proc/self/environ", "drive_cycle").unwrap_err();
        assert!(e.message.contains("outside the root"), "{e:?}");
        let _ = std::fs::remove_dir_all(&d);
    }
}
