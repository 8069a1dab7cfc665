//! Tests of the build tool that need no wasm toolchain: componentisation of
//! stand-in modules, the WIT version copy, and manifest parsing.

use wit_component::dummy_module;
use wit_parser::{LiftLowerAbi, ManglingAndAbi, Resolve};

use crate::componentize::{self, Adapter, WitWorld};
use crate::layout::Layout;

/// A core module with the exports of `world` (and no component-type
/// section), like a C or Go build produces.
fn stand_in(layout: &Layout, world: &str) -> Vec<u8> {
    let mut resolve = Resolve::default();
    let (pkg, _) = resolve.push_dir(&layout.wit).unwrap();
    let world = resolve.select_world(&[pkg], Some(world)).unwrap();
    dummy_module(&resolve, world, ManglingAndAbi::Legacy(LiftLowerAbi::Sync))
}

#[test]
fn a_core_module_becomes_a_component_of_its_world() {
    let layout = Layout::of_this_checkout();
    let wit = WitWorld {
        dir: &layout.wit,
        world: "battery-model",
    };
    let component = componentize::componentize(
        &stand_in(&layout, "battery-model"),
        Some(&wit),
        Adapter::None,
    )
    .unwrap();
    let found = componentize::verify(&component, &wit, Adapter::None).unwrap();
    assert_eq!(found.exports, ["vehron:models/battery@0.1.0"]);
    assert_eq!(found.imports, ["vehron:models/types@0.1.0"]);
    // Encoding is deterministic.
    let again = componentize::componentize(
        &stand_in(&layout, "battery-model"),
        Some(&wit),
        Adapter::None,
    )
    .unwrap();
    assert_eq!(component, again);
}

#[test]
fn a_component_of_another_world_is_refused() {
    let layout = Layout::of_this_checkout();
    let hvac = WitWorld {
        dir: &layout.wit,
        world: "hvac-model",
    };
    let battery = WitWorld {
        dir: &layout.wit,
        world: "battery-model",
    };
    let component =
        componentize::componentize(&stand_in(&layout, "hvac-model"), Some(&hvac), Adapter::None)
            .unwrap();
    let err = componentize::verify(&component, &battery, Adapter::None).unwrap_err();
    assert_eq!(
        err.to_string(),
        "the component exports [vehron:models/hvac@0.1.0] but world 'battery-model' exports \
         [vehron:models/battery@0.1.0]"
    );
    // Its core module does not fit the battery world either.
    let err = componentize::componentize(
        &stand_in(&layout, "hvac-model"),
        Some(&battery),
        Adapter::None,
    )
    .unwrap_err();
    assert!(
        format!("{err:#}").contains("vehron:models/battery@0.1.0"),
        "{err:#}"
    );
}

#[test]
fn inputs_that_are_not_core_modules_are_refused() {
    let layout = Layout::of_this_checkout();
    let wit = WitWorld {
        dir: &layout.wit,
        world: "battery-model",
    };
    let err = componentize::componentize(b"not wasm", Some(&wit), Adapter::None).unwrap_err();
    assert_eq!(
        err.to_string(),
        "the input is not a WebAssembly core module"
    );
    let component = componentize::componentize(
        &stand_in(&layout, "battery-model"),
        Some(&wit),
        Adapter::None,
    )
    .unwrap();
    let err = componentize::componentize(&component, Some(&wit), Adapter::None).unwrap_err();
    assert_eq!(
        err.to_string(),
        "the input is already a component, not a core module"
    );
    let err = componentize::inspect(&stand_in(&layout, "battery-model")).unwrap_err();
    assert_eq!(
        err.to_string(),
        "this is a core wasm module, not a component"
    );
}

#[test]
fn the_wit_copy_carries_the_new_version() {
    let temp = tempfile::tempdir().unwrap();
    let layout = Layout {
        target: temp.path().to_path_buf(),
        ..Layout::of_this_checkout()
    };
    let dir = crate::fixtures::versioned_wit(&layout, "0.2.0").unwrap();
    let wit = WitWorld {
        dir: &dir,
        world: "battery-model",
    };
    assert_eq!(wit.export_names().unwrap(), ["vehron:models/battery@0.2.0"]);
    let component = componentize::componentize(
        &stand_in(&layout, "battery-model"),
        Some(&wit),
        Adapter::None,
    );
    assert!(
        component.is_err(),
        "0.1.0 exports do not fit the 0.2.0 world"
    );
}

