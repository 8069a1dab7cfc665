//! The master loop. Order within step k (time k·dt → (k+1)·dt), fixed:
//!
//! 1. route: speed at both ends of the step, grade at its middle;
//! 2. dynamics → 3. reducer → 4. motor + inverter → 5. regen (every step);
//! 6. HVAC and 7. aux — *leading* slow modules: when a window opens they
//!    step on the mean of their inputs over the window just closed, and
//!    their output holds for the coming window;
//! 8. charger (every step);
//! 9. battery, 10. battery/motor thermal, 11. coolant — *trailing* slow
//!    modules: each step's inputs are added to the window, and when it
//!    closes the module integrates the window mean over the window's
//!    length, so its state is current at the row's time. Partial windows
//!    are flushed when the run ends, so nothing goes unintegrated;
//! 12. books, row (to the [`Recorder`]), stop checks.

use crate::plan::{Plan, SlotFactory};
use crate::record::{Cumulative, ModuleRecord, Recorder, Row, RunResult, StopReason, IDLE_SPEED_MS};
use vehron_config::{TestcaseConfig, VehicleConfig};
use vehron_core::*;

/// A model failed during the run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunError {
    pub slot: &'static str,
    pub model: String,
    pub tick: u64,
    pub time_s: f64,
    pub error: SlotError,
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} model {} failed at step {} (t = {} s): {}", self.slot, self.model, self.tick, self.time_s, self.error)
    }
}

impl std::error::Error for RunError {}

#[derive(Clone, Copy, Default)]
struct HvacSample {
    speed_ms: f64,
}

vehron_core::impl_mean!(HvacSample { speed_ms });

#[derive(Clone, Copy, Default)]
struct BatterySample {
    demand_w: f64,
    regen_w: f64,
    charge_w: f64,
}

vehron_core::impl_mean!(BatterySample { demand_w, regen_w, charge_w });

#[derive(Clone, Copy, Default)]
struct HeatSample {
    abs_current_a: f64,
    motor_loss_w: f64,
    t_batt_k: f64,
    t_motor_k: f64,
}

vehron_core::impl_mean!(HeatSample { abs_current_a, motor_loss_w, t_batt_k, t_motor_k });

/// One run's mutable state.
pub struct Simulation {
    plan: Plan,
    battery: Box<dyn BatteryModel>,
    hvac: Box<dyn HvacModel>,
    bus: Bus,
    ledger: EnergyLedger,
    cum: Cumulative,
    hvac_win: Window<HvacSample>,
    bat_win: Window<BatterySample>,
    heat_win: Window<HeatSample>,
    cool_win: Window<HeatSample>,
    extra: Vec<f64>,
    n_bat_extra: usize,
    /// Last grade with its cosine and sine.
    trig: (f64, f64, f64),
}

impl Simulation {
    pub fn new(v: &VehicleConfig, t: &TestcaseConfig, slots: &dyn SlotFactory) -> Result<Self, String> {
        let plan = Plan::new(v, t)?;
        let battery = slots.battery(v, &plan.battery_setup)?;
        let hvac = slots.hvac(v, &plan.hvac_setup, plan.occupants)?;
        let n_bat_extra = battery.info().channels.len();
        let n_extra = n_bat_extra + hvac.info().channels.len();
        let mut plan = plan;
        let b0 = battery.initial();
        let v0 = plan.route.speed_ms(0.0);
        let bus = Bus {
            v_ms: v0,
            target_v_ms: v0,
            grade_rad: plan.route.grade_rad(0.0),
            soc: b0.soc,
            v_batt_v: b0.terminal_voltage_v,
            v_ocv_v: b0.ocv_v,
            motor_efficiency: 1.0,
            inverter_efficiency: plan.motor.inverter_efficiency,
            t_batt_k: plan.ambient_k,
            t_motor_k: plan.ambient_k,
            t_coolant_k: plan.ambient_k,
            t_cabin_k: plan.hvac_setup.cabin_temp_init_k,
            t_ambient_k: plan.ambient_k,
            ..Bus::default()
        };
        Ok(Self {
            plan,
            battery,
            hvac,
            bus,
            ledger: EnergyLedger::default(),
            cum: Cumulative::default(),
            hvac_win: Window::default(),
            bat_win: Window::default(),
            heat_win: Window::default(),
            cool_win: Window::default(),
            extra: vec![0.0; n_extra],
            n_bat_extra,
            trig: (0.0, 1.0, 0.0),
        })
    }

    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    fn err(&self, slot: &'static str, tick: u64, error: SlotError) -> RunError {
        let info = if slot == "battery" { self.battery.info() } else { self.hvac.info() };
        RunError { slot, model: model_label(info), tick, time_s: tick as f64 * self.plan.dt_s, error }
    }

