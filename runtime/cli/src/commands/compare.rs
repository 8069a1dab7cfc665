//! `vehron compare PKG_A PKG_B [...]`: packages side by side, the first
//! as the baseline. Tables (or `--json`, `--markdown`) go to stdout,
//! warnings to stderr; `--output` also writes a comparison folder.

use crate::args::CompareArgs;
use crate::error::CliError;
use vehron_compare::{CompareError, Package};

pub fn compare(a: CompareArgs) -> Result<(), CliError> {
    if a.packages.len() < 2 {
        return Err(CliError::input(format!("compare needs at least two case packages, got {}", a.packages.len()), Some("vehron compare PKG_A PKG_B [PKG_C ...]; the first is the baseline".into())));
    }
    // Everything is read and checked before anything is written.
    let packages = a.packages.iter().map(|p| Package::read(p)).collect::<Result<Vec<_>, _>>().map_err(cli_error)?;
    let comparison = vehron_compare::compare(&packages);
    if let Some(dir) = &a.output {
        let written = vehron_compare::write_folder(dir, &comparison, &packages).map_err(cli_error)?;
        eprintln!("comparison written to {}", crate::report::shown(&written.display().to_string()));
    }
    for w in &comparison.warnings {
        eprintln!("warning: {}", crate::report::shown(w));
    }
    let out = if a.json {
        vehron_compare::render::json_text(&comparison)
    } else if a.markdown {
        vehron_compare::render::markdown(&comparison)
    } else {
        vehron_compare::render::text(&comparison)
    };
    print!("{out}");
    Ok(())
}

fn cli_error(e: CompareError) -> CliError {
    if e.input {
        CliError::input(e.message, e.hint)
    } else {
        CliError::output(e.message)
    }
}
