//! What can stop a sweep as a whole (a failing case never does: it is a
//! row with status `failed`).

use std::fmt;
use std::path::Path;

#[derive(Debug, Clone, PartialEq)]
pub struct SweepError {
    /// What went wrong, naming the file or folder.
    pub message: String,
    /// What to do about it, when there is something to say.
    pub hint: Option<String>,
    /// Whether the input (a spec, an output folder of another sweep, a
    /// shard set) is at fault rather than the machine (disk, permissions).
    pub is_input: bool,
}

impl SweepError {
    pub fn input(message: impl Into<String>, hint: impl Into<String>) -> Self {
        Self { message: message.into(), hint: Some(hint.into()), is_input: true }
    }

    pub fn io(path: &Path, action: &str, e: &std::io::Error) -> Self {
        Self { message: format!("cannot {action} {}: {e}", path.display()), hint: None, is_input: false }
    }
}

impl fmt::Display for SweepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)?;
        if let Some(h) = &self.hint {
            write!(f, "\n  hint: {h}")?;
        }
        Ok(())
    }
}

impl std::error::Error for SweepError {}
