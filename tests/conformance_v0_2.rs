//! The vehron:models@0.2.0 example guests against their twins on the real
//! WLTC class 3b, through the engine: every numeric value of every recorded
//! row (bus and cumulative energies), the ledger and the final state agree
//! to 1e-9. Twins: the native ECM, Rint, cabin and motor; the heat pump has
//! no native twin, so its 0.2.0 build is held to its 0.1.0 build. The ECM's
//! table forms are checked against the scalar model they reproduce.
//! Components come from resources/models/ (built from guest-models/).

use std::path::PathBuf;
use vehron_cli::slots::Slots;
use vehron_config::{parse_vehicle, Filesystem, TestcaseConfig, VehicleConfig};
use vehron_core::slots::SlotLoadError;
use vehron_core::{BatteryModel, BatterySetup, HvacModel, HvacSetup, MotorModel, MotorSetup, ParamValue, Table, TableAxis};
use vehron_engine::plan::{native_motor, SlotFactory};
use vehron_engine::{RunResult, Simulation};
use vehron_wasm_host::Host;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn model(name: &str) -> PathBuf {
    let shipped = root().join("resources/models").join(name);
    let p = if shipped.is_file() { shipped } else { root().join("guest-models/out").join(name) };
    assert!(p.is_file(), "{} is missing: build the guests with `cargo run --release --locked --manifest-path guest-models/Cargo.toml -p vehron-guest-build -- all`", p.display());
    p
}

fn fs() -> Filesystem<'static> {
    Filesystem { packaged: None }
}

fn testcase(rel: &str) -> TestcaseConfig {
    vehron_config::load_testcase(&root().join(rel), &fs()).unwrap()
}

fn wltc() -> TestcaseConfig {
    testcase("tests/fixtures/bench_wltc.yaml")
}

fn cold_wltc() -> TestcaseConfig {
    testcase("resources/testcases/wltc_class3b_cold_minus7c.yaml")
}

/// The bench sedan with its battery section's `model:` line replaced, an
/// optional `hvac:` section, and its motor section replaced when given.
fn vehicle(battery: &str, hvac: &str, motor: Option<&str>) -> VehicleConfig {
    let mut text = std::fs::read_to_string(root().join("tests/fixtures/bench_sedan.yaml")).unwrap().replace("  model: rint\n", battery);
    if let Some(m) = motor {
        text = text.replace("motor:\n", &format!("motor:\n{m}"));
    }
    parse_vehicle((text + hvac).as_bytes(), "bench_sedan.yaml", &root().join("tests/fixtures"), &fs()).unwrap()
}

fn wasm_battery(file: &str) -> String {
    format!("  model: wasm\n  wasm_file: {}\n", model(file).display())
}

fn wasm_hvac(file: &str) -> String {
    format!("hvac:\n  model: wasm\n  wasm_file: {}\n", model(file).display())
}

fn host() -> Host {
    // One compiled-code cache for the test binary: each component is
    // compiled once, then deserialised.
    Host::new().unwrap().with_cache_dir(Some(PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("wasm-cache")))
}

/// The CLI's slots, with the battery or the motor taken from a component
/// and parameters given here, so one test can vary them without a YAML
/// file per case.
struct Custom {
    slots: Slots,
    host: Host,
    battery: Option<(PathBuf, Vec<(String, ParamValue)>)>,
    motor: Option<(PathBuf, Vec<(String, ParamValue)>)>,
}

impl Custom {
    fn new() -> Self {
        Self { slots: Slots::with_host(host()), host: host(), battery: None, motor: None }
    }
}

fn refused(e: vehron_wasm_host::LoadError) -> SlotLoadError {
    e.slot_error()
}

impl SlotFactory for Custom {
    fn battery(&self, v: &VehicleConfig, setup: &BatterySetup) -> Result<Box<dyn BatteryModel>, SlotLoadError> {
        match &self.battery {
            Some((file, params)) => Ok(Box::new(self.host.load_battery(&std::fs::read(file).unwrap(), &file.display().to_string(), setup, params).map_err(refused)?)),
            None => self.slots.battery(v, setup),
        }
    }

    fn hvac(&self, v: &VehicleConfig, setup: &HvacSetup, occupants: u32) -> Result<Box<dyn HvacModel>, SlotLoadError> {
        self.slots.hvac(v, setup, occupants)
    }

    fn motor(&self, v: &VehicleConfig, setup: &MotorSetup) -> Result<Box<dyn MotorModel>, SlotLoadError> {
        match &self.motor {
            Some((file, params)) => Ok(Box::new(self.host.load_motor(&std::fs::read(file).unwrap(), &file.display().to_string(), setup, params).map_err(refused)?)),
            None => self.slots.motor(v, setup),
        }
    }
}

