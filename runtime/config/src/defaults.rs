//! Defaults computed from other values (a `derived` field in
//! [`crate::section!`]): the one place they are written, so the resolved
//! YAML of a case package states the number the run used and the engine
//! only converts units. Fixed defaults stay next to their field in
//! `vehicle.rs` / `testcase.rs`.
//!
//! Order matters where one default reads whether another key was given:
//! the CV voltage of a rint or wasm pack follows a *given*
//! `battery.ocv_full_v` (an ECM's follows its resolved OCV curve) and the
//! motor's generating efficiency a *given* `motor.regen_efficiency`, so
//! those are read before the values they look at are filled.

use crate::choice::{BatteryKind, RouteMode};
use crate::testcase::{Environment, Route, Simulation};
use crate::vehicle::{Battery, BatteryThermalKind, Charging, Motor};
use vehron_core::RPM_TO_RADS;

/// Regen power ceiling as a share of peak motoring power (VEHRON).
pub const REGEN_POWER_SHARE: f64 = 0.45;
/// Regen path efficiency (VEHRON).
pub const REGEN_EFFICIENCY: f64 = 0.7;
/// ECM first RC resistance as a share of R0.
pub const ECM_R1_SHARE_OF_R0: f64 = 0.6;
/// ECM second RC resistance as a share of R0.
pub const ECM_R2_SHARE_OF_R0: f64 = 0.9;
pub const ECM_C1_F: f64 = 8000.0;
pub const ECM_C2_F: f64 = 35_000.0;
/// ECM OCV line at SoC 0 as a share of the nominal voltage.
pub const ECM_OCV_EMPTY_SHARE: f64 = 0.90;
/// ECM OCV line at SoC 1 as a share of the nominal voltage.
pub const ECM_OCV_FULL_SHARE: f64 = 1.08;
pub const ECM_OCV_SHAPE_GAIN: f64 = 0.08;
/// CV threshold as a share of the nominal voltage for a battery whose OCV
/// curve the config layer does not know (a wasm model), when the file
/// gives neither `charging.target_voltage_v` nor `battery.ocv_full_v`.
pub const CV_VOLTAGE_SHARE: f64 = 1.05;
/// Heat capacity of a lumped pack per kWh when the file gives none, kJ/K:
/// about 6.5 kg of pack per kWh (150 Wh/kg) at about 1 kJ/(kg K).
pub const PACK_HEAT_CAPACITY_KJK_PER_KWH: f64 = 6.5;
/// VEHRON's `thermal_mass_kjk`, stated for a pack on the trend model,
/// which does not read it.
pub const VEHRON_THERMAL_MASS_KJK: f64 = 25.0;
/// Highest default charging target SoC (below the battery's soc_max).
pub const TARGET_SOC_CAP: f64 = 0.8;
/// Longest a range test may run when the file sets no limit: 200 h.
pub const RANGE_TEST_MAX_DURATION_S: f64 = 720_000.0;
pub const DEFAULT_MAX_DURATION_S: f64 = 3600.0;

/// `x` when the file gave it, else `default()`. Derived fields read as NaN
/// until resolved; a given value is finite (checked at load).
fn or_derived(x: f64, default: impl FnOnce() -> f64) -> f64 {
    if x.is_nan() {
        default()
    } else {
        x
    }
}

/// Fills the vehicle's derived defaults in place.
pub fn resolve_vehicle(battery: &mut Battery, motor: &mut Motor, charging: &mut Charging, pack_thermal: BatteryThermalKind) {
    // A lumped pack needs a realistic heat capacity (VEHRON's 25 kJ/K
    // would be a 25 kg pack); the trend model ignores the value.
    battery.thermal_mass_kjk = or_derived(battery.thermal_mass_kjk, || match pack_thermal {
        BatteryThermalKind::Lumped => PACK_HEAT_CAPACITY_KJK_PER_KWH * battery.capacity_kwh,
        BatteryThermalKind::Trend => VEHRON_THERMAL_MASS_KJK,
    });
    // Before ocv_full_v is filled: outside the ECM, the CV default follows a given one only.
    let given_ocv_full_v = (!battery.ocv_full_v.is_nan()).then_some(battery.ocv_full_v);
    charging.charge_resistance_ohm = or_derived(charging.charge_resistance_ohm, || battery.internal_resistance_ohm);
    resolve_ecm(battery);
    battery.capacity_ah = or_derived(battery.capacity_ah, || battery.capacity_kwh * 1000.0 / mean_ocv_v(battery));
    resolve_voltage_window(battery);
    // After the charge basis: a rint's CV default reads its charge current limit.
    charging.target_voltage_v = or_derived(charging.target_voltage_v, || cv_voltage_default(battery, charging, given_ocv_full_v));
    resolve_motor(motor);
}

