//! One error type for the binary: a message, an optional hint, and the
//! exit code documented in `vehron --help`.

use std::fmt;

pub const EXIT_OK: u8 = 0;
/// A model failed during the run (guest error, trap, invalid output).
pub const EXIT_RUN: u8 = 1;
/// Bad input: usage, a config or data file, an unknown example name.
pub const EXIT_INPUT: u8 = 2;
/// The case package could not be written.
pub const EXIT_OUTPUT: u8 = 3;
/// `verify`: a file of the package is changed, missing or unlisted.
pub const EXIT_TAMPERED: u8 = 4;
/// `verify`: the rerun differs (same program and format version).
pub const EXIT_DIFFERS: u8 = 5;
/// `verify`: written by another program or format version.
pub const EXIT_OTHER_VERSION: u8 = 6;

#[derive(Debug)]
pub struct CliError {
    pub code: u8,
    pub message: String,
    pub hint: Option<String>,
}

impl CliError {
    pub fn input(message: impl Into<String>, hint: Option<String>) -> Self {
        Self { code: EXIT_INPUT, message: message.into(), hint }
    }

    pub fn run(message: impl Into<String>) -> Self {
        Self { code: EXIT_RUN, message: message.into(), hint: None }
    }

    pub fn output(message: impl Into<String>) -> Self {
        Self { code: EXIT_OUTPUT, message: message.into(), hint: None }
    }

    /// A slot that could not be filled: bad input exits 2, a model that
    /// failed to describe or initialise itself (or no host) exits 1.
    pub fn slot_load(e: vehron_core::slots::SlotLoadError) -> Self {
        match e.kind {
            vehron_core::slots::SlotLoadKind::Input => Self::input(e.message, None),
            _ => Self::run(e.message),
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // Config errors arrive already formatted as `error: file:line: ...`.
        if self.message.starts_with("error:") {
            write!(f, "{}", self.message)?;
        } else {
            write!(f, "error: {}", self.message)?;
        }
        if let Some(h) = &self.hint {
            write!(f, "\n  hint: {h}")?;
        }
        Ok(())
    }
}

impl From<vehron_config::ConfigError> for CliError {
    fn from(e: vehron_config::ConfigError) -> Self {
        CliError::input(e.to_string(), None)
    }
}
