//! `vehron model sign MODEL.wasm --key KEY [--output OUT]`: puts an
//! ed25519 signature into the component's own custom section. Every other
//! byte stays as it was, so the model runs exactly as before; its sha256
//! (which pins name) changes, and both are printed.

use crate::error::CliError;
use std::io::Write;
use std::path::{Path, PathBuf};

pub(super) fn sign(file: &Path, key_file: &Path, output: Option<&Path>) -> Result<(), CliError> {
    let display = file.display().to_string();
    let bytes = vehron_config::read_bounded(file, vehron_config::InputKind::Wasm).map_err(|e| CliError::input(format!("{display}: {}", e.message), e.hint))?;
    let key = vehron_signing::read_secret_key(key_file).map_err(|why| CliError::input(why, Some("give the secret key file `vehron model keygen --output KEY` wrote".into())))?;
    if let Some(out) = output.filter(|o| o.symlink_metadata().is_ok()) {
        return Err(CliError::input(format!("{} already exists; --output never overwrites", out.display()), Some("choose another --output, or leave it out to sign in place".into())));
    }
    // An earlier signature is replaced; say whose, when it can be read.
    let earlier = match vehron_signing::verify(&bytes) {
        Ok(Some(s)) => Some(format!("replaces the signature by {}", s.public_key.fingerprint())),
        Ok(None) => None,
        Err(e) => Some(format!("replaces a signature that did not hold ({e})")),
    };
    let hint = "sign the component `vehron model build` writes (DIR/out/NAME.wasm), not a core module";
    let signed = vehron_signing::sign(&bytes, &key).map_err(|e| CliError::input(format!("{display} {e}"), Some(hint.into())))?;
    let target = output.unwrap_or(file);
    write_atomically(target, &signed, output.is_some())?;
    let signer = vehron_signing::public_key(&key);
    let after = vehron_signing::sha256_hex(&signed);
    println!("signed      {}{}", target.display(), earlier.map_or_else(String::new, |e| format!(" ({e})")));
    println!("signer      {} ({})", signer.fingerprint(), signer.to_text());
    println!("sha256      before {}", vehron_signing::sha256_hex(&bytes));
    println!("sha256      after  {after}");
    println!("pin         wasm_sha256: \"{after}\"");
    Ok(())
}

/// Writes a temporary file beside `target`, then renames it into place, so
/// a reader sees the old file or the new one, never half of one.
fn write_atomically(target: &Path, bytes: &[u8], must_be_new: bool) -> Result<(), CliError> {
    let dir = target.parent().filter(|p| !p.as_os_str().is_empty()).map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    let name = target.file_name().map_or_else(|| "model".into(), |n| n.to_string_lossy().into_owned());
    let temp = dir.join(format!(".{name}.signing-{}", std::process::id()));
    let fail = |what: &str, e: std::io::Error| {
        let _ = std::fs::remove_file(&temp);
        CliError::output(format!("cannot {what} {}: {}", target.display(), vehron_config::io_reason(&e)))
    };
    let mut f = std::fs::OpenOptions::new().write(true).create_new(true).open(&temp).map_err(|e| fail("write beside", e))?;
    f.write_all(bytes).and_then(|()| f.sync_all()).map_err(|e| fail("write", e))?;
    drop(f);
    if must_be_new {
        // A hard link fails when the target appeared meanwhile: no overwrite.
        std::fs::hard_link(&temp, target).map_err(|e| fail("create", e))?;
        let _ = std::fs::remove_file(&temp);
        return Ok(());
    }
    std::fs::rename(&temp, target).map_err(|e| fail("replace", e))
}
