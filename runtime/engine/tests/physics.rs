//! Whole runs checked against closed forms and against their own time
//! series: road-load integrals, books on every packaged pair, trace
//! shortfall, refused regen, stop conditions, determinism.

use std::path::{Path, PathBuf};
use vehron_config::*;
use vehron_core::{G_MS2, RHO_AIR_KGM3};
use vehron_engine::*;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn fs() -> Filesystem<'static> {
    Filesystem { packaged: None }
}

const CAR: &str = "vehicle:\n  name: t\n  mass_kg: 1500\n  frontal_area_m2: 2.0\n  drag_coefficient: 0.3\n  wheel_radius_m: 0.3\n  primary_reduction_ratio: 9\nbattery:\n  model: rint\n  capacity_kwh: 60\n  nominal_voltage_v: 400\n  internal_resistance_ohm: 0.05\n  soc_init: 0.9\nmotor:\n  peak_power_kw: 150\n  peak_torque_nm: 300\n  max_speed_rpm: 15000\ntyre:\n  rolling_resistance_coeff: 0.01\n";

fn vehicle(extra: &[(&str, &str)]) -> VehicleConfig {
    let mut text = CAR.to_string();
    for (from, to) in extra {
        assert!(text.contains(from), "{from}");
        text = text.replace(from, to);
    }
    parse_vehicle(text.as_bytes(), "car.yaml", &root(), &fs()).unwrap()
}

fn testcase(body: &str) -> TestcaseConfig {
    parse_testcase(format!("testcase:\n  name: t\n{body}").as_bytes(), "t.yaml", &root().join("resources/testcases"), &fs()).unwrap()
}

fn run(v: &VehicleConfig, t: &TestcaseConfig) -> RunResult {
    Simulation::new(v, t, &NativeSlots).unwrap().run(vehron_engine::Recorder::in_memory(), &mut |_, _| {}).unwrap()
}

#[test]
fn constant_speed_aero_and_rolling_work_are_closed_form() {
    let v = vehicle(&[]);
    let t = testcase("route:\n  mode: parametric\n  distance_km: 10\n  target_speed_kmh: 90\nenvironment:\n  wind_speed_ms: 0\n");
    let r = run(&v, &t);
    let time_s = r.sim_time_s();
    let speed = 25.0;
    let aero = 0.5 * RHO_AIR_KGM3 * 0.6 * speed * speed * speed * time_s;
    let roll = 1500.0 * G_MS2 * 0.01 * (1.0 + 0.01 * speed) * speed * time_s;
    assert!((r.ledger.aero_j - aero).abs() / aero < 1e-9, "{} vs {aero}", r.ledger.aero_j);
    assert!((r.ledger.rolling_j - roll).abs() / roll < 1e-9);
    assert_eq!(r.ledger.inertia_j, 0.0);
}

#[test]
fn headwind_costs_and_tailwind_helps() {
    let v = vehicle(&[]);
    let base = "route:\n  mode: parametric\n  distance_km: 5\n  target_speed_kmh: 72\n";
    let calm = run(&v, &testcase(base)).ledger.aero_j;
    let head = run(&v, &testcase(&format!("{base}environment:\n  wind_speed_ms: 5\n  wind_angle_deg: 0\n"))).ledger.aero_j;
    let tail = run(&v, &testcase(&format!("{base}environment:\n  wind_speed_ms: 5\n  wind_angle_deg: 180\n"))).ledger.aero_j;
    assert!((head / calm - (25.0f64 / 20.0).powi(2)).abs() < 1e-9, "{}", head / calm);
    assert!((tail / calm - (15.0f64 / 20.0).powi(2)).abs() < 1e-9);
}

#[test]
fn analytic_budget_is_reproduced_from_the_time_series() {
    let v = vehicle(&[]);
    let t = testcase("route:\n  mode: drive_cycle\n  drive_cycle_file: ../drive_cycles/wltc_class3b.csv\n");
    let r = run(&v, &t);
    let (mut aero, mut roll, mut kin_in) = (0.0, 0.0, 0.0);
    let mut v_prev = r.initial.v_ms;
    for row in &r.rows {
        let vb = 0.5 * (v_prev + row.bus.v_ms);
        aero += 0.5 * RHO_AIR_KGM3 * 0.6 * vb * vb * vb * r.dt_s;
        roll += if vb > 0.0 { 1500.0 * G_MS2 * 0.01 * (1.0 + 0.01 * vb) * vb * r.dt_s } else { 0.0 };
        kin_in += (0.5 * 1500.0 * (row.bus.v_ms.powi(2) - v_prev.powi(2))).max(0.0);
        v_prev = row.bus.v_ms;
    }
    let l = &r.ledger;
    assert!((aero - l.aero_j).abs() / aero < 1e-9);
    assert!((roll - l.rolling_j).abs() / roll < 1e-9);
    // inertia work over a cycle from rest to rest is zero; its positive
    // part is the kinetic energy put in while accelerating
    assert!(l.inertia_j.abs() < 1e-6 * kin_in, "{}", l.inertia_j);
    assert!((r.distance_km() - 23.266).abs() < 0.001);
    let [a, b] = l.balance_residuals();
    assert!(a < 1e-9 && b < 1e-9);
}

