//! The per-master-step stages, each a function of explicit inputs:
//! route → demand → powertrain → (loads, in `mod.rs`: they step slots)
//! → limits → books. The slow trailing stages are in `battery.rs`.

use crate::plan::Plan;
use vehron_core::*;
use vehron_models::dynamics::{RoadLoad, RoadLoadTerms};
use vehron_models::regen::{Generating, RegenOut, Routing};

/// Where the vehicle is over one master step.
#[derive(Clone, Copy)]
pub(super) struct Leg {
    pub v_prev_ms: f64,
    pub v_next_ms: f64,
    pub grade_rad: f64,
    pub cos: f64,
    pub sin: f64,
}

/// Route: speed at the step's end, grade at its middle. `trig` caches
/// the last grade with its cosine and sine (a cycle's grade rarely moves);
/// `constant_grade_rad` is the route's grade when no time changes it
/// ([`crate::route::Route::constant_grade_rad`]).
#[inline(always)]
pub(super) fn route(plan: &mut Plan, trig: &mut (f64, f64, f64), constant_grade_rad: Option<f64>, v_prev_ms: f64, k: u64) -> Leg {
    let dt = plan.dt_s;
    let t1 = tick_f64(k + 1) * dt;
    let v_next_ms = plan.route.speed_ms(t1).max(0.0);
    let grade_rad = match constant_grade_rad {
        Some(g) => g,
        None => plan.route.grade_rad(0.5 * (tick_f64(k) * dt + t1)),
    };
    if grade_rad != trig.0 {
        let (sin, cos) = grade_rad.sin_cos();
        *trig = (grade_rad, cos, sin);
    }
    Leg { v_prev_ms, v_next_ms, grade_rad, cos: trig.1, sin: trig.2 }
}

/// A tick as a float: the value `k as f64` gives. Below 2^63 the signed
/// conversion gives the same value in one instruction, where the unsigned
/// one takes several on x86-64.
#[inline(always)]
pub(super) fn tick_f64(k: u64) -> f64 {
    match i64::try_from(k) {
        Ok(k) => k as f64,
        Err(_) => k as f64,
    }
}

/// Demand: the road load at the wheel for the prescribed speed change;
/// `terms` are the road's constant products, formed once for the run.
#[inline(always)]
pub(super) fn demand(plan: &Plan, terms: &RoadLoadTerms, leg: &Leg, b: &mut Bus) -> RoadLoad {
    let r = plan.road.step_with(terms, leg.v_prev_ms, leg.v_next_ms, leg.cos, leg.sin, plan.dt_s);
    b.v_ms = leg.v_next_ms;
    b.target_v_ms = leg.v_next_ms;
    b.a_ms2 = r.a_ms2;
    b.grade_rad = leg.grade_rad;
    b.distance_m += r.v_avg_ms * plan.dt_s;
    b.throttle = r.throttle;
    b.brake = r.brake;
    b.f_aero_n = r.f_aero_n;
    b.f_roll_n = r.f_roll_n;
    b.f_grade_n = r.f_grade_n;
    b.f_inertia_n = r.f_inertia_n;
    b.wheel_torque_nm = r.f_wheel_n * plan.reducer.wheel_radius_m;
    b.wheel_power_w = r.f_wheel_n * r.v_avg_ms;
    r
}

/// Whether the trace turns the shaft above the motor's top speed this
/// step. A fixed reducer cannot follow such a trace: the motor's
/// controller cuts torque at overspeed, so the motor neither drives nor
/// brakes, and the wheel traction asked is booked as not delivered.
#[inline(always)]
pub(super) fn overspeed(plan: &Plan, r: &RoadLoad) -> bool {
    plan.reducer.motor_speed_rads(r.v_avg_ms) > plan.motor_setup.max_speed_rads
}

