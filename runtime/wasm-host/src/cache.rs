//! The compiled-code cache: `$XDG_CACHE_HOME/vehron/wasm/*.cwasm`.
//!
//! An entry is native code the host will run, so nothing in it is taken on
//! trust:
//! * the directory is created owner-only (0700); one that is group- or
//!   world-writable, or owned by someone else, is refused and the host runs
//!   without a cache ([`crate::Host::cache_refusal`] says why);
//! * an entry starts with a header binding it to the component's sha256,
//!   the wasmtime version and the engine settings, plus the length and
//!   sha256 of the compiled bytes; all are checked before `deserialize`,
//!   so an entry copied over another, truncated or edited is discarded;
//! * entries are opened without following symlinks and must be regular
//!   files owned by the current user; new ones are written to a temp file
//!   created exclusively (`create_new`, no symlink follow) and renamed;
//! * only components that loaded are cached; the cache is capped at
//!   [`MAX_CACHE_BYTES`], oldest entries evicted first;
//! * an entry is read, hashed and deserialised once per process: the
//!   checked `Component` is kept in memory for later loads of the same
//!   component, which therefore never re-read (or re-trust) the file.

use std::fs::{File, OpenOptions};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

use sha2::{Digest, Sha256};
use wasmtime::component::Component;
use wasmtime::Engine;

use crate::{hex, sha256_hex, WASMTIME_VERSION};

/// Total size of the `.cwasm` entries kept: 256 MiB (a compiled shipped
/// model is 0.3 to 3 MiB).
pub const MAX_CACHE_BYTES: u64 = 256 << 20;
/// First line of every entry.
const MAGIC: &str = "vehron-cwasm 1";
const ENTRY_EXT: &str = "cwasm";
const TEMP_PREFIX: &str = ".tmp-";

static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// An opened, checked cache directory.
pub(crate) struct CodeCache {
    dir: PathBuf,
    settings_hash: String,
    /// Components this process took from (or wrote to) the cache, by the
    /// component's sha256: later loads reuse the checked code.
    checked: Mutex<Vec<(String, Component)>>,
}

impl std::fmt::Debug for CodeCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CodeCache").field("dir", &self.dir).finish_non_exhaustive()
    }
}

/// What `vehron cache info` prints.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CacheInfo {
    pub dir: PathBuf,
    pub entries: usize,
    pub bytes: u64,
    pub cap_bytes: u64,
}

impl CodeCache {
    /// Creates `dir` owner-only if missing, then checks it is ours.
    pub fn open(dir: &Path, settings_hash: &str) -> Result<CodeCache, String> {
        create_private_dir(dir).map_err(|e| format!("cannot create the compiled-code cache {}: {e}", dir.display()))?;
        check_private_dir(dir)?;
        Ok(CodeCache { dir: dir.to_path_buf(), settings_hash: settings_hash.to_string(), checked: Mutex::new(Vec::new()) })
    }

    fn entry_path(&self, sha: &str) -> PathBuf {
        let mut h = Sha256::new();
        h.update(sha.as_bytes());
        h.update(b"|wasmtime ");
        h.update(WASMTIME_VERSION.as_bytes());
        h.update(b"|");
        h.update(self.settings_hash.as_bytes());
        self.dir.join(format!("{}.{ENTRY_EXT}", &hex(&h.finalize())[..40]))
    }

    fn header(&self, sha: &str, payload: &[u8]) -> String {
        format!("{MAGIC}\ncomponent {sha}\nwasmtime {WASMTIME_VERSION}\nengine {}\ncode {} {}\n", self.settings_hash, payload.len(), sha256_hex(payload))
    }

    /// The cached code of component `sha`: already checked by this
    /// process, or from an entry that exists and checks out (a bad entry
    /// is removed).
    pub fn load(&self, engine: &Engine, sha: &str) -> Option<Component> {
        if let Some(c) = self.checked.lock().ok().and_then(|v| v.iter().find(|(s, _)| s == sha).map(|(_, c)| c.clone())) {
            return Some(c);
        }
        let component = self.load_entry(engine, sha)?;
        self.remember(sha, &component);
        Some(component)
    }

