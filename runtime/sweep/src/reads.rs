//! Files the base configs reference (drive cycles, motor maps, `.wasm`),
//! read once per sweep, not once per case.
//!
//! While a sweep is validated, [`Recording`] answers the loader through
//! the caller's [`FileSource`] and keeps each answer. Every case is
//! loaded during validation and the loader asks for the same files for
//! the same YAML, so afterwards the answers are complete: [`Frozen`]
//! gives them to [`prepare`](crate::CaseSource::prepare) from any
//! thread, with no file system and no lock.

use std::cell::RefCell;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use vehron_config::{FileError, FileSource, Resolved};

/// `(referencing folder, path as written, kind)`.
type Key = (PathBuf, String, String);

#[derive(Debug, Default)]
pub struct Reads {
    answers: HashMap<Key, Result<Resolved, FileError>>,
    /// Keys in the order first asked, so inputs list in a fixed order.
    order: Vec<Key>,
    /// How each base file is recorded, by its display path.
    records: HashMap<String, String>,
}

impl Reads {
    pub fn note_record(&mut self, display: &str, recorded: &str) {
        self.records.insert(display.to_string(), recorded.to_string());
    }

    /// The files read, as `(kind, resolved)`, in the order first asked.
    pub fn files(&self) -> impl Iterator<Item = (&str, &Resolved)> {
        self.order.iter().filter_map(|k| self.answers[k].as_ref().ok().map(|r| (k.2.as_str(), r)))
    }

    fn answer(&self, key: &Key) -> Option<Result<Resolved, FileError>> {
        self.answers.get(key).cloned()
    }

    fn record(&self, named: &Path) -> Option<String> {
        self.records.get(&named.display().to_string()).cloned()
    }
}

fn key(base_dir: &Path, rel: &str, kind: &str) -> Key {
    (base_dir.to_path_buf(), rel.to_string(), kind.to_string())
}

/// Reads through `inner` once per reference and keeps the answers.
pub struct Recording<'a> {
    inner: &'a dyn FileSource,
    reads: RefCell<Reads>,
}

impl<'a> Recording<'a> {
    pub fn new(inner: &'a dyn FileSource, reads: Reads) -> Self {
        Self { inner, reads: RefCell::new(reads) }
    }

    pub fn into_reads(self) -> Reads {
        self.reads.into_inner()
    }
}

impl FileSource for Recording<'_> {
    fn read(&self, base_dir: &Path, rel: &str, kind: &str) -> Result<(String, Vec<u8>), String> {
        self.resolve(base_dir, rel, kind).map(|r| (r.display, r.bytes)).map_err(|e| e.message)
    }

    fn resolve(&self, base_dir: &Path, rel: &str, kind: &str) -> Result<Resolved, FileError> {
        let k = key(base_dir, rel, kind);
        if let Some(answer) = self.reads.borrow().answer(&k) {
            return answer;
        }
        let answer = self.inner.resolve(base_dir, rel, kind);
        let mut reads = self.reads.borrow_mut();
        reads.answers.insert(k.clone(), answer.clone());
        reads.order.push(k);
        answer
    }

    fn record(&self, named: &Path) -> String {
        self.reads.borrow().record(named).unwrap_or_else(|| self.inner.record(named))
    }
}

/// The answers of a finished validation, shared by every thread.
#[derive(Debug, Default)]
pub struct Frozen(pub Reads);

impl FileSource for Frozen {
    fn read(&self, base_dir: &Path, rel: &str, kind: &str) -> Result<(String, Vec<u8>), String> {
        self.resolve(base_dir, rel, kind).map(|r| (r.display, r.bytes)).map_err(|e| e.message)
    }

    fn resolve(&self, base_dir: &Path, rel: &str, kind: &str) -> Result<Resolved, FileError> {
        self.0.answer(&key(base_dir, rel, kind)).unwrap_or_else(|| {
            Err(FileError { message: format!("`{rel}` was not read when the sweep was validated"), hint: Some("this is a bug in vehron: every case is loaded during validation".into()) })
        })
    }

    fn record(&self, named: &Path) -> String {
        self.0.record(named).unwrap_or_else(|| named.display().to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    /// Counts the reads that reach the file system.
    struct Counting(Cell<u32>);

    impl FileSource for Counting {
        fn read(&self, _: &Path, rel: &str, _: &str) -> Result<(String, Vec<u8>), String> {
            self.0.set(self.0.get() + 1);
            if rel == "missing.csv" {
                return Err("file `missing.csv` not found".into());
            }
            Ok((format!("dir/{rel}"), rel.as_bytes().to_vec()))
        }
    }

    #[test]
    fn each_reference_reaches_the_file_system_once_and_is_answered_after() {
        let inner = Counting(Cell::new(0));
        let rec = Recording::new(&inner, Reads::default());
        for _ in 0..3 {
            assert_eq!(rec.resolve(Path::new("d"), "a.csv", "drive_cycle").unwrap().bytes, b"a.csv");
            assert!(rec.resolve(Path::new("d"), "missing.csv", "drive_cycle").is_err());
        }
        assert_eq!(inner.0.get(), 2);
        let frozen = Frozen(rec.into_reads());
        assert_eq!(frozen.resolve(Path::new("d"), "a.csv", "drive_cycle").unwrap().display, "dir/a.csv");
        assert!(frozen.resolve(Path::new("d"), "b.csv", "drive_cycle").unwrap_err().message.contains("not read when the sweep was validated"));
        assert_eq!(frozen.0.files().map(|(k, r)| (k, r.display.as_str())).collect::<Vec<_>>(), [("drive_cycle", "dir/a.csv")]);
    }
}
