//! The batch runner: every case of a shard on worker threads, summary
//! only, into the journal, then the tables in case order.
//!
//! Each worker has its own slot factory (a WebAssembly host need not be
//! shared between threads) and takes the next few cases from a shared
//! counter; those of one testcase run together on the lane engine, which
//! gives each the figures of its own summary-only run. Finished rows go over a bounded channel to the calling
//! thread, which alone writes the journal and reports progress. A row is
//! a function of its case only, and the tables are written from the
//! journal sorted by case index, so nothing depends on the thread count
//! or the order in which cases finish.

use crate::case::{CaseSource, PreparedCase};
use crate::columns::Layout;
use crate::error::SweepError;
use crate::journal::{self, Header, Journal, SyncPolicy, JOURNAL_FILE};
use crate::meta::{self, Counts, SweepIdentity};
use crate::package;
use crate::row::{self, Row};
use crate::shard::Shard;
use crate::spec::Packages;
use crate::tables::{TableMeta, Tables};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc;
use std::time::Instant;
use vehron_config::VehicleConfig;
use vehron_engine::sim::lanes;
use vehron_engine::{RunResult, SlotFactory};

/// Makes one worker's slot factory.
pub type FactoryFn<'a> = dyn Fn() -> Box<dyn SlotFactory> + Sync + 'a;

pub struct RunOptions<'a> {
    /// The sweep's folder: journal, tables and sweep.json.
    pub output: &'a Path,
    /// Worker threads; 0 means one per available core.
    pub jobs: usize,
    pub shard: Shard,
    pub identity: &'a SweepIdentity,
    pub sync: SyncPolicy,
    /// Which cases also get a case package, in `output/cases/<case id>`.
    pub packages: Packages,
    /// Whether those packages hold `timeseries.csv` (and its plots).
    pub timeseries: bool,
}

impl<'a> RunOptions<'a> {
    /// The whole sweep on every core, no packages, default journal batches.
    pub fn new(output: &'a Path, identity: &'a SweepIdentity) -> Self {
        RunOptions { output, jobs: 0, shard: Shard::ALL, identity, sync: SyncPolicy::default(), packages: Packages::None, timeseries: false }
    }
}

/// Where the case packages go, inside the sweep's folder.
pub const CASES_DIR: &str = "cases";

/// What a worker needs to write a case package.
#[derive(Clone, Copy)]
struct PackageOpts<'a> {
    parent: &'a Path,
    timeseries: bool,
    /// Only cases whose run failed get a folder (their inputs and error).
    failed_only: bool,
}

/// Seconds spent, summed over the workers for the per-case stages.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Timings {
    /// Building cases (`CaseSource::prepare`).
    pub prepare_s: f64,
    /// Loading the models and running the engine.
    pub engine_s: f64,
    /// `summary_json` and its flattening into a row.
    pub summary_s: f64,
    /// Writing and syncing the journal (calling thread).
    pub journal_s: f64,
    /// Reading the journal back and writing both tables and sweep.json.
    pub tables_s: f64,
    /// The whole call.
    pub wall_s: f64,
}

#[derive(Clone, Debug)]
pub struct RunReport {
    pub counts: Counts,
    /// Cases found already done in the journal (a resumed sweep).
    pub resumed: u64,
    /// Cases run by this call.
    pub ran: u64,
    pub timings: Timings,
    pub output: PathBuf,
}

impl RunReport {
    pub fn all_ok(&self) -> bool {
        self.counts.failed == 0
    }
}

