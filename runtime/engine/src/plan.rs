//! Turns a vehicle and a testcase into model parameters in SI, and builds
//! the battery, HVAC and motor slots. Every default, derived ones
//! included, is filled by the config layer (`vehron_config::defaults`);
//! this only converts units.

use crate::route::Route;
use vehron_config::{BatteryChoice, HvacChoice, MotorChoice, RegenPath, TestcaseConfig, VehicleConfig};
use vehron_core::slots::SlotLoadError;
use vehron_core::*;
use vehron_models::{
    battery::*,
    charger::{Charger, ChargerParams, DcTaper, PowerCurve, Supply},
    dynamics::RoadLoadParams,
    hvac::*,
    motor::*,
    motor_slot::NativeMotor,
    reducer::Reducer,
    regen::{RegenParams, Routing},
    thermal::{LumpedPack, PackConditioning, ThermalParams},
};

/// Brake force limit as a multiple of the drive force limit (VEHRON).
pub const BRAKE_TO_DRIVE_FORCE: f64 = 1.8;

/// Legacy constant-power charging window (`simulation.external_charging_*`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantCharge {
    pub power_w: f64,
    pub start_s: f64,
    pub end_s: f64,
}

/// Everything the loop needs, fixed for the run.
pub struct Plan {
    pub dt_s: f64,
    pub max_ticks: u64,
    pub stop_on_soc_min: bool,
    pub distance_m: Option<f64>,
    /// Stop after this many ticks when a cycle is run a set number of times.
    pub cycle_ticks: Option<u64>,
    pub route: Route,
    pub road: RoadLoadParams,
    pub reducer: Reducer,
    pub regen: RegenParams,
    pub thermal: ThermalParams,
    /// The lumped pack replacing the battery trend, when the vehicle asks,
    /// and its heater and cooler (none when both are 0 W).
    pub pack_thermal: Option<LumpedPack>,
    pub pack_conditioning: Option<PackConditioning>,
    pub charger: Option<Charger>,
    pub constant_charge: Option<ConstantCharge>,
    pub aux_w: f64,
    pub ambient_k: f64,
    pub solar_wm2: f64,
    pub occupants: u32,
    pub setpoint_k: f64,
    pub soc_min: f64,
    pub soc_max: f64,
    pub rates: Rates,
    pub battery_setup: BatterySetup,
    pub hvac_setup: HvacSetup,
    pub motor_setup: MotorSetup,
    pub record_stride: u64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rates {
    pub battery: RateDivisor,
    pub hvac: RateDivisor,
    pub aux: RateDivisor,
    pub thermal: RateDivisor,
    pub coolant: RateDivisor,
    /// The motor slot steps every master step: the testcase has no
    /// `rates.motor` key yet, and the envelope must follow the trace.
    pub motor: RateDivisor,
}

/// Builds the battery, HVAC and motor models named by a vehicle. The
/// engine's own [`NativeSlots`] knows the native models; the CLI adds
/// wasm. Errors are typed so the caller maps their kind to an exit code.
pub trait SlotFactory {
    fn battery(&self, v: &VehicleConfig, setup: &BatterySetup) -> Result<Box<dyn BatteryModel>, SlotLoadError>;
    fn hvac(&self, v: &VehicleConfig, setup: &HvacSetup, occupants: u32) -> Result<Box<dyn HvacModel>, SlotLoadError>;
    /// The traction motor and inverter: the native twin unless the factory
    /// hosts components (a wasm motor is then an error naming the cause).
    fn motor(&self, v: &VehicleConfig, setup: &MotorSetup) -> Result<Box<dyn MotorModel>, SlotLoadError> {
        native_motor(v, setup).ok_or_else(|| SlotLoadError::host(NO_WASM_HOST))
    }
}

/// Native models only; a wasm selection is an error naming the fix.
pub struct NativeSlots;

const NO_WASM_HOST: &str = "this program was built without the WebAssembly host";

impl SlotFactory for NativeSlots {
    fn battery(&self, v: &VehicleConfig, setup: &BatterySetup) -> Result<Box<dyn BatteryModel>, SlotLoadError> {
        native_battery(v, setup).ok_or_else(|| SlotLoadError::host(NO_WASM_HOST))
    }

