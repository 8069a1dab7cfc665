//! `vehron model test`: a component on a trace of its input records.

use crate::args::ModelTestArgs;
use crate::error::CliError;

pub(super) fn test(a: ModelTestArgs) -> Result<(), CliError> {
    let _ = a;
    Err(CliError::run("`vehron model test` is not written yet"))
}
