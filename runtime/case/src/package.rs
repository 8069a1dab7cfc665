//! The lifecycle of a case package folder.
//!
//! [`PendingCase::create`] claims a private folder `.NAME.partial-RUNID`
//! *before* the run, so the time series can stream straight into it;
//! [`PendingCase::finish`] writes the rest and renames it into place as
//! `NAME_001` (`_002`, ...). Dropping an unfinished `PendingCase` removes
//! the folder: a package is complete or absent.
//!
//! Abandoned folders of killed runs are swept, but only what this program
//! provably made and provably abandoned: the folder holds a marker file
//! naming the program and the folder's unique run id, and the live run
//! holds an exclusive lock on that marker for its whole life. A sweep
//! removes a folder only when the name and the marker are ours and it can
//! take the lock itself (the owner is gone). Locks, unlike process ids,
//! are shared across PID namespaces and (through the kernel's lock
//! manager) network file systems, so a run in a container sharing the
//! volume is never mistaken for a dead one. The lock is std's
//! `File::try_lock` (flock on Unix, LockFileEx on Windows): cross-platform
//! without another dependency.

use crate::{io_err, CaseError};
use std::fs::File;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Marker file inside a partial folder; held locked by the live run.
pub const PARTIAL_MARKER: &str = ".vehron-partial";
/// First line of the marker's text.
const MARKER_HEADER: &str = "vehron-rs partial case package";
const PARTIAL_INFIX: &str = ".partial-";
const CLAIM_INFIX: &str = ".claim-";

static RUN_SEQ: AtomicU64 = AtomicU64::new(0);

/// A run id unique across processes, hosts and time: wall-clock
/// nanoseconds, the pid and a per-process counter.
fn new_run_id() -> String {
    let now = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap_or_default();
    let seq = RUN_SEQ.fetch_add(1, Ordering::Relaxed);
    format!("{:x}{:08x}-{}-{seq}", now.as_secs(), now.subsec_nanos(), std::process::id())
}

fn marker_text(run_id: &str) -> String {
    format!("{MARKER_HEADER}\nprogram: vehron {}\nrun: {run_id}\n", env!("CARGO_PKG_VERSION"))
}

/// The run id a marker's text names, if it is one of ours.
fn marker_run_id(text: &str) -> Option<&str> {
    let mut lines = text.lines();
    if lines.next() != Some(MARKER_HEADER) || !lines.next().is_some_and(|l| l.starts_with("program: vehron ")) {
        return None;
    }
    lines.next()?.strip_prefix("run: ")
}

/// Removes the partial folders in `parent` whose owner is provably gone
/// (see the module documentation). Anything else is left alone.
pub fn sweep_abandoned(parent: &Path) {
    let Ok(entries) = std::fs::read_dir(parent) else { return };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some((_, run_id)) = name.strip_prefix('.').and_then(|n| n.rsplit_once(PARTIAL_INFIX)) else { continue };
        // a real folder, not a link to one somewhere else
        if !std::fs::symlink_metadata(e.path()).is_ok_and(|m| m.is_dir()) {
            continue;
        }
        let marker = e.path().join(PARTIAL_MARKER);
        if !std::fs::symlink_metadata(&marker).is_ok_and(|m| m.is_file()) {
            continue;
        }
        let Ok(mut f) = File::open(&marker) else { continue };
        let mut text = String::new();
        if Read::by_ref(&mut f).take(4096).read_to_string(&mut text).is_err() || marker_run_id(&text) != Some(run_id) {
            continue;
        }
        // Held by a live run anywhere: not ours to touch.
        if f.try_lock().is_ok() {
            let _ = std::fs::remove_dir_all(e.path());
        }
    }
}

/// A claimed, locked, private package folder being filled.
pub struct PendingCase {
    parent: PathBuf,
    name: String,
    root: PathBuf,
    /// The locked marker; the lock lives as long as this handle.
    marker: File,
    /// Files written so far: path relative to the root, size, sha256.
    pub(crate) files: Vec<(String, u64, String)>,
    finished: bool,
}

impl PendingCase {
    /// Sweeps abandoned folders in `parent`, then claims a new private
    /// folder for a package called `name`. `parent` must exist.
    pub fn create(parent: &Path, name: &str) -> Result<Self, CaseError> {
        sweep_abandoned(parent);
        let run_id = new_run_id();
        // Claimed under a name no sweep looks at, locked, then renamed:
        // a partial folder is never visible with an unlocked marker.
        let claim = parent.join(format!(".{name}{CLAIM_INFIX}{run_id}"));
        std::fs::create_dir(&claim).map_err(|e| io_err(&claim, "create", e))?;
        let marker = match lock_marker(&claim, &run_id) {
            Ok(f) => f,
            Err(e) => {
                let _ = std::fs::remove_dir_all(&claim);
                return Err(e);
            }
        };
        let root = parent.join(format!(".{name}{PARTIAL_INFIX}{run_id}"));
        if let Err(e) = std::fs::rename(&claim, &root) {
            let _ = std::fs::remove_dir_all(&claim);
            return Err(io_err(&root, "create", e));
        }
        Ok(Self { parent: parent.to_path_buf(), name: name.to_string(), root, marker, files: Vec::new(), finished: false })
    }

