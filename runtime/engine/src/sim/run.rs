//! Running a built [`Simulation`] to its stop: the row loop, the stop
//! conditions, the end-of-run flush and the result.

use super::{builtin_modules, modules, RunError, Simulation};
use crate::record::{ModuleRecord, Recorder, Row, RunResult, StopReason, IDLE_SPEED_MS};
use vehron_core::*;

impl Simulation {
    /// Master steps the run can take at most (its duration guard, or the
    /// end of a drive cycle).
    pub fn max_steps(&self) -> u64 {
        self.plan.cycle_ticks.unwrap_or(self.plan.max_ticks).min(self.plan.max_ticks)
    }

    /// Rows the run can record at most: one per `record_stride` steps
    /// plus the final one. Known before the run, so an oversized time
    /// series can be refused up front.
    pub fn max_rows(&self) -> u64 {
        self.max_steps() / self.plan.record_stride + 1
    }

    /// Runs to a stop condition, handing each recorded row to `recorder`.
    /// `progress` is called about 200 times.
    ///
    /// On an x86-64 CPU with AVX2 the loop runs as a copy compiled for it:
    /// its three-operand forms save the register moves of the baseline
    /// (about 9% of the instructions of a step). The results are the same
    /// bits: Rust never fuses a multiply and an add on its own, and every
    /// other operation is IEEE-exact on both paths (`tests/summary_only.rs`; `scripts/same-results.sh` on release builds).
    pub fn run(self, recorder: Recorder<'_>, progress: &mut dyn FnMut(f64, &Bus)) -> Result<RunResult, RunError> {
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU was just seen to support AVX2.
            return unsafe { self.run_avx2(recorder, progress) };
        }
        self.run_loop(recorder, progress)
    }

    /// [`Simulation::run`] on the loop compiled for the baseline CPU,
    /// whatever this one supports: for tests that hold the two copies to
    /// the same bits.
    #[doc(hidden)]
    pub fn run_baseline(self, recorder: Recorder<'_>, progress: &mut dyn FnMut(f64, &Bus)) -> Result<RunResult, RunError> {
        self.run_loop(recorder, progress)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn run_avx2(self, recorder: Recorder<'_>, progress: &mut dyn FnMut(f64, &Bus)) -> Result<RunResult, RunError> {
        self.run_loop(recorder, progress)
    }

    #[inline(always)]
    fn run_loop(mut self, mut recorder: Recorder<'_>, progress: &mut dyn FnMut(f64, &Bus)) -> Result<RunResult, RunError> {
        let initial = self.bus;
        let soc_initial = self.bus.soc;
        let expected = self.max_steps();
        let stride = self.plan.record_stride;
        recorder.expect_rows(self.max_rows(), self.extra.len());
        let records = recorder.keeps_rows();
        // Countdowns to the next recorded row and progress report, so the
        // loop divides nothing per step.
        let mut row = Every::new(stride);
        let mut report = Every::new((expected / 200).max(1));
        let (mut charge_steps, mut idle_steps) = (0u64, 0u64);
        let charging = self.fed.charging;
        let stops = Stops::of(&self.plan, expected);
        let mut tick = 0u64;
        let stop = loop {
            self.step(tick)?;
            tick += 1;
            // Without charging the charge power stays +0 (see `Fed`).
            if charging {
                charge_steps += u64::from(self.bus.p_external_charge_w > 0.0);
            }
            idle_steps += u64::from(self.bus.v_ms.abs() < IDLE_SPEED_MS);
            let stop = if stops.none_yet(tick, &self.bus) { None } else { self.stop_reason(tick) };
            let row_due = row.due();
            if stop.is_some() {
                self.flush(tick)?;
            }
            if records && (row_due || stop.is_some()) {
                recorder.record(Row { tick, bus: self.bus, energy: modules::cumulative(&self.ledger) }, &self.extra);
            }
            if report.due() {
                progress(tick as f64 / expected as f64, &self.bus);
            }
            if let Some(s) = stop {
                break s;
            }
        };
        Ok(self.result(recorder, Ended { stop, initial, soc_initial, steps: tick, charge_steps, idle_steps }))
    }

    /// The result of a run that ended as `end` says (after its flush).
    pub(super) fn result(self, recorder: Recorder<'_>, end: Ended) -> RunResult {
        let Ended { stop, initial, soc_initial, steps: tick, charge_steps, idle_steps } = end;
        let dt = self.plan.dt_s;
        let stride = self.plan.record_stride;
        let mut modules = vec![
            ModuleRecord { slot: "battery", info: self.battery.info().clone(), rate_divisor: self.plan.rates.battery.get(), output: self.battery.captured_output() },
            ModuleRecord { slot: "hvac", info: self.hvac.info().clone(), rate_divisor: self.plan.rates.hvac.get(), output: self.hvac.captured_output() },
        ];
        modules.extend(builtin_modules(&self.plan, self.motor.info(), self.motor.captured_output()));
        let extra_columns = self.extra_columns();
        let mut warnings = modules::run_warnings(&self.ledger);
        let (rows, extra, rows_truncated) = recorder.into_parts();
        if rows_truncated {
            warnings.push(format!("only the first {} rows of the time series were kept in memory", rows.len()));
        }
        RunResult {
            dt_s: dt,
            rows,
            rows_truncated,
            extra_columns,
            extra,
            ledger: self.ledger,
            stop,
            initial,
            last: self.bus,
            soc_initial,
            modules,
            warnings,
            steps: tick,
            charge_steps,
            idle_steps,
            cycle_passes: self.plan.route.pass_s().map(|p| tick as f64 * dt / p),
            record_stride: stride,
        }
    }

    /// Why the run stops after `tick` steps, if it does; in the order
    /// the reasons are tried, so the first that holds is named.
    pub(super) fn stop_reason(&self, tick: u64) -> Option<StopReason> {
        let p = &self.plan;
        if p.distance_m.is_some_and(|d| self.bus.distance_m >= d) {
            Some(StopReason::DistanceReached)
        } else if p.cycle_ticks.is_some_and(|n| tick >= n) {
            Some(StopReason::CycleComplete)
        } else if p.stop_on_soc_min && self.bus.soc <= p.soc_min {
            Some(StopReason::SocMin)
        } else if tick >= p.max_ticks {
            Some(StopReason::MaxDuration)
        } else {
            None
        }
    }

    /// Stops the run before a NaN or infinity reaches an output. The
    /// sum is tested in line, every step; the search is out of line.
    #[inline(always)]
    pub(super) fn check_finite(&self, k: u64, books: bool) -> Result<(), RunError> {
        match crate::finite::sum_is_finite(&self.bus, &self.ledger, &self.extra, books) {
            true => Ok(()),
            false => self.find_non_finite(k),
        }
    }

    /// The sum was not finite: the value that is not, if any.
    #[cold]
    #[inline(never)]
    fn find_non_finite(&self, k: u64) -> Result<(), RunError> {
        use crate::finite::*;
        let infos = [self.battery.info(), self.hvac.info(), self.motor.info()];
        culprit(&self.bus, &self.ledger, &self.extra, infos).map_or(Ok(()), |bad| Err(run_error(bad, k, &self.plan, infos, self.calls)))
    }

    /// Integrates the partial windows of trailing modules at the end.
    pub(super) fn flush(&mut self, tick: u64) -> Result<(), RunError> {
        self.battery_step(tick.saturating_sub(1))?;
        self.thermal_step();
        self.coolant_step();
        self.check_finite(tick.saturating_sub(1), true)
    }
}

