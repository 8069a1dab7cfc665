//! The vehicle file: hardware and model selection. Section and key names
//! are VEHRON 0.2.2's, plus the parameters the paper names as
//! configurable (inverter efficiency, regen blend factor β, regen path
//! efficiency and ceiling, thermal constants, ...). Defaults are VEHRON's
//! constants, so a VEHRON file gives VEHRON's numbers where VEHRON is
//! not defective.
//!
//! Every number has a physical range, not just a sign: the ceilings sit
//! well past any road vehicle (a 100 t truck, a 5 MW drive, a 2 kV pack,
//! 10 MWh) so no real vehicle is refused, while a typo or a hostile
//! `1e155` is refused at load instead of overflowing the run. Time
//! constants must also exceed the window their trend updates over; that
//! needs the testcase and is checked when the pair is planned (`pair.rs`).

use crate::choice::RegenPath;
use crate::choice::{BatteryKind, HvacKind, MotorKind, Powertrain, RoadLoadKind, TyreKind};
use crate::schema::{Check, ParamMap};
use crate::section;

section! {
    /// `vehicle:` — body and driveline.
    pub struct Body {
        name: String = required, Check::Name, "", "Vehicle name, shown in reports and plot titles";
        archetype: String = ("car"), Check::Label, "", "Free-text class, used in the case folder name";
        powertrain: Powertrain = (Powertrain::Bev), Check::OneOf(Powertrain::SPELLINGS), "", "Only battery-electric is supported";
        mass_kg: f64 = required, Check::Range(50.0, 100_000.0), "kg", "Kerb mass; 50 kg..100 t spans a light quadricycle to a heavy truck";
        payload_kg: f64 = (0.0), Check::Range(0.0, 100_000.0), "kg", "Fixed payload added to the kerb mass";
        frontal_area_m2: f64 = required, Check::PositiveUpTo(50.0), "m2", "Frontal area A; a double-deck bus is about 12 m2";
        drag_coefficient: f64 = required, Check::PositiveUpTo(5.0), "", "Aerodynamic drag coefficient Cd; a flat plate is about 2";
        wheel_radius_m: f64 = required, Check::Range(0.05, 3.0), "m", "Dynamic rolling radius of the driven wheels";
        primary_reduction_ratio: f64 = (1.0), Check::PositiveUpTo(100.0), "", "First reduction stage; the total ratio is primary × secondary";
        secondary_reduction_ratio: f64 = (1.0), Check::PositiveUpTo(100.0), "", "Second reduction stage";
        transmission_efficiency: f64 = (0.97), Check::Efficiency, "", "Reducer efficiency, applied on the traction path";
        drivetrain_efficiency: f64 = (0.95), Check::Efficiency, "", "Scales the logged throttle only (no energy effect, as in VEHRON)";
        rotating_mass_factor: f64 = (1.0), Check::Range(1.0, 3.0), "", "Equivalent-mass factor of the rotating parts: inertia force = factor × m × a (grade and rolling use m); 1 ignores wheel and rotor inertia";
    }
}