    fn remember(&self, sha: &str, component: &Component) {
        if let Ok(mut v) = self.checked.lock() {
            if !v.iter().any(|(s, _)| s == sha) {
                v.push((sha.to_string(), component.clone()));
            }
        }
    }

    fn load_entry(&self, engine: &Engine, sha: &str) -> Option<Component> {
        let path = self.entry_path(sha);
        let bytes = read_entry(&path)?;
        let payload = self.verified_payload(&bytes, sha);
        let component = payload.and_then(|p| {
            // SAFETY: the bytes are `Component::serialize` output of this
            // wasmtime with these engine settings for exactly this
            // component: the header binding all three and the hash of the
            // bytes were checked above, in a directory only we can write.
            // wasmtime re-checks its own header too.
            unsafe { Component::deserialize(engine, p) }.ok()
        });
        if component.is_none() {
            let _ = std::fs::remove_file(&path);
        }
        component
    }

    fn verified_payload<'a>(&self, bytes: &'a [u8], sha: &str) -> Option<&'a [u8]> {
        // The header is five lines; find where it ends.
        let mut end = 0;
        for _ in 0..5 {
            end += bytes.get(end..)?.iter().position(|b| *b == b'\n')? + 1;
        }
        let payload = &bytes[end..];
        (bytes[..end] == *self.header(sha, payload).as_bytes()).then_some(payload)
    }

    /// Writes the compiled code of an accepted component; false when it
    /// could not be written.
    pub fn store(&self, component: &Component, sha: &str) -> bool {
        let Ok(payload) = component.serialize() else { return false };
        let header = self.header(sha, &payload);
        if self.write_entry(&self.entry_path(sha), header.as_bytes(), &payload).is_err() {
            return false;
        }
        self.remember(sha, component);
        evict_to(&self.dir, MAX_CACHE_BYTES);
        true
    }

    fn write_entry(&self, path: &Path, header: &[u8], payload: &[u8]) -> std::io::Result<()> {
        let (tmp, mut file) = create_temp(&self.dir)?;
        let written = file.write_all(header).and_then(|_| file.write_all(payload)).and_then(|_| file.sync_all());
        let renamed = written.and_then(|_| std::fs::rename(&tmp, path));
        if renamed.is_err() {
            let _ = std::fs::remove_file(&tmp);
        }
        renamed
    }
}