/// The motor slot's input for this step: the shaft speed clamped to the
/// motor's range (as the native motor always did), the torque the wheel
/// asks through the reducer (none above top speed, see [`overspeed`]),
/// and the bus state.
#[inline(always)]
pub(super) fn motor_input(plan: &Plan, r: &RoadLoad, b: &Bus) -> MotorInput {
    let s = &plan.motor_setup;
    MotorInput {
        dt_s: s.dt_s,
        speed_rads: plan.reducer.motor_speed_rads(r.v_avg_ms).clamp(0.0, s.max_speed_rads),
        torque_request_nm: torque_request_nm(plan, r, b),
        dc_bus_voltage_v: b.v_batt_v,
        motor_temp_k: b.t_motor_k,
        coolant_temp_k: b.t_coolant_k,
        ambient_temp_k: plan.ambient_k,
    }
}

/// The torque the motor is asked: what the wheel asks through the
/// reducer, none above top speed. On the components regen path the motor
/// is asked only its blended share (β) of braking, and nothing where
/// regen is suppressed (low speed, full pack), since its generating
/// output is then what the battery gets.
#[inline(always)]
fn torque_request_nm(plan: &Plan, r: &RoadLoad, b: &Bus) -> f64 {
    if overspeed(plan, r) {
        return 0.0;
    }
    let wheel_nm = plan.reducer.motor_torque_nm(r.f_wheel_n);
    let g = &plan.regen;
    if wheel_nm >= 0.0 || g.routing == Routing::SingleFactor {
        return wheel_nm;
    }
    if r.v_avg_ms < g.min_speed_ms || b.soc >= plan.soc_max {
        0.0
    } else {
        g.blend_factor * wheel_nm
    }
}

/// What the motor slot stated while generating, for the components path.
#[inline(always)]
fn generating(m: &MotorOutput, speed_rads: f64) -> Generating {
    if m.torque_nm >= 0.0 {
        return Generating::default();
    }
    Generating { shaft_w: -m.torque_nm * speed_rads, dc_w: (-m.dc_power_w).max(0.0), motor_loss_w: m.motor_loss_w, inverter_loss_w: m.inverter_loss_w }
}

/// What the traction path does in one step, in the books' terms.
#[derive(Clone, Copy, Default)]
pub(super) struct Traction {
    /// Wheel power the trace asks (+ traction, − braking).
    pub wheel_w: f64,
    /// Shaft power the motor delivers.
    pub mech_w: f64,
    /// DC power drawn while motoring (>= 0).
    pub drive_w: f64,
    pub motor_loss_w: f64,
    pub inverter_loss_w: f64,
    /// Wheel traction beyond the motor envelope.
    pub envelope_short_w: f64,
    /// Wheel traction the battery's discharge limit cut (see [`limit`]).
    pub battery_short_w: f64,
    /// The shaft would turn above the motor's top speed ([`overspeed`]).
    pub overspeed: bool,
    /// Wheel traction asked above top speed: all of it, none delivered.
    pub overspeed_short_w: f64,
}

/// Powertrain: reducer, motor output, inverter, regen split. On the
/// single-factor regen path the generating DC power the motor states is
/// recorded in its channels only and braking energy flows through the
/// regen blend; on the components path the motor's generating output is
/// the regen (see [`vehron_models::regen::RegenParams::step_components`]).
#[inline(always)]
pub(super) fn powertrain(plan: &Plan, r: &RoadLoad, input: &MotorInput, m: &MotorOutput, b: &mut Bus) -> (Traction, RegenOut) {
    let w = input.speed_rads;
    let req = input.torque_request_nm;
    let motoring = m.torque_nm * w > 0.0;
    let over = overspeed(plan, r);
    let t = Traction {
        wheel_w: b.wheel_power_w,
        mech_w: m.torque_nm * w,
        drive_w: if m.dc_power_w > 0.0 { m.dc_power_w } else { 0.0 },
        motor_loss_w: m.motor_loss_w,
        inverter_loss_w: if motoring { m.inverter_loss_w } else { 0.0 },
        envelope_short_w: (if req < 0.0 || over { 0.0 } else { (req - m.torque_nm) * w }) * plan.reducer.efficiency,
        battery_short_w: 0.0,
        overspeed: over,
        overspeed_short_w: if over { b.wheel_power_w.max(0.0) } else { 0.0 },
    };
    b.motor_torque_nm = m.torque_nm;
    b.motor_speed_rads = w;
    b.motor_efficiency = m.efficiency;
    b.motor_torque_limit_nm = if over {
        0.0
    } else if req < 0.0 {
        m.max_generating_torque_nm
    } else {
        m.max_motoring_torque_nm
    };
    b.p_drive_w = t.drive_w;
    b.traction_short_w = t.envelope_short_w;
    let blocked = b.soc >= plan.soc_max || over;
    let g = match plan.regen.routing {
        Routing::SingleFactor => plan.regen.step(t.wheel_w, r.v_avg_ms, blocked),
        Routing::Components => plan.regen.step_components(t.wheel_w, r.v_avg_ms, blocked, plan.reducer.efficiency, generating(m, w)),
    };
    b.p_regen_w = g.regen_w;
    b.p_friction_brake_w = g.friction_w;
    b.motor_loss_w = if t.wheel_w < 0.0 { g.motor_heat_w() } else { t.motor_loss_w };
    (t, g)
}

