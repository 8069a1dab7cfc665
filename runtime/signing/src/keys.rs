//! Key files and the text form of public keys.
//!
//! A secret key file is two lines: [`SECRET_KEY_HEADER`], then the 32-byte
//! ed25519 seed as 64 hex digits. It is written with mode 0600 on Unix and
//! never over an existing file. The public key file (`KEY.pub`) and the
//! YAML's `trusted_signers:` hold `ed25519:<64 hex>`.

use std::fs::OpenOptions;
use std::io::Write;
use std::path::{Path, PathBuf};

use ed25519_dalek::SigningKey;
use sha2::{Digest, Sha256};

use crate::hex;

pub const SECRET_KEY_HEADER: &str = "vehron ed25519 secret key v1";
pub const PUBLIC_KEY_PREFIX: &str = "ed25519:";

/// An ed25519 public key.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct PublicKey(pub [u8; 32]);

impl PublicKey {
    /// `ed25519:<64 hex>`, as `KEY.pub` and `trusted_signers:` hold it.
    pub fn to_text(&self) -> String {
        format!("{PUBLIC_KEY_PREFIX}{}", hex::encode(&self.0))
    }

    /// The first 16 hex digits of the sha256 of the 32 key bytes.
    pub fn fingerprint(&self) -> String {
        hex::encode(&Sha256::digest(self.0)[..8])
    }

    /// Reads `ed25519:<64 hex>` (surrounding whitespace allowed); `Err`
    /// says what was wrong.
    pub fn parse(text: &str) -> Result<PublicKey, String> {
        let t = text.trim();
        let Some(digits) = t.strip_prefix(PUBLIC_KEY_PREFIX) else {
            if t.starts_with(SECRET_KEY_HEADER) {
                return Err("this is a secret key file; give its public half, the KEY.pub that `vehron model keygen` wrote beside it".into());
            }
            return Err(format!("expected `{PUBLIC_KEY_PREFIX}` followed by 64 hex digits (the line `vehron model keygen` prints)"));
        };
        let bytes = hex::decode::<32>(digits).ok_or_else(|| format!("expected 64 hex digits after `{PUBLIC_KEY_PREFIX}`, found {} characters", digits.chars().count()))?;
        ed25519_dalek::VerifyingKey::from_bytes(&bytes).map_err(|_| "the 64 hex digits are not a valid ed25519 public key".to_string())?;
        Ok(PublicKey(bytes))
    }
}

/// The public half of a secret key.
pub fn public_key(key: &SigningKey) -> PublicKey {
    PublicKey(*key.verifying_key().as_bytes())
}

/// A fresh key from the operating system's random source.
pub fn generate() -> Result<SigningKey, String> {
    let mut seed = [0u8; 32];
    getrandom::fill(&mut seed).map_err(|e| format!("the operating system gave no random bytes: {e}"))?;
    let key = SigningKey::from_bytes(&seed);
    seed.fill(0);
    Ok(key)
}

/// `KEY` → `KEY.pub`.
pub fn public_key_path(secret: &Path) -> PathBuf {
    let mut s = secret.as_os_str().to_owned();
    s.push(".pub");
    PathBuf::from(s)
}

/// Writes `path` (mode 0600) and `path.pub`; refuses when either exists,
/// and leaves neither behind when writing fails.
pub fn write_key_pair(path: &Path, key: &SigningKey) -> Result<PathBuf, String> {
    let public = public_key_path(path);
    for p in [path, public.as_path()] {
        if p.symlink_metadata().is_ok() {
            return Err(format!("{} already exists; keys are never overwritten (choose another --output, or remove it if it is really no longer needed)", p.display()));
        }
    }
    let secret_text = format!("{SECRET_KEY_HEADER}\n{}\n", hex::encode(key.as_bytes()));
    write_new(path, secret_text.as_bytes(), true)?;
    if let Err(e) = write_new(&public, format!("{}\n", public_key(key).to_text()).as_bytes(), false) {
        let _ = std::fs::remove_file(path);
        return Err(e);
    }
    Ok(public)
}

fn write_new(path: &Path, bytes: &[u8], private: bool) -> Result<(), String> {
    let mut o = OpenOptions::new();
    o.write(true).create_new(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        o.mode(if private { 0o600 } else { 0o644 });
    }
    #[cfg(not(unix))]
    let _ = private;
    let mut f = o.open(path).map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    f.write_all(bytes).and_then(|()| f.sync_all()).map_err(|e| {
        let _ = std::fs::remove_file(path);
        format!("cannot write {}: {e}", path.display())
    })
}

/// Reads a secret key file.
pub fn read_secret_key(path: &Path) -> Result<SigningKey, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read the key {}: {e}", path.display()))?;
    let mut lines = text.lines();
    if lines.next().map(str::trim) != Some(SECRET_KEY_HEADER) {
        let hint = if text.trim_start().starts_with(PUBLIC_KEY_PREFIX) { "; this is a public key: sign with the secret key file beside it (without .pub)" } else { "" };
        return Err(format!("{} is not a VEHRON secret key: expected a first line `{SECRET_KEY_HEADER}` (as `vehron model keygen` writes){hint}", path.display()));
    }
    let seed = lines.next().and_then(|l| hex::decode::<32>(l.trim())).ok_or_else(|| format!("{} line 2: expected the secret key as 64 hex digits", path.display()))?;
    Ok(SigningKey::from_bytes(&seed))
}

/// Reads a public key file (`ed25519:<64 hex>`).
pub fn read_public_key(path: &Path) -> Result<PublicKey, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read the public key {}: {e}", path.display()))?;
    let text = String::from_utf8_lossy(&bytes);
    PublicKey::parse(&text).map_err(|why| format!("{}: {why}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn key_files_round_trip_and_are_never_overwritten() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("supplier");
        let key = generate().unwrap();
        let public = write_key_pair(&path, &key).unwrap();
        assert_eq!(public, dir.path().join("supplier.pub"));
        assert_eq!(read_secret_key(&path).unwrap().as_bytes(), key.as_bytes());
        assert_eq!(read_public_key(&public).unwrap(), public_key(&key));
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            assert_eq!(std::fs::metadata(&path).unwrap().permissions().mode() & 0o777, 0o600);
        }
        let before = std::fs::read(&path).unwrap();
        assert!(write_key_pair(&path, &generate().unwrap()).unwrap_err().contains("already exists"));
        assert_eq!(std::fs::read(&path).unwrap(), before);
        assert!(read_public_key(&path).unwrap_err().contains("secret key file"));
        assert!(read_secret_key(&public).unwrap_err().contains("this is a public key"));
    }

    #[test]
    fn public_keys_parse_strictly() {
        let k = public_key(&SigningKey::from_bytes(&[7; 32]));
        assert_eq!(PublicKey::parse(&format!("  {}\n", k.to_text())), Ok(k));
        assert_eq!(PublicKey::parse(&k.to_text().to_uppercase().replace("ED25519:", "ed25519:")), Ok(k));
        assert!(PublicKey::parse("ed25519:abcd").unwrap_err().contains("found 4 characters"));
        assert!(PublicKey::parse(&k.to_text()[8..]).unwrap_err().contains("expected `ed25519:`"));
        assert_eq!(k.fingerprint().len(), 16);
        assert_ne!(k.fingerprint(), public_key(&SigningKey::from_bytes(&[8; 32])).fingerprint());
    }
}
