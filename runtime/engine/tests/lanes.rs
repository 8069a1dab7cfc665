//! The lane engine (`sim::lanes::run_cases`) gives every case the
//! summary-only scalar run's figures to the bit: a grid of case-A
//! variants on WLTC class 3b (four lanes, then a short group), one case
//! off the common path (components regen: scalar from the start) and one
//! whose lane leaves mid-run (a discharge limit that binds: run again on
//! the scalar engine).

use std::path::{Path, PathBuf};
use vehron_config::*;
use vehron_engine::sim::lanes::{lane_ready, run_cases};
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

#[test]
fn lanes_give_the_scalar_figures_to_the_bit() {
    let fs = Filesystem { packaged: None };
    let a = load_vehicle(&root().join("resources/vehicles/case_a_compact_fastback_84kwh.yaml"), &fs).unwrap();
    let t = load_testcase(&root().join("resources/testcases/wltc_class3b.yaml"), &fs).unwrap();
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
    let refs: Vec<&VehicleConfig> = cases.iter().collect();
    let ready = |v: &VehicleConfig| lane_ready(&Simulation::new(v, &t, &NativeSlots).unwrap());
    assert!(!ready(&cases[3]) && ready(&cases[0]) && ready(&cases[6]), "the fallback cases are where the test says");
    let lanes = run_cases(&refs, &t, &NativeSlots);
    assert_eq!(lanes.len(), cases.len());
    for (i, (v, lane)) in cases.iter().zip(lanes).enumerate() {
        let scalar = Simulation::new(v, &t, &NativeSlots).unwrap().run(Recorder::none(), &mut |_, _| {}).unwrap();
        let lane = lane.unwrap().unwrap();
        assert_eq!(summary_figures(&lane), summary_figures(&scalar), "case {i}");
    }
}
