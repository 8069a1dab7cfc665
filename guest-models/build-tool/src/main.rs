//! `vehron-guest-build`: builds the VEHRON example guests and hostile
//! fixtures and turns them into WebAssembly components with `wit-component`.
//!
//! - [`guests`]: example guests, one `guest.toml` per folder (Rust via
//!   cargo, C/Go via a command).
//! - [`fixtures`]: the hostile fixtures for the host's tests.
//! - [`cargo`]: reproducible cargo builds (fixed profile, remapped paths).
//! - [`componentize`]: core module → component, and checks on components.
//! - [`ship`]: `resources/models/` and its README; the `check` command.
//! - [`frozen`]: the shipped files no guest builds any more (0.1.0), kept
//!   byte for byte and hash-checked.
//!
//! Components go to stdout as `sha256  path` lines; progress to stderr.

mod cargo;
mod componentize;
mod fixtures;
mod frozen;
mod guests;
mod layout;
mod ship;
mod toolchain;

#[cfg(test)]
mod tests;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};

use componentize::Adapter;
use layout::Layout;

#[derive(Parser)]
#[command(
    version,
    about = "Build the VEHRON example and fixture guests as WebAssembly components"
)]
struct Cli {
    #[command(subcommand)]
    command: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Build every example guest and every fixture into guest-models/out/,
    /// and copy the shipped models (with their README) to resources/models/.
    All,
    /// Build the Rust example guests into OUT (default guest-models/out/).
    Rust {
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Build every example guest (Rust, C, Go: each guest-models/*/guest.toml)
    /// into OUT (default guest-models/out/). Ships nothing.
    Examples {
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Build the hostile fixtures into OUT (default guest-models/out/fixtures/).
    Fixtures {
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Rebuild the shipped models in a temporary folder and check that
    /// resources/models/ holds exactly those bytes. Exits 1 on a mismatch.
    Check {
        /// Keep the temporary folder and print where it is.
        #[arg(long)]
        keep: bool,
    },
    /// Turn a core wasm module into a component (for C, Go or any other
    /// toolchain), then check it implements WORLD.
    Componentize {
        /// Folder of the WIT package (e.g. wit/since_v0.1.0).
        #[arg(long)]
        wit: PathBuf,
        /// World the module implements (battery-model or hvac-model).
        #[arg(long)]
        world: String,
        /// wasi-reactor for a WASI preview-1 module, none for a WASI-free one.
        #[arg(long)]
        adapter: Adapter,
        /// The core module.
        input: PathBuf,
        /// Where to write the component.
        output: PathBuf,
    },
    /// Print a component's imports, exports and sha256.
    Inspect { file: PathBuf },
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> Result<bool> {
    let layout = Layout::of_this_checkout();
    let started = Instant::now();
    let ok = match cli.command {
        Cmd::All => {
            let guests = guests::discover(&layout)?;
            let out = layout.default_out();
            print_written(&layout, &build_guests(&layout, guests.iter(), &out)?)?;
            print_written(
                &layout,
                &fixtures::build_all(&layout, &out.join("fixtures"))?,
            )?;
            ship::ship(&layout, &guests, &out)?;
            true
        }
        Cmd::Rust { out } => {
            let guests = guests::discover(&layout)?;
            let out = out.unwrap_or_else(|| layout.default_out());
            print_written(
                &layout,
                &build_guests(&layout, guests.iter().filter(|g| g.is_rust()), &out)?,
            )?;
            true
        }
        Cmd::Examples { out } => {
            let guests = guests::discover(&layout)?;
            let out = out.unwrap_or_else(|| layout.default_out());
            print_written(&layout, &build_guests(&layout, guests.iter(), &out)?)?;
            true
        }
        Cmd::Fixtures { out } => {
            let out = out.unwrap_or_else(|| layout.default_out().join("fixtures"));
            print_written(&layout, &fixtures::build_all(&layout, &out)?)?;
            true
        }
        Cmd::Check { keep } => check(&layout, keep)?,
        Cmd::Componentize {
            wit,
            world,
            adapter,
            input,
            output,
        } => {
            componentize_file(
                &componentize::world(&wit, &world)?,
                adapter,
                &input,
                &output,
            )?;
            true
        }
        Cmd::Inspect { file } => {
            inspect_file(&file)?;
            true
        }
    };
    eprintln!("done in {:.1} s", started.elapsed().as_secs_f64());
    Ok(ok)
}

fn build_guests<'a>(
    layout: &Layout,
    guests: impl Iterator<Item = &'a guests::Guest>,
    out: &Path,
) -> Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    for guest in guests {
        written.push(guests::build(layout, guest, out)?);
    }
    if written.is_empty() {
        bail!("no guest.toml found under {}", layout.guests.display());
    }
    Ok(written)
}

/// `sha256  path` for each file, like `sha256sum`.
fn print_written(layout: &Layout, paths: &[PathBuf]) -> Result<()> {
    for path in paths {
        let bytes = std::fs::read(path)?;
        println!("{}  {}", ship::sha256_hex(&bytes), layout.display_rel(path));
    }
    Ok(())
}

/// The `componentize` command.
fn componentize_file(
    wit: &componentize::WitWorld,
    adapter: Adapter,
    input: &Path,
    output: &Path,
) -> Result<()> {
    let core =
        std::fs::read(input).with_context(|| format!("could not read {}", input.display()))?;
    let component = componentize::componentize(&core, Some(wit), adapter)
        .with_context(|| format!("could not componentise {}", input.display()))?;
    let interface = componentize::verify(&component, wit, adapter).with_context(|| {
        format!(
            "{} does not implement world '{}'",
            input.display(),
            wit.name
        )
    })?;
    std::fs::write(output, &component)
        .with_context(|| format!("could not write {}", output.display()))?;
    eprintln!("  exports: {}", interface.exports.join(", "));
    eprintln!("  imports: {}", list_or_none(&interface.imports));
    println!("{}  {}", ship::sha256_hex(&component), output.display());
    Ok(())
}

/// The `inspect` command.
fn inspect_file(file: &Path) -> Result<()> {
    let bytes =
        std::fs::read(file).with_context(|| format!("could not read {}", file.display()))?;
    let interface = componentize::inspect(&bytes).with_context(|| format!("{}", file.display()))?;
    println!("file:    {}", file.display());
    println!("sha256:  {}", ship::sha256_hex(&bytes));
    println!("bytes:   {}", bytes.len());
    println!("exports: {}", list_or_none(&interface.exports));
    println!("imports: {}", list_or_none(&interface.imports));
    Ok(())
}

fn list_or_none(names: &[String]) -> String {
    if names.is_empty() {
        "none".into()
    } else {
        names.join(", ")
    }
}

/// Rebuilds the shipped guests with a fresh target dir and compares.
fn check(layout: &Layout, keep: bool) -> Result<bool> {
    let temp = tempfile::Builder::new()
        .prefix("vehron-guest-check-")
        .tempdir()?;
    let rebuild = Layout {
        target: temp.path().join("target"),
        ..layout.clone()
    };
    let out = temp.path().join("out");
    let guests = guests::discover(layout)?;
    let shipped: Vec<&guests::Guest> = guests.iter().filter(|g| g.ship).collect();
    if shipped.is_empty() {
        bail!("no guest.toml has ship = true");
    }
    eprintln!(
        "rebuilding {} shipped model(s) in {}",
        shipped.len(),
        temp.path().display()
    );
    build_guests(&rebuild, shipped.into_iter(), &out)?;
    let ok = ship::compare(layout, &guests, &out)?;
    if keep {
        eprintln!("kept {}", temp.keep().display());
    }
    if !ok {
        eprintln!(
            "error: resources/models/ does not match its sources\n\
             hint: rebuild with `{}` (same rustc as the README names), then commit the result; \
             a frozen file is never rebuilt: restore it with `git checkout -- resources/models/`",
            ship::REBUILD
        );
    }
    Ok(ok)
}