/// A new temp file in `dir`, created exclusively; never an existing file
/// or a planted symlink.
fn create_temp(dir: &Path) -> std::io::Result<(PathBuf, File)> {
    let mut last = None;
    for _ in 0..16 {
        let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
        let tmp = dir.join(format!("{TEMP_PREFIX}{}-{n}", std::process::id()));
        let mut opts = OpenOptions::new();
        opts.write(true).create_new(true);
        no_follow(&mut opts, 0o600);
        match opts.open(&tmp) {
            Ok(f) => return Ok((tmp, f)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => last = Some(e),
            Err(e) => return Err(e),
        }
    }
    Err(last.unwrap_or_else(|| std::io::Error::other("no free temp name")))
}

/// Reads an entry: not through a symlink, a regular file of ours, not
/// larger than the whole cache may be.
fn read_entry(path: &Path) -> Option<Vec<u8>> {
    let mut opts = OpenOptions::new();
    opts.read(true);
    no_follow(&mut opts, 0o600);
    let file = opts.open(path).ok()?;
    let meta = file.metadata().ok()?;
    if !meta.is_file() || !owned_by_me(&meta) || meta.len() > MAX_CACHE_BYTES {
        let _ = std::fs::remove_file(path);
        return None;
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(MAX_CACHE_BYTES).read_to_end(&mut bytes).ok()?;
    Some(bytes)
}

/// The `.cwasm` entries of `dir`, oldest first (then by name).
fn entries(dir: &Path) -> Vec<(PathBuf, u64, std::time::SystemTime)> {
    let Ok(rd) = std::fs::read_dir(dir) else { return Vec::new() };
    let mut v: Vec<_> = rd
        .flatten()
        .filter(|e| e.path().extension().is_some_and(|x| x == ENTRY_EXT))
        .filter_map(|e| {
            let m = e.metadata().ok()?;
            Some((e.path(), m.len(), m.modified().unwrap_or(std::time::UNIX_EPOCH)))
        })
        .collect();
    v.sort_by(|a, b| a.2.cmp(&b.2).then_with(|| a.0.cmp(&b.0)));
    v
}

/// Removes the oldest entries until the rest fit in `cap` bytes.
fn evict_to(dir: &Path, cap: u64) {
    let list = entries(dir);
    let mut total: u64 = list.iter().map(|e| e.1).sum();
    for (path, len, _) in list {
        if total <= cap {
            break;
        }
        if std::fs::remove_file(&path).is_ok() {
            total -= len;
        }
    }
}

/// Entries and space used in `dir` (a missing folder is an empty cache).
pub fn cache_info(dir: &Path) -> CacheInfo {
    let list = entries(dir);
    CacheInfo { dir: dir.to_path_buf(), entries: list.len(), bytes: list.iter().map(|e| e.1).sum(), cap_bytes: MAX_CACHE_BYTES }
}

/// Deletes every entry and leftover temp file in `dir` (nothing else);
/// returns how many files and bytes went.
pub fn clear_cache(dir: &Path) -> std::io::Result<(usize, u64)> {
    let rd = match std::fs::read_dir(dir) {
        Ok(rd) => rd,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok((0, 0)),
        Err(e) => return Err(e),
    };
    let (mut n, mut bytes) = (0, 0);
    for e in rd.flatten() {
        let name = e.file_name();
        let name = name.to_string_lossy();
        let ours = name.ends_with(&format!(".{ENTRY_EXT}")) || name.starts_with(TEMP_PREFIX);
        let Ok(meta) = std::fs::symlink_metadata(e.path()) else { continue };
        if ours && !meta.is_dir() {
            std::fs::remove_file(e.path())?;
            n += 1;
            bytes += meta.len();
        }
    }
    Ok((n, bytes))
}

#[cfg(unix)]
fn create_private_dir(dir: &Path) -> std::io::Result<()> {
    use std::os::unix::fs::DirBuilderExt;
    std::fs::DirBuilder::new().recursive(true).mode(0o700).create(dir)
}

#[cfg(not(unix))]
fn create_private_dir(dir: &Path) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)
}

#[cfg(unix)]
fn check_private_dir(dir: &Path) -> Result<(), String> {
    use std::os::unix::fs::PermissionsExt;
    let meta = std::fs::metadata(dir).map_err(|e| format!("cannot use the compiled-code cache {}: {e}", dir.display()))?;
    if !meta.is_dir() {
        return Err(format!("the compiled-code cache {} is not a folder", dir.display()));
    }
    if !owned_by_me(&meta) {
        return Err(format!("the compiled-code cache {} belongs to another user", dir.display()));
    }
    let mode = meta.permissions().mode();
    if mode & 0o022 != 0 {
        return Err(format!("the compiled-code cache {} is writable by others (mode {:o}); `chmod 700` it or remove it", dir.display(), mode & 0o777));
    }
    Ok(())
}

#[cfg(not(unix))]
fn check_private_dir(dir: &Path) -> Result<(), String> {
    Err(format!("the compiled-code cache {} cannot be checked for ownership on this platform", dir.display()))
}

#[cfg(unix)]
fn owned_by_me(meta: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt;
    // SAFETY: geteuid has no preconditions and cannot fail.
    meta.uid() == unsafe { libc::geteuid() }
}

#[cfg(not(unix))]
fn owned_by_me(_: &std::fs::Metadata) -> bool {
    false
}

#[cfg(unix)]
fn no_follow(opts: &mut OpenOptions, mode: u32) {
    use std::os::unix::fs::OpenOptionsExt;
    opts.custom_flags(libc::O_NOFOLLOW).mode(mode);
}

#[cfg(not(unix))]
fn no_follow(_: &mut OpenOptions, _: u32) {}

#[cfg(all(test, unix))]
mod tests {
    use super::*;
    use std::os::unix::fs::PermissionsExt;