#[test]
fn every_packaged_vehicle_on_every_packaged_testcase_closes_its_books() {
    let dir = root().join("resources");
    let mut vehicles: Vec<_> = std::fs::read_dir(dir.join("vehicles")).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|x| x == "yaml")).collect();
    let mut testcases: Vec<_> = std::fs::read_dir(dir.join("testcases")).unwrap().map(|e| e.unwrap().path()).filter(|p| !p.to_string_lossy().contains("range")).collect();
    vehicles.sort();
    testcases.sort();
    assert!(vehicles.len() >= 6 && testcases.len() >= 4);
    for vp in &vehicles {
        let v = load_vehicle(vp, &fs()).unwrap();
        if matches!(v.battery_choice, BatteryChoice::Wasm { .. }) || matches!(v.hvac_choice, HvacChoice::Wasm { .. }) {
            continue; // wasm slots: tests/wasm_slots.rs at the root runs them
        }
        for tp in &testcases {
            let t = load_testcase(tp, &fs()).unwrap();
            let r = run(&v, &t);
            let [a, b] = r.ledger.balance_residuals();
            assert!(a < 1e-9 && b < 1e-9, "{} × {}: {a:e} {b:e}", vp.display(), tp.display());
            let soc_j = (r.soc_initial - r.last().soc) * v.battery.capacity_kwh * 3.6e6;
            let internal = r.ledger.battery_internal_j();
            assert!((soc_j - internal).abs() <= 1e-3 * internal.abs().max(1.0), "{} × {}: {soc_j} vs {internal}", vp.display(), tp.display());
        }
    }
}

#[test]
fn a_weak_motor_reports_its_shortfall_instead_of_hiding_it() {
    let v = vehicle(&[("peak_power_kw: 150", "peak_power_kw: 20"), ("peak_torque_nm: 300", "peak_torque_nm: 60")]);
    let t = testcase("route:\n  mode: drive_cycle\n  drive_cycle_file: ../drive_cycles/wltc_class3b.csv\n");
    let r = run(&v, &t);
    let l = &r.ledger;
    assert!(l.traction_short_s > 10.0 && l.traction_short_j > 0.0);
    assert!(r.warnings.iter().any(|w| w.contains("could not follow the trace")), "{:?}", r.warnings);
    // delivered wheel work plus the shortfall is what the trace asked for
    let lossless = vehicle(&[]);
    let full = run(&lossless, &t).ledger.wheel_traction_j;
    assert!((l.wheel_traction_j - full).abs() / full < 1e-12);
}

#[test]
fn regen_into_a_full_pack_is_refused_and_not_booked() {
    let v = vehicle(&[("soc_init: 0.9", "soc_init: 0.98")]);
    let t = testcase("route:\n  mode: parametric\n  distance_km: 3\n  target_speed_kmh: 60\n  grade_pct: -8\n");
    let r = run(&v, &t);
    let l = &r.ledger;
    // The pack starts full: it only takes back what the loads drew, so
    // the net energy is never negative (VEHRON books all regen and ends
    // at −205.8 Wh in the same situation).
    assert!(r.rows.iter().all(|row| row.bus.soc <= 0.98));
    assert!(l.net_j() >= -1e-6, "{}", l.net_j());
    assert!(l.regen_j <= l.aux_j + l.hvac_j + l.drive_j + 1e-6);
    assert!(l.regen_refused_j + l.friction_brake_j > 0.5 * l.wheel_braking_j);
    let [a, b] = r.ledger.balance_residuals();
    assert!(a < 1e-9 && b < 1e-9);
}

#[test]
fn stops_on_soc_min_and_on_duration() {
    let v = vehicle(&[("soc_init: 0.9", "soc_init: 0.06")]);
    let t = testcase("route:\n  mode: parametric\n  distance_km: 100\n  target_speed_kmh: 100\n");
    let r = run(&v, &t);
    assert_eq!(r.stop, StopReason::SocMin);
    assert_eq!(r.last().soc, 0.05);
    let t = testcase("route:\n  mode: parametric\n  distance_km: 1000\n  target_speed_kmh: 50\nsimulation:\n  max_duration_s: 60\n");
    let r = run(&vehicle(&[]), &t);
    assert_eq!((r.stop, r.steps), (StopReason::MaxDuration, 600));
}

