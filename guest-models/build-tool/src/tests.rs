//! Tests of the build tool that need no wasm toolchain: the WIT version
//! copy, manifest parsing, the frozen list. (Componentisation itself is
//! vehron-author's and tested there.)

use wit_component::dummy_module;
use wit_parser::{LiftLowerAbi, ManglingAndAbi, Resolve};

use crate::componentize::{self, Adapter};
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
fn errors_of_vehron_author_keep_their_hint() {
    let layout = Layout::of_this_checkout();
    let err = componentize::world(&layout.wit, "brake-model")
        .err()
        .unwrap();
    let text = format!("{err:#}");
    assert!(
        text.contains("no world 'brake-model'")
            && text.contains("\nhint: the package has: battery-model, hvac-model"),
        "{text}"
    );
    // The tool's own stand-in goes through vehron-author's encoder.
    let wit = componentize::world(&layout.wit, "battery-model").unwrap();
    let component = componentize::componentize(
        &stand_in(&layout, "battery-model"),
        Some(&wit),
        Adapter::None,
    )
    .unwrap();
    let found = componentize::verify(&component, &wit, Adapter::None).unwrap();
    assert_eq!(found.exports, ["vehron:models/battery@0.1.0"]);
    assert_eq!(componentize::inspect(&component).unwrap(), found);
}

#[test]
fn the_wit_copy_carries_the_new_version() {
    let temp = tempfile::tempdir().unwrap();
    let layout = Layout {
        target: temp.path().to_path_buf(),
        ..Layout::of_this_checkout()
    };
    let dir = crate::fixtures::versioned_wit(&layout, "0.2.0").unwrap();
    let wit = componentize::world(&dir, "battery-model").unwrap();
    assert_eq!(wit.export_names(), ["vehron:models/battery@0.2.0"]);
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

/// A layout whose `resources/models/` is a copy of the real one in `dir`.
fn layout_with_copied_resources(dir: &std::path::Path) -> Layout {
    let real = Layout::of_this_checkout();
    std::fs::create_dir_all(dir).unwrap();
    for e in std::fs::read_dir(&real.resources).unwrap() {
        let p = e.unwrap().path();
        std::fs::copy(&p, dir.join(p.file_name().unwrap())).unwrap();
    }
    Layout {
        resources: dir.to_path_buf(),
        ..real
    }
}

#[test]
fn the_frozen_list_holds_the_four_0_1_0_components_and_they_are_intact() {
    let layout = Layout::of_this_checkout();
    let frozen = crate::frozen::load(&layout).unwrap();
    let files: Vec<(&str, &str)> = frozen
        .iter()
        .map(|f| (f.file.as_str(), f.wit.as_str()))
        .collect();
    assert_eq!(
        files,
        [
            ("ecm_2rc_battery.wasm", "0.1.0"),
            ("heat_pump_hvac.wasm", "0.1.0"),
            ("rint_c_battery.wasm", "0.1.0"),
            ("thermostat_go_hvac.wasm", "0.1.0")
        ]
    );
    assert!(frozen.iter().all(|f| f.built_from.starts_with("dc319d9")));
    crate::frozen::require_intact(&layout, &frozen).unwrap();
    for f in &frozen {
        // What the list says it is, is what the file is.
        let bytes = std::fs::read(layout.resources.join(&f.file)).unwrap();
        let found = componentize::inspect(&bytes).unwrap();
        let interface = f.world.trim_end_matches("-model");
        assert_eq!(
            found.exports,
            [format!("vehron:models/{interface}@{}", f.wit)],
            "{}",
            f.file
        );
    }
}

#[test]
fn a_tampered_or_missing_frozen_file_is_named() {
    let temp = tempfile::tempdir().unwrap();
    let layout = layout_with_copied_resources(temp.path());
    let frozen = crate::frozen::load(&layout).unwrap();
    let path = layout.resources.join("rint_c_battery.wasm");
    let mut bytes = std::fs::read(&path).unwrap();
    let last = bytes.len() - 1;
    bytes[last] ^= 1;
    std::fs::write(&path, bytes).unwrap();
    let err = format!(
        "{:#}",
        crate::frozen::require_intact(&layout, &frozen).unwrap_err()
    );
    assert!(
        err.contains("rint_c_battery.wasm is frozen with sha256 72b1a557"),
        "{err}"
    );
    assert!(
        !err.contains("ecm_2rc_battery"),
        "only the tampered file: {err}"
    );
    std::fs::remove_file(layout.resources.join("heat_pump_hvac.wasm")).unwrap();
    let problems: Vec<String> = frozen
        .iter()
        .filter_map(|f| crate::frozen::problem(&layout, f))
        .collect();
    assert_eq!(problems.len(), 2, "{problems:?}");
    assert!(
        problems[0].contains("heat_pump_hvac.wasm is frozen but cannot be read"),
        "{problems:?}"
    );
}

#[test]
fn frozen_files_are_not_strays_and_nothing_else_is_excused() {
    let temp = tempfile::tempdir().unwrap();
    let layout = layout_with_copied_resources(temp.path());
    let frozen = crate::frozen::load(&layout).unwrap();
    // No guest ships anything: only the non-frozen files are strays.
    let err = format!(
        "{:#}",
        crate::ship::stray_check(&layout, &[], &frozen).unwrap_err()
    );
    assert!(err.contains("traction_motor.wasm"), "{err}");
    for f in &frozen {
        assert!(
            !err.contains(&f.file),
            "{} is frozen, not a stray: {err}",
            f.file
        );
    }
    let stray = layout.resources.join("leftover.wasm");
    std::fs::write(&stray, b"x").unwrap();
    let guests = crate::guests::discover(&Layout::of_this_checkout()).unwrap();
    let shipped: Vec<&crate::guests::Guest> = guests.iter().filter(|g| g.ship).collect();
    let err = format!(
        "{:#}",
        crate::ship::stray_check(&layout, &shipped, &frozen).unwrap_err()
    );
    assert!(
        err.contains(
            "leftover.wasm which no guest.toml ships and guest-models/frozen.toml does not list"
        ),
        "{err}"
    );
    std::fs::remove_file(&stray).unwrap();
    crate::ship::stray_check(&layout, &shipped, &frozen).unwrap();
}

#[test]
fn the_frozen_list_is_strict() {
    let one = "[[frozen]]\nfile = \"a.wasm\"\nmodel = \"m\"\nworld = \"battery-model\"\nwit = \"0.1.0\"\nsource = \"s\"\nbuilt_from = \"dc319d9\"\nsha256 = \"72b1a557324bd80e49e53f2e69f439cb2dd149ea14a29df9e7f0297e0d32b4fe\"\n";
    assert_eq!(crate::frozen::parse(one).unwrap().len(), 1);
    let twice = format!("{one}{one}");
    assert!(
        format!("{:#}", crate::frozen::parse(&twice).unwrap_err())
            .contains("a.wasm is listed twice")
    );
    let upper = one.replace("72b1a557", "72B1A557");
    assert!(
        format!("{:#}", crate::frozen::parse(&upper).unwrap_err()).contains("64 lower-case hex")
    );
    let typo = one.replace("built_from", "built_at");
    assert!(format!("{:#}", crate::frozen::parse(&typo).unwrap_err()).contains("built_at"));
}
