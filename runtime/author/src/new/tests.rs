//! `model new`: substitution, the file list of every template, refusals,
//! and that a failed write leaves nothing behind.

use super::*;
use crate::project::Project;

const CASE_A: &str = include_str!("../../../../resources/vehicles/case_a_compact_fastback_84kwh.yaml");

fn request<'a>(name: &'a str, slot: Slot, language: Language, dir: &'a Path) -> NewProject<'a> {
    NewProject { name, slot, language, dir, case_a_yaml: CASE_A }
}

/// A placeholder left in a written file: `{{` + letters/underscores + `}}`.
fn leftover_placeholder(text: &str) -> Option<&str> {
    let mut rest = text;
    while let Some(i) = rest.find("{{") {
        let after = &rest[i + 2..];
        if let Some(j) = after.find("}}") {
            let word = &after[..j];
            if !word.is_empty() && word.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                return Some(word);
            }
        }
        rest = after;
    }
    None
}

/// A tiny stand-in for the embedded set: a template per language for the
/// battery slot, the SDKs, the WIT and the trace.
fn synthetic() -> Vec<(&'static str, &'static [u8])> {
    vec![
        ("sdk/c/bindgen/src/main.rs", b"fn main() {}"),
        ("sdk/c/gen-bindings.sh", b"#!/bin/sh"),
        ("sdk/c/gen/battery_model/battery_model.h", b"/* battery */"),
        ("sdk/c/gen/hvac_model/hvac_model.h", b"/* hvac */"),
        ("sdk/c/vehron_sdk.h", b"/* sdk */"),
        ("sdk/go/go.mod", b"module vehron.local/vehron"),
        ("sdk/rust/Cargo.toml", b"[package]\nname = \"vehron-guest\" # {{name}} stays verbatim\n"),
        ("sdk/rust/wit/worlds.wit", b"package vehron:models@0.2.0;"),
        ("templates/c/battery/model.c", b"/* {{name}} */ int x[1][1] = {{0}};"),
        ("templates/go/battery/go.mod", b"module {{ident}}\n"),
        ("templates/rust/battery/Cargo.toml", b"[package]\nname = \"{{name}}\"\n# vehron {{vehron_version}}\n"),
        ("templates/rust/battery/src/{{ident}}.rs", b"pub const NAME: &str = \"{{name}}\";"),
        ("templates/rust/battery/run.sh", b"#!/bin/sh\n"),
        ("templates/traces/battery.csv", b"dt_s,power_demand_w\n1,1000\n"),
        ("wit/worlds.wit", b"package vehron:models@0.2.0;"),
    ]
}

#[test]
fn placeholders_are_the_three_of_the_contract_and_only_those() {
    let s = substitute("{{name}} {{ident}} {{vehron_version}} {{other}} {{0}}", "my-battery", "my_battery");
    assert_eq!(s, format!("my-battery my_battery {VEHRON_VERSION} {{{{other}}}} {{{{0}}}}"));
    assert_eq!(leftover_placeholder(&s), Some("other"));
    assert_eq!(leftover_placeholder("int x[1][1] = {{0}};"), Some("0"), "the test's own detector is strict");
    assert_eq!(leftover_placeholder("{ {a} }"), None);
}

