//! The master loop. Order within step k (time k·dt → (k+1)·dt), fixed;
//! each stage is a function of explicit inputs ([`stages`], [`battery`]):
//!
//! 1. route: speed at both ends of the step, grade at its middle;
//! 2. demand: road load at the wheel (dynamics);
//! 3. powertrain: reducer → motor slot (motor + inverter, every master
//!    step) → regen split;
//! 4. loads: HVAC and aux — *leading* slow modules: when a window opens
//!    they step on the mean of their inputs over the window just closed,
//!    and their output holds for the coming window — then the charger
//!    (every step);
//! 5. limits: the battery's limits stated with its last output bound the
//!    net demand of every step of the next battery window: traction is
//!    cut above the discharge limit, regen (then the charger) above the
//!    charge limit, *before* the battery is asked;
//! 6. books of the master step;
//! 7. battery, 8. battery/motor thermal, 9. coolant — *trailing* slow
//!    modules: each step's inputs are added to the window, and when it
//!    closes the module integrates the window mean over the window's
//!    length, so its state is current at the row's time. Partial windows
//!    are flushed when the run ends, so nothing goes unintegrated. A
//!    battery that delivers other than the demand it was given within its
//!    limits stops the run ([`battery::broken_promise`]);
//! 10. row (to the [`Recorder`]), stop checks ([`run`]).

mod battery;
pub mod lanes;
mod modules;
mod run;
mod schedule;
mod stages;

pub(crate) use modules::{builtin_modules, model_label, native_info};

use crate::plan::{Plan, SlotFactory};
use battery::{BatterySample, CoolSample, HeatSample};
use stages::Limits;
use vehron_config::{TestcaseConfig, VehicleConfig};
use vehron_core::slots::SlotLoadError;
use vehron_core::*;

/// A model failed during the run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunError {
    pub slot: &'static str,
    pub model: String,
    /// Which call of that slot's model failed, from 1.
    pub call: u64,
    /// The engine (master) step, from 0.
    pub tick: u64,
    pub time_s: f64,
    pub error: SlotError,
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} model {} failed on its call {} (t = {} s, engine step {}): {}", self.slot, self.model, self.call, modules::seconds(self.time_s), self.tick, self.error)
    }
}

impl std::error::Error for RunError {}

#[derive(Clone, Copy, Default)]
struct HvacSample {
    speed_ms: f64,
}

vehron_core::impl_mean!(HvacSample { speed_ms });

/// How often each slot's model has been stepped.
#[derive(Clone, Copy, Default, Debug)]
pub(crate) struct Calls {
    pub battery: u64,
    pub hvac: u64,
    pub motor: u64,
}

/// One run's mutable state.
pub struct Simulation {
    plan: Plan,
    battery: Box<dyn BatteryModel>,
    hvac: Box<dyn HvacModel>,
    motor: modules::MotorSlot,
    calls: Calls,
    /// Which slow modules act on the step about to run:
    /// [`Simulation::step`] is called for ticks 0, 1, 2, ... in order.
    schedule: schedule::Schedule,
    bus: Bus,
    ledger: EnergyLedger,
    hvac_win: Window<HvacSample>,
    bat_win: Window<BatterySample>,
    heat_win: Window<HeatSample>,
    cool_win: Window<CoolSample>,
    /// Model channels: battery's, then HVAC's, then the motor's.
    extra: Vec<f64>,
    n_bat_extra: usize,
    n_hvac_extra: usize,
    /// Last grade with its cosine and sine.
    trig: (f64, f64, f64),
    /// The route's grade when it never changes (no per-step query).
    constant_grade_rad: Option<f64>,
    /// Which accounts the run feeds ([`stages::Fed`]).
    fed: stages::Fed,
    /// The road load's constant products (`plan.road` is fixed for the run).
    road_terms: vehron_models::dynamics::RoadLoadTerms,
    /// The limits bounding the current battery window.
    limits: Limits,
    /// The pack's heat terms from the last battery output (the heat it
    /// stated, if any, else its current and loss on the bus).
    pack_heat: battery::PackHeat,
    /// Heat the pack's heater (+) or cooler (−) puts in over the current
    /// thermal window, W.
    conditioning_heat_w: f64,
}