/// The pack's open-circuit voltage at `soc` as the native battery model
/// computes it (the ECM's parameters resolved), V; `None` for a model whose
/// curve is its own (wasm). The one place the config layer evaluates an OCV.
pub fn pack_ocv_v(b: &Battery, soc: f64) -> Option<f64> {
    let native = matches!(b.model, BatteryKind::Rint | BatteryKind::Ecm2Rc);
    if let Some(v) = crate::battery_checks::table_ocv_v(b, soc).filter(|_| native) {
        return Some(v);
    }
    match b.model {
        BatteryKind::Rint => Some(b.nominal_voltage_v),
        BatteryKind::Ecm2Rc => {
            // vehron_models::battery::EcmParams::ocv_v (a test in the engine keeps the two equal).
            let s = soc.clamp(0.0, 1.0);
            let span = b.ocv_full_v - b.ocv_empty_v;
            Some(b.ocv_empty_v + span * s + b.ocv_shape_gain * span * (4.0 * (s - 0.5)).tanh())
        }
        BatteryKind::Wasm | BatteryKind::External => None,
    }
}

/// Whether the pack's OCV rises with SoC, so the terminal voltage tells the
/// charger how full it is (a rint OCV is flat).
fn ocv_rises_with_soc(b: &Battery) -> bool {
    b.model == BatteryKind::Ecm2Rc || (b.model == BatteryKind::Rint && crate::battery_checks::table_ocv_v(b, 0.5).is_some())
}

/// The lowest CV voltage that charges the pack to `target_soc`: the OCV at
/// the target plus the IR rise at the termination current, V (`None`
/// where the OCV curve is the model's own).
pub fn cv_voltage_for_target(b: &Battery, c: &Charging, target_soc: f64) -> Option<f64> {
    pack_ocv_v(b, target_soc).map(|ocv| ocv + c.charge_resistance_ohm * c.termination_current_a)
}

/// The CV voltage when the file gives none. Rising OCV: the lowest one that
/// reaches soc_max (so any target the battery allows), with the CV phase
/// ending at the termination current there. Flat OCV (rint): the voltage
/// carries no SoC, so the default keeps CV out of reach (the IR rise at the
/// pack's own charge current limit) and the charge ends on the target SoC;
/// a CV at OCV + R × I_term would pin such a pack at the termination
/// current from the first second. A given `ocv_full_v` still sets the
/// threshold of a rint pack, and the old 1.05 × nominal stays for a wasm one.
fn cv_voltage_default(b: &Battery, c: &Charging, given_ocv_full_v: Option<f64>) -> f64 {
    if ocv_rises_with_soc(b) {
        if let Some(v) = cv_voltage_for_target(b, c, b.soc_max) {
            return v;
        }
    }
    if let Some(v) = given_ocv_full_v {
        return v;
    }
    match pack_ocv_v(b, b.soc_max) {
        Some(ocv) => ocv + c.charge_resistance_ohm * pack_max_charge_current_a(b),
        None => CV_VOLTAGE_SHARE * b.nominal_voltage_v,
    }
}

/// The battery's own charge current limit (C-rate × capacity), A.
pub fn pack_max_charge_current_a(b: &Battery) -> f64 {
    b.capacity_ah * b.max_charge_rate_c
}

/// Mean open-circuit voltage over SoC 0..1, V: the charge basis that makes
/// ∫ OCV dQ from full to empty equal `capacity_kwh`. The ECM curve is the
/// line from `ocv_empty_v` to `ocv_full_v` plus a tanh term odd about
/// SoC 0.5, which integrates to zero, so its mean is the line's. A wasm
/// guest owns its OCV, which the host cannot see: it keeps the nominal
/// voltage (as the rint, whose OCV is the nominal voltage).
/// A native pack with an `ocv_table_v` reads its OCV from the table.
fn mean_ocv_v(b: &Battery) -> f64 {
    let native = matches!(b.model, BatteryKind::Rint | BatteryKind::Ecm2Rc);
    if let Some(v) = crate::battery_checks::mean_table_ocv_v(b).filter(|_| native) {
        return v;
    }
    match b.model {
        BatteryKind::Ecm2Rc => 0.5 * (b.ocv_empty_v + b.ocv_full_v),
        BatteryKind::Rint | BatteryKind::Wasm | BatteryKind::External => b.nominal_voltage_v,
    }
}