section! {
    /// `battery:` — the traction pack and its model.
    pub struct Battery {
        model: BatteryKind = (BatteryKind::Rint), Check::OneOf(BatteryKind::SPELLINGS), "", "Battery model: rint, ecm_2rc, or wasm (a WebAssembly component)";
        wasm_file: Option<String> = (None), Check::Path, "", "Path to the .wasm component when model is wasm";
        wasm_sha256: Option<String> = (None), Check::Sha256, "", "The sha256 the wasm_file must have (64 hex digits; paste the `wasm_sha256:` line `vehron model inspect FILE` prints); a file with another hash is refused at load";
        params: ParamMap = (Vec::new()), Check::Any, "", "Parameters passed to a wasm model (name: number or table); rint and ecm_2rc read the tables named under Table parameters";
        external_module_path: Option<String> = (None), Check::Path, "", "VEHRON's external slot; only a .wasm path is accepted here";
        external_class_name: Option<String> = (None), Check::Label, "", "VEHRON's external class name (unused for .wasm)";
        capacity_kwh: f64 = required, Check::PositiveUpTo(10_000.0), "kWh", "Energy from SoC 1 to 0 (∫ OCV dQ); sets capacity_ah by default";
        capacity_ah: f64 = derived, Check::PositiveUpTo(1e7), "A*h", "Charge from SoC 1 to 0, which SoC counts (default capacity_kwh / mean OCV over SoC 0..1: the nominal voltage for rint and wasm, (ocv_empty_v + ocv_full_v) / 2 for ecm_2rc, the mean of params.ocv_table_v at 25 °C when a native pack has one)";
        nominal_voltage_v: f64 = required, Check::Range(1.0, 2000.0), "V", "Nominal pack voltage; also the Rint open-circuit voltage";
        internal_resistance_ohm: f64 = required, Check::Range(1e-6, 10.0), "ohm", "Pack internal resistance (R0 of the ECM by default); resistances lie in 1 µohm..10 ohm";
        thermal_mass_kjk: f64 = derived, Check::PositiveUpTo(100_000.0), "kJ/K", "Pack heat capacity of thermal.battery_model: lumped (about 1 kJ/K per kg of pack; default 6.5 kJ/K per kWh of capacity_kwh, about 150 Wh/kg at pack level); the trend model uses thermal.battery_heat_gain_k_per_j instead (default there 25, VEHRON's, which has no effect)";
        max_charge_rate_c: f64 = (2.0), Check::PositiveUpTo(100.0), "1/h", "Charge current limit as a C-rate";
        max_discharge_rate_c: f64 = (4.0), Check::PositiveUpTo(100.0), "1/h", "Discharge current limit as a C-rate";
        soc_init: f64 = (1.0), Check::Fraction, "", "Initial state of charge; must lie in [soc_min, soc_max]";
        soc_min: f64 = (0.05), Check::Fraction, "", "Lowest usable state of charge";
        soc_max: f64 = (0.98), Check::Fraction, "", "Highest usable state of charge";
        r0_ohm: f64 = derived, Check::Range(1e-6, 10.0), "ohm", "ECM series resistance (default internal_resistance_ohm)";
        r1_ohm: f64 = derived, Check::Range(1e-6, 10.0), "ohm", "ECM first RC resistance (default 0.6 × R0)";
        c1_f: f64 = derived, Check::PositiveUpTo(1e7), "F", "ECM first RC capacitance (default 8000 F)";
        r2_ohm: f64 = derived, Check::Range(1e-6, 10.0), "ohm", "ECM second RC resistance (default 0.9 × R0)";
        c2_f: f64 = derived, Check::PositiveUpTo(1e7), "F", "ECM second RC capacitance (default 35000 F)";
        ocv_empty_v: f64 = derived, Check::Range(1.0, 2000.0), "V", "ECM OCV line at SoC 0 (default 0.90 × nominal); the tanh term puts the OCV at SoC 0 below it by ocv_shape_gain × (full − empty) × tanh 2";
        ocv_full_v: f64 = derived, Check::Range(1.0, 2000.0), "V", "ECM OCV line at SoC 1 (default 1.08 × nominal; the OCV at SoC 1 lies above it by the same tanh term); default AC CV target";
        ocv_shape_gain: f64 = derived, Check::Fraction, "", "ECM OCV tanh shape gain (default 0.08)";
        max_voltage_v: Option<f64> = (None), Check::Range(1.0, 2000.0), "V", "Highest terminal voltage of a native pack: the charge current falls so the terminal voltage stays at or below it (default max_cell_voltage_v × cells_in_series; none: no voltage limit)";
        min_voltage_v: Option<f64> = (None), Check::Range(1.0, 2000.0), "V", "Lowest terminal voltage of a native pack: the discharge current falls so the terminal voltage stays at or above it (default min_cell_voltage_v × cells_in_series; none: no voltage limit)";
        cells_in_series: Option<u32> = (None), Check::Count(1, 2000), "", "Cells in series, to state the voltage window per cell";
        max_cell_voltage_v: Option<f64> = (None), Check::Range(0.1, 10.0), "V", "Highest cell voltage; needs cells_in_series (sets max_voltage_v)";
        min_cell_voltage_v: Option<f64> = (None), Check::Range(0.1, 10.0), "V", "Lowest cell voltage; needs cells_in_series (sets min_voltage_v)";
    }
}

