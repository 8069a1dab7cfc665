//! `vehron compare` as a user runs it: packages made by the binary from
//! small fixtures (tests/fixtures/compare/), then compared.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

fn vehron(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_vehron")).args(args).current_dir(dir).stdin(std::process::Stdio::null()).env("XDG_CACHE_HOME", dir.join(".cache")).output().expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The five packages every test compares, made once:
/// A Case A (1925 kg), B Case A at 2100 kg, C Case A with the wasm ECM
/// battery and heat pump, D Case D, E Case A at dt 0.2 s.
struct Packages {
    /// Under Cargo's per-target scratch folder (statics are never dropped,
    /// so a temporary folder would outlive the run); emptied first.
    dir: PathBuf,
    paths: Vec<String>,
}

fn packages() -> &'static Packages {
    static P: OnceLock<Packages> = OnceLock::new();
    P.get_or_init(|| {
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("compare_packages");
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let root = repo();
        let vehicles = root.join("resources/vehicles");
        let case_a = vehicles.join("case_a_compact_fastback_84kwh.yaml");
        let text = std::fs::read_to_string(&case_a).unwrap();
        assert!(text.contains("mass_kg: 1925.0"), "the fixture edit below still applies");
        // Beside the original, so its relative references (none today) keep resolving.
        let heavy = dir.as_path().join("case_a_2100kg.yaml");
        std::fs::write(&heavy, text.replacen("mass_kg: 1925.0", "mass_kg: 2100.0", 1)).unwrap();
        let short = root.join("tests/fixtures/compare/short_highway.yaml");
        let short_dt = root.join("tests/fixtures/compare/short_highway_dt02.yaml");
        let runs: [(PathBuf, &Path); 5] =
            [(case_a.clone(), &short), (heavy, &short), (vehicles.join("case_a_wasm_ecm_heat_pump.yaml"), &short), (vehicles.join("case_d_city_hatchback_52kwh.yaml"), &short), (case_a, &short_dt)];
        let mut paths = Vec::new();
        for (i, (vehicle, testcase)) in runs.iter().enumerate() {
            let out = dir.as_path().join(format!("run{i}"));
            let o = vehron(dir.as_path(), &["run", vehicle.to_str().unwrap(), testcase.to_str().unwrap(), "--output", out.to_str().unwrap(), "--quiet", "--root", root.to_str().unwrap()]);
            assert!(o.status.success(), "run {i}: {}", stderr(&o));
            let made: Vec<PathBuf> = std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().path()).collect();
            assert_eq!(made.len(), 1, "{made:?}");
            paths.push(made[0].to_str().unwrap().to_string());
        }
        Packages { dir, paths }
    })
}

fn summary(path: &str) -> Value {
    serde_json::from_str(&std::fs::read_to_string(Path::new(path).join("summary.json")).unwrap()).unwrap()
}

fn compare_json(args: &[&str]) -> Value {
    let p = packages();
    let mut all = vec!["compare"];
    all.extend_from_slice(args);
    all.push("--json");
    let o = vehron(p.dir.as_path(), &all);
    assert!(o.status.success(), "{}", stderr(&o));
    serde_json::from_str(&stdout(&o)).expect("--json prints one JSON document")
}

fn row<'a>(json: &'a Value, section: &str, key: &str) -> &'a Value {
    let rows = json["sections"][section]["rows"].as_array().unwrap_or_else(|| panic!("section {section}"));
    rows.iter().find(|r| r["key"] == key).unwrap_or_else(|| panic!("no row {key} in {section}"))
}

