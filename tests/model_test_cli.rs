//! `vehron model test`, `model check` with parameters and `model inspect
//! --json`, through the binary, on the packaged 0.2.0 components in
//! resources/models/ and the canned traces in guest-models/templates/traces/.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn model(name: &str) -> PathBuf {
    root().join("resources/models").join(name)
}

fn trace(slot: &str) -> PathBuf {
    root().join("guest-models/templates/traces").join(format!("{slot}.csv"))
}

fn vehron(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_vehron")).args(args).env("XDG_CACHE_HOME", env!("CARGO_TARGET_TMPDIR")).output().expect("the binary runs")
}

/// `vehron model test MODEL --trace TRACE EXTRA...`.
fn model_test(m: &Path, t: &Path, extra: &[&str]) -> Output {
    let mut args: Vec<&std::ffi::OsStr> = vec!["model".as_ref(), "test".as_ref(), m.as_os_str(), "--trace".as_ref(), t.as_os_str()];
    args.extend(extra.iter().map(|s| std::ffi::OsStr::new(*s)));
    vehron(&args)
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// A CSV as header names and rows of cells.
fn read_csv(p: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let body = std::fs::read_to_string(p).unwrap();
    let mut lines = body.lines();
    let header = lines.next().unwrap().split(',').map(str::to_string).collect();
    (header, lines.map(|l| l.split(',').map(str::to_string).collect()).collect())
}

fn column(header: &[String], rows: &[Vec<String>], name: &str) -> Vec<f64> {
    let i = header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name} in {header:?}"));
    rows.iter().map(|r| r[i].parse().unwrap()).collect()
}

#[test]
fn every_shipped_0_2_model_passes_its_slot_trace() {
    for (file, slot) in [
        ("rint_c_battery_v0_2.wasm", "battery"),
        ("ecm_2rc_battery_v0_2.wasm", "battery"),
        ("heat_pump_hvac_v0_2.wasm", "hvac"),
        ("thermostat_go_hvac_v0_2.wasm", "hvac"),
        ("traction_motor.wasm", "motor"),
    ] {
        let o = model_test(&model(file), &trace(slot), &[]);
        assert!(o.status.success(), "{file}: {}", text(&o.stderr));
        let out = text(&o.stdout);
        assert!(out.contains(&format!("({slot} model, vehron:models@0.2.0)")) && out.contains("every output passed the engine's checks"), "{file}: {out}");
        assert!(out.contains("ns per step call (load"), "{out}");
    }
}

