//! The lane engine: up to four cases of one testcase (same route, dt and
//! rate divisors) run in lock-step, each case's per-step numbers one lane
//! of an [`F64x4`], so the master step's arithmetic runs as AVX2 vectors.
//! Every case's result is the summary-only [`Simulation::run`]'s to the bit.
//!
//! Covered (the "common path", [`lane_ready`]): the native motor without
//! a map or derating, single-factor regen, a Crr road load (no coastdown),
//! no charger or charging window, no pack conditioning, no model channels.
//! The battery, HVAC and thermal modules may be any: they act on a slow
//! window, per lane, through the lane's own [`Simulation`] methods (the
//! scalar code itself) — except a native untabled Rint pack, whose window
//! steps in lanes ([`pack`]: the model's own code at `F64x4`) when every
//! case of the group has one (such cases are grouped together). The master step is the generic model code
//! (`road_load`, `Reducer`, `MotorCore`, `twin_output`, `RegenParams::step`)
//! at `F64x4`; the engine's stages around it (powertrain, books) are
//! written again here for lanes ([`step`]), branch by branch as selects.
//!
//! A lane leaves the lock-step when its case leaves the common path: a
//! battery limit binds, a model fails or states something the checks
//! refuse, a value is not finite, or its SoC reaches a stop that the other
//! cases do not share. Its case is then run again from the start on the
//! scalar engine (which gives whatever result or error it gives); the
//! other lanes carry on. A case not on the common path runs on the scalar
//! engine from the start, as does every case on a CPU without AVX2.

mod pack;
mod state;
mod step;

use super::Simulation;
use crate::plan::SlotFactory;
use crate::record::{Recorder, RunResult};
use crate::sim::modules::MotorSlot;
use crate::sim::RunError;
use vehron_config::{TestcaseConfig, VehicleConfig};
use vehron_core::lanes::{F64x4, LANES};
use vehron_core::slots::SlotLoadError;
use vehron_models::regen::Routing;

/// One case's outcome: its run's result or error, or why it could not be
/// built.
pub type CaseOutcome = Result<Result<RunResult, RunError>, SlotLoadError>;

/// Runs every vehicle on `t`, summary-only, four at a time in lock-step
/// where they can be; each outcome is what
/// `Simulation::new(v, t, slots)?.run(Recorder::none(), ..)` gives.
pub fn run_cases(vehicles: &[&VehicleConfig], t: &TestcaseConfig, slots: &dyn SlotFactory) -> Vec<CaseOutcome> {
    run_cases_by_path(vehicles, t, slots).into_iter().map(|(o, _)| o).collect()
}

/// Which engine gave a case's outcome.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CasePath {
    /// The lock-step, to its stop.
    Lanes,
    /// The scalar engine, after its lane left the lock-step.
    Rerun,
    /// The scalar engine from the start (or no run: the case failed to build).
    Scalar,
}

