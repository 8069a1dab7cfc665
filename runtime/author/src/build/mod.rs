//! `vehron model build DIR`: project sources → core module (one function
//! per language, each in its own file) → component in `DIR/out/`.

mod c;
mod go;
mod rust;

use std::path::{Path, PathBuf};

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
    pub path: PathBuf,
    pub sha256: String,
    pub size_bytes: usize,
}

/// Builds the project in `dir` into `dir/out/<ident>.wasm`.
pub fn build(dir: &Path, opts: &BuildOptions) -> Result<Built, AuthorError> {
    let project = Project::load(dir)?;
    let core = match project.language {
        Language::Rust => rust::core_module(&project, opts)?,
        Language::C => c::core_module(&project, opts)?,
        Language::Go => go::core_module(&project, opts)?,
    };
    let _ = core;
    Err(AuthorError::new("componentisation is not written yet"))
}
