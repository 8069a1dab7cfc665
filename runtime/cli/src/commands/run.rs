//! `vehron run` and `vehron run-example`.

use crate::args::{OutputFlags, RunArgs, RunExampleArgs};
use crate::error::CliError;
use crate::{packaged, report, slots};
use std::path::{Path, PathBuf};
use vehron_config::{FileSource, RootedFilesystem, TestcaseConfig, VehicleConfig};

pub const CASE_MARKER: &str = ".vehron-case";

pub fn run(a: RunArgs) -> Result<(), CliError> {
    // `vehron run VEHICLE TESTCASE` is `--vehicle VEHICLE --testcase TESTCASE`.
    let vehicle_arg = a.vehicle.clone().or_else(|| a.vehicle_file.clone());
    let testcase_arg = a.testcase.clone().or_else(|| a.testcase_file.clone());
    let (vehicle, testcase, parent) = match (&a.case, &vehicle_arg, &testcase_arg) {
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
        _ => return Err(CliError::input("give either --case DIR, or a vehicle and a testcase (`vehron run VEHICLE.yaml TESTCASE`)", Some("`vehron run --help` shows the options".into()))),
    };
    // `--testcase wltc_class3b`: a packaged testcase by name, when no file
    // of that name exists (a model author's vehicle against a standard cycle).
    let packaged_testcase = a.case.is_none().then(|| packaged_testcase(&testcase)).flatten();
    let files: Vec<&Path> = if packaged_testcase.is_some() { vec![&vehicle] } else { vec![&vehicle, &testcase] };
    let root = crate::root::for_files(a.root.as_deref(), &files)?;
    let fs = RootedFilesystem { root, packaged: Some(&packaged::lookup) };
    slots::require_signed(&a.trust.require_signed)?;
    let v = vehron_config::load_vehicle(&vehicle, &fs)?;
    let t = match packaged_testcase {
        Some((name, bytes)) => vehron_config::parse_testcase(bytes, &format!("packaged:{name}"), Path::new(""), &packaged::PackagedOnly)?,
        None => vehron_config::load_testcase(&testcase, &fs)?,
    };
    execute(&v, &t, &parent, &a.flags)
}

/// The packaged testcase a `--testcase` argument names: a bare name (no
/// folder, no `.yaml`) that is not a file here.
fn packaged_testcase(arg: &Path) -> Option<(&'static str, &'static [u8])> {
    let name = arg.to_str()?;
    if name.contains(['/', '\\']) || name.ends_with(".yaml") || name.ends_with(".yml") || std::fs::symlink_metadata(arg).is_ok() {
        return None;
    }
    packaged::find("testcases", name)
}

pub fn run_example(a: RunExampleArgs) -> Result<(), CliError> {
    let vname = a.vehicle_name.or(a.vehicle_flag).ok_or_else(|| CliError::input("name a packaged vehicle", Some("`vehron list-examples` lists them".into())))?;
    let tname = a.testcase_name.or(a.testcase_flag).ok_or_else(|| CliError::input("name a packaged testcase", Some("`vehron list-examples` lists them".into())))?;
    slots::require_signed(&a.trust.require_signed)?;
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

/// Runs a loaded pair and writes the case package under `parent`. The
/// package path is the last line on stdout (unless `--json`).
pub fn execute(v: &VehicleConfig, t: &TestcaseConfig, parent: &Path, flags: &OutputFlags) -> Result<(), CliError> {
    let quiet = flags.quiet;
    if !quiet {
        for w in v.warnings.iter().chain(&t.warnings) {
            report::say(w);
        }
        report::spec_sheet(v, t);
    }
    let mut progress = report::Progress::new(quiet);
    let result = run_and_package(v, t, parent, &mut |f, bus| progress.update(f, bus));
    progress.finish();
    let (run, dir) = result?;
    let inputs = vehron_case::CaseInputs { vehicle: v, testcase: t, program_version: env!("CARGO_PKG_VERSION") };
    if flags.json {
        let s = vehron_case::summary_json(&inputs, &run);
        println!("{}", serde_json::to_string_pretty(&s).expect("summary serialises"));
    }
    if !quiet {
        report::headline(&run, inputs.vehicle, &dir);
    }
    if !flags.json {
        // For scripts: `dir=$(vehron run ...)`.
        println!("{}", dir.display());
    }
    Ok(())
}

/// The run and its package, printing nothing: the package folder is
/// claimed before the run, the time series streams into it, and it is
/// completed and renamed into place after the run.
pub fn run_and_package(v: &VehicleConfig, t: &TestcaseConfig, parent: &Path, progress: &mut dyn FnMut(f64, &vehron_core::Bus)) -> Result<(vehron_engine::RunResult, PathBuf), CliError> {
    refuse_nested_output(parent)?;
    let factory = slots::Slots::new();
    let sim = vehron_engine::Simulation::new(v, t, &factory).map_err(CliError::slot_load)?;
    let extra_columns = sim.extra_columns();
    vehron_case::check_timeseries(t, sim.max_rows(), extra_columns.len()).map_err(|d| CliError::input(d.to_string(), None))?;
    let inputs = vehron_case::CaseInputs { vehicle: v, testcase: t, program_version: env!("CARGO_PKG_VERSION") };
    let out_err = |e: vehron_case::CaseError| CliError::output(e.to_string());
    std::fs::create_dir_all(parent).map_err(|e| CliError::output(format!("cannot create output folder {}: {}", parent.display(), vehron_config::io_reason(&e))))?;
    // Declared before the writer, so on an early return the writer stops
    // first and then the unfinished package folder is removed.
    let pending = vehron_case::PendingCase::create(parent, &vehron_case::case_name(&inputs)).map_err(out_err)?;
    let mut writer = pending.timeseries_writer(&extra_columns, sim.plan().dt_s).map_err(out_err)?;
    let result = sim.run(vehron_engine::Recorder::streamed(&mut writer), progress);
    let run = result.map_err(|e| CliError::run(format!("{e}\n  no case package was written")))?;
    let streamed = writer.finish().map_err(out_err)?;
    let opts = vehron_case::WriteOptions { created: Some(slots::now_rfc3339()), ..Default::default() };
    let dir = pending.finish(&inputs, &run, Some(streamed), &opts).map_err(out_err)?;
    Ok((run, dir))
}

/// A package written inside another would hold files the outer
/// manifest does not cover.
fn refuse_nested_output(parent: &Path) -> Result<(), CliError> {
    let Some(outer) = vehron_case::enclosing_package(parent) else { return Ok(()) };
    Err(CliError::input(
        format!("the output folder {} is inside the case package {}", parent.display(), outer.display()),
        Some(format!("write new packages beside it, not into it: pass --output {}", outer.parent().map_or_else(|| ".".into(), |p| p.display().to_string()))),
    ))
}
