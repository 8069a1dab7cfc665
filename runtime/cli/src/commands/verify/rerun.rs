//! Reruns a package's case from the package's own copies, in a private
//! temporary folder that is removed afterwards (also on Ctrl-C or
//! SIGTERM): the package itself is only read.
//!
//! The copies are loaded with [`vehron_config::Replay`], which hands each
//! reference the identity the first run recorded in manifest.json
//! (`inputs`), so the rerun's summary.json records the inputs as the
//! first run did. A package from before that record (format 0) has only
//! summary.json's `inputs`: its paths stand in for how files were shown.

use crate::error::CliError;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use vehron_config::{Lookup, Recorded, Replay};

/// What the rerun wrote: summary.json and timeseries.csv, in `dir`.
pub struct Rerun {
    pub summary: PathBuf,
    pub timeseries: PathBuf,
    _dir: TempDir,
}

/// The first run's record of one input.
struct Entry {
    role: String,
    copy: String,
    display: String,
    path: String,
    lookup: Lookup,
}

/// The inputs in load order, from manifest.json, or for a format-0
/// package from summary.json.
fn entries(manifest: &Value, summary: &Value) -> Result<Vec<Entry>, String> {
    let text = |v: &Value, k: &str| v.get(k).and_then(Value::as_str).map(str::to_string);
    if let Some(list) = manifest.get("inputs").and_then(Value::as_array) {
        return list
            .iter()
            .enumerate()
            .map(|(i, e)| {
                let lookup = text(e, "resolved_by").and_then(|l| Lookup::parse(&l));
                match (text(e, "role"), text(e, "copy"), text(e, "display"), text(e, "path"), lookup) {
                    (Some(role), Some(copy), Some(display), Some(path), Some(lookup)) => Ok(Entry { role, copy, display, path, lookup }),
                    _ => Err(format!("manifest.json inputs[{i}] lacks a role, copy, display, path or a known resolved_by")),
                }
            })
            .collect();
    }
    // Format 0: the copies are named as the writer named them from the
    // recorded path; a file referenced twice was copied once.
    let list = summary.get("inputs").and_then(Value::as_array).ok_or("summary.json has no `inputs` list")?;
    let mut out: Vec<(Entry, String)> = Vec::new();
    for (i, e) in list.iter().enumerate() {
        let (Some(role), Some(path), Some(sha)) = (text(e, "role"), text(e, "path"), text(e, "sha256")) else {
            return Err(format!("summary.json inputs[{i}] lacks a role, path or sha256"));
        };
        let lookup = text(e, "resolved_by").and_then(|l| Lookup::parse(&l)).unwrap_or(Lookup::AsWritten);
        let mut copy = vehron_case::input_dest(&role, &path);
        if let Some((same, _)) = out.iter().find(|(x, s)| x.copy == copy && *s == sha) {
            copy = same.copy.clone();
        } else {
            let mut n = 2;
            while out.iter().any(|(x, _)| x.copy == copy) {
                copy = format!("inputs/{role}_{n}_{}", vehron_case::input_dest(&role, &path).trim_start_matches("inputs/"));
                n += 1;
            }
        }
        out.push((Entry { role, copy, display: path.clone(), path, lookup }, sha));
    }
    Ok(out.into_iter().map(|(e, _)| e).collect())
}

/// The config file `role` and the references recorded after it.
fn config_and_refs<'a>(entries: &'a [Entry], role: &str) -> Result<(&'a Entry, &'a [Entry]), String> {
    let at = entries.iter().position(|e| e.role == role).ok_or_else(|| format!("the record names no {role} file"))?;
    let end = entries[at + 1..].iter().position(|e| e.role == "vehicle" || e.role == "testcase").map_or(entries.len(), |n| at + 1 + n);
    Ok((&entries[at], &entries[at + 1..end]))
}

fn replay(pkg: &Path, config: &Entry, refs: &[Entry]) -> Replay {
    let recorded = refs.iter().map(|e| Recorded { role: e.role.clone(), display: e.display.clone(), path: e.path.clone(), lookup: e.lookup, copy: pkg.join(&e.copy) }).collect();
    Replay::new(config.path.clone(), recorded)
}

