//! The case package: everything a run leaves on disk, in one folder.
//!
//! A package holds `summary.json`, `timeseries.csv`, verbatim copies of
//! every input, the resolved configuration, a README, plots (PNG and SVG)
//! and finally `manifest.json` (hash and size of every other file). Its
//! life ([`package`]): [`PendingCase::create`] claims a private, locked
//! folder before the run; [`PendingCase::timeseries_writer`] streams the
//! rows into it as the run goes; [`PendingCase::finish`] writes the rest
//! and renames it into place, so a reader never sees a half-written
//! package; the final name gets a counter (`_001`, `_002`, ...) and never
//! replaces a folder. [`write_case`] does all three for a run whose rows
//! were kept in memory.
//!
//! Everything except `manifest.json`'s `created` field and the PNG files'
//! rasterisation is a pure function of the run: writing the same run twice
//! gives byte-identical summary, time series, README and SVG plots.

pub mod columns;
pub mod energy_terms;
pub mod envelope;
pub mod format;
pub mod html;
pub mod limits;
pub mod manifest;
pub mod naming;
pub mod package;
pub mod plots;
pub mod readme;
pub mod report;
pub mod summary;
pub mod timeseries;

use envelope::Envelope;
use std::fmt;
use std::path::{Path, PathBuf};
use vehron_config::{TestcaseConfig, VehicleConfig};
use vehron_engine::RunResult;

pub use columns::{Column, COLUMNS};
pub use energy_terms::{EnergyTerm, ENERGY_TERMS};
pub use limits::{check_timeseries, MAX_TIMESERIES_ROWS};
pub use naming::{case_name, slug};
pub use package::{enclosing_package, PendingCase};
pub use summary::{energy_terms_wh, summary_json};
pub use timeseries::{write_timeseries, Streamed, TimeseriesWriter};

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

