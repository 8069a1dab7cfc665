//! `vehron run` and `vehron run-example`.

use crate::args::{OutputFlags, RunArgs, RunExampleArgs};
use crate::error::CliError;
use crate::{packaged, report, slots};
use std::path::{Path, PathBuf};
use vehron_config::{FileSource, RootedFilesystem, TestcaseConfig, VehicleConfig};

pub const CASE_MARKER: &str = ".vehron-case";

pub fn run(a: RunArgs) -> Result<(), CliError> {
    let (vehicle, testcase, parent) = match (&a.case, &a.vehicle, &a.testcase) {
        (Some(dir), _, _) => {
            if !dir.is_dir() {
                return Err(CliError::input(format!("case folder {} does not exist", dir.display()), Some("create one with `vehron init DIR`".into())));
            }
            if !dir.join(CASE_MARKER).is_file() {
                return Err(CliError::input(
                    format!("{} is not a VEHRON case folder (no {CASE_MARKER} marker)", dir.display()),
                    Some(format!("run `vehron init {}` first, or pass --vehicle and --testcase", dir.display())),
                ));
            }
            (dir.join("vehicle.yaml"), dir.join("testcase.yaml"), a.output.clone().unwrap_or_else(|| dir.join("output")))
        }
        (None, Some(v), Some(t)) => (v.clone(), t.clone(), a.output.clone().unwrap_or_else(|| PathBuf::from("output/cases"))),
        _ => return Err(CliError::input("give either --case DIR, or both --vehicle FILE and --testcase FILE", Some("`vehron run --help` shows the options".into()))),
    };
    let root = crate::root::for_files(a.root.as_deref(), &[&vehicle, &testcase])?;
    let fs = RootedFilesystem { root, packaged: Some(&packaged::lookup) };
    let v = vehron_config::load_vehicle(&vehicle, &fs)?;
    let t = vehron_config::load_testcase(&testcase, &fs)?;
    execute(&v, &t, &parent, &a.flags)
}

pub fn run_example(a: RunExampleArgs) -> Result<(), CliError> {
    let vname = a.vehicle_name.or(a.vehicle_flag).ok_or_else(|| CliError::input("name a packaged vehicle", Some("`vehron list-examples` lists them".into())))?;
    let tname = a.testcase_name.or(a.testcase_flag).ok_or_else(|| CliError::input("name a packaged testcase", Some("`vehron list-examples` lists them".into())))?;
    let (v, t) = load_example(&vname, &tname)?;
    let parent = a.output.unwrap_or_else(|| PathBuf::from("output/cases"));
    execute(&v, &t, &parent, &a.flags)
}

pub fn load_example(vname: &str, tname: &str) -> Result<(VehicleConfig, TestcaseConfig), CliError> {
    let unknown = |kind: &str, name: &str| {
        CliError::input(format!("no packaged {kind} named `{name}`"), Some(format!("available: {}", packaged::stems(if kind == "vehicle" { "vehicles" } else { "testcases" }).join(", "))))
    };
    let (vn, vb) = packaged::find("vehicles", vname).ok_or_else(|| unknown("vehicle", vname))?;
    let (tn, tb) = packaged::find("testcases", tname).ok_or_else(|| unknown("testcase", tname))?;
    let src: &dyn FileSource = &packaged::PackagedOnly;
    let v = vehron_config::parse_vehicle(vb, &format!("packaged:{vn}"), Path::new(""), src)?;
    let t = vehron_config::parse_testcase(tb, &format!("packaged:{tn}"), Path::new(""), src)?;
    Ok((v, t))
}

/// Runs a loaded pair and writes the case package under `parent`.
pub fn execute(v: &VehicleConfig, t: &TestcaseConfig, parent: &Path, flags: &OutputFlags) -> Result<(), CliError> {
    let quiet = flags.quiet;
    if !quiet {
        for w in v.warnings.iter().chain(&t.warnings) {
            report::say(w);
        }
        report::spec_sheet(v, t);
    }
    let factory = slots::Slots::new();
    let sim = vehron_engine::Simulation::new(v, t, &factory).map_err(|e| CliError::input(e, None))?;
    let mut progress = report::Progress::new(quiet);
    let result = sim.run(&mut |f, bus| progress.update(f, bus));
    progress.finish();
    let run = result.map_err(|e| CliError::run(format!("{e}\n  no case package was written")))?;
    let inputs = vehron_case::CaseInputs { vehicle: v, testcase: t, program_version: env!("CARGO_PKG_VERSION") };
    let opts = vehron_case::WriteOptions { created: Some(slots::now_rfc3339()), ..Default::default() };
    std::fs::create_dir_all(parent).map_err(|e| CliError::output(format!("cannot create output folder {}: {}", parent.display(), vehron_config::io_reason(&e))))?;
    let dir = vehron_case::write_case(parent, &inputs, &run, &opts).map_err(|e| CliError::output(e.to_string()))?;
    if flags.json {
        let s = vehron_case::summary_json(&inputs, &run);
        println!("{}", serde_json::to_string_pretty(&s).expect("summary serialises"));
    }
    if !quiet {
        report::headline(&run, &dir);
    }
    Ok(())
}