fn run_with(v: &VehicleConfig, t: &TestcaseConfig, slots: &dyn SlotFactory) -> RunResult {
    Simulation::new(v, t, slots).unwrap().run(vehron_engine::Recorder::in_memory(), &mut |_, _| {}).unwrap()
}

fn run(v: &VehicleConfig, t: &TestcaseConfig) -> RunResult {
    run_with(v, t, &Custom::new())
}

/// Every number in a `{:?}` rendering, in order, and the text between
/// them (field names, enum variants), which must match exactly.
fn tokens(debug: &str) -> Vec<Result<f64, String>> {
    debug.split(|c: char| c.is_whitespace() || matches!(c, ',' | '{' | '}' | '(' | ')' | '[' | ']' | ':')).filter(|s| !s.is_empty()).map(|s| s.parse::<f64>().map_err(|_| s.to_string())).collect()
}

/// `a` and `b` render the same shape with every number within 1e-9
/// (relative, and absolute below 1).
fn assert_close(label: &str, what: &str, a: &str, b: &str) {
    let (ta, tb) = (tokens(a), tokens(b));
    assert_eq!(ta.len(), tb.len(), "{label}: {what} has a different shape:\n{a}\n{b}");
    for (i, (x, y)) in ta.iter().zip(&tb).enumerate() {
        match (x, y) {
            (Ok(x), Ok(y)) => {
                let tol = 1e-9 * x.abs().max(y.abs()).max(1.0);
                assert!((x - y).abs() <= tol || (x.is_nan() && y.is_nan()), "{label}: {what}, number {i}: {x} (wasm) vs {y} (twin)\n{a}\n{b}");
            }
            _ => assert_eq!(x, y, "{label}: {what}, token {i}"),
        }
    }
}

/// The whole run agrees: step count, every row, the ledger, the last state.
fn agree(label: &str, a: &RunResult, b: &RunResult) {
    assert_eq!(a.steps, b.steps, "{label}: steps");
    assert_eq!(a.rows.len(), b.rows.len(), "{label}: rows");
    assert!(a.rows.len() > 1000, "{label}: a whole cycle is recorded");
    for (ra, rb) in a.rows.iter().zip(&b.rows) {
        assert_eq!(ra.tick, rb.tick);
        assert_close(label, &format!("row at tick {}", ra.tick), &format!("{:?} {:?}", ra.bus, ra.energy), &format!("{:?} {:?}", rb.bus, rb.energy));
    }
    assert_close(label, "ledger", &format!("{:?}", a.ledger), &format!("{:?}", b.ledger));
    assert_close(label, "last state", &format!("{:?}", a.last()), &format!("{:?}", b.last()));
}

fn axis(name: &str, unit: &str, points: Vec<f64>) -> TableAxis {
    TableAxis { name: name.into(), unit: unit.into(), points }
}

#[test]
fn rust_ecm_0_2_matches_the_native_ecm() {
    let t = wltc();
    let (a, b) = (run(&vehicle(&wasm_battery("ecm_2rc_battery_v0_2.wasm"), "", None), &t), run(&vehicle("  model: ecm_2rc\n  capacity_ah: 175\n", "", None), &t));
    // (capacity_ah: the guest counts charge on 70 kWh / 400 V; the native ECM's default is its mean OCV.)
    agree("Rust ECM 0.2", &a, &b);
    assert_eq!(a.extra_columns, ["battery.v_rc1_V", "battery.v_rc2_V"]);
    assert_eq!(a.modules[0].info.kind, "wasm");
}

#[test]
fn c_rint_0_2_matches_the_native_rint() {
    let t = wltc();
    let (a, b) = (run(&vehicle(&wasm_battery("rint_c_battery_v0_2.wasm"), "", None), &t), run(&vehicle("  model: rint\n", "", None), &t));
    agree("C Rint 0.2", &a, &b);
}

#[test]
fn go_thermostat_0_2_matches_the_native_cabin() {
    let t = cold_wltc();
    let (a, b) = (run(&vehicle("  model: rint\n", &wasm_hvac("thermostat_go_hvac_v0_2.wasm"), None), &t), run(&vehicle("  model: rint\n", "", None), &t));
    agree("Go thermostat 0.2", &a, &b);
    assert!(a.ledger.hvac_j > 1e6, "the cold run heats");
}

#[test]
fn rust_heat_pump_0_2_matches_its_0_1_build() {
    let t = cold_wltc();
    let (a, b) = (run(&vehicle("  model: rint\n", &wasm_hvac("heat_pump_hvac_v0_2.wasm"), None), &t), run(&vehicle("  model: rint\n", &wasm_hvac("heat_pump_hvac.wasm"), None), &t));
    agree("Rust heat pump 0.2 vs 0.1", &a, &b);
    assert_eq!(a.extra, b.extra, "the channels, now in each step result, are the 0.1 build's");
    assert!(a.extra_columns.contains(&"hvac.cop".to_string()), "{:?}", a.extra_columns);
}

