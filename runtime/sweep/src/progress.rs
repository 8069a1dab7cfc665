//! The progress bar of a sweep: cases done, rate and time left, on
//! stderr when it is a terminal, and nothing at all in a pipe or a log
//! (a batch job's output file would fill with redraws).

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;

pub struct Progress {
    bar: Option<ProgressBar>,
}

impl Progress {
    /// A bar on stderr if it is a terminal and `quiet` is not set.
    pub fn for_stderr(quiet: bool) -> Progress {
        let on = !quiet && std::io::stderr().is_terminal();
        Progress { bar: on.then(|| bar(ProgressDrawTarget::stderr())) }
    }

    /// No bar (tests, libraries).
    pub fn hidden() -> Progress {
        Progress { bar: None }
    }

    /// The `progress(done, of)` callback of [`run`](crate::run::run).
    pub fn update(&mut self, done: u64, of: u64) {
        if let Some(b) = &self.bar {
            if b.length() != Some(of) {
                b.set_length(of);
                // a resumed sweep: the rate counts only this run's cases
                b.set_position(done);
                b.reset_eta();
            }
            b.set_position(done);
        }
    }

    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

fn bar(target: ProgressDrawTarget) -> ProgressBar {
    let b = ProgressBar::with_draw_target(Some(0), target);
    let style = ProgressStyle::with_template("{bar:30} {pos}/{len} cases  {per_sec}  ETA {eta}").unwrap_or_else(|_| ProgressStyle::default_bar());
    b.set_style(style);
    b
}
