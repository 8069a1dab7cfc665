//! Sweep files made into cases, read from `tests/fixtures/sweep/` (the
//! repository's fixtures, which name the packaged resources by relative
//! path).
//!
//! - `combine`: the exact cases of small grid, zip and Latin-hypercube sweeps;
//! - `same_loader`: a case equals the config loaded from a hand-edited copy;
//! - `hostile`: bad sweep files and their exact, located messages;
//! - `record`: what `sweep.json` needs, and files read once per sweep.
//! - the runner end to end (`common` holds a small case source of its own):
//!   `run_cases`, `tables`, `resume`, `kill_and_resume`, `merge_shards`.

mod common;
mod kill_and_resume;
mod merge_shards;
mod resume;
mod run_cases;
mod tables;

mod combine;
mod hostile;
mod record;
mod same_loader;

use std::path::PathBuf;
use vehron_config::{ConfigError, Filesystem};
use vehron_sweep::Sweep;

/// A fixture's path as the tests name it (relative to this crate, the
/// folder cargo runs its tests in), so messages show a short path.
pub fn fixture(name: &str) -> PathBuf {
    PathBuf::from("../../tests/fixtures/sweep").join(name)
}

pub fn load(name: &str) -> Result<Sweep, ConfigError> {
    Sweep::load(&fixture(name), &Filesystem { packaged: None })
}

/// The message a sweep file that must fail gives, as a user reads it.
pub fn refusal(name: &str) -> String {
    match load(name) {
        Ok(_) => panic!("{name} loaded"),
        Err(e) => e.to_string(),
    }
}
