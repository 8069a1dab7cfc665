//! Host tests of the tables, heat and the rest state
//! (`cargo test -p rust-ecm-battery`, with the scalar tests of tests.rs).

use crate::model::{Ecm2Rc, StepInput};
use crate::params::{EcmParams, PackSetup};
use crate::given::{Axis, Value, resolve};
use crate::tables::{EcmTables, Table1, Table2};

fn setup() -> PackSetup {
    PackSetup {
        capacity_ah: 120.0,
        nominal_voltage_v: 697.0,
        internal_resistance_ohm: 0.1,
        soc_init: 0.8,
        soc_min: 0.05,
        soc_max: 0.98,
        max_charge_current_a: 300.0,
        max_discharge_current_a: 600.0,
        ambient_temp_k: 298.15,
        dt_s: 0.5,
    }
}

fn axis(name: &str, unit: &str, points: &[f64]) -> Axis {
    Axis { name: name.into(), unit: unit.into(), points: points.to_vec() }
}

fn ocv_table() -> Value {
    Value::Table { axes: vec![axis("soc", "1", &[0.0, 0.5, 1.0])], values: vec![600.0, 690.0, 760.0] }
}

fn r0_table() -> Value {
    Value::Table {
        axes: vec![axis("temperature", "K", &[263.15, 298.15]), axis("soc", "1", &[0.0, 1.0])],
        values: vec![0.30, 0.20, 0.12, 0.08],
    }
}

fn step(pack: &mut Ecm2Rc, power_w: f64) -> crate::model::StepOutput {
    pack.step(&StepInput { dt_s: 0.5, power_demand_w: power_w }).unwrap()
}

#[test]
fn linear_interpolation_is_exact_between_points_and_held_outside() {
    let t = Table1::new("t", "soc", vec![0.0, 0.5, 1.0], vec![600.0, 690.0, 760.0]).unwrap();
    assert_eq!(t.at(0.0), 600.0);
    assert_eq!(t.at(0.25), 645.0);
    assert_eq!(t.at(0.5), 690.0);
    assert_eq!(t.at(0.75), 725.0);
    assert_eq!(t.at(-1.0), 600.0);
    assert_eq!(t.at(2.0), 760.0);
}

#[test]
fn bilinear_interpolation_is_exact_on_a_bilinear_surface_and_clamps() {
    // v = 1 + 0.01 x + 2 y + 0.001 x y is bilinear, so interpolation is exact.
    let (xs, ys) = (vec![250.0, 270.0, 300.0], vec![0.0, 0.4, 1.0]);
    let f = |x: f64, y: f64| 1.0 + 0.01 * x + 2.0 * y + 0.001 * x * y;
    let values = xs.iter().flat_map(|x| ys.iter().map(move |y| f(*x, *y))).collect();
    let t = Table2::new("t", ["temperature", "soc"], xs, ys, values).unwrap();
    for (x, y) in [(260.0, 0.2), (285.0, 0.7), (270.0, 0.4), (299.0, 0.99)] {
        assert!((t.at(x, y) - f(x, y)).abs() < 1e-12, "({x}, {y})");
    }
    assert!((t.at(200.0, -1.0) - f(250.0, 0.0)).abs() < 1e-12);
    assert!((t.at(400.0, 5.0) - f(300.0, 1.0)).abs() < 1e-12);
    assert!((t.at(400.0, 0.4) - f(300.0, 0.4)).abs() < 1e-12);
}