/// What the battery stated it can deliver (+) and accept over the
/// window it bounds, W, both >= 0; for one case or lanes of cases.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Limits<T = f64> {
    pub discharge_w: T,
    pub charge_w: T,
}

impl Limits {
    pub fn of(o: &BatteryOutput) -> Self {
        Self { discharge_w: o.max_discharge_power_w, charge_w: o.max_charge_power_w }
    }
}

/// What the charge limit took off the loads this step, W (DC side).
#[derive(Clone, Copy, Default)]
pub(super) struct Cuts {
    pub regen_w: f64,
    pub charge_w: f64,
}

/// Limits before demand: bounds the net demand on the bus by the
/// battery's stated limits before the battery is asked. Too much
/// discharge cuts traction (aux and HVAC are served), booked as traction
/// shortfall; too much charge cuts regen first (that braking goes to the
/// friction brakes) and then the charger. Where the limits do not bind,
/// nothing is touched, so such runs are bit-identical to an engine
/// without the stage. `demand_w` is the bus's net battery demand as it
/// stands; returned are the cuts, `None` where the charge limit did not
/// bind (where they would be 0), and the demand after the stage (the same
/// value where nothing was cut, so it is not summed again).
#[inline(always)]
pub(super) fn limit(lim: Limits, demand_w: f64, t: &mut Traction, g: &mut RegenOut, b: &mut Bus) -> (Option<Cuts>, f64) {
    let mut cuts = Cuts::default();
    if demand_w > lim.discharge_w && t.drive_w > 0.0 {
        let cut_w = (demand_w - lim.discharge_w).min(t.drive_w);
        let keep = (t.drive_w - cut_w) / t.drive_w;
        t.battery_short_w = (t.wheel_w - t.envelope_short_w - t.overspeed_short_w) * (1.0 - keep);
        t.drive_w -= cut_w;
        t.mech_w *= keep;
        t.motor_loss_w *= keep;
        t.inverter_loss_w *= keep;
        b.p_drive_w = t.drive_w;
        b.motor_torque_nm *= keep;
        b.motor_loss_w = t.motor_loss_w;
        (None, b.net_battery_demand_w())
    } else if demand_w < -lim.charge_w {
        let excess_w = -lim.charge_w - demand_w;
        if g.regen_w > 0.0 {
            cuts.regen_w = excess_w.min(g.regen_w);
            let keep = (g.regen_w - cuts.regen_w) / g.regen_w;
            // The components' losses are 0 on the single-factor path, so
            // its arithmetic is unchanged.
            let kinetic_w = g.regen_w + g.path_loss_w + g.friction_w + g.reducer_loss_w + g.motor_loss_w + g.inverter_loss_w;
            g.regen_w -= cuts.regen_w;
            g.path_loss_w *= keep;
            g.reducer_loss_w *= keep;
            g.motor_loss_w *= keep;
            g.inverter_loss_w *= keep;
            g.friction_w = kinetic_w - g.regen_w - g.path_loss_w - g.reducer_loss_w - g.motor_loss_w - g.inverter_loss_w;
            b.p_regen_w = g.regen_w;
            b.p_friction_brake_w = g.friction_w;
            b.motor_loss_w = g.motor_heat_w();
        }
        let rest_w = excess_w - cuts.regen_w;
        if rest_w > 0.0 && b.p_external_charge_w > 0.0 {
            cuts.charge_w = rest_w.min(b.p_external_charge_w);
            let keep = (b.p_external_charge_w - cuts.charge_w) / b.p_external_charge_w;
            b.p_external_charge_w -= cuts.charge_w;
            b.charger_input_power_w *= keep;
        }
        (Some(cuts), b.net_battery_demand_w())
    } else {
        (None, demand_w)
    }
}

