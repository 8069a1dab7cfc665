//! The Rust build: a project's crate → core wasm module, with cargo.
//!
//! The project is its own workspace with a pinned Cargo.lock and a fixed
//! `[profile.release]`; this adds what makes the bytes independent of the
//! machine: `--locked`, an environment scrubbed of settings that would
//! override the profile, and `--remap-path-prefix` for every absolute path
//! that can reach the output. The module carries its WIT world already
//! (wit-bindgen embeds it), and imports no WASI.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::Command;

use super::{BuildOptions, CoreModule};
use crate::error::AuthorError;
use crate::project::Project;

/// The only target a Rust model is built for: it imports nothing.
pub const TARGET: &str = "wasm32-unknown-unknown";
const INSTALL_TARGET: &str = "rustup target add wasm32-unknown-unknown";
const INSTALL_RUST: &str = "rustup (https://rustup.rs), then: rustup target add wasm32-unknown-unknown";

pub(super) fn core_module(project: &Project, opts: &BuildOptions) -> Result<CoreModule, AuthorError> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    build_with(project, opts, &cargo)
}

/// The build with the cargo program given (`$CARGO` or `cargo`).
fn build_with(project: &Project, opts: &BuildOptions, cargo: &std::ffi::OsStr) -> Result<CoreModule, AuthorError> {
    let sysroot = rustc_sysroot()?;
    require_target(&sysroot)?;
    let target_dir = opts.cache_dir.clone().unwrap_or_else(|| project.dir.join("target"));
    let mut cmd = Command::new(cargo);
    cmd.args(cargo_args(&project.dir, &target_dir, opts.verbose));
    scrub_env(&mut cmd);
    cmd.env("CARGO_ENCODED_RUSTFLAGS", encoded_rustflags(&remaps(&project.dir, &target_dir, &sysroot)));
    if opts.verbose {
        eprintln!("running: {} {}", Path::new(cargo).display(), shown(&cargo_args(&project.dir, &target_dir, true)));
    }
    // stdout and stderr are inherited: the compiler's messages reach the
    // author as cargo prints them.
    let status = cmd.status().map_err(|e| {
        if e.kind() == std::io::ErrorKind::NotFound {
            AuthorError::missing_tool("cargo", "build a Rust model", INSTALL_RUST)
        } else {
            AuthorError::new(format!("could not start cargo ({}): {e}", Path::new(cargo).display()))
        }
    })?;
    if !status.success() {
        return Err(AuthorError::new(format!("cargo build of {} failed ({status}); the compiler's messages are above", project.dir.display())).with_hint(format!(
            "fix the code and build again; `cargo test` in {} runs the model's host tests, and \
             `vehron model build {} --verbose` shows the exact cargo command",
            project.dir.display(),
            project.dir.display()
        )));
    }
    let artifact = artifact_path(&target_dir, &project.ident());
    let bytes = std::fs::read(&artifact).map_err(|e| {
        AuthorError::new(format!("cargo reported success but {} cannot be read: {e}", artifact.display()))
            .with_hint("check that Cargo.toml keeps [lib] crate-type = [\"cdylib\", \"rlib\"] and the package name of vehron-model.toml")
    })?;
    Ok(CoreModule { bytes, embed_wit: false, wasi_reactor: false })
}

/// The arguments of the one `cargo build`.
fn cargo_args(project_dir: &Path, target_dir: &Path, verbose: bool) -> Vec<OsString> {
    let mut args: Vec<OsString> = ["build", "--release", "--locked", "--target", TARGET].map(OsString::from).to_vec();
    args.push("--manifest-path".into());
    args.push(project_dir.join("Cargo.toml").into());
    args.push("--target-dir".into());
    args.push(target_dir.into());
    if !verbose {
        // Warnings and errors still pass through; only progress lines go.
        args.push("--quiet".into());
    }
    args
}

/// Where cargo writes the module of the package `ident`.
fn artifact_path(target_dir: &Path, ident: &str) -> PathBuf {
    target_dir.join(TARGET).join("release").join(format!("{ident}.wasm"))
}

