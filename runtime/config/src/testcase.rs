//! The testcase file: route, environment, payload and run settings.

use crate::choice::{ChargingMode, RouteMode};
use crate::schema::Check;
use crate::section;

section! {
    /// `testcase:` — identity.
    pub struct Identity {
        name: String = required, Check::Name, "", "Testcase name, shown in reports and folder names";
        description: String = (""), Check::Text, "", "Free text copied into the case README";
    }
}

section! {
    /// `environment:` — ambient conditions.
    pub struct Environment {
        ambient_temp_c: f64 = (25.0), Check::Range(-60.0, 70.0), "degC", "Ambient air temperature";
        wind_speed_ms: f64 = (0.0), Check::Range(0.0, 60.0), "m/s", "Wind speed; 60 m/s is past the strongest gusts measured at road level";
        wind_angle_deg: f64 = (0.0), Check::Range(-360.0, 360.0), "deg", "Direction the wind blows from, relative to the heading: 0 = headwind, 180 = tailwind";
        solar_irradiance_wm2: f64 = (0.0), Check::Range(0.0, 1500.0), "W/m2", "Solar irradiance on the glazing; the solar constant above the atmosphere is 1361 W/m2";
        air_density_kg_m3: f64 = derived, Check::Range(0.3, 2.0), "kg/m3", "Air density of the aero force (default 1.225, ISA sea level; from pressure_kpa when that is given); 0.3..2 spans 10 km altitude to -60 degC at sea level";
        pressure_kpa: Option<f64> = (None), Check::Range(30.0, 120.0), "kPa", "Ambient pressure: sets air_density_kg_m3 = p / (287.05 J/(kg K) × T_ambient) (give one of the two)";
    }
}

section! {
    /// `route:` — what the vehicle drives.
    pub struct Route {
        mode: RouteMode = (RouteMode::Parametric), Check::OneOf(RouteMode::SPELLINGS), "", "parametric (constant speed) or drive_cycle (speed trace CSV)";
        distance_km: Option<f64> = (None), Check::PositiveUpTo(100_000.0), "km", "Stop when this distance is reached (drive cycles repeat until then); required for parametric";
        grade_pct: f64 = (0.0), Check::Range(-50.0, 50.0), "%", "Constant road grade (a cycle's grade or elevation column replaces it)";
        target_speed_kmh: f64 = (0.0), Check::Range(0.0, 400.0), "km/h", "Constant speed of a parametric route";
        drive_cycle_file: Option<String> = (None), Check::Path, "", "Speed trace CSV (time_s,speed_kmh[,grade_pct|elevation_m]); a packaged cycle name also works";
        repeat: Option<u32> = (None), Check::Count(1, 100_000), "", "Run the cycle this many times (when no distance_km is given; default 1)";
        range_test: bool = (false), Check::Any, "", "Repeat the cycle until soc_min and report the range";
    }
}

section! {
    /// `payload:` — people and cargo.
    pub struct Payload {
        passengers: u32 = (0u32), Check::Count(0, 100), "", "Occupants: add mass and sensible heat (100 fills a bus)";
        passenger_mass_kg: f64 = (75.0), Check::Range(0.0, 500.0), "kg", "Mass per passenger";
        cargo_kg: f64 = (0.0), Check::Range(0.0, 100_000.0), "kg", "Cargo mass";
    }
}

section! {
    /// `simulation:` — the clock and the run's limits.
    pub struct Simulation {
        dt_s: f64 = (0.1), Check::Range(1e-4, 10.0), "s", "Master time step";
        max_duration_s: f64 = derived, Check::PositiveUpTo(1e7), "s", "Stop after this simulated time (default 3600 s; 720000 s for a range test)";
        stop_on_soc_min: bool = (true), Check::Any, "", "Stop when the battery reaches soc_min";
        external_charging_power_kw: f64 = (0.0), Check::Range(0.0, 5000.0), "kW", "Legacy constant-power charging (battery side)";
        external_charging_start_s: f64 = (0.0), Check::Range(0.0, 1e7), "s", "Start of the constant-power charging window";
        external_charging_end_s: f64 = (0.0), Check::Range(0.0, 1e7), "s", "End of the constant-power charging window";
    }
}

section! {
    /// `simulation.rate_divisors:` — how many master steps between module steps.
    pub struct RateDivisors {
        battery: u32 = (5u32), Check::Count(1, 1_000_000), "", "Battery electrical model (every rate divisor is at most 1e6 master steps)";
        hvac: u32 = (20u32), Check::Count(1, 1_000_000), "", "Cabin HVAC";
        aux: u32 = (10u32), Check::Count(1, 1_000_000), "", "Auxiliary loads";
        thermal: u32 = (20u32), Check::Count(1, 1_000_000), "", "Battery and motor thermal trends";
        coolant: u32 = (100u32), Check::Count(1, 1_000_000), "", "Coolant loop";
        motor: u32 = (1u32), Check::Count(1, 1_000_000), "", "Traction motor slot; must be 1 (the motor answers every master step's torque request)";
    }
}

section! {
    /// `charging:` — whether and when the vehicle is plugged in.
    pub struct ChargingUse {
        enabled: bool = (false), Check::Any, "", "Plug in during the window";
        mode: ChargingMode = (ChargingMode::None), Check::OneOf(ChargingMode::SPELLINGS), "", "none, ac (the vehicle's on-board charger) or dc (fast charging at charging.dc_power_limit_kw with its SoC taper)";
        start_s: f64 = (0.0), Check::Range(0.0, 1e7), "s", "Plug-in time";
        end_s: f64 = (0.0), Check::Range(0.0, 1e7), "s", "Unplug time";
        target_soc: Option<f64> = (None), Check::Fraction, "", "Stop charging at this SoC (default min(soc_max, 0.8))";
    }
}

pub const OUTPUTS_INERT: &[(&str, &str)] = &[("outputs", "the case package always holds the summary, time series, plots and report")];
