//! The C build: project sources → core wasm module, with Debian's
//! clang-16 for wasm32-wasi (preview 1, reactor), lld-16, wasi-libc and
//! the wasm32 compiler-rt.
//!
//! What is compiled: every `*.c` at the project's top level, the SDK's
//! `vendor/vehron/*.c`, and the generated bindings of the project's world
//! in `vendor/vehron/gen/<world>/` (its `.c` and its component-type
//! object). The flags make the build deterministic and IEEE-exact: no
//! debug info, no fast-math, no FMA contraction, the project path mapped
//! away, symbols stripped; so the same sources give the same bytes from
//! any folder.

use std::ffi::{OsStr, OsString};
use std::path::{Path, PathBuf};
use std::process::Command;

use super::{BuildOptions, CoreModule};
use crate::error::AuthorError;
use crate::project::Project;

/// What our README's set-up runs to get the C toolchain.
pub(crate) const C_INSTALL: &str = "apt-get install -y clang-16 lld-16 wasi-libc libclang-rt-16-dev-wasm32";
/// Where Debian's wasi-libc puts the wasm32-wasi sysroot.
const WASI_SYSROOT: &str = "/usr/lib/wasm32-wasi";
const NEEDED_FOR: &str = "build a C model";
/// The SDK inside a project (`model new` copies guest-models/sdk/c there).
const SDK_DIR: &str = "vendor/vehron";
/// Where the core module goes, inside the project.
const TARGET_DIR: &str = "target/c";

pub(super) fn core_module(project: &Project, opts: &BuildOptions) -> Result<CoreModule, AuthorError> {
    let env = ToolEnv::from_process();
    let cc = find_toolchain(&env)?;
    let world = project.slot.world().replace('-', "_");
    let sources = sources(&project.dir, &world)?;
    let target = project.dir.join(TARGET_DIR);
    std::fs::create_dir_all(&target).map_err(|e| AuthorError::new(format!("{}: cannot create: {e}", target.display())))?;
    let out_rel = Path::new(TARGET_DIR).join(format!("{}.core.wasm", project.ident()));
    let out = project.dir.join(&out_rel);
    // A stale module must never be mistaken for this build's.
    let _ = std::fs::remove_file(&out);

    let args = clang_args(&project.dir, &world, &sources, &out_rel);
    if opts.verbose {
        let shown: Vec<String> = args.iter().map(|a| a.to_string_lossy().into_owned()).collect();
        eprintln!("  (in {}) {} {}", project.dir.display(), cc.display(), shown.join(" "));
    }
    let output = Command::new(&cc)
        .args(&args)
        .current_dir(&project.dir)
        // Nothing of the build time goes into the module.
        .env("SOURCE_DATE_EPOCH", "0")
        .output()
        .map_err(|e| AuthorError::new(format!("could not run {}: {e}", cc.display())).with_hint(format!("install the C toolchain with: {C_INSTALL}")))?;
    if opts.verbose {
        eprint!("{}", String::from_utf8_lossy(&output.stdout));
    }
    if !output.status.success() {
        // The compiler's own messages name the file, line and column
        // (relative to the project folder, where it runs).
        return Err(AuthorError::new(format!("{} could not build the model in {}:\n{}", cc.display(), project.dir.display(), String::from_utf8_lossy(&output.stderr).trim_end()))
            .with_hint("fix the first error above; file names are relative to the project folder"));
    }
    if opts.verbose {
        eprint!("{}", String::from_utf8_lossy(&output.stderr));
    }
    let bytes = std::fs::read(&out).map_err(|e| AuthorError::new(format!("{}: the compiler wrote no module: {e}", out.display())))?;
    let wasi_reactor = crate::componentize::imports_wasi_preview1(&bytes).map_err(|e| AuthorError::new(format!("{}: not a core wasm module: {e}", out.display())))?;
    // The linked component-type object carries the world already; the
    // driver embeds it again from wit/ and wit-component merges the two,
    // which also catches bindings that disagree with the project's WIT.
    Ok(CoreModule { bytes, embed_wit: true, wasi_reactor })
}

/// The environment the toolchain is looked up in (a value, so tests can
/// give their own).
struct ToolEnv {
    /// `$CC_WASM`: the C compiler to use instead of clang-16.
    cc_wasm: Option<OsString>,
    path: Option<OsString>,
    wasi_sysroot: PathBuf,
}

impl ToolEnv {
    fn from_process() -> ToolEnv {
        ToolEnv { cc_wasm: std::env::var_os("CC_WASM").filter(|v| !v.is_empty()), path: std::env::var_os("PATH"), wasi_sysroot: PathBuf::from(WASI_SYSROOT) }
    }
}