/// Environment that would change the output behind the project's profile:
/// other rustflags, profile overrides, a preset target or target dir.
fn overrides_output(key: &str) -> bool {
    key == "RUSTFLAGS"
        || key == "CARGO_ENCODED_RUSTFLAGS"
        || key == "CARGO_BUILD_RUSTFLAGS"
        || key == "CARGO_BUILD_TARGET"
        || key == "CARGO_TARGET_DIR"
        || key == "CARGO_BUILD_TARGET_DIR"
        || key == "CARGO_BUILD_INCREMENTAL"
        || key == "CARGO_INCREMENTAL"
        || key.starts_with("CARGO_PROFILE_")
        || (key.starts_with("CARGO_TARGET_") && key.ends_with("_RUSTFLAGS"))
}

fn scrub_env(cmd: &mut Command) {
    for (key, _) in std::env::vars_os() {
        let key = key.to_string_lossy();
        if overrides_output(&key) {
            cmd.env_remove(key.as_ref());
        }
    }
}

/// Absolute paths that can reach the output and the fixed names they get:
/// the toolchain, Cargo's home (registry sources), the project and the
/// target dir. Later mappings win in rustc, so the most specific is last.
fn remaps(project_dir: &Path, target_dir: &Path, sysroot: &Path) -> Vec<(PathBuf, &'static str)> {
    let cargo_home = std::env::var_os("CARGO_HOME").map(PathBuf::from).or_else(|| std::env::var_os("HOME").map(|h| Path::new(&h).join(".cargo")));
    let mut maps = vec![(sysroot.to_path_buf(), "/rust-sysroot")];
    if let Some(home) = cargo_home {
        maps.push((home, "/cargo"));
    }
    maps.push((project_dir.to_path_buf(), "/model"));
    maps.push((target_dir.to_path_buf(), "/model-target"));
    maps
}

/// `--remap-path-prefix` flags in cargo's encoding (0x1f between flags),
/// each path as given and, when different, its canonical form.
fn encoded_rustflags(maps: &[(PathBuf, &str)]) -> OsString {
    let mut flags: Vec<OsString> = Vec::new();
    for (from, to) in maps {
        let canonical = from.canonicalize().unwrap_or_else(|_| from.clone());
        let forms = if canonical == *from { vec![from.clone()] } else { vec![from.clone(), canonical] };
        for form in forms {
            let mut flag = OsString::from("--remap-path-prefix=");
            flag.push(form.as_os_str());
            flag.push("=");
            flag.push(to);
            flags.push(flag);
        }
    }
    flags.join(std::ffi::OsStr::new("\u{1f}"))
}

/// The sysroot of the `rustc` cargo will use (`$RUSTC`, like cargo).
fn rustc_sysroot() -> Result<PathBuf, AuthorError> {
    let rustc = std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into());
    let out = Command::new(&rustc).args(["--print", "sysroot"]).output().map_err(|e| {
        if e.kind() == std::io::ErrorKind::NotFound {
            AuthorError::missing_tool("rustc", "build a Rust model", INSTALL_RUST)
        } else {
            AuthorError::new(format!("could not run {}: {e}", Path::new(&rustc).display()))
        }
    })?;
    if !out.status.success() {
        return Err(AuthorError::new(format!("`{} --print sysroot` failed: {}", Path::new(&rustc).display(), String::from_utf8_lossy(&out.stderr).trim())));
    }
    Ok(PathBuf::from(String::from_utf8_lossy(&out.stdout).trim()))
}

/// Fails unless the standard library for [`TARGET`] is in `sysroot`.
fn require_target(sysroot: &Path) -> Result<(), AuthorError> {
    let lib = sysroot.join("lib").join("rustlib").join(TARGET).join("lib");
    let has_std = std::fs::read_dir(&lib).map(|entries| entries.flatten().any(|e| e.file_name().to_string_lossy().starts_with("libstd-"))).unwrap_or(false);
    if !has_std {
        return Err(AuthorError::missing_tool(&format!("the Rust target {TARGET}"), "build a Rust model", INSTALL_TARGET));
    }
    Ok(())
}

