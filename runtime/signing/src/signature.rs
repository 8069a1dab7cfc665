//! Signing a component and checking its signature.
//!
//! The signature lives in one top-level custom section named
//! [`SECTION_NAME`]. Its payload (version 1) is 97 bytes: the version
//! byte `1`, the signer's 32-byte ed25519 public key, then the 64-byte
//! signature. The signed message is [`DOMAIN`] followed by the 32-byte
//! sha256 of the component with that section cut out, so signing only
//! adds (or replaces) one section and leaves every other byte as it was,
//! and a signature can never be taken for one over some other kind of
//! data signed with the same key.

use ed25519_dalek::{Signature, Signer as _, SigningKey, VerifyingKey};
use sha2::{Digest, Sha256};

use crate::sections::{custom, encode_custom, is_component, sections};
use crate::{PublicKey, SignatureError};

/// The custom section's name.
pub const SECTION_NAME: &str = "vehron-signature";
/// Prefix of the signed message.
pub const DOMAIN: &[u8] = b"vehron-signature v1: sha256 of a WebAssembly component without this section\n";
const VERSION: u8 = 1;
const PAYLOAD_LEN: usize = 1 + 32 + 64;

/// Who signed a component whose signature holds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Signer {
    pub public_key: PublicKey,
}

/// Where a file's signature is, if it has one.
struct Found {
    /// The signature section's byte range.
    range: std::ops::Range<usize>,
    public_key: [u8; 32],
    signature: [u8; 64],
}

/// The file without its signature section (the file itself when unsigned).
pub fn strip(bytes: &[u8]) -> Result<Vec<u8>, SignatureError> {
    Ok(match find(bytes)? {
        Some(f) => [&bytes[..f.range.start], &bytes[f.range.end..]].concat(),
        None => bytes.to_vec(),
    })
}

/// Signs a component: any earlier signature is replaced, and the new
/// section goes at the end.
pub fn sign(bytes: &[u8], key: &SigningKey) -> Result<Vec<u8>, SignatureError> {
    if !is_component(bytes) {
        return Err(SignatureError::NotComponent);
    }
    let mut out = strip(bytes)?;
    let signature = key.sign(&message(&out));
    let mut payload = Vec::with_capacity(PAYLOAD_LEN);
    payload.push(VERSION);
    payload.extend_from_slice(key.verifying_key().as_bytes());
    payload.extend_from_slice(&signature.to_bytes());
    out.extend_from_slice(&encode_custom(SECTION_NAME, &payload));
    Ok(out)
}

/// `None` when the file carries no signature; the signer when its
/// signature holds; an error when the section is malformed or the file
/// changed after it was signed.
pub fn verify(bytes: &[u8]) -> Result<Option<Signer>, SignatureError> {
    let Some(f) = find(bytes)? else {
        return Ok(None);
    };
    let public_key = PublicKey(f.public_key);
    let Ok(key) = VerifyingKey::from_bytes(&f.public_key) else {
        return Err(SignatureError::BadPayload(format!("its public key {} is not a valid ed25519 point", public_key.to_text())));
    };
    let unsigned = [&bytes[..f.range.start], &bytes[f.range.end..]].concat();
    match key.verify_strict(&message(&unsigned), &Signature::from_bytes(&f.signature)) {
        Ok(()) => Ok(Some(Signer { public_key })),
        Err(_) => Err(SignatureError::DoesNotHold { fingerprint: public_key.fingerprint() }),
    }
}

fn message(unsigned: &[u8]) -> Vec<u8> {
    [DOMAIN, &Sha256::digest(unsigned)[..]].concat()
}