#[test]
fn a_project_is_planned_with_names_substituted_and_sdks_verbatim() {
    let src = synthetic();
    let dir = Path::new("unused");
    let rust = plan_from(&src, &request("my-battery", Slot::Battery, Language::Rust, dir)).unwrap();
    let paths: Vec<&str> = rust.keys().map(String::as_str).collect();
    assert_eq!(paths, ["Cargo.toml", "run.sh", "src/my_battery.rs", "traces/input.csv", "vehicle.yaml", "vehron-model.toml", "vendor/vehron-guest/Cargo.toml", "vendor/vehron-guest/wit/worlds.wit"]);
    let text = |k: &str| String::from_utf8(rust[k].bytes.clone()).unwrap();
    assert_eq!(text("Cargo.toml"), format!("[package]\nname = \"my-battery\"\n# vehron {VEHRON_VERSION}\n"));
    assert!(text("vendor/vehron-guest/Cargo.toml").contains("{{name}} stays verbatim"), "SDK files are copied as they are");
    assert_eq!(text("traces/input.csv"), "dt_s,power_demand_w\n1,1000\n");
    assert!(text("vehicle.yaml").contains("wasm_file: out/my_battery.wasm"));

    let c = plan_from(&src, &request("cell", Slot::Battery, Language::C, dir)).unwrap();
    let paths: Vec<&str> = c.keys().map(String::as_str).collect();
    assert!(paths.contains(&"vendor/vehron/gen/battery_model/battery_model.h"), "{paths:?}");
    assert!(paths.contains(&"vendor/vehron/vehron_sdk.h") && paths.contains(&"wit/worlds.wit"), "{paths:?}");
    assert!(!paths.iter().any(|p| p.contains("hvac_model") || p.contains("bindgen") || p.contains("gen-bindings")), "{paths:?}");

    let go = plan_from(&src, &request("cell", Slot::Battery, Language::Go, dir)).unwrap();
    assert!(go.contains_key("vehron/go.mod") && go.contains_key("wit/worlds.wit") && go.contains_key("go.mod"));
    assert_eq!(String::from_utf8(go["go.mod"].bytes.clone()).unwrap(), "module cell\n");
}

#[test]
fn a_missing_template_sdk_or_trace_is_named() {
    let src = synthetic();
    let dir = Path::new("unused");
    let e = plan_from(&src, &request("h", Slot::Hvac, Language::Rust, dir)).err().unwrap();
    assert_eq!(e.message, "this vehron binary was built without the rust template for the hvac slot");
    let no_sdk: Vec<_> = src.iter().copied().filter(|(p, _)| !p.starts_with("sdk/go")).collect();
    let e = plan_from(&no_sdk, &request("b", Slot::Battery, Language::Go, dir)).err().unwrap();
    assert!(e.message.contains("the go SDK"), "{e}");
    let no_trace: Vec<_> = src.iter().copied().filter(|(p, _)| !p.contains("traces")).collect();
    let e = plan_from(&no_trace, &request("b", Slot::Battery, Language::Rust, dir)).err().unwrap();
    assert!(e.message.contains("templates/traces/battery.csv"), "{e}");
}

#[test]
fn a_template_path_cannot_leave_the_project() {
    let mut src = synthetic();
    src.push(("templates/rust/battery/../../escape.txt", b"x"));
    let e = plan_from(&src, &request("b", Slot::Battery, Language::Rust, Path::new("u"))).err().unwrap();
    assert!(e.message.contains("outside the project"), "{e}");
    src.pop();
    src.push(("templates/rust/battery/vehicle.yaml", b"clash"));
    let e = plan_from(&src, &request("b", Slot::Battery, Language::Rust, Path::new("u"))).err().unwrap();
    assert!(e.message.contains("vehicle.yaml twice"), "{e}");
}

#[test]
fn the_project_is_written_whole_and_loads() {
    let src = synthetic();
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("my-battery");
    let w = new_project_from(&src, &request("my-battery", Slot::Battery, Language::Rust, &dir)).unwrap();
    assert_eq!(w.vendored, [("vendor/vehron-guest".to_string(), 2)]);
    assert!(w.files.contains(&"vehicle.yaml".to_string()) && !w.files.iter().any(|f| f.starts_with("vendor/")));
    let project = Project::load(&dir).unwrap();
    assert_eq!((project.name.as_str(), project.slot, project.language), ("my-battery", Slot::Battery, Language::Rust));
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        assert_eq!(std::fs::metadata(dir.join("run.sh")).unwrap().permissions().mode() & 0o111, 0o111);
    }
    // Only the project folder appears beside it (no staging folder left).
    let names: Vec<_> = std::fs::read_dir(tmp.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(names, ["my-battery"]);
}