/// The wasm motor with the vehicle's efficiency constants as parameters.
fn motor_params(v: &VehicleConfig) -> Vec<(String, ParamValue)> {
    let m = &v.motor;
    let mut p = vec![
        ("base_efficiency".to_string(), ParamValue::Scalar(m.base_efficiency)),
        ("min_efficiency".to_string(), ParamValue::Scalar(m.min_efficiency)),
        ("max_efficiency".to_string(), ParamValue::Scalar(m.max_efficiency)),
    ];
    if let Some(e) = m.generating_efficiency {
        p.push(("regen_efficiency".into(), ParamValue::Scalar(e)));
    }
    if let Some(map) = &v.motor_map {
        let axes = vec![axis("speed", "rad/s", map.speeds_rads.clone()), axis("torque", "N*m", map.torques_nm.clone())];
        p.push(("efficiency_map".into(), ParamValue::Table(Table { axes, values: map.efficiency.clone() })));
    }
    p
}

fn motor_agrees(label: &str, v: &VehicleConfig) -> RunResult {
    let t = wltc();
    let custom = Custom { motor: Some((model("traction_motor.wasm"), motor_params(v))), ..Custom::new() };
    let (a, b) = (run_with(v, &t, &custom), run(v, &t));
    agree(label, &a, &b);
    assert_eq!(a.extra_columns, ["motor.shaft_power_W", "motor.unmet_shaft_power_W"]);
    every_motor_output_agrees(label, v, &custom, &b);
    a
}

/// The engine books only part of a motor's output (no DC power or
/// inverter loss while generating), so the slots are also driven directly:
/// every (speed, torque) the native run passed through, and a grid beyond
/// the envelope in both quadrants; every field of both outputs agrees.
fn every_motor_output_agrees(label: &str, v: &VehicleConfig, custom: &Custom, native_run: &RunResult) {
    let plan = vehron_engine::plan::Plan::new(v, &wltc()).unwrap();
    let setup = plan.motor_setup;
    let (mut wasm, mut native) = (custom.motor(v, &setup).unwrap(), native_motor(v, &setup).expect("a native motor"));
    let mut points: Vec<(f64, f64)> = native_run.rows.iter().map(|r| (r.bus.motor_speed_rads, r.bus.motor_torque_nm)).collect();
    for s in 0..=40 {
        for t in [-600.0, -250.0, -40.0, -1e-3, 0.0, 1e-3, 40.0, 250.0, 600.0] {
            points.push((setup.max_speed_rads * f64::from(s) / 40.0, t));
        }
    }
    let mut channels = vec![0.0; wasm.info().channels.len()];
    for (speed, torque) in points {
        let input =
            vehron_core::MotorInput { dt_s: setup.dt_s, speed_rads: speed, torque_request_nm: torque, dc_bus_voltage_v: 700.0, motor_temp_k: 320.0, coolant_temp_k: 310.0, ambient_temp_k: 296.15 };
        let (a, b) = (wasm.step(&input, &mut channels).unwrap(), native.step(&input, &mut []).unwrap());
        assert_close(label, &format!("motor output at {speed} rad/s, {torque} N·m"), &format!("{a:?}"), &format!("{b:?}"));
        assert_eq!(channels[0].to_bits(), (a.torque_nm * speed.clamp(0.0, setup.max_speed_rads)).to_bits(), "{label}: shaft_power channel");
    }
}

#[test]
fn rust_motor_matches_the_native_analytical_motor() {
    let v = vehicle("  model: rint\n", "", Some("  regen_efficiency: 0.854\n  max_regen_power_kw: 75\n"));
    let a = motor_agrees("Rust motor (analytical)", &v);
    let regen = a.rows.iter().filter(|r| r.bus.motor_torque_nm < 0.0).count();
    assert!(regen > 100, "the cycle exercises the generating quadrant ({regen} rows)");
}

#[test]
fn rust_motor_matches_the_native_efficiency_map() {
    let v = vehicle("  model: rint\n", "", Some("  model: efficiency_map\n  map_file: pmsm_150kw_map.csv\n"));
    assert!(v.motor_map.is_some());
    motor_agrees("Rust motor (map)", &v);
}