fn find(bytes: &[u8]) -> Result<Option<Found>, SignatureError> {
    let mut found: Option<Found> = None;
    for s in sections(bytes)? {
        let Some((name, data)) = custom(bytes, &s)? else { continue };
        if name != SECTION_NAME.as_bytes() {
            continue;
        }
        if found.is_some() {
            return Err(SignatureError::BadPayload(format!("it has more than one `{SECTION_NAME}` section")));
        }
        if data.len() != PAYLOAD_LEN || data[0] != VERSION {
            let what = match data.first() {
                Some(&v) if v != VERSION => format!("version {v} (this program reads version {VERSION})"),
                _ => format!("{} bytes (version {VERSION} has {PAYLOAD_LEN})", data.len()),
            };
            return Err(SignatureError::BadPayload(format!("its `{SECTION_NAME}` section holds {what}")));
        }
        let public_key = data[1..33].try_into().expect("length checked");
        let signature = data[33..].try_into().expect("length checked");
        found = Some(Found { range: s.whole, public_key, signature });
    }
    Ok(found)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small component: header, one made-up section, one custom section.
    fn component() -> Vec<u8> {
        let mut b = vec![0, b'a', b's', b'm', 0x0d, 0, 1, 0, 1, 4, 10, 20, 30, 40];
        b.extend_from_slice(&encode_custom("producers", b"abc"));
        b
    }

    fn key(seed: u8) -> SigningKey {
        SigningKey::from_bytes(&[seed; 32])
    }

    #[test]
    fn sign_then_verify_names_the_signer() {
        let signed = sign(&component(), &key(1)).unwrap();
        let signer = verify(&signed).unwrap().unwrap();
        assert_eq!(signer.public_key.0, *key(1).verifying_key().as_bytes());
        assert_eq!(verify(&component()).unwrap(), None);
    }

    #[test]
    fn stripping_gives_back_the_unsigned_file_exactly() {
        let original = component();
        let signed = sign(&original, &key(1)).unwrap();
        assert_eq!(&signed[..original.len()], &original[..], "signing only appends");
        assert_eq!(strip(&signed).unwrap(), original);
        assert_eq!(strip(&original).unwrap(), original);
    }

    #[test]
    fn resigning_replaces_the_signature() {
        let once = sign(&component(), &key(1)).unwrap();
        let twice = sign(&once, &key(2)).unwrap();
        assert_eq!(twice.len(), once.len());
        assert_eq!(verify(&twice).unwrap().unwrap().public_key.0, *key(2).verifying_key().as_bytes());
        assert_eq!(strip(&twice).unwrap(), component());
    }

    #[test]
    fn any_flipped_byte_outside_the_section_breaks_it() {
        let original = component();
        let signed = sign(&original, &key(3)).unwrap();
        for i in 0..original.len() {
            let mut t = signed.clone();
            t[i] ^= 0x01;
            // A flip may also break the layout (a size byte): an error either way.
            assert!(verify(&t).is_err(), "flip at byte {i} was not caught");
        }
        let fp = key(3).verifying_key();
        let mut t = signed.clone();
        t[11] ^= 0x40;
        assert_eq!(verify(&t), Err(SignatureError::DoesNotHold { fingerprint: PublicKey(*fp.as_bytes()).fingerprint() }));
    }

    #[test]
    fn a_flipped_signature_or_key_byte_is_caught_too() {
        let signed = sign(&component(), &key(4)).unwrap();
        let payload_start = signed.len() - PAYLOAD_LEN;
        for i in payload_start + 1..signed.len() {
            let mut t = signed.clone();
            t[i] ^= 0x80;
            assert!(verify(&t).is_err(), "flip at payload byte {} was not caught", i - payload_start);
        }
    }

    #[test]
    fn bad_payloads_and_non_components_are_refused() {
        let mut b = component();
        b.extend_from_slice(&encode_custom(SECTION_NAME, &[1, 2, 3]));
        assert!(verify(&b).unwrap_err().to_string().contains("3 bytes"));
        let mut b = component();
        b.extend_from_slice(&encode_custom(SECTION_NAME, &[9; PAYLOAD_LEN]));
        assert!(verify(&b).unwrap_err().to_string().contains("version 9"));
        let signed = sign(&component(), &key(5)).unwrap();
        let tail = signed[component().len()..].to_vec();
        let doubled = [&signed[..], &tail].concat();
        assert!(verify(&doubled).unwrap_err().to_string().contains("more than one"));
        let mut module = component();
        module[4..8].copy_from_slice(&[1, 0, 0, 0]);
        assert_eq!(sign(&module, &key(1)), Err(SignatureError::NotComponent));
        assert_eq!(sign(b"text", &key(1)), Err(SignatureError::NotComponent));
    }
}
