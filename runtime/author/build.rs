//! Embeds what `vehron model new` writes into a project: the templates
//! (guest-models/templates/), the SDKs (guest-models/sdk/{rust,c,go}/) and
//! the WIT the projects target (wit/since_v0.2.0/), so the binary alone
//! can write a self-contained project from any folder.
//!
//! Only source files are embedded: an explicit allow-list of extensions and
//! names, and no `target/`, `out/` or hidden folders, so build junk lying in
//! a checkout never ends up in the binary. Symlinks are followed (the Rust
//! SDK reaches its WIT through one), so the binary holds real files.

use std::fmt::Write;
use std::path::{Path, PathBuf};

/// File extensions a template or SDK may ship.
const EXTENSIONS: &[&str] = &["rs", "toml", "lock", "md", "wit", "c", "h", "go", "mod", "sum", "csv", "yaml", "txt", "sh"];
/// Files without one of those extensions that are still sources.
const NAMES: &[&str] = &["Makefile", ".gitignore", "LICENSE-APACHE", "LICENSE-MIT"];
/// The generated component-type objects of the C bindings (wit-bindgen-c
/// writes one per world next to its header); no other object file.
const COMPONENT_TYPE_OBJECT: &str = "_component_type.o";
/// Folders never embedded: build outputs.
const SKIP_DIRS: &[&str] = &["target", "out", "node_modules"];

fn main() {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    let repo = manifest.parent().and_then(Path::parent).expect("runtime/author lives two levels below the repository root");
    let roots = [
        ("templates", repo.join("guest-models/templates")),
        ("sdk/rust", repo.join("guest-models/sdk/rust")),
        ("sdk/c", repo.join("guest-models/sdk/c")),
        ("sdk/go", repo.join("guest-models/sdk/go")),
        ("wit", repo.join("wit/since_v0.2.0")),
    ];
    let mut files: Vec<(String, PathBuf)> = Vec::new();
    for (prefix, dir) in &roots {
        // Watched even when missing (cargo then reruns this script on every
        // build, which is cheap), so a folder that appears later is picked
        // up; a missing one embeds nothing and `model new` says so.
        println!("cargo:rerun-if-changed={}", dir.display());
        walk(dir, prefix, &mut files);
    }
    files.sort();
    let mut out = String::from("/// `(logical path, bytes)` of every embedded file, sorted by path.\npub static EMBEDDED: &[(&str, &[u8])] = &[\n");
    for (logical, path) in &files {
        println!("cargo:rerun-if-changed={}", path.display());
        let _ = writeln!(out, "    ({logical:?}, include_bytes!({:?})),", path.display().to_string());
    }
    out.push_str("];\n");
    let dest = Path::new(&std::env::var("OUT_DIR").unwrap()).join("embedded.rs");
    std::fs::write(dest, out).unwrap();
}

fn walk(dir: &Path, logical: &str, files: &mut Vec<(String, PathBuf)>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for entry in entries.flatten() {
        let path = entry.path();
        let name = entry.file_name().to_string_lossy().into_owned();
        // metadata() follows symlinks: a linked folder is embedded as files.
        let Ok(meta) = std::fs::metadata(&path) else { continue };
        let child = format!("{logical}/{name}");
        if meta.is_dir() {
            if !(name.starts_with('.') || SKIP_DIRS.contains(&name.as_str())) {
                walk(&path, &child, files);
            }
        } else if meta.is_file() && is_source(&name) {
            files.push((child, path));
        }
    }
}

fn is_source(name: &str) -> bool {
    if NAMES.contains(&name) || name.ends_with(COMPONENT_TYPE_OBJECT) {
        return true;
    }
    match name.rsplit_once('.') {
        Some((stem, ext)) => !stem.is_empty() && EXTENSIONS.contains(&ext),
        None => false,
    }
}