    /// Column names of the models' extra channels, in row order.
    pub fn extra_columns(&self) -> Vec<String> {
        let mut cols: Vec<String> = self.battery.info().channels.iter().map(|c| c.column("battery")).collect();
        cols.extend(self.hvac.info().channels.iter().map(|c| c.column("hvac")));
        cols
    }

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
    pub fn run(mut self, mut recorder: Recorder<'_>, progress: &mut dyn FnMut(f64, &Bus)) -> Result<RunResult, RunError> {
        let dt = self.plan.dt_s;
        let initial = self.bus;
        let soc_initial = self.bus.soc;
        let expected = self.max_steps();
        let stride = self.plan.record_stride;
        recorder.expect_rows(self.max_rows(), self.extra.len());
        let report_every = (expected / 200).max(1);
        let (mut charge_steps, mut idle_steps) = (0u64, 0u64);
        let mut tick = 0u64;
        let stop = loop {
            self.step(tick)?;
            tick += 1;
            charge_steps += u64::from(self.bus.p_external_charge_w > 0.0);
            idle_steps += u64::from(self.bus.v_ms.abs() < IDLE_SPEED_MS);
            let stop = self.stop_reason(tick);
            if tick.is_multiple_of(stride) || stop.is_some() {
                if stop.is_some() {
                    self.flush(tick)?;
                }
                recorder.record(Row { tick, bus: self.bus, energy: self.cum }, &self.extra);
            }
            if tick.is_multiple_of(report_every) {
                progress(tick as f64 / expected as f64, &self.bus);
            }
            if let Some(s) = stop {
                break s;
            }
        };
        let mut modules = vec![
            ModuleRecord { slot: "battery", info: self.battery.info().clone(), rate_divisor: self.plan.rates.battery.get(), output: self.battery.captured_output() },
            ModuleRecord { slot: "hvac", info: self.hvac.info().clone(), rate_divisor: self.plan.rates.hvac.get(), output: self.hvac.captured_output() },
        ];
        modules.extend(builtin_modules(&self.plan));
        let extra_columns = self.extra_columns();
        let mut warnings = run_warnings(&self.ledger);
        let (rows, extra, rows_truncated) = recorder.into_parts();
        if rows_truncated {
            warnings.push(format!("only the first {} rows of the time series were kept in memory", rows.len()));
        }
        Ok(RunResult {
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
        })
    }

