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
//! [`Sweep::load`] reads a sweep file ([`spec`]), its base files and
//! every file they reference, and validates every case before anything
//! runs; [`Sweep`] is then the [`CaseSource`] of the study, and
//! [`Sweep::spec_json`] and [`Sweep::inputs`] give what `sweep.json`
//! records.
//!
//! # The sweep file
//!
//! ```yaml
//! sweep:
//!   name: pack-and-climate              # required; recorded in sweep.json
//!   description: why this study exists  # optional
//!   vehicles: [vehicles/base.yaml]      # a path or a list of paths
//!   testcases: [testcases/wltc.yaml, wltc_class3b]
//!   parameters:
//!     battery.capacity_kwh: [60, 70, 80]
//!     environment.ambient_temp_c: {from: -10, to: 35, step: 5}
//!   combine: grid                       # grid (default) | zip | {sample: {method: lhs, n: 1000, seed: 7}}
//!   outputs: {packages: none, timeseries: false}
//! ```
//!
//! **Files.** `vehicles` and `testcases` are relative to the sweep file's
//! folder (through the caller's [`vehron_config::FileSource`], so
//! `--root` applies). A bare name without folder or extension that is
//! not a file is asked for as `NAME.yaml` of kind `vehicle` or
//! `testcase`, which a packaged lookup answers (`wltc_class3b`). Each is
//! listed once.
//!
//! **Parameters** are keys of the vehicle or the testcase file as
//! `section.key` (`battery.capacity_kwh`,
//! `simulation.rate_divisors.thermal`, `battery.params.NAME`). The file
//! is found from the declarations the loaders read: a key only one file
//! declares needs nothing more; `vehicle.` or `testcase.` in front names
//! the file explicitly (`testcase.payload.cargo_kg`), and is required for
//! a key both files declare. An unknown key is refused with the closest
//! declared one. Values are:
//! - a list of numbers, texts or booleans: `[60, 70, 80]`, `[rint, ecm_2rc]`;
//! - `{from, to, step}`: from, from + step, … up to `to` inclusive, value
//!   k computed as from + k·step (exactly in decimal when the bounds have
//!   at most 12 decimals, so 0.1 steps give 0.3); `step > 0`, `from <= to`;
//! - `{from, to, n}`: n evenly spaced values, both ends included;
//! - `{from, to}` under `combine: sample` (the sampler places the values);
//! - a single value: held in every case (a column of the tables still).
//!
//! A value that is a path (`route.drive_cycle_file: [a.csv, b.csv]`) is
//! read as if written in the base file: relative to the base file's folder.
//!
//! Each case's values are set into a copy of the base file's parsed tree
//! and loaded by the same loader as a hand-written file. A finding about
//! a set value (a type mismatch, a value out of range) is reported at
//! the value's line in the sweep file, under `sweep.parameters.KEY`, with
//! the loader's message; findings about other keys stay in the base file.
//!
//! **Order and ids.** Cases run over vehicles (outermost), then testcases,
//! then the parameter combinations. `grid` takes every combination, the
//! parameters in file order with the last varying fastest. `zip` takes
//! the k-th value of every parameter for combination k; every list and
//! range must have the same length (single values are held). `sample`
//! draws `n` points over the `{from, to}` ranges: `lhs` (default) is a
//! Latin hypercube (each of the n equal strata of each range holds one
//! sample), `random` is uniform; both follow `seed` (a whole number,
//! default 0) on every machine. Case `i` has the id `c` + `i`
//! zero-padded to the digits of the last index (`c0042` of 10 000).
//!
//! **Limits.** The number of cases is counted before any case is built
//! and refused above [`spec::MAX_CASES`]. Every case is then loaded once
//! (files a base config references are read once per sweep); every
//! problem is reported once, with how many cases and which ids have it.
//!
//! **Outputs.** `packages` says which cases also get a full case package
//! (`none`, `failed`, `all`; default none); `timeseries` whether those
//! carry the time series (default false).
//!
//! Running: [`run::run`] takes a source, [`RunOptions`] (output folder,
//! `--jobs`, `--shard`, the sweep's [`SweepIdentity`]) and a slot-factory
//! maker, runs every case summary-only on worker threads into the
//! [`journal`], and writes [`tables`] (`results.csv`, `results.parquet`)
//! and `sweep.json` ([`meta`]). Rerun on the same folder, it resumes.
//! [`merge::merge`] joins shard folders into the tables of one run.
//! The tables' columns are fixed by [`columns::Layout`].

pub mod base;
pub mod case;
pub mod columns;
pub mod emit;
pub mod error;
pub mod group;
pub mod journal;
pub mod merge;
pub mod meta;
pub mod overrides;
pub mod package;
pub mod progress;
pub mod reads;
pub mod row;
pub mod run;
pub mod sample;
pub mod shard;
pub mod spec;
pub mod sweep;
pub mod tables;
pub mod target;
pub mod values;

pub use case::{CaseSource, PreparedCase, SweptValue, ValueKind};
pub use error::SweepError;
pub use journal::SyncPolicy;
pub use merge::merge;
pub use meta::{Counts, InputRecord, SweepIdentity};
pub use progress::Progress;
pub use run::{run, FactoryFn, RunOptions, RunReport, Timings};
pub use shard::Shard;
pub use spec::{Outputs, Packages, MAX_CASES};
pub use sweep::{PairCheckFn, Sweep, SweepInput};
