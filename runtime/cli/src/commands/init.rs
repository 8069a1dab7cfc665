//! `vehron init`: a case folder with a marker, a README, a vehicle, a
//! testcase and an empty output folder.

use super::run::CASE_MARKER;
use crate::args::InitArgs;
use crate::error::CliError;
use crate::packaged;
use std::io::{BufRead, IsTerminal, Write};
use std::path::PathBuf;

pub const DEFAULT_VEHICLE: &str = "case_a_compact_fastback_84kwh";
pub const DEFAULT_TESTCASE: &str = "wltc_class3b";

pub fn init(a: InitArgs) -> Result<(), CliError> {
    let dir = a.dir.clone().unwrap_or_else(|| PathBuf::from("."));
    if dir.join(CASE_MARKER).exists() && !a.force {
        return Err(CliError::input(format!("{} is already a VEHRON case", dir.display()), Some("pass --force to re-initialise it (vehicle.yaml and testcase.yaml are replaced)".into())));
    }
    let interactive = std::io::stdin().is_terminal() && std::io::stderr().is_terminal();
    let vehicle = pick(a.vehicle, "vehicles", DEFAULT_VEHICLE, "Vehicle", interactive)?;
    let testcase = pick(a.testcase, "testcases", DEFAULT_TESTCASE, "Testcase", interactive)?;
    let (_, vb) = packaged::find("vehicles", &vehicle).expect("picked from the list");
    let (_, tb) = packaged::find("testcases", &testcase).expect("picked from the list");
    let io = |e: std::io::Error, what: &str| CliError::output(format!("cannot write {what} in {}: {}", dir.display(), vehron_config::io_reason(&e)));
    std::fs::create_dir_all(dir.join("output")).map_err(|e| io(e, "the case folder"))?;
    let name = std::fs::canonicalize(&dir).ok().and_then(|p| p.file_name().map(|n| n.to_string_lossy().into_owned())).unwrap_or_else(|| "case".into());
    let files: [(&str, Vec<u8>); 4] = [
        ("vehicle.yaml", vb.to_vec()),
        ("testcase.yaml", tb.to_vec()),
        ("README.md", readme(&name, &vehicle, &testcase).into_bytes()),
        (CASE_MARKER, format!("vehron_version: \"{}\"\ncase_name: \"{name}\"\nvehicle: \"{vehicle}\"\ntestcase: \"{testcase}\"\n", env!("CARGO_PKG_VERSION")).into_bytes()),
    ];
    for (file, bytes) in files {
        std::fs::write(dir.join(file), bytes).map_err(|e| io(e, file))?;
    }
    eprintln!("initialised VEHRON case at {} (vehicle {vehicle}, testcase {testcase})", dir.display());
    eprintln!("edit vehicle.yaml and testcase.yaml, then: vehron run --case {}", dir.display());
    Ok(())
}

fn pick(given: Option<String>, kind: &str, default: &str, label: &str, interactive: bool) -> Result<String, CliError> {
    let choices = packaged::stems(kind);
    let chosen = match given {
        Some(g) => g,
        None if interactive => {
            eprint!("{label} [{default}] ({}): ", choices.join(", "));
            let _ = std::io::stderr().flush();
            let mut line = String::new();
            std::io::stdin().lock().read_line(&mut line).map_err(|e| CliError::input(format!("cannot read the answer: {e}"), None))?;
            let line = line.trim();
            if line.is_empty() {
                default.to_string()
            } else {
                line.to_string()
            }
        }
        None => default.to_string(),
    };
    let stem = chosen.strip_suffix(".yaml").unwrap_or(&chosen).to_string();
    if !choices.contains(&stem.as_str()) {
        return Err(CliError::input(format!("no packaged {} named `{stem}`", kind.trim_end_matches('s')), Some(format!("available: {}", choices.join(", ")))));
    }
    Ok(stem)
}

fn readme(name: &str, vehicle: &str, testcase: &str) -> String {
    format!(
        "# {name}\n\nA VEHRON case folder, started from the packaged vehicle `{vehicle}` and testcase `{testcase}`.\n\n\
         - `vehicle.yaml` — the vehicle: body, battery, motor, HVAC, ...\n\
         - `testcase.yaml` — the route, environment, payload and run settings\n\
         - `output/` — one case package per run\n\n\
         Run it with `vehron run --case .` from this folder. `vehron validate vehicle.yaml testcase.yaml` checks the files without running.\n\n## Notes\n\n"
    )
}
