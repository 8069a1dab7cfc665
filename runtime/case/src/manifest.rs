//! `manifest.json`: the size and sha256 of every other file of the
//! package, the format versions, and the record of how each input was
//! found, which `vehron verify` needs to rerun the case from the
//! package's own copies while recording the inputs as the first run did.
//!
//! The manifest does not list itself; `created` is its one wall-clock value.

use crate::{CaseInputs, WriteOptions};
use serde_json::{json, Value};
use std::io::Read;
use std::path::Path;

/// The manifest's bytes. `files` are `(path, size, sha256)`.
pub(crate) fn manifest_bytes(files: &[(String, u64, String)], inputs: &CaseInputs, name: &str, opts: &WriteOptions) -> Vec<u8> {
    let mut files = files.to_vec();
    files.sort_by(|a, b| a.0.cmp(&b.0));
    let list: Vec<Value> = files.iter().map(|(p, size, sha)| json!({ "path": p, "size_bytes": size, "sha256": sha })).collect();
    let formats: serde_json::Map<String, Value> = crate::format::formats().iter().map(|(k, v)| (k.to_string(), json!(v))).collect();
    let v = json!({
        "case": name,
        "program_version": inputs.program_version,
        "created": opts.created,
        "files": list,
        "format_version": crate::format::PACKAGE_FORMAT,
        "formats": formats,
        "inputs": recorded_inputs(inputs),
    });
    serde_json::to_vec_pretty(&v).expect("a JSON value always serialises")
}

/// Every input in load order (vehicle file, its references, testcase
/// file, its references), with its copy in the package and how the run
/// found and showed it.
fn recorded_inputs(inputs: &CaseInputs) -> Vec<Value> {
    crate::input_copies(inputs).iter().map(|(copy, f)| json!({ "role": f.role, "copy": copy, "display": f.display, "path": f.path, "resolved_by": f.lookup.as_str() })).collect()
}

/// Size and sha256 (lower-case hex) of a file, read in pieces.
pub fn hash_file(path: &Path) -> std::io::Result<(u64, String)> {
    use sha2::{Digest, Sha256};
    let mut f = std::fs::File::open(path)?;
    let mut hasher = Sha256::new();
    let mut buf = vec![0u8; 1 << 16];
    let mut size = 0u64;
    loop {
        let n = f.read(&mut buf)?;
        if n == 0 {
            break;
        }
        size += n as u64;
        hasher.update(&buf[..n]);
    }
    Ok((size, hasher.finalize().iter().map(|b| format!("{b:02x}")).collect()))
}
