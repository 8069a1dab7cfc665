//! Loading a config again from copies of its files, as another run saw
//! them: `vehron verify` reruns a case package from the package's own
//! `inputs/`, and the rerun must record every input exactly as the first
//! run did (its path, how it was found, the warnings that lookup gave),
//! or its summary.json would differ for no reason of substance.
//!
//! [`Replay`] is a [`FileSource`] that answers the loader's references in
//! the order the first run resolved them (the loader's order is fixed for
//! the same YAML bytes), each with the bytes of its copy and the identity
//! the first run recorded. A reference of another kind than the recorded
//! one, or one too many, is an error: the YAML is not the one recorded.

use crate::bounded::{read_bounded, InputKind};
use crate::files::{FileError, FileSource, Lookup, Resolved};
use std::cell::Cell;
use std::path::{Path, PathBuf};

/// One referenced file as the first run recorded it, and where its copy is.
#[derive(Debug, Clone, PartialEq)]
pub struct Recorded {
    /// The input's role (`drive_cycle`, `battery_model`, `param_table`, ...).
    pub role: String,
    /// How the first run showed it (`packaged:x.csv`, `study/cycles/x.csv`).
    pub display: String,
    /// How the first run recorded it in summary.json.
    pub path: String,
    pub lookup: Lookup,
    /// The copy to read instead.
    pub copy: PathBuf,
}

/// Answers one config file's references from recorded copies.
pub struct Replay {
    /// The recorded path of the config file itself (`FileSource::record`).
    pub named_path: String,
    /// Its references, in the order they were resolved.
    pub references: Vec<Recorded>,
    next: Cell<usize>,
}

impl Replay {
    pub fn new(named_path: impl Into<String>, references: Vec<Recorded>) -> Self {
        Self { named_path: named_path.into(), references, next: Cell::new(0) }
    }

    /// References recorded but never asked for (the YAML read fewer files).
    pub fn unused(&self) -> &[Recorded] {
        &self.references[self.next.get().min(self.references.len())..]
    }
}

/// Whether a reference of loader `kind` may have been recorded as `role`.
fn kind_fits(kind: &str, role: &str) -> bool {
    match kind {
        "wasm" => role.ends_with("_model"),
        "param_table" => role == "param_table" || role == "dc_curve",
        other => other == role,
    }
}

impl FileSource for Replay {
    fn read(&self, base_dir: &Path, rel: &str, kind: &str) -> Result<(String, Vec<u8>), String> {
        self.resolve(base_dir, rel, kind).map(|r| (r.display, r.bytes)).map_err(|e| e.message)
    }

    fn resolve(&self, _base_dir: &Path, rel: &str, kind: &str) -> Result<Resolved, FileError> {
        let at = self.next.get();
        self.next.set(at + 1);
        let Some(r) = self.references.get(at).filter(|r| kind_fits(kind, &r.role)) else {
            let recorded = self.references.get(at).map_or_else(|| "no further file".to_string(), |r| format!("a {} ({})", r.role, r.display));
            return Err(FileError {
                message: format!("reference {} (`{rel}`, a {kind}) does not match the record: the package lists {recorded} there", at + 1),
                hint: Some("the config copy and the package's record disagree; the package was edited or written by another program version".into()),
            });
        };
        let bytes = read_bounded(&r.copy, InputKind::from_source_kind(kind)).map_err(|e| FileError { message: format!("{}: {}", r.copy.display(), e.message), hint: e.hint })?;
        Ok(Resolved { display: r.display.clone(), path: r.path.clone(), bytes, lookup: r.lookup })
    }

    fn record(&self, _named: &Path) -> String {
        self.named_path.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn references_are_answered_in_order_with_their_recorded_identity() {
        let d = std::env::temp_dir().join(format!("vehron-replay-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        std::fs::write(d.join("c.csv"), "time_s,speed_kmh\n0,0\n1,1\n").unwrap();
        let rec = Recorded { role: "drive_cycle".into(), display: "packaged:c.csv".into(), path: "packaged:c.csv".into(), lookup: Lookup::Packaged, copy: d.join("c.csv") };
        let replay = Replay::new("testcases/t.yaml", vec![rec]);
        assert_eq!(replay.record(Path::new("anything.yaml")), "testcases/t.yaml");
        assert!(replay.resolve(&d, "c.csv", "wasm").unwrap_err().message.contains("does not match the record"));
        let replay = Replay::new("t.yaml", replay.references.clone());
        let r = replay.resolve(Path::new("/nowhere"), "../drive_cycles/c.csv", "drive_cycle").unwrap();
        assert_eq!((r.display.as_str(), r.path.as_str(), r.lookup), ("packaged:c.csv", "packaged:c.csv", Lookup::Packaged));
        assert!(r.bytes.starts_with(b"time_s"));
        assert!(replay.unused().is_empty());
        assert!(replay.resolve(&d, "c.csv", "drive_cycle").unwrap_err().message.contains("no further file"));
        let _ = std::fs::remove_dir_all(&d);
    }
}
