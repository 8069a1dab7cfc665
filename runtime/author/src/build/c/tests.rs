//! Tests of the C build: flags, missing tools, the import check, and real
//! builds of the battery template (these need Debian's C toolchain and fail
//! when it is missing, with the command that installs it).

use std::path::{Path, PathBuf};

use super::*;
use crate::project::Slot;

fn tool_env(path: &Path, sysroot: &Path) -> ToolEnv {
    ToolEnv { cc_wasm: None, path: Some(path.as_os_str().to_owned()), wasi_sysroot: sysroot.to_path_buf() }
}

/// An executable shell script `dir/name` printing `stdout`.
fn fake_tool(dir: &Path, name: &str, stdout: &str) {
    use std::os::unix::fs::PermissionsExt;
    let p = dir.join(name);
    std::fs::write(&p, format!("#!/bin/sh\necho '{stdout}'\n")).unwrap();
    std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o755)).unwrap();
}

fn assert_names(e: &AuthorError, tool: &str) {
    assert!(e.message.contains(tool), "{e:?} should name {tool}");
    assert!(e.hint.as_deref().unwrap_or("").contains(C_INSTALL), "{e:?} should give the install command");
}

#[test]
fn the_flags_are_deterministic_and_exact() {
    let dir = Path::new("/home/someone/my-battery");
    let sources = [PathBuf::from("model.c"), PathBuf::from("vendor/vehron/vehron_sdk.c")];
    let args: Vec<String> = clang_args(dir, "battery_model", &sources, Path::new("target/c/x.core.wasm")).into_iter().map(|a| a.into_string().unwrap()).collect();
    for flag in ["--target=wasm32-wasi", "-mexec-model=reactor", "-O2", "-ffp-contract=off", "-fno-fast-math", "-Werror", "-fno-ident", "-Wl,--strip-all"] {
        assert!(args.iter().any(|a| a == flag), "{flag} missing from {args:?}");
    }
    assert!(!args.iter().any(|a| a.starts_with("-g") || a == "-ffast-math"), "{args:?}");
    for map in ["-ffile-prefix-map=", "-fdebug-prefix-map=", "-fmacro-prefix-map="] {
        assert!(args.contains(&format!("{map}/home/someone/my-battery=.")), "{map} missing from {args:?}");
    }
    assert!(args.contains(&"-Ivendor/vehron".to_string()) && args.contains(&"-Ivendor/vehron/gen/battery_model".to_string()));
    // Sources in the given order, then the output last.
    let n = args.len();
    assert_eq!(&args[n - 4..], ["model.c", "vendor/vehron/vehron_sdk.c", "-o", "target/c/x.core.wasm"]);
}

#[test]
fn cc_wasm_pointing_at_nothing_is_named() {
    let empty = tempfile::tempdir().unwrap();
    let mut env = tool_env(empty.path(), empty.path());
    env.cc_wasm = Some("/nonexistent/clang-99".into());
    let e = find_toolchain(&env).unwrap_err();
    assert!(e.message.contains("/nonexistent/clang-99") && e.message.contains("$CC_WASM"), "{e:?}");
    assert!(e.hint.unwrap().contains(C_INSTALL));
}

#[test]
fn each_missing_piece_is_named_with_the_install_command() {
    let bin = tempfile::tempdir().unwrap();
    let sysroot = tempfile::tempdir().unwrap();
    let env = tool_env(bin.path(), sysroot.path());
    assert_names(&find_toolchain(&env).unwrap_err(), "clang-16");
    let rt = bin.path().join("libclang_rt.builtins-wasm32.a");
    fake_tool(bin.path(), "clang-16", &rt.display().to_string());
    assert_names(&find_toolchain(&env).unwrap_err(), "wasm-ld-16");
    fake_tool(bin.path(), "wasm-ld-16", "");
    assert_names(&find_toolchain(&env).unwrap_err(), "wasi-libc");
    std::fs::write(sysroot.path().join("libc.a"), "").unwrap();
    std::fs::write(sysroot.path().join("crt1-reactor.o"), "").unwrap();
    assert_names(&find_toolchain(&env).unwrap_err(), "libclang_rt.builtins-wasm32.a");
    std::fs::write(&rt, "").unwrap();
    assert_eq!(find_toolchain(&env).unwrap(), bin.path().join("clang-16"));
}

