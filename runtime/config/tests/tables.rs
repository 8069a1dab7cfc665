//! Table parameters: an inline table and the same table as a CSV file
//! load as equal values; a CSV table is recorded as an input of the
//! vehicle (so the package copies and hashes it); the motor slot reads
//! `model: wasm`, `wasm_file:` and `params:` like the battery does.

use std::path::Path;
use vehron_config::*;
use vehron_core::params::ParamValue;

/// Files by name, in memory: no disk, nothing outside the repository.
struct Memory(Vec<(&'static str, Vec<u8>)>);

impl FileSource for Memory {
    fn read(&self, _base: &Path, rel: &str, _kind: &str) -> Result<(String, Vec<u8>), String> {
        self.0.iter().find(|(n, _)| *n == rel).map(|(n, b)| (n.to_string(), b.clone())).ok_or_else(|| format!("file `{rel}` not found"))
    }
}

const HEAD: &str = "vehicle:\n  name: car\n  mass_kg: 1500\n  frontal_area_m2: 2.2\n  drag_coefficient: 0.28\n  wheel_radius_m: 0.32\n\
    battery:\n  model: wasm\n  wasm_file: model.wasm\n  capacity_kwh: 60\n  nominal_voltage_v: 400\n  internal_resistance_ohm: 0.05\n  params:\n";
const MOTOR: &str = "motor:\n  peak_power_kw: 150\n  peak_torque_nm: 300\n  max_speed_rpm: 15000\n";

const INLINE: &str = "    c1_f: 9000\n    ocv_v:\n      axes:\n        - { name: soc, unit: \"1\", points: [0.0, 0.5, 1.0] }\n      values: [620.0, 700.0, 790.0]\n\
    \x20   r0_ohm:\n      axes:\n        - { name: temperature, unit: K, points: [263.15, 298.15] }\n        - { name: soc, unit: \"1\", points: [0.0, 0.5, 1.0] }\n      values: [[0.20, 0.15, 0.16], [0.10, 0.08, 0.09]]\n";
const AS_CSV: &str = "    c1_f: 9000\n    ocv_v: { csv: ocv.csv }\n    r0_ohm: { csv: r0_table.csv }\n";
const OCV_CSV: &str = "soc[1],ocv[V]\n0.0,620.0\n0.5,700.0\n1.0,790.0\n";
const R0_CSV: &str = "temperature[K]\\soc[1],0.0,0.5,1.0\n263.15,0.20,0.15,0.16\n298.15,0.10,0.08,0.09\n";

fn files() -> Memory {
    Memory(vec![("model.wasm", b"\0asm".to_vec()), ("ocv.csv", OCV_CSV.as_bytes().to_vec()), ("r0_table.csv", R0_CSV.as_bytes().to_vec()), ("motor.wasm", b"\0asm".to_vec())])
}

fn load(params: &str, motor: &str) -> Result<VehicleConfig, ConfigError> {
    parse_vehicle(format!("{HEAD}{params}{motor}").as_bytes(), "v.yaml", Path::new("."), &files())
}

#[test]
fn an_inline_table_and_the_same_table_as_csv_are_equal() {
    let inline = load(INLINE, MOTOR).unwrap();
    let csv = load(AS_CSV, MOTOR).unwrap();
    assert_eq!(inline.battery.params, csv.battery.params);
    assert_eq!(inline.battery.params.len(), 3);
    assert_eq!(inline.battery.params[0], ("c1_f".to_string(), ParamValue::Scalar(9000.0)));
    let ParamValue::Table(r0) = &csv.battery.params[2].1 else { panic!("r0_ohm is a table") };
    assert_eq!((r0.axes[0].name.as_str(), r0.axes[0].unit.as_str(), r0.values[3]), ("temperature", "K", 0.10));
    // Both resolve to the same inline form, rows for the 2-D table.
    assert_eq!(inline.resolved_json()["battery"]["params"], csv.resolved_json()["battery"]["params"]);
    let yaml = emit::to_yaml(&csv.resolved_json());
    assert!(yaml.contains("        - [0.2, 0.15, 0.16]\n"), "{yaml}");
}

#[test]
fn a_csv_table_is_an_input_of_the_vehicle() {
    let v = load(AS_CSV, MOTOR).unwrap();
    let tables: Vec<(&str, &str)> = v.inputs.iter().filter(|f| f.role == "param_table").map(|f| (f.display.as_str(), f.role.as_str())).collect();
    assert_eq!(tables, [("ocv.csv", "param_table"), ("r0_table.csv", "param_table")]);
    assert_eq!(v.inputs.iter().find(|f| f.display == "r0_table.csv").unwrap().bytes, R0_CSV.as_bytes());
}

#[test]
fn the_motor_slot_takes_a_component_and_params() {
    let motor = "motor:\n  model: wasm\n  wasm_file: motor.wasm\n  params:\n    k_t: 0.5\n  peak_power_kw: 150\n  peak_torque_nm: 300\n  max_speed_rpm: 15000\n";
    let v = load("    c1_f: 9000\n", motor).unwrap();
    let MotorChoice::Wasm(w) = &v.motor_choice else { panic!("{:?}", v.motor_choice) };
    assert_eq!(w.display, "motor.wasm");
    assert!(w.named_at.starts_with("v.yaml:"), "{}", w.named_at);
    assert!(v.inputs.iter().any(|f| f.role == "motor_model" && f.display == "motor.wasm"));
    assert_eq!(v.motor.params, [("k_t".to_string(), ParamValue::Scalar(0.5))]);
    assert_eq!(load("    c1_f: 9000\n", MOTOR).unwrap().motor_choice, MotorChoice::Analytical);

    let e = load("    c1_f: 9000\n", "motor:\n  model: wasm\n  peak_power_kw: 150\n  peak_torque_nm: 300\n  max_speed_rpm: 15000\n").unwrap_err().to_string();
    assert!(e.contains("motor.wasm_file: required when model is `wasm`"), "{e}");
    let native = load("    c1_f: 9000\n", "motor:\n  params:\n    k_t: 0.5\n  peak_power_kw: 150\n  peak_torque_nm: 300\n  max_speed_rpm: 15000\n").unwrap();
    assert!(native.warnings.iter().any(|w| w.to_string().contains("motor.params: only used by wasm models; this motor is `analytical`")), "{:?}", native.warnings);
}
