//! Signatures and the trust policy, checked on the bytes before anything
//! is compiled or taken from the cache: a tampered component never reaches
//! the compiler. The crypto is `vehron-signing`'s; which keys are trusted
//! is the caller's (the vehicle's `trusted_signers:`, `--require-signed`).

use vehron_signing::{PublicKey, SignatureError, Signer};

use crate::error::{Ctx, LoadError, LoadErrorKind};
use crate::sha256_hex;

/// The component's signer (`None`: unsigned); a signature that is present
/// but does not hold, or cannot be read, is refused. A file whose sections
/// cannot even be walked is refused as invalid (it could not compile
/// either), still without compiling it.
pub(crate) fn check_signature(bytes: &[u8], ctx: &Ctx<'_>) -> Result<Option<Signer>, LoadError> {
    vehron_signing::verify(bytes).map_err(|e| match &e {
        SignatureError::Malformed(why) => ctx.err(LoadErrorKind::Invalid, format!("is not a valid WebAssembly component: {why}")),
        SignatureError::DoesNotHold { fingerprint } => ctx.err(
            LoadErrorKind::Tampered,
            format!("signature does not hold: the file changed after it was signed by {fingerprint} (refused before compiling; get the file again from its signer, or sign it again if the change is yours)"),
        ),
        other => ctx.err(LoadErrorKind::Tampered, format!("{other} (refused before compiling)")),
    })
}

/// Checks the signature and, when `trusted` is not empty, that a trusted
/// key made it. Reads the bytes only: nothing is compiled.
pub fn check_trust(bytes: &[u8], display_path: &str, trusted: &[PublicKey]) -> Result<Option<Signer>, LoadError> {
    let sha = sha256_hex(bytes);
    let ctx = Ctx { path: display_path, sha: &sha };
    let signer = check_signature(bytes, &ctx)?;
    if trusted.is_empty() {
        return Ok(signer);
    }
    let accepted = trusted.iter().map(PublicKey::fingerprint).collect::<Vec<_>>().join(", ");
    let fix = "sign it with a trusted key (`vehron model sign FILE --key KEY`), or add its signer's public key to `trusted_signers:` if you trust it";
    match &signer {
        Some(s) if trusted.contains(&s.public_key) => Ok(signer),
        Some(s) => {
            Err(ctx.err(LoadErrorKind::Untrusted, format!("is signed by {} ({}), which is not a trusted signer (trusted: {accepted}); {fix}", s.public_key.fingerprint(), s.public_key.to_text())))
        }
        None => Err(ctx.err(LoadErrorKind::Untrusted, format!("is unsigned, but only models signed by a trusted signer are accepted (trusted: {accepted}); {fix}"))),
    }
}

/// What summary.json records of a signer.
pub(crate) fn model_signer(s: &Signer) -> vehron_core::slots::ModelSigner {
    vehron_core::slots::ModelSigner { fingerprint: s.public_key.fingerprint(), public_key: s.public_key.to_text() }
}
