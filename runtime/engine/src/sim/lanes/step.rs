//! The lock-step loop: the master step of four cases at once, the slow
//! modules per lane through each lane's [`Simulation`], the stop and the
//! results. The stage arithmetic mirrors `stages.rs` (`demand`,
//! `motor_input`, `powertrain`, `limit` where it does not bind, `books`)
//! on the common path, each branch a select; keep the two in step.

use super::pack::PackLanes;
use super::state::*;
use super::with_lane;
use crate::record::{Recorder, RunResult, IDLE_SPEED_MS};
use crate::sim::battery::{BatterySample, CoolSample, HeatSample};
use crate::sim::run::{Ended, Stops};
use crate::sim::{stages, HvacSample, Simulation};
use vehron_core::lanes::{F64x4, M64x4, Real, LANES};
use vehron_core::{Bus, Window};
use vehron_models::battery::RintCore;
use vehron_models::dynamics::road_load;
use vehron_models::motor_slot::twin_output;

/// [`run`] compiled for AVX2, so each lane operation is one ymm instruction.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
pub(super) fn run_avx2(sims: Vec<Simulation>, cores: Option<Vec<RintCore>>) -> Vec<Option<RunResult>> {
    run(sims, cores)
}

/// Non-x86 builds never take the lane path ([`super::run_cases`] checks).
#[cfg(not(target_arch = "x86_64"))]
pub(super) unsafe fn run_avx2(sims: Vec<Simulation>, cores: Option<Vec<RintCore>>) -> Vec<Option<RunResult>> {
    run(sims, cores)
}

/// Which lanes still hold their case; a lane whose case leaves the common
/// path is dropped (its case runs again on the scalar engine).
struct Live([bool; LANES]);

impl Live {
    fn drop_where(&mut self, m: M64x4) {
        for (i, live) in self.0.iter_mut().enumerate() {
            *live &= !m.lane(i);
        }
    }

    /// The live lanes, as a mask copied out so the loop may drop lanes.
    fn lanes(&self) -> impl Iterator<Item = usize> {
        let live = self.0;
        (0..LANES).filter(move |&i| live[i])
    }
}

