//! The cases of small sweeps, exactly, in order.

use crate::load;
use vehron_sweep::{CaseSource, PreparedCase, SweptValue};

fn numbers(c: &PreparedCase) -> Vec<f64> {
    c.values.iter().map(|v| if let SweptValue::Number(x) = v { *x } else { panic!("{v:?}") }).collect()
}

#[test]
fn grid_runs_the_last_parameter_fastest() {
    let s = load("grid.yaml").unwrap();
    assert_eq!(s.len(), 30);
    assert_eq!(s.parameter_names(), ["battery.capacity_kwh", "environment.ambient_temp_c"]);
    let mut expected = Vec::new();
    for kwh in [60.0, 70.0, 80.0] {
        for k in 0..10 {
            expected.push(vec![kwh, -10.0 + 5.0 * f64::from(k)]);
        }
    }
    let cases: Vec<PreparedCase> = (0..30).map(|i| s.prepare(i).unwrap()).collect();
    assert_eq!(cases.iter().map(numbers).collect::<Vec<_>>(), expected);
    assert_eq!(cases.iter().map(|c| c.id.as_str()).take(3).collect::<Vec<_>>(), ["c00", "c01", "c02"]);
    assert_eq!(cases[29].id, "c29");
    for (i, c) in cases.iter().enumerate() {
        assert_eq!(c.index, i as u64);
        assert_eq!(c.vehicle.battery.capacity_kwh, expected[i][0], "the value reaches the loaded vehicle");
        assert_eq!(c.testcase.environment.ambient_temp_c, expected[i][1], "and the loaded testcase");
        assert_eq!(c.vehicle_label, "../../../resources/vehicles/case_a_compact_fastback_84kwh.yaml");
        assert_eq!(c.testcase_label, "../../../resources/testcases/wltc_class3b.yaml");
    }
    // The same index gives the same case, whatever was prepared before.
    assert_eq!(numbers(&s.prepare(17).unwrap()), vec![70.0, 25.0]);
    assert!(s.prepare(30).err().unwrap().contains("does not exist"));
}

#[test]
fn zip_takes_the_kth_value_of_each_and_holds_single_values() {
    let s = load("zip.yaml").unwrap();
    assert_eq!(s.len(), 3);
    assert_eq!(s.parameter_names(), ["battery.capacity_kwh", "environment.ambient_temp_c", "vehicle.mass_kg"]);
    let got: Vec<Vec<f64>> = (0..3).map(|i| numbers(&s.prepare(i).unwrap())).collect();
    assert_eq!(got, [[60.0, 0.0, 1900.0], [70.0, 10.0, 1900.0], [80.0, 20.0, 1900.0]]);
    assert_eq!(s.prepare(2).unwrap().vehicle.body.mass_kg, 1900.0);
}

#[test]
fn lhs_puts_one_sample_in_each_stratum_of_each_range_and_follows_the_seed() {
    let s = load("lhs.yaml").unwrap();
    assert_eq!(s.len(), 10);
    let samples: Vec<Vec<f64>> = (0..10).map(|i| numbers(&s.prepare(i).unwrap())).collect();
    for (j, (from, to)) in [(60.0, 80.0), (-10.0, 35.0)].into_iter().enumerate() {
        let mut strata: Vec<usize> = samples.iter().map(|v| ((v[j] - from) / (to - from) * 10.0).floor() as usize).collect();
        strata.sort();
        assert_eq!(strata, (0..10).collect::<Vec<_>>(), "parameter {j}: {samples:?}");
    }
    let c = s.prepare(3).unwrap();
    assert_eq!(c.vehicle.battery.capacity_kwh, samples[3][0]);
    assert_eq!(c.testcase.environment.ambient_temp_c, samples[3][1]);
    // Another load (another machine, another shard) draws the same points.
    let again = load("lhs.yaml").unwrap();
    assert_eq!((0..10).map(|i| numbers(&again.prepare(i).unwrap())).collect::<Vec<_>>(), samples);
}

#[test]
fn vehicles_vary_slowest_then_testcases_then_parameters() {
    let s = load("two_of_each.yaml").unwrap();
    let short = |label: &str| std::path::Path::new(label).file_stem().unwrap().to_string_lossy().into_owned();
    let got: Vec<(String, String, String, f64)> = (0..s.len())
        .map(|i| {
            let c = s.prepare(i).unwrap();
            (c.id.clone(), short(&c.vehicle_label), short(&c.testcase_label), numbers(&c)[0])
        })
        .collect();
    let (a, d) = ("case_a_compact_fastback_84kwh", "case_d_city_hatchback_52kwh");
    let expected =
        [(a, "wltc_class3b", 60.0), (a, "wltc_class3b", 70.0), (a, "midc", 60.0), (a, "midc", 70.0), (d, "wltc_class3b", 60.0), (d, "wltc_class3b", 70.0), (d, "midc", 60.0), (d, "midc", 70.0)];
    let expected: Vec<(String, String, String, f64)> = expected.iter().enumerate().map(|(i, (v, t, x))| (format!("c{i}"), v.to_string(), t.to_string(), *x)).collect();
    assert_eq!(got, expected);
    assert_eq!(s.prepare(6).unwrap().vehicle.body.name, load_vehicle_name("case_d_city_hatchback_52kwh"));
}

fn load_vehicle_name(stem: &str) -> String {
    let path = format!("../../resources/vehicles/{stem}.yaml");
    vehron_config::load_vehicle(std::path::Path::new(&path), &vehron_config::Filesystem { packaged: None }).unwrap().body.name
}
