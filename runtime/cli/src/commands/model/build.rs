//! `vehron model build`: a model project into a component.

use crate::args::ModelBuildArgs;
use crate::error::CliError;

pub(super) fn build(a: ModelBuildArgs) -> Result<(), CliError> {
    let _ = a;
    Err(CliError::run("`vehron model build` is not written yet"))
}