/// Loads the package's vehicle and testcase copies as the first run loaded
/// the originals. Errors are the config loader's, or a record that does
/// not match what the copies reference.
pub fn load(pkg: &Path, manifest: &Value, summary: &Value) -> Result<(vehron_config::VehicleConfig, vehron_config::TestcaseConfig), String> {
    let entries = entries(manifest, summary)?;
    let (vc, vrefs) = config_and_refs(&entries, "vehicle")?;
    let (tc, trefs) = config_and_refs(&entries, "testcase")?;
    let read = |e: &Entry| vehron_config::read_config_file(&pkg.join(&e.copy), &e.copy).map_err(|e| e.to_string());
    let vfiles = replay(pkg, vc, vrefs);
    let v = vehron_config::parse_vehicle(&read(vc)?, &vc.display, pkg, &vfiles).map_err(|e| e.to_string())?;
    let tfiles = replay(pkg, tc, trefs);
    let t = vehron_config::parse_testcase(&read(tc)?, &tc.display, pkg, &tfiles).map_err(|e| e.to_string())?;
    for (files, what) in [(&vfiles, "vehicle"), (&tfiles, "testcase")] {
        if let Some(u) = files.unused().first() {
            return Err(format!("the record lists {} ({}) for the {what}, which its copy no longer references", u.role, u.display));
        }
    }
    Ok((v, t))
}

/// Runs the loaded pair into a fresh temporary folder (no plots: only
/// summary.json and timeseries.csv are compared).
pub fn run(v: &vehron_config::VehicleConfig, t: &vehron_config::TestcaseConfig) -> Result<Rerun, CliError> {
    let dir = TempDir::new()?;
    let factory = crate::slots::Slots::new();
    let sim = vehron_engine::Simulation::new(v, t, &factory).map_err(CliError::slot_load)?;
    let extra_columns = sim.extra_columns();
    let inputs = vehron_case::CaseInputs { vehicle: v, testcase: t, program_version: env!("CARGO_PKG_VERSION") };
    let out_err = |e: vehron_case::CaseError| CliError::output(format!("rerun: {e}"));
    let pending = vehron_case::PendingCase::create(&dir.path, &vehron_case::case_name(&inputs)).map_err(out_err)?;
    let mut writer = pending.timeseries_writer(&extra_columns, sim.plan().dt_s).map_err(out_err)?;
    let run = sim.run(vehron_engine::Recorder::streamed(&mut writer), &mut |_, _| {}).map_err(|e| CliError::run(format!("the rerun failed: {e}")))?;
    let streamed = writer.finish().map_err(out_err)?;
    let opts = vehron_case::WriteOptions { created: None, no_plots: true };
    let case = pending.finish(&inputs, &run, Some(streamed), &opts).map_err(out_err)?;
    Ok(Rerun { summary: case.join("summary.json"), timeseries: case.join("timeseries.csv"), _dir: dir })
}

/// The temporary folder of a rerun, removed on drop and by the signal
/// watcher on Ctrl-C / SIGTERM.
struct TempDir {
    path: PathBuf,
}

/// The folder the signal watcher removes; `None` when no rerun is running.
static LIVE: Mutex<Option<PathBuf>> = Mutex::new(None);
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

impl TempDir {
    fn new() -> Result<Self, CliError> {
        let stamp = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap_or_default().as_nanos();
        let path = std::env::temp_dir().join(format!("vehron-verify-{}-{stamp:x}", std::process::id()));
        std::fs::create_dir(&path).map_err(|e| CliError::output(format!("cannot create the rerun folder {}: {}", path.display(), vehron_config::io_reason(&e))))?;
        *LIVE.lock().unwrap_or_else(|p| p.into_inner()) = Some(path.clone());
        watch_signals();
        Ok(Self { path })
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        *LIVE.lock().unwrap_or_else(|p| p.into_inner()) = None;
        let _ = std::fs::remove_dir_all(&self.path);
    }
}

/// On SIGINT or SIGTERM the handler only sets a flag (all a handler may
/// safely do); a thread sees it, removes the live folder and exits 130.
fn watch_signals() {
    static STARTED: std::sync::Once = std::sync::Once::new();
    STARTED.call_once(|| {
        #[cfg(unix)]
        {
            extern "C" fn on_signal(_: libc::c_int) {
                INTERRUPTED.store(true, Ordering::SeqCst);
            }
            // SAFETY: the handler only stores to an atomic, which is async-signal-safe.
            unsafe {
                libc::signal(libc::SIGINT, on_signal as *const () as libc::sighandler_t);
                libc::signal(libc::SIGTERM, on_signal as *const () as libc::sighandler_t);
            }
        }
        std::thread::spawn(|| loop {
            std::thread::sleep(std::time::Duration::from_millis(50));
            if INTERRUPTED.load(Ordering::SeqCst) {
                if let Some(p) = LIVE.lock().unwrap_or_else(|p| p.into_inner()).take() {
                    let _ = std::fs::remove_dir_all(p);
                }
                eprintln!("interrupted: the rerun folder was removed");
                std::process::exit(130);
            }
        });
    });
}
