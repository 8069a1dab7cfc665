//! What a run leaves behind: the energy books, how the run ended, the
//! final state and running counts, and — depending on the [`Recorder`] —
//! its time series (one [`Row`] per recorded master step plus the models'
//! extra channels).
//!
//! The [`RunResult`] never depends on rows being kept: everything a
//! summary needs is accumulated step by step, so a run of any length can
//! record nothing, stream its rows out, or keep a capped number in memory.

use vehron_core::{Bus, EnergyLedger, ModelInfo};

/// Cumulative DC-side energies at the end of a step, Wh (VEHRON's columns).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Cumulative {
    pub drive_wh: f64,
    pub regen_wh: f64,
    pub hvac_wh: f64,
    pub aux_wh: f64,
    pub net_wh: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// Completed master steps; the row's time is `tick × dt`.
    pub tick: u64,
    pub bus: Bus,
    pub energy: Cumulative,
}

/// Receives the recorded rows of a streamed run, in order, as the run goes.
pub trait RowSink {
    /// One recorded row and its `extra` model channels. A sink that can
    /// no longer keep up (disk full, folder gone) remembers why and
    /// returns `false`; it is not called again and reports the failure
    /// when its owner finishes it.
    fn row(&mut self, row: &Row, extra: &[f64]) -> bool;
}

/// Rows the in-memory mode keeps by default (about 0.5 GB); later rows
/// are dropped and [`RunResult::rows_truncated`] is set.
pub const IN_MEMORY_ROW_CAP: usize = 1_000_000;

enum Mode<'a> {
    None,
    Streamed(&'a mut dyn RowSink),
    InMemory { cap_rows: usize },
}

/// Where the time series of a run goes. Pass one to
/// [`Simulation::run`](crate::Simulation::run).
pub struct Recorder<'a> {
    mode: Mode<'a>,
    rows: Vec<Row>,
    extra: Vec<f64>,
    truncated: bool,
    sink_failed: bool,
}

impl<'a> Recorder<'a> {
    fn with(mode: Mode<'a>) -> Self {
        Self { mode, rows: Vec::new(), extra: Vec::new(), truncated: false, sink_failed: false }
    }

    /// Summary only (sweeps, calibration): no row is kept.
    pub fn none() -> Self {
        Self::with(Mode::None)
    }

    /// Every row goes to `sink` as it is made; memory does not grow with
    /// the run's length.
    pub fn streamed(sink: &'a mut dyn RowSink) -> Self {
        Self::with(Mode::Streamed(sink))
    }

    /// Rows kept in [`RunResult::rows`], at most [`IN_MEMORY_ROW_CAP`].
    pub fn in_memory() -> Self {
        Self::in_memory_capped(IN_MEMORY_ROW_CAP)
    }

    /// Rows kept in [`RunResult::rows`], at most `cap_rows`.
    pub fn in_memory_capped(cap_rows: usize) -> Self {
        Self::with(Mode::InMemory { cap_rows })
    }

    /// Whether rows go anywhere: a summary-only run skips building them.
    pub(crate) fn keeps_rows(&self) -> bool {
        !matches!(self.mode, Mode::None)
    }

    /// Reserves room for the rows a run expects (in-memory mode only).
    pub(crate) fn expect_rows(&mut self, rows: u64, n_extra: usize) {
        if let Mode::InMemory { cap_rows } = self.mode {
            let n = rows.min(cap_rows as u64).min(4_000_000) as usize;
            self.rows.reserve(n);
            self.extra.reserve(n * n_extra);
        }
    }

    #[inline]
    pub(crate) fn record(&mut self, row: Row, extra: &[f64]) {
        match &mut self.mode {
            Mode::None => {}
            Mode::Streamed(sink) => {
                if !self.sink_failed && !sink.row(&row, extra) {
                    self.sink_failed = true;
                }
            }
            Mode::InMemory { cap_rows } => {
                if self.rows.len() < *cap_rows {
                    self.rows.push(row);
                    self.extra.extend_from_slice(extra);
                } else {
                    self.truncated = true;
                }
            }
        }
    }