#[test]
fn two_runs_are_bit_identical() {
    let v = vehicle(&[("model: rint", "model: ecm_2rc")]);
    let t = testcase("route:\n  mode: drive_cycle\n  drive_cycle_file: ../drive_cycles/us06.csv\n");
    let (a, b) = (run(&v, &t), run(&v, &t));
    assert_eq!(a.rows, b.rows);
    assert_eq!(a.ledger, b.ledger);
}

#[test]
fn cycles_repeat_a_set_number_of_times_or_to_a_distance() {
    let v = vehicle(&[]);
    let one = run(&v, &testcase("route:\n  mode: drive_cycle\n  drive_cycle_file: ../drive_cycles/us06.csv\n"));
    let two = run(&v, &testcase("route:\n  mode: drive_cycle\n  drive_cycle_file: ../drive_cycles/us06.csv\n  repeat: 2\n"));
    assert_eq!((one.steps, two.steps), (6000, 12_000));
    assert_eq!(two.stop, StopReason::CycleComplete);
    assert!((two.distance_km() - 2.0 * one.distance_km()).abs() < 1e-9);
    let far = run(&v, &testcase("route:\n  mode: drive_cycle\n  drive_cycle_file: ../drive_cycles/us06.csv\n  distance_km: 30\n"));
    assert_eq!(far.stop, StopReason::DistanceReached);
    assert!(far.distance_km() >= 30.0 && far.distance_km() < 30.01);
}

#[test]
fn an_elevation_profile_costs_exactly_m_g_dh() {
    let dir = tempfile::tempdir().unwrap();
    let mut csv = String::from("time_s,speed_kmh,elevation_m\n");
    for t in 0..=600 {
        csv.push_str(&format!("{t},54,{}\n", 0.02 * 15.0 * f64::from(t)));
    }
    std::fs::write(dir.path().join("hill.csv"), csv).unwrap();
    let t = parse_testcase(b"testcase:\n  name: hill\nroute:\n  mode: drive_cycle\n  drive_cycle_file: hill.csv\n", "hill.yaml", dir.path(), &fs()).unwrap();
    let r = run(&vehicle(&[]), &t);
    let rise_m = 0.02 * 15.0 * 600.0;
    let exact = (1500.0 + 75.0 * 0.0) * G_MS2 * rise_m;
    assert!((r.ledger.grade_j - exact).abs() / exact < 1e-9, "{} vs {exact}", r.ledger.grade_j);
}

#[test]
fn ac_charging_fills_the_pack_through_its_efficiency() {
    let v = vehicle(&[("soc_init: 0.9", "soc_init: 0.3")]);
    let t = testcase("route:\n  mode: parametric\n  distance_km: 1\n  target_speed_kmh: 0\nsimulation:\n  max_duration_s: 3600\ncharging:\n  enabled: true\n  mode: ac\n  start_s: 0\n  end_s: 3600\n");
    let r = run(&v, &t);
    let l = &r.ledger;
    assert!(l.charge_j > 0.9 * 6840.0 * 3600.0, "{}", l.charge_j);
    assert!((l.charger_input_j * 0.95 - l.charge_j - l.charge_refused_j).abs() < 1e-6 * l.charge_j);
    assert!(r.last().soc > 0.3 + 0.9 * 6.84 / 60.0 * 0.9);
    let [a, b] = l.balance_residuals();
    assert!(a < 1e-9 && b < 1e-9);
}

#[test]
fn a_range_test_runs_until_soc_min() {
    let v = vehicle(&[("capacity_kwh: 60", "capacity_kwh: 3"), ("soc_init: 0.9", "soc_init: 0.9")]);
    let t = testcase("route:\n  mode: drive_cycle\n  drive_cycle_file: ../drive_cycles/wltc_class3b.csv\n  range_test: true\n");
    let r = run(&v, &t);
    assert_eq!(r.stop, StopReason::SocMin);
    let expected_km = 0.85 * 3.0 / (r.ledger.battery_internal_j() / 3.6e6) * r.distance_km();
    assert!((r.distance_km() - expected_km).abs() / expected_km < 1e-3, "{} vs {expected_km}", r.distance_km());
    assert!(r.cycle_passes.unwrap() > 1.0);
    assert_eq!(r.record_stride, 10, "range tests record at 1 Hz");
}