#[test]
fn guest_manifests_are_strict() {
    let ok = r#"
        [guest]
        name = "x"
        world = "battery-model"
        output = "x.wasm"
        [build]
        kind = "command"
        command = ["./build.sh", "{core}"]
        adapter = "wasi-reactor"
    "#;
    crate::guests::parse_manifest(ok).unwrap();
    let typo = ok.replace("adapter =", "adaptor =");
    let err = crate::guests::parse_manifest(&typo).unwrap_err();
    assert!(err.to_string().contains("adaptor"), "{err}");
}

#[test]
fn every_guest_manifest_in_the_checkout_parses() {
    let guests = crate::guests::discover(&Layout::of_this_checkout()).unwrap();
    let names: Vec<&str> = guests.iter().map(|g| g.output.as_str()).collect();
    assert!(
        names.contains(&"ecm_2rc_battery_v0_2.wasm") && names.contains(&"heat_pump_hvac_v0_2.wasm"),
        "{names:?}"
    );
}

#[test]
fn one_guest_builds_one_output_per_wit_version() {
    let guests = crate::guests::discover(&Layout::of_this_checkout()).unwrap();
    let ecm: Vec<(&str, &str, &str)> = guests
        .iter()
        .filter(|g| g.name == "ecm-2rc-rust")
        .map(|g| (g.output.as_str(), g.wit_version.as_str(), g.world.as_str()))
        .collect();
    assert_eq!(
        ecm,
        // The 0.1.0 component is a frozen artefact: only 0.2.0 is built.
        [("ecm_2rc_battery_v0_2.wasm", "0.2.0", "battery-model")]
    );
    let motor = guests.iter().find(|g| g.output == "traction_motor.wasm").unwrap();
    assert_eq!((motor.wit_version.as_str(), motor.world.as_str(), motor.ship), ("0.2.0", "motor-model", true));
    assert!(motor.wit.ends_with("wit/since_v0.2.0"), "{}", motor.wit.display());
}

#[test]
fn an_output_list_excludes_the_single_output_keys_and_needs_a_real_wit() {
    let layout = Layout::of_this_checkout();
    let dir = tempfile::tempdir().unwrap();
    let write = |text: &str| {
        let guest = dir.path().join("g");
        std::fs::create_dir_all(&guest).unwrap();
        std::fs::write(guest.join("guest.toml"), text).unwrap();
        let probe = Layout {
            guests: dir.path().to_path_buf(),
            ..layout.clone()
        };
        crate::guests::discover(&probe).map_err(|e| format!("{e:#}"))
    };
    let base = "[build]\nkind = \"command\"\ncommand = [\"./b.sh\", \"{core}\", \"{wit_version}\"]\nadapter = \"none\"\n";
    let both = format!(
        "[guest]\nname = \"x\"\nworld = \"battery-model\"\n{base}\
         [[output]]\nwit = \"since_v0.2.0\"\nworld = \"battery-model\"\nfile = \"x.wasm\"\n"
    );
    let err = write(&both).unwrap_err();
    assert!(err.contains("with an [[output]] list, [guest] takes no world, output or wit"), "{err}");
    let missing = format!(
        "[guest]\nname = \"x\"\n{base}[[output]]\nwit = \"since_v9.9.9\"\nworld = \"battery-model\"\nfile = \"x.wasm\"\n"
    );
    let err = write(&missing).unwrap_err();
    assert!(err.contains("no WIT folder wit/since_v9.9.9"), "{err}");
    let neither = format!("[guest]\nname = \"x\"\n{base}");
    let err = write(&neither).unwrap_err();
    assert!(err.contains("give [guest] world and output, or an [[output]] list"), "{err}");
}