impl Simulation {
    /// Builds the plan and fills the slots; the error's kind says whether
    /// the input (exit 2) or a model or the host (exit 1) is at fault.
    pub fn new(v: &VehicleConfig, t: &TestcaseConfig, slots: &dyn SlotFactory) -> Result<Self, SlotLoadError> {
        let mut plan = Plan::new(v, t).map_err(SlotLoadError::input)?;
        let battery = slots.battery(v, &plan.battery_setup)?;
        let hvac = slots.hvac(v, &plan.hvac_setup, plan.occupants)?;
        let motor = modules::MotorSlot::new(slots.motor(v, &plan.motor_setup)?);
        let n_bat_extra = battery.info().channels.len();
        let n_hvac_extra = hvac.info().channels.len();
        let n_extra = n_bat_extra + n_hvac_extra + motor.info().channels.len();
        let b0 = battery.initial();
        let schedule = schedule::Schedule::new(&plan.rates);
        let v0 = plan.route.speed_ms(0.0);
        let (conditioning_heat_w, p_batt_conditioning_w) = plan.pack_conditioning.map_or((0.0, 0.0), |c| c.at(plan.ambient_k));
        let bus = Bus {
            v_ms: v0,
            target_v_ms: v0,
            grade_rad: plan.route.grade_rad(0.0),
            soc: b0.soc,
            v_batt_v: b0.terminal_voltage_v,
            v_ocv_v: b0.ocv_v,
            motor_efficiency: 1.0,
            inverter_efficiency: plan.motor_setup.inverter_efficiency,
            t_batt_k: plan.ambient_k,
            t_motor_k: plan.ambient_k,
            t_coolant_k: plan.ambient_k,
            t_cabin_k: plan.hvac_setup.cabin_temp_init_k,
            t_ambient_k: plan.ambient_k,
            p_batt_conditioning_w,
            ..Bus::default()
        };
        let constant_grade_rad = plan.route.constant_grade_rad();
        let road_terms = plan.road.terms();
        // Without these the bus's charging and conditioning powers stay at
        // the +0 they start at: only the charger stages and the
        // conditioning switch write them (the limits only lower a positive
        // charge).
        let fed = stages::Fed { charging: plan.charger.is_some() || plan.constant_charge.is_some(), conditioning: plan.pack_conditioning.is_some() };
        Ok(Self {
            plan,
            battery,
            hvac,
            motor,
            calls: Calls::default(),
            schedule,
            bus,
            ledger: EnergyLedger::default(),
            hvac_win: Window::default(),
            bat_win: Window::default(),
            heat_win: Window::default(),
            cool_win: Window::default(),
            extra: vec![0.0; n_extra],
            n_bat_extra,
            n_hvac_extra,
            trig: (0.0, 1.0, 0.0),
            constant_grade_rad,
            road_terms,
            fed,
            limits: Limits::of(&b0),
            pack_heat: battery::PackHeat::of(&bus, b0.heat_w),
            conditioning_heat_w,
        })
    }

    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    fn err(&self, slot: &'static str, tick: u64, error: SlotError) -> RunError {
        let (info, call) = match slot {
            "battery" => (self.battery.info(), self.calls.battery),
            "hvac" => (self.hvac.info(), self.calls.hvac),
            _ => (self.motor.info(), self.calls.motor),
        };
        RunError { slot, model: model_label(info), call, tick, time_s: tick as f64 * self.plan.dt_s, error }
    }

    /// Column names of the models' extra channels, in row order.
    pub fn extra_columns(&self) -> Vec<String> {
        let mut cols: Vec<String> = self.battery.info().channels.iter().map(|c| c.column("battery")).collect();
        cols.extend(self.hvac.info().channels.iter().map(|c| c.column("hvac")));
        cols.extend(self.motor.info().channels.iter().map(|c| c.column("motor")));
        cols
    }

