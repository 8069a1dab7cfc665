//! Bad sweep files: each problem located in the sweep file (or, when it
//! is the base file's own, in the base file), all reported together,
//! before any case runs.

use crate::refusal;

const RANGE_FORMS: &str = "a range is `{from: -10, to: 35, step: 5}` (from, from + step, ... up to to) or `{from: 60, to: 80, n: 5}` (n evenly spaced values)";

#[test]
fn an_unknown_key_gets_the_closest_declared_one() {
    assert_eq!(
        refusal("hostile/unknown_path.yaml"),
        "error: ../../tests/fixtures/sweep/hostile/unknown_path.yaml:6:5: sweep.parameters.battery.capacity_kw: `battery.capacity_kw` is not a key of the vehicle or the testcase file\n  hint: did you mean `battery.capacity_kwh`?"
    );
}

#[test]
fn a_value_of_the_wrong_type_is_located_at_its_list_item_with_the_loaders_message() {
    assert_eq!(
        refusal("hostile/type_mismatch.yaml"),
        "error: ../../tests/fixtures/sweep/hostile/type_mismatch.yaml:6:32: sweep.parameters.battery.capacity_kwh: expected a number, found `seventy` (in 2 of 6 cases: c2, c3)\n  hint: Energy from SoC 1 to 0 (∫ OCV dQ); sets capacity_ah by default"
    );
}

#[test]
fn a_value_out_of_range_is_reported_once_for_every_case_it_fails() {
    assert_eq!(
        refusal("hostile/out_of_range.yaml"),
        "error: ../../tests/fixtures/sweep/hostile/out_of_range.yaml:6:29: sweep.parameters.battery.soc_min: expected a number in 0..=1, found 1.5 (in 4 of 8 cases: c4, c5, c6, c7)\n  hint: Lowest usable state of charge"
    );
}

#[test]
fn an_error_of_the_base_file_stays_located_in_the_base_file() {
    assert_eq!(
        refusal("hostile/broken_base.yaml"),
        "error: ../../tests/fixtures/sweep/hostile/broken_vehicle.yaml:52:12: vehicle.mass_kg: expected a number in 50..=100000, found -5 (in all 3 cases)\n  hint: Kerb mass; 50 kg..100 t spans a light quadricycle to a heavy truck"
    );
}

#[test]
fn a_billion_cases_are_refused_with_the_product_and_the_limit() {
    assert_eq!(
        refusal("hostile/billion.yaml"),
        "error: ../../tests/fixtures/sweep/hostile/billion.yaml:5:3: sweep.parameters: the sweep makes 1000000000 cases (1 vehicle × 1 testcase × 1000 battery.capacity_kwh × 1000 vehicle.mass_kg × 1000 environment.ambient_temp_c); the limit is 1000000\n  hint: split the study into several sweep files, use fewer values, or cover the space with `combine: {sample: {method: lhs, n: 1000}}`"
    );
}

#[test]
fn empty_lists_are_refused_together() {
    assert_eq!(
        refusal("hostile/empty_lists.yaml"),
        "error: ../../tests/fixtures/sweep/hostile/empty_lists.yaml:4:14: sweep.testcases: the list is empty\n  hint: name at least one file, for example `testcases: [testcases/wltc.yaml]`\n\
         error: ../../tests/fixtures/sweep/hostile/empty_lists.yaml:6:27: sweep.parameters.battery.capacity_kwh: the list is empty\n  hint: give at least one value, or remove the parameter\n2 errors"
    );
}

#[test]
fn zip_needs_lists_of_one_length() {
    assert_eq!(
        refusal("hostile/zip_mismatch.yaml"),
        "error: ../../tests/fixtures/sweep/hostile/zip_mismatch.yaml:7:33: sweep.parameters.environment.ambient_temp_c: has 10 values but `battery.capacity_kwh` (line 6) has 3\n  hint: under `combine: zip` case k takes the k-th value of every parameter, so every list and range needs the same length (a single value is used in every case)"
    );
}

#[test]
fn a_duplicate_key_names_both_lines() {
    assert_eq!(
        refusal("hostile/duplicate_key.yaml"),
        "error: ../../tests/fixtures/sweep/hostile/duplicate_key.yaml:7:5: duplicate key `battery.capacity_kwh` (first given at line 6)\n  hint: keep one of the two entries; YAML does not allow repeated keys"
    );
}