#[test]
fn bad_tables_are_init_errors() {
    let err = Table1::new("ocv_table_v", "soc", vec![0.0, 0.0], vec![1.0, 2.0]).unwrap_err();
    assert!(err.contains("strictly increasing"), "{err}");
    let err = Table1::new("ocv_table_v", "soc", vec![0.0, 1.0], vec![1.0]).unwrap_err();
    assert!(err.contains("expected 2 values, got 1"), "{err}");
    let err = Table2::new("r0_table_ohm", ["temperature", "soc"], vec![1.0, 2.0], vec![0.0, 1.0], vec![0.1, 0.1, -0.1, 0.1])
        .unwrap_err();
    assert!(err.contains("finite and > 0"), "{err}");
    let wrong_axes = Value::Table { axes: vec![axis("soc", "%", &[0.0, 100.0])], values: vec![600.0, 760.0] };
    let err = resolve(&setup(), vec![("ocv_table_v".into(), wrong_axes)]).unwrap_err();
    assert_eq!(err, "table 'ocv_table_v' must be over soc [1], got soc [%]");
    let err = resolve(&setup(), vec![("ocv_table_v".into(), Value::Scalar(700.0))]).unwrap_err();
    assert_eq!(err, "parameter 'ocv_table_v' is a table, not a number");
    let err = resolve(&setup(), vec![("report_heat".into(), Value::Scalar(0.5))]).unwrap_err();
    assert_eq!(err, "parameter 'report_heat' must be 0 or 1, got 0.5");
    let err = resolve(&setup(), vec![("x".into(), Value::Scalar(1.0))]).unwrap_err();
    assert!(err.starts_with("unknown parameter 'x'; accepted: r0_ohm,") && err.ends_with("report_heat, ocv_table_v, r0_table_ohm"), "{err}");
}

#[test]
fn without_tables_every_step_equals_the_scalar_model() {
    let s = setup();
    let r = resolve(&s, vec![("c1_f".into(), Value::Scalar(9000.0))]).unwrap();
    assert!(!r.report_heat);
    let mut a = Ecm2Rc::new(s, r.params).with_tables(r.tables);
    let mut b = Ecm2Rc::new(s, EcmParams::resolve(&s, &[("c1_f".into(), 9000.0)]).unwrap());
    for k in 0..2000 {
        let p = 40e3 * ((k as f64) * 0.01).sin();
        a.update_r0(250.0 + k as f64 * 0.01);
        assert_eq!(step(&mut a, p), step(&mut b, p), "step {k}");
    }
}

#[test]
fn the_ocv_table_sets_the_rest_voltage_and_r0_follows_temperature_and_soc() {
    let s = setup();
    let r = resolve(&s, vec![("ocv_table_v".into(), ocv_table()), ("r0_table_ohm".into(), r0_table())]).unwrap();
    let mut pack = Ecm2Rc::new(s, r.params).with_tables(r.tables);
    // OCV at SoC 0.8: 690 + 0.6 * 70.
    let rest = pack.rest();
    assert!((rest.ocv_v - 732.0).abs() < 1e-12 && rest.terminal_voltage_v == rest.ocv_v && rest.current_a == 0.0);
    // R0 at 298.15 K, SoC 0.8: 0.12 + 0.8 * (0.08 - 0.12); a current step
    // through a relaxed pack drops R0*I plus the RC terms' first increments.
    pack.update_r0(298.15);
    let warm = pack.source(0.5).r_eff_ohm;
    pack.update_r0(263.15);
    let cold = pack.source(0.5).r_eff_ohm;
    let r_rc = warm - (0.12 + 0.8 * (0.08 - 0.12));
    assert!((cold - r_rc - (0.30 + 0.8 * (0.20 - 0.30))).abs() < 1e-12, "{cold} {warm}");
    // Limits: the cold pack gives less.
    let cold_out = step(&mut pack, 50e3);
    pack.update_r0(298.15);
    let warm_out = step(&mut pack, 50e3);
    assert!(cold_out.max_discharge_power_w < warm_out.max_discharge_power_w);
    assert!(cold_out.loss_power_w > 0.0);
}

#[test]
fn the_rest_state_carries_the_limits_of_the_first_step() {
    let s = setup();
    let r = resolve(&s, vec![]).unwrap();
    let mut pack = Ecm2Rc::new(s, r.params).with_tables(EcmTables::default());
    let rest = pack.rest();
    // At rest E_eff is the OCV; the first step's limits come from the
    // same source, so a zero-power step reports the same limits.
    let first = step(&mut pack, 0.0);
    assert_eq!(rest.max_discharge_power_w, first.max_discharge_power_w);
    assert_eq!(rest.max_charge_power_w, first.max_charge_power_w);
    assert!(rest.max_discharge_power_w > 0.0 && rest.max_charge_power_w > 0.0);
}

#[test]
fn report_heat_is_read() {
    let r = resolve(&setup(), vec![("report_heat".into(), Value::Scalar(1.0))]).unwrap();
    assert!(r.report_heat);
}
