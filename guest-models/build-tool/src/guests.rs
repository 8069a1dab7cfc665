//! The example guests: every `guest-models/<folder>/guest.toml`, how each
//! is built to a core module, and its componentisation.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use serde::Deserialize;

use crate::cargo::CargoBuild;
use crate::componentize::{self, Adapter};
use crate::layout::Layout;
use crate::toolchain;

/// `guest.toml`: what a guest is and how to build it.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Manifest {
    guest: GuestSection,
    build: BuildSection,
    /// One entry per component the guest's source builds (one per WIT
    /// version it supports). Without it, `[guest]` names the one output.
    #[serde(default)]
    output: Vec<OutputSection>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct GuestSection {
    /// The model name its `describe` reports.
    name: String,
    /// The WIT world it implements, e.g. `battery-model` (single-output form).
    world: Option<String>,
    /// File name of the component in the output folder (single-output form).
    output: Option<String>,
    /// Copy it to `resources/models/` (and list it in that README).
    #[serde(default)]
    ship: bool,
    /// WIT folder, relative to the guest folder (default: the repository's
    /// `wit/since_v0.1.0`; single-output form).
    wit: Option<PathBuf>,
}

/// `[[output]]`: one component of a guest, for one WIT version.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct OutputSection {
    /// The WIT package folder under the repository's `wit/`, e.g.
    /// `since_v0.2.0`.
    wit: String,
    world: String,
    /// File name of the component in the output folder.
    file: String,
    /// Cargo builds: the package with this version's bindings (default:
    /// `[build].package`).
    package: Option<String>,
    /// Overrides `[guest].ship` for this output.
    ship: Option<bool>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
enum BuildSection {
    /// A package of the guest workspace, built by cargo.
    Cargo {
        package: String,
        #[serde(default = "default_rust_target")]
        target: String,
        #[serde(default = "default_adapter_none")]
        adapter: Adapter,
    },
    /// Any other toolchain: a command run in the guest folder that writes
    /// the core module to `{core}` (or, with `core`, the file of that name
    /// in `{core_dir}`).
    Command {
        command: Vec<String>,
        adapter: Adapter,
        /// File name the command writes in `{core_dir}`.
        core: Option<String>,
        #[serde(default)]
        requires: Vec<Requirement>,
    },
}

fn default_rust_target() -> String {
    "wasm32-unknown-unknown".into()
}

fn default_adapter_none() -> Adapter {
    Adapter::None
}

/// A program the build command needs, and how to install it.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct Requirement {
    tool: String,
    install: String,
}

/// One example guest, loaded from its manifest.
#[derive(Debug)]
pub struct Guest {
    /// The guest's folder.
    pub dir: PathBuf,
    pub name: String,
    pub world: String,
    pub output: String,
    pub ship: bool,
    pub wit: PathBuf,
    /// The WIT package version, e.g. `0.2.0` (`{wit_version}` in a build
    /// command).
    pub wit_version: String,
    build: BuildSection,
}

impl Guest {
    pub fn is_rust(&self) -> bool {
        matches!(self.build, BuildSection::Cargo { .. })
    }

    pub fn adapter(&self) -> Adapter {
        match &self.build {
            BuildSection::Cargo { adapter, .. } | BuildSection::Command { adapter, .. } => *adapter,
        }
    }
}

/// Parses a `guest.toml`; unknown keys are errors.
pub(crate) fn parse_manifest(text: &str) -> Result<Manifest, toml::de::Error> {
    toml::from_str(text)
}

/// Every `guest.toml` directly under `guest-models/`, sorted by folder.
pub fn discover(layout: &Layout) -> Result<Vec<Guest>> {
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(&layout.guests)
        .with_context(|| format!("could not list {}", layout.guests.display()))?
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.join("guest.toml").is_file())
        .collect();
    dirs.sort();
    let mut guests = Vec::new();
    for dir in dirs {
        let path = dir.join("guest.toml");
        let text = std::fs::read_to_string(&path)?;
        let m = parse_manifest(&text)
            .with_context(|| format!("invalid guest manifest {}", layout.display_rel(&path)))?;
        guests.extend(
            outputs(layout, &dir, m)
                .with_context(|| format!("invalid guest manifest {}", layout.display_rel(&path)))?,
        );
    }
    let mut outputs: Vec<&str> = guests.iter().map(|g| g.output.as_str()).collect();
    outputs.sort_unstable();
    if let Some(w) = outputs.windows(2).find(|w| w[0] == w[1]) {
        bail!("two guest manifests write the same output file {}", w[0]);
    }
    Ok(guests)
}

/// One `Guest` per output of a manifest: the `[[output]]` list, or the
/// single output `[guest]` names.
fn outputs(layout: &Layout, dir: &Path, m: Manifest) -> Result<Vec<Guest>> {
    let Manifest {
        guest,
        build,
        output,
    } = m;
    if output.is_empty() {
        let (Some(world), Some(file)) = (guest.world, guest.output) else {
            bail!("give [guest] world and output, or an [[output]] list");
        };
        let wit = match &guest.wit {
            Some(rel) => dir.join(rel),
            None => layout.wit.clone(),
        };
        return Ok(vec![Guest {
            dir: dir.to_path_buf(),
            name: guest.name,
            world,
            output: file,
            ship: guest.ship,
            wit_version: wit_version_of(&wit),
            wit,
            build,
        }]);
    }
    if guest.world.is_some() || guest.output.is_some() || guest.wit.is_some() {
        bail!("with an [[output]] list, [guest] takes no world, output or wit");
    }
    output
        .into_iter()
        .map(|o| {
            let wit = layout.repo.join("wit").join(&o.wit);
            if !wit.is_dir() {
                bail!("[[output]] {}: no WIT folder wit/{}", o.file, o.wit);
            }
            let mut build = build.clone();
            if let (Some(p), BuildSection::Cargo { package, .. }) = (o.package, &mut build) {
                *package = p;
            }
            Ok(Guest {
                dir: dir.to_path_buf(),
                name: guest.name.clone(),
                world: o.world,
                output: o.file,
                ship: o.ship.unwrap_or(guest.ship),
                wit_version: wit_version_of(&wit),
                wit,
                build,
            })
        })
        .collect()
}