pub(crate) fn io_err(path: &Path, action: &'static str, e: std::io::Error) -> CaseError {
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
pub fn input_dest(role: &str, display: &str) -> String {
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

/// Package-relative destinations of every input, made unique: each file
/// once (a file referenced twice is copied once).
pub(crate) fn input_files<'a>(inputs: &CaseInputs<'a>) -> Vec<(String, &'a vehron_config::InputFile)> {
    let mut out: Vec<(String, &vehron_config::InputFile)> = Vec::new();
    for (dest, f) in input_copies(inputs) {
        if !out.iter().any(|(d, _)| *d == dest) {
            out.push((dest, f));
        }
    }
    out
}

/// Every input in load order with the package file holding its copy; the
/// same file referenced twice names one copy.
pub fn input_copies<'a>(inputs: &CaseInputs<'a>) -> Vec<(String, &'a vehron_config::InputFile)> {
    let mut out: Vec<(String, &vehron_config::InputFile)> = Vec::new();
    for f in summary::all_inputs(inputs) {
        let mut dest = input_dest(&f.role, &f.display);
        if let Some((same, _)) = out.iter().find(|(d, g)| *d == dest && g.bytes == f.bytes) {
            out.push((same.clone(), f)); // the same file referenced twice
            continue;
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

/// The resolved vehicle and testcase files, their file references
/// pointing at the package's copies (`inputs/x.wasm`, relative to the
/// resolved files at the package root): the package alone reruns the case.
fn resolved_yaml(inputs: &CaseInputs) -> (String, String) {
    let copies = input_copies(inputs);
    let copy_of = |list: &[vehron_config::InputFile], role: &str| copies.iter().find(|(_, f)| f.role == role && list.iter().any(|g| std::ptr::eq(g, *f))).map(|(d, _)| d.clone());
    let (v, t) = (inputs.vehicle, inputs.testcase);
    let mut vehicle = v.resolved_json();
    vehron_config::emit::point_at_copies(&mut vehicle, &v.file_fields(), &|role| copy_of(&v.inputs, role));
    let mut testcase = t.resolved_json_for(v);
    vehron_config::emit::point_at_copies(&mut testcase, &t.file_fields(), &|role| copy_of(&t.inputs, role));
    (vehron_config::emit::to_yaml(&vehicle), vehron_config::emit::to_yaml(&testcase))
}

/// Writes the case package of a run whose rows were kept in memory
/// ([`vehron_engine::Recorder::in_memory`]) into `parent_dir` (created if
/// missing) and returns the final folder. On error nothing is left behind.
pub fn write_case(parent_dir: &Path, inputs: &CaseInputs, run: &RunResult, opts: &WriteOptions) -> Result<PathBuf, CaseError> {
    std::fs::create_dir_all(parent_dir).map_err(|e| io_err(parent_dir, "create", e))?;
    let mut pkg = PendingCase::create(parent_dir, &case_name(inputs))?;
    let mut csv = Vec::with_capacity(run.rows.len() * (900 + 20 * run.extra_columns.len()) + 4096);
    write_timeseries(run, &mut csv).map_err(|e| io_err(&pkg.root().join("timeseries.csv"), "format", e))?;
    pkg.write("timeseries.csv", &csv)?;
    drop(csv);
    let mut envelope = Envelope::new();
    for row in &run.rows {
        envelope.push(row.tick as f64 * run.dt_s, &envelope::channels(row, run.dt_s));
    }
    pkg.complete(inputs, run, Some(&envelope), opts)
}

impl PendingCase {
    /// Creates `timeseries.csv` in the package and returns the sink that
    /// fills it during the run ([`vehron_engine::Recorder::streamed`]).
    pub fn timeseries_writer(&self, extra_columns: &[String], dt_s: f64) -> Result<TimeseriesWriter, CaseError> {
        let (file, path) = self.create_file("timeseries.csv")?;
        Ok(TimeseriesWriter::start(file, path, extra_columns, dt_s))
    }

    /// Writes the rest of the package after the run and renames it into
    /// place. `streamed` is what the time series writer produced (`None`
    /// when the run recorded no time series: no CSV, no plots).
    pub fn finish(mut self, inputs: &CaseInputs, run: &RunResult, streamed: Option<Streamed>, opts: &WriteOptions) -> Result<PathBuf, CaseError> {
        let envelope = streamed.map(|s| {
            self.record_known("timeseries.csv", s.size_bytes, s.sha256);
            s.envelope
        });
        self.complete(inputs, run, envelope.as_ref(), opts)
    }

    fn complete(mut self, inputs: &CaseInputs, run: &RunResult, envelope: Option<&Envelope>, opts: &WriteOptions) -> Result<PathBuf, CaseError> {
        self.write("summary.json", &summary::summary_bytes(inputs, run))?;
        self.write_input_copies(inputs)?;
        for m in &run.modules {
            if let Some(out) = &m.output {
                self.write(&format!("models/{}_output.txt", m.slot), out.as_bytes())?;
            }
        }
        self.write_resolved(inputs)?;
        let plotted = envelope.filter(|e| !opts.no_plots && e.rows() > 0);
        self.write("README.md", readme::readme(inputs, run, plotted.is_some()).as_bytes())?;
        if let Some(e) = plotted {
            write_plots(&mut self, inputs, run, e)?;
        }
        report::write(&mut self)?;
        let manifest = manifest::manifest_bytes(&self.files, inputs, self.name(), opts);
        self.write("manifest.json", &manifest)?;
        self.publish()
    }

    /// Writes what it takes to reproduce a case whose run failed (a
    /// sweep's `outputs.packages: failed`): the inputs, the resolved
    /// vehicle and testcase naming them, `error.txt` and a README saying
    /// how to rerun it. No summary and no manifest: it is not a case
    /// package, and `vehron verify` says so rather than passing it.
    pub fn finish_failed(mut self, inputs: &CaseInputs, error: &str) -> Result<PathBuf, CaseError> {
        self.write_input_copies(inputs)?;
        self.write_resolved(inputs)?;
        self.write("error.txt", format!("{error}\n").as_bytes())?;
        let readme = format!(
            "# {name}: this case failed\n\n{error}\n\nThe folder holds the case's inputs, not a case package (no results). To see the failure again, from this folder:\n\n    vehron run vehicle_resolved.yaml testcase_resolved.yaml\n",
            name = self.name()
        );
        self.write("README.md", readme.as_bytes())?;
        self.publish()
    }

    /// Every input's copy (`inputs/...`, each file once).
    fn write_input_copies(&mut self, inputs: &CaseInputs) -> Result<(), CaseError> {
        for (dest, f) in input_files(inputs) {
            self.write(&dest, &f.bytes)?;
        }
        Ok(())
    }

    /// The resolved vehicle and testcase, naming those copies.
    fn write_resolved(&mut self, inputs: &CaseInputs) -> Result<(), CaseError> {
        let (vehicle_resolved, testcase_resolved) = resolved_yaml(inputs);
        self.write("vehicle_resolved.yaml", vehicle_resolved.as_bytes())?;
        self.write("testcase_resolved.yaml", testcase_resolved.as_bytes())
    }
}

fn write_plots(pkg: &mut PendingCase, inputs: &CaseInputs, run: &RunResult, envelope: &Envelope) -> Result<(), CaseError> {
    let dir = pkg.create_dir("plots")?;
    let title = format!("{} · {}", inputs.vehicle.body.name, inputs.testcase.identity.name);
    let data = plots::PlotData::new(run, envelope, title);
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
        png.map_err(|reason| CaseError { path: pkg.root().join(&png_rel), action: "render", reason })?;
        pkg.record(&png_rel)?;
        let svg_rel = format!("plots/{name}.svg");
        let svg = svg.map_err(|reason| CaseError { path: pkg.root().join(&svg_rel), action: "render", reason })?;
        pkg.write(&svg_rel, svg.as_bytes())?;
    }
    Ok(())
}
