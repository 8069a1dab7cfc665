//! `vehron model new`: a self-contained model project from a template.
//!
//! stdout: the files written and the next commands. Exit 2 for a bad name
//! or a folder that exists and is not empty, 1 when this binary lacks the
//! template or SDK, 3 when the project cannot be written; in every case
//! nothing is written.

use crate::args::ModelNewArgs;
use crate::commands::init::DEFAULT_VEHICLE;
use crate::error::{CliError, EXIT_INPUT, EXIT_OUTPUT, EXIT_RUN};
use crate::packaged;
use std::path::{Path, PathBuf};
use vehron_author::{Language, NewErrorKind, NewProject, Slot};

pub(super) fn new(a: ModelNewArgs) -> Result<(), CliError> {
    // clap has checked both against the same lists.
    let slot = Slot::parse(&a.slot).ok_or_else(|| CliError::input(format!("no slot named {}", a.slot), None))?;
    let language = Language::parse(&a.lang).ok_or_else(|| CliError::input(format!("no language named {}", a.lang), None))?;
    vehron_author::project::check_name(&a.name).map_err(|e| CliError::input(e, None))?;
    let dir = a.dir.clone().unwrap_or_else(|| PathBuf::from(&a.name));
    let (_, case_a) = packaged::find("vehicles", DEFAULT_VEHICLE).ok_or_else(|| CliError::run(format!("the packaged vehicle {DEFAULT_VEHICLE} is missing from this binary")))?;
    let case_a = std::str::from_utf8(case_a).map_err(|_| CliError::run(format!("the packaged vehicle {DEFAULT_VEHICLE} is not UTF-8")))?;
    let request = NewProject { name: &a.name, slot, language, dir: &dir, case_a_yaml: case_a };
    let written = vehron_author::new_project(&request).map_err(|e| {
        let code = match e.kind {
            NewErrorKind::Refused => EXIT_INPUT,
            NewErrorKind::Incomplete => EXIT_RUN,
            NewErrorKind::Io => EXIT_OUTPUT,
        };
        CliError { code, message: e.error.message, hint: e.error.hint }
    })?;
    let shown = dir.display().to_string();
    println!("wrote {shown}/: a {} {} model targeting vehron:models@0.2.0 ({})", language.name(), slot.name(), slot.world());
    for f in &written.files {
        println!("  {}", Path::new(&shown).join(f).display());
    }
    for (folder, count) in &written.vendored {
        println!("  {}/ ({count} files, copied verbatim)", Path::new(&shown).join(folder).display());
    }
    let ident = a.name.replace('-', "_");
    println!();
    println!("next:");
    println!("  vehron model build {shown}");
    println!("  vehron model test {shown}/out/{ident}.wasm --trace {shown}/traces/input.csv");
    println!("  vehron run {shown}/vehicle.yaml wltc_class3b    # a whole vehicle using it, on a packaged testcase");
    println!("{shown}/README.md says where to edit the model and how to run its own tests.");
    Ok(())
}