/// The ECM's default OCV curve and R0, sampled as the two tables.
fn ecm_tables(v: &VehicleConfig, ocv_points: usize) -> Vec<(String, ParamValue)> {
    let vn = v.battery.nominal_voltage_v;
    let (empty, full, gain) = (0.90 * vn, 1.08 * vn, 0.08);
    let soc: Vec<f64> = (0..ocv_points).map(|i| i as f64 / (ocv_points - 1) as f64).collect();
    let ocv = soc.iter().map(|s| empty + (full - empty) * s + gain * (full - empty) * (4.0 * (s - 0.5)).tanh()).collect();
    let r0 = v.battery.internal_resistance_ohm;
    vec![
        ("ocv_table_v".into(), ParamValue::Table(Table { axes: vec![axis("soc", "1", soc)], values: ocv })),
        ("r0_table_ohm".into(), ParamValue::Table(Table { axes: vec![axis("temperature", "K", vec![250.0, 320.0]), axis("soc", "1", vec![0.0, 1.0])], values: vec![r0; 4] })),
    ]
}

#[test]
fn ecm_tables_that_restate_the_scalar_model_give_its_results() {
    let t = wltc();
    let v = vehicle(&wasm_battery("ecm_2rc_battery_v0_2.wasm"), "", None);
    let scalar = run(&v, &t);
    // A constant R0 table is R0 exactly: the same run to 1e-9.
    let r0_only = Custom { battery: Some((model("ecm_2rc_battery_v0_2.wasm"), ecm_tables(&v, 2).split_off(1))), ..Custom::new() };
    agree("ECM with a constant R0 table", &run_with(&v, &t, &r0_only), &scalar);
    // The tanh OCV sampled at 2001 points: linear interpolation is within
    // ~1e-6 of the curve, so the energies move by less than 1e-5.
    let tables = Custom { battery: Some((model("ecm_2rc_battery_v0_2.wasm"), ecm_tables(&v, 2001))), ..Custom::new() };
    let a = run_with(&v, &t, &tables);
    let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
    assert!(rel(a.ledger.battery_terminal_j, scalar.ledger.battery_terminal_j) < 1e-5, "{} vs {}", a.ledger.battery_terminal_j, scalar.ledger.battery_terminal_j);
    assert!(rel(a.last().soc, scalar.last().soc) < 1e-6);
}

#[test]
fn a_cold_r0_table_costs_energy_and_reported_heat_warms_the_pack() {
    let t = wltc();
    let v = vehicle(&wasm_battery("ecm_2rc_battery_v0_2.wasm"), "", None);
    let r0 = v.battery.internal_resistance_ohm;
    let cold = |heat: f64| {
        let table = Table { axes: vec![axis("temperature", "K", vec![263.15, 298.15]), axis("soc", "1", vec![0.0, 1.0])], values: vec![3.0 * r0, 3.0 * r0, r0, r0] };
        let params = vec![("r0_table_ohm".into(), ParamValue::Table(table)), ("report_heat".into(), ParamValue::Scalar(heat))];
        run_with(&v, &t, &Custom { battery: Some((model("ecm_2rc_battery_v0_2.wasm"), params)), ..Custom::new() })
    };
    let warm = run(&v, &t);
    let (quiet, heated) = (cold(0.0), cold(1.0));
    // The bench testcase is at 23 °C, between the table's rows: R0 above
    // the scalar one, so more loss.
    assert!(quiet.ledger.battery_loss_j > warm.ledger.battery_loss_j * 1.05, "{} vs {}", quiet.ledger.battery_loss_j, warm.ledger.battery_loss_j);
    assert_ne!(heated.last().t_batt_k, quiet.last().t_batt_k, "the model's heat feeds the pack temperature");
}

/// The numbers inside the first `[...]` after `key` in `text`.
/// The packaged case_a_wasm_tables_motor vehicle (inline OCV table, R0
/// grid CSV, wasm motor) through the ordinary slot factory, against the
/// same body with the scalar 0.1 ECM: a cold WLTC runs to the end with
/// closed books, the motor's channel recorded, the cold R0 costing energy.
#[test]
fn the_table_battery_and_the_motor_slot_run_case_a() {
    let v = vehron_config::load_vehicle(&root().join("resources/vehicles/case_a_wasm_tables_motor.yaml"), &fs()).unwrap();
    let base = vehron_config::load_vehicle(&root().join("resources/vehicles/case_a_wasm_ecm_heat_pump.yaml"), &fs()).unwrap();
    let t = cold_wltc();
    let tables = run(&v, &t);
    let scalar = run(&base, &t);
    let [a, b] = tables.ledger.balance_residuals();
    assert!(a < 1e-9 && b < 1e-9, "{a:e} {b:e}");
    assert_eq!(tables.steps, scalar.steps);
    assert!(tables.extra_columns.iter().any(|c| c == "motor.shaft_power_W"), "{:?}", tables.extra_columns);
    // At -7 °C the table's R0 is about 2.4 × the scalar 0.1 ohm.
    assert!(tables.ledger.battery_loss_j > 1.5 * scalar.ledger.battery_loss_j, "{} vs {}", tables.ledger.battery_loss_j, scalar.ledger.battery_loss_j);
}