#[test]
fn deltas_are_the_differences_of_the_two_summaries() {
    let p = packages();
    let (a, b) = (&p.paths[0], &p.paths[1]);
    let json = compare_json(&[a, b]);
    let (sa, sb) = (summary(a), summary(b));
    assert_eq!(json["baseline"], "A");
    assert_eq!(json["packages"].as_array().unwrap().len(), 2);
    // serde_json's default float parser may land one unit in the last place
    // off when it reads a printed number back; nothing coarser passes.
    let close = |got: Option<f64>, want: f64| got.is_some_and(|g| (g - want).abs() <= 2.0 * f64::EPSILON * want.abs());
    let check = |section: &str, key: &str, va: &Value, vb: &Value| {
        let (va, vb) = (va.as_f64().unwrap(), vb.as_f64().unwrap());
        let r = row(&json, section, key);
        assert!(close(r["values"][0].as_f64(), va), "{key}");
        assert!(close(r["values"][1].as_f64(), vb), "{key}");
        assert!(close(r["deltas"][0]["abs"].as_f64(), vb - va), "{key}: {} against {}", r["deltas"][0]["abs"], vb - va);
        if va.abs() < vehron_compare::model::NOISE_FLOOR {
            assert!(r["deltas"][0]["rel_pct"].is_null(), "{key}: no relative delta from a zero (or rounding-noise) baseline");
        } else {
            assert!(close(r["deltas"][0]["rel_pct"].as_f64(), (vb - va) / va.abs() * 100.0), "{key}");
        }
    };
    for key in ["distance_km", "energy_wh", "kwh_per_100km", "kwh_per_100km_wall", "soc_final", "soc_drop", "regen_wh", "battery_temp_c", "steps"] {
        check("headline", key, &sa[key], &sb[key]);
    }
    for (key, va) in sa["energy_breakdown_wh"].as_object().unwrap() {
        check("energy_breakdown_wh", key, va, &sb["energy_breakdown_wh"][key]);
    }
    for (key, va) in sa["balance"].as_object().unwrap() {
        check("balance", key, va, &sb["balance"][key]);
    }
    assert!(sb["energy_wh"].as_f64() > sa["energy_wh"].as_f64(), "the heavier car uses more");
    // The budget keeps the package's order.
    let keys: Vec<&Value> = json["sections"]["energy_breakdown_wh"]["rows"].as_array().unwrap().iter().map(|r| &r["key"]).collect();
    let order: Vec<&String> = sa["energy_breakdown_wh"].as_object().unwrap().keys().collect();
    assert_eq!(keys.len(), order.len());
    assert!(keys.iter().zip(&order).all(|(k, o)| k.as_str() == Some(o.as_str())));
    // The configuration difference is the one edited key.
    let mass = row(&json, "vehicle_config", "vehicle.mass_kg");
    assert_eq!(mass["values"], serde_json::json!([1925.0, 2100.0]));
    assert_eq!(json["sections"]["models"]["rows"].as_array().unwrap().len(), 0, "same models");

    let o = vehron(p.dir.as_path(), &["compare", a, b]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("vehicle.mass_kg: 1925 → 2100"), "{text}");
    assert!(text.contains("Energy budget"), "{text}");
    assert!(text.lines().all(|l| l.chars().count() <= 100), "two packages fit in 100 columns:\n{text}");
    assert!(stderr(&o).is_empty(), "same testcase and dt: no warning: {}", stderr(&o));
}

#[test]
fn a_swapped_battery_model_is_named() {
    let p = packages();
    let json = compare_json(&[&p.paths[0], &p.paths[2]]);
    assert_eq!(row(&json, "models", "battery.kind")["values"], serde_json::json!(["native", "wasm"]));
    assert_eq!(row(&json, "models", "battery.name")["values"], serde_json::json!(["rint", "ecm-2rc-rust"]));
    let sha = row(&json, "models", "battery.sha256")["values"].clone();
    assert!(sha[0].is_null() && sha[1].as_str().is_some_and(|s| s.len() == 64), "{sha}");
    let same = json["sections"]["models"]["same_count"].as_u64().unwrap();
    assert!(same > 0, "the other slots are counted as the same");
    let o = vehron(p.dir.as_path(), &["compare", &p.paths[0], &p.paths[2]]);
    let text = stdout(&o);
    assert!(text.contains("battery.kind: native → wasm"), "{text}");
    assert!(text.contains("the same in every package: dynamics"), "{text}");
}

#[test]
fn five_packages_write_a_comparison_folder() {
    let p = packages();
    let out = p.dir.as_path().join("cmp5");
    let mut args = vec!["compare"];
    args.extend(p.paths.iter().map(String::as_str));
    args.extend(["--output", out.to_str().unwrap()]);
    let o = vehron(p.dir.as_path(), &args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("different time steps dt_s"), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("ΔE"), "a delta column per package: {text}");
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(html.contains("<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'"), "CSP");
    assert!(!html.contains("<script"), "no scripts");
    assert!(!html.contains("http://") && !html.contains("https://"), "no URL at all");
    assert_eq!(html.matches("<svg").count(), 4, "the four plots inline");
    for name in ["speed", "soc", "battery_power", "temperatures"] {
        for ext in ["png", "svg"] {
            let f = out.join(format!("plots/{name}.{ext}"));
            assert!(std::fs::metadata(&f).is_ok_and(|m| m.len() > 1000), "{}", f.display());
        }
    }
    let json: Value = serde_json::from_str(&std::fs::read_to_string(out.join("comparison.json")).unwrap()).unwrap();
    assert_eq!(json["packages"].as_array().unwrap().len(), 5);
    assert_eq!(row(&json, "headline", "dt_s")["values"], serde_json::json!([0.1, 0.1, 0.1, 0.1, 0.2]));
    assert!(std::fs::read_to_string(out.join("comparison.md")).unwrap().starts_with("# Comparison of case packages"));
    let leftovers: Vec<_> = std::fs::read_dir(p.dir.as_path()).unwrap().filter_map(|e| e.ok()).filter(|e| e.file_name().to_string_lossy().contains(".tmp-")).collect();
    assert!(leftovers.is_empty(), "no temporary folder left: {leftovers:?}");

    // Deterministic: the same comparison again gives the same bytes (PNG aside).
    let again = p.dir.as_path().join("cmp5_again");
    let mut args2: Vec<&str> = args[..args.len() - 1].to_vec();
    args2.push(again.to_str().unwrap());
    assert!(vehron(p.dir.as_path(), &args2).status.success());
    for f in ["index.html", "comparison.json", "comparison.md", "plots/speed.svg", "plots/temperatures.svg"] {
        assert!(std::fs::read(out.join(f)).unwrap() == std::fs::read(again.join(f)).unwrap(), "{f} differs between two writes");
    }

    // An existing non-empty folder is refused and left as it was.
    let o = vehron(p.dir.as_path(), &args);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("already exists and is not empty"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(out.join("index.html")).unwrap(), html);
}