/// A module importing `func` from `module` (type 0: no params, no results).
fn module_importing(module: &str, func: &str) -> Vec<u8> {
    let mut imports = vec![1u8, module.len() as u8];
    imports.extend(module.as_bytes());
    imports.push(func.len() as u8);
    imports.extend(func.as_bytes());
    imports.extend([0, 0]);
    let mut m = b"\0asm\x01\0\0\0".to_vec();
    m.extend([0, 3, 1, b'x', 7]); // a custom section first
    m.extend([1, 4, 1, 0x60, 0, 0]); // type section
    m.push(2);
    m.push(imports.len() as u8);
    m.extend(imports);
    m
}

#[test]
fn wasi_imports_are_found_in_the_import_section() {
    use crate::componentize::imports_wasi_preview1;
    assert!(imports_wasi_preview1(&module_importing("wasi_snapshot_preview1", "fd_write")).unwrap());
    assert!(!imports_wasi_preview1(&module_importing("env", "wasi_snapshot_preview1")).unwrap());
    assert!(!imports_wasi_preview1(b"\0asm\x01\0\0\0").unwrap());
    let m = module_importing("wasi_snapshot_preview1", "fd_write");
    assert!(imports_wasi_preview1(&m[..m.len() - 5]).is_err(), "a truncated module is an error");
    assert!(imports_wasi_preview1(b"not wasm").is_err());
}

// ------------------------------------------------ real builds (clang-16)

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The `slot` template as `vehron model new NAME --slot SLOT --lang c`
/// writes it (placeholders, the SDK with only its world, the WIT).
fn template_project(parent: &Path, name: &str, slot: Slot) -> Project {
    let dir = parent.join(name);
    let ident = name.replace('-', "_");
    copy_tree(&repo().join("guest-models/templates/c").join(slot.name()), &dir, &|text| text.replace("{{name}}", name).replace("{{ident}}", &ident).replace("{{vehron_version}}", "0.1.0"));
    let sdk = repo().join("guest-models/sdk/c");
    let vendor = dir.join("vendor/vehron");
    let world = slot.world().replace('-', "_");
    std::fs::create_dir_all(vendor.join("gen")).unwrap();
    for f in ["vehron_sdk.h", "vehron_sdk.c", "README.md"] {
        std::fs::copy(sdk.join(f), vendor.join(f)).unwrap();
    }
    copy_tree(&sdk.join("gen").join(&world), &vendor.join("gen").join(&world), &|t| t.to_string());
    copy_tree(&repo().join("wit/since_v0.2.0"), &dir.join("wit"), &|t| t.to_string());
    Project { dir, name: name.into(), slot, language: crate::project::Language::C, wit: "0.2.0".into() }
}

fn battery_project(parent: &Path, name: &str) -> Project {
    template_project(parent, name, Slot::Battery)
}

/// Compiles `sources` for this machine with `cc` (what the templates'
/// README gives), runs the program and returns its stdout.
fn run_native(dir: &Path, world: &str, sources: &[&str]) -> String {
    let exe = dir.join("native_test");
    let out = Command::new("cc")
        .current_dir(dir)
        .args(["-std=c11", "-O2", "-Wall", "-Wextra", "-Werror"])
        .arg(format!("-I{SDK_DIR}"))
        .arg(format!("-I{SDK_DIR}/gen/{world}"))
        .args(sources)
        .args(["-lm", "-o"])
        .arg(&exe)
        .output()
        .unwrap_or_else(|e| panic!("cc (the host C compiler) is needed for the native tests: {e}; install it with: apt-get install -y gcc"));
    assert!(out.status.success(), "cc failed in {}:\n{}", dir.display(), String::from_utf8_lossy(&out.stderr));
    let run = Command::new(&exe).output().unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout).into_owned();
    assert!(run.status.success(), "{} failed:\n{stdout}{}", exe.display(), String::from_utf8_lossy(&run.stderr));
    stdout
}

