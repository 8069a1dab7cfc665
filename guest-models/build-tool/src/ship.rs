//! The prebuilt models in `resources/models/`: shipping them with their
//! README, and checking that they are exactly what the sources build.

use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use sha2::{Digest, Sha256};

use crate::componentize;
use crate::frozen::{self, Frozen};
use crate::guests::Guest;
use crate::layout::Layout;
use crate::toolchain;

/// The command that rebuilds everything, as the README gives it.
pub const REBUILD: &str = "cargo run --release --locked --manifest-path guest-models/Cargo.toml -p vehron-guest-build -- all";
/// The command that verifies the shipped files.
pub const CHECK: &str = "cargo run --release --locked --manifest-path guest-models/Cargo.toml -p vehron-guest-build -- check";

pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .fold(String::new(), |mut s, b| {
            let _ = write!(s, "{b:02x}");
            s
        })
}

/// One shipped file, as the README lists it.
struct Entry {
    file: String,
    model: String,
    world: String,
    wit_version: String,
    source: String,
    imports: Vec<String>,
    sha256: String,
    bytes: usize,
}

fn entries(layout: &Layout, shipped: &[&Guest], out: &Path) -> Result<Vec<Entry>> {
    shipped
        .iter()
        .map(|g| {
            let bytes = std::fs::read(out.join(&g.output))?;
            let interface = componentize::inspect(&bytes)?;
            Ok(Entry {
                file: g.output.clone(),
                model: g.name.clone(),
                world: g.world.clone(),
                wit_version: g.wit_version.clone(),
                source: layout.display_rel(&g.dir),
                imports: interface.imports,
                sha256: sha256_hex(&bytes),
                bytes: bytes.len(),
            })
        })
        .collect()
}

/// A frozen file as the README lists it: its interface read from the file.
fn frozen_entries(layout: &Layout, frozen: &[Frozen]) -> Result<Vec<(Entry, String)>> {
    frozen
        .iter()
        .map(|f| {
            let bytes = std::fs::read(layout.resources.join(&f.file))?;
            let interface =
                componentize::inspect(&bytes).with_context(|| format!("frozen {}", f.file))?;
            let entry = Entry {
                file: f.file.clone(),
                model: f.model.clone(),
                world: f.world.clone(),
                wit_version: f.wit.clone(),
                source: f.source.clone(),
                imports: interface.imports,
                sha256: sha256_hex(&bytes),
                bytes: bytes.len(),
            };
            Ok((entry, f.built_from.clone()))
        })
        .collect()
}

fn imports_cell(imports: &[String]) -> String {
    if imports.is_empty() {
        "none".to_string()
    } else {
        imports
            .iter()
            .map(|i| format!("`{i}`"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

fn readme(entries: &[Entry], frozen: &[(Entry, String)], rustc: &str) -> String {
    let mut s = String::from(
        "# Prebuilt models\n\n\
         WebAssembly components built from `guest-models/` by `vehron-guest-build`.\n\
         This file is generated with them: do not edit it by hand.\n\n\
         | file | model | world | WIT | source | imports | sha256 | bytes |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    for e in entries {
        let _ = writeln!(
            s,
            "| `{}` | {} | `{}` | `vehron:models@{}` | `{}/` | {} | `{}` | {} |",
            e.file,
            e.model,
            e.world,
            e.wit_version,
            e.source,
            imports_cell(&e.imports),
            e.sha256,
            e.bytes
        );
    }
    if !frozen.is_empty() {
        s.push_str(
            "\n## Frozen components\n\n\
             No source in this checkout builds these any more; they are kept byte for byte \
             (listed with their sha256 in `guest-models/frozen.toml`, which `check` verifies). \
             Each was built by `vehron-guest-build all` from its source folder at the commit given.\n\n\
             | file | model | world | WIT | source | built from | imports | sha256 | bytes |\n\
             |---|---|---|---|---|---|---|---|---|\n",
        );
    }
    for (e, commit) in frozen {
        let _ = writeln!(
            s,
            "| `{}` | {} | `{}` | `vehron:models@{}` | `{}/` | `{}` | {} | `{}` | {} |",
            e.file,
            e.model,
            e.world,
            e.wit_version,
            e.source,
            commit,
            imports_cell(&e.imports),
            e.sha256,
            e.bytes
        );
    }
    let with_wasi: Vec<&str> = entries
        .iter()
        .chain(frozen.iter().map(|(e, _)| e))
        .filter(|e| e.imports.iter().any(|i| i.starts_with("wasi:")))
        .map(|e| e.file.as_str())
        .collect();
    let wasi = if with_wasi.is_empty() {
        "no model here imports WASI".to_string()
    } else {
        format!("these import WASI: {}", with_wasi.join(", "))
    };
    let _ = write!(
        s,
        "\n`vehron:models/types` is a type-only interface (records, no functions); \
         {wasi}. The WIT column is the package a file implements; a `*_v0_2.wasm` \
         file is the `vehron:models@0.2.0` build of the same model as the frozen \
         0.1.0 file without the suffix.\n\n\
         Rebuild them (and this file) from the repository root:\n\n    {REBUILD}\n\n\
         Check that the files here are byte-identical to a fresh build (CI does):\n\n    {CHECK}\n\n\
         Built with {rustc}; the output depends on the compiler version. Every other tool \
         is pinned by `guest-models/Cargo.lock`, the build profile is `[profile.guest]` in \
         `guest-models/Cargo.toml`, and paths are remapped, so the bytes do not depend on \
         where the checkout is.\n"
    );
    s
}

/// Copies the shipped guests from `out` to `resources/models/` and writes
/// its README. Refuses to leave a `.wasm` there that no guest ships.
pub fn ship(layout: &Layout, guests: &[Guest], out: &Path) -> Result<()> {
    let frozen = frozen::load(layout)?;
    frozen::require_intact(layout, &frozen)?;
    let shipped = shipped_guests(guests, &frozen, out)?;
    std::fs::create_dir_all(&layout.resources)?;
    stray_check(layout, &shipped, &frozen)?;
    for g in &shipped {
        std::fs::copy(out.join(&g.output), layout.resources.join(&g.output)).with_context(
            || {
                format!(
                    "could not copy {} to {}",
                    g.output,
                    layout.resources.display()
                )
            },
        )?;
    }
    let text = readme(
        &entries(layout, &shipped, out)?,
        &frozen_entries(layout, &frozen)?,
        &toolchain::rustc_version()?,
    );
    std::fs::write(layout.resources.join("README.md"), text)?;
    for g in &shipped {
        let bytes = std::fs::read(layout.resources.join(&g.output))?;
        println!(
            "{}  {}",
            sha256_hex(&bytes),
            layout.display_rel(&layout.resources.join(&g.output))
        );
    }
    Ok(())
}

/// The guests whose outputs are shipped, without the frozen files: a guest
/// that still builds a frozen file must build exactly its bytes (while a
/// model's 0.1.0 output is being retired), and the frozen copy stays.
fn shipped_guests<'a>(
    guests: &'a [Guest],
    frozen: &[Frozen],
    out: &Path,
) -> Result<Vec<&'a Guest>> {
    let mut shipped = Vec::new();
    for g in guests.iter().filter(|g| g.ship) {
        match frozen.iter().find(|f| f.file == g.output) {
            None => shipped.push(g),
            Some(f) => {
                let built = sha256_hex(&std::fs::read(out.join(&g.output))?);
                if built != f.sha256 {
                    bail!(
                        "guest {} builds {}, which is frozen (guest-models/frozen.toml), with other bytes: sha256 {built}, frozen {}\n\
                         hint: remove that [[output]] from its guest.toml; frozen files are never rebuilt",
                        g.name,
                        g.output,
                        f.sha256
                    );
                }
            }
        }
    }
    Ok(shipped)
}

pub(crate) fn stray_check(layout: &Layout, shipped: &[&Guest], frozen: &[Frozen]) -> Result<()> {
    let expected: BTreeSet<&str> = shipped
        .iter()
        .map(|g| g.output.as_str())
        .chain(frozen.iter().map(|f| f.file.as_str()))
        .collect();
    let Ok(dir) = std::fs::read_dir(&layout.resources) else {
        return Ok(());
    };
    let strays: Vec<String> = dir
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".wasm") && !expected.contains(n.as_str()))
        .collect();
    if !strays.is_empty() {
        bail!(
            "{} holds {} which no guest.toml ships and guest-models/frozen.toml does not list\nhint: delete it, or set ship = true in its guest.toml",
            layout.display_rel(&layout.resources),
            strays.join(", ")
        );
    }
    Ok(())
}

