//! The fixed columns of `timeseries.csv`, each declared once.
//!
//! [`COLUMNS`] is the only list of them: the CSV header, the row writer
//! ([`crate::timeseries`]), the package README's column list and the
//! plotted channels ([`crate::envelope`]) all read it, and nothing is
//! matched by position. **Adding a column is one entry in [`COLUMNS`]**
//! (plus the bus field it reads); its place in the table is its place in
//! the file. The models' channels (`battery.*`, `hvac.*`, ...) are not
//! declared here: they follow these columns, in the order the models
//! declare them.

use vehron_core::ZERO_C_K;
use vehron_engine::Row;

/// How a column gets its value from a recorded row.
#[derive(Clone, Copy)]
pub enum Value {
    /// A number from the row and the master step `dt_s`.
    Number(fn(&Row, f64) -> f64),
    /// A whole count from the row.
    Count(fn(&Row) -> u64),
    /// A word from a fixed set (a mode or a state).
    Word(fn(&Row) -> &'static str),
    /// VEHRON's column for a powertrain we do not model (engine, fuel
    /// cell): always `0.0`, kept so VEHRON's readers find it.
    Unmodelled,
}

/// One column of `timeseries.csv`.
#[derive(Clone, Copy)]
pub struct Column {
    /// The header name, unit in the name where it has one.
    pub name: &'static str,
    /// SI unit (`"1"` for a ratio or flag, `"text"` for a word).
    pub unit: &'static str,
    /// How to read it, one line.
    pub about: &'static str,
    pub value: Value,
}

/// How many of [`COLUMNS`] are VEHRON 0.2.2's, in its order; ours follow.
pub const VEHRON_COLUMN_COUNT: usize = 49;

const fn num(name: &'static str, unit: &'static str, about: &'static str, f: fn(&Row, f64) -> f64) -> Column {
    Column { name, unit, about, value: Value::Number(f) }
}

const fn word(name: &'static str, about: &'static str, f: fn(&Row) -> &'static str) -> Column {
    Column { name, unit: "text", about, value: Value::Word(f) }
}

const fn unmodelled(name: &'static str, unit: &'static str, about: &'static str) -> Column {
    Column { name, unit, about, value: Value::Unmodelled }
}

/// Every fixed column, in file order: VEHRON 0.2.2's first
/// ([`VEHRON_COLUMN_COUNT`]), then ours.
pub const COLUMNS: [Column; 64] = [
    // --- VEHRON 0.2.2's, in its order ---
    num("t", "s", "time since the start: step count × dt", |r, dt| r.tick as f64 * dt),
    Column { name: "step_count", unit: "1", about: "master steps completed", value: Value::Count(|r| r.tick) },
    num("v_ms", "m/s", "vehicle speed", |r, _| r.bus.v_ms),
    num("v_kmh", "km/h", "vehicle speed", |r, _| r.bus.v_ms * 3.6),
    num("a_ms2", "m/s²", "vehicle acceleration (negative while slowing)", |r, _| r.bus.a_ms2),
    num("distance_m", "m", "distance driven since the start", |r, _| r.bus.distance_m),
    num("distance_km", "km", "distance driven since the start", |r, _| r.bus.distance_m / 1000.0),
    num("grade_rad", "rad", "road grade angle (positive uphill)", |r, _| r.bus.grade_rad),
    num("throttle", "1", "driver's accelerator demand, 0..1", |r, _| r.bus.throttle),
    num("brake", "1", "driver's brake demand, 0..1", |r, _| r.bus.brake),
    num("target_v_ms", "m/s", "speed the drive cycle or route asks for", |r, _| r.bus.target_v_ms),
    num("target_v_kmh", "km/h", "speed the drive cycle or route asks for", |r, _| r.bus.target_v_ms * 3.6),
    num("soc", "1", "battery state of charge, 0..1", |r, _| r.bus.soc),
    num("v_batt_v", "V", "battery terminal voltage", |r, _| r.bus.v_batt_v),
    num("i_batt_a", "A", "battery current (positive discharging, negative charging)", |r, _| r.bus.i_batt_a),
    num("p_batt_w", "W", "power at the battery terminals (positive discharging)", |r, _| r.bus.p_batt_w),
    num("motor_torque_nm", "N·m", "motor shaft torque (negative while regenerating)", |r, _| r.bus.motor_torque_nm),
    num("motor_speed_rads", "rad/s", "motor shaft speed", |r, _| r.bus.motor_speed_rads),
    num("motor_efficiency", "1", "motor efficiency at this operating point, 0..1", |r, _| r.bus.motor_efficiency),
    unmodelled("engine_speed_rads", "rad/s", "combustion engine speed (not modelled: always 0)"),
    unmodelled("fuel_flow_kgs", "kg/s", "fuel mass flow (not modelled: always 0)"),
    unmodelled("fuel_consumed_kg", "kg", "fuel used so far (not modelled: always 0)"),
    unmodelled("fc_power_w", "W", "fuel-cell power (not modelled: always 0)"),
    unmodelled("h2_consumed_kg", "kg", "hydrogen used so far (not modelled: always 0)"),
    num("t_batt_k", "K", "battery temperature", |r, _| r.bus.t_batt_k),
    num("t_batt_c", "°C", "battery temperature", |r, _| r.bus.t_batt_k - ZERO_C_K),
    num("t_motor_k", "K", "motor temperature", |r, _| r.bus.t_motor_k),
    num("t_motor_c", "°C", "motor temperature", |r, _| r.bus.t_motor_k - ZERO_C_K),
    num("t_coolant_k", "K", "coolant temperature", |r, _| r.bus.t_coolant_k),
    num("t_coolant_c", "°C", "coolant temperature", |r, _| r.bus.t_coolant_k - ZERO_C_K),
    num("t_cabin_k", "K", "cabin air temperature", |r, _| r.bus.t_cabin_k),
    num("t_cabin_c", "°C", "cabin air temperature", |r, _| r.bus.t_cabin_k - ZERO_C_K),
    num("t_ambient_k", "K", "outside air temperature", |r, _| r.bus.t_ambient_k),
    num("t_ambient_c", "°C", "outside air temperature", |r, _| r.bus.t_ambient_k - ZERO_C_K),
    num("p_drive_w", "W", "DC power drawn for traction", |r, _| r.bus.p_drive_w),
    num("p_regen_w", "W", "DC power recovered by regenerative braking (positive when recovering)", |r, _| r.bus.p_regen_w),
    num("p_hvac_w", "W", "DC power drawn by the HVAC", |r, _| r.bus.p_hvac_w),
    num("p_aux_w", "W", "DC power drawn by the auxiliaries", |r, _| r.bus.p_aux_w),
    unmodelled("p_thermal_mgmt_w", "W", "thermal management power (not modelled separately: always 0)"),
    num("p_external_charge_w", "W", "charger power into the battery", |r, _| r.bus.p_external_charge_w),
    num("charger_input_power_w", "W", "power the charger draws from the grid", |r, _| r.bus.charger_input_power_w),
    word("is_plugged_in", "whether a charger is connected: True or False", |r| if r.bus.is_plugged_in { "True" } else { "False" }),
    word("charger_mode", "kind of charger: none, constant_power, ac or dc", |r| r.bus.charger_mode.as_str()),
    word("charge_state", "charger state: IDLE, CP, AC_CP, AC_CV, DC_CP, DC_CV, DONE (latched until unplug) or FAULT", |r| r.bus.charge_state.as_str()),
    num("e_drive_wh", "Wh", "DC traction energy so far", |r, _| r.energy.drive_wh),
    num("e_regen_wh", "Wh", "regen energy stored so far", |r, _| r.energy.regen_wh),
    num("e_hvac_wh", "Wh", "HVAC energy so far", |r, _| r.energy.hvac_wh),
    num("e_aux_wh", "Wh", "auxiliary energy so far", |r, _| r.energy.aux_wh),
    num("total_energy_wh", "Wh", "net energy from the battery so far (drive + aux + HVAC − regen − charge − unserved)", |r, _| r.energy.net_wh),
    // --- ours ---
    num("wheel_power_w", "W", "power at the wheels (negative while braking)", |r, _| r.bus.wheel_power_w),
    num("wheel_torque_nm", "N·m", "torque at the wheels (negative while braking)", |r, _| r.bus.wheel_torque_nm),
    num("f_aero_n", "N", "aerodynamic drag force", |r, _| r.bus.f_aero_n),
    num("f_roll_n", "N", "rolling resistance force", |r, _| r.bus.f_roll_n),
    num("f_grade_n", "N", "grade force (positive uphill)", |r, _| r.bus.f_grade_n),
    num("f_inertia_n", "N", "force to change speed, m·a (negative while slowing)", |r, _| r.bus.f_inertia_n),
    num("motor_torque_limit_nm", "N·m", "most torque the motor could give at this speed", |r, _| r.bus.motor_torque_limit_nm),
    num("motor_loss_w", "W", "power lost in the motor", |r, _| r.bus.motor_loss_w),
    num("traction_short_w", "W", "wheel traction asked but beyond the motor's envelope", |r, _| r.bus.traction_short_w),
    num("p_friction_brake_w", "W", "power taken by the friction brakes", |r, _| r.bus.p_friction_brake_w),
    num("q_hvac_w", "W", "heat the HVAC adds to the cabin (negative when cooling)", |r, _| r.bus.q_hvac_w),
    word("hvac_mode", "HVAC mode: off, cooling or heating", |r| r.bus.hvac_mode.as_str()),
    num("v_ocv_v", "V", "battery open-circuit voltage", |r, _| r.bus.v_ocv_v),
    num("p_batt_loss_w", "W", "power lost inside the battery", |r, _| r.bus.p_batt_loss_w),
    num("inverter_efficiency", "1", "inverter efficiency at this operating point, 0..1", |r, _| r.bus.inverter_efficiency),
];

/// The declared column called `name`.
pub fn column(name: &str) -> Option<&'static Column> {
    COLUMNS.iter().find(|c| c.name == name)
}

/// Where column `name` is in [`COLUMNS`]. In a constant, a name that is
/// not declared fails the build.
pub const fn index_of(name: &str) -> usize {
    let mut i = 0;
    while i < COLUMNS.len() {
        if same(COLUMNS[i].name.as_bytes(), name.as_bytes()) {
            return i;
        }
        i += 1;
    }
    panic!("no such column")
}

const fn same(a: &[u8], b: &[u8]) -> bool {
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_units_given() {
        for (i, c) in COLUMNS.iter().enumerate() {
            assert!(!c.unit.is_empty(), "{} has no unit", c.name);
            assert!(!c.about.is_empty(), "{} says nothing about itself", c.name);
            assert!(COLUMNS[..i].iter().all(|d| d.name != c.name), "{} is declared twice", c.name);
            assert!(!c.name.contains('.'), "{}: a dotted name is a model channel's", c.name);
        }
    }
}
