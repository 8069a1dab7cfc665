//! Studies of many cases: `vehron sweep`.
//!
//! A sweep file names base vehicles and testcases and the parameters to
//! vary; it becomes a numbered list of cases ([`CaseSource`]), each a
//! vehicle and testcase loaded through the same checks as hand-written
//! files. The runner takes any [`CaseSource`], so it can be tested and
//! benchmarked without a sweep file, and never depends on how the cases
//! were generated. Cases are numbered from 0 in the order the sweep file
//! defines; every table is written in that order, whatever the thread
//! count or the order in which cases finish.
//!
//! Running: [`run::run`] takes a source, [`RunOptions`] (output folder,
//! `--jobs`, `--shard`, the sweep's [`SweepIdentity`]) and a slot-factory
//! maker, runs every case summary-only on worker threads into the
//! [`journal`], and writes [`tables`] (`results.csv`, `results.parquet`)
//! and `sweep.json` ([`meta`]). Rerun on the same folder, it resumes.
//! [`merge::merge`] joins shard folders into the tables of one run.
//! The tables' columns are fixed by [`columns::Layout`].

pub mod case;
pub mod columns;
pub mod error;
pub mod journal;
pub mod merge;
pub mod meta;
pub mod package;
pub mod progress;
pub mod row;
pub mod run;
pub mod shard;
pub mod tables;

pub use case::{CaseSource, PreparedCase, SweptValue, ValueKind};
pub use error::SweepError;
pub use journal::SyncPolicy;
pub use merge::merge;
pub use meta::{Counts, InputRecord, SweepIdentity};
pub use progress::Progress;
pub use run::{run, FactoryFn, Packages, RunOptions, RunReport, Timings};
pub use shard::Shard;
