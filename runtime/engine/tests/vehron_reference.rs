//! Agreement with VEHRON 0.2.2 where it is not defective (behaviour notes
//! §2 and §10): a file in VEHRON's format at constant speed on a level
//! road. Every expected figure is computed here from VEHRON's equations
//! (road load, reducer, analytical motor, inverter, constant aux, the
//! first cabin step), not pasted from a run, so the test says *why* the
//! numbers are what they are. The fixtures are our own, in VEHRON's format
//! (`tests/fixtures/vehron_format/`).

use std::path::{Path, PathBuf};
use vehron_config::*;
use vehron_core::{CP_AIR_JKGK, G_MS2, RHO_AIR_KGM3, RPM_TO_RADS};
use vehron_engine::*;

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/vehron_format")
}

fn load(vehicle: &str, testcase: &str) -> (VehicleConfig, TestcaseConfig) {
    let fs = Filesystem { packaged: None };
    let v = load_vehicle(&fixtures().join(vehicle), &fs).unwrap();
    let t = load_testcase(&fixtures().join(testcase), &fs).unwrap();
    (v, t)
}

fn run(v: &VehicleConfig, t: &TestcaseConfig) -> RunResult {
    Simulation::new(v, t, &NativeSlots).unwrap().run(vehron_engine::Recorder::in_memory(), &mut |_, _| {}).unwrap()
}

fn close(name: &str, ours: f64, expected: f64, rel: f64) {
    let e = (ours - expected).abs() / expected.abs();
    assert!(e <= rel, "{name}: simulated {ours} vs closed form {expected} ({:.2e} relative)", e);
}

/// One step of VEHRON's traction chain at constant speed on a level road.
struct Cruise {
    motor_torque_nm: f64,
    motor_speed_rads: f64,
    motor_efficiency: f64,
    p_drive_dc_w: f64,
}

fn cruise(v: &VehicleConfig, t: &TestcaseConfig) -> Cruise {
    let (b, m) = (&v.body, &v.motor);
    let speed_ms = t.route.target_speed_kmh / 3.6;
    let mass_kg = v.mass_kg() + t.payload_kg();
    let aero_n = 0.5 * RHO_AIR_KGM3 * b.drag_coefficient * b.frontal_area_m2 * speed_ms * speed_ms;
    let rolling_n = mass_kg * G_MS2 * v.tyre.rolling_resistance_coeff * (1.0 + 0.01 * speed_ms);
    let ratio = b.primary_reduction_ratio * b.secondary_reduction_ratio;
    let motor_torque_nm = (aero_n + rolling_n) * b.wheel_radius_m / (ratio * b.transmission_efficiency);
    let motor_speed_rads = speed_ms / b.wheel_radius_m * ratio;
    let load = motor_torque_nm / m.peak_torque_nm;
    let spin = motor_speed_rads / (m.max_speed_rpm * RPM_TO_RADS);
    let motor_efficiency = (m.base_efficiency - 0.06 * (1.0 - load) - 0.03 * spin).clamp(m.min_efficiency, m.max_efficiency);
    let p_drive_dc_w = motor_torque_nm * motor_speed_rads / motor_efficiency / m.inverter_efficiency;
    Cruise { motor_torque_nm, motor_speed_rads, motor_efficiency, p_drive_dc_w }
}

#[test]
fn constant_speed_run_matches_vehrons_equations() {
    let (v, t) = load("midsize_sedan.yaml", "motorway_110kmh.yaml");
    let r = run(&v, &t);
    let c = cruise(&v, &t);
    // Values chosen so no clip is active: the closed form is the whole story.
    assert!(c.motor_torque_nm < v.motor.peak_torque_nm && c.motor_efficiency > v.motor.min_efficiency);
    for row in r.rows.iter().skip(1) {
        let bus = &row.bus;
        close("motor torque", bus.motor_torque_nm, c.motor_torque_nm, 1e-9);
        close("motor speed", bus.motor_speed_rads, c.motor_speed_rads, 1e-9);
        close("motor efficiency", bus.motor_efficiency, c.motor_efficiency, 1e-9);
        close("DC drive power", bus.p_drive_w, c.p_drive_dc_w, 1e-9);
    }
    let a = &v.aux_loads;
    let aux_w = a.headlights_w + a.adas_w + a.infotainment_w + a.power_steering_w + a.other_w;
    let time_s = r.sim_time_s();
    close("aux energy", r.ledger.aux_j, aux_w * time_s, 1e-9);
    close("drive energy", r.ledger.drive_j, c.p_drive_dc_w * time_s, 1e-9);
    assert_eq!(r.ledger.regen_j, 0.0, "nothing to recover at constant speed");
    // The run stops on the step that reaches the distance.
    let step_m = t.route.target_speed_kmh / 3.6 * r.dt_s;
    let target_m = t.route.distance_km.unwrap() * 1000.0;
    assert!(r.last().distance_m >= target_m && r.last().distance_m < target_m + step_m + 1e-6, "{}", r.last().distance_m);
}

#[test]
fn first_cabin_step_is_the_control_law() {
    let (v, t) = load("midsize_sedan.yaml", "motorway_110kmh.yaml");
    let r = run(&v, &t);
    let (h, env) = (&v.hvac, &t.environment);
    // The cabin starts at ambient: the envelope and fresh air carry nothing,
    // sun and occupants heat it, and the controller asks for the heat that
    // relaxes it to the set-point over control_tau_s.
    let heat_capacity_jk = RHO_AIR_KGM3 * h.cabin_volume_m3 * CP_AIR_JKGK + h.interior_thermal_mass_kjk * 1000.0;
    let passive_w = env.solar_irradiance_wm2 * h.glazed_area_m2 * h.solar_transmittance + f64::from(t.payload.passengers) * h.occupant_sensible_w;
    let wanted_w = heat_capacity_jk * (h.cabin_setpoint_c - env.ambient_temp_c) / h.control_tau_s - passive_w;
    assert!(wanted_w > 0.0 && wanted_w < h.rated_power_kw * 1000.0, "a heating case inside the rating: {wanted_w}");
    close("first HVAC electrical power", r.rows[0].bus.p_hvac_w, wanted_w / h.cop_heating, 1e-9);
}

#[test]
fn books_close_and_soc_matches_battery_energy() {
    for (vehicle, testcase) in [("midsize_sedan.yaml", "motorway_110kmh.yaml"), ("midsize_sedan.yaml", "town_loop.yaml")] {
        let (v, t) = load(vehicle, testcase);
        let r = run(&v, &t);
        let [road, dc] = r.ledger.balance_residuals();
        assert!(road < 1e-9 && dc < 1e-9, "{vehicle} × {testcase}: residuals {road:e} {dc:e}");
        let soc_j = (r.soc_initial - r.last().soc) * v.battery.capacity_kwh * 3.6e6;
        let internal = r.ledger.battery_internal_j();
        assert!((soc_j - internal).abs() / internal < 1e-3, "{vehicle} × {testcase}: SoC says {soc_j} J, battery {internal} J");
    }
}

#[test]
fn town_loop_brakes_into_the_battery() {
    let (v, t) = load("midsize_sedan.yaml", "town_loop.yaml");
    let r = run(&v, &t);
    assert!(r.ledger.regen_j > 0.0, "two stops recover energy");
    assert!(r.ledger.inertia_accel_j > 0.0);
    // 1 km is more than one 100 s pass of the loop: it repeats to the distance.
    assert!(r.distance_km() >= 1.0 && r.sim_time_s() > 100.0, "{} km in {} s", r.distance_km(), r.sim_time_s());
}