/// The C compiler, after checking each piece of the toolchain is there;
/// the first missing one is named with the command that installs it.
fn find_toolchain(env: &ToolEnv) -> Result<PathBuf, AuthorError> {
    let cc = match &env.cc_wasm {
        Some(cc) => find_program(cc, env.path.as_deref()).ok_or_else(|| {
            AuthorError::missing_tool(&format!("the C compiler {} (from $CC_WASM)", cc.to_string_lossy()), NEEDED_FOR, C_INSTALL)
                .with_hint(format!("point $CC_WASM at clang-16, or unset it and install clang-16 with: {C_INSTALL}"))
        })?,
        None => find_program(OsStr::new("clang-16"), env.path.as_deref()).ok_or_else(|| AuthorError::missing_tool("clang-16", NEEDED_FOR, C_INSTALL))?,
    };
    // clang runs the linker as wasm-ld; Debian's lld-16 provides it as
    // wasm-ld-16 on PATH and inside LLVM 16's own bin folder.
    if find_program(OsStr::new("wasm-ld-16"), env.path.as_deref()).is_none() {
        return Err(AuthorError::missing_tool("wasm-ld-16 (package lld-16)", NEEDED_FOR, C_INSTALL));
    }
    let libc = env.wasi_sysroot.join("libc.a");
    if !libc.is_file() || !env.wasi_sysroot.join("crt1-reactor.o").is_file() {
        return Err(AuthorError::missing_tool(&format!("wasi-libc ({})", libc.display()), NEEDED_FOR, C_INSTALL));
    }
    // The wasm32 builtins library clang links in (libclang-rt-16-dev-wasm32).
    let rt = Command::new(&cc).args(["--target=wasm32-wasi", "-print-libgcc-file-name"]).output().ok().filter(|o| o.status.success()).map(|o| PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()));
    match rt {
        Some(rt) if rt.is_file() => Ok(cc),
        rt => Err(AuthorError::missing_tool(&format!("the wasm32 compiler runtime ({})", rt.map_or("libclang_rt.builtins-wasm32.a".into(), |p| p.display().to_string())), NEEDED_FOR, C_INSTALL)),
    }
}

/// `name` as given when it holds a `/`, else the first executable of that
/// name on `path`.
fn find_program(name: &OsStr, path: Option<&OsStr>) -> Option<PathBuf> {
    let as_path = Path::new(name);
    if as_path.components().count() > 1 {
        return is_executable(as_path).then(|| as_path.to_path_buf());
    }
    std::env::split_paths(path?).map(|dir| dir.join(name)).find(|p| is_executable(p))
}

#[cfg(unix)]
fn is_executable(path: &Path) -> bool {
    use std::os::unix::fs::PermissionsExt;
    path.metadata().map(|m| m.is_file() && m.permissions().mode() & 0o111 != 0).unwrap_or(false)
}

#[cfg(not(unix))]
fn is_executable(path: &Path) -> bool {
    path.is_file()
}

/// The inputs, relative to the project folder and sorted (the link order
/// is part of the output): the project's `*.c`, the SDK's `*.c`, then the
/// world's bindings and component-type object.
fn sources(dir: &Path, world: &str) -> Result<Vec<PathBuf>, AuthorError> {
    let mut out = c_files(dir, Path::new(""))?;
    if out.is_empty() {
        return Err(AuthorError::new(format!("{}: no .c file at the top of the project", dir.display())).with_hint("the model's code goes in model.c next to vehron-model.toml"));
    }
    let sdk = Path::new(SDK_DIR);
    let gen = sdk.join("gen").join(world);
    let header = gen.join(format!("{world}.h"));
    if !dir.join(&header).is_file() || !dir.join(sdk).join("vehron_sdk.h").is_file() {
        return Err(AuthorError::new(format!("{}: the C SDK is missing or incomplete (no {} or {}/vehron_sdk.h)", dir.display(), header.display(), SDK_DIR))
            .with_hint("the project's vendor/vehron/ is the SDK `vehron model new` writes; copy it from a freshly made project of the same slot"));
    }
    out.extend(c_files(dir, sdk)?);
    out.push(gen.join(format!("{world}.c")));
    out.push(gen.join(format!("{world}_component_type.o")));
    Ok(out)
}

/// The `*.c` files directly in `dir/rel`, as `rel/NAME.c`, sorted.
fn c_files(dir: &Path, rel: &Path) -> Result<Vec<PathBuf>, AuthorError> {
    let folder = dir.join(rel);
    let entries = std::fs::read_dir(&folder).map_err(|e| AuthorError::new(format!("{}: cannot read: {e}", folder.display())))?;
    let mut names: Vec<OsString> = entries.flatten().filter(|e| e.path().is_file()).map(|e| e.file_name()).filter(|n| Path::new(n).extension() == Some(OsStr::new("c"))).collect();
    names.sort();
    Ok(names.into_iter().map(|n| rel.join(n)).collect())
}

/// The compiler's arguments for a build run in `dir`.
fn clang_args(dir: &Path, world: &str, sources: &[PathBuf], out: &Path) -> Vec<OsString> {
    let map = |flag: &str| {
        let mut a = OsString::from(flag);
        a.push(dir.as_os_str());
        a.push("=.");
        a
    };
    let mut args: Vec<OsString> = [
        "--target=wasm32-wasi",
        "-mexec-model=reactor",
        "-O2",
        "-std=c11",
        "-Wall",
        "-Wextra",
        "-Werror",
        "-Wno-unused-parameter",
        // IEEE-exact: no fused multiply-adds, no fast-math; -fno-math-errno
        // only lets sqrt become the exact f64.sqrt instruction.
        "-ffp-contract=off",
        "-fno-fast-math",
        "-fno-math-errno",
        "-fno-ident",
    ]
    .into_iter()
    .map(OsString::from)
    .collect();
    args.extend([map("-ffile-prefix-map="), map("-fdebug-prefix-map="), map("-fmacro-prefix-map=")]);
    let mut include = |p: PathBuf| {
        let mut a = OsString::from("-I");
        a.push(p.as_os_str());
        args.push(a);
    };
    include(PathBuf::from(SDK_DIR));
    include(Path::new(SDK_DIR).join("gen").join(world));
    args.extend(["-Wl,--strip-all", "-Wl,--no-export-dynamic"].map(OsString::from));
    args.extend(sources.iter().map(|s| s.as_os_str().to_owned()));
    args.push("-o".into());
    args.push(out.as_os_str().to_owned());
    args
}

#[cfg(test)]
mod tests;
