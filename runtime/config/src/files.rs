//! Where referenced files come from. A config names drive cycles, motor
//! maps and `.wasm` models by relative path; the [`FileSource`] decides
//! what that means (the filesystem next to the YAML, then packaged data).

use std::path::{Path, PathBuf};

/// An input file as read, kept for hashing and copying into the case.
#[derive(Debug, Clone, PartialEq)]
pub struct InputFile {
    /// `vehicle`, `testcase`, `drive_cycle`, `motor_map`, `battery_model`, `hvac_model`.
    pub role: String,
    /// Path as shown to the user (or `packaged:<name>`).
    pub display: String,
    pub bytes: Vec<u8>,
}

pub trait FileSource {
    /// Reads `rel` as referenced from a file in `base_dir`. `kind` is
    /// `drive_cycle`, `motor_map` or `wasm`, for packaged fallbacks.
    fn read(&self, base_dir: &Path, rel: &str, kind: &str) -> Result<(String, Vec<u8>), String>;
}

/// Looks up a packaged file by kind and referenced path: `(name, bytes)`.
pub type PackagedLookup = dyn Fn(&str, &str) -> Option<(&'static str, &'static [u8])>;

/// Relative paths resolve against the referencing file's folder, then the
/// current folder; then the optional packaged lookup (by file name) runs.
pub struct Filesystem<'a> {
    pub packaged: Option<&'a PackagedLookup>,
}

impl FileSource for Filesystem<'_> {
    fn read(&self, base_dir: &Path, rel: &str, kind: &str) -> Result<(String, Vec<u8>), String> {
        let p = Path::new(rel);
        let mut tried: Vec<PathBuf> = Vec::new();
        let candidates: Vec<PathBuf> = if p.is_absolute() {
            vec![p.to_path_buf()]
        } else {
            let mut c = vec![base_dir.join(p), p.to_path_buf()];
            // VEHRON files point at `data/drive_cycles/x.csv` under its
            // project root; a copy that sits beside the YAML is the same file.
            if let Some(name) = p.file_name() {
                if p.parent().is_some_and(|d| !d.as_os_str().is_empty()) {
                    c.push(base_dir.join(name));
                }
            }
            // With the YAML in the current folder the first two are the
            // same path; list it once in the "looked for" message.
            c.dedup();
            c
        };
        for c in candidates {
            if c.is_file() {
                return std::fs::read(&c).map(|b| (c.display().to_string(), b)).map_err(|e| format!("cannot read {}: {e}", c.display()));
            }
            tried.push(c);
        }
        if let Some(lookup) = self.packaged {
            if let Some((name, bytes)) = lookup(kind, rel) {
                return Ok((format!("packaged:{name}"), bytes.to_vec()));
            }
        }
        let list = tried.iter().map(|t| t.display().to_string()).collect::<Vec<_>>().join(", ");
        Err(format!("file `{rel}` not found (looked for {list})"))
    }
}
