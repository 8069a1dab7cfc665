//! A case package for a case of a sweep (`outputs.packages: all`), the
//! same package `vehron run` writes, named after the case id with the
//! package counter (`cases/case_00042_001`). Its manifest has no
//! creation time, so a package is a function of its case like the
//! tables; a case rerun after a crash whose package was already written
//! gets a second package (`_002`), never a replaced one.
//!
//! With `outputs.packages: failed` only a case whose run failed gets a
//! folder, of its inputs and error, to rerun it from ([`write_failed`]).

use crate::case::PreparedCase;
use serde_json::Value;
use std::path::Path;
use vehron_case::{CaseInputs, PendingCase, WriteOptions};
use vehron_engine::{Recorder, Simulation, SlotFactory};

/// Runs the case into a package under `parent` and returns its summary.
pub(crate) fn run_and_write(case: &PreparedCase, slots: &dyn SlotFactory, version: &str, parent: &Path, timeseries: bool) -> Result<Value, String> {
    let (v, t) = (&case.vehicle, &case.testcase);
    let sim = Simulation::new(v, t, slots).map_err(|e| format!("cannot load the models: {e}"))?;
    let inputs = CaseInputs { vehicle: v, testcase: t, program_version: version };
    let pkg_err = |e: vehron_case::CaseError| format!("cannot write its case package: {e}");
    let pending = PendingCase::create(parent, &vehron_case::slug(&case.id)).map_err(pkg_err)?;
    let opts = WriteOptions { created: None, no_plots: false };
    let run = if timeseries {
        let extra = sim.extra_columns();
        vehron_case::check_timeseries(t, sim.max_rows(), extra.len()).map_err(|d| d.to_string())?;
        let mut writer = pending.timeseries_writer(&extra, sim.plan().dt_s).map_err(pkg_err)?;
        let run = sim.run(Recorder::streamed(&mut writer), &mut |_, _| {}).map_err(|e| e.to_string())?;
        let streamed = writer.finish().map_err(pkg_err)?;
        pending.finish(&inputs, &run, Some(streamed), &opts).map_err(pkg_err)?;
        run
    } else {
        let run = sim.run(Recorder::none(), &mut |_, _| {}).map_err(|e| e.to_string())?;
        pending.finish(&inputs, &run, None, &opts).map_err(pkg_err)?;
        run
    };
    Ok(vehron_case::summary_json(&inputs, &run))
}

/// Writes the folder a failed case is rerun from (`cases/<id>_001`) and
/// returns the error for its row. The row does not name the folder: a
/// case rerun after a crash may get `_002`, and the tables must not
/// depend on that; it says so only when the folder could not be written.
pub(crate) fn write_failed(case: &PreparedCase, version: &str, parent: &Path, error: String) -> String {
    let inputs = CaseInputs { vehicle: &case.vehicle, testcase: &case.testcase, program_version: version };
    match PendingCase::create(parent, &vehron_case::slug(&case.id)).and_then(|p| p.finish_failed(&inputs, &error)) {
        Ok(_) => error,
        Err(e) => format!("{error} (its folder of inputs could not be written: {e})"),
    }
}