/// Which accounts of the books a run feeds. An account fed only by a
/// power that is +0 for the whole run (no charger; no pack heater or
/// cooler) would only have +0 added every step, which leaves any value it
/// can hold as it was (it starts at +0 and never holds −0), so the add is
/// skipped.
#[derive(Clone, Copy, Debug)]
pub(super) struct Fed {
    /// A charger or a constant-power charging window exists.
    pub charging: bool,
    /// The pack has a heater or cooler.
    pub conditioning: bool,
}

/// Books of one master step (the battery closes its own per window).
#[inline(always)]
pub(super) fn books(l: &mut EnergyLedger, r: &RoadLoad, t: &Traction, g: &RegenOut, cuts: Option<Cuts>, b: &Bus, dt: f64) {
    l.aero_j += r.f_aero_n * r.v_avg_ms * dt;
    l.rolling_j += r.f_roll_n * r.v_avg_ms * dt;
    l.grade_j += r.f_grade_n * r.v_avg_ms * dt;
    let inertia_w = r.f_inertia_n * r.v_avg_ms;
    l.inertia_j += inertia_w * dt;
    l.inertia_accel_j += inertia_w.max(0.0) * dt;
    let wheel_w = t.wheel_w;
    if wheel_w >= 0.0 {
        l.wheel_traction_j += wheel_w * dt;
        l.transmission_loss_j += (t.mech_w - (wheel_w - t.envelope_short_w - t.battery_short_w - t.overspeed_short_w)) * dt;
        l.motor_loss_j += t.motor_loss_w * dt;
        l.inverter_loss_j += t.inverter_loss_w * dt;
    } else {
        l.wheel_braking_j -= wheel_w * dt;
        l.friction_brake_j += g.friction_w * dt;
        l.regen_path_loss_j += g.path_loss_w * dt;
        // Components path only (0 on the single-factor path).
        l.transmission_loss_j += g.reducer_loss_w * dt;
        l.motor_loss_j += g.motor_loss_w * dt;
        l.inverter_loss_j += g.inverter_loss_w * dt;
    }
    if t.envelope_short_w > 0.0 {
        l.traction_short_j += t.envelope_short_w * dt;
        l.traction_short_s += dt;
    }
    if t.battery_short_w > 0.0 {
        l.traction_limited_j += t.battery_short_w * dt;
        l.traction_limited_s += dt;
    }
    if t.overspeed {
        l.overspeed_short_j += t.overspeed_short_w * dt;
        l.overspeed_short_s += dt;
    }
    if let Some(cuts) = cuts {
        l.regen_limited_j += cuts.regen_w * dt;
        l.charge_limited_j += cuts.charge_w * dt;
    }
    l.drive_j += b.p_drive_w * dt;
    l.regen_j += b.p_regen_w * dt;
    l.aux_j += b.p_aux_w * dt;
    l.hvac_j += b.p_hvac_w * dt;
}

/// Books of the charger and the pack's heater or cooler, after [`books`]
/// (in the order the accounts were always added), for the ones `fed`.
#[inline(always)]
pub(super) fn supply_books(l: &mut EnergyLedger, b: &Bus, fed: Fed, dt: f64) {
    if fed.charging {
        l.charge_j += b.p_external_charge_w * dt;
        l.charger_input_j += b.charger_input_power_w * dt;
    }
    if fed.conditioning {
        l.battery_conditioning_j += b.p_batt_conditioning_w * dt;
    }
}