#[test]
fn every_bad_range_is_reported_at_its_own_key() {
    let f = "error: ../../tests/fixtures/sweep/hostile/bad_ranges.yaml";
    let step_hint = "  hint: `step` is the distance between values; ranges run upwards from `from` to `to`";
    let expected = [
        format!("{f}:6:52: sweep.parameters.battery.capacity_kwh.step: expected a number > 0, found 0\n{step_hint}"),
        format!("{f}:7:51: sweep.parameters.vehicle.mass_kg.step: expected a number > 0, found -50\n{step_hint}"),
        format!("{f}:8:48: sweep.parameters.environment.ambient_temp_c.to: `to` (-10) is below `from` (35)\n  hint: ranges run upwards: swap `from` and `to`"),
        format!("{f}:9:45: sweep.parameters.payload.cargo_kg.n: expected a whole number in 1..=1000000, found 0\n  hint: `n` is how many evenly spaced values, both ends included"),
        format!("{f}:10:29: sweep.parameters.battery.soc_min.from: expected a number, found `low`"),
        format!("{f}:11:57: sweep.parameters.motor.peak_power_kw.n: give `step` or `n`, not both\n  hint: {RANGE_FORMS}"),
        format!("{f}:12:22: sweep.parameters.battery.soc_max: the range has neither `step` nor `n`\n  hint: {RANGE_FORMS}"),
        "7 errors".to_string(),
    ];
    assert_eq!(refusal("hostile/bad_ranges.yaml"), expected.join("\n"));
}

#[test]
fn unknown_keys_of_the_sweep_file_get_suggestions() {
    let f = "error: ../../tests/fixtures/sweep/hostile/unknown_keys.yaml";
    let expected = [
        format!("{f}:6:46: sweep.parameters.battery.capacity_kwh.stp: unknown key `stp`\n  hint: did you mean `step`?"),
        format!("{f}:8:23: sweep.outputs.packages: expected one of `none`, `failed`, `all`, found \"some\"\n  hint: did you mean `none`?"),
        format!("{f}:7:3: sweep.combin: unknown key `combin`\n  hint: did you mean `combine`?"),
        "3 errors".to_string(),
    ];
    assert_eq!(refusal("hostile/unknown_keys.yaml"), expected.join("\n"));
}

#[test]
fn a_missing_base_file_is_located_at_its_listing() {
    assert_eq!(
        refusal("hostile/missing_file.yaml"),
        "error: ../../tests/fixtures/sweep/hostile/missing_file.yaml:3:14: sweep.vehicles: file `nowhere.yaml` not found (looked for ../../tests/fixtures/sweep/hostile/nowhere.yaml)\n  hint: paths are relative to the sweep file's folder; a packaged vehicle is named without a folder (`vehron list-examples` lists them)"
    );
}

#[test]
fn sampling_takes_ranges_and_at_least_one_sample() {
    let f = "error: ../../tests/fixtures/sweep/hostile/sample_misuse.yaml";
    let expected = [
        format!("{f}:8:38: sweep.combine.sample.n: expected a whole number in 1..=1000000, found 0\n  hint: the number of samples"),
        format!("{f}:6:27: sweep.parameters.battery.capacity_kwh: a list cannot be sampled\n  hint: under `combine: sample` give a range `{{from: .., to: ..}}` (the sampler picks the values), or one fixed value"),
        format!("{f}:7:53: sweep.parameters.environment.ambient_temp_c.step: `step` has no place under `combine: sample`\n  hint: the sampler places the values: give only `from` and `to`"),
        "3 errors".to_string(),
    ];
    assert_eq!(refusal("hostile/sample_misuse.yaml"), expected.join("\n"));
}

