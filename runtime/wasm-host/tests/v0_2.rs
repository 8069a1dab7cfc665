//! Guests of `vehron:models@0.2.0` (the `v0_2_*` fixtures from
//! `guest-models/fixtures/v0-2-guest`): table parameters checked before
//! init, provenance, the rest state from init, channels in the step
//! result, the motor slot, and the refusals of each hostile variant.

mod common;
use common::*;

use vehron_core::slots::{BatteryModel, MotorInput, MotorModel, SlotError, SlotLoadKind};
use vehron_core::{ParamValue, Table, TableAxis};
use vehron_wasm_host::LoadErrorKind;

fn r0_table(axis: &str, points: &[f64], values: &[f64]) -> (String, ParamValue) {
    ("r0_ohm".into(), ParamValue::Table(Table { axes: vec![TableAxis { name: axis.into(), unit: "1".into(), points: points.to_vec() }], values: values.to_vec() }))
}

fn good_r0() -> (String, ParamValue) {
    r0_table("soc", &[0.0, 0.5, 1.0], &[0.1, 0.08, 0.06])
}

fn motor_input(speed_rads: f64, torque_request_nm: f64) -> MotorInput {
    MotorInput { dt_s: 0.1, speed_rads, torque_request_nm, dc_bus_voltage_v: 400.0, motor_temp_k: 330.0, coolant_temp_k: 310.0, ambient_temp_k: 298.15 }
}

#[test]
fn battery_with_a_table_gets_it_and_reports_provenance_rest_state_and_channels() {
    let host = host();
    let (b, p) = fixture("v0_2_battery_table.wasm");
    let mut m = host.load_battery(&b, &p, &battery_setup(), &[good_r0()]).unwrap();
    let info = m.info().clone();
    assert_eq!(info.source.as_ref().unwrap().wit_package, "vehron:models@0.2.0");
    let prov = info.provenance.as_ref().expect("0.2 provenance");
    assert_eq!((prov.author.as_str(), prov.license.as_str(), prov.url.as_deref()), ("VEHRON-rs test fixtures", "Apache-2.0 OR MIT", Some("https://example.org/vehron/fixtures")));
    // What init got: the table as given, the scalar at its default.
    assert_eq!(info.param_values, vec![good_r0(), ("ocv_v".to_string(), ParamValue::Scalar(400.0))]);
    // The rest state is the model's own, limits included.
    let rest = m.initial();
    assert_eq!(rest.soc, 0.8);
    assert!(rest.max_discharge_power_w > 0.0 && rest.max_discharge_power_w < f64::MAX, "{rest:?}");
    let mut ch = vec![0.0; info.channels.len()];
    let o = m.step(&battery_input(20_000.0), &mut ch).unwrap();
    // R0 at SoC 0.8 interpolated from the table, as the first channel.
    assert!((ch[0] - 0.068).abs() < 1e-4, "{ch:?}");
    assert_eq!(o.heat_w, Some(ch[1]));
    assert_eq!(m.calls(), 1);
}

#[test]
fn table_parameters_are_checked_before_init() {
    let host = host();
    let (b, p) = fixture("v0_2_battery_table.wasm");
    let refused = |params: &[(String, ParamValue)], needle: &str| {
        let e = host.load_battery(&b, &p, &battery_setup(), params).err().unwrap_or_else(|| panic!("accepted {params:?}"));
        assert_eq!(e.kind, LoadErrorKind::BadParams, "{e}");
        assert_eq!(e.slot_error().kind, SlotLoadKind::Input);
        assert!(e.to_string().contains(needle), "{e}\nwanted: {needle}");
    };
    refused(&[good_r0(), scalar("nope", 1.0)], "unknown parameter `nope`; the model declares: r0_ohm, ocv_v");
    refused(&[scalar("r0_ohm", 0.1)], "takes a table over soc [1], a number was given");
    refused(&[good_r0(), ("ocv_v".into(), good_r0().1)], "parameter `ocv_v` takes a number [V], a table was given");
    refused(&[r0_table("temp", &[0.0, 1.0], &[0.1, 0.1])], "axis 1 is `temp` [1]; the model declares `soc` [1]");
    refused(&[r0_table("soc", &[0.0, 0.5, 0.4], &[0.1, 0.1, 0.1])], "axis `soc` is not strictly increasing at point 3");
    refused(&[r0_table("soc", &[0.0, 1.0], &[0.1, f64::NAN])], "value 2 is NaN");
    refused(&[r0_table("soc", &[0.0, 1.0], &[0.1])], "the table has 1 values; its axes (2) need 2");
}

