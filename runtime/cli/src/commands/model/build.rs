//! `vehron model build`: a model project into a component.
//!
//! stdout: one line, the component's path (`DIR/out/<ident>.wasm`), so a
//! script can take it with `$(vehron model build DIR)`. stderr: the
//! toolchain's output, then the component's sha256, size, exports and
//! imports. Exit 2 when DIR is not a model project, 1 when the toolchain is
//! missing or fails or the module does not make a component of its world,
//! 3 when out/ cannot be written; a failed build leaves any earlier
//! component in out/ as it was.

use crate::args::ModelBuildArgs;
use crate::error::{CliError, EXIT_INPUT, EXIT_OUTPUT, EXIT_RUN};
use std::time::Instant;
use vehron_author::{BuildOptions, BuildStage};

pub(super) fn build(a: ModelBuildArgs) -> Result<(), CliError> {
    let opts = BuildOptions { cache_dir: a.cache_dir.clone(), verbose: a.verbose };
    let started = Instant::now();
    eprintln!("building {}", a.dir.display());
    let built = vehron_author::build(&a.dir, &opts).map_err(|e| {
        let code = match e.stage {
            BuildStage::Project => EXIT_INPUT,
            BuildStage::Toolchain | BuildStage::Component => EXIT_RUN,
            BuildStage::Output => EXIT_OUTPUT,
        };
        CliError { code, message: e.error.message, hint: e.error.hint }
    })?;
    let list = |names: &[String]| if names.is_empty() { "(none)".to_string() } else { names.join(", ") };
    eprintln!("built in {:.1} s", started.elapsed().as_secs_f64());
    eprintln!("  sha256   {}", built.sha256);
    eprintln!("  size     {} bytes", built.size_bytes);
    eprintln!("  exports  {}", list(&built.interface.exports));
    eprintln!("  imports  {}", list(&built.interface.imports));
    println!("{}", built.path.display());
    Ok(())
}