/// Runs the shard's cases not yet in the journal, then writes the
/// tables and sweep.json. `progress(done, of)` is called from this
/// thread after each case (and once at the start with the resumed count).
pub fn run(source: &dyn CaseSource, opts: &RunOptions, factory: &FactoryFn, progress: &mut dyn FnMut(u64, u64)) -> Result<RunReport, SweepError> {
    let start = Instant::now();
    let layout = Layout::new(source.parameter_names(), &source.parameter_kinds()).map_err(|e| SweepError::input(e, "rename the parameter in the sweep file"))?;
    let total = source.len();
    let id = opts.identity;
    let header = Header { program_version: id.program_version.clone(), spec_sha256: id.spec_sha256(), shard: opts.shard, total, layout: layout.clone() };
    std::fs::create_dir_all(opts.output).map_err(|e| SweepError::io(opts.output, "create the output folder", &e))?;
    if !opts.output.join(JOURNAL_FILE).exists() && opts.output.join(meta::SWEEP_FILE).exists() {
        // without its journal nothing says these results are of this sweep
        return Err(SweepError::input(
            format!("{} holds sweep results but no journal ({JOURNAL_FILE})", opts.output.display()),
            "give this sweep another --output; the results there are left as they are",
        ));
    }
    let (mut journal, done) = Journal::open(opts.output, &header, opts.sync)?;
    let mut done: Vec<u64> = done.iter().map(|e| e.index).collect();
    done.sort_unstable();
    let shard_len = opts.shard.len_of(total);
    let resumed = done.len() as u64;
    progress(resumed, shard_len);

    let mut timings = Timings::default();
    let ran = run_cases(source, &layout, opts, &done, factory, &mut journal, &mut timings, &mut |n| progress(resumed + n, shard_len))?;
    drop(journal);

    let t = Instant::now();
    let counts = write_outputs(opts.output, &header, id)?;
    timings.tables_s = t.elapsed().as_secs_f64();
    timings.wall_s = start.elapsed().as_secs_f64();
    Ok(RunReport { counts, resumed, ran, timings, output: opts.output.to_path_buf() })
}

/// One finished case and what its stages cost, seconds.
struct Done {
    row: Row,
    stages_s: [f64; 3],
}

#[allow(clippy::too_many_arguments)]
fn run_cases(
    source: &dyn CaseSource,
    layout: &Layout,
    opts: &RunOptions,
    done: &[u64],
    factory: &FactoryFn,
    journal: &mut Journal,
    timings: &mut Timings,
    progress: &mut dyn FnMut(u64),
) -> Result<u64, SweepError> {
    let shard = opts.shard;
    let shard_len = shard.len_of(source.len());
    let todo = shard_len - done.len() as u64;
    let jobs = if opts.jobs == 0 { std::thread::available_parallelism().map_or(1, |n| n.get()) } else { opts.jobs };
    let jobs = jobs.min(todo.max(1) as usize);
    let next = AtomicU64::new(0);
    let stop = AtomicBool::new(false);
    let version = opts.identity.program_version.as_str();
    let cases_dir = opts.output.join(CASES_DIR);
    let package = (opts.packages != Packages::None).then_some(PackageOpts { parent: &cases_dir, timeseries: opts.timeseries, failed_only: opts.packages == Packages::Failed });
    if package.is_some() {
        std::fs::create_dir_all(&cases_dir).map_err(|e| SweepError::io(&cases_dir, "create", &e))?;
    }
    std::thread::scope(|s| {
        // bounded: a slow disk holds the workers back instead of filling memory
        let (tx, rx) = mpsc::sync_channel::<Done>(1024);
        for _ in 0..jobs {
            let tx = tx.clone();
            let (next, stop) = (&next, &stop);
            s.spawn(move || {
                let mut slots = factory();
                while !stop.load(Ordering::Relaxed) {
                    // a few neighbours at a time: cases of one testcase run in lock-step
                    let k0 = next.fetch_add(CLAIM, Ordering::Relaxed);
                    if k0 >= shard_len {
                        break;
                    }
                    let indices: Vec<u64> = (k0..(k0 + CLAIM).min(shard_len)).map(|k| u64::from(shard.index) + k * u64::from(shard.count)).filter(|i| done.binary_search(i).is_err()).collect();
                    let job = Job { source, layout, version, package };
                    let batch = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| job.run_batch(&indices, &*slots)));
                    let finished = batch.unwrap_or_else(|_| {
                        // the models may be left in any state: start afresh, and
                        // run the cases one by one so a panic is its own case's
                        slots = factory();
                        indices.iter().map(|&index| job.run_alone(index, &mut slots, factory)).collect()
                    });
                    if finished.into_iter().any(|d| tx.send(d).is_err()) {
                        break;
                    }
                }
            });
        }
        drop(tx);
        collect(rx, journal, timings, progress).inspect_err(|_| stop.store(true, Ordering::Relaxed))
    })
}