    fn engine_and_component() -> (Engine, Component) {
        let engine = Engine::default();
        let bytes = wat::parse_str("(component)").unwrap();
        let c = Component::from_binary(&engine, &bytes).unwrap();
        (engine, c)
    }

    fn open(dir: &Path) -> CodeCache {
        CodeCache::open(&dir.join("wasm"), "settings").unwrap()
    }

    #[test]
    fn new_folders_are_private_and_shared_ones_refused() {
        let t = tempfile::tempdir().unwrap();
        let c = open(t.path());
        assert_eq!(std::fs::metadata(&c.dir).unwrap().permissions().mode() & 0o777, 0o700);
        std::fs::set_permissions(&c.dir, std::fs::Permissions::from_mode(0o770)).unwrap();
        let e = CodeCache::open(&c.dir, "settings").unwrap_err();
        assert!(e.contains("is writable by others (mode 770)"), "{e}");
    }

    #[test]
    fn an_entry_copied_over_another_is_dropped() {
        let t = tempfile::tempdir().unwrap();
        let (engine, component) = engine_and_component();
        let c = open(t.path());
        assert!(c.store(&component, "aaaa"));
        assert!(c.load(&engine, "aaaa").is_some());
        std::fs::copy(c.entry_path("aaaa"), c.entry_path("bbbb")).unwrap();
        let c = open(t.path());
        assert!(c.load(&engine, "bbbb").is_none());
        assert!(!c.entry_path("bbbb").exists(), "the bad entry is removed");
        // Same component, other engine settings: not this host's code.
        let other = CodeCache { dir: c.dir.clone(), settings_hash: "other".into(), checked: Mutex::new(Vec::new()) };
        std::fs::copy(c.entry_path("aaaa"), other.entry_path("aaaa")).unwrap();
        assert!(other.load(&engine, "aaaa").is_none());
    }

    #[test]
    fn an_edited_payload_is_dropped() {
        let t = tempfile::tempdir().unwrap();
        let (engine, component) = engine_and_component();
        let c = open(t.path());
        assert!(c.store(&component, "aaaa"));
        let p = c.entry_path("aaaa");
        let mut bytes = std::fs::read(&p).unwrap();
        *bytes.last_mut().unwrap() ^= 1;
        std::fs::write(&p, bytes).unwrap();
        // This process keeps the code it checked; a new one checks the file.
        assert!(c.load(&engine, "aaaa").is_some());
        assert!(open(t.path()).load(&engine, "aaaa").is_none());
    }

    #[test]
    fn temp_files_never_follow_a_planted_symlink() {
        let t = tempfile::tempdir().unwrap();
        let (_, component) = engine_and_component();
        let c = open(t.path());
        let victim = t.path().join("victim");
        std::fs::write(&victim, "precious").unwrap();
        // Plant links on every temp name the next writes could pick.
        let next = TEMP_COUNTER.load(Ordering::Relaxed);
        for n in next..next + 64 {
            std::os::unix::fs::symlink(&victim, c.dir.join(format!("{TEMP_PREFIX}{}-{n}", std::process::id()))).unwrap();
        }
        let _ = c.store(&component, "aaaa");
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
    }

    #[test]
    fn eviction_drops_the_oldest_first() {
        let t = tempfile::tempdir().unwrap();
        let c = open(t.path());
        for (i, name) in ["old", "mid", "new"].iter().enumerate() {
            let p = c.dir.join(format!("{name}.{ENTRY_EXT}"));
            std::fs::write(&p, vec![0u8; 100]).unwrap();
            let f = File::options().write(true).open(&p).unwrap();
            f.set_modified(std::time::UNIX_EPOCH + std::time::Duration::from_secs(1_000 + i as u64)).unwrap();
        }
        evict_to(&c.dir, 250);
        let left: Vec<String> = entries(&c.dir).iter().map(|e| e.0.file_stem().unwrap().to_string_lossy().into_owned()).collect();
        assert_eq!(left, ["mid", "new"]);
        assert_eq!(clear_cache(&c.dir).unwrap(), (2, 200));
        assert_eq!(cache_info(&c.dir).entries, 0);
    }
}
