//! The rust build: project sources → core wasm module.

use super::{BuildOptions, CoreModule};
use crate::error::AuthorError;
use crate::project::Project;

pub(super) fn core_module(project: &Project, opts: &BuildOptions) -> Result<CoreModule, AuthorError> {
    let _ = (project, opts);
    Err(AuthorError::new("the rust build is not written yet"))
}
