//! The hostile fixtures for the host's tests (`fixtures/`), written to
//! `out/fixtures/`. Never shipped.

use std::ffi::OsString;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, bail};

use crate::cargo::CargoBuild;
use crate::componentize::{self, Adapter};
use crate::layout::Layout;

const BATTERY: &str = "fixture-hostile-battery";
const HVAC: &str = "fixture-hvac-wrong-slot";
const NO_WASI: &str = "wasm32-unknown-unknown";
const WASI_P1: &str = "wasm32-wasip1";

/// How one fixture file is made.
enum Recipe {
    /// The hostile battery with a behaviour, on a target, against the WIT
    /// with its package version replaced (`None`: the 0.1.0 WIT as is).
    Battery {
        behaviour: &'static str,
        wasi: bool,
        wit_version: Option<&'static str>,
    },
    /// The trivial hvac-model component.
    Hvac,
    /// The well-behaved battery's core module, never componentised.
    CoreModule,
    /// A C battery built by `fixtures/<dir>/build.sh CORE.wasm` (clang-16,
    /// wasi-libc), componentised with the WASI reactor adapter.
    CBattery { dir: &'static str },
    /// A text file.
    Text(&'static str),
    /// `fixtures/v0-2-guest` with a behaviour, against wit/since_v0.2.0.
    V02 { behaviour: &'static str, world: &'static str },
}

struct Fixture {
    file: &'static str,
    recipe: Recipe,
    /// What the host should see, for the index.
    expect: &'static str,
}

const fn battery(behaviour: &'static str) -> Recipe {
    Recipe::Battery {
        behaviour,
        wasi: false,
        wit_version: None,
    }
}

const FIXTURES: &[Fixture] = &[
    Fixture {
        file: "battery_well_behaved.wasm",
        recipe: battery("well-behaved"),
        expect: "an honest Rint battery (control case): loads and runs",
    },
    Fixture {
        file: "battery_infinite_loop.wasm",
        recipe: battery("infinite-loop"),
        expect: "step never returns: stopped by fuel or an epoch deadline",
    },
    Fixture {
        file: "battery_memory_hog.wasm",
        recipe: battery("memory-hog"),
        expect: "step grows memory 1 MiB at a time until refused, then traps: stopped by the memory limit",
    },
    Fixture {
        file: "battery_panic_stderr.wasm",
        recipe: Recipe::Battery {
            behaviour: "panic",
            wasi: true,
            wit_version: None,
        },
        expect: "step panics; imports WASI and writes 'fixture panic: cell 7 thermal runaway' to stderr, then traps",
    },
    Fixture {
        file: "battery_panic_trap.wasm",
        recipe: battery("panic"),
        expect: "step panics without WASI: only an `unreachable` trap (with function names) reaches the host",
    },
    Fixture {
        file: "battery_nan_current.wasm",
        recipe: battery("nan-current"),
        expect: "step returns current-a = NaN",
    },
    Fixture {
        file: "battery_soc_out_of_range.wasm",
        recipe: battery("soc-out-of-range"),
        expect: "step returns soc = 1.7",
    },
    Fixture {
        file: "battery_init_error.wasm",
        recipe: battery("init-error"),
        expect: "init returns Err(\"cell voltage out of range\")",
    },
    Fixture {
        file: "battery_wit_0_2_0.wasm",
        recipe: Recipe::Battery {
            behaviour: "well-behaved",
            wasi: false,
            wit_version: Some("0.2.0"),
        },
        expect: "exports vehron:models/battery@0.2.0: refused as an unsupported interface version",
    },
    Fixture {
        file: "battery_wit_1_0_0.wasm",
        recipe: Recipe::Battery {
            behaviour: "well-behaved",
            wasi: false,
            wit_version: Some("1.0.0"),
        },
        expect: "exports vehron:models/battery@1.0.0: refused as an unsupported interface version",
    },
    Fixture {
        file: "wasi_probe.wasm",
        recipe: Recipe::Battery {
            behaviour: "wasi-probe",
            wasi: true,
            wit_version: None,
        },
        expect: "imports WASI; describe's description and init's Err report what it could reach (file, clocks, random, env)",
    },
    Fixture {
        file: "battery_stack_overflow.wasm",
        recipe: battery("stack-overflow"),
        expect: "step recurses until its stack in linear memory runs out: reported as a stack overflow",
    },
    Fixture {
        file: "battery_channels_repeated.wasm",
        recipe: battery("channels-repeated"),
        expect: "describe declares the channel `v` twice: refused at load",
    },
    Fixture {
        file: "battery_channel_with_comma.wasm",
        recipe: battery("channel-with-comma"),
        expect: "describe declares a channel named `a,b`: refused at load",
    },
    Fixture {
        file: "battery_c_sleeper.wasm",
        recipe: Recipe::CBattery { dir: "c-sleeper" },
        expect: "C guest: nanosleep(1000 s) in init, sleep(1000) in every step through WASI: must not block the host",
    },
    Fixture {
        file: "hvac_wrong_slot.wasm",
        recipe: Recipe::Hvac,
        expect: "a valid hvac-model component: refused in the battery slot",
    },
    Fixture {
        file: "core_module.wasm",
        recipe: Recipe::CoreModule,
        expect: "a core wasm module, not a component: refused at load",
    },
    Fixture {
        file: "not_wasm.wasm",
        recipe: Recipe::Text("This is a text file with a .wasm name, not WebAssembly.\n"),
        expect: "not WebAssembly at all: refused at load",
    },
    Fixture { file: "v0_2_battery_table.wasm", recipe: Recipe::V02 { behaviour: "battery-table", world: "battery-model" }, expect: "0.2.0 Rint battery: R0 table over SoC, provenance, 2 channels; loads and runs" },
    Fixture { file: "v0_2_motor.wasm", recipe: Recipe::V02 { behaviour: "motor", world: "motor-model" }, expect: "0.2.0 motor: torque envelope, losses, 1 channel; loads and runs" },
    Fixture { file: "v0_2_channels_repeated.wasm", recipe: Recipe::V02 { behaviour: "channels-repeated", world: "battery-model" }, expect: "0.2.0 battery declaring the channel `r0` twice: refused at load" },
    Fixture { file: "v0_2_channel_with_comma.wasm", recipe: Recipe::V02 { behaviour: "channel-with-comma", world: "battery-model" }, expect: "0.2.0 battery declaring a channel `soc,x`: refused at load" },
    Fixture { file: "v0_2_wrong_channel_count.wasm", recipe: Recipe::V02 { behaviour: "wrong-channel-count", world: "battery-model" }, expect: "0.2.0 battery declaring 2 channels, returning 1 from step: BadOutput on the first step" },
    Fixture { file: "v0_2_stack_overflow.wasm", recipe: Recipe::V02 { behaviour: "stack-overflow", world: "battery-model" }, expect: "0.2.0 battery whose step recurses: reported as a stack overflow" },
];

/// Builds every fixture into `out` and writes `out/INDEX.md`.
pub fn build_all(layout: &Layout, out: &Path) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(out)?;
    let mut written = Vec::new();
    let mut index = String::from(
        "# Hostile fixtures (generated by `vehron-guest-build -- fixtures`)\n\n\
         | file | what the host should see |\n|---|---|\n",
    );
    for f in FIXTURES {
        let started = Instant::now();
        let bytes = make(layout, &f.recipe)
            .with_context(|| format!("could not build fixture {}", f.file))?;
        let path = out.join(f.file);
        std::fs::write(&path, &bytes)?;
        eprintln!(
            "  {} ({} bytes) in {:.1} s",
            layout.display_rel(&path),
            bytes.len(),
            started.elapsed().as_secs_f64()
        );
        writeln!(index, "| `{}` | {} |", f.file, f.expect.replace('|', "\\|"))?;
        written.push(path);
    }
    std::fs::write(out.join("INDEX.md"), index)?;
    Ok(written)
}

fn make(layout: &Layout, recipe: &Recipe) -> Result<Vec<u8>> {
    match recipe {
        Recipe::Battery {
            behaviour,
            wasi,
            wit_version,
        } => {
            let wit_dir = match wit_version {
                Some(version) => versioned_wit(layout, version)?,
                None => layout.wit.clone(),
            };
            let mut env: Vec<(&'static str, OsString)> =
                vec![("VEHRON_FIXTURE_BEHAVIOUR", (*behaviour).into())];
            if wit_version.is_some() {
                env.push(("VEHRON_FIXTURE_WIT_DIR", wit_dir.clone().into()));
            }
            let target = if *wasi { WASI_P1 } else { NO_WASI };
            let core = std::fs::read(
                CargoBuild {
                    package: BATTERY,
                    target,
                    env,
                }
                .run(layout)?,
            )?;
            let adapter = if *wasi {
                Adapter::WasiReactor
            } else {
                Adapter::None
            };
            let component = componentize::componentize(&core, None, adapter)?;
            componentize::verify(
                &component,
                &componentize::world(&wit_dir, "battery-model")?,
                adapter,
            )?;
            Ok(component)
        }
        Recipe::Hvac => {
            let core = std::fs::read(
                CargoBuild {
                    package: HVAC,
                    target: NO_WASI,
                    env: Vec::new(),
                }
                .run(layout)?,
            )?;
            let component = componentize::componentize(&core, None, Adapter::None)?;
            componentize::verify(
                &component,
                &componentize::world(&layout.wit, "hvac-model")?,
                Adapter::None,
            )?;
            Ok(component)
        }
        Recipe::CoreModule => {
            let env = vec![("VEHRON_FIXTURE_BEHAVIOUR", OsString::from("well-behaved"))];
            Ok(std::fs::read(
                CargoBuild {
                    package: BATTERY,
                    target: NO_WASI,
                    env,
                }
                .run(layout)?,
            )?)
        }
        Recipe::Text(text) => Ok(text.as_bytes().to_vec()),
        Recipe::CBattery { dir } => c_battery(layout, dir),
        Recipe::V02 { behaviour, world } => {
            let env = vec![("VEHRON_FIXTURE_BEHAVIOUR", OsString::from(*behaviour))];
            let core = std::fs::read(CargoBuild { package: "fixture-v0-2-guest", target: NO_WASI, env }.run(layout)?)?;
            let component = componentize::componentize(&core, None, Adapter::None)?;
            let dir = layout.repo.join("wit/since_v0.2.0");
            componentize::verify(&component, &componentize::world(&dir, world)?, Adapter::None)?;
            Ok(component)
        }
    }
}

/// A copy of the repository's WIT with package version 0.1.0 replaced by
/// `version`, under the target dir; returns its folder.
pub fn versioned_wit(layout: &Layout, version: &str) -> Result<PathBuf> {
    const FROM: &str = "@0.1.0";
    let dest = layout.target.join("vehron-wit").join(version);
    std::fs::create_dir_all(&dest)?;
    let mut entries: Vec<PathBuf> = std::fs::read_dir(&layout.wit)?
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "wit"))
        .collect();
    entries.sort();
    let mut replaced = 0;
    for src in entries {
        let text = std::fs::read_to_string(&src)?;
        replaced += text.matches(FROM).count();
        let new = text.replace(FROM, &format!("@{version}"));
        let path = dest.join(src.file_name().expect("a file"));
        // Leave an unchanged copy alone so cargo does not rebuild for nothing.
        if std::fs::read_to_string(&path).ok().as_deref() != Some(new.as_str()) {
            std::fs::write(&path, new)?;
        }
    }
    if replaced == 0 {
        bail!(
            "no '{FROM}' found in {}: is it still the 0.1.0 WIT?",
            layout.wit.display()
        );
    }
    Ok(dest)
}

/// Builds a C battery fixture with its `build.sh` and componentises it
/// with the WASI reactor adapter.
fn c_battery(layout: &Layout, dir: &str) -> Result<Vec<u8>> {
    let install = "apt-get update && apt-get install -y clang-16 lld-16 wasi-libc libclang-rt-16-dev-wasm32";
    crate::toolchain::require_tool("clang-16", &format!("fixture {dir}"), install)?;
    let src = layout.repo.join("guest-models/fixtures").join(dir);
    let core = layout.target.join("vehron-core").join(format!("fixture-{dir}.core.wasm"));
    let _ = std::fs::remove_file(&core);
    let status = std::process::Command::new("bash")
        .arg(src.join("build.sh"))
        .arg(&core)
        .current_dir(&src)
        .stdout(std::io::stderr())
        .status()
        .with_context(|| format!("could not run {}/build.sh", src.display()))?;
    if !status.success() {
        bail!("{}/build.sh failed ({status})", src.display());
    }
    let wit = componentize::world(&layout.wit, "battery-model")?;
    let component =
        componentize::componentize(&std::fs::read(&core)?, Some(&wit), Adapter::WasiReactor)?;
    componentize::verify(&component, &wit, Adapter::WasiReactor)?;
    Ok(component)
}
