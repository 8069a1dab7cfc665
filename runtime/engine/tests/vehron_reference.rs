//! Agreement with VEHRON 0.2.2 where it is not defective (behaviour notes
//! §10): the sedan at a constant 100 km/h, from VEHRON's own sample files.

use std::path::{Path, PathBuf};
use vehron_config::*;
use vehron_engine::*;

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/reference/vehron-v0.2.2-examples")
}

fn run(vehicle: &str, testcase: &str) -> RunResult {
    let fs = Filesystem { packaged: None };
    let v = load_vehicle(&examples().join(vehicle), &fs).unwrap();
    let t = load_testcase(&examples().join(testcase), &fs).unwrap();
    Simulation::new(&v, &t, &NativeSlots).unwrap().run(vehron_engine::Recorder::in_memory(), &mut |_, _| {}).unwrap()
}

fn close(name: &str, ours: f64, theirs: f64, rel: f64) {
    let e = (ours - theirs).abs() / theirs.abs();
    assert!(e <= rel, "{name}: ours {ours} vs VEHRON {theirs} ({:.4} % off)", e * 100.0);
}

#[test]
fn sedan_flat_highway_matches_vehron_within_half_a_percent() {
    let r = run("bev_car_sedan.yaml", "flat_highway_100kmh.yaml");
    let l = &r.ledger;
    let wh = |j: f64| j / 3600.0;
    println!("steps {} km {} soc {} drive {} aux {} hvac {} net {}", r.steps, r.distance_km(), r.last().soc, wh(l.drive_j), wh(l.aux_j), wh(l.hvac_j), wh(l.net_j()));
    close("drive Wh", wh(l.drive_j), 4439.11, 0.005);
    close("aux Wh", wh(l.aux_j), 97.51, 0.005);
    close("hvac Wh", wh(l.hvac_j), 298.72, 0.005);
    close("final SoC", r.last().soc, 0.892094, 0.005);
    assert_eq!(wh(l.regen_j), 0.0);
    // per-step check values, every row at constant speed
    let row = &r.rows[100].bus;
    assert!((row.motor_torque_nm - 17.046).abs() < 5e-4, "{}", row.motor_torque_nm);
    assert!((row.motor_speed_rads - 864.32).abs() < 5e-3);
    assert!((row.motor_efficiency - 0.85551).abs() < 5e-6);
    assert!((row.p_drive_w - 17_754.45).abs() < 0.05, "{}", row.p_drive_w);
    assert_eq!(row.p_aux_w, 390.0);
}

#[test]
fn books_close_and_soc_matches_battery_energy() {
    for (v, t) in [("bev_car_sedan.yaml", "flat_highway_100kmh.yaml"), ("bev_car_sedan.yaml", "city_wltp_class3.yaml"), ("bev_reference_ioniq6.yaml", "wltp_class3b_standard.yaml")] {
        let r = run(v, t);
        let [road, dc] = r.ledger.balance_residuals();
        assert!(road < 1e-9 && dc < 1e-9, "{v} × {t}: residuals {road:e} {dc:e}");
        let fs = Filesystem { packaged: None };
        let veh = load_vehicle(&examples().join(v), &fs).unwrap();
        let soc_j = (r.soc_initial - r.last().soc) * veh.battery.capacity_kwh * 3.6e6;
        let internal = r.ledger.battery_internal_j();
        assert!((soc_j - internal).abs() / internal < 1e-3, "{v} × {t}: SoC says {soc_j} J, battery {internal} J");
    }
}
