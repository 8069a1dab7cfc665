//! A case's config is the config a hand-edited copy of the base files
//! loads to: the values go through the same loader, not around it.

use crate::{fixture, load};
use vehron_config::emit::to_yaml;
use vehron_config::{load_testcase, load_vehicle, Filesystem};
use vehron_sweep::CaseSource;

#[test]
fn a_case_equals_the_hand_edited_files() {
    let case = load("edited_by_sweep.yaml").unwrap().prepare(0).unwrap();
    let fs = Filesystem { packaged: None };
    let vehicle = load_vehicle(&fixture("edited/case_a_72kwh.yaml"), &fs).unwrap();
    let testcase = load_testcase(&fixture("edited/wltc_minus5c.yaml"), &fs).unwrap();

    // The same resolved YAML, every default filled...
    assert_eq!(to_yaml(&case.vehicle.resolved_json()), to_yaml(&vehicle.resolved_json()));
    assert_eq!(case.vehicle.body.rotating_mass_factor, 1.05, "a key the base file lacks is added");
    // ...and the same config, but for the record of which file was read.
    let mut swept = case.vehicle.clone();
    swept.inputs = vehicle.inputs.clone();
    assert_eq!(swept, vehicle);

    // The copy names the drive cycle by another relative path; the cycle
    // itself is the same.
    assert_eq!(case.testcase.cycle, testcase.cycle);
    let mut swept = case.testcase.clone();
    swept.inputs = testcase.inputs.clone();
    swept.route.drive_cycle_file = testcase.route.drive_cycle_file.clone();
    assert_eq!(to_yaml(&swept.resolved_json()), to_yaml(&testcase.resolved_json()));
    assert_eq!(swept, testcase);
    assert_eq!((swept.environment.ambient_temp_c, swept.payload.cargo_kg), (-5.0, 150.0));
}

#[test]
fn the_base_file_itself_is_recorded_as_the_cases_input() {
    let case = load("edited_by_sweep.yaml").unwrap().prepare(0).unwrap();
    let base = std::fs::read("../../resources/vehicles/case_a_compact_fastback_84kwh.yaml").unwrap();
    assert_eq!(case.vehicle.inputs[0].role, "vehicle");
    assert_eq!(case.vehicle.inputs[0].bytes, base);
}