    /// The private folder being filled.
    pub fn root(&self) -> &Path {
        &self.root
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    /// Writes one file at `rel` (one folder level is created when
    /// missing, inside the package only: a vanished package is an error,
    /// never recreated).
    pub fn write(&mut self, rel: &str, bytes: &[u8]) -> Result<(), CaseError> {
        let (mut f, path) = self.create_file(rel)?;
        f.write_all(bytes).map_err(|e| self.fail(&path, "write", e))?;
        self.files.push((rel.to_string(), bytes.len() as u64, crate::summary::sha256_hex(bytes)));
        Ok(())
    }

    /// Creates `rel` for someone else to fill (the streamed time series).
    pub(crate) fn create_file(&self, rel: &str) -> Result<(File, PathBuf), CaseError> {
        let path = self.root.join(rel);
        self.ensure_parent(&path)?;
        let f = File::create_new(&path).map_err(|e| self.fail(&path, "create", e))?;
        Ok((f, path))
    }

    /// Creates the sub-folder `rel` (one level, inside the package).
    pub(crate) fn create_dir(&self, rel: &str) -> Result<PathBuf, CaseError> {
        let dir = self.root.join(rel);
        match std::fs::create_dir(&dir) {
            Ok(()) => Ok(dir),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && dir.is_dir() => Ok(dir),
            Err(e) => Err(self.fail(&dir, "create", e)),
        }
    }

    fn ensure_parent(&self, path: &Path) -> Result<(), CaseError> {
        match path.parent() {
            Some(dir) if dir != self.root && !dir.is_dir() => std::fs::create_dir(dir).map_err(|e| self.fail(dir, "create", e)),
            _ => Ok(()),
        }
    }

    /// The error of a failed write, saying so when the cause is that the
    /// package folder itself is gone.
    fn fail(&self, path: &Path, action: &'static str, e: std::io::Error) -> CaseError {
        if !self.root.is_dir() {
            return self.vanished();
        }
        io_err(path, action, e)
    }

    fn vanished(&self) -> CaseError {
        CaseError { path: self.root.clone(), action: "finish", reason: "the partial package folder was removed or replaced while the run was writing it; nothing was published".into() }
    }

    /// Records a file written by someone else (PNG from plotters).
    pub(crate) fn record(&mut self, rel: &str) -> Result<(), CaseError> {
        let path = self.root.join(rel);
        let bytes = std::fs::read(&path).map_err(|e| io_err(&path, "read back", e))?;
        self.files.push((rel.to_string(), bytes.len() as u64, crate::summary::sha256_hex(&bytes)));
        Ok(())
    }

    /// Records a file whose size and hash were computed while writing it.
    pub(crate) fn record_known(&mut self, rel: &str, size: u64, sha256: String) {
        self.files.push((rel.to_string(), size, sha256));
    }

    /// Renames the filled folder into place under the first free
    /// `NAME_NNN` and returns it. Fails, leaving nothing visible, when the
    /// folder was removed or replaced while it was being written.
    pub(crate) fn publish(mut self) -> Result<PathBuf, CaseError> {
        self.check_still_ours()?;
        let mut n = 1u32;
        let final_dir = loop {
            let p = self.parent.join(format!("{}_{n:03}", self.name));
            match std::fs::create_dir(&p) {
                Ok(()) => break p,
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => n += 1,
                Err(e) => return Err(io_err(&p, "create", e)),
            }
            if n > 99_999 {
                return Err(CaseError { path: self.parent.clone(), action: "name a case in", reason: "too many cases with this name".into() });
            }
        };
        // Move the finished folder onto the empty claimed one; platforms
        // that cannot rename onto an empty folder: free the claim, retry.
        if std::fs::rename(&self.root, &final_dir).is_err() {
            let _ = std::fs::remove_dir(&final_dir);
            std::fs::rename(&self.root, &final_dir).map_err(|e| io_err(&final_dir, "rename the finished case to", e))?;
        }
        self.finished = true;
        // The marker has done its job; the lock goes with the handle.
        let _ = std::fs::remove_file(final_dir.join(PARTIAL_MARKER));
        Ok(final_dir)
    }

    /// The marker in the folder is still the file this run holds locked.
    fn check_still_ours(&self) -> Result<(), CaseError> {
        let gone = || self.vanished();
        let on_disk = std::fs::symlink_metadata(self.root.join(PARTIAL_MARKER)).map_err(|_| gone())?;
        let held = self.marker.metadata().map_err(|_| gone())?;
        if !same_file(&on_disk, &held) {
            return Err(gone());
        }
        Ok(())
    }
}

impl Drop for PendingCase {
    fn drop(&mut self) {
        if !self.finished {
            // Only while our marker is still there: never delete a folder
            // someone else put under our name.
            if self.check_still_ours().is_ok() {
                let _ = std::fs::remove_dir_all(&self.root);
            }
        }
    }
}

fn lock_marker(dir: &Path, run_id: &str) -> Result<File, CaseError> {
    let path = dir.join(PARTIAL_MARKER);
    let mut f = File::options().read(true).write(true).create_new(true).open(&path).map_err(|e| io_err(&path, "create", e))?;
    match f.try_lock() {
        Ok(()) => {}
        Err(std::fs::TryLockError::WouldBlock) => return Err(CaseError { path, action: "lock", reason: "another process holds the lock of a brand-new file".into() }),
        // A file system without locks: the run goes on unlocked. A sweep
        // cannot take the lock there either, so it never removes the
        // folder (debris of a killed run stays; a live run is safe).
        Err(std::fs::TryLockError::Error(_)) => {}
    }
    f.write_all(marker_text(run_id).as_bytes()).map_err(|e| io_err(&path, "write", e))?;
    Ok(f)
}

#[cfg(unix)]
fn same_file(a: &std::fs::Metadata, b: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt;
    a.dev() == b.dev() && a.ino() == b.ino()
}

#[cfg(not(unix))]
fn same_file(a: &std::fs::Metadata, b: &std::fs::Metadata) -> bool {
    a.is_file() && a.len() == b.len()
}

/// The case package (finished, or partial) that `dir` lies in, if any:
/// an ancestor (or `dir` itself) holding our partial marker, or a
/// `manifest.json` of ours. Writing a package there would nest files the
/// outer manifest does not cover.
pub fn enclosing_package(dir: &Path) -> Option<PathBuf> {
    let abs = std::path::absolute(dir).ok()?;
    // Resolve links on the part that exists, so `..` and links are honest.
    let mut existing = abs.as_path();
    while !existing.exists() {
        existing = existing.parent()?;
    }
    let real = std::fs::canonicalize(existing).ok()?;
    real.ancestors().find(|a| is_package(a)).map(Path::to_path_buf)
}

fn is_package(dir: &Path) -> bool {
    if dir.join(PARTIAL_MARKER).is_file() {
        return true;
    }
    let manifest = dir.join("manifest.json");
    let Ok(meta) = std::fs::metadata(&manifest) else { return false };
    if !meta.is_file() || meta.len() > 16 << 20 {
        return false;
    }
    let Ok(bytes) = std::fs::read(&manifest) else { return false };
    let Ok(v) = serde_json::from_slice::<serde_json::Value>(&bytes) else { return false };
    v.get("case").is_some_and(|c| c.is_string()) && v.get("program_version").is_some() && v.get("files").is_some_and(|f| f.is_array())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn marker_names_its_run() {
        let id = new_run_id();
        assert_eq!(marker_run_id(&marker_text(&id)), Some(id.as_str()));
        assert_eq!(marker_run_id("something else\nrun: x\n"), None);
        assert_ne!(new_run_id(), new_run_id());
    }

    #[test]
    fn a_live_claim_survives_a_sweep_and_a_dead_one_does_not() {
        let tmp = tempfile::tempdir().unwrap();
        let live = PendingCase::create(tmp.path(), "case_x").unwrap();
        // The sweep opens its own handle, a different open file
        // description, so flock treats it like another process's.
        sweep_abandoned(tmp.path());
        assert!(live.root().join(PARTIAL_MARKER).is_file(), "a live run's folder was swept");
        // An abandoned folder of ours: right name and marker, no lock.
        let dead = tmp.path().join(".case_y.partial-abc");
        std::fs::create_dir(&dead).unwrap();
        std::fs::write(dead.join(PARTIAL_MARKER), marker_text("abc")).unwrap();
        // Ours by name, but the marker names another run: not ours.
        let odd = tmp.path().join(".case_w.partial-abc");
        std::fs::create_dir(&odd).unwrap();
        std::fs::write(odd.join(PARTIAL_MARKER), marker_text("xyz")).unwrap();
        let foreign = tmp.path().join(".thesis.partial-4000000");
        std::fs::create_dir(&foreign).unwrap();
        sweep_abandoned(tmp.path());
        assert!(!dead.exists(), "an abandoned folder of ours stays");
        assert!(odd.exists() && foreign.exists(), "a folder we never made was removed");
        assert!(live.root().join(PARTIAL_MARKER).is_file(), "a locked folder was removed");
    }

    #[test]
    fn a_vanished_folder_is_not_recreated() {
        let tmp = tempfile::tempdir().unwrap();
        let mut p = PendingCase::create(tmp.path(), "case_z").unwrap();
        p.write("a.txt", b"a").unwrap();
        std::fs::remove_dir_all(p.root()).unwrap();
        assert!(p.write("inputs/b.txt", b"b").is_err());
        assert!(p.publish().is_err());
        assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 0, "nothing is left or recreated");
    }
}