#[test]
fn the_sdk_helper_passes_its_native_tests() {
    let d = tempfile::tempdir().unwrap();
    let vendor = d.path().join(SDK_DIR);
    copy_tree(&repo().join("guest-models/sdk/c"), &vendor, &|t| t.to_string());
    let stdout = run_native(d.path(), "battery_model", &["vendor/vehron/vehron_sdk.c", "vendor/vehron/tests/test_sdk.c"]);
    assert!(stdout.contains(" 0 failed"), "{stdout}");
}

#[test]
fn each_template_passes_its_native_tests_and_builds_without_wasi() {
    for slot in Slot::ALL {
        let d = tempfile::tempdir().unwrap();
        let p = template_project(d.path(), &format!("my-{}", slot.name()), slot);
        let world = slot.world().replace('-', "_");
        let stdout = run_native(&p.dir, &world, &["model.c", "vendor/vehron/vehron_sdk.c", "tests/test_model.c"]);
        assert!(stdout.contains(" 0 failed"), "{}: {stdout}", slot.name());
        let core = core_module(&p, &BuildOptions::default()).unwrap_or_else(|e| panic!("{}: {e}: {:?}", slot.name(), e.hint));
        assert!(!core.wasi_reactor, "{}: the template imports WASI", slot.name());
    }
}

fn copy_tree(from: &Path, to: &Path, text: &dyn Fn(&str) -> String) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().flatten() {
        let (src, dst) = (e.path(), to.join(e.file_name()));
        if e.file_name() == "target" {
            continue; // a build folder (the bindgen's), never part of a project
        }
        if src.is_dir() {
            copy_tree(&src, &dst, text);
        } else if let Ok(s) = std::fs::read_to_string(&src) {
            std::fs::write(&dst, text(&s)).unwrap();
        } else {
            std::fs::copy(&src, &dst).unwrap();
        }
    }
}

#[test]
fn the_battery_template_builds_to_the_same_bytes_from_any_folder() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let deep = b.path().join("some/deeper/folder");
    let one = core_module(&battery_project(a.path(), "cell-x"), &BuildOptions::default()).unwrap_or_else(|e| panic!("{e}: {:?}", e.hint));
    let two = core_module(&battery_project(&deep, "cell-x"), &BuildOptions::default()).unwrap();
    assert_eq!(&one.bytes[..4], b"\0asm");
    assert!(one.bytes == two.bytes, "the core module depends on the project's folder");
    assert!(!one.wasi_reactor, "the SDK must not pull WASI into a model");
    assert!(one.embed_wit);
    assert!(a.path().join("cell-x/target/c/cell_x.core.wasm").is_file());
}

#[test]
fn compiler_errors_reach_the_author_with_file_and_line() {
    let d = tempfile::tempdir().unwrap();
    let p = battery_project(d.path(), "broken");
    let model = p.dir.join("model.c");
    let text = std::fs::read_to_string(&model).unwrap();
    std::fs::write(&model, text.replacen("M.ready = false;", "M.ready = undeclared_thing;", 1)).unwrap();
    let e = core_module(&p, &BuildOptions::default()).err().expect("a compile error");
    assert!(e.message.contains("undeclared_thing"), "{e}");
    // The compiler's part names files relative to the project.
    let (_, compiler) = e.message.split_once(":\n").expect("the compiler's messages follow");
    assert!(compiler.contains("model.c:") && !compiler.contains(d.path().to_str().unwrap()), "{e}");
}

#[test]
fn a_project_without_the_sdk_is_refused_with_a_hint() {
    let d = tempfile::tempdir().unwrap();
    let p = battery_project(d.path(), "no-sdk");
    std::fs::remove_dir_all(p.dir.join("vendor")).unwrap();
    let e = core_module(&p, &BuildOptions::default()).err().expect("no SDK");
    assert!(e.message.contains("C SDK") && e.hint.as_deref().unwrap_or("").contains("vendor/vehron"), "{e}");
}