section! {
    /// `motor:` — traction motor envelope, efficiency, inverter and regen path.
    pub struct Motor {
        model: MotorKind = (MotorKind::Analytical), Check::OneOf(MotorKind::SPELLINGS), "", "analytical, efficiency_map (bilinear lookup in map_file), or wasm (a WebAssembly component)";
        wasm_file: Option<String> = (None), Check::Path, "", "Path to the .wasm component when model is wasm";
        wasm_sha256: Option<String> = (None), Check::Sha256, "", "The sha256 the wasm_file must have (64 hex digits; paste the `wasm_sha256:` line `vehron model inspect FILE` prints); a file with another hash is refused at load";
        params: ParamMap = (Vec::new()), Check::Any, "", "Parameters passed to a wasm model (name: number or table)";
        map_file: Option<String> = (None), Check::Path, "", "Efficiency map CSV: speed_rpm,torque_nm,efficiency on a full grid";
        peak_power_kw: f64 = required, Check::PositiveUpTo(5000.0), "kW", "Peak motoring power P_pk";
        peak_torque_nm: f64 = required, Check::PositiveUpTo(100_000.0), "N*m", "Peak motoring torque T_pk";
        max_speed_rpm: f64 = required, Check::PositiveUpTo(100_000.0), "rpm", "Maximum motor speed";
        base_efficiency: f64 = (0.93), Check::Efficiency, "", "eta_base of the analytical efficiency model";
        base_speed_rpm: f64 = derived, Check::PositiveUpTo(100_000.0), "rpm", "Corner speed; default P_pk/T_pk clipped to max speed";
        max_regen_power_kw: f64 = derived, Check::PositiveUpTo(5000.0), "kW", "Regen power ceiling P_regen,max (default 0.45 × peak power)";
        max_regen_torque_nm: f64 = derived, Check::PositiveUpTo(100_000.0), "N*m", "Generating torque limit (default peak torque)";
        regen_efficiency: f64 = derived, Check::Efficiency, "", "Regen path efficiency eta_regen (default 0.7); when given, also the default of generating_efficiency";
        generating_efficiency: Option<f64> = (None), Check::Efficiency, "", "Motor efficiency while generating, replacing the efficiency formula or map (default regen_efficiency when that is given; null: the formula or map)";
        regen_blend_factor: f64 = (1.0), Check::Fraction, "", "beta: share of braking opportunity routed to regen";
        regen_min_speed_ms: f64 = (0.5), Check::Range(0.0, 100.0), "m/s", "Regen is suppressed below this speed";
        min_efficiency: f64 = (0.70), Check::Efficiency, "", "Lower clip of motor efficiency";
        max_efficiency: f64 = (0.98), Check::Efficiency, "", "Upper clip of motor efficiency";
        inverter_efficiency: f64 = (0.97), Check::Efficiency, "", "Inverter efficiency on the traction path";
        continuous_power_kw: Option<f64> = (None), Check::PositiveUpTo(5000.0), "kW", "Continuous motoring power P_c, at most peak_power_kw; when given, the motoring envelope falls linearly from peak to continuous as the motor temperature rises from derate_start_c to derate_end_c (native motors; null: no derating)";
        continuous_torque_nm: Option<f64> = (None), Check::PositiveUpTo(100_000.0), "N*m", "Continuous motoring torque T_c, at most peak_torque_nm; needs continuous_power_kw (default peak_torque_nm × continuous/peak power, keeping the corner speed)";
        derate_start_c: f64 = (120.0), Check::Range(-60.0, 400.0), "degC", "Motor temperature where derating starts (the envelope is the peak one below it); used with continuous_power_kw";
        derate_end_c: f64 = (160.0), Check::Range(-60.0, 400.0), "degC", "Motor temperature where the envelope reaches the continuous one; must exceed derate_start_c";
        regen_path: RegenPath = (RegenPath::SingleFactor), Check::OneOf(RegenPath::SPELLINGS), "", "single_factor: VEHRON's regen, beta x braking (capped at max_regen_power_kw) x regen_efficiency, the whole path loss heating the motor; components: beta x braking through the reducer (transmission_efficiency), the motor generating within max_regen_torque_nm and peak power (its formula or map, or generating_efficiency) and the inverter, each loss booked and heating where it occurs, DC regen capped at max_regen_power_kw; friction takes the rest";
    }
}

section! {
    /// `tyre:` — rolling resistance.
    pub struct Tyre {
        model: TyreKind = (TyreKind::RollingResistance), Check::OneOf(TyreKind::SPELLINGS), "", "Rolling-resistance model (the only one)";
        rolling_resistance_coeff: f64 = (0.010), Check::PositiveUpTo(0.5), "", "Crr; rolling force is m g Crr cos(theta) (1 + k v), k = rolling_speed_coeff_s_per_m";
        rolling_speed_coeff_s_per_m: f64 = (0.01), Check::Range(0.0, 1.0), "s/m", "k of the rolling speed factor (1 + k v), v in m/s; 0.01 is the paper's, 0 makes rolling force independent of speed";
        tyre_size: String = (""), Check::Label, "", "Informational tyre size";
    }
}