    fn hvac(&self, v: &VehicleConfig, _setup: &HvacSetup, _occupants: u32) -> Result<Box<dyn HvacModel>, SlotLoadError> {
        native_hvac(v).ok_or_else(|| SlotLoadError::host(NO_WASM_HOST))
    }
}

/// The native motor twin (analytical, or the vehicle's efficiency map)
/// behind the motor slot.
pub fn native_motor(v: &VehicleConfig, _setup: &MotorSetup) -> Option<Box<dyn MotorModel>> {
    match v.motor_choice {
        MotorChoice::Wasm(_) => None,
        _ => {
            let motor = NativeMotor::new(motor_params(v));
            Some(Box::new(match motor_derate(v) {
                Some(d) => motor.with_derate(d),
                None => motor,
            }))
        }
    }
}

/// The motor's thermal derating, when `motor.continuous_power_kw` asks
/// for it. Without a continuous torque the peak torque is scaled like the
/// power, so the continuous envelope keeps the peak one's corner speed.
pub fn motor_derate(v: &VehicleConfig) -> Option<vehron_models::motor_derate::MotorDerate> {
    let m = &v.motor;
    let p_c_kw = m.continuous_power_kw?;
    Some(vehron_models::motor_derate::MotorDerate {
        continuous_power_w: p_c_kw * 1000.0,
        continuous_torque_nm: m.continuous_torque_nm.unwrap_or(m.peak_torque_nm * p_c_kw / m.peak_power_kw),
        start_k: m.derate_start_c + ZERO_C_K,
        end_k: m.derate_end_c + ZERO_C_K,
    })
}

/// The native motor's parameters in SI, from the vehicle's `motor:`.
pub fn motor_params(v: &VehicleConfig) -> MotorParams {
    let m = &v.motor;
    let max_speed_rads = m.max_speed_rpm * RPM_TO_RADS;
    let peak_power_w = m.peak_power_kw * 1000.0;
    MotorParams {
        peak_power_w,
        peak_torque_nm: m.peak_torque_nm,
        max_speed_rads,
        base_speed_rads: MotorParams::derive_base_speed(peak_power_w, m.peak_torque_nm, max_speed_rads, Some(m.base_speed_rpm * RPM_TO_RADS)),
        regen_power_w: generating_power_w(v),
        regen_torque_nm: m.max_regen_torque_nm,
        base_efficiency: m.base_efficiency,
        min_efficiency: m.min_efficiency,
        max_efficiency: m.max_efficiency,
        regen_efficiency: m.generating_efficiency,
        inverter_efficiency: m.inverter_efficiency,
        map: v.motor_map.as_ref().map(|mm| EfficiencyMap { speeds_rads: mm.speeds_rads.clone(), torques_nm: mm.torques_nm.clone(), efficiency: mm.efficiency.clone() }),
    }
}

/// Regen power ceiling, as the config layer resolved it.
fn regen_power_w(v: &VehicleConfig) -> f64 {
    v.motor.max_regen_power_kw * 1000.0
}

/// The motor's generating power limit: the regen ceiling, as VEHRON has
/// it, on the single-factor path; the motor's peak power on the
/// components path, where the ceiling caps the DC regen power instead.
fn generating_power_w(v: &VehicleConfig) -> f64 {
    match v.motor.regen_path {
        RegenPath::SingleFactor => regen_power_w(v),
        RegenPath::Components => v.motor.peak_power_kw * 1000.0,
    }
}

fn regen_routing(v: &VehicleConfig) -> Routing {
    match v.motor.regen_path {
        RegenPath::SingleFactor => Routing::SingleFactor,
        RegenPath::Components => Routing::Components,
    }
}

pub fn native_battery(v: &VehicleConfig, s: &BatterySetup) -> Option<Box<dyn BatteryModel>> {
    let b = &v.battery;
    let (min_v, max_v) = (b.min_voltage_v.unwrap_or(f64::NEG_INFINITY), b.max_voltage_v.unwrap_or(f64::INFINITY));
    match v.battery_choice {
        BatteryChoice::Rint => Some(Box::new(Rint::new(s).with_voltage_window(min_v, max_v).with_tables(pack_tables(b)))),
        BatteryChoice::Ecm2Rc => Some(Box::new(Ecm2Rc::new(s, ecm_params(b)).with_voltage_window(min_v, max_v).with_tables(pack_tables(b)))),
        BatteryChoice::Wasm { .. } => None,
    }
}

/// The native pack's tables from `battery.params` (the loader checked
/// their names, axes and values).
pub fn pack_tables(b: &vehron_config::vehicle::Battery) -> PackTables {
    let mut tables = PackTables::default();
    for (name, value) in &b.params {
        if let (Some(slot), ParamValue::Table(t)) = (tables.slot(name), value) {
            *slot = PackTable::new(t.clone());
        }
    }
    tables
}

/// The ECM's parameters as the vehicle resolved them.
pub fn ecm_params(b: &vehron_config::vehicle::Battery) -> EcmParams {
    EcmParams { r0_ohm: b.r0_ohm, r1_ohm: b.r1_ohm, c1_f: b.c1_f, r2_ohm: b.r2_ohm, c2_f: b.c2_f, ocv_empty_v: b.ocv_empty_v, ocv_full_v: b.ocv_full_v, ocv_shape_gain: b.ocv_shape_gain }
}

pub fn native_hvac(v: &VehicleConfig) -> Option<Box<dyn HvacModel>> {
    match v.hvac_choice {
        HvacChoice::CabinLoad => Some(Box::new(CabinLoad::new(cabin_params(v)))),
        HvacChoice::HeatPump => Some(Box::new(vehron_models::heat_pump::HeatPump::new(cabin_params(v), heat_pump_params(v)))),
        HvacChoice::Wasm { .. } => None,
    }
}

/// The native cabin's parameters in SI, from the vehicle's `hvac:`.
pub fn cabin_params(v: &VehicleConfig) -> CabinParams {
    let h = &v.hvac;
    CabinParams {
        rated_power_w: h.rated_power_kw * 1000.0,
        cabin_volume_m3: h.cabin_volume_m3,
        cop_cooling: h.cop_cooling,
        cop_heating: h.cop_heating,
        interior_thermal_mass_jk: h.interior_thermal_mass_kjk * 1000.0,
        body_ua_wk: h.body_ua_wk,
        speed_ua_per_ms_wk: h.speed_ua_per_ms_wk,
        glazed_area_m2: h.glazed_area_m2,
        solar_transmittance: h.solar_transmittance,
        fresh_air_ach: h.fresh_air_ach,
        occupant_sensible_w: h.occupant_sensible_w,
        control_tau_s: h.control_tau_s,
        deadband_k: h.deadband_k,
    }
}

/// The native heat pump's COP lines in SI, from the vehicle's `hvac:`.
pub fn heat_pump_params(v: &VehicleConfig) -> vehron_models::heat_pump::HeatPumpParams {
    let h = &v.hvac;
    vehron_models::heat_pump::HeatPumpParams {
        cop_heating_at_7c: h.cop_heating_at_7c,
        cop_heating_slope_per_k: h.cop_heating_slope_per_k,
        cop_cooling_at_35c: h.cop_cooling_at_35c,
        cop_cooling_slope_per_k: h.cop_cooling_slope_per_k,
        cop_min: h.cop_min,
        resistive_below_k: h.resistive_below_c + ZERO_C_K,
    }
}

fn divisor(d: u32) -> RateDivisor {
    RateDivisor::new(d).expect("rate divisors are checked >= 1 at load")
}

impl Plan {
    pub fn new(v: &VehicleConfig, t: &TestcaseConfig) -> Result<Self, String> {
        let dt_s = t.simulation.dt_s;
        let clock = Clock::new(dt_s);
        let body = &v.body;
        let mass_kg = v.mass_kg() + t.payload_kg();
        let ratio = body.primary_reduction_ratio * body.secondary_reduction_ratio;
        let m = &v.motor;
        let f_drive_max_n = m.peak_torque_nm * ratio * body.transmission_efficiency / body.wheel_radius_m;
        let env = &t.environment;
        let grade_rad = (t.route.grade_pct / 100.0).atan();
        let route = match &t.cycle {
            Some(c) => Route::cycle(c.clone(), grade_rad),
            None => Route::Constant { speed_ms: t.route.target_speed_kmh / 3.6, grade_rad },
        };
        let regen_power_w = regen_power_w(v);
        let motor = motor_params(v);
        let b = &v.battery;
        let capacity_ah = b.capacity_ah;
        let rates = Rates {
            battery: divisor(t.rates.battery),
            hvac: divisor(t.rates.hvac),
            aux: divisor(t.rates.aux),
            thermal: divisor(t.rates.thermal),
            coolant: divisor(t.rates.coolant),
            motor: motor_divisor(t)?,
        };
        let ambient_k = env.ambient_temp_c + ZERO_C_K;
        let charger = charger_params(v, t)?.map(Charger::new);
        let sim = &t.simulation;
        let constant_charge = (sim.external_charging_power_kw > 0.0).then_some(ConstantCharge {
            power_w: sim.external_charging_power_kw * 1000.0,
            start_s: sim.external_charging_start_s,
            end_s: sim.external_charging_end_s,
        });
        let cycle_ticks = match (&t.cycle, t.route.distance_km, t.route.range_test) {
            // The loader sets `repeat` (1 by default) exactly in this case.
            (Some(c), None, false) => t.route.repeat.map(|n| clock.ticks_in(c.duration_s() * f64::from(n))),
            _ => None,
        };
        let max_ticks = clock.ticks_in(t.max_duration_s());
        let record_stride = if t.route.range_test { clock.ticks_in(1.0).max(1) } else { 1 };
        let motor_setup = MotorSetup {
            peak_power_w: motor.peak_power_w,
            peak_torque_nm: motor.peak_torque_nm,
            max_speed_rads: motor.max_speed_rads,
            base_speed_rads: motor.base_speed_rads,
            max_regen_power_w: motor.regen_power_w,
            max_regen_torque_nm: motor.regen_torque_nm,
            inverter_efficiency: motor.inverter_efficiency,
            ambient_temp_k: ambient_k,
            dt_s: dt_s * f64::from(rates.motor.get()),
        };
        let plan = Plan {
            dt_s,
            max_ticks,
            stop_on_soc_min: sim.stop_on_soc_min || t.route.range_test,
            distance_m: t.route.distance_km.map(|km| km * 1000.0),
            cycle_ticks,
            route,
            road: RoadLoadParams {
                mass_kg,
                cd_a_m2: body.drag_coefficient * body.frontal_area_m2,
                crr: v.tyre.rolling_resistance_coeff,
                headwind_ms: env.wind_speed_ms * env.wind_angle_deg.to_radians().cos(),
                f_drive_max_n,
                f_brake_max_n: BRAKE_TO_DRIVE_FORCE * f_drive_max_n,
                drivetrain_efficiency: body.drivetrain_efficiency,
                air_density_kg_m3: env.air_density_kg_m3,
                rolling_speed_coeff_s_per_m: v.tyre.rolling_speed_coeff_s_per_m,
                rotating_mass_factor: body.rotating_mass_factor,
                coastdown: coastdown(v),
            },
            reducer: Reducer { ratio, efficiency: body.transmission_efficiency, wheel_radius_m: body.wheel_radius_m },
            regen: RegenParams { blend_factor: m.regen_blend_factor, efficiency: m.regen_efficiency, max_power_w: regen_power_w, min_speed_ms: m.regen_min_speed_ms, routing: regen_routing(v) },
            thermal: {
                let th = &v.thermal;
                ThermalParams {
                    battery_tau_s: th.battery_tau_s,
                    motor_tau_s: th.motor_tau_s,
                    coolant_tau_s: th.coolant_tau_s,
                    battery_loss_w_per_a: th.battery_loss_w_per_a,
                    battery_heat_gain_k_per_j: th.battery_heat_gain_k_per_j,
                    motor_heat_gain_k_per_j: th.motor_heat_gain_k_per_j,
                }
            },
            pack_thermal: lumped_pack(v),
            pack_conditioning: pack_conditioning(v),
            charger,
            constant_charge,
            aux_w: {
                let a = &v.aux_loads;
                a.headlights_w + a.adas_w + a.infotainment_w + a.power_steering_w + a.other_w
            },
            ambient_k,
            solar_wm2: env.solar_irradiance_wm2,
            occupants: t.payload.passengers,
            setpoint_k: v.hvac.cabin_setpoint_c + ZERO_C_K,
            soc_min: b.soc_min,
            soc_max: b.soc_max,
            battery_setup: BatterySetup {
                capacity_ah,
                nominal_voltage_v: b.nominal_voltage_v,
                internal_resistance_ohm: b.internal_resistance_ohm,
                soc_init: b.soc_init,
                soc_min: b.soc_min,
                soc_max: b.soc_max,
                max_charge_current_a: capacity_ah * b.max_charge_rate_c,
                max_discharge_current_a: capacity_ah * b.max_discharge_rate_c,
                ambient_temp_k: ambient_k,
                dt_s: dt_s * f64::from(rates.battery.get()),
            },
            motor_setup,
            hvac_setup: HvacSetup { cabin_temp_init_k: ambient_k, setpoint_k: v.hvac.cabin_setpoint_c + ZERO_C_K, ambient_temp_k: ambient_k, dt_s: dt_s * f64::from(rates.hvac.get()) },
            rates,
            record_stride,
        };
        crate::stability::check_windows(v, t, &plan)?;
        Ok(plan)
    }
}

/// `thermal.battery_model: lumped` in SI: the pack's heat capacity is
/// `battery.thermal_mass_kjk`.
fn lumped_pack(v: &VehicleConfig) -> Option<LumpedPack> {
    let th = &v.thermal;
    (th.battery_model == vehron_config::vehicle::BatteryThermalKind::Lumped).then_some(LumpedPack {
        heat_capacity_j_per_k: v.battery.thermal_mass_kjk * 1000.0,
        coolant_ua_w_per_k: th.battery_coolant_ua_w_per_k,
        ambient_ua_w_per_k: th.battery_ambient_ua_w_per_k,
    })
}

fn pack_conditioning(v: &VehicleConfig) -> Option<PackConditioning> {
    let th = &v.thermal;
    let wanted = lumped_pack(v).is_some() && (th.battery_heater_w > 0.0 || th.battery_cooler_w > 0.0);
    wanted.then_some(PackConditioning {
        heater_w: th.battery_heater_w,
        cooler_w: th.battery_cooler_w,
        cooler_cop: th.battery_cooler_cop,
        heat_below_k: th.battery_heat_below_c + ZERO_C_K,
        cool_above_k: th.battery_cool_above_c + ZERO_C_K,
    })
}

/// The motor slot steps every master step. A testcase asking for a slower
/// motor (`simulation.rate_divisors.motor` > 1, read by name so this
/// holds whether or not the loader knows the key yet) is refused: the
/// motor answers each step's torque request, so holding its output over
/// a window would either leave the prescribed speed trace or have the
/// engine re-derive DC power and losses from a stale operating point.
fn motor_divisor(t: &TestcaseConfig) -> Result<RateDivisor, String> {
    let asked = t.rates.to_json().get("motor").and_then(|v| v.as_u64()).unwrap_or(1);
    if asked <= 1 {
        return Ok(divisor(1));
    }
    let mut p = vehron_config::PairCheck::for_testcase(t);
    p.error_at_value(
        &["simulation", "rate_divisors", "motor"],
        format!("must be 1, found {asked}: the motor slot answers every master step's torque request, so the speed trace can be followed"),
        Some("remove the key or set it to 1; make a slow motor model cheaper instead, or raise simulation.dt_s".into()),
    );
    Err(p.into_message())
}

/// The coastdown curve in SI (the file gives it per km/h).
fn coastdown(v: &VehicleConfig) -> Option<vehron_models::dynamics::Coastdown> {
    let r = &v.road_load;
    let kmh = 3.6;
    match (r.model, r.f0_n, r.f1_n_per_kmh, r.f2_n_per_kmh2) {
        (vehron_config::RoadLoadKind::Coastdown, Some(f0), Some(f1), Some(f2)) => Some(vehron_models::dynamics::Coastdown { f0_n: f0, f1_n_per_ms: f1 * kmh, f2_n_per_ms2: f2 * kmh * kmh }),
        _ => None,
    }
}

/// The plug-in charger of the testcase's window: the vehicle's on-board AC
/// charger or a DC fast charger at its inlet limit. A CV voltage that cannot
/// reach the target SoC is refused, located in the vehicle file.
fn charger_params(v: &VehicleConfig, t: &TestcaseConfig) -> Result<Option<ChargerParams>, String> {
    let use_ = &t.charging;
    let c = &v.charging;
    let (supply, power_limit_w, efficiency) = if t.charges_ac() {
        if c.ac_power_limit_kw <= 0.0 {
            return Err(no_charger(v, "ac_power_limit_kw", "AC"));
        }
        (Supply::Ac, c.ac_power_limit_kw * 1000.0, c.charge_efficiency_ac)
    } else if t.charges_dc() {
        if c.dc_power_limit_kw <= 0.0 && v.dc_curve.is_none() {
            return Err(no_charger(v, "dc_power_limit_kw", "DC"));
        }
        let supply = match &v.dc_curve {
            Some(curve) => Supply::DcCurve(PowerCurve { soc: curve.soc.clone(), power_w: curve.power_kw.iter().map(|kw| kw * 1000.0).collect() }),
            None => Supply::Dc(DcTaper { start_soc: c.dc_soc_taper_start, min_fraction: c.dc_min_taper_fraction }),
        };
        (supply, c.dc_power_limit_kw * 1000.0, c.charge_efficiency_dc)
    } else {
        return Ok(None);
    };
    let target_soc = t.target_soc(v);
    check_target_below_soc_max(v, t, target_soc)?;
    check_cv_reaches_target(v, target_soc).map_err(|e| e.to_string())?;
    Ok(Some(ChargerParams {
        start_s: use_.start_s,
        end_s: use_.end_s,
        supply,
        power_limit_w,
        efficiency,
        target_soc,
        target_voltage_v: c.target_voltage_v,
        termination_current_a: c.termination_current_a,
        max_charge_current_a: c.max_charge_current_a,
        temp_min_k: c.temp_min_charge_c.map(|x| x + ZERO_C_K),
        temp_max_k: c.temp_max_charge_c.map(|x| x + ZERO_C_K),
        cv_enabled: c.cv_enabled,
        resistance_ohm: c.charge_resistance_ohm,
        nominal_voltage_v: v.battery.nominal_voltage_v,
    }))
}

/// A testcase plugs in a vehicle whose power limit for that supply is 0.
fn no_charger(v: &VehicleConfig, key: &str, supply: &str) -> String {
    let mut p = vehron_config::PairCheck::new(v);
    p.error(
        "charging",
        key,
        format!("is 0 but the testcase charges on {supply} (charging.mode)"),
        Some(format!("give the vehicle's {supply} power limit in kW, or set the testcase's charging.enabled: false")),
    );
    p.into_message()
}

/// The pack takes no charge above its soc_max, so a higher target would
/// never end the charge (and no CV voltage could reach it).
fn check_target_below_soc_max(v: &VehicleConfig, t: &TestcaseConfig, target_soc: f64) -> Result<(), String> {
    let soc_max = v.battery.soc_max;
    if target_soc <= soc_max {
        return Ok(());
    }
    let mut p = vehron_config::PairCheck::for_testcase(t);
    p.error_at_value(
        &["charging", "target_soc"],
        format!("must not exceed the vehicle's battery.soc_max ({soc_max}), found {target_soc}: the pack takes no charge above it, so the charge would never end"),
        Some(format!("set it to at most {soc_max}, or raise battery.soc_max in the vehicle file")),
    );
    Err(p.into_message())
}

/// With CV on, the CV current at the target SoC is (V_cv − OCV) / R; at or
/// below the termination current the charge ends short of the target (an
/// ECM pack at 1.05 × nominal stalled at SoC 0.77), so such a pair is refused.
fn check_cv_reaches_target(v: &VehicleConfig, target_soc: f64) -> Result<(), vehron_config::ConfigError> {
    let c = &v.charging;
    let Some(needed_v) = vehron_config::defaults::cv_voltage_for_target(&v.battery, c, target_soc) else { return Ok(()) };
    if !c.cv_enabled || c.target_voltage_v >= needed_v {
        return Ok(());
    }
    let mut p = vehron_config::PairCheck::new(v);
    p.error(
        "charging",
        "target_voltage_v",
        format!(
            "{} V cannot charge this {} pack to the target SoC {}: it needs at least {:.2} V (OCV there + charge_resistance_ohm × termination_current_a)",
            c.target_voltage_v, v.battery.model, target_soc, needed_v
        ),
        Some(format!("raise it to at least {:.2} V, lower the testcase's charging.target_soc, or remove the key to derive it from the battery's OCV", needed_v)),
    );
    p.finish()
}

/// Wall-to-battery efficiency of putting energy back into the pack on the
/// vehicle's AC charger: the charger's efficiency times the battery's
/// charge efficiency at the charger's CC power (OCV at the middle of the
/// SoC window; the pack resistance the charger sees,
/// `charging.charge_resistance_ohm`).
pub fn recharge_efficiency(v: &VehicleConfig) -> f64 {
    let (b, c) = (&v.battery, &v.charging);
    let ocv_v = vehron_config::defaults::pack_ocv_v(b, 0.5 * (b.soc_min + b.soc_max)).unwrap_or(b.nominal_voltage_v);
    let p_w = c.ac_power_limit_kw * 1000.0 * c.charge_efficiency_ac;
    let p_w = c.max_charge_current_a.map_or(p_w, |imax| p_w.min(imax * ocv_v));
    c.charge_efficiency_ac * vehron_models::charger::battery_charge_efficiency(ocv_v, c.charge_resistance_ohm, p_w)
}

/// Energy at the wall, J: what the run drew from the grid plus what the
/// AC charger must draw to put the cells back where they started (the net
/// energy taken from the cells — terminal energy plus the pack's internal
/// losses — over [`recharge_efficiency`]; negative when the run left the
/// pack fuller). With no charging it is the recharge energy a published
/// (WLTP) figure measures; with a charge that restores the start exactly,
/// the measured grid energy.
pub fn wall_energy_j(v: &VehicleConfig, l: &EnergyLedger) -> f64 {
    l.charger_input_j + l.battery_internal_j() / recharge_efficiency(v)
}