#[test]
fn an_existing_folder_that_is_not_empty_is_refused_untouched() {
    let src = synthetic();
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("b");
    std::fs::create_dir(&dir).unwrap();
    // Empty: fine.
    new_project_from(&src, &request("b", Slot::Battery, Language::Rust, &dir)).unwrap();
    let before = std::fs::read(dir.join("Cargo.toml")).unwrap();
    let e = new_project_from(&src, &request("b", Slot::Battery, Language::C, &dir)).unwrap_err();
    assert_eq!(e.kind, NewErrorKind::Refused);
    assert!(e.error.message.contains("already exists and is not an empty folder; nothing written"), "{e}");
    assert_eq!(std::fs::read(dir.join("Cargo.toml")).unwrap(), before);
    assert!(!dir.join("model.c").exists());
    let file = tmp.path().join("f");
    std::fs::write(&file, "x").unwrap();
    assert!(new_project_from(&src, &request("f", Slot::Battery, Language::Rust, &file)).is_err());
}

#[test]
fn a_bad_name_or_a_failed_plan_writes_nothing() {
    let src = synthetic();
    let tmp = tempfile::tempdir().unwrap();
    let e = new_project_from(&src, &request("My_Battery", Slot::Battery, Language::Rust, &tmp.path().join("x"))).unwrap_err();
    assert_eq!(e.kind, NewErrorKind::Refused);
    assert!(e.error.message.contains("is not a model name"), "{e}");
    let e = new_project_from(&src, &request("h", Slot::Hvac, Language::Rust, &tmp.path().join("h"))).unwrap_err();
    assert_eq!(e.kind, NewErrorKind::Incomplete);
    assert!(e.error.message.contains("without the rust template"), "{e}");
    assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 0);
}

/// The real templates built into this binary: each one present yields a
/// project with no placeholder left and its SDK and WIT vendored. (The
/// next test demands that all nine are there.)
#[test]
fn every_built_in_template_yields_a_clean_project() {
    for language in Language::ALL {
        for slot in Slot::ALL {
            if embedded::under(&format!("templates/{}/{}", language.name(), slot.name())).next().is_none() {
                continue;
            }
            let name = format!("my-{}", slot.name());
            let files = plan_from(embedded::EMBEDDED, &request(&name, slot, language, Path::new("u"))).unwrap_or_else(|e| panic!("{} {}: {e}", language.name(), slot.name()));
            for (path, f) in &files {
                assert!(!path.contains("{{"), "{path}");
                if let (None, Ok(text)) = (f.vendored_in, std::str::from_utf8(&f.bytes)) {
                    assert_eq!(leftover_placeholder(text), None, "{} {}: {path}", language.name(), slot.name());
                }
            }
            let has = |p: &str| files.contains_key(p);
            assert!(has("vehron-model.toml") && has("vehicle.yaml") && has("traces/input.csv") && has("README.md"));
            match language {
                Language::Rust => {
                    assert!(has("Cargo.toml") && has("Cargo.lock") && has("src/lib.rs"));
                    assert!(has("vendor/vehron-guest/Cargo.toml") && has("vendor/vehron-guest/wit/worlds.wit"));
                }
                Language::C => {
                    assert!(has("model.c") && has("wit/worlds.wit") && has("vendor/vehron/vehron_sdk.h"));
                    let world = slot.world().replace('-', "_");
                    assert!(files.keys().any(|p| p.starts_with(&format!("vendor/vehron/gen/{world}/"))), "{world}");
                    assert!(!files.keys().any(|p| p.starts_with("vendor/vehron/gen/") && !p.contains(&world)));
                }
                Language::Go => assert!(has("go.mod") && has("wit/worlds.wit")),
            }
        }
    }
}

#[test]
fn every_slot_and_language_has_a_built_in_template() {
    let mut missing = Vec::new();
    for language in Language::ALL {
        for slot in Slot::ALL {
            if embedded::under(&format!("templates/{}/{}", language.name(), slot.name())).next().is_none() {
                missing.push(format!("{}/{}", language.name(), slot.name()));
            }
        }
    }
    for slot in Slot::ALL {
        if !embedded::EMBEDDED.iter().any(|(p, _)| *p == format!("templates/traces/{}.csv", slot.name())) {
            missing.push(format!("traces/{}.csv", slot.name()));
        }
    }
    assert!(missing.is_empty(), "guest-models/templates lacks: {}", missing.join(", "));
}
