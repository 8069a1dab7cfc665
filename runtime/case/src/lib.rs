//! The case package: everything a run leaves on disk, in one folder.
//!
//! [`write_case`] writes `summary.json`, `timeseries.csv`, verbatim copies
//! of every input, the resolved configuration, a README, plots (PNG and
//! SVG) and finally `manifest.json` (hash and size of every other file).
//! The folder is built under a hidden temporary name and renamed into
//! place, so a reader never sees a half-written package; the final name
//! gets a counter (`_001`, `_002`, ...) and never replaces a folder.
//!
//! Everything except `manifest.json`'s `created` field and the PNG files'
//! rasterisation is a pure function of the run: writing the same run twice
//! gives byte-identical summary, time series, README and SVG plots.

pub mod naming;
pub mod plots;
pub mod readme;
pub mod summary;
pub mod timeseries;

use std::fmt;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use vehron_config::{TestcaseConfig, VehicleConfig};
use vehron_engine::RunResult;

pub use naming::{case_name, slug};
pub use summary::{energy_terms_wh, summary_json};
pub use timeseries::{write_timeseries, EXTRA_COLUMNS, VEHRON_COLUMNS};

/// What was run, for the package's metadata.
#[derive(Clone, Copy)]
pub struct CaseInputs<'a> {
    pub vehicle: &'a VehicleConfig,
    pub testcase: &'a TestcaseConfig,
    /// Written into summary.json, README.md and manifest.json.
    pub program_version: &'a str,
}

/// Options of [`write_case`].
#[derive(Debug, Clone, Default)]
pub struct WriteOptions {
    /// Creation time for manifest.json (e.g. RFC 3339 UTC). This is the
    /// only wall-clock value in the package; `None` writes `null`.
    pub created: Option<String>,
    /// Skip the plots (faster; e.g. for batch runs).
    pub no_plots: bool,
}

/// A file of the package could not be written.
#[derive(Debug)]
pub struct CaseError {
    /// The file or folder that failed.
    pub path: PathBuf,
    /// What was being done (`create`, `write`, `rename`, `render`).
    pub action: &'static str,
    pub reason: String,
}

impl fmt::Display for CaseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "cannot {} {}: {}", self.action, self.path.display(), self.reason)
    }
}

impl std::error::Error for CaseError {}

fn io_err(path: &Path, action: &'static str, e: std::io::Error) -> CaseError {
    let reason = match e.kind() {
        std::io::ErrorKind::PermissionDenied => "permission denied".to_string(),
        std::io::ErrorKind::NotFound => "no such file or folder".to_string(),
        std::io::ErrorKind::StorageFull => "no space left on the device (disk full)".to_string(),
        std::io::ErrorKind::ReadOnlyFilesystem => "the file system is read-only".to_string(),
        std::io::ErrorKind::NotADirectory => "a path component is a file, not a folder".to_string(),
        _ => e.to_string(),
    };
    CaseError { path: path.to_path_buf(), action, reason }
}

/// File name an input is copied under, relative to the package root.
fn input_dest(role: &str, display: &str) -> String {
    match role {
        "vehicle" => "vehicle.yaml".into(),
        "testcase" => "testcase.yaml".into(),
        _ => {
            let name = display.strip_prefix("packaged:").unwrap_or(display);
            let file = Path::new(name).file_name().map_or_else(|| role.to_string(), |f| f.to_string_lossy().into_owned());
            format!("inputs/{file}")
        }
    }
}

/// Package-relative destinations of every input, made unique.
pub(crate) fn input_files<'a>(inputs: &CaseInputs<'a>) -> Vec<(String, &'a vehron_config::InputFile)> {
    let mut out: Vec<(String, &vehron_config::InputFile)> = Vec::new();
    for f in summary::all_inputs(inputs) {
        let mut dest = input_dest(&f.role, &f.display);
        if out.iter().any(|(d, g)| *d == dest && g.bytes == f.bytes) {
            continue; // the same file referenced twice
        }
        let mut n = 2;
        while out.iter().any(|(d, _)| *d == dest) {
            dest = format!("inputs/{}_{n}_{}", f.role, input_dest(&f.role, &f.display).trim_start_matches("inputs/"));
            n += 1;
        }
        out.push((dest, f));
    }
    out
}

