//! `vehron model keygen --output KEY`: a new ed25519 key pair for signing
//! models. The secret half stays with the supplier; the public half (and
//! its fingerprint) is what a reviewer pastes into `trusted_signers:`.

use crate::error::CliError;
use std::path::Path;

pub(super) fn keygen(output: &Path) -> Result<(), CliError> {
    let key = vehron_signing::generate().map_err(CliError::run)?;
    let public_path = vehron_signing::write_key_pair(output, &key).map_err(|why| CliError::input(why, None))?;
    let public = vehron_signing::public_key(&key);
    println!("secret key  {} (keep it private: it signs models in your name)", output.display());
    println!("public key  {}", public_path.display());
    println!("fingerprint {}", public.fingerprint());
    println!("{}", public.to_text());
    println!();
    println!("sign a model:     vehron model sign MODEL.wasm --key {}", output.display());
    println!("a vehicle that accepts only models you signed, at its top level:");
    println!("  trusted_signers: [\"{}\"]", public.to_text());
    Ok(())
}
