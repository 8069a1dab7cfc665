//! Host tests of the motor (`cargo test -p rust-motor`): the envelope, the
//! native check values, the map, the energy balance and the parameter checks.

use crate::model::{EfficiencyMap, Motor};
use crate::params::{MotorSetup, Value, resolve};

const RPM_TO_RAD_PER_S: f64 = std::f64::consts::PI / 30.0;

fn setup() -> MotorSetup {
    MotorSetup {
        peak_power_w: 160e3,
        peak_torque_nm: 320.0,
        max_speed_rad_per_s: 14_000.0 * RPM_TO_RAD_PER_S,
        base_speed_rad_per_s: 500.0,
        max_regen_power_w: 160e3,
        max_regen_torque_nm: 320.0,
        inverter_efficiency: 0.97,
        ambient_temp_k: 298.15,
        dt_s: 0.1,
    }
}

fn sedan() -> Motor {
    resolve(&setup(), vec![]).unwrap()
}

fn map_value(speeds: &[f64], torques: &[f64], f: impl Fn(f64, f64) -> f64) -> Value {
    Value::Table {
        axes: vec![
            ("speed".into(), "rad/s".into(), speeds.to_vec()),
            ("torque".into(), "N*m".into(), torques.to_vec()),
        ],
        values: speeds.iter().flat_map(|s| torques.iter().map(|t| f(*s, *t)).collect::<Vec<_>>()).collect(),
    }
}

#[test]
fn envelope_corners() {
    let m = sedan();
    assert_eq!(m.torque_limit_nm(100.0, false), 320.0);
    assert_eq!(m.torque_limit_nm(500.0, false), 320.0);
    assert_eq!(m.torque_limit_nm(1000.0, false), 160.0);
    let out = m.step(400.0, 1000.0);
    assert_eq!(out.torque_nm, 160.0);
    assert_eq!((out.max_motoring_torque_nm, out.max_generating_torque_nm), (160.0, 160.0));
    assert!((out.unmet_shaft_power_w - 240.0 * 1000.0).abs() < 1e-9);
    assert_eq!(m.step(-400.0, 100.0).torque_nm, -320.0);
    // Beyond max speed the shaft is held at max speed.
    let fast = m.step(10.0, 2000.0);
    assert_eq!(fast.shaft_power_w, 10.0 * m.max_speed_rad_per_s);
}

#[test]
fn separate_generating_limits() {
    let s = MotorSetup { max_regen_power_w: 60e3, max_regen_torque_nm: 250.0, ..setup() };
    let m = resolve(&s, vec![]).unwrap();
    let out = m.step(-400.0, 400.0);
    assert_eq!(out.torque_nm, -250.0);
    assert_eq!(out.max_generating_torque_nm, 250.0);
    assert_eq!(out.max_motoring_torque_nm, 320.0);
    assert_eq!(m.step(-400.0, 1000.0).torque_nm, -60.0);
}

#[test]
fn native_sedan_check_values() {
    // The native motor's test point: VEHRON 0.2.2 sedan at 100 km/h,
    // T = 17.046 N·m, ω = 864.32 rad/s, η = 0.85551, DC 17 754.45 W.
    let out = sedan().step(17.04628, 864.31962);
    assert!((out.efficiency - 0.85551).abs() < 5e-6, "{}", out.efficiency);
    assert!((out.dc_power_w - 17_754.45).abs() < 0.05, "{}", out.dc_power_w);
}

#[test]
fn energy_balances_in_both_quadrants() {
    let m = resolve(&setup(), vec![("regen_efficiency".into(), Value::Scalar(0.854))]).unwrap();
    for (t, w) in [(200.0, 300.0), (50.0, 1200.0), (-150.0, 600.0), (-10.0, 50.0), (0.0, 100.0), (100.0, 0.0)] {
        let o = m.step(t, w);
        let balance = o.dc_power_w - o.shaft_power_w - o.motor_loss_w - o.inverter_loss_w;
        assert!(balance.abs() < 1e-9, "({t}, {w}): {balance}");
        assert!(o.motor_loss_w >= 0.0 && o.inverter_loss_w >= 0.0, "({t}, {w})");
        assert_eq!(o.dc_power_w < 0.0, o.shaft_power_w < 0.0, "({t}, {w})");
    }
    let regen = m.step(-150.0, 600.0);
    assert_eq!(regen.efficiency, 0.854);
    assert_eq!(regen.dc_power_w, -(150.0 * 600.0 * 0.854 * 0.97));
    assert!((regen.inverter_loss_w - 150.0 * 600.0 * 0.854 * 0.03).abs() < 1e-9);
}