/// Bytes written so far, for the manifest (path relative to the root).
struct Package {
    root: PathBuf,
    files: Vec<(String, u64, String)>,
}

impl Package {
    fn write(&mut self, rel: &str, bytes: &[u8]) -> Result<(), CaseError> {
        let path = self.root.join(rel);
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| io_err(dir, "create", e))?;
        }
        let mut f = std::fs::File::create(&path).map_err(|e| io_err(&path, "create", e))?;
        f.write_all(bytes).map_err(|e| io_err(&path, "write", e))?;
        self.files.push((rel.to_string(), bytes.len() as u64, summary::sha256_hex(bytes)));
        Ok(())
    }

    /// Records a file written by someone else (PNG from plotters).
    fn record(&mut self, rel: &str) -> Result<(), CaseError> {
        let path = self.root.join(rel);
        let bytes = std::fs::read(&path).map_err(|e| io_err(&path, "read back", e))?;
        self.files.push((rel.to_string(), bytes.len() as u64, summary::sha256_hex(&bytes)));
        Ok(())
    }
}

/// Removes the temporary folder unless disarmed.
struct TempGuard(Option<PathBuf>);

impl Drop for TempGuard {
    fn drop(&mut self) {
        if let Some(p) = self.0.take() {
            let _ = std::fs::remove_dir_all(p);
        }
    }
}

static TEMP_SEQ: AtomicU64 = AtomicU64::new(0);

/// Removes the partial folders of runs that were killed (their process
/// is gone), so a crash leaves debris only until the next run. Only where
/// `/proc` tells whether a process lives; elsewhere nothing is removed.
fn sweep_stale_partials(parent_dir: &Path) {
    if !Path::new("/proc/self").exists() {
        return;
    }
    let Ok(entries) = std::fs::read_dir(parent_dir) else { return };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(rest) = name.strip_prefix('.').and_then(|n| n.rsplit_once(".partial-")).map(|(_, pid)| pid.to_string()) else { continue };
        let pid = rest.split('-').next().unwrap_or("");
        if pid.parse::<u32>().is_ok_and(|p| p != std::process::id() && !Path::new("/proc").join(pid).exists()) {
            let _ = std::fs::remove_dir_all(e.path());
        }
    }
}

/// Writes the case package into `parent_dir` (created if missing) and
/// returns the final folder. On error nothing is left behind.
pub fn write_case(parent_dir: &Path, inputs: &CaseInputs, run: &RunResult, opts: &WriteOptions) -> Result<PathBuf, CaseError> {
    std::fs::create_dir_all(parent_dir).map_err(|e| io_err(parent_dir, "create", e))?;
    sweep_stale_partials(parent_dir);
    let name = case_name(inputs);
    // Claim a private temporary folder (pid + per-process sequence).
    let temp = loop {
        let seq = TEMP_SEQ.fetch_add(1, Ordering::Relaxed);
        let suffix = if seq == 0 { String::new() } else { format!("-{seq}") };
        let p = parent_dir.join(format!(".{name}.partial-{}{suffix}", std::process::id()));
        match std::fs::create_dir(&p) {
            Ok(()) => break p,
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(io_err(&p, "create", e)),
        }
    };
    let mut guard = TempGuard(Some(temp.clone()));
    let mut pkg = Package { root: temp.clone(), files: Vec::new() };
    fill(&mut pkg, inputs, run, opts)?;
    let manifest = manifest_bytes(&pkg, inputs, &name, opts);
    pkg.write("manifest.json", &manifest)?;

    // Claim the final name with create_dir (atomic), then move the
    // finished folder onto the empty claimed one.
    let mut n = 1u32;
    let final_dir = loop {
        let p = parent_dir.join(format!("{name}_{n:03}"));
        match std::fs::create_dir(&p) {
            Ok(()) => break p,
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => n += 1,
            Err(e) => return Err(io_err(&p, "create", e)),
        }
        if n > 99_999 {
            return Err(CaseError { path: parent_dir.to_path_buf(), action: "name a case in", reason: "too many cases with this name".into() });
        }
    };
    if let Err(e) = std::fs::rename(&temp, &final_dir) {
        // Platforms that cannot rename onto an empty folder: free our claim
        // and retry once.
        let _ = std::fs::remove_dir(&final_dir);
        if let Err(e2) = std::fs::rename(&temp, &final_dir) {
            let _ = e;
            return Err(io_err(&final_dir, "rename the finished case to", e2));
        }
    }
    guard.0 = None;
    Ok(final_dir)
}