section! {
    /// `road_load:` — how aero and rolling forces are computed (grade and inertia always follow the vehicle's mass).
    pub struct RoadLoad {
        model: RoadLoadKind = (RoadLoadKind::SteadyState), Check::OneOf(RoadLoadKind::SPELLINGS), "", "steady_state (Cd A from vehicle:, Crr from tyre:) or coastdown (F = f0 + f1 v + f2 v², v in km/h, replacing aero and rolling; books f2 v² as aero and f0 + f1 v as rolling)";
        f0_n: Option<f64> = (None), Check::Range(0.0, 100_000.0), "N", "Coastdown constant term f0 (WLTP/EPA target road load); required with coastdown, refused with steady_state; charged only while moving, not scaled by the grade's cosine";
        f1_n_per_kmh: Option<f64> = (None), Check::Range(-1000.0, 1000.0), "N/(km/h)", "Coastdown linear term f1, v in km/h; required with coastdown";
        f2_n_per_kmh2: Option<f64> = (None), Check::Range(0.0, 100.0), "N/(km/h)2", "Coastdown quadratic term f2, v in km/h; wind acts on this term only (relative airspeed); required with coastdown";
    }
}

section! {
    /// `hvac:` — lumped cabin and its heating/cooling system.
    pub struct Hvac {
        model: HvacKind = (HvacKind::CabinLoad), Check::OneOf(HvacKind::SPELLINGS), "", "cabin_load (native, fixed COPs), heat_pump (native, COPs that follow the ambient temperature), or wasm";
        wasm_file: Option<String> = (None), Check::Path, "", "Path to the .wasm component when model is wasm";
        wasm_sha256: Option<String> = (None), Check::Sha256, "", "The sha256 the wasm_file must have (64 hex digits; paste the `wasm_sha256:` line `vehron model inspect FILE` prints); a file with another hash is refused at load";
        params: ParamMap = (Vec::new()), Check::Any, "", "Parameters passed to a wasm model (name: number or table)";
        external_module_path: Option<String> = (None), Check::Path, "", "VEHRON's external slot; only a .wasm path is accepted here";
        external_class_name: Option<String> = (None), Check::Label, "", "VEHRON's external class name (unused for .wasm)";
        rated_power_kw: f64 = (4.0), Check::PositiveUpTo(100.0), "kW", "Thermal power limit of heating and cooling";
        cabin_volume_m3: f64 = (2.8), Check::PositiveUpTo(200.0), "m3", "Cabin air volume";
        cop_cooling: f64 = (2.5), Check::Range(0.1, 10.0), "", "Cooling coefficient of performance";
        cop_heating: f64 = (2.0), Check::Range(0.1, 10.0), "", "Heating coefficient of performance";
        cabin_setpoint_c: f64 = (22.0), Check::Range(-40.0, 60.0), "degC", "Cabin set-point";
        interior_thermal_mass_kjk: f64 = (75.0), Check::PositiveUpTo(10_000.0), "kJ/K", "Heat capacity of the interior besides the air";
        body_ua_wk: f64 = (120.0), Check::PositiveUpTo(10_000.0), "W/K", "Body conductance at standstill";
        speed_ua_per_ms_wk: f64 = (3.0), Check::Range(0.0, 1000.0), "W/K per m/s", "Increase of conductance with speed";
        glazed_area_m2: f64 = (2.2), Check::PositiveUpTo(100.0), "m2", "Glazed area for solar gain";
        solar_transmittance: f64 = (0.55), Check::Efficiency, "", "Effective solar transmittance of the glazing";
        fresh_air_ach: f64 = (8.0), Check::PositiveUpTo(500.0), "1/h", "Fresh-air changes per hour";
        occupant_sensible_w: f64 = (75.0), Check::PositiveUpTo(500.0), "W", "Sensible heat per occupant";
        control_tau_s: f64 = (240.0), Check::Range(1.0, 86_400.0), "s", "Time constant of the cabin control law; must also exceed the HVAC window (dt_s × hvac divisor)";
        deadband_k: f64 = (0.25), Check::Range(0.0, 20.0), "K", "Heating is allowed up to set-point + band and cooling down to set-point − band, so both act inside the band and the cabin settles on the set-point";
        cop_heating_at_7c: f64 = (3.0), Check::Range(1.0, 10.0), "", "heat_pump: heating COP at 7 °C ambient (the EN 14511 A7 rating point)";
        cop_heating_slope_per_k: f64 = (0.07), Check::Range(0.0, 1.0), "1/K", "heat_pump: heating COP lost per kelvin the ambient is below 7 °C (gained above it)";
        cop_cooling_at_35c: f64 = (2.5), Check::Range(0.1, 10.0), "", "heat_pump: cooling COP at 35 °C ambient";
        cop_cooling_slope_per_k: f64 = (0.05), Check::Range(0.0, 1.0), "1/K", "heat_pump: cooling COP lost per kelvin the ambient is above 35 °C (gained below it)";
        cop_min: f64 = (1.0), Check::Range(0.1, 10.0), "", "heat_pump: floor of both COP lines; a heating floor below 1 is worse than the resistive heater";
        resistive_below_c: f64 = (-20.0), Check::Range(-80.0, 60.0), "degC", "heat_pump: below this ambient the heat pump is off and a resistive heater (COP 1) heats instead";
    }
}