/// `0.2.0` for a folder named `since_v0.2.0` (its name otherwise).
fn wit_version_of(wit: &Path) -> String {
    let name = wit.file_name().unwrap_or_default().to_string_lossy();
    name.strip_prefix("since_v").unwrap_or(&name).to_string()
}

/// Builds `guest`, componentises it, checks it against its world and
/// writes it to `out/<output>`. Returns the component's path.
pub fn build(layout: &Layout, guest: &Guest, out: &Path) -> Result<PathBuf> {
    let started = Instant::now();
    let rel = layout.display_rel(&guest.dir);
    eprintln!("building {} ({rel})", guest.name);
    let core_path = build_core(layout, guest)
        .with_context(|| format!("could not build guest {} ({rel})", guest.name))?;
    let core = std::fs::read(&core_path)?;
    let wit = componentize::world(&guest.wit, &guest.world)?;
    // Rust guests carry their world from wit-bindgen; the others get it
    // embedded from the manifest's WIT.
    let embed = (!guest.is_rust()).then_some(&wit);
    let component = componentize::componentize(&core, embed, guest.adapter())
        .with_context(|| format!("could not componentise guest {} ({rel})", guest.name))?;
    componentize::verify(&component, &wit, guest.adapter()).with_context(|| {
        format!(
            "guest {} ({rel}) does not implement {}",
            guest.name, guest.world
        )
    })?;
    std::fs::create_dir_all(out)?;
    let path = out.join(&guest.output);
    std::fs::write(&path, &component)?;
    eprintln!(
        "  {} ({} bytes) in {:.1} s",
        layout.display_rel(&path),
        component.len(),
        started.elapsed().as_secs_f64()
    );
    Ok(path)
}

/// The core module of `guest`.
fn build_core(layout: &Layout, guest: &Guest) -> Result<PathBuf> {
    match &guest.build {
        BuildSection::Cargo {
            package, target, ..
        } => CargoBuild {
            package,
            target,
            env: Vec::new(),
        }
        .run(layout),
        BuildSection::Command {
            command,
            requires,
            core,
            ..
        } => {
            let needed_by = format!("guest {}", guest.name);
            for r in requires {
                toolchain::require_tool(&r.tool, &needed_by, &r.install)?;
            }
            run_build_command(layout, guest, command, core.as_deref())
        }
    }
}

/// Runs a `kind = "command"` build in the guest folder and returns the
/// core module it wrote.
fn run_build_command(
    layout: &Layout,
    guest: &Guest,
    command: &[String],
    core_name: Option<&str>,
) -> Result<PathBuf> {
    let Some((program, args)) = command.split_first() else {
        bail!("the build command is empty");
    };
    let core_dir = layout
        .target
        .join("vehron-core")
        .join(guest.dir.file_name().unwrap_or_default());
    std::fs::create_dir_all(&core_dir)?;
    let core = match core_name {
        Some(name) => core_dir.join(name),
        None => {
            let stem = Path::new(&guest.output).file_stem().unwrap_or_default();
            core_dir.join(format!("{}.core.wasm", stem.to_string_lossy()))
        }
    };
    let _ = std::fs::remove_file(&core);
    let vars: [(&str, OsString); 6] = [
        ("core", core.clone().into()),
        ("core_dir", core_dir.into()),
        ("wit", guest.wit.clone().into()),
        ("wit_version", guest.wit_version.clone().into()),
        ("world", guest.world.clone().into()),
        ("repo", layout.repo.clone().into()),
    ];
    let expand = |arg: &str| -> OsString {
        let mut s = arg.to_string();
        for (key, value) in &vars {
            s = s.replace(&format!("{{{key}}}"), &value.to_string_lossy());
        }
        s.into()
    };
    // A relative program path ("./build.sh") is relative to the guest folder.
    let program_path = PathBuf::from(expand(program));
    let program_path = if program_path.is_relative() && program.contains('/') {
        guest.dir.join(program_path)
    } else {
        program_path
    };
    let mut cmd = Command::new(program_path);
    // Its output is progress: keep stdout for the `sha256  path` lines.
    cmd.args(args.iter().map(|a| expand(a)))
        .current_dir(&guest.dir)
        .stdout(std::io::stderr());
    for (key, value) in &vars {
        cmd.env(format!("VEHRON_{}", key.to_uppercase()), value);
    }
    let status = cmd
        .status()
        .with_context(|| format!("could not run {program}"))?;
    if !status.success() {
        bail!("`{}` failed ({status})", command.join(" "));
    }
    if !core.is_file() {
        bail!(
            "`{}` succeeded but did not write {}",
            command.join(" "),
            core.display()
        );
    }
    Ok(core)
}
