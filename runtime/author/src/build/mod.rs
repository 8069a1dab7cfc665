//! `vehron model build DIR`: project sources → core module (one function
//! per language, each in its own file) → component in `DIR/out/`.
//!
//! The driver is the same for every language: the language's build gives a
//! core module; the world is embedded from `DIR/wit` when the module does
//! not carry it; the module is encoded (with the WASI preview-1 reactor
//! adapter when it imports WASI); the component is checked against the
//! world built into vehron (not the project's copy, which an author may have
//! edited); and it is written to `DIR/out/<ident>.wasm` through a temporary
//! file and a rename, so a failed build never leaves a half-written file and
//! an earlier component survives it.

mod c;
mod go;
mod rust;

use std::fmt;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

use crate::componentize::{self, Adapter, Interface, WitWorld};
use crate::embedded;
use crate::error::AuthorError;
use crate::project::{Language, Project};

/// How to build; the defaults are what `vehron model build` uses.
#[derive(Debug, Clone, Default)]
pub struct BuildOptions {
    /// A build cache shared between projects (Cargo's target dir, Go's
    /// build cache); the default keeps everything inside the project.
    /// Outputs do not depend on it.
    pub cache_dir: Option<PathBuf>,
    /// Echo the toolchain commands and their output.
    pub verbose: bool,
}

/// What a language's build produces before componentisation.
pub struct CoreModule {
    pub bytes: Vec<u8>,
    /// Embed the project's WIT world before encoding (C and Go modules do
    /// not carry it; Rust modules built with wit-bindgen do).
    pub embed_wit: bool,
    /// The module imports WASI preview 1 (Go's runtime): encode it with
    /// the preview-1 reactor adapter.
    pub wasi_reactor: bool,
}

/// The component a build wrote.
#[derive(Debug, Clone)]
pub struct Built {
    /// `DIR/out/<ident>.wasm`, with `DIR` as given.
    pub path: PathBuf,
    pub sha256: String,
    pub size_bytes: usize,
    pub interface: Interface,
}

/// Which step of a build failed: it decides the exit code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BuildStage {
    /// The folder is not a model project (no or a bad vehron-model.toml, no
    /// WIT copy where the language needs one).
    Project,
    /// The language's toolchain is missing or failed (compiler errors).
    Toolchain,
    /// The module does not make a component of the project's world.
    Component,
    /// `out/` could not be written.
    Output,
}

/// A failed build: the step and what went wrong.
#[derive(Debug, Clone)]
pub struct BuildError {
    pub stage: BuildStage,
    pub error: AuthorError,
}

impl fmt::Display for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.error.fmt(f)
    }
}

impl std::error::Error for BuildError {}

fn at(stage: BuildStage) -> impl Fn(AuthorError) -> BuildError {
    move |error| BuildError { stage, error }
}

/// Builds the project in `dir` into `dir/out/<ident>.wasm`.
pub fn build(dir: &Path, opts: &BuildOptions) -> Result<Built, BuildError> {
    let project = Project::load(dir).map_err(at(BuildStage::Project))?;
    let expected = embedded::world(project.slot).map_err(at(BuildStage::Project))?;
    // C and Go embed the world from the project's copy: check it before the
    // toolchain runs, so a broken copy is a project error, not a compile one.
    let project_wit = match project.language {
        Language::Rust => None,
        Language::C | Language::Go => Some(project_world(&project).map_err(at(BuildStage::Project))?),
    };
    let core = match project.language {
        Language::Rust => rust::core_module(&project, opts),
        Language::C => c::core_module(&project, opts),
        Language::Go => go::core_module(&project, opts),
    }
    .map_err(at(BuildStage::Toolchain))?;
    let embed = if core.embed_wit {
        match &project_wit {
            Some(w) => Some(w),
            None => Some(&expected),
        }
    } else {
        None
    };
    let adapter = if core.wasi_reactor { Adapter::WasiReactor } else { Adapter::None };
    let component = componentize::componentize(&core.bytes, embed, adapter).map_err(at(BuildStage::Component))?;
    let interface = componentize::verify(&component, &expected, adapter).map_err(at(BuildStage::Component))?;
    let path = dir.join("out").join(format!("{}.wasm", project.ident()));
    write_atomically(&path, &component).map_err(at(BuildStage::Output))?;
    Ok(Built { path, sha256: sha256_hex(&component), size_bytes: component.len(), interface })
}

/// The project's WIT copy (`DIR/wit`), which `model new` wrote.
fn project_world(project: &Project) -> Result<WitWorld, AuthorError> {
    let dir = project.dir.join("wit");
    if !dir.is_dir() {
        return Err(AuthorError::new(format!("{}: no WIT folder; a {} project embeds its world from it", dir.display(), project.language.name()))
            .with_hint("`vehron model new` writes it: copy wit/ from a new project of the same slot"));
    }
    WitWorld::from_dir(&dir, project.slot.world())
}

/// Lower-case hex of the SHA-256 of `bytes`.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// Writes `bytes` to `path` through a temporary file in the same folder and
/// a rename: readers see the old file or the new one, never a part.
fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), AuthorError> {
    let folder = path.parent().unwrap_or(Path::new("."));
    let fail = |what: &str, e: std::io::Error| AuthorError::new(format!("could not {what} {}: {e}", path.display()));
    std::fs::create_dir_all(folder).map_err(|e| fail("create the folder of", e))?;
    let mut tmp = tempfile::Builder::new().prefix(".vehron-build-").suffix(".wasm.tmp").tempfile_in(folder).map_err(|e| fail("write", e))?;
    tmp.write_all(bytes).and_then(|()| tmp.flush()).map_err(|e| fail("write", e))?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        // A temporary file is private (0600); a component is not.
        tmp.as_file().set_permissions(std::fs::Permissions::from_mode(0o644)).map_err(|e| fail("write", e))?;
    }
    tmp.persist(path).map_err(|e| fail("write", e.error))?;
    Ok(())
}

#[cfg(test)]
mod tests;