fn fill(pkg: &mut Package, inputs: &CaseInputs, run: &RunResult, opts: &WriteOptions) -> Result<(), CaseError> {
    pkg.write("summary.json", &summary::summary_bytes(inputs, run))?;
    let mut csv = Vec::with_capacity(run.rows.len() * (900 + 20 * run.extra_columns.len()) + 4096);
    write_timeseries(run, &mut csv).map_err(|e| io_err(&pkg.root.join("timeseries.csv"), "format", e))?;
    pkg.write("timeseries.csv", &csv)?;
    drop(csv);
    for (dest, f) in input_files(inputs) {
        pkg.write(&dest, &f.bytes)?;
    }
    for m in &run.modules {
        if let Some(out) = &m.output {
            pkg.write(&format!("models/{}_output.txt", m.slot), out.as_bytes())?;
        }
    }
    pkg.write("vehicle_resolved.yaml", vehron_config::emit::to_yaml(&inputs.vehicle.resolved_json()).as_bytes())?;
    pkg.write("testcase_resolved.yaml", vehron_config::emit::to_yaml(&inputs.testcase.resolved_json()).as_bytes())?;
    let with_plots = !opts.no_plots && !run.rows.is_empty();
    pkg.write("README.md", readme::readme(inputs, run, with_plots).as_bytes())?;
    if with_plots {
        write_plots(pkg, inputs, run)?;
    }
    Ok(())
}

fn write_plots(pkg: &mut Package, inputs: &CaseInputs, run: &RunResult) -> Result<(), CaseError> {
    let dir = pkg.root.join("plots");
    std::fs::create_dir_all(&dir).map_err(|e| io_err(&dir, "create", e))?;
    let title = format!("{} · {}", inputs.vehicle.body.name, inputs.testcase.identity.name);
    let data = plots::PlotData::new(run, title);
    // Each plot renders on its own thread; results are collected in order.
    type Rendered<'a> = (&'a str, Result<String, String>, Result<(), String>);
    let results: Vec<Rendered> = std::thread::scope(|s| {
        let handles: Vec<_> = plots::PLOTS
            .iter()
            .map(|&(name, size)| {
                let data = &data;
                let png = dir.join(format!("{name}.png"));
                s.spawn(move || {
                    let svg = plots::render_svg(data, name, size);
                    let png = plots::render_png(data, name, size, &png);
                    (name, svg, png)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap_or(("?", Err("plot thread panicked".into()), Ok(())))).collect()
    });
    for (name, svg, png) in results {
        let png_rel = format!("plots/{name}.png");
        png.map_err(|reason| CaseError { path: pkg.root.join(&png_rel), action: "render", reason })?;
        pkg.record(&png_rel)?;
        let svg_rel = format!("plots/{name}.svg");
        let svg = svg.map_err(|reason| CaseError { path: pkg.root.join(&svg_rel), action: "render", reason })?;
        pkg.write(&svg_rel, svg.as_bytes())?;
    }
    Ok(())
}

fn manifest_bytes(pkg: &Package, inputs: &CaseInputs, name: &str, opts: &WriteOptions) -> Vec<u8> {
    use serde_json::{json, Value};
    let mut files = pkg.files.clone();
    files.sort_by(|a, b| a.0.cmp(&b.0));
    let list: Vec<Value> = files.iter().map(|(p, size, sha)| json!({ "path": p, "size_bytes": size, "sha256": sha })).collect();
    let v = json!({
        "case": name,
        "program_version": inputs.program_version,
        "created": opts.created,
        "files": list,
    });
    serde_json::to_vec_pretty(&v).expect("a JSON value always serialises")
}