    /// Master step `k`; the running totals of a row
    /// ([`crate::record::Cumulative`]) are left to the caller, which needs
    /// them only for a recorded row. Always inlined, so the AVX2 copy of
    /// the loop ([`Simulation::run`]) compiles the step for AVX2 too.
    #[inline(always)]
    fn step(&mut self, k: u64) -> Result<(), RunError> {
        let dt = self.plan.dt_s;
        let acts = self.schedule.next();
        let v_prev = self.bus.v_ms;
        let leg = stages::route(&mut self.plan, &mut self.trig, self.constant_grade_rad, v_prev, k);
        let r = stages::demand(&self.plan, &self.road_terms, &leg, &mut self.bus);
        let input = stages::motor_input(&self.plan, &r, &self.bus);
        let m = self.motor_step(k, &input)?;
        let (mut traction, mut regen) = stages::powertrain(&self.plan, &r, &input, &m, &mut self.bus);
        if acts.hvac_opens {
            self.hvac_stage(k, v_prev)?;
        }
        self.hvac_win.push(&HvacSample { speed_ms: r.v_avg_ms });
        self.aux_and_charger(k, acts.aux_opens);
        let (cuts, demand_w) = stages::limit(self.limits, self.bus.net_battery_demand_w(), &mut traction, &mut regen, &mut self.bus);
        stages::books(&mut self.ledger, &r, &traction, &regen, cuts, &self.bus, dt);
        stages::supply_books(&mut self.ledger, &self.bus, self.fed, dt);
        let b = &self.bus;
        self.bat_win.push(&BatterySample { demand_w, regen_w: b.p_regen_w, charge_w: b.p_external_charge_w });
        if acts.battery_closes {
            self.battery_step(k)?;
        }
        let heat = HeatSample::of(&self.bus, &self.pack_heat);
        self.heat_win.push(&heat);
        self.cool_win.push(&CoolSample { t_batt_k: heat.t_batt_k, t_motor_k: heat.t_motor_k });
        if acts.thermal_closes {
            self.thermal_step();
        }
        if acts.coolant_closes {
            self.coolant_step();
        }
        self.check_finite(k, false)
    }

    /// The motor slot, once per master step; its output is checked before
    /// anything reads it.
    #[inline(always)]
    fn motor_step(&mut self, k: u64, input: &MotorInput) -> Result<MotorOutput, RunError> {
        self.calls.motor += 1;
        let n = self.n_bat_extra + self.n_hvac_extra;
        let channels = &mut self.extra[n..];
        // The native twin is asked for its output directly: it never
        // fails, so no Result is built and unpacked around it every step.
        let o = match &mut self.motor {
            modules::MotorSlot::Native(m) => m.output(input, channels),
            modules::MotorSlot::Model(m) => match m.step(input, channels) {
                Ok(o) => o,
                Err(e) => return Err(self.err("motor", k, e)),
            },
        };
        match slots::check_motor_output(&o, input.torque_request_nm) {
            Ok(()) => Ok(o),
            Err(e) => Err(self.err("motor", k, e)),
        }
    }

    /// HVAC, leading: steps when its window opens.
    fn hvac_stage(&mut self, k: u64, v_prev_ms: f64) -> Result<(), RunError> {
        let p = &self.plan;
        let speed = self.hvac_win.take().map_or(v_prev_ms, |(s, _)| s.speed_ms);
        let b = &self.bus;
        let input = HvacInput {
            dt_s: p.dt_s * f64::from(p.rates.hvac.get()),
            ambient_temp_k: p.ambient_k,
            cabin_temp_k: b.t_cabin_k,
            vehicle_speed_ms: speed,
            solar_irradiance_wm2: p.solar_wm2,
            occupants: p.occupants,
            setpoint_k: p.setpoint_k,
        };
        self.calls.hvac += 1;
        let (n0, n1) = (self.n_bat_extra, self.n_bat_extra + self.n_hvac_extra);
        let out = match self.hvac.step(&input, &mut self.extra[n0..n1]).and_then(|o| slots::check_hvac_output(&o).map(|_| o)) {
            Ok(o) => o,
            Err(e) => return Err(self.err("hvac", k, e)),
        };
        let b = &mut self.bus;
        b.p_hvac_w = out.electrical_power_w;
        b.q_hvac_w = out.thermal_power_w;
        b.hvac_mode = HvacMode::from_thermal_power(out.thermal_power_w);
        b.t_cabin_k = out.cabin_temp_k;
        Ok(())
    }

