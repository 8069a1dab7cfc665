//! Why a component was refused, as a kind the caller can branch on (the
//! CLI maps every kind to "bad input", exit 2) plus the message for people.

use std::fmt;

use crate::limits::MEMORY_LIMIT;

/// Why a component could not be loaded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoadErrorKind {
    /// Not a WebAssembly file at all.
    NotWasm,
    /// A core module, not a component.
    CoreModule,
    /// Invalid / unsupported component binary.
    Invalid,
    /// Larger than [`crate::MAX_COMPONENT_BYTES`], or more code than
    /// [`crate::MAX_CODE_BYTES`] / [`crate::MAX_FUNCTIONS`]: refused before compiling.
    TooLarge,
    /// Exports `vehron:models` at an unsupported version.
    UnsupportedVersion,
    /// Exports the wrong interface for this slot (or none).
    WrongWorld,
    /// Imports something the host does not provide.
    BadImports,
    /// `describe` declares channels the case package cannot hold
    /// (repeated names, or characters a CSV header cannot carry).
    BadChannels,
    /// Instantiation failed or trapped.
    Instantiate,
    /// The guest's own `init` returned an error.
    GuestInit,
    /// `describe` / `init` trapped.
    Trap,
}

#[derive(Debug, Clone)]
pub struct LoadError {
    pub kind: LoadErrorKind,
    pub path: String,
    pub sha256: Option<String>,
    pub message: String,
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.sha256 {
            Some(h) => write!(f, "model {} (sha256 {h}): {}", self.path, self.message),
            None => write!(f, "model {}: {}", self.path, self.message),
        }
    }
}

impl std::error::Error for LoadError {}

/// The component being loaded, for building errors.
pub(crate) struct Ctx<'a> {
    pub path: &'a str,
    pub sha: &'a str,
}

impl Ctx<'_> {
    pub fn err(&self, kind: LoadErrorKind, message: impl Into<String>) -> LoadError {
        LoadError { kind, path: self.path.to_string(), sha256: Some(self.sha.to_string()), message: message.into() }
    }
}

/// The memory limiter's own error, so a trap can be recognised.
#[derive(Debug)]
pub(crate) struct MemoryLimitExceeded {
    pub desired: usize,
}

impl fmt::Display for MemoryLimitExceeded {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "exceeded the {} MiB memory limit (asked for {} bytes)", MEMORY_LIMIT >> 20, self.desired)
    }
}

impl std::error::Error for MemoryLimitExceeded {}