/// How a run ended: what its result records besides the state.
pub(super) struct Ended {
    pub stop: StopReason,
    pub initial: Bus,
    pub soc_initial: f64,
    pub steps: u64,
    pub charge_steps: u64,
    pub idle_steps: u64,
}

/// The stop conditions folded into three comparisons, to clear the
/// steps where none holds without trying them one by one.
pub(super) struct Stops {
    /// Every tick condition (cycle complete, max duration) holds from here.
    pub first_tick: u64,
    /// The distance stop, or +∞ without one.
    pub distance_m: f64,
    /// The SoC stop, or −∞ when the run does not stop on SoC.
    soc_min: f64,
}

impl Stops {
    pub fn of(p: &crate::plan::Plan, max_steps: u64) -> Self {
        Self { first_tick: max_steps, distance_m: p.distance_m.unwrap_or(f64::INFINITY), soc_min: if p.stop_on_soc_min { p.soc_min } else { f64::NEG_INFINITY } }
    }

    /// Whether no stop condition holds after `tick` steps. False when one
    /// may: [`Simulation::stop_reason`] then decides which (a distance of
    /// +∞ or a SoC at −∞ is only ever looked at again there).
    #[inline]
    fn none_yet(&self, tick: u64, b: &Bus) -> bool {
        tick < self.first_tick && b.distance_m < self.distance_m && b.soc > self.soc_min
    }
}

/// True once every `n` calls (on the n-th, 2n-th, ...): what
/// `tick.is_multiple_of(n)` says after the tick was counted, without a
/// division per step.
struct Every {
    left: u64,
    n: u64,
}

impl Every {
    fn new(n: u64) -> Self {
        Self { left: n, n }
    }

    #[inline]
    fn due(&mut self) -> bool {
        self.left -= 1;
        if self.left == 0 {
            self.left = self.n;
            true
        } else {
            false
        }
    }
}