section! {
    /// `charging:` — the vehicle's charger capability.
    pub struct Charging {
        ac_power_limit_kw: f64 = (7.2), Check::Range(0.0, 500.0), "kW", "On-board AC charger input power limit";
        dc_power_limit_kw: f64 = (80.0), Check::Range(0.0, 5000.0), "kW", "DC fast-charging power limit at the vehicle inlet (testcase charging.mode: dc)";
        charge_efficiency_ac: f64 = (0.95), Check::Efficiency, "", "AC charger efficiency (grid to battery); also the recharge path of kwh_per_100km_wall";
        charge_efficiency_dc: f64 = (0.95), Check::Efficiency, "", "DC charging efficiency (grid to battery, station included)";
        target_voltage_v: f64 = derived, Check::Range(1.0, 2000.0), "V", "CV voltage; must reach the target SoC (OCV there + charge_resistance_ohm × termination_current_a). Default: that sum at soc_max for ecm_2rc; for rint (flat OCV) the IR rise at the pack charge limit above nominal, so it charges CC to the target (a given battery.ocv_full_v instead); 1.05 × nominal for wasm";
        termination_current_a: f64 = (5.0), Check::Range(0.0, 10_000.0), "A", "CV phase ends at this current (DONE, latched until unplug)";
        max_charge_current_a: Option<f64> = (None), Check::PositiveUpTo(10_000.0), "A", "Charger current limit";
        temp_min_charge_c: Option<f64> = (None), Check::Range(-60.0, 100.0), "degC", "No charging below this battery temperature";
        temp_max_charge_c: Option<f64> = (None), Check::Range(-60.0, 100.0), "degC", "No charging above this battery temperature";
        cv_enabled: bool = (true), Check::Any, "", "Switch to constant voltage at the target voltage";
        charge_resistance_ohm: f64 = derived, Check::Range(1e-6, 10.0), "ohm", "R_chg of the CV taper (default battery internal resistance)";
        dc_soc_taper_start: f64 = (0.8), Check::Fraction, "", "DC power starts to taper linearly at this SoC";
        dc_min_taper_fraction: f64 = (0.15), Check::Fraction, "", "Share of the DC power limit left at SoC 1 (end of the linear taper)";
        dc_curve_file: Option<String> = (None), Check::Path, "", "DC charging curve CSV soc,power_kw (inlet power by SoC, linear between rows); replaces dc_power_limit_kw and its taper";
    }
}

section! {
    /// `aux_loads:` — constant low-voltage loads, drawn from the HV bus.
    pub struct AuxLoads {
        headlights_w: f64 = (80.0), Check::Range(0.0, 50_000.0), "W", "Headlights";
        adas_w: f64 = (150.0), Check::Range(0.0, 50_000.0), "W", "Driver assistance";
        infotainment_w: f64 = (60.0), Check::Range(0.0, 50_000.0), "W", "Infotainment";
        power_steering_w: f64 = (100.0), Check::Range(0.0, 50_000.0), "W", "Electric power steering";
        other_w: f64 = (0.0), Check::Range(0.0, 50_000.0), "W", "Any other constant load";
    }
}