fn shown(args: &[OsString]) -> String {
    args.iter().map(|a| a.to_string_lossy().into_owned()).collect::<Vec<_>>().join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cargo_builds_the_project_locked_for_the_wasm_target() {
        let args = cargo_args(Path::new("/p/my-battery"), Path::new("/cache"), false);
        let args: Vec<String> = args.iter().map(|a| a.to_string_lossy().into_owned()).collect();
        assert_eq!(args, ["build", "--release", "--locked", "--target", "wasm32-unknown-unknown", "--manifest-path", "/p/my-battery/Cargo.toml", "--target-dir", "/cache", "--quiet"]);
        assert!(!cargo_args(Path::new("/p"), Path::new("/t"), true).contains(&OsString::from("--quiet")));
        assert_eq!(artifact_path(Path::new("/t"), "my_battery"), Path::new("/t/wasm32-unknown-unknown/release/my_battery.wasm"));
    }

    #[test]
    fn every_path_is_remapped_with_the_most_specific_last() {
        let d = tempfile::tempdir().unwrap();
        let project = d.path().join("my-battery");
        std::fs::create_dir(&project).unwrap();
        let target = project.join("target");
        let maps = remaps(&project, &target, Path::new("/opt/rust"));
        let names: Vec<&str> = maps.iter().map(|(_, to)| *to).collect();
        assert_eq!(names.first(), Some(&"/rust-sysroot"));
        assert_eq!(&names[names.len() - 2..], ["/model", "/model-target"]);
        let flags = encoded_rustflags(&maps).to_string_lossy().into_owned();
        let flags: Vec<&str> = flags.split('\u{1f}').collect();
        assert!(flags.contains(&"--remap-path-prefix=/opt/rust=/rust-sysroot"), "{flags:?}");
        let project_flag = format!("--remap-path-prefix={}=/model", project.display());
        let target_flag = format!("--remap-path-prefix={}=/model-target", target.display());
        let at = |f: &str| flags.iter().position(|x| *x == f).unwrap_or_else(|| panic!("{f} in {flags:?}"));
        assert!(at(&project_flag) < at(&target_flag));
    }

    #[test]
    fn settings_that_change_the_output_are_scrubbed() {
        for key in ["RUSTFLAGS", "CARGO_ENCODED_RUSTFLAGS", "CARGO_PROFILE_RELEASE_LTO", "CARGO_TARGET_DIR"] {
            assert!(overrides_output(key), "{key}");
        }
        assert!(overrides_output("CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS"));
        for key in ["CARGO_HOME", "PATH", "RUSTUP_TOOLCHAIN", "CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_LINKER"] {
            assert!(!overrides_output(key), "{key}");
        }
    }

    #[test]
    fn a_missing_cargo_names_the_tool_and_its_install_command() {
        let d = tempfile::tempdir().unwrap();
        let toml = "[model]\nname = \"my-battery\"\nslot = \"battery\"\nlanguage = \"rust\"\nwit = \"0.2.0\"\n";
        std::fs::write(d.path().join(crate::project::PROJECT_FILE), toml).unwrap();
        let project = Project::load(d.path()).unwrap();
        let missing = d.path().join("no-such-cargo");
        let e = build_with(&project, &BuildOptions::default(), missing.as_os_str()).err().expect("no cargo, no module");
        assert!(e.message.starts_with("cargo is needed to build a Rust model"), "{e}");
        assert!(e.hint.as_deref().is_some_and(|h| h.contains("rustup")), "{e:?}");
        assert!(!d.path().join("target").exists(), "nothing is written when the build cannot start");
    }

    #[test]
    fn a_missing_target_names_the_command_that_installs_it() {
        let d = tempfile::tempdir().unwrap();
        let e = require_target(d.path()).unwrap_err();
        assert!(e.message.contains("wasm32-unknown-unknown"), "{e}");
        assert_eq!(e.hint.as_deref(), Some("install it with: rustup target add wasm32-unknown-unknown"));
        let lib = d.path().join("lib/rustlib/wasm32-unknown-unknown/lib");
        std::fs::create_dir_all(&lib).unwrap();
        std::fs::write(lib.join("libstd-0123.rlib"), b"").unwrap();
        assert!(require_target(d.path()).is_ok());
    }
}
