//! The driver's refusals and its atomic write, without a toolchain.

use super::*;

fn write_project(dir: &Path, toml: &str) {
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(dir.join(crate::project::PROJECT_FILE), toml).unwrap();
}

#[test]
fn a_folder_without_a_project_file_is_a_project_error() {
    let tmp = tempfile::tempdir().unwrap();
    let e = build(tmp.path(), &BuildOptions::default()).unwrap_err();
    assert_eq!(e.stage, BuildStage::Project);
    assert!(e.error.message.contains("vehron-model.toml: cannot read"), "{e}");
}

#[test]
fn a_c_or_go_project_without_its_wit_copy_is_a_project_error() {
    let tmp = tempfile::tempdir().unwrap();
    for lang in ["c", "go"] {
        let dir = tmp.path().join(lang);
        write_project(&dir, &format!("[model]\nname = \"m\"\nslot = \"hvac\"\nlanguage = \"{lang}\"\nwit = \"0.2.0\"\n"));
        let e = build(&dir, &BuildOptions::default()).unwrap_err();
        assert_eq!(e.stage, BuildStage::Project, "{e}");
        assert!(e.error.message.ends_with(&format!("no WIT folder; a {lang} project embeds its world from it")), "{e}");
        std::fs::create_dir(dir.join("wit")).unwrap();
        std::fs::write(dir.join("wit/worlds.wit"), "package x:y@1.0.0;\nworld other {}\n").unwrap();
        let e = build(&dir, &BuildOptions::default()).unwrap_err();
        assert_eq!(e.stage, BuildStage::Project, "{e}");
        assert!(e.error.message.contains("no world 'hvac-model'"), "{e}");
    }
}

#[test]
fn the_atomic_write_replaces_whole_files_and_leaves_no_temporary() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("out/m.wasm");
    write_atomically(&path, b"first").unwrap();
    write_atomically(&path, b"second").unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), b"second");
    let names: Vec<_> = std::fs::read_dir(tmp.path().join("out")).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(names, ["m.wasm"]);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        assert_eq!(std::fs::metadata(&path).unwrap().permissions().mode() & 0o777, 0o644);
    }
    // A path whose folder cannot be made (a file is in the way) fails cleanly.
    std::fs::write(tmp.path().join("blocker"), "x").unwrap();
    let e = write_atomically(&tmp.path().join("blocker/m.wasm"), b"x").unwrap_err();
    assert!(e.message.contains("blocker/m.wasm"), "{e}");
}

#[test]
fn sha256_is_lower_case_hex() {
    assert_eq!(sha256_hex(b"abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}