#[test]
fn files_that_are_not_sweeps_are_refused_whole() {
    let dir = std::env::temp_dir().join(format!("vehron-sweep-hostile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cases = [
        ("", "the file is empty"),
        ("vehicle:\n  name: x\n", "unknown key `vehicle`"),
        ("sweep: [1, 2]\n", "sweep: expected a mapping, found a list"),
        ("sweep:\n  name: n\n  vehicles: [a.yaml]\n", "sweep.testcases: required key `testcases` is missing"),
        ("sweep:\n  name: n\n  vehicles: [{a: 1}]\n  testcases: t.yaml\n", "sweep.vehicles: expected a file path, found a mapping"),
        ("sweep:\n  name: n\n  vehicles: [a.yaml, a.yaml]\n  testcases: t.yaml\n", "`a.yaml` is listed twice (first at line 3)"),
        ("sweep:\n  name: n\n  vehicles: a.yaml\n  testcases: t.yaml\n  combine: grdi\n", "hint: did you mean `grid`?"),
        ("sweep:\n  name: n\n  vehicles: a.yaml\n  testcases: t.yaml\n  parameters: {battery.capacity_kwh: [[1]]}\n", "expected a number, a text or true/false, found a list"),
        (
            "sweep:\n  name: n\n  vehicles: a.yaml\n  testcases: t.yaml\n  parameters: {battery.capacity_kwh: {from: 0, to: 1e300, step: 1}}\n",
            "the range has 1e300 values; a sweep has at most 1000000 cases",
        ),
        (
            "sweep:\n  name: n\n  vehicles: a.yaml\n  testcases: t.yaml\n  parameters: {battery.capacity_kwh: [1], vehicle.battery.capacity_kwh: [2]}\n",
            "sets the same key as `battery.capacity_kwh` (line 5)",
        ),
        (
            "sweep:\n  name: n\n  vehicles: a.yaml\n  testcases: t.yaml\n  parameters: {battery.capacity_kwh: 70}\n  combine: {sample: {n: 5}}\n",
            "6:12: sweep.combine: `sample` needs at least one parameter with a range",
        ),
        ("sweep:\n  name: n\n  vehicles: a.yaml\n  testcases: t.yaml\n  combine: sample\n", "sweep.combine: `sample` needs its settings"),
    ];
    for (i, (text, expected)) in cases.iter().enumerate() {
        let path = dir.join(format!("s{i}.yaml"));
        std::fs::write(&path, text).unwrap();
        let e = vehron_sweep::Sweep::load(&path, &vehron_config::Filesystem { packaged: None }).err().unwrap_or_else(|| panic!("{text:?} loaded")).to_string();
        assert!(e.contains(expected), "{text:?}:\n{e}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_pair_check_runs_on_every_case_and_its_refusals_are_grouped() {
    use vehron_config::{TestcaseConfig, VehicleConfig};
    let check = |v: &VehicleConfig, _: &TestcaseConfig| {
        if v.battery.capacity_kwh > 75.0 {
            Err("error: car.yaml:9:3: battery.capacity_kwh: too big for this test\n  hint: use a smaller pack".to_string())
        } else {
            Ok(())
        }
    };
    let fs = vehron_config::Filesystem { packaged: None };
    let e = vehron_sweep::Sweep::load_checked(&crate::fixture("grid.yaml"), &fs, &check).err().unwrap().to_string();
    assert_eq!(
        e,
        "error: ../../tests/fixtures/sweep/grid.yaml: the vehicle and testcase cannot run together: car.yaml:9:3: battery.capacity_kwh: too big for this test; hint: use a smaller pack (in 10 of 30 cases: c20, c21, c22, c23, c24, …)"
    );
    assert!(vehron_sweep::Sweep::load_checked(&crate::fixture("grid.yaml"), &fs, &|_, _| Ok(())).is_ok());
}

#[test]
fn the_engines_planning_refuses_a_pair_before_anything_runs() {
    let fs = vehron_config::Filesystem { packaged: None };
    let plan = |v: &vehron_config::VehicleConfig, t: &vehron_config::TestcaseConfig| vehron_engine::Plan::new(v, t).map(|_| ());
    let e = vehron_sweep::Sweep::load_checked(&crate::fixture("short_tau.yaml"), &fs, &plan).err().unwrap().to_string();
    assert!(e.starts_with("error: ../../tests/fixtures/sweep/short_tau.yaml: the vehicle and testcase cannot run together: "), "{e}");
    assert!(e.contains("case_a_compact_fastback_84kwh.yaml: thermal.coolant_tau_s: must be > 10 s, found 0.05 s"), "{e}");
    assert!(e.ends_with("(in 1 of 2 cases: c1)"), "{e}");
}

#[test]
fn a_sweep_far_too_large_says_so_with_its_other_errors() {
    let dir = std::env::temp_dir().join(format!("vehron-sweep-large-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = "sweep:\n  name: x\n  vehicles: a.yaml\n  testcases: b.yaml\n  combin: zip\n  parameters:\n    battery.capacity_kwh: {from: 1, to: 1001, step: 1}\n    vehicle.mass_kg: {from: 1001, to: 2000, step: 1}\n    battery.soc_mn: [0.1]\n";
    std::fs::write(dir.join("s.yaml"), text).unwrap();
    let e = vehron_sweep::Sweep::load(&dir.join("s.yaml"), &vehron_config::Filesystem { packaged: None }).err().unwrap();
    let lines: Vec<String> = e.errors().map(|d| format!("{}:{}: {}", d.pos.unwrap().line, d.yaml_path, d.message)).collect();
    assert_eq!(
        lines,
        [
            "9:sweep.parameters.battery.soc_mn: `battery.soc_mn` is not a key of the vehicle or the testcase file",
            "5:sweep.combin: unknown key `combin`",
            "6:sweep.parameters: the sweep makes 1001000 cases (1 vehicle × 1 testcase × 1001 battery.capacity_kwh × 1000 vehicle.mass_kg); the limit is 1000000",
        ]
    );
    let _ = std::fs::remove_dir_all(&dir);
}