#[test]
fn an_optional_table_left_out_is_not_passed_and_not_recorded() {
    let (b, p) = fixture("v0_2_battery_table.wasm");
    let mut m = host().load_battery(&b, &p, &battery_setup(), &[]).unwrap();
    assert_eq!(m.info().param_values, vec![scalar("ocv_v", 400.0)]);
    let mut ch = vec![0.0; 2];
    m.step(&battery_input(1000.0), &mut ch).unwrap();
    assert_eq!(ch[0], battery_setup().internal_resistance_ohm);
}

#[test]
fn a_table_for_a_0_1_model_is_refused_by_name() {
    let (b, p) = fixture("battery_well_behaved.wasm");
    let e = host().load_battery(&b, &p, &battery_setup(), &[good_r0()]).err().unwrap();
    assert_eq!(e.kind, LoadErrorKind::BadParams, "{e}");
    assert!(e.to_string().contains("table parameters need a vehron:models@0.2.0 model"), "{e}");
}

#[test]
fn motor_runs_in_both_quadrants_within_its_envelope() {
    let host = host();
    let (b, p) = fixture("v0_2_motor.wasm");
    let mut m = host.load_motor(&b, &p, &motor_setup(), &[scalar("copper_loss_coeff", 0.03)]).unwrap();
    assert_eq!(m.info().source.as_ref().unwrap().world, "motor-model");
    assert!(m.info().param_values.contains(&scalar("iron_loss_coeff", 0.5)));
    let mut ch = vec![0.0; 1];
    let drive = m.step(&motor_input(100.0, 200.0), &mut ch).unwrap();
    assert_eq!(drive.torque_nm, 200.0);
    assert!(drive.dc_power_w > 200.0 * 100.0, "{drive:?}");
    assert_eq!(ch[0], 200.0 * 100.0);
    // Above base speed the power limit bounds the torque.
    let high = m.step(&motor_input(1000.0, 310.0), &mut ch).unwrap();
    assert!((high.torque_nm - 150.0).abs() < 1e-9 && high.max_motoring_torque_nm == high.torque_nm, "{high:?}");
    let regen = m.step(&motor_input(300.0, -250.0), &mut ch).unwrap();
    assert!(regen.torque_nm < 0.0 && regen.torque_nm >= -200.0 && regen.dc_power_w < 0.0, "{regen:?}");
    assert_eq!(m.calls(), 3);
}

#[test]
fn a_0_1_battery_is_refused_in_the_motor_slot_and_a_motor_in_the_battery_slot() {
    let host = host();
    let (b, p) = fixture("battery_well_behaved.wasm");
    let e = host.load_motor(&b, &p, &motor_setup(), &[]).err().unwrap();
    assert_eq!(e.kind, LoadErrorKind::WrongWorld, "{e}");
    assert!(e.to_string().contains("the motor slot needs vehron:models/motor@0.2.0"), "{e}");
    let (b, p) = fixture("v0_2_motor.wasm");
    let e = host.load_battery(&b, &p, &battery_setup(), &[]).err().unwrap();
    assert!(e.to_string().contains("exports vehron:models/motor@0.2.0 but the battery slot needs vehron:models/battery@0.2.0"), "{e}");
}

#[test]
fn bad_channel_names_are_an_invalid_description() {
    let host = host();
    for (f, needle) in [("v0_2_channels_repeated.wasm", "channels[2] name \"r0\" is declared twice"), ("v0_2_channel_with_comma.wasm", "channels[1] name \"soc,x\"")] {
        let (b, p) = fixture(f);
        let e = host.load_battery(&b, &p, &battery_setup(), &[good_r0()]).err().unwrap();
        assert_eq!(e.kind, LoadErrorKind::InvalidDescription, "{e}");
        assert_eq!(e.slot_error().kind, SlotLoadKind::Model);
        assert!(e.to_string().contains(needle), "{e}");
    }
}

#[test]
fn a_wrong_channel_count_in_the_step_result_is_a_bad_output() {
    let (b, p) = fixture("v0_2_wrong_channel_count.wasm");
    let mut m = host().load_battery(&b, &p, &battery_setup(), &[good_r0()]).unwrap();
    let mut ch = vec![0.0; 2];
    match m.step(&battery_input(1000.0), &mut ch) {
        Err(SlotError::BadOutput(msg)) => assert!(msg.contains("the step result carries 1 channel values; the model declares 2"), "{msg}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn stack_overflow_is_called_so_with_the_function() {
    let (b, p) = fixture("v0_2_stack_overflow.wasm");
    let mut m = host().load_battery(&b, &p, &battery_setup(), &[good_r0()]).unwrap();
    match bstep(&mut m, &battery_input(1000.0)) {
        Err(SlotError::Trap(msg)) => {
            assert!(msg.starts_with("stack overflow"), "{msg}");
            assert!(!msg.contains("out-of-bounds"), "{msg}");
            assert!(msg.contains("recurse"), "{msg}");
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(m.calls(), 1);
    assert!(m.is_dead());
}
