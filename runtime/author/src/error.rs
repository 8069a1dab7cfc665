//! One error type for the kit: a message and the hint that fixes it.

use std::fmt;

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AuthorError {
    pub message: String,
    pub hint: Option<String>,
}

impl AuthorError {
    pub fn new(message: impl Into<String>) -> Self {
        Self { message: message.into(), hint: None }
    }

    pub fn with_hint(mut self, hint: impl Into<String>) -> Self {
        self.hint = Some(hint.into());
        self
    }

    /// A tool a build needs is not there: which tool, what needs it, and
    /// the command that installs it.
    pub fn missing_tool(tool: &str, needed_for: &str, install: &str) -> Self {
        Self::new(format!("{tool} is needed to {needed_for} but was not found")).with_hint(format!("install it with: {install}"))
    }
}

impl fmt::Display for AuthorError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for AuthorError {}
