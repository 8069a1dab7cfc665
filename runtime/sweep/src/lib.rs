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

pub mod case;
pub mod emit;
pub mod shard;

pub use case::{CaseSource, PreparedCase, SweptValue};
pub use shard::Shard;
