//! Why a component was refused, as a kind the caller can branch on plus
//! the message for people. [`LoadError::slot_error`] sorts the kinds into
//! the core's [`SlotLoadError`] kinds, which decide the exit code: the
//! input is wrong (2), the model failed (1), or the host could not start.

use std::fmt;

use vehron_core::slots::{SlotLoadError, SlotLoadKind};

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
    /// The parameters given do not fit what the model declares (unknown
    /// name, number vs table, axes, shape, a required table missing).
    BadParams,
    /// `describe` returned something unusable: a parameter or channel
    /// name outside `[a-z0-9_]+` or repeated, a unit or provenance field
    /// that is not short printable text, a bad URL.
    InvalidDescription,
    /// Instantiation failed or trapped.
    Instantiate,
    /// The guest's own `init` returned an error.
    GuestInit,
    /// `describe` / `init` trapped.
    Trap,
    /// The host itself could not start (engine, linker, epoch thread).
    HostStart,
    /// A signature is present but does not hold (the file changed after
    /// signing) or cannot be read: refused before compiling.
    Tampered,
    /// Unsigned, or signed by a key the vehicle does not trust, where the
    /// vehicle (`trusted_signers:`) or the run (`--require-signed`) asks
    /// for a trusted signer.
    Untrusted,
}

impl LoadErrorKind {
    /// Whose fault it is, for the exit code.
    pub fn slot_load_kind(self) -> SlotLoadKind {
        use LoadErrorKind::*;
        match self {
            NotWasm | CoreModule | Invalid | TooLarge | UnsupportedVersion | WrongWorld | BadImports | BadParams | Tampered | Untrusted => SlotLoadKind::Input,
            InvalidDescription | Instantiate | GuestInit | Trap => SlotLoadKind::Model,
            HostStart => SlotLoadKind::Host,
        }
    }
}

#[derive(Debug, Clone)]
pub struct LoadError {
    pub kind: LoadErrorKind,
    pub path: String,
    pub sha256: Option<String>,
    /// The model's own name and version, once `describe` gave them.
    pub model: Option<String>,
    pub message: String,
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let about: Vec<String> = self.model.iter().cloned().chain(self.sha256.iter().map(|h| format!("sha256 {h}"))).collect();
        match about.is_empty() {
            true => write!(f, "model {}: {}", self.path, self.message),
            false => write!(f, "model {} ({}): {}", self.path, about.join(", "), self.message),
        }
    }
}

impl std::error::Error for LoadError {}

impl LoadError {
    /// The typed error of the slot seam, message as [`fmt::Display`].
    pub fn slot_error(&self) -> SlotLoadError {
        SlotLoadError { kind: self.kind.slot_load_kind(), message: self.to_string() }
    }
}

impl From<LoadError> for SlotLoadError {
    fn from(e: LoadError) -> Self {
        e.slot_error()
    }
}

/// The component being loaded, for building errors.
pub(crate) struct Ctx<'a> {
    pub path: &'a str,
    pub sha: &'a str,
}

impl Ctx<'_> {
    pub fn err(&self, kind: LoadErrorKind, message: impl Into<String>) -> LoadError {
        LoadError { kind, path: self.path.to_string(), sha256: Some(self.sha.to_string()), model: None, message: message.into() }
    }
}

/// `` `name` version `` of a described model, for messages (its text made
/// safe for a terminal and cut short).
pub(crate) fn model_label(info: &vehron_core::slots::ModelInfo) -> String {
    use vehron_core::text::{excerpt, terminal};
    format!("`{}` {}", terminal(&excerpt(&info.name, 64)), terminal(&excerpt(&info.version, 32)))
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
