//! The model author's kit behind `vehron model new` and `vehron model build`.
//!
//! - [`project`]: `vehron-model.toml`, the file that says which slot,
//!   language and WIT version a model project targets.
//! - [`new`]: writes a self-contained project from the templates, SDKs and
//!   WIT built into the binary ([`embedded`]), with a vehicle using it.
//! - [`build`]: one command per language from project sources to a core
//!   wasm module, then one componentisation step shared by all languages.
//! - [`componentize`]: core module → component, and the checks on it (also
//!   used by the guest build tool, so both encode the same way).
//! - [`error`]: what went wrong, with the hint that fixes it (a missing
//!   tool names itself and the command that installs it).
//!
//! Nothing here links wasmtime: the kit only writes files, runs the
//! language toolchains and encodes components.

pub mod build;
pub mod componentize;
pub mod embedded;
pub mod error;
pub mod new;
pub mod project;
mod vehicle;

pub use build::{build, BuildError, BuildOptions, BuildStage, Built};
pub use error::AuthorError;
pub use new::{new_project, NewError, NewErrorKind, NewProject, Written};
pub use project::{Language, Project, Slot};
