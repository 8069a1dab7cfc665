//! The `vehron` command: parse, run, map the error to an exit code.
//! Data goes to stdout (only with `--json` or `schema`), everything a
//! person reads goes to stderr.

mod args;
mod commands;
pub mod embed;
mod error;
mod packaged;
mod report;
mod root;
pub mod slots;

pub use error::CliError;

use clap::Parser;
use std::process::ExitCode;

pub fn main() -> ExitCode {
    quiet_on_closed_pipe();
    let cli = match args::Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { error::EXIT_INPUT } else { error::EXIT_OK };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match commands::dispatch(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            report::say(&e);
            ExitCode::from(e.code)
        }
    }
}

/// Rust ignores SIGPIPE, so a reader that stops early (`vehron
/// list-examples | head`) made every `println!` panic with "Broken pipe".
/// A command-line tool should end quietly instead, as `cat` does: restore
/// the default action, so the write ends the process.
fn quiet_on_closed_pipe() {
    #[cfg(unix)]
    // SAFETY: called first thing in main, before any thread exists;
    // setting a signal to its default action has no other effect.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}