/// Compares the shipped files with a fresh build in `rebuilt_out`.
/// Prints one line per file; returns whether everything matched.
pub fn compare(layout: &Layout, guests: &[Guest], rebuilt_out: &Path) -> Result<bool> {
    let frozen = frozen::load(layout)?;
    let mut ok = true;
    let shipped = match shipped_guests(guests, &frozen, rebuilt_out) {
        Ok(shipped) => shipped,
        Err(e) => {
            println!("MISMATCH  {e:#}");
            return Ok(false);
        }
    };
    if let Err(e) = stray_check(layout, &shipped, &frozen) {
        println!("MISMATCH {e:#}");
        ok = false;
    }
    let mut frozen_ok = true;
    for f in &frozen {
        let rel = layout.display_rel(&layout.resources.join(&f.file));
        match frozen::problem(layout, f) {
            None => println!(
                "ok        {}  {rel} (frozen, built from {})",
                f.sha256,
                short(&f.built_from)
            ),
            Some(p) => {
                frozen_ok = false;
                println!("MISMATCH  {p}");
            }
        }
    }
    for g in &shipped {
        let rebuilt = std::fs::read(rebuilt_out.join(&g.output))?;
        let shipped_path: PathBuf = layout.resources.join(&g.output);
        let rel = layout.display_rel(&shipped_path);
        match std::fs::read(&shipped_path) {
            Ok(bytes) if bytes == rebuilt => println!("ok        {}  {rel}", sha256_hex(&bytes)),
            Ok(bytes) => {
                ok = false;
                println!("MISMATCH  {}  {rel}", sha256_hex(&bytes));
                println!(
                    "  rebuilt {}  ({} bytes, shipped {} bytes)",
                    sha256_hex(&rebuilt),
                    rebuilt.len(),
                    bytes.len()
                );
            }
            Err(_) => {
                ok = false;
                println!("MISSING   {rel} (rebuilt {})", sha256_hex(&rebuilt));
            }
        }
    }
    if !frozen_ok {
        // The README lists the frozen files' imports, read from the files:
        // it cannot be checked against files that are not theirs.
        return Ok(false);
    }
    let expected = readme(
        &entries(layout, &shipped, rebuilt_out)?,
        &frozen_entries(layout, &frozen)?,
        &toolchain::rustc_version()?,
    );
    let readme_path = layout.resources.join("README.md");
    let rel = layout.display_rel(&readme_path);
    match std::fs::read_to_string(&readme_path) {
        Ok(text) if text == expected => println!("ok        {rel} lists these files"),
        _ => {
            ok = false;
            println!("MISMATCH  {rel} is not what `-- all` writes for this build");
        }
    }
    Ok(ok)
}

/// The first 7 digits of a commit, as git shows it.
fn short(commit: &str) -> &str {
    commit.get(..7).unwrap_or(commit)
}