fn resolve_ecm(b: &mut Battery) {
    b.r0_ohm = or_derived(b.r0_ohm, || b.internal_resistance_ohm);
    let r0 = b.r0_ohm;
    b.r1_ohm = or_derived(b.r1_ohm, || ECM_R1_SHARE_OF_R0 * r0);
    b.c1_f = or_derived(b.c1_f, || ECM_C1_F);
    b.r2_ohm = or_derived(b.r2_ohm, || ECM_R2_SHARE_OF_R0 * r0);
    b.c2_f = or_derived(b.c2_f, || ECM_C2_F);
    b.ocv_empty_v = or_derived(b.ocv_empty_v, || ECM_OCV_EMPTY_SHARE * b.nominal_voltage_v);
    b.ocv_full_v = or_derived(b.ocv_full_v, || ECM_OCV_FULL_SHARE * b.nominal_voltage_v);
    b.ocv_shape_gain = or_derived(b.ocv_shape_gain, || ECM_OCV_SHAPE_GAIN);
}

/// The pack voltage window from the per-cell one, when the file states
/// the window per cell (the loader refuses a cell limit without
/// `cells_in_series`, and a pack and a cell limit on the same side).
fn resolve_voltage_window(b: &mut Battery) {
    let Some(n) = b.cells_in_series else { return };
    let n = f64::from(n);
    b.max_voltage_v = b.max_voltage_v.or(b.max_cell_voltage_v.map(|v| v * n));
    b.min_voltage_v = b.min_voltage_v.or(b.min_cell_voltage_v.map(|v| v * n));
}

fn resolve_motor(m: &mut Motor) {
    // Before regen_efficiency is filled: a given one also replaces the
    // motor's efficiency formula while generating; the 0.7 default does not.
    if m.generating_efficiency.is_none() && !m.regen_efficiency.is_nan() {
        m.generating_efficiency = Some(m.regen_efficiency);
    }
    m.regen_efficiency = or_derived(m.regen_efficiency, || REGEN_EFFICIENCY);
    m.max_regen_power_kw = or_derived(m.max_regen_power_kw, || REGEN_POWER_SHARE * m.peak_power_kw);
    m.max_regen_torque_nm = or_derived(m.max_regen_torque_nm, || m.peak_torque_nm);
    m.base_speed_rpm = or_derived(m.base_speed_rpm, || corner_speed_rads(m) / RPM_TO_RADS);
}

/// P_pk / T_pk, never above the maximum speed, rad/s.
fn corner_speed_rads(m: &Motor) -> f64 {
    (m.peak_power_kw * 1000.0 / m.peak_torque_nm).min(m.max_speed_rpm * RPM_TO_RADS)
}

/// Fills the testcase's own derived defaults in place.
pub fn resolve_testcase(route: &mut Route, sim: &mut Simulation) {
    sim.max_duration_s = or_derived(sim.max_duration_s, || if route.range_test { RANGE_TEST_MAX_DURATION_S } else { DEFAULT_MAX_DURATION_S });
    let runs_once_or_set_times = route.mode == RouteMode::DriveCycle && route.distance_km.is_none() && !route.range_test;
    if runs_once_or_set_times && route.repeat.is_none() {
        route.repeat = Some(1);
    }
}

/// Air density of the ISA sea-level atmosphere, kg/m³ (as VEHRON).
pub const AIR_DENSITY_KG_M3: f64 = vehron_core::RHO_AIR_KGM3;
/// Specific gas constant of dry air, J/(kg·K).
pub const R_DRY_AIR_J_KGK: f64 = 287.05;

/// Air density: the file's, else from a given pressure and the ambient
/// temperature (ideal gas), else the ISA sea-level value.
pub fn resolve_environment(env: &mut Environment) {
    let from_pressure = env.pressure_kpa.map(|p_kpa| p_kpa * 1000.0 / (R_DRY_AIR_J_KGK * (env.ambient_temp_c + vehron_core::ZERO_C_K)));
    env.air_density_kg_m3 = or_derived(env.air_density_kg_m3, || from_pressure.unwrap_or(AIR_DENSITY_KG_M3));
}

/// The charging target SoC: the testcase's, else min(soc_max, 0.8) of
/// the vehicle's battery (so it needs both files).
pub fn target_soc(given: Option<f64>, battery: &Battery) -> f64 {
    given.unwrap_or(battery.soc_max.min(TARGET_SOC_CAP))
}