/// Up to [`LANES`] cases of one testcase to their stop; `None` for a case
/// whose lane left the lock-step. With `cores` (each case's native
/// untabled Rint, [`super::pack::native_rint`]) the battery steps in
/// lanes; without, per lane through each case's slot.
#[inline(always)]
fn run(mut sims: Vec<Simulation>, cores: Option<Vec<RintCore>>) -> Vec<Option<RunResult>> {
    let n = sims.len();
    let mut live = Live(std::array::from_fn(|i| i < n));
    let p = Params::of(&sims);
    let mut bus = HotBus::load(|i| nth(&sims, i).bus);
    let mut books = HotBooks::load(|i| nth(&sims, i).ledger);
    let mut lim = stages::Limits { discharge_w: lanes(&sims, |s| s.limits.discharge_w), charge_w: lanes(&sims, |s| s.limits.charge_w) };
    let mut packs = cores.map(|c| PackLanes::of(&sims, &c));
    let heat_of = |s: &Simulation| HeatSample::of(&s.bus, &s.pack_heat);
    let mut pack =
        PackHeatLanes { abs_current_a: lanes(&sims, |s| heat_of(s).abs_current_a), model_heat_w: lanes(&sims, |s| heat_of(s).model_heat_w), pack_heat_w: lanes(&sims, |s| heat_of(s).pack_heat_w) };
    let initial: Vec<Bus> = sims.iter().map(|s| s.bus).collect();
    // What every case shares: the route and its clock, the schedule, the
    // motion channels of the bus and the HVAC window (of the mean speed).
    let dt = sims[0].plan.dt_s;
    let mut shared = sims[0].bus;
    let mut schedule = sims[0].schedule;
    let mut trig = sims[0].trig;
    let constant_grade_rad = sims[0].constant_grade_rad;
    let stops = Stops::of(&sims[0].plan, sims[0].max_steps());
    let stop_on_soc = sims[0].plan.stop_on_soc_min;
    let mut hvac_win = Window::<HvacSample>::default();
    let (mut bat, mut heat, mut cool) = (BatterySums::default(), HeatSums::default(), CoolSums::default());
    let (zero, dtv) = (F64x4::splat(0.0), F64x4::splat(dt));
    let (mut tick, mut idle_steps) = (0u64, 0u64);
    loop {
        let k = tick;
        let acts = schedule.next();
        let v_prev = shared.v_ms;
        let leg = stages::route(&mut sims[0].plan, &mut trig, constant_grade_rad, v_prev, k);
        // demand
        let r = road_load(&p.road, p.headwind_ms, p.rolling_speed_coeff_s_per_m, F64x4::splat(v_prev), F64x4::splat(leg.v_next_ms), F64x4::splat(leg.cos), F64x4::splat(leg.sin), dtv);
        let v_avg_ms = r.v_avg_ms.0[0];
        shared.v_ms = leg.v_next_ms;
        shared.target_v_ms = leg.v_next_ms;
        shared.a_ms2 = r.a_ms2.0[0];
        shared.grade_rad = leg.grade_rad;
        shared.distance_m += v_avg_ms * dt;
        (bus.throttle, bus.brake) = (r.throttle, r.brake);
        (bus.f_aero_n, bus.f_roll_n, bus.f_grade_n, bus.f_inertia_n) = (r.f_aero_n, r.f_roll_n, r.f_grade_n, r.f_inertia_n);
        bus.wheel_torque_nm = r.f_wheel_n * p.reducer.wheel_radius_m;
        bus.wheel_power_w = r.f_wheel_n * r.v_avg_ms;
        // motor input (single-factor regen: the whole wheel torque is asked)
        let shaft_rads = p.reducer.motor_speed_rads(r.v_avg_ms);
        let over = shaft_rads.gt(p.max_speed_rads);
        let w = shaft_rads.clamp(zero, p.max_speed_rads);
        let req = F64x4::select(over, zero, p.reducer.motor_torque_nm(r.f_wheel_n));
        let m = p.motor.step_with(req, w, |t, w| p.motor.analytical_efficiency(t, w));
        let o = twin_output(&p.motor, &m, None);
        // powertrain
        let wheel_w = bus.wheel_power_w;
        let mech_w = o.torque_nm * w;
        let motoring = mech_w.gt(zero);
        let drive_w = F64x4::select(o.dc_power_w.gt(zero), o.dc_power_w, zero);
        let inverter_loss_w = F64x4::select(motoring, o.inverter_loss_w, zero);
        let envelope_short_w = F64x4::select(req.lt(zero) | over, zero, (req - o.torque_nm) * w) * p.reducer.efficiency;
        let overspeed_short_w = F64x4::select(over, wheel_w.max(zero), zero);
        (bus.motor_torque_nm, bus.motor_speed_rads, bus.motor_efficiency) = (o.torque_nm, w, o.efficiency);
        bus.motor_torque_limit_nm = F64x4::select(over, zero, F64x4::select(req.lt(zero), o.max_generating_torque_nm, o.max_motoring_torque_nm));
        bus.p_drive_w = drive_w;
        bus.traction_short_w = envelope_short_w;
        let g = p.regen.step(wheel_w, r.v_avg_ms, bus.soc.ge(p.soc_max) | over);
        (bus.p_regen_w, bus.p_friction_brake_w) = (g.regen_w, g.friction_w);
        let braking = wheel_w.lt(zero);
        bus.motor_loss_w = F64x4::select(braking, g.motor_heat_w(), o.motor_loss_w);
        // loads
        if acts.hvac_opens {
            for i in live.lanes() {
                let s = &mut sims[i];
                s.hvac_win = hvac_win;
                // Its output passed the HVAC check (finite), and the
                // electrical power is in the per-step sum below.
                if s.hvac_stage(k, v_prev).is_err() {
                    live.0[i] = false;
                }
                bus.p_hvac_w = with_lane(bus.p_hvac_w, i, s.bus.p_hvac_w);
            }
            hvac_win = Window::default();
        }
        hvac_win.push(&HvacSample { speed_ms: v_avg_ms });
        if acts.aux_opens {
            bus.p_aux_w = p.aux_w;
        }
        // limits: a lane where one binds leaves (its charger and
        // conditioning powers are +0, added as the bus adds them)
        let demand_w = bus.p_drive_w + bus.p_hvac_w + bus.p_aux_w + zero - bus.p_regen_w - zero;
        live.drop_where((demand_w.gt(lim.discharge_w) & drive_w.gt(zero)) | demand_w.lt(-lim.charge_w));
        // books (an account gains +0 where its branch is not taken, which
        // leaves it as it was: it starts at +0 and never holds −0)
        books.aero_j += r.f_aero_n * r.v_avg_ms * dtv;
        books.rolling_j += r.f_roll_n * r.v_avg_ms * dtv;
        books.grade_j += r.f_grade_n * r.v_avg_ms * dtv;
        let inertia_w = r.f_inertia_n * r.v_avg_ms;
        books.inertia_j += inertia_w * dtv;
        books.inertia_accel_j += inertia_w.max(zero) * dtv;
        let traction = wheel_w.ge(zero);
        let on = |m: M64x4, x: F64x4| F64x4::select(m, x, zero);
        books.wheel_traction_j += on(traction, wheel_w * dtv);
        books.transmission_loss_j += on(traction, (mech_w - (wheel_w - envelope_short_w - zero - overspeed_short_w)) * dtv);
        books.motor_loss_j += on(traction, o.motor_loss_w * dtv);
        books.inverter_loss_j += on(traction, inverter_loss_w * dtv);
        books.wheel_braking_j -= on(!traction, wheel_w * dtv);
        books.friction_brake_j += on(!traction, g.friction_w * dtv);
        books.regen_path_loss_j += on(!traction, g.path_loss_w * dtv);
        let short = envelope_short_w.gt(zero);
        books.traction_short_j += on(short, envelope_short_w * dtv);
        books.traction_short_s += on(short, dtv);
        books.overspeed_short_j += on(over, overspeed_short_w * dtv);
        books.overspeed_short_s += on(over, dtv);
        books.drive_j += bus.p_drive_w * dtv;
        books.regen_j += bus.p_regen_w * dtv;
        books.aux_j += bus.p_aux_w * dtv;
        books.hvac_j += bus.p_hvac_w * dtv;
        // battery
        bat.demand_w += demand_w;
        bat.regen_w += bus.p_regen_w;
        bat.count += 1;
        if acts.battery_closes {
            if let Some(packs) = &mut packs {
                // Every lane's pack at once: the model's own step at `F64x4`.
                live.drop_where(packs.step(&bat, dt, &mut bus, &mut books, &mut lim, &mut pack));
            } else {
                // Each lane through its own slot (the scalar code).
                for i in live.lanes() {
                    let s = &mut sims[i];
                    s.ledger.regen_j = books.regen_j.0[i];
                    s.bat_win = Window::from_sum(BatterySample { demand_w: bat.demand_w.0[i], regen_w: bat.regen_w.0[i], charge_w: 0.0 }, bat.count);
                    if s.battery_step(k).is_err() || !battery_finite(s) {
                        live.0[i] = false;
                    }
                    books.regen_j = with_lane(books.regen_j, i, s.ledger.regen_j);
                    bus.soc = with_lane(bus.soc, i, s.bus.soc);
                    lim.discharge_w = with_lane(lim.discharge_w, i, s.limits.discharge_w);
                    lim.charge_w = with_lane(lim.charge_w, i, s.limits.charge_w);
                    let h = heat_of(s);
                    pack.abs_current_a = with_lane(pack.abs_current_a, i, h.abs_current_a);
                    pack.model_heat_w = with_lane(pack.model_heat_w, i, h.model_heat_w);
                    pack.pack_heat_w = with_lane(pack.pack_heat_w, i, h.pack_heat_w);
                }
            }
            bat = BatterySums::default();
        }
        // thermal and coolant
        heat.abs_current_a += pack.abs_current_a;
        heat.model_heat_w += pack.model_heat_w;
        heat.pack_heat_w += pack.pack_heat_w;
        heat.motor_loss_w += bus.motor_loss_w;
        heat.t_batt_k += bus.t_batt_k;
        heat.t_motor_k += bus.t_motor_k;
        heat.count += 1;
        cool.t_batt_k += bus.t_batt_k;
        cool.t_motor_k += bus.t_motor_k;
        cool.count += 1;
        if acts.thermal_closes {
            for i in live.lanes() {
                let s = &mut sims[i];
                s.heat_win = Window::from_sum(heat_lane(&heat, i), heat.count);
                // Both temperatures are in the per-step sum below.
                s.thermal_step();
                bus.t_batt_k = with_lane(bus.t_batt_k, i, s.bus.t_batt_k);
                bus.t_motor_k = with_lane(bus.t_motor_k, i, s.bus.t_motor_k);
            }
            heat = HeatSums::default();
        }
        if acts.coolant_closes {
            for i in live.lanes() {
                let s = &mut sims[i];
                s.cool_win = Window::from_sum(CoolSample { t_batt_k: cool.t_batt_k.0[i], t_motor_k: cool.t_motor_k.0[i] }, cool.count);
                s.coolant_step();
                if !s.bus.t_coolant_k.is_finite() {
                    live.0[i] = false;
                }
            }
            cool = CoolSums::default();
        }
        // finiteness: what the scalar step checks that this step wrote
        // (the slow modules' outputs are checked where they act)
        let motor_sum = o.torque_nm + o.efficiency + o.dc_power_w + o.motor_loss_w + o.inverter_loss_w + o.max_motoring_torque_nm + o.max_generating_torque_nm;
        let sum = bus.sum() + motor_sum + books.drive_j + books.regen_j + books.hvac_j + books.aux_j + F64x4::splat(shared.distance_m + shared.a_ms2 + shared.v_ms);
        live.drop_where(!sum.is_finite());
        tick += 1;
        idle_steps += u64::from(shared.v_ms.abs() < IDLE_SPEED_MS);
        if stop_on_soc {
            // A case that reaches its own SoC stop leaves: the others drive on.
            live.drop_where(!bus.soc.gt(p.soc_min));
        }
        let go = tick < stops.first_tick && shared.distance_m < stops.distance_m;
        if !go || !live.0.iter().any(|&l| l) {
            break;
        }
    }
    // The stop: each lane's state into its simulation, its flush, its result.
    let end = Ended { stop: crate::record::StopReason::MaxDuration, initial: Bus::default(), soc_initial: 0.0, steps: tick, charge_steps: 0, idle_steps };
    let mut out: Vec<Option<RunResult>> = (0..n).map(|_| None).collect();
    for (i, mut s) in sims.into_iter().enumerate() {
        if !live.0[i] {
            continue;
        }
        bus.store(i, &mut s.bus);
        (s.bus.v_ms, s.bus.target_v_ms, s.bus.a_ms2, s.bus.distance_m, s.bus.grade_rad) = (shared.v_ms, shared.target_v_ms, shared.a_ms2, shared.distance_m, shared.grade_rad);
        books.store(i, &mut s.ledger);
        if let Some(packs) = &packs {
            packs.store(i, &lim, &mut s);
        }
        s.bat_win = Window::from_sum(BatterySample { demand_w: bat.demand_w.0[i], regen_w: bat.regen_w.0[i], charge_w: 0.0 }, bat.count);
        s.heat_win = Window::from_sum(heat_lane(&heat, i), heat.count);
        s.cool_win = Window::from_sum(CoolSample { t_batt_k: cool.t_batt_k.0[i], t_motor_k: cool.t_motor_k.0[i] }, cool.count);
        let Some(stop) = s.stop_reason(tick) else { continue };
        if s.flush(tick).is_err() {
            continue;
        }
        out[i] = Some(s.result(Recorder::none(), Ended { stop, initial: initial[i], soc_initial: initial[i].soc, ..end }));
    }
    out
}

/// Lane `i` of the thermal window's sums.
fn heat_lane(h: &HeatSums, i: usize) -> HeatSample {
    HeatSample {
        abs_current_a: h.abs_current_a.0[i],
        model_heat_w: h.model_heat_w.0[i],
        pack_heat_w: h.pack_heat_w.0[i],
        motor_loss_w: h.motor_loss_w.0[i],
        t_batt_k: h.t_batt_k.0[i],
        t_motor_k: h.t_motor_k.0[i],
    }
}

/// After a battery step on a lane: what the scalar step's finiteness
/// check reads that the step wrote and no other check covers (the output
/// itself passed the battery check, `soc` is in the per-step sum, and
/// `regen_j` too; the other accounts are checked by the flush).
fn battery_finite(s: &Simulation) -> bool {
    (s.bus.p_batt_w + s.ledger.unserved_j + s.ledger.charge_j).is_finite()
}