section! {
    /// `thermal:` — constants of the battery, motor and coolant trends.
    pub struct Thermal {
        battery_tau_s: f64 = (600.0), Check::PositiveUpTo(1e6), "s", "Battery relaxation time constant to ambient; must also exceed the thermal window (dt_s × thermal divisor)";
        motor_tau_s: f64 = (450.0), Check::PositiveUpTo(1e6), "s", "Motor relaxation time constant to ambient; must also exceed the thermal window";
        coolant_tau_s: f64 = (900.0), Check::PositiveUpTo(1e6), "s", "Coolant relaxation toward the battery/motor mean; must also exceed the coolant window (dt_s × coolant divisor)";
        battery_loss_w_per_a: f64 = (3.0), Check::Range(0.0, 100.0), "W/A", "Battery heat source per ampere (Q = k |I|)";
        battery_heat_gain_k_per_j: f64 = (2.0e-5), Check::Range(0.0, 0.01), "K/J", "Battery temperature rise per joule of heat; 0.01 K/J is a heat capacity of only 100 J/K";
        motor_heat_gain_k_per_j: f64 = (1.0e-5), Check::Range(0.0, 0.01), "K/J", "Motor temperature rise per joule of loss";
        battery_model: BatteryThermalKind = (BatteryThermalKind::Trend), Check::OneOf(BatteryThermalKind::SPELLINGS), "", "Pack temperature: trend (battery_tau_s, battery_loss_w_per_a, battery_heat_gain_k_per_j) or lumped (heat capacity battery.thermal_mass_kjk, warmed by the battery model's stated loss, exchanging heat with coolant and ambient; integrated exactly per window)";
        battery_coolant_ua_w_per_k: f64 = (100.0), Check::Range(0.0, 100_000.0), "W/K", "Lumped pack: thermal conductance to the coolant";
        battery_ambient_ua_w_per_k: f64 = (0.0), Check::Range(0.0, 100_000.0), "W/K", "Lumped pack: thermal conductance to ambient air";
        battery_heater_w: f64 = (0.0), Check::Range(0.0, 100_000.0), "W", "Lumped pack: electric heater, on for a thermal window that opens below battery_heat_below_c; drawn from the HV bus (energy term battery_conditioning)";
        battery_cooler_w: f64 = (0.0), Check::Range(0.0, 100_000.0), "W", "Lumped pack: heat the cooler removes, on for a thermal window that opens above battery_cool_above_c; draws battery_cooler_w / battery_cooler_cop from the HV bus";
        battery_cooler_cop: f64 = (2.5), Check::Range(0.1, 10.0), "", "Lumped pack: cooler coefficient of performance";
        battery_heat_below_c: f64 = (10.0), Check::Range(-60.0, 100.0), "degC", "Lumped pack: the heater runs below this pack temperature";
        battery_cool_above_c: f64 = (35.0), Check::Range(-60.0, 100.0), "degC", "Lumped pack: the cooler runs above this pack temperature";
    }
}

crate::choice! {
    /// `thermal.battery_model`: how the pack temperature evolves.
    pub enum BatteryThermalKind { Trend = "trend", Lumped = "lumped" }
}

/// Keys VEHRON files carry that have no effect here, with the reason.
pub const HVAC_INERT: &[(&str, &str)] = &[
    ("cabin_heat_capacity_kjpk", "VEHRON ignores it too; the cabin heat capacity is interior_thermal_mass_kjk"),
    ("air_exchange_ach", "VEHRON ignores it too; ventilation is fresh_air_ach"),
    ("hvac_cop", "VEHRON ignores it too; use cop_cooling and cop_heating"),
    ("setpoint_c", "VEHRON ignores it too; the set-point is cabin_setpoint_c"),
];
pub const THERMAL_INERT: &[(&str, &str)] = &[("battery_cooling_kw", "active battery cooling is not modelled"), ("battery_heating_kw", "active battery heating is not modelled")];
pub const REGEN_INERT: &[(&str, &str)] = &[
    ("model", "regen is always the blended model; its parameters live under motor:"),
    ("max_regen_torque_nm", "VEHRON ignores it too; the generating torque limit is motor.max_regen_torque_nm"),
    ("front_bias", "a longitudinal model has no axle split"),
    ("rear_bias", "a longitudinal model has no axle split"),
];
pub const SECTION_INERT: &[(&str, &str)] = &[
    ("regen", "regen parameters live under motor: (regen_blend_factor, regen_efficiency, max_regen_power_kw)"),
    ("controls", "traction control and ABS are not modelled in prescribed-speed runs"),
    ("metadata", "kept for people; the case package copies the file verbatim"),
    ("driver", "the speed trace is prescribed; there is no driver model"),
];
/// Declared fields that carry no effect when present.
pub const BATTERY_INERT_FIELDS: &[(&str, &str)] = &[("thermal_mass_kjk", "the battery thermal trend uses thermal.battery_heat_gain_k_per_j")];
pub const CHARGING_INERT_FIELDS: &[(&str, &str)] = &[];
