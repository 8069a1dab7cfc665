//! The sweep runner end to end, with a small case source of its own.

mod common;

mod kill_and_resume;
mod merge_shards;
mod resume;
mod run_cases;
mod tables;
