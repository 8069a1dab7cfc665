//! What a vehicle file insists on about its WebAssembly models: a pinned
//! sha256 per slot (`wasm_sha256:` beside `wasm_file:`), and the public
//! keys whose signatures it accepts (`trusted_signers:`, one list for the
//! whole vehicle, so a reviewer reads the trust decision in one place).
//! The pin is checked here, at load, against the bytes read; signatures
//! are checked by the WebAssembly host before it compiles anything, with
//! the keys this module read.

use crate::diag::Diags;
use crate::files::InputFile;
use crate::schema::MapView;
use crate::yaml::{Node, Value};
use vehron_signing::PublicKey;

/// The top-level key.
pub const TRUSTED_SIGNERS: &str = "trusted_signers";

/// The pin of one slot, normalised to lowercase, compared with the file
/// the slot named. `is_wasm`: the slot's model is a component (else a pin
/// is ignored, with a warning).
pub(crate) fn check_pin(d: &mut Diags, node: Option<&Node>, slot: &str, model: &str, is_wasm: bool, pin: &mut Option<String>, inputs: &[InputFile]) {
    let Some(given) = pin.as_mut() else { return };
    let pos = crate::key_pos(node, "wasm_sha256");
    let path = format!("{slot}.wasm_sha256");
    if !is_wasm {
        d.warn(pos, &path, format!("ignored because {slot}.model is `{model}`"), Some("set `model: wasm` to use it".into()));
        return;
    }
    // A malformed pin was refused by its field check already.
    if !vehron_signing::is_sha256(given) {
        return;
    }
    *given = given.to_ascii_lowercase();
    let role = format!("{slot}_model");
    let Some(file) = inputs.iter().find(|f| f.role == role) else { return };
    let actual = vehron_signing::sha256_hex(&file.bytes);
    if actual != *given {
        d.error(
            pos,
            &path,
            format!("pins sha256 {given}, but {} has sha256 {actual}: this is not the pinned model", file.display),
            Some(format!("if the new model is intended, replace the pin with the line `vehron model inspect {}` prints: wasm_sha256: \"{actual}\"", file.display)),
        );
    }
}

/// Reads `trusted_signers:`: a list of `ed25519:<64 hex>` public keys.
pub(crate) fn read_trusted_signers(top: &mut MapView<'_>, d: &mut Diags) -> Vec<PublicKey> {
    let Some(node) = top.take(TRUSTED_SIGNERS) else { return Vec::new() };
    let hint = "list public keys as `vehron model keygen` prints them: trusted_signers: [\"ed25519:<64 hex digits>\"]";
    let Value::Seq(items) = &node.value else {
        d.error(Some(node.pos), TRUSTED_SIGNERS, format!("expected a list of public keys, found {}", crate::schema::found(node)), Some(hint.into()));
        return Vec::new();
    };
    if items.is_empty() {
        d.error(Some(node.pos), TRUSTED_SIGNERS, "is empty, which would refuse every WebAssembly model", Some(format!("{hint}; or remove the key to accept unsigned models")));
    }
    let mut keys = Vec::new();
    for (i, item) in items.iter().enumerate() {
        let path = format!("{TRUSTED_SIGNERS}[{i}]");
        match &item.value {
            Value::Str { text, .. } => match PublicKey::parse(text) {
                Ok(k) if keys.contains(&k) => d.warn(Some(item.pos), &path, format!("lists {} a second time", k.fingerprint()), None),
                Ok(k) => keys.push(k),
                Err(why) => d.error(Some(item.pos), &path, why, Some(hint.into())),
            },
            _ => d.error(Some(item.pos), &path, format!("expected a public key string, found {}", crate::schema::found(item)), Some(hint.into())),
        }
    }
    keys
}

/// The JSON Schema of `trusted_signers:`.
pub fn trusted_signers_schema() -> serde_json::Value {
    serde_json::json!({
        "description": "Public keys (ed25519:<64 hex>, as `vehron model keygen` prints) whose signatures this vehicle accepts; with it, every WebAssembly model must be signed by one of them",
        "type": "array",
        "minItems": 1,
        "items": {"type": "string", "pattern": "^ed25519:[0-9a-fA-F]{64}$"},
    })
}

/// The README reference's paragraph on `trusted_signers:`.
pub const TRUSTED_SIGNERS_REFERENCE: &str = "`trusted_signers:` (top level, optional): a list of public keys, `ed25519:<64 hex>` as `vehron model keygen` prints them. With it, every WebAssembly model of the vehicle must carry a signature (`vehron model sign`) by one of these keys; an unsigned model, or one signed by another key, is refused at load (exit 2). `--require-signed KEY.pub` asks the same from the command line.

";
