//! Charging against closed forms: DC constant-power time = ΔE / P, the AC
//! charger's efficiency booked grid → battery, the wall energy of a drive,
//! and the config layer's OCV equal to the battery model's.

use std::path::{Path, PathBuf};
use vehron_config::*;
use vehron_core::ChargeState;
use vehron_engine::*;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn fs() -> Filesystem<'static> {
    Filesystem { packaged: None }
}

/// 60 kWh, 400 V, 50 mΩ rint pack (150 Ah, 300 A charge limit); no aux.
const CAR: &str = "vehicle:\n  name: t\n  mass_kg: 1500\n  frontal_area_m2: 2.0\n  drag_coefficient: 0.3\n  wheel_radius_m: 0.3\n  primary_reduction_ratio: 9\nbattery:\n  model: rint\n  capacity_kwh: 60\n  nominal_voltage_v: 400\n  internal_resistance_ohm: 0.05\n  soc_init: 0.2\nmotor:\n  peak_power_kw: 150\n  peak_torque_nm: 300\n  max_speed_rpm: 15000\naux_loads:\n  headlights_w: 0\n  adas_w: 0\n  infotainment_w: 0\n  power_steering_w: 0\ncharging:\n  dc_power_limit_kw: 50\n  charge_efficiency_dc: 0.95\n";

fn vehicle(edits: &[(&str, &str)]) -> VehicleConfig {
    let mut text = CAR.to_string();
    for (from, to) in edits {
        assert!(text.contains(from), "{from}");
        text = text.replace(from, to);
    }
    parse_vehicle(text.as_bytes(), "car.yaml", &root(), &fs()).unwrap()
}

/// Parked at the cabin set-point (no HVAC load), plugged in over the run.
fn parked(mode: &str, charging_extra: &str) -> TestcaseConfig {
    let body = format!("testcase:\n  name: t\nenvironment:\n  ambient_temp_c: 22\nroute:\n  mode: parametric\n  distance_km: 1\n  target_speed_kmh: 0\nsimulation:\n  max_duration_s: 6000\ncharging:\n  enabled: true\n  mode: {mode}\n  start_s: 0\n  end_s: 6000\n{charging_extra}");
    parse_testcase(body.as_bytes(), "t.yaml", &root().join("resources/testcases"), &fs()).unwrap()
}

fn run(v: &VehicleConfig, t: &TestcaseConfig) -> RunResult {
    Simulation::new(v, t, &NativeSlots).unwrap().run(Recorder::in_memory(), &mut |_, _| {}).unwrap()
}

/// Current of a pack (OCV `e`, resistance `r`) taking terminal power `p`.
fn charge_current_a(e: f64, r: f64, p: f64) -> f64 {
    (-e + (e * e + 4.0 * r * p).sqrt()) / (2.0 * r)
}

#[test]
fn dc_constant_power_phase_takes_delta_e_over_p() {
    let v = vehicle(&[]);
    let r = run(&v, &parked("dc", "  target_soc: 0.8\n"));
    assert_eq!(r.ledger.hvac_j, 0.0, "the closed form assumes no load");
    // 50 kW × 0.95 at the terminals, all of it below the 0.8 taper start.
    let p_w = 47_500.0;
    let i = charge_current_a(400.0, 0.05, p_w);
    let expected_s = 0.6 * 60.0 * 3.6e6 / (400.0 * i);
    let charged_s = r.charge_steps as f64 * r.dt_s;
    let window_s = r.dt_s * 5.0;
    assert!((charged_s - expected_s).abs() <= window_s, "{charged_s} s vs ΔE/P = {expected_s} s");
    assert!(r.rows.iter().all(|row| matches!(row.bus.charge_state, ChargeState::DcCp | ChargeState::Done)));
    assert_eq!(r.last().charge_state, ChargeState::Done);
    let l = &r.ledger;
    assert!((l.charger_input_j * 0.95 - l.charge_j).abs() < 1e-6 * l.charge_j, "grid → battery at charge_efficiency_dc");
}

#[test]
fn dc_power_tapers_above_the_taper_start() {
    let v = vehicle(&[("soc_init: 0.2", "soc_init: 0.85")]);
    let r = run(&v, &parked("dc", "  target_soc: 0.95\n"));
    let row = r.rows.iter().find(|row| row.bus.p_external_charge_w > 0.0).unwrap();
    let share = 1.0 - 0.85 * (row.bus.soc - 0.8) / 0.2;
    assert!((row.bus.p_external_charge_w - 47_500.0 * share).abs() < 1e-6, "{}", row.bus.p_external_charge_w);
}

#[test]
fn ac_charger_efficiency_is_booked_grid_to_battery() {
    let v = vehicle(&[]);
    let r = run(&v, &parked("ac", ""));
    let l = &r.ledger;
    assert!(l.charge_j > 0.0);
    assert!((l.charger_input_j * 0.95 - l.charge_j).abs() < 1e-6 * l.charge_j);
    assert!(r.rows.iter().any(|row| row.bus.charger_input_power_w == 7200.0 && row.bus.p_external_charge_w == 6840.0));
}

#[test]
fn wall_energy_of_a_drive_is_the_recharge_through_charger_and_cells() {
    let v = vehicle(&[("soc_init: 0.2", "soc_init: 0.9")]);
    let t = parse_testcase(b"testcase:\n  name: t\nroute:\n  mode: parametric\n  distance_km: 20\n  target_speed_kmh: 90\n", "t.yaml", &root(), &fs()).unwrap();
    let r = run(&v, &t);
    let soc_drop = r.soc_initial - r.last().soc;
    // Recharge at 7.2 kW × 0.95 on the terminals of a 400 V, 50 mΩ pack.
    let i = charge_current_a(400.0, 0.05, 6840.0);
    let eta = 0.95 * 400.0 / (400.0 + 0.05 * i);
    let expected_j = soc_drop * 60.0 * 3.6e6 / eta;
    let wall_j = plan::wall_energy_j(&v, &r.ledger);
    assert!((wall_j - expected_j).abs() < 1e-6 * expected_j, "{wall_j} vs {expected_j}");
    assert!(wall_j > r.ledger.net_j() / 0.95, "the cells' own losses are recharged too");
}

#[test]
fn the_config_layer_ocv_is_the_ecm_models() {
    let v = vehicle(&[("model: rint", "model: ecm_2rc")]);
    let ecm = plan::ecm_params(&v.battery);
    for k in 0..=20 {
        let soc = f64::from(k) / 20.0;
        assert_eq!(defaults::pack_ocv_v(&v.battery, soc), Some(ecm.ocv_v(soc)), "soc {soc}");
    }
    // The derived CV voltage: the OCV at soc_max plus R × I_term.
    assert_eq!(v.charging.target_voltage_v, ecm.ocv_v(0.98) + 0.05 * 5.0);
}