    /// Kept rows and their extra channels, and whether rows were dropped.
    pub(crate) fn into_parts(self) -> (Vec<Row>, Vec<f64>, bool) {
        (self.rows, self.extra, self.truncated)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    DistanceReached,
    CycleComplete,
    MaxDuration,
    SocMin,
}

impl StopReason {
    pub fn as_str(self) -> &'static str {
        match self {
            StopReason::DistanceReached => "distance_reached",
            StopReason::CycleComplete => "cycle_complete",
            StopReason::MaxDuration => "max_duration",
            StopReason::SocMin => "soc_min",
        }
    }
}

/// A model in the run, with the rate it ran at.
#[derive(Debug, Clone, PartialEq)]
pub struct ModuleRecord {
    pub slot: &'static str,
    pub info: ModelInfo,
    pub rate_divisor: u32,
    /// What a sandboxed guest printed during the run, if anything.
    pub output: Option<String>,
}

#[derive(Debug, Clone)]
pub struct RunResult {
    pub dt_s: f64,
    /// Recorded rows; filled only by [`Recorder::in_memory`].
    pub rows: Vec<Row>,
    /// The in-memory cap was reached and later rows were dropped.
    pub rows_truncated: bool,
    /// Column names of model extra channels (`battery.v_rc1_V`, ...).
    pub extra_columns: Vec<String>,
    /// Row-major, `extra_columns.len()` values per kept row.
    pub extra: Vec<f64>,
    pub ledger: EnergyLedger,
    pub stop: StopReason,
    pub initial: Bus,
    /// The state at the end of the run (after the final flush).
    pub last: Bus,
    pub soc_initial: f64,
    pub modules: Vec<ModuleRecord>,
    /// Run-time notes for the user (trace shortfall, refused regen, ...).
    pub warnings: Vec<String>,
    /// Master steps simulated (rows may be decimated in range tests).
    pub steps: u64,
    /// Master steps during which the charger delivered power.
    pub charge_steps: u64,
    /// Master steps that ended at standstill (|v| < 0.1 m/s).
    pub idle_steps: u64,
    /// Passes of the drive cycle driven (fractional), if any.
    pub cycle_passes: Option<f64>,
    pub record_stride: u64,
}

/// Below this speed, m/s, a step counts as idle (VEHRON's threshold).
pub const IDLE_SPEED_MS: f64 = 0.1;

impl RunResult {
    pub fn last(&self) -> &Bus {
        &self.last
    }

    pub fn sim_time_s(&self) -> f64 {
        self.steps as f64 * self.dt_s
    }

    /// Time spent at standstill, s: a whole number of steps.
    pub fn idle_time_s(&self) -> f64 {
        ticks_to_s(self.idle_steps, self.dt_s)
    }

    pub fn distance_km(&self) -> f64 {
        self.last().distance_m / 1000.0
    }

    /// Net DC energy per distance, kWh/100 km (0 when the car did not move).
    pub fn kwh_per_100km(&self) -> f64 {
        let km = self.distance_km();
        if km > 0.0 {
            self.ledger.net_j() / 3.6e6 / km * 100.0
        } else {
            0.0
        }
    }
}

/// `ticks × dt_s` rounded to the decimals of `dt_s` as written, so 2347
/// steps of 0.1 s read 234.7 and not 234.70000000000002.
pub fn ticks_to_s(ticks: u64, dt_s: f64) -> f64 {
    let raw = ticks as f64 * dt_s;
    let text = format!("{dt_s}");
    let Some((_, frac)) = text.split_once('.') else { return raw };
    let decimals = frac.len() as i32;
    if text.contains('e') || decimals > 12 {
        return raw;
    }
    let scale = 10f64.powi(decimals);
    let rounded = (raw * scale).round() / scale;
    if rounded.is_finite() {
        rounded
    } else {
        raw
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_times_have_the_step_decimals() {
        assert_eq!(ticks_to_s(2347, 0.1), 234.7);
        assert_eq!(ticks_to_s(3, 0.1), 0.3);
        assert_eq!(ticks_to_s(7, 0.25), 1.75);
        assert_eq!(ticks_to_s(12, 1.0), 12.0);
        assert_eq!(ticks_to_s(0, 0.0001), 0.0);
        assert_eq!(ticks_to_s(123_456, 0.0001), 12.3456);
    }
}
