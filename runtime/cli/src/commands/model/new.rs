//! `vehron model new`: a self-contained model project from a template.

use crate::args::ModelNewArgs;
use crate::error::CliError;

pub(super) fn new(a: ModelNewArgs) -> Result<(), CliError> {
    let _ = a;
    Err(CliError::run("`vehron model new` is not written yet"))
}
