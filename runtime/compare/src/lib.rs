//! `vehron compare`: two or more case packages side by side.
//!
//! The first package is the baseline; every other is shown with absolute
//! and relative deltas against it. [`Package::read`] reads what a package
//! holds (summary, manifest, resolved configuration, the plotted columns
//! of the time series), [`compare`] turns packages into sections of rows
//! ([`model`]), and the outputs render those same sections: terminal text
//! and Markdown ([`render`]), JSON, and a comparison folder with an HTML
//! page and overlay plots ([`write_folder`]).

pub mod build;
pub mod flatten;
pub mod folder;
pub mod model;
pub mod overlay;
pub mod package;
pub mod page;
pub mod render;
pub mod series;
pub mod table;

pub use build::{compare, Comparison};
pub use folder::write as write_folder;
pub use package::Package;

/// Why a comparison could not be made or written.
#[derive(Debug, Clone, PartialEq)]
pub struct CompareError {
    /// True: bad input (exit 2); false: the output could not be written.
    pub input: bool,
    pub message: String,
    pub hint: Option<String>,
}

impl CompareError {
    pub fn input(message: impl Into<String>, hint: Option<String>) -> Self {
        CompareError { input: true, message: message.into(), hint }
    }

    pub fn output(message: impl Into<String>) -> Self {
        CompareError { input: false, message: message.into(), hint: None }
    }
}

impl std::fmt::Display for CompareError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for CompareError {}
