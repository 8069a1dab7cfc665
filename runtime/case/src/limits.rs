//! The documented limit on a case package's time series, checked before
//! the run starts (README, "The case package").
//!
//! A streamed run needs no memory per row, but its CSV needs disk: about
//! 0.9 KB per row. Twenty million rows (about 18 GB of CSV; 2000 s at
//! dt 0.0001 s, or 23 days at the default 0.1 s) are far beyond any drive
//! cycle or range test, so a run whose time series could grow larger is a
//! mistake in `simulation.dt_s` or `max_duration_s` and is refused up
//! front with exit 2.

use vehron_config::yaml::{Node, Pos, Value};
use vehron_config::{Diagnostic, Severity, TestcaseConfig};

/// Most rows a case package's `timeseries.csv` may have.
pub const MAX_TIMESERIES_ROWS: u64 = 20_000_000;

/// Bytes of CSV per row without model channels (measured: 850–950), and
/// per model channel.
const ROW_BYTES: u64 = 900;
const EXTRA_CHANNEL_BYTES: u64 = 20;

/// Estimated CSV size of `rows` rows with `n_extra` model channels.
pub fn estimated_csv_bytes(rows: u64, n_extra: usize) -> u64 {
    rows.saturating_mul(ROW_BYTES + EXTRA_CHANNEL_BYTES * n_extra as u64)
}

/// Refuses a run that could record more than [`MAX_TIMESERIES_ROWS`]
/// rows, located at the testcase key that makes it so.
pub fn check_timeseries(t: &TestcaseConfig, max_rows: u64, n_extra: usize) -> Result<(), Diagnostic> {
    if max_rows <= MAX_TIMESERIES_ROWS {
        return Ok(());
    }
    let file = t.inputs.iter().find(|f| f.role == "testcase");
    let (display, tree) = match file {
        Some(f) => (f.display.clone(), vehron_config::reparse(f)),
        None => ("testcase".to_string(), None),
    };
    let dt_pos = tree.as_ref().and_then(|n| find(n, &["simulation", "dt_s"]));
    let dur_pos = tree.as_ref().and_then(|n| find(n, &["simulation", "max_duration_s"]));
    // Blame the step when it was set (the usual mistake), else the duration.
    let (pos, path) = match (dt_pos, dur_pos) {
        (Some(p), _) => (Some(p), "simulation.dt_s"),
        (None, Some(p)) => (Some(p), "simulation.max_duration_s"),
        (None, None) => (tree.as_ref().and_then(|n| find(n, &["simulation"])), "simulation.dt_s"),
    };
    let gb = estimated_csv_bytes(max_rows, n_extra) as f64 / 1e9;
    let message = format!(
        "dt_s {} s over up to {} s gives a time series of up to {max_rows} rows (about {gb:.1} GB of CSV); a case package holds at most {MAX_TIMESERIES_ROWS} rows",
        t.simulation.dt_s,
        t.max_duration_s()
    );
    let longest_s = (t.simulation.dt_s * MAX_TIMESERIES_ROWS.saturating_sub(1) as f64).round();
    let hint = format!("use a larger simulation.dt_s (0.1 s is the default) or a shorter simulation.max_duration_s: at dt_s {} s a run may last at most {longest_s} s", t.simulation.dt_s);
    Err(Diagnostic { severity: Severity::Error, file: display, pos, yaml_path: path.to_string(), message, hint: Some(hint) })
}

/// Position of the value at `path`, or of its key when it has no value.
fn find(node: &Node, path: &[&str]) -> Option<Pos> {
    let (key_pos, value) = vehron_config::entry(node, path)?;
    Some(if matches!(value.value, Value::Null) { key_pos } else { value.pos })
}
