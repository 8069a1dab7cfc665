//! The lane engine (`sim::lanes::run_cases`) gives every case the
//! summary-only scalar run's figures to the bit: a grid of case-A
//! variants on WLTC class 3b (four lanes, then a short group), one case
//! off the common path (components regen: scalar from the start) and one
//! whose lane leaves mid-run (a discharge limit that binds: run again on
//! the scalar engine); and packs of other sizes, resistances, initial
//! SoCs and voltage windows stepping in lanes beside packs that step
//! through their own slot (an ECM, a tabled Rint).

use std::path::{Path, PathBuf};
use vehron_config::*;
use vehron_engine::sim::lanes::{lane_ready, pack_in_lanes, run_cases_by_path, CasePath};
use vehron_engine::*;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// As `summary_only.rs`: everything of a result but its rows, as text
/// (`{:?}` prints each float in its shortest round-trip form).
fn summary_figures(r: &RunResult) -> String {
    format!(
        "{:?}\n{:?}\n{:?}\n{:?}\n{} {} {} {} {:?} {}\n{:?}\n{:?}\n{:?}",
        r.ledger, r.initial, r.last, r.stop, r.soc_initial, r.steps, r.charge_steps, r.idle_steps, r.cycle_passes, r.record_stride, r.warnings, r.modules, r.extra_columns
    )
}

fn wltc() -> TestcaseConfig {
    load_testcase(&root().join("resources/testcases/wltc_class3b.yaml"), &Filesystem { packaged: None }).unwrap()
}

/// Every case through the lane engine and alone through the scalar one:
/// the same figures, case by case; the path each case took.
fn assert_scalar_figures(cases: &[VehicleConfig], t: &TestcaseConfig) -> Vec<CasePath> {
    let refs: Vec<&VehicleConfig> = cases.iter().collect();
    let lanes = run_cases_by_path(&refs, t, &NativeSlots);
    assert_eq!(lanes.len(), cases.len());
    let mut paths = Vec::new();
    for (i, (v, (lane, path))) in cases.iter().zip(lanes).enumerate() {
        let scalar = Simulation::new(v, t, &NativeSlots).unwrap().run(Recorder::none(), &mut |_, _| {}).unwrap();
        let lane = lane.unwrap().unwrap();
        assert_eq!(summary_figures(&lane), summary_figures(&scalar), "case {i}");
        paths.push(path);
    }
    paths
}

#[test]
fn lanes_give_the_scalar_figures_to_the_bit() {
    let fs = Filesystem { packaged: None };
    let a = load_vehicle(&root().join("resources/vehicles/case_a_compact_fastback_84kwh.yaml"), &fs).unwrap();
    let t = wltc();
    let mut cases = Vec::new();
    for mass_kg in [1500.0, 1900.0, 2300.0] {
        for other_w in [0.0, 750.0, 1500.0] {
            let mut v = a.clone();
            v.body.mass_kg = mass_kg;
            v.aux_loads.other_w = other_w;
            cases.push(v);
        }
    }
    let mut components = a.clone();
    components.motor.regen_path = RegenPath::Components;
    cases.insert(3, components);
    let mut limited = a.clone();
    limited.battery.max_discharge_rate_c = 0.4;
    cases.insert(6, limited);
    let ready = |v: &VehicleConfig| lane_ready(&Simulation::new(v, &t, &NativeSlots).unwrap());
    assert!(!ready(&cases[3]) && ready(&cases[0]) && ready(&cases[6]), "the fallback cases are where the test says");
    let paths = assert_scalar_figures(&cases, &t);
    assert_eq!((paths[3], paths[6]), (CasePath::Scalar, CasePath::Rerun));
    assert_eq!(paths.iter().filter(|&&p| p == CasePath::Lanes).count(), 9, "the grid runs to its stop in lanes: {paths:?}");
}

/// Case A with its battery lines replaced (`(from, to)` pairs of its
/// text), loaded as a file is, so the derived values (capacity_ah, the
/// current limits) follow.
fn case_a_with(edits: &[(&str, &str)]) -> VehicleConfig {
    let dir = root().join("resources/vehicles");
    let mut text = std::fs::read_to_string(dir.join("case_a_compact_fastback_84kwh.yaml")).unwrap();
    for (from, to) in edits {
        assert!(text.contains(from), "case A has `{from}`");
        text = text.replacen(from, to, 1);
    }
    parse_vehicle(text.as_bytes(), "case_a.yaml", &dir, &Filesystem { packaged: None }).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn packs_stepped_in_lanes_give_the_scalar_figures_to_the_bit() {
    use CasePath::{Lanes, Rerun, Scalar};
    let t = wltc();
    // Each case with the path it must take.
    let mut cases: Vec<(VehicleConfig, CasePath)> = Vec::new();
    for (capacity, resistance, soc_high) in [("60.0", "0.05", "0.979"), ("84.0", "0.1", "0.98"), ("100.0", "0.3", "0.979")] {
        // 0.0502 reaches soc_min within the cycle, where the stated
        // discharge limit binds (the lane leaves); soc_max itself turns
        // regen off and states no charge, which binds nothing.
        for (soc, path) in [("0.3", Lanes), ("0.6", Lanes), ("0.0502", Rerun), (soc_high, Lanes)] {
            let edits = [
                ("  capacity_kwh: 84.0\n", format!("  capacity_kwh: {capacity}\n")),
                ("  internal_resistance_ohm: 0.1\n", format!("  internal_resistance_ohm: {resistance}\n")),
                ("  soc_init: 0.95\n", format!("  soc_init: {soc}\n")),
            ];
            cases.push((case_a_with(&edits.each_ref().map(|(a, b)| (*a, b.as_str()))), path));
        }
    }
    // Voltage windows, in lanes beside packs without one: wide (it never
    // binds) and with a ceiling 3 V over the OCV (a 30 A charge limit).
    let windowed = |max_v: &str| case_a_with(&[("  soc_max: 0.98\n", &*format!("  soc_max: 0.98\n  min_voltage_v: 600.0\n  max_voltage_v: {max_v}\n"))]);
    cases.insert(1, (windowed("760.0"), Lanes));
    cases.insert(6, (windowed("700.0"), Rerun));
    // Packs that step through their own slot, grouped apart: tabled
    // Rints; and an ECM, whose model channels keep it off the common path.
    let table = |name: &str, values: &str| {
        let line = format!("  soc_max: 0.98\n  params:\n    {name}: {{ axes: [{{ name: temperature, unit: K, points: [250.0, 320.0] }}], values: {values} }}\n");
        case_a_with(&[("  soc_max: 0.98\n", &*line)])
    };
    cases.insert(2, (table("r0_table_ohm", "[0.15, 0.08]"), Lanes));
    cases.insert(9, (table("max_discharge_current_table_a", "[300.0, 400.0]"), Lanes));
    cases.insert(12, (case_a_with(&[("  model: rint\n", "  model: ecm_2rc\n")]), Scalar));
    let sim = |v: &VehicleConfig| Simulation::new(v, &t, &NativeSlots).unwrap();
    let in_lanes: Vec<bool> = cases.iter().map(|(v, _)| pack_in_lanes(&sim(v))).collect();
    assert_eq!(in_lanes.iter().filter(|&&b| !b).count(), 3, "the tabled packs and the ECM step through their slots: {in_lanes:?}");
    assert!(!in_lanes[2] && !in_lanes[9] && !in_lanes[12]);
    let (vehicles, expected): (Vec<VehicleConfig>, Vec<CasePath>) = cases.into_iter().unzip();
    assert_eq!(assert_scalar_figures(&vehicles, &t), expected);
}