/// Journals rows as they come, committing in batches; returns how many.
fn collect(rx: mpsc::Receiver<Done>, journal: &mut Journal, timings: &mut Timings, progress: &mut dyn FnMut(u64)) -> Result<u64, SweepError> {
    let mut n = 0;
    loop {
        match rx.recv_timeout(journal.due_in()) {
            Ok(d) => {
                let t = Instant::now();
                journal.append(&d.row)?;
                timings.journal_s += t.elapsed().as_secs_f64();
                timings.prepare_s += d.stages_s[0];
                timings.engine_s += d.stages_s[1];
                timings.summary_s += d.stages_s[2];
                n += 1;
                progress(n);
            }
            Err(mpsc::RecvTimeoutError::Timeout) => journal.commit()?,
            Err(mpsc::RecvTimeoutError::Disconnected) => break,
        }
    }
    let t = Instant::now();
    journal.commit()?;
    timings.journal_s += t.elapsed().as_secs_f64();
    Ok(n)
}

fn panic_text(p: &Box<dyn std::any::Any + Send>) -> String {
    p.downcast_ref::<&str>().map(|s| s.to_string()).or_else(|| p.downcast_ref::<String>().cloned()).unwrap_or_else(|| "(no message)".into())
}

/// Shard positions a worker claims at once: neighbouring cases usually
/// share their testcase, and up to four of those run in lock-step
/// ([`vehron_engine::sim::lanes`]).
const CLAIM: u64 = 4;

/// What a worker needs to run cases.
#[derive(Clone, Copy)]
struct Job<'a> {
    source: &'a dyn CaseSource,
    layout: &'a Layout,
    version: &'a str,
    package: Option<PackageOpts<'a>>,
}

/// A case built and its row started, waiting for its run.
struct Ready {
    case: PreparedCase,
    row: Row,
    prepare_s: f64,
}

impl Job<'_> {
    /// The cases `indices`, each to its row. Summary-only runs of one
    /// testcase go to the engine together; a row is still a function of
    /// its case alone (each lane gives the single run's figures).
    fn run_batch(&self, indices: &[u64], slots: &dyn SlotFactory) -> Vec<Done> {
        let mut finished = Vec::with_capacity(indices.len());
        let mut ready: Vec<Ready> = Vec::with_capacity(indices.len());
        for &index in indices {
            match self.start(index) {
                Ok(r) if self.package.is_some_and(|p| !p.failed_only) => finished.push(self.with_package(r, slots)),
                Ok(r) => ready.push(r),
                Err(done) => finished.push(done),
            }
        }
        while !ready.is_empty() {
            // the leading run of cases with the first one's testcase
            let n = ready.iter().take_while(|r| r.case.testcase == ready[0].case.testcase).count();
            let group: Vec<Ready> = ready.drain(..n).collect();
            let t = Instant::now();
            let vehicles: Vec<&VehicleConfig> = group.iter().map(|r| &r.case.vehicle).collect();
            let outcomes = lanes::run_cases(&vehicles, &group[0].case.testcase, slots);
            let engine_s = t.elapsed().as_secs_f64() / n as f64;
            for (r, outcome) in group.into_iter().zip(outcomes) {
                let result = outcome.map_err(|e| format!("cannot load the models: {e}")).and_then(|run| run.map_err(|e| e.to_string()));
                finished.push(self.finish(r, result, engine_s));
            }
        }
        finished
    }

    /// One case on its own, after a batch panicked: a panic now is this
    /// case's, and leaves fresh models for the next.
    fn run_alone(&self, index: u64, slots: &mut Box<dyn SlotFactory>, factory: &FactoryFn) -> Done {
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| self.run_batch(&[index], &**slots)));
        outcome.map(|mut d| d.pop().expect("one case gives one row")).unwrap_or_else(|panic| {
            *slots = factory();
            let row = row::failed_row(self.layout, index, None, format!("internal error: the run panicked: {}", panic_text(&panic)));
            Done { row, stages_s: [0.0; 3] }
        })
    }

    /// Builds case `index` and starts its row; a case that cannot be
    /// built is finished here, with its error.
    fn start(&self, index: u64) -> Result<Ready, Done> {
        let t = Instant::now();
        let prepared = self.source.prepare(index);
        let prepare_s = t.elapsed().as_secs_f64();
        let stages_s = [prepare_s, 0.0, 0.0];
        let case = prepared.map_err(|e| Done { row: row::failed_row(self.layout, index, None, e), stages_s })?;
        match row::start(self.layout, &case) {
            Ok(row) => Ok(Ready { case, row, prepare_s }),
            Err((mut row, why)) => {
                row::fail(self.layout, &mut row, why);
                Err(Done { row, stages_s })
            }
        }
    }

    /// A case that gets a package: its own summary and inputs, then the
    /// row from the same run.
    fn with_package(&self, r: Ready, slots: &dyn SlotFactory) -> Done {
        let p = self.package.expect("only cases with a package");
        let Ready { case, mut row, prepare_s } = r;
        let t = Instant::now();
        let result = package::run_and_write(&case, slots, self.version, p.parent, p.timeseries);
        let engine_s = t.elapsed().as_secs_f64();
        let t = Instant::now();
        match result {
            Ok(summary) => fill(self.layout, &mut row, &summary),
            Err(e) => row::fail(self.layout, &mut row, e),
        }
        Done { row, stages_s: [prepare_s, engine_s, t.elapsed().as_secs_f64()] }
    }

    /// The row of a summary-only run's `result`.
    fn finish(&self, r: Ready, result: Result<RunResult, String>, engine_s: f64) -> Done {
        let Ready { mut case, mut row, prepare_s } = r;
        let mut run = match result {
            Ok(run) => run,
            Err(e) => {
                let e = match self.package {
                    Some(p) => package::write_failed(&case, self.version, p.parent, e),
                    None => e,
                };
                row::fail(self.layout, &mut row, e);
                return Done { row, stages_s: [prepare_s, engine_s, 0.0] };
            }
        };
        let t = Instant::now();
        // The summary's list of inputs is no figure of the case (sweep.json
        // has the inputs), and hashing them for every case costs more than
        // the rest of the summary.
        case.vehicle.inputs.clear();
        case.testcase.inputs.clear();
        // likewise the models with every parameter and table they were given
        // (the vehicle's own figures): the same for every case of a vehicle
        run.modules.clear();
        let inputs = vehron_case::CaseInputs { vehicle: &case.vehicle, testcase: &case.testcase, program_version: self.version };
        fill(self.layout, &mut row, &vehron_case::summary_json(&inputs, &run));
        Done { row, stages_s: [prepare_s, engine_s, t.elapsed().as_secs_f64()] }
    }
}

