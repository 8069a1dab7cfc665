//! Every number a vehicle or testcase declares has a physical ceiling, not
//! just a sign, and the ceilings are enforced with the usual located
//! message. (A 1e155 m/s wind once passed validation and hung plotting.)

use serde_json::Value as Json;
use std::path::Path;
use vehron_config::schema::{compact, Check, FieldSpec};
use vehron_config::*;

fn numeric_fields() -> Vec<(&'static str, FieldSpec)> {
    let sections = vehron_config::json_schema::VEHICLE_FILE
        .iter()
        .map(|s| (s.name, s))
        .chain(vehron_config::json_schema::TESTCASE_FILE.iter().map(|s| (if s.name == "charging" { "charging (testcase)" } else { s.name }, s)));
    let sections: Vec<(&str, Vec<FieldSpec>)> = sections.map(|(name, s)| (name, (s.fields)())).collect();
    let is_number = |t: &Json| t.to_string().contains("number") || t.to_string().contains("integer");
    sections.into_iter().flat_map(|(s, fields)| fields.into_iter().filter(|f| is_number(&f.schema_type)).map(move |f| (s, f))).collect()
}

#[test]
fn every_numeric_field_has_an_upper_bound() {
    let fields = numeric_fields();
    assert!(fields.len() > 80, "{}", fields.len());
    for (section, f) in fields {
        let bounded = matches!(f.check, Check::Fraction | Check::Efficiency | Check::Range(..) | Check::PositiveUpTo(_) | Check::Count(..));
        assert!(bounded, "{section}.{} is only checked with {:?}", f.name, f.check);
        // And the default lies inside its own range.
        if let Some(Json::Number(n)) = &f.default {
            let x = n.as_f64().unwrap();
            let ok = match f.check {
                Check::Range(lo, hi) => (lo..=hi).contains(&x),
                Check::PositiveUpTo(hi) => x > 0.0 && x <= hi,
                Check::Count(lo, hi) => (f64::from(lo)..=f64::from(hi)).contains(&x),
                Check::Fraction => (0.0..=1.0).contains(&x),
                Check::Efficiency => x > 0.0 && x <= 1.0,
                _ => true,
            };
            assert!(ok, "{section}.{} default {x} is outside {}", f.name, f.check.describe());
        }
    }
}

const CAR: &str = "vehicle:\n  name: c\n  mass_kg: 1500\n  frontal_area_m2: 2.2\n  drag_coefficient: 0.3\n  wheel_radius_m: 0.3\nbattery:\n  capacity_kwh: 50\n  nominal_voltage_v: 400\n  internal_resistance_ohm: 0.1\nmotor:\n  peak_power_kw: 100\n  peak_torque_nm: 250\n  max_speed_rpm: 12000\n";

fn vehicle_error(from: &str, to: &str) -> String {
    assert!(CAR.contains(from), "{from}");
    let text = CAR.replace(from, to);
    parse_vehicle(text.as_bytes(), "car.yaml", Path::new(""), &Filesystem { packaged: None }).unwrap_err().to_string()
}

fn testcase_error(extra: &str) -> String {
    let text = format!("testcase:\n  name: t\nroute:\n  mode: parametric\n  distance_km: 1\n  target_speed_kmh: 50\n{extra}");
    parse_testcase(text.as_bytes(), "t.yaml", Path::new(""), &Filesystem { packaged: None }).unwrap_err().to_string()
}

#[test]
fn values_past_a_ceiling_are_refused_with_the_range() {
    assert!(vehicle_error("mass_kg: 1500", "mass_kg: 1e155").contains("car.yaml:3:12: vehicle.mass_kg: expected a number in 50..=100000, found 1e155"));
    assert!(vehicle_error("drag_coefficient: 0.3", "drag_coefficient: 30").contains("vehicle.drag_coefficient: expected a number in (0, 5], found 30"));
    assert!(vehicle_error("nominal_voltage_v: 400", "nominal_voltage_v: 20000").contains("battery.nominal_voltage_v: expected a number in 1..=2000, found 20000"));
    assert!(vehicle_error("max_speed_rpm: 12000", "max_speed_rpm: 1e6").contains("motor.max_speed_rpm: expected a number in (0, 100000], found 1e6"));
    let e = testcase_error("environment:\n  wind_speed_ms: 61\n  solar_irradiance_wm2: 2000\n  ambient_temp_c: 80\n");
    assert!(e.contains("t.yaml:8:18: environment.wind_speed_ms: expected a number in 0..=60, found 61"), "{e}");
    assert!(e.contains("environment.solar_irradiance_wm2: expected a number in 0..=1500, found 2000"), "{e}");
    assert!(e.contains("environment.ambient_temp_c: expected a number in -60..=70, found 80"), "{e}");
    let e = testcase_error("simulation:\n  rate_divisors:\n    thermal: 4294967296\n    hvac: 1000001\n");
    assert!(e.contains("simulation.rate_divisors.thermal: expected a whole number in 1..=1000000, found 4294967296"), "{e}");
    assert!(e.contains("simulation.rate_divisors.hvac: expected a whole number in 1..=1000000, found 1000001"), "{e}");
}

#[test]
fn values_at_the_ceilings_load() {
    let text = CAR.replace("mass_kg: 1500", "mass_kg: 100000").replace("nominal_voltage_v: 400", "nominal_voltage_v: 2000");
    parse_vehicle(text.as_bytes(), "car.yaml", Path::new(""), &Filesystem { packaged: None }).unwrap();
    let text = "testcase:\n  name: t\nroute:\n  mode: parametric\n  distance_km: 1\n  target_speed_kmh: 50\nenvironment:\n  wind_speed_ms: 60\nsimulation:\n  rate_divisors:\n    coolant: 1000000\n";
    parse_testcase(text.as_bytes(), "t.yaml", Path::new(""), &Filesystem { packaged: None }).unwrap();
}

#[test]
fn numbers_in_messages_are_short_and_read_back_exactly() {
    for x in [0.0, 1.5, -60.0, 1e-4, 123456.5, 1e155, -1.4e277, 1e-300, 4294967296.0, f64::MAX, 0.1 + 0.2] {
        let s = compact(x);
        assert!(s.len() <= 24, "{s}");
        assert_eq!(s.parse::<f64>().unwrap(), x, "{s}");
    }
    assert_eq!(compact(1e155), "1e155");
    assert_eq!(compact(250.0), "250");
    assert_eq!(compact(f64::NAN), "NaN");
}