#[test]
fn a_bilinear_map_is_exact_on_planes_clamps_and_replaces_the_formula() {
    // e = 0.7 + 1e-4·ω + 2e-4·T is bilinear, so interpolation is exact.
    let f = |s: f64, t: f64| 0.7 + 1e-4 * s + 2e-4 * t;
    let map = map_value(&[0.0, 100.0, 300.0], &[0.0, 50.0, 200.0], f);
    let m = resolve(&setup(), vec![("efficiency_map".into(), map), ("max_efficiency".into(), Value::Scalar(1.0))]).unwrap();
    let lookup = |w, t| m.map.as_ref().unwrap().lookup(w, t);
    assert!((lookup(150.0, 120.0) - f(150.0, 120.0)).abs() < 1e-12);
    assert!((lookup(150.0, -120.0) - f(150.0, 120.0)).abs() < 1e-12, "by magnitude");
    assert!((lookup(1000.0, 1000.0) - f(300.0, 200.0)).abs() < 1e-12);
    assert_eq!(m.step(120.0, 150.0).efficiency, lookup(150.0, 120.0));
    // A map with negative torques is looked up signed.
    let signed = EfficiencyMap::new(vec![0.0, 100.0], vec![-100.0, 100.0], vec![0.8, 0.9, 0.8, 0.9]).unwrap();
    assert!((signed.lookup(50.0, -100.0) - 0.8).abs() < 1e-12);
    // The clip applies to the map as to the formula.
    let low = resolve(&setup(), vec![("efficiency_map".into(), map_value(&[0.0, 1.0], &[0.0, 1.0], |_, _| 0.5))]).unwrap();
    assert_eq!(low.step(10.0, 10.0).efficiency, 0.70);
}

#[test]
fn bad_parameters_and_setups_are_init_errors() {
    let err = |given: Vec<(String, Value)>| resolve(&setup(), given).unwrap_err();
    assert_eq!(err(vec![("x".into(), Value::Scalar(1.0))]), "unknown parameter 'x'; accepted: base_efficiency, min_efficiency, max_efficiency, regen_efficiency, efficiency_map");
    assert_eq!(err(vec![("base_efficiency".into(), Value::Scalar(1.2))]), "parameter 'base_efficiency' must be within (0, 1], got 1.2");
    assert_eq!(
        err(vec![("min_efficiency".into(), Value::Scalar(0.9)), ("max_efficiency".into(), Value::Scalar(0.8))]),
        "parameter 'min_efficiency' (0.9) must not be above 'max_efficiency' (0.8)"
    );
    assert_eq!(err(vec![("efficiency_map".into(), Value::Scalar(0.9))]), "parameter 'efficiency_map' is a table, not a number");
    let rpm = Value::Table { axes: vec![("speed".into(), "rpm".into(), vec![0.0, 1.0]), ("torque".into(), "N*m".into(), vec![0.0, 1.0])], values: vec![0.9; 4] };
    assert_eq!(err(vec![("efficiency_map".into(), rpm)]), "table 'efficiency_map' must be over speed [rad/s] × torque [N*m], got speed [rpm] × torque [N*m]");
    let short = map_value(&[0.0, 1.0], &[0.0, 1.0], |_, _| 0.9);
    let Value::Table { axes, .. } = short else { unreachable!() };
    assert_eq!(err(vec![("efficiency_map".into(), Value::Table { axes, values: vec![0.9; 3] })]), "table 'efficiency_map': expected 4 values, got 3");
    let bad = MotorSetup { inverter_efficiency: 0.0, ..setup() };
    assert_eq!(bad.validate().unwrap_err(), "setup inverter-efficiency must be within (0, 1], got 0");
    let bad = MotorSetup { peak_torque_nm: f64::NAN, ..setup() };
    assert_eq!(bad.validate().unwrap_err(), "setup peak-torque-nm must be finite and > 0, got NaN");
}
