//! Files in VEHRON 0.2.2's format load unchanged: our own fixtures in
//! `tests/fixtures/vehron_format/` use every section and key VEHRON's
//! sample files use, so nothing outside the repository is needed.

use std::path::{Path, PathBuf};
use vehron_config::*;

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/vehron_format")
}

fn fs() -> Filesystem<'static> {
    Filesystem { packaged: None }
}

fn warning_paths(warnings: &[Diagnostic]) -> Vec<String> {
    warnings.iter().map(|w| w.yaml_path.clone()).collect()
}

#[test]
fn vehron_vehicle_loads_with_a_warning_for_each_inert_key() {
    let sedan = load_vehicle(&fixtures().join("midsize_sedan.yaml"), &fs()).unwrap();
    assert_eq!(sedan.body.mass_kg, 1720.0);
    assert_eq!(sedan.body.primary_reduction_ratio * sedan.body.secondary_reduction_ratio, 3.2 * 2.9);
    assert_eq!(sedan.battery_choice, BatteryChoice::Rint);
    assert_eq!(sedan.tyre.tyre_size, "225/50R18");
    let texts: Vec<String> = sedan.warnings.iter().map(|w| w.to_string()).collect();
    assert!(texts.iter().any(|t| t.contains("motor.map_file: ignored because motor.model is `analytical`")), "{texts:#?}");
    let paths = warning_paths(&sedan.warnings);
    let inert = [
        "battery.thermal_mass_kjk",
        "hvac.cabin_heat_capacity_kjpk",
        "hvac.air_exchange_ach",
        "hvac.hvac_cop",
        "hvac.setpoint_c",
        "regen",
        "controls",
        "thermal.battery_cooling_kw",
        "thermal.battery_heating_kw",
        "metadata",
    ];
    for key in inert {
        assert!(paths.iter().any(|p| p == key), "no warning for {key}: {texts:#?}");
    }
    // Only the inert keys warn: every other key of the file has an effect
    // (`road_load: {model: steady_state}` is read, so it does not warn).
    assert_eq!(paths.len(), inert.len() + 1, "unexpected warnings: {texts:#?}");
    assert!(!paths.iter().any(|p| p.starts_with("road_load")), "{texts:#?}");
}

#[test]
fn python_external_model_is_refused_with_the_component_hint() {
    let e = load_vehicle(&fixtures().join("python_battery.yaml"), &fs()).unwrap_err();
    let t = e.to_string();
    assert!(t.contains("battery.external_module_path: `plugins/my_cell_model.py` is not a WebAssembly component"), "{t}");
    assert!(t.contains("docs/writing-a-model.md"), "{t}");
    for key in ["max_charge_power_w", "resume_charge_soc", "trigger_charge_soc"] {
        assert!(t.contains(&format!("unknown key `{key}`")), "{key}: {t}");
    }
}

#[test]
fn vehron_testcases_load_and_find_their_cycle() {
    let town = load_testcase(&fixtures().join("town_loop.yaml"), &fs()).unwrap();
    let cycle = town.cycle.as_ref().expect("a drive-cycle route reads its CSV");
    assert_eq!(cycle.time_s.len(), 12);
    assert_eq!(cycle.duration_s(), 100.0);
    assert!(town.inputs.iter().any(|f| f.role == "drive_cycle" && f.display.ends_with("data/drive_cycles/town_loop.csv")), "{:?}", town.inputs.iter().map(|f| &f.display).collect::<Vec<_>>());
    assert_eq!(warning_paths(&town.warnings), ["outputs"]);

    let motorway = load_testcase(&fixtures().join("motorway_110kmh.yaml"), &fs()).unwrap();
    assert!(motorway.cycle.is_none());
    assert_eq!(motorway.route.target_speed_kmh, 110.0);
    assert_eq!(motorway.max_duration_s(), 1500.0);
    assert_eq!(motorway.rates.hvac, 20, "VEHRON files carry no rate divisors: the defaults apply");
    assert_eq!(warning_paths(&motorway.warnings), ["outputs"]);
}

#[test]
fn vehicle_passed_as_testcase_is_named() {
    let e = load_testcase(&fixtures().join("midsize_sedan.yaml"), &fs()).unwrap_err();
    assert!(e.to_string().contains("this is not a testcase file"), "{e}");
}