fn fill(layout: &Layout, row: &mut Row, summary: &serde_json::Value) {
    if let Err(e) = row::fill_summary(layout, row, summary) {
        row::fail(layout, row, e);
    }
}

/// Writes the tables from the journal in case order, then sweep.json.
/// Used by [`run`] and by a resume that finds every case done.
pub(crate) fn write_outputs(dir: &Path, header: &Header, id: &SweepIdentity) -> Result<Counts, SweepError> {
    let path = dir.join(JOURNAL_FILE);
    let scan = journal::scan(&path)?;
    let mut entries = scan.entries;
    entries.sort_unstable_by_key(|e| e.index);
    let counts = write_tables(dir, &header.layout, id, &[(path, entries)], header.total, header.shard)?;
    meta::write(dir, id, header.shard, counts, &header.layout)?;
    Ok(counts)
}

/// Writes both tables from journals whose entries are each sorted by
/// index, merging them in index order (one journal for a run, one per
/// shard for a merge).
pub(crate) fn write_tables(dir: &Path, layout: &Layout, id: &SweepIdentity, journals: &[(PathBuf, Vec<journal::Entry>)], total: u64, shard: Shard) -> Result<Counts, SweepError> {
    let spec_sha256 = id.spec_sha256();
    let mut tables = Tables::create(dir, layout, &TableMeta { program_version: &id.program_version, spec_sha256: &spec_sha256 })?;
    let mut readers = journals.iter().map(|(p, _)| journal::RowReader::open(p)).collect::<Result<Vec<_>, _>>()?;
    let mut pos = vec![0usize; journals.len()];
    let mut counts = Counts { total, shard: shard.len_of(total), ..Counts::default() };
    loop {
        // the journal whose next case has the lowest index
        let next = (0..journals.len()).filter(|&j| pos[j] < journals[j].1.len()).min_by_key(|&j| journals[j].1[pos[j]].index);
        let Some(j) = next else { break };
        let e = journals[j].1[pos[j]];
        pos[j] += 1;
        let row = readers[j].read(layout, &e)?;
        if e.ok {
            counts.ok += 1;
        } else {
            counts.failed += 1;
        }
        tables.push(&row)?;
    }
    tables.finish()?;
    Ok(counts)
}