    fn stop_reason(&self, tick: u64) -> Option<StopReason> {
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

    fn step(&mut self, k: u64) -> Result<(), RunError> {
        let dt = self.plan.dt_s;
        let t0 = k as f64 * dt;
        let t1 = (k + 1) as f64 * dt;
        let p = &mut self.plan;
        let v_prev = self.bus.v_ms;
        let v_next = p.route.speed_ms(t1).max(0.0);
        let grade = p.route.grade_rad(0.5 * (t0 + t1));
        if grade != self.trig.0 {
            let (sin, cos) = grade.sin_cos();
            self.trig = (grade, cos, sin);
        }
        let b = &mut self.bus;
        // 2. dynamics
        let r = p.road.step_trig(v_prev, v_next, self.trig.1, self.trig.2, dt);
        b.v_ms = v_next;
        b.target_v_ms = v_next;
        b.a_ms2 = r.a_ms2;
        b.grade_rad = grade;
        b.distance_m += r.v_avg_ms * dt;
        b.throttle = r.throttle;
        b.brake = r.brake;
        b.f_aero_n = r.f_aero_n;
        b.f_roll_n = r.f_roll_n;
        b.f_grade_n = r.f_grade_n;
        b.f_inertia_n = r.f_inertia_n;
        b.wheel_torque_nm = r.f_wheel_n * p.reducer.wheel_radius_m;
        let wheel_w = r.f_wheel_n * r.v_avg_ms;
        b.wheel_power_w = wheel_w;
        // 3-4. reducer, motor, inverter
        let w = p.reducer.motor_speed_rads(r.v_avg_ms);
        let m = p.motor.step(p.reducer.motor_torque_nm(r.f_wheel_n), w);
        b.motor_torque_nm = m.torque_nm;
        b.motor_speed_rads = m.speed_rads;
        b.motor_efficiency = m.efficiency;
        b.motor_torque_limit_nm = m.torque_limit_nm;
        b.p_drive_w = m.dc_power_w;
        b.traction_short_w = m.short_mech_power_w * p.reducer.efficiency;
        // 5. regen
        let g = p.regen.step(wheel_w, r.v_avg_ms, b.soc >= p.soc_max);
        b.p_regen_w = g.regen_w;
        b.p_friction_brake_w = g.friction_w;
        b.motor_loss_w = if wheel_w < 0.0 { g.path_loss_w } else { m.motor_loss_w };
        // 6. HVAC (leading)
        if p.rates.hvac.opens_at(k) {
            let speed = self.hvac_win.take().map_or(v_prev, |(s, _)| s.speed_ms);
            let input = HvacInput {
                dt_s: dt * f64::from(p.rates.hvac.get()),
                ambient_temp_k: p.ambient_k,
                cabin_temp_k: b.t_cabin_k,
                vehicle_speed_ms: speed,
                solar_irradiance_wm2: p.solar_wm2,
                occupants: p.occupants,
                setpoint_k: p.setpoint_k,
            };
            let n = self.n_bat_extra;
            let out = self.hvac.step(&input, &mut self.extra[n..]).and_then(|o| slots::check_hvac_output(&o).map(|_| o));
            let out = match out {
                Ok(o) => o,
                Err(e) => return Err(self.err("hvac", k, e)),
            };
            let b = &mut self.bus;
            b.p_hvac_w = out.electrical_power_w;
            b.q_hvac_w = out.thermal_power_w;
            b.hvac_mode = HvacMode::from_thermal_power(out.thermal_power_w);
            b.t_cabin_k = out.cabin_temp_k;
        }
        let p = &mut self.plan;
        let b = &mut self.bus;
        self.hvac_win.push(&HvacSample { speed_ms: r.v_avg_ms });
        // 7. aux (leading; constant loads)
        if p.rates.aux.opens_at(k) {
            b.p_aux_w = p.aux_w;
        }
        // 8. charger
        if let Some(c) = &p.charger {
            let o = c.step(t0, b.soc, b.v_batt_v, b.i_batt_a, b.t_batt_k);
            b.is_plugged_in = o.plugged_in;
            b.charger_mode = if o.plugged_in { ChargerMode::Ac } else { ChargerMode::None };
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
        // 12a. books of this master step (the battery closes its own below)
        let l = &mut self.ledger;
        l.aero_j += r.f_aero_n * r.v_avg_ms * dt;
        l.rolling_j += r.f_roll_n * r.v_avg_ms * dt;
        l.grade_j += r.f_grade_n * r.v_avg_ms * dt;
        let inertia_w = r.f_inertia_n * r.v_avg_ms;
        l.inertia_j += inertia_w * dt;
        l.inertia_accel_j += inertia_w.max(0.0) * dt;
        if wheel_w >= 0.0 {
            l.wheel_traction_j += wheel_w * dt;
            l.transmission_loss_j += (m.mech_power_w - (wheel_w - b.traction_short_w)) * dt;
            l.motor_loss_j += m.motor_loss_w * dt;
            l.inverter_loss_j += m.inverter_loss_w * dt;
        } else {
            l.wheel_braking_j -= wheel_w * dt;
            l.friction_brake_j += g.friction_w * dt;
            l.regen_path_loss_j += g.path_loss_w * dt;
        }
        if b.traction_short_w > 0.0 {
            l.traction_short_j += b.traction_short_w * dt;
            l.traction_short_s += dt;
        }
        l.drive_j += b.p_drive_w * dt;
        l.regen_j += b.p_regen_w * dt;
        l.aux_j += b.p_aux_w * dt;
        l.hvac_j += b.p_hvac_w * dt;
        l.charge_j += b.p_external_charge_w * dt;
        l.charger_input_j += b.charger_input_power_w * dt;
        // 9. battery (trailing)
        self.bat_win.push(&BatterySample { demand_w: b.net_battery_demand_w(), regen_w: b.p_regen_w, charge_w: b.p_external_charge_w });
        if p.rates.battery.closes_at(k) {
            self.battery_step(k)?;
        }
        // 10-11. thermal trends (trailing)
        let b = &self.bus;
        let heat = HeatSample { abs_current_a: b.i_batt_a.abs(), motor_loss_w: b.motor_loss_w, t_batt_k: b.t_batt_k, t_motor_k: b.t_motor_k };
        self.heat_win.push(&heat);
        self.cool_win.push(&heat);
        if self.plan.rates.thermal.closes_at(k) {
            self.thermal_step();
        }
        if self.plan.rates.coolant.closes_at(k) {
            self.coolant_step();
        }
        self.cum = cumulative(&self.ledger);
        self.check_finite(k, false)
    }

    /// Stops the run before a NaN or infinity reaches an output.
    #[inline]
    fn check_finite(&self, k: u64, books: bool) -> Result<(), RunError> {
        use crate::finite::*;
        match sum_is_finite(&self.bus, &self.cum, &self.extra, books.then_some(&self.ledger)) {
            true => Ok(()),
            false => {
                culprit(&self.bus, &self.ledger, &self.extra, self.battery.info(), self.hvac.info()).map_or(Ok(()), |bad| Err(run_error(bad, k, &self.plan, self.battery.info(), self.hvac.info())))
            }
        }
    }

    fn battery_step(&mut self, k: u64) -> Result<(), RunError> {
        let Some((mean, n)) = self.bat_win.take() else { return Ok(()) };
        let dtw = self.plan.dt_s * f64::from(n);
        let b = &self.bus;
        let input = BatteryInput { dt_s: dtw, power_demand_w: mean.demand_w, ambient_temp_k: b.t_ambient_k, pack_temp_k: b.t_batt_k, plugged_in: b.is_plugged_in };
        let out = match self.battery.step(&input, &mut self.extra[..self.n_bat_extra]).and_then(|o| slots::check_battery_output(&o).map(|_| o)) {
            Ok(o) => o,
            Err(e) => return Err(self.err("battery", k, e)),
        };
        let delivered_w = out.terminal_voltage_v * out.current_a;
        let l = &mut self.ledger;
        l.battery_terminal_j += delivered_w * dtw;
        l.battery_loss_j += out.loss_power_w * dtw;
        // What the pack did not take or give is taken off the books of the
        // loads that asked for it: refused charge first from regen, then
        // from the charger; unserved discharge is booked on its own.
        // Below 1e-9 of the demand the gap is rounding in the current solve,
        // not a refusal; booking it would leave -0.0 Wh terms and warnings.
        let mut gap_j = (mean.demand_w - delivered_w) * dtw;
        if gap_j.abs() <= 1e-9 * (mean.demand_w.abs() * dtw) {
            gap_j = 0.0;
        }
        if gap_j > 0.0 {
            l.unserved_j += gap_j;
        } else if gap_j < 0.0 {
            let refused = -gap_j;
            let from_regen = refused.min(mean.regen_w * dtw);
            l.regen_j -= from_regen;
            l.regen_refused_j += from_regen;
            let rest = refused - from_regen;
            l.charge_j -= rest;
            l.charge_refused_j += rest;
        }
        let b = &mut self.bus;
        b.soc = out.soc;
        b.i_batt_a = out.current_a;
        b.v_batt_v = out.terminal_voltage_v;
        b.v_ocv_v = out.ocv_v;
        b.p_batt_w = delivered_w;
        b.p_batt_loss_w = out.loss_power_w;
        Ok(())
    }

    fn thermal_step(&mut self) {
        let Some((h, n)) = self.heat_win.take() else { return };
        let dtw = self.plan.dt_s * f64::from(n);
        let th = &self.plan.thermal;
        let amb = self.plan.ambient_k;
        self.bus.t_batt_k = th.battery_k(h.t_batt_k, amb, h.abs_current_a, dtw);
        self.bus.t_motor_k = th.motor_k(h.t_motor_k, amb, h.motor_loss_w, dtw);
    }

    fn coolant_step(&mut self) {
        let Some((h, n)) = self.cool_win.take() else { return };
        let dtw = self.plan.dt_s * f64::from(n);
        self.bus.t_coolant_k = self.plan.thermal.coolant_k(self.bus.t_coolant_k, h.t_batt_k, h.t_motor_k, dtw);
    }

    /// Integrates the partial windows of trailing modules at the end.
    fn flush(&mut self, tick: u64) -> Result<(), RunError> {
        self.battery_step(tick.saturating_sub(1))?;
        self.thermal_step();
        self.coolant_step();
        self.cum = cumulative(&self.ledger);
        self.check_finite(tick.saturating_sub(1), true)
    }
}

fn cumulative(l: &EnergyLedger) -> Cumulative {
    Cumulative { drive_wh: l.drive_j / J_PER_WH, regen_wh: l.regen_j / J_PER_WH, hvac_wh: l.hvac_j / J_PER_WH, aux_wh: l.aux_j / J_PER_WH, net_wh: l.net_j() / J_PER_WH }
}

/// How a run error names a model: a component by its file too, so the
/// message says which input failed.
pub(crate) fn model_label(info: &ModelInfo) -> String {
    match &info.source {
        Some(src) => format!("`{}` {} ({})", info.name, info.version, src.path),
        None => format!("`{}` {}", info.name, info.version),
    }
}

/// A model built into this program.
pub(crate) fn native_info(name: &str) -> ModelInfo {
    ModelInfo { name: name.into(), version: env!("CARGO_PKG_VERSION").into(), kind: "native".into(), ..ModelInfo::default() }
}

pub(crate) fn builtin_modules(p: &Plan) -> Vec<ModuleRecord> {
    let record = |slot, info, rate_divisor| ModuleRecord { slot, info, rate_divisor, output: None };
    let motor = if p.motor.map.is_some() { "efficiency_map" } else { "analytical" };
    let mut v = vec![
        record("dynamics", native_info("longitudinal"), 1),
        record("reducer", native_info("fixed_ratio"), 1),
        record("motor", native_info(motor), 1),
        record("inverter", native_info("fixed_efficiency"), 1),
        record("regen", native_info("blended"), 1),
        record("aux_loads", native_info("dc_loads"), p.rates.aux.get()),
    ];
    if p.charger.is_some() {
        v.push(record("charger", native_info("ac_basic"), 1));
    }
    v.push(record("battery_thermal", native_info("first_order"), p.rates.thermal.get()));
    v.push(record("motor_thermal", native_info("first_order"), p.rates.thermal.get()));
    v.push(record("coolant_loop", native_info("first_order"), p.rates.coolant.get()));
    v
}

/// Watt-hours for a warning: one decimal, in exponent form past 1e6 Wh
/// so a runaway figure cannot print as hundreds of digits.
fn wh(j: f64) -> String {
    let x = j / J_PER_WH;
    if x.abs() < 1e6 {
        format!("{x:.1}")
    } else {
        vehron_config::schema::compact(x)
    }
}

fn run_warnings(l: &EnergyLedger) -> Vec<String> {
    let mut w = Vec::new();
    if l.traction_short_s > 0.0 {
        w.push(format!(
            "the motor envelope could not follow the trace for {:.1} s: {} Wh of wheel traction were not delivered (the prescribed speed was kept)",
            l.traction_short_s,
            wh(l.traction_short_j)
        ));
    }
    if l.regen_refused_j > 0.0 {
        w.push(format!("the battery refused {} Wh of regen (full pack or charge-current limit); it is not booked as recovered", wh(l.regen_refused_j)));
    }
    if l.unserved_j > 0.0 {
        w.push(format!("the battery could not serve {} Wh of demand (empty pack or discharge limit)", wh(l.unserved_j)));
    }
    w
}