    /// Aux (leading; constant loads) and the charger (every step).
    #[inline(always)]
    fn aux_and_charger(&mut self, k: u64, aux_opens: bool) {
        let p = &mut self.plan;
        let b = &mut self.bus;
        if aux_opens {
            b.p_aux_w = p.aux_w;
        }
        let t0 = stages::tick_f64(k) * p.dt_s;
        if let Some(c) = &mut p.charger {
            let o = c.step(t0, b.soc, b.v_batt_v, b.i_batt_a, b.t_batt_k);
            let mode = if c.params.supply.is_dc() { ChargerMode::Dc } else { ChargerMode::Ac };
            b.is_plugged_in = o.plugged_in;
            b.charger_mode = if o.plugged_in { mode } else { ChargerMode::None };
            b.charge_state = o.state;
            b.p_external_charge_w = o.battery_w;
            b.charger_input_power_w = o.grid_w;
        } else if let Some(c) = p.constant_charge {
            let on = c.end_s > c.start_s && t0 >= c.start_s && t0 <= c.end_s;
            b.is_plugged_in = on;
            b.charger_mode = if on { ChargerMode::ConstantPower } else { ChargerMode::None };
            b.charge_state = if on { ChargeState::Cp } else { ChargeState::Idle };
            b.p_external_charge_w = if on { c.power_w } else { 0.0 };
            b.charger_input_power_w = b.p_external_charge_w;
        }
    }

    /// Battery, trailing: integrates the window's mean demand, books it,
    /// takes the limits and heat it states for the next window, and stops
    /// the run if it broke its promise.
    fn battery_step(&mut self, k: u64) -> Result<(), RunError> {
        let Some((mean, n)) = self.bat_win.take() else { return Ok(()) };
        let dtw = self.plan.dt_s * f64::from(n);
        let b = &self.bus;
        let input = BatteryInput { dt_s: dtw, power_demand_w: mean.demand_w, ambient_temp_k: b.t_ambient_k, pack_temp_k: b.t_batt_k, plugged_in: b.is_plugged_in };
        self.calls.battery += 1;
        let out = match self.battery.step(&input, &mut self.extra[..self.n_bat_extra]).and_then(|o| slots::check_battery_output(&o).map(|_| o)) {
            Ok(o) => o,
            Err(e) => return Err(self.err("battery", k, e)),
        };
        let delivered_w = out.terminal_voltage_v * out.current_a;
        let stated = Limits::of(&out);
        if let Some(why) = battery::broken_promise(mean.demand_w, delivered_w, self.limits, stated) {
            return Err(self.err("battery", k, SlotError::BadOutput(why)));
        }
        self.limits = stated;
        battery::book_window(&mut self.ledger, &mean, &out, dtw);
        let b = &mut self.bus;
        b.soc = out.soc;
        b.i_batt_a = out.current_a;
        b.v_batt_v = out.terminal_voltage_v;
        b.v_ocv_v = out.ocv_v;
        b.p_batt_w = delivered_w;
        b.p_batt_loss_w = out.loss_power_w;
        self.pack_heat = battery::PackHeat::of(b, out.heat_w);
        Ok(())
    }

    fn thermal_step(&mut self) {
        let Some((h, n)) = self.heat_win.take() else { return };
        let dtw = self.plan.dt_s * f64::from(n);
        let th = &self.plan.thermal;
        let amb = self.plan.ambient_k;
        self.bus.t_batt_k = match &self.plan.pack_thermal {
            Some(pack) => pack.step_k(h.t_batt_k, h.pack_heat_w + self.conditioning_heat_w, self.bus.t_coolant_k, amb, dtw),
            None => th.battery_k(h.t_batt_k, amb, h.battery_heat_w(th), dtw),
        };
        // The heater or cooler is switched for the window that opens now.
        if let Some(c) = self.plan.pack_conditioning {
            (self.conditioning_heat_w, self.bus.p_batt_conditioning_w) = c.at(self.bus.t_batt_k);
        }
        self.bus.t_motor_k = th.motor_k(h.t_motor_k, amb, h.motor_loss_w, dtw);
    }

    fn coolant_step(&mut self) {
        let Some((h, n)) = self.cool_win.take() else { return };
        let dtw = self.plan.dt_s * f64::from(n);
        self.bus.t_coolant_k = self.plan.thermal.coolant_k(self.bus.t_coolant_k, h.t_batt_k, h.t_motor_k, dtw);
    }
}
