//! The command's own logic for other front ends (the Python package):
//! packaged examples, the root rule, sweep loading and model inspection,
//! so `import vehron` behaves exactly as `vehron` does and nothing is
//! written twice.

use crate::error::CliError;
use std::path::Path;
use vehron_sweep::Sweep;

pub use crate::packaged::{find as find_packaged, lookup as packaged_lookup, stems as packaged_stems, PackagedOnly};
pub use crate::root::for_files as root_for_files;

/// Runs a loaded pair and writes its case package under `parent`, as
/// `vehron run --output PARENT` does (printing nothing).
pub use crate::commands::run::run_and_package;

/// A sweep file on disk, loaded and checked as `vehron sweep` does.
pub fn load_sweep(spec_path: &Path, root: Option<&Path>) -> Result<Sweep, CliError> {
    crate::commands::sweep::load(spec_path, root)
}

/// A sweep file's text that is not on disk: its bases resolve against
/// `root` (which they must lie under), as a file in that folder would.
pub fn parse_sweep(bytes: &[u8], display: &str, root: &Path) -> Result<Sweep, CliError> {
    crate::commands::sweep::parse(bytes, display, root)
}

/// A sweep runner's failure as the command reports it.
pub fn sweep_error(e: vehron_sweep::SweepError) -> CliError {
    crate::commands::sweep::sweep_error(e)
}

/// What `vehron model inspect --json` prints for a component file (or a
/// packaged model by name).
pub fn inspect_model(file: &Path) -> Result<serde_json::Value, CliError> {
    let i = crate::commands::model::inspect::inspection(file)?;
    Ok(crate::commands::model::inspect::as_json(&i))
}

pub use crate::error::{EXIT_INPUT, EXIT_OUTPUT, EXIT_RUN};
