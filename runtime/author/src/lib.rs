//! The model author's kit behind `vehron model new` and `vehron model build`.
//!
//! - [`project`]: `vehron-model.toml`, the file that says which slot,
//!   language and WIT version a model project targets.
//! - [`build`]: one command per language from project sources to a core
//!   wasm module, then one componentisation step shared by all languages.
//! - [`error`]: what went wrong, with the hint that fixes it (a missing
//!   tool names itself and the command that installs it).
//!
//! Nothing here links wasmtime: the kit only writes files, runs the
//! language toolchains and encodes components.

pub mod build;
pub mod error;
pub mod project;

pub use build::{build, BuildOptions, Built};
pub use error::AuthorError;
pub use project::{Language, Project, Slot};
