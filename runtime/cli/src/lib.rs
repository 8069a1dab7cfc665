//! The `vehron` command: parse, run, map the error to an exit code.
//! Data goes to stdout (only with `--json` or `schema`), everything a
//! person reads goes to stderr.

mod args;
mod commands;
mod error;
mod packaged;
mod report;
mod root;
pub mod slots;

pub use error::CliError;

use clap::Parser;
use std::process::ExitCode;

pub fn main() -> ExitCode {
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
