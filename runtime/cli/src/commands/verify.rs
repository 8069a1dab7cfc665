//! `vehron verify PACKAGE`: is this case package what the program wrote,
//! and does it reproduce?
//!
//! 1. Every file against manifest.json ([`files`]): a changed, missing or
//!    unlisted file is tampering (exit 4); nothing is rerun then.
//! 2. The case is rerun from the package's own copies in a temporary
//!    folder ([`rerun`]) and summary.json and timeseries.csv are compared
//!    with the package's ([`diff_json`], [`diff_csv`]). Written by this
//!    program version and format: byte for byte, or exit 5 with the first
//!    difference. Written by another (or before format versions existed):
//!    exit 6 with a field-by-field report.

mod diff_csv;
mod diff_json;
mod files;
mod rerun;
mod verdict;

use crate::args::VerifyArgs;
use crate::error::{CliError, EXIT_DIFFERS, EXIT_OTHER_VERSION, EXIT_TAMPERED};
use serde_json::Value;
use std::path::Path;
use verdict::{Outcome, Versions};

pub fn verify(a: VerifyArgs) -> Result<(), CliError> {
    let pkg = a.package.as_path();
    let manifest = read_manifest(pkg)?;
    let written = Versions::of_package(&manifest, read_summary(pkg).as_ref());
    let ours = Versions::ours();
    let check = files::check(pkg, &manifest);
    let mut out = Outcome::new(pkg, written, ours, check);
    if out.files.tampered() {
        return out.finish(a.json, EXIT_TAMPERED);
    }
    let fail_code = if out.same_version() { EXIT_DIFFERS } else { EXIT_OTHER_VERSION };
    // Listed and intact: the summary reads (a listed file may still be bad JSON).
    let Some(summary) = read_summary(pkg) else {
        out.rerun_error = Some("summary.json is not a JSON object".into());
        return out.finish(a.json, fail_code);
    };
    let (v, t) = match rerun::load(pkg, &manifest, &summary) {
        Ok(pair) => pair,
        Err(e) => {
            out.rerun_error = Some(format!("the package's inputs do not load: {e}"));
            return out.finish(a.json, fail_code);
        }
    };
    if !a.json {
        eprintln!("rerunning {} · {} from the package's inputs ...", crate::report::shown(&v.body.name), crate::report::shown(&t.identity.name));
    }
    let done = match rerun::run(&v, &t) {
        Ok(r) => r,
        Err(e) if e.code == crate::error::EXIT_OUTPUT => return Err(e),
        Err(e) => {
            out.rerun_error = Some(e.message);
            return out.finish(a.json, fail_code);
        }
    };
    out.compare(pkg, &done.summary, &done.timeseries)?;
    drop(done);
    let code = match (out.same_version(), out.identical()) {
        (true, true) => crate::error::EXIT_OK,
        (true, false) => EXIT_DIFFERS,
        (false, _) => EXIT_OTHER_VERSION,
    };
    out.finish(a.json, code)
}

fn read_manifest(pkg: &Path) -> Result<Value, CliError> {
    if !pkg.is_dir() {
        return Err(CliError::input(format!("{} is not a folder", pkg.display()), Some("name a case package folder, as `vehron run` prints it".into())));
    }
    let path = pkg.join(files::MANIFEST);
    let bytes = std::fs::read(&path).map_err(|e| {
        let hint = "a case package holds manifest.json; name the folder `vehron run` printed".to_string();
        CliError::input(format!("{} is not a case package: cannot read manifest.json ({})", pkg.display(), vehron_config::io_reason(&e)), Some(hint))
    })?;
    match serde_json::from_slice::<Value>(&bytes) {
        Ok(v) if v.is_object() => Ok(v),
        Ok(_) => Err(CliError { code: EXIT_TAMPERED, message: format!("{}: is not a JSON object", path.display()), hint: None }),
        Err(e) => Err(CliError { code: EXIT_TAMPERED, message: format!("{}: is not valid JSON ({e})", path.display()), hint: Some("the manifest was damaged or edited".into()) }),
    }
}

fn read_summary(pkg: &Path) -> Option<Value> {
    let bytes = std::fs::read(pkg.join("summary.json")).ok()?;
    serde_json::from_slice::<Value>(&bytes).ok().filter(Value::is_object)
}