/// The canned battery trace drives, regenerates, rests and asks beyond
/// both limits; the C Rint's terminal power is the demand clipped to the
/// limits it stated the step before, and its SoC falls by the charge drawn.
#[test]
fn battery_outputs_balance_energy_within_the_stated_limits() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o.csv");
    let o = model_test(&model("rint_c_battery_v0_2.wasm"), &trace("battery"), &["--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let (th, trows) = read_csv(&trace("battery"));
    let (oh, orows) = read_csv(&out);
    assert_eq!(orows.len(), trows.len());
    let (demand, dt) = (column(&th, &trows, "power_demand_w"), column(&th, &trows, "dt_s"));
    let (v, i, soc) = (column(&oh, &orows, "terminal_voltage_v"), column(&oh, &orows, "current_a"), column(&oh, &orows, "soc"));
    let (dis, chg) = (column(&oh, &orows, "max_discharge_power_w"), column(&oh, &orows, "max_charge_power_w"));
    let (mut delivered_j, mut expected_j, mut charge_as, mut clipped) = (0.0, 0.0, 0.0, 0);
    for k in 0..demand.len() {
        let prev = k.saturating_sub(1);
        let within = demand[k].clamp(-chg[prev], dis[prev]);
        clipped += usize::from(within != demand[k]);
        assert!((v[k] * i[k] - within).abs() <= 1e-6 * within.abs().max(1.0), "step {}: {} W delivered for {within} W", k + 1, v[k] * i[k]);
        delivered_j += v[k] * i[k] * dt[k];
        expected_j += within * dt[k];
        charge_as += i[k] * dt[k];
    }
    assert!(clipped >= 40, "the trace asks beyond both limits ({clipped} clipped steps)");
    assert!((delivered_j - expected_j).abs() <= 1e-9 * expected_j.abs(), "{delivered_j} J vs {expected_j} J");
    // 150 A·h reference pack from SoC 0.9.
    let drawn_as = (0.9 - soc[soc.len() - 1]) * 150.0 * 3600.0;
    assert!((drawn_as - charge_as).abs() <= 1e-6 * charge_as.abs(), "{drawn_as} A·s from SoC vs {charge_as} A·s of current");
}

#[test]
fn c_rint_matches_native_rint_at_round_off() {
    let o = model_test(&model("rint_c_battery_v0_2.wasm"), &trace("battery"), &["--against", "native", "--tolerance", "1e-12"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(out.contains("against native `rint`") && out.contains("every field within --tolerance 1e-12"), "{out}");
    for field in ["current_a", "terminal_voltage_v", "soc", "max_discharge_power_w"] {
        let line = out.lines().find(|l| l.trim_start().starts_with(field)).unwrap_or_else(|| panic!("{field} in {out}"));
        let rel: f64 = line.split_whitespace().nth(2).unwrap().parse().unwrap();
        assert!(rel <= 1e-12, "{line}");
    }
}

#[test]
fn a_comparison_fails_only_past_a_tolerance() {
    let ecm = model("ecm_2rc_battery_v0_2.wasm");
    let o = model_test(&ecm, &trace("battery"), &["--against", "rint"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(text(&o.stdout).contains("a comparison is information"));
    let o = model_test(&ecm, &trace("battery"), &["--against", "rint", "--tolerance", "1e-6"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stdout));
    assert!(text(&o.stderr).contains("differs from native `rint` by more than --tolerance"), "{}", text(&o.stderr));
    let o = model_test(&ecm, &trace("battery"), &["--against", "cabin_load"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("the battery slot's native twins: native (= rint), rint, ecm_2rc"), "{}", text(&o.stderr));
}

#[test]
fn out_is_byte_identical_across_runs_and_folders() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let (pa, pb) = (a.path().join("x.csv"), b.path().join("nested-y.csv"));
    for (p, m) in [(&pa, "traction_motor.wasm"), (&pb, "traction_motor.wasm")] {
        let o = model_test(&model(m), &trace("motor"), &["--out", p.to_str().unwrap()]);
        assert!(o.status.success(), "{}", text(&o.stderr));
    }
    let bytes = std::fs::read(&pa).unwrap();
    assert_eq!(bytes, std::fs::read(&pb).unwrap());
    let first = text(&bytes).lines().next().unwrap().to_string();
    assert!(first.starts_with("step,torque_nm,efficiency,dc_power_w,motor_loss_power_w,inverter_loss_power_w,max_motoring_torque_nm,max_generating_torque_nm"), "{first}");
    assert_eq!(text(&bytes).lines().count(), 91);
    // no temporary file is left beside the output
    assert_eq!(std::fs::read_dir(a.path()).unwrap().count(), 1);
}

#[test]
fn bad_traces_are_located_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o.csv");
    let cases = [
        ("ragged", "dt_s,power_demand_w\n0.5,1000\n0.5\n", "ragged.csv:3:1: this row has 1 cells; the header has 2 columns"),
        ("unknown", "dt_s,power_demand_kw\n0.5,1\n", "unknown.csv:1:6: power_demand_kw: unknown column `power_demand_kw`"),
        ("nan", "power_demand_w,pack_temp_k\n1000,298.15\nNaN,298.15\n", "nan.csv:3:1: power_demand_w: expected a finite number, found `NaN`"),
        ("twice", "power_demand_w,dt_s,dt_s\n1,1,1\n", "twice.csv:1:21: dt_s: column `dt_s` appears twice"),
        ("celsius", "power_demand_w,pack_temp_k\n1000,-5\n", "celsius.csv:2:6: pack_temp_k: expected a finite temperature in kelvin"),
        ("required", "dt_s\n0.5\n", "the battery trace needs a `power_demand_w` column"),
    ];
    for (name, body, needle) in cases {
        let p = dir.path().join(format!("{name}.csv"));
        std::fs::write(&p, body).unwrap();
        let o = model_test(&model("rint_c_battery_v0_2.wasm"), &p, &["--out", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{name}: {}", text(&o.stderr));
        assert!(text(&o.stderr).contains(needle), "{name}: {}", text(&o.stderr));
        assert!(!text(&o.stderr).contains("panicked"));
        assert!(!out.exists(), "{name}: an output was written");
    }
    // a misspelt column gets the closest one
    let p = dir.path().join("unknown.csv");
    let o = model_test(&model("rint_c_battery_v0_2.wasm"), &p, &[]);
    assert!(text(&o.stderr).contains("did you mean `power_demand_w`?"), "{}", text(&o.stderr));
}

#[test]
fn parameters_are_checked_against_the_declarations_and_located() {
    let ecm = model("ecm_2rc_battery_v0_2.wasm");
    let o = model_test(&ecm, &trace("battery"), &["--param", "r0_ohmm=0.05"]);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(err.contains("--param `r0_ohmm=0.05`") && err.contains("unknown parameter `r0_ohmm`") && err.contains("did you mean `r0_ohm`?"), "{err}");

    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("p.yaml");
    std::fs::write(&file, "c1_f: 9000\nocv_table_v: 3.7\n").unwrap();
    let o = model_test(&ecm, &trace("battery"), &["--params", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("p.yaml:2:1: ocv_table_v:") && text(&o.stderr).contains("takes a table over soc [1], a number was given"), "{}", text(&o.stderr));

    // a table from a CSV beside the file, and a flag over the file's scalar
    std::fs::write(dir.path().join("ocv.csv"), "soc[1],ocv_table_v[V]\n0.0,330\n0.5,370\n1.0,410\n").unwrap();
    std::fs::write(&file, "c1_f: 9000\nocv_table_v: { csv: ocv.csv }\n").unwrap();
    let o = model_test(&ecm, &trace("battery"), &["--params", file.to_str().unwrap(), "--param", "c1_f=12000"]);
    assert!(o.status.success(), "{}", text(&o.stderr));

    let o = model_test(&ecm, &trace("battery"), &["--setup", "capacity_amp_hours=100"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("the battery setup has no field `capacity_amp_hours`"), "{}", text(&o.stderr));
}

#[test]
fn a_component_of_another_kind_is_refused_naming_both() {
    let o = model_test(&model("heat_pump_hvac_v0_2.wasm"), &trace("battery"), &["--slot", "battery"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("but the battery slot needs vehron:models/battery@0.2.0"), "{}", text(&o.stderr));
}

#[test]
fn model_check_takes_parameters_and_finds_the_slot_itself() {
    let ecm = model("ecm_2rc_battery_v0_2.wasm");
    let o = vehron(&["model".as_ref(), "check".as_ref(), ecm.as_os_str(), "--param".as_ref(), "c1_f=9000".as_ref()]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(text(&o.stdout).contains("passed 4000 steps of the standard battery profile with 1 parameter(s) given"), "{}", text(&o.stdout));
    let o = vehron(&["model".as_ref(), "check".as_ref(), ecm.as_os_str(), "--param".as_ref(), "nope=1".as_ref()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("unknown parameter `nope`"), "{}", text(&o.stderr));
}

#[test]
fn inspect_json_holds_everything_in_a_stable_order() {
    let o = vehron(&["model".as_ref(), "inspect".as_ref(), model("ecm_2rc_battery_v0_2.wasm").as_os_str(), "--json".as_ref()]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    assert_eq!(keys, ["file", "sha256", "size_bytes", "package", "world", "version", "slot", "model", "uses_wasi", "exports", "imports", "params", "channels", "signer"]);
    assert_eq!((v["slot"].as_str(), v["version"].as_str(), v["world"].as_str()), (Some("battery"), Some("0.2.0"), Some("battery-model")));
    assert_eq!(v["size_bytes"].as_u64(), Some(std::fs::metadata(model("ecm_2rc_battery_v0_2.wasm")).unwrap().len()));
    assert_eq!(v["model"]["name"], "ecm-2rc-rust");
    let params = v["params"].as_array().unwrap();
    let c1 = params.iter().find(|p| p["name"] == "c1_f").unwrap();
    assert_eq!((c1["kind"].as_str(), c1["unit"].as_str(), c1["default"].as_f64()), (Some("scalar"), Some("F"), Some(8000.0)));
    let ocv = params.iter().find(|p| p["name"] == "ocv_table_v").unwrap();
    assert_eq!((ocv["kind"].as_str(), ocv["default"].is_null()), (Some("table"), true));
    assert_eq!(ocv["axes"][0]["name"], "soc");
    let keys: Vec<&str> = c1.as_object().unwrap().keys().map(String::as_str).collect();
    assert_eq!(keys, ["name", "unit", "kind", "default", "axes", "required", "description"]);
    for c in v["channels"].as_array().unwrap() {
        assert!(c["column"].as_str().unwrap().starts_with("battery."), "{c}");
    }
}
