//! Ed25519 signatures that travel inside a WebAssembly component, so a
//! received `.wasm` says who made it and whether it changed since.
//!
//! * [`sign`] appends (or replaces) one top-level custom section named
//!   [`SECTION_NAME`]; [`verify`] finds it and checks it. The payload and
//!   the signed message are described in `signature.rs`: version byte,
//!   public key, signature; the message is a domain prefix plus the sha256
//!   of the file without that section.
//! * The sha256 that pins (`wasm_sha256:`), the compiled-code cache and
//!   summary.json use is of the file as shipped, section included
//!   ([`sha256_hex`]); the signature covers everything else.
//! * Key files, public-key text (`ed25519:<64 hex>`) and fingerprints
//!   (first 16 hex of the sha256 of the key bytes) are in `keys.rs`.
//!
//! Parsing reads only the outer section layout, with bounds checks: a
//! malformed file is an error, never a panic. No wasmtime here.

mod hex;
mod keys;
mod sections;
mod signature;

use std::fmt;

pub use ed25519_dalek::SigningKey;
pub use hex::is_sha256;
pub use keys::{generate, public_key, public_key_path, read_public_key, read_secret_key, write_key_pair, PublicKey, PUBLIC_KEY_PREFIX, SECRET_KEY_HEADER};
pub use signature::{sign, strip, verify, Signer, DOMAIN, SECTION_NAME};

/// Why a file's signature cannot be read or does not hold.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SignatureError {
    /// No `\0asm` header.
    NotWasm,
    /// A core module or other binary where a component is required (signing).
    NotComponent,
    /// The top-level section layout is broken (truncated, sizes past the end).
    Malformed(String),
    /// The signature section itself is unreadable.
    BadPayload(String),
    /// The section is well formed but the signature does not match the
    /// file: it changed after it was signed.
    DoesNotHold { fingerprint: String },
}

impl fmt::Display for SignatureError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SignatureError::NotWasm => write!(f, "is not a WebAssembly file (no \\0asm header)"),
            SignatureError::NotComponent => write!(f, "is not a WebAssembly component (only components are signed)"),
            SignatureError::Malformed(why) => write!(f, "has a broken section layout: {why}"),
            SignatureError::BadPayload(why) => write!(f, "has an unreadable signature: {why}"),
            SignatureError::DoesNotHold { fingerprint } => write!(f, "signature does not hold: the file changed after it was signed by {fingerprint}"),
        }
    }
}

impl std::error::Error for SignatureError {}

/// The sha256 of `bytes` as 64 lowercase hex digits.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest;
    hex::encode(&sha2::Sha256::digest(bytes))
}
