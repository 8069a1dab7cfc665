//! Componentisation of stand-in core modules (what a C or Go build
//! produces: the world's exports, no type section), without a toolchain.

use std::path::PathBuf;

use wit_component::dummy_module;
use wit_parser::{LiftLowerAbi, ManglingAndAbi, Resolve};

use super::*;

fn wit_dir(version: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../wit").join(format!("since_v{version}"))
}

/// A core module with the exports of `world` and no component-type section.
fn stand_in(version: &str, world: &str) -> Vec<u8> {
    let mut resolve = Resolve::default();
    let (pkg, _) = resolve.push_dir(wit_dir(version)).unwrap();
    let world = resolve.select_world(&[pkg], Some(world)).unwrap();
    dummy_module(&resolve, world, ManglingAndAbi::Legacy(LiftLowerAbi::Sync))
}

fn world(version: &str, name: &str) -> WitWorld {
    WitWorld::from_dir(&wit_dir(version), name).unwrap()
}

#[test]
fn a_core_module_becomes_a_deterministic_component_of_its_world() {
    for (name, export) in [("battery-model", "battery"), ("hvac-model", "hvac"), ("motor-model", "motor")] {
        let wit = world("0.2.0", name);
        let component = componentize(&stand_in("0.2.0", name), Some(&wit), Adapter::None).unwrap();
        let found = verify(&component, &wit, Adapter::None).unwrap();
        assert_eq!(found.exports, [format!("vehron:models/{export}@0.2.0")]);
        assert_eq!(found.imports, ["vehron:models/types@0.2.0"]);
        let again = componentize(&stand_in("0.2.0", name), Some(&wit), Adapter::None).unwrap();
        assert_eq!(component, again, "{name}: encoding must be deterministic");
    }
}

#[test]
fn the_built_in_copy_and_the_folder_give_the_same_world() {
    let dir = wit_dir("0.2.0");
    let texts: Vec<(String, String)> =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).map(|p| (p.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read_to_string(&p).unwrap())).collect();
    let files: Vec<(&str, &str)> = texts.iter().map(|(n, t)| (n.as_str(), t.as_str())).collect();
    let mem = WitWorld::from_files("built-in WIT 0.2.0", &files, "motor-model").unwrap();
    let disk = world("0.2.0", "motor-model");
    assert_eq!(mem.export_names(), disk.export_names());
    let from_mem = componentize(&stand_in("0.2.0", "motor-model"), Some(&mem), Adapter::None).unwrap();
    let from_disk = componentize(&stand_in("0.2.0", "motor-model"), Some(&disk), Adapter::None).unwrap();
    assert_eq!(from_mem, from_disk);
}

#[test]
fn a_component_of_another_world_is_refused() {
    let hvac = world("0.2.0", "hvac-model");
    let battery = world("0.2.0", "battery-model");
    let component = componentize(&stand_in("0.2.0", "hvac-model"), Some(&hvac), Adapter::None).unwrap();
    let err = verify(&component, &battery, Adapter::None).unwrap_err();
    assert_eq!(err.message, "the component exports [vehron:models/hvac@0.2.0] but world 'battery-model' exports [vehron:models/battery@0.2.0]");
    let err = componentize(&stand_in("0.2.0", "hvac-model"), Some(&battery), Adapter::None).unwrap_err();
    assert!(err.message.contains("vehron:models/battery@0.2.0"), "{err}");
    // A 0.1.0 module does not fit the 0.2.0 world.
    assert!(componentize(&stand_in("0.1.0", "battery-model"), Some(&battery), Adapter::None).is_err());
}

#[test]
fn inputs_that_are_not_core_modules_are_refused() {
    let wit = world("0.1.0", "battery-model");
    let err = componentize(b"not wasm", Some(&wit), Adapter::None).unwrap_err();
    assert_eq!(err.message, "the input is not a WebAssembly core module");
    let component = componentize(&stand_in("0.1.0", "battery-model"), Some(&wit), Adapter::None).unwrap();
    let err = componentize(&component, Some(&wit), Adapter::None).unwrap_err();
    assert_eq!(err.message, "the input is already a component, not a core module");
    let err = inspect(&stand_in("0.1.0", "battery-model")).unwrap_err();
    assert_eq!(err.message, "this is a core wasm module, not a component");
    assert_eq!(inspect(b"hello").unwrap_err().message, "this is not WebAssembly");
}

#[test]
fn a_missing_world_or_folder_says_what_there_is() {
    let err = WitWorld::from_dir(&wit_dir("0.2.0"), "brake-model").err().unwrap();
    assert!(err.message.contains("no world 'brake-model'"), "{err}");
    assert!(err.hint.as_deref().unwrap_or("").contains("battery-model"), "{err:?}");
    let err = WitWorld::from_dir(Path::new("/nonexistent/wit"), "battery-model").err().unwrap();
    assert!(err.message.contains("/nonexistent/wit"), "{err}");
    let err = WitWorld::from_files("mine", &[("a.wit", "package x:y; world w { export nope; }")], "w").err().unwrap();
    assert!(err.message.starts_with("mine: invalid WIT"), "{err}");
}

#[test]
fn wasi_preview1_imports_are_detected_and_need_the_adapter() {
    let wasi = wat::parse_str(r#"(module (import "wasi_snapshot_preview1" "fd_write" (func (param i32 i32 i32 i32) (result i32))))"#).unwrap();
    assert!(imports_wasi_preview1(&wasi).unwrap());
    assert!(!imports_wasi_preview1(&stand_in("0.2.0", "battery-model")).unwrap());
    assert!(imports_wasi_preview1(b"not wasm").is_err(), "not wasm is an error, not \"no WASI\"");
}

#[test]
fn adapters_parse_and_print() {
    for a in [Adapter::None, Adapter::WasiReactor] {
        assert_eq!(a.to_string().parse::<Adapter>().unwrap(), a);
    }
    assert!("wasi".parse::<Adapter>().unwrap_err().contains("none or wasi-reactor"));
}