/// [`run_cases`] with the path each outcome took, for tests that hold
/// the lock-step to covering what it should.
#[doc(hidden)]
pub fn run_cases_by_path(vehicles: &[&VehicleConfig], t: &TestcaseConfig, slots: &dyn SlotFactory) -> Vec<(CaseOutcome, CasePath)> {
    let mut out: Vec<Option<(CaseOutcome, CasePath)>> = vehicles.iter().map(|_| None).collect();
    // Cases whose packs step in lanes are grouped apart from the others,
    // so a group either steps every battery in lanes or none.
    let (mut packs_ready, mut ready): (Vec<Numbered>, Vec<Numbered>) = (Vec::new(), Vec::new());
    for (i, v) in vehicles.iter().enumerate() {
        match Simulation::new(v, t, slots) {
            Err(e) => out[i] = Some((Err(e), CasePath::Scalar)),
            Ok(sim) if avx2() && lane_ready(&sim) && pack::native_rint(&sim).is_some() => packs_ready.push((i, sim)),
            Ok(sim) if avx2() && lane_ready(&sim) => ready.push((i, sim)),
            Ok(sim) => out[i] = Some((Ok(scalar(sim)), CasePath::Scalar)),
        }
    }
    let mut groups: Vec<Vec<Numbered>> = Vec::new();
    for mut cases in [packs_ready, ready] {
        while !cases.is_empty() {
            groups.push(cases.drain(..cases.len().min(LANES)).collect());
        }
    }
    for group in groups {
        if group.len() == 1 {
            // one case alone: a lock-step of one lane costs more than the scalar loop
            let (id, sim) = group.into_iter().next().expect("one case");
            out[id] = Some((Ok(scalar(sim)), CasePath::Scalar));
            continue;
        }
        let (ids, sims): (Vec<usize>, Vec<Simulation>) = group.into_iter().unzip();
        // Some only where every case of the group has a native pack.
        let cores: Option<Vec<_>> = sims.iter().map(pack::native_rint).collect();
        // SAFETY: only cases of CPUs seen to support AVX2 are `ready`.
        let results = unsafe { step::run_avx2(sims, cores) };
        for (id, r) in ids.into_iter().zip(results) {
            // A lane that left the lock-step runs again on the scalar engine.
            out[id] = Some(match r {
                Some(r) => (Ok(Ok(r)), CasePath::Lanes),
                None => (Simulation::new(vehicles[id], t, slots).map(scalar), CasePath::Rerun),
            });
        }
    }
    out.into_iter().map(|o| o.expect("every case has an outcome")).collect()
}

/// A built case with its place in the caller's list.
type Numbered = (usize, Simulation);

fn scalar(sim: Simulation) -> Result<RunResult, RunError> {
    sim.run(Recorder::none(), &mut |_, _| {})
}

fn avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    return std::is_x86_feature_detected!("avx2");
    #[cfg(not(target_arch = "x86_64"))]
    false
}

/// Whether a built case is on the common path the lane step covers, with
/// parameters for which the native motor's output always passes
/// [`vehron_core::slots::check_motor_output`] when finite (so the lane
/// step checks finiteness only) and every clamp bound is ordered (the
/// lanes' clamp skips `f64::clamp`'s check).
pub fn lane_ready(s: &Simulation) -> bool {
    let p = &s.plan;
    let MotorSlot::Native(m) = &s.motor else { return false };
    let c = m.params();
    let efficiency = |e: f64| e > 0.0 && e <= 1.0;
    let motor_ok = c.map.is_none()
        && m.derate().is_none()
        && efficiency(c.min_efficiency)
        && efficiency(c.max_efficiency)
        && c.min_efficiency <= c.max_efficiency
        && c.base_efficiency.is_finite()
        && c.regen_efficiency.is_none_or(efficiency)
        && efficiency(c.inverter_efficiency)
        && [c.peak_power_w, c.peak_torque_nm, c.regen_power_w, c.regen_torque_nm, c.max_speed_rads, c.base_speed_rads].iter().all(|x| x.is_finite() && *x >= 0.0)
        && c.max_speed_rads == p.motor_setup.max_speed_rads;
    motor_ok
        && s.extra.is_empty()
        && p.charger.is_none()
        && p.constant_charge.is_none()
        && p.pack_conditioning.is_none()
        && p.regen.routing == Routing::SingleFactor
        && p.road.coastdown.is_none()
        && !s.fed.charging
        && !s.fed.conditioning
}

/// Whether a built case's battery window steps in lanes when its group
/// has only such cases (a native untabled Rint, [`pack`]); other cases
/// on the common path step their battery through their own slot.
pub fn pack_in_lanes(s: &Simulation) -> bool {
    pack::native_rint(s).is_some()
}

/// `x` with lane `i` replaced by `v`.
fn with_lane(mut x: F64x4, i: usize, v: f64) -> F64x4 {
    x.0[i] = v;
    x
}