#[test]
fn markdown_prints_tables() {
    let p = packages();
    let o = vehron(p.dir.as_path(), &["compare", &p.paths[0], &p.paths[3], "--markdown"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let md = stdout(&o);
    assert!(md.starts_with("# Comparison of case packages"), "{md}");
    assert!(md.contains("| key | A | B | Δ B−A | Δ% |\n|---|---:|---:|---:|---:|"), "{md}");
    assert!(md.lines().any(|l| l.starts_with("| energy_wh | ")), "{md}");
    assert!(md.contains("## Vehicle configuration"), "{md}");
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &to.join(e.file_name()));
        } else {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

/// Runs a compare that must fail with exit 2, naming `named`, and write nothing.
fn refused(args: &[&str], named: &str) -> String {
    let p = packages();
    let out = p.dir.as_path().join(format!("never_{}", args.len() + named.len()));
    let mut all = vec!["compare"];
    all.extend_from_slice(args);
    all.extend(["--output", out.to_str().unwrap()]);
    let o = vehron(p.dir.as_path(), &all);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains(named), "names {named}: {err}");
    assert!(stdout(&o).is_empty(), "no half output: {}", stdout(&o));
    assert!(!out.exists(), "nothing written");
    err
}

#[test]
fn bad_inputs_exit_2_with_the_path_named() {
    let p = packages();
    let err = refused(&[&p.paths[0]], "at least two case packages");
    assert!(err.contains("hint:"), "{err}");

    let empty = p.dir.as_path().join("not_a_package");
    std::fs::create_dir_all(&empty).unwrap();
    let err = refused(&[&p.paths[0], empty.to_str().unwrap()], "not_a_package is not a case package: it has no summary.json and no manifest.json");
    assert!(err.contains("vehron run"), "hint names the command that writes packages: {err}");
    refused(&[&p.paths[0], "no/such/folder"], "no/such/folder does not exist");

    let broken = p.dir.as_path().join("broken_summary");
    copy_dir(Path::new(&p.paths[1]), &broken);
    std::fs::write(broken.join("summary.json"), "{\n  \"steps\": 12,\n  oops\n}\n").unwrap();
    refused(&[&p.paths[0], broken.to_str().unwrap()], "broken_summary/summary.json:3:3: invalid JSON");

    let short = p.dir.as_path().join("short_series");
    copy_dir(Path::new(&p.paths[1]), &short);
    let csv = std::fs::read_to_string(short.join("timeseries.csv")).unwrap();
    std::fs::write(short.join("timeseries.csv"), csv.replacen(",soc,", ",soc_x,", 1)).unwrap();
    refused(&[&p.paths[0], short.to_str().unwrap()], "timeseries.csv:1: the time series has no column `soc`");
}

#[test]
fn a_package_without_a_time_series_is_compared_in_tables() {
    let p = packages();
    let bare = p.dir.as_path().join("no_series");
    copy_dir(Path::new(&p.paths[1]), &bare);
    std::fs::remove_file(bare.join("timeseries.csv")).unwrap();
    let out = p.dir.as_path().join("cmp_bare");
    let o = vehron(p.dir.as_path(), &["compare", &p.paths[0], bare.to_str().unwrap(), "--output", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("B (no_series) has no timeseries.csv"), "{}", stderr(&o));
    assert!(stdout(&o).contains("energy_wh"));
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(html.contains("has no timeseries.csv"), "the page says why B is not drawn");
    // the baseline is still drawn
    assert!(out.join("plots/speed.svg").is_file());
}
