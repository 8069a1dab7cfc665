//! The journal: every finished case, appended as it finishes, so a killed
//! sweep resumes where it stopped.
//!
//! `journal.jsonl` is one JSON object per line. The first line is the
//! [`Header`] (which sweep, program version, shard, columns); every other
//! line is `{"check":"<16 hex>","case":{"index":I,"cells":[...]}}`, where
//! the check is the first 64 bits of the SHA-256 of the `case` text, so
//! a line torn by a crash is recognised. Lines are in completion order;
//! the tables are written from them in case order at the end.
//!
//! Records are written and synced to disk in batches ([`SyncPolicy`]):
//! a crash loses at most the last batch, which the rerun simply runs
//! again. A torn last line is cut off on resume; a bad line anywhere else
//! means the file was edited or damaged, and is refused.

use crate::columns::Layout;
use crate::error::SweepError;
use crate::row::{self, Row};
use crate::shard::Shard;
use serde_json::{json, Value};
use sha2::{Digest, Sha256};
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

pub const JOURNAL_FILE: &str = "journal.jsonl";
/// The journal's own format (its header and record lines).
pub const JOURNAL_FORMAT: u64 = 1;

/// How often finished cases are committed to disk. Syncing per case
/// would cost a disk flush per case; a batch bounds what a crash loses.
#[derive(Clone, Copy, Debug)]
pub struct SyncPolicy {
    pub max_cases: usize,
    pub max_interval: Duration,
}

impl Default for SyncPolicy {
    /// A few hundred cases or one second, whichever comes first.
    fn default() -> Self {
        Self { max_cases: 256, max_interval: Duration::from_secs(1) }
    }
}

/// Which sweep a journal belongs to.
#[derive(Clone, Debug, PartialEq)]
pub struct Header {
    pub program_version: String,
    pub spec_sha256: String,
    pub shard: Shard,
    pub total: u64,
    pub layout: Layout,
}

impl Header {
    fn to_json(&self) -> Value {
        json!({
            "journal": "vehron-sweep",
            "format_version": JOURNAL_FORMAT,
            "program_version": self.program_version,
            "spec_sha256": self.spec_sha256,
            "shard": format!("{}/{}", self.shard.index, self.shard.count),
            "total": self.total,
            "parameters": self.layout.n_params,
            "columns": self.layout.to_json(),
        })
    }

    fn from_json(v: &Value) -> Option<Header> {
        if v.get("journal")?.as_str()? != "vehron-sweep" || v.get("format_version")?.as_u64()? != JOURNAL_FORMAT {
            return None;
        }
        let n_params = v.get("parameters")?.as_u64()? as usize;
        Some(Header {
            program_version: v.get("program_version")?.as_str()?.to_string(),
            spec_sha256: v.get("spec_sha256")?.as_str()?.to_string(),
            shard: Shard::parse(v.get("shard")?.as_str()?).ok()?,
            total: v.get("total")?.as_u64()?,
            layout: Layout::from_json(v.get("columns")?, n_params)?,
        })
    }

    /// Why a journal with header `self` cannot continue sweep `want`.
    fn mismatch(&self, want: &Header, path: &Path) -> Option<SweepError> {
        let fresh = format!("to start afresh, pass another --output or remove {}", path.display());
        if self.program_version != want.program_version {
            return Some(SweepError::input(
                format!("{} was written by vehron {}, this is vehron {}: its results cannot be mixed with this program's", path.display(), self.program_version, want.program_version),
                format!("finish it with vehron {}, or {fresh}", self.program_version),
            ));
        }
        if self.spec_sha256 != want.spec_sha256 {
            return Some(SweepError::input(
                format!("{} is the journal of another sweep (spec sha256 {}, this one {})", path.display(), short(&self.spec_sha256), short(&want.spec_sha256)),
                format!("a sweep resumes only with the same sweep file and inputs; {fresh}"),
            ));
        }
        if self.shard != want.shard || self.total != want.total || self.layout != want.layout {
            return Some(SweepError::input(
                format!(
                    "{} is the journal of shard {}/{} of {} cases, not of shard {}/{} of {}",
                    path.display(),
                    self.shard.index,
                    self.shard.count,
                    self.total,
                    want.shard.index,
                    want.shard.count,
                    want.total
                ),
                format!("resume with the same --shard; {fresh}"),
            ));
        }
        None
    }
}

fn short(hash: &str) -> &str {
    &hash[..hash.len().min(12)]
}

const CHECK_PREFIX: &[u8] = br#"{"check":""#;
const CASE_PREFIX: &[u8] = br#"","case":"#;
const CHECK_HEX: usize = 16;

fn check_of(case_json: &[u8]) -> String {
    Sha256::digest(case_json)[..CHECK_HEX / 2].iter().map(|b| format!("{b:02x}")).collect()
}

/// The `case` JSON of a record line (without its newline), if the line is whole.
fn record_body(line: &[u8]) -> Option<&[u8]> {
    let rest = line.strip_prefix(CHECK_PREFIX)?;
    let (check, rest) = (rest.get(..CHECK_HEX)?, rest.get(CHECK_HEX..)?);
    let body = rest.strip_prefix(CASE_PREFIX)?.strip_suffix(b"}")?;
    (check == check_of(body).as_bytes()).then_some(body)
}

/// Where one case's record is in the file.
#[derive(Clone, Copy, Debug)]
pub struct Entry {
    pub index: u64,
    pub ok: bool,
    offset: u64,
    len: u32,
}

/// What a journal holds, checked line by line.
pub struct Scan {
    pub header: Header,
    /// One per case, in file order.
    pub entries: Vec<Entry>,
    /// Bytes up to the end of the last whole record.
    good_len: u64,
}

/// Reads and checks a journal. A torn last line is left out of
/// `good_len`; any other bad line, or a case twice, is an error.
pub fn scan(path: &Path) -> Result<Scan, SweepError> {
    let file = File::open(path).map_err(|e| SweepError::io(path, "open", &e))?;
    let mut r = BufReader::with_capacity(1 << 16, file);
    let mut line = Vec::new();
    let damaged = |n: usize, why: &str| {
        SweepError::input(format!("{}:{n}: {why}", path.display()), format!("the journal was damaged or edited; to start afresh, remove {}", path.parent().unwrap_or(Path::new(".")).display()))
    };
    let read = |r: &mut BufReader<File>, line: &mut Vec<u8>| {
        line.clear();
        r.read_until(b'\n', line).map_err(|e| SweepError::io(path, "read", &e))
    };
    let n = read(&mut r, &mut line)?;
    let header = serde_json::from_slice(line.strip_suffix(b"\n").unwrap_or(&line)).ok().and_then(|v| Header::from_json(&v));
    let Some(header) = header.filter(|_| line.ends_with(b"\n")) else {
        return Err(damaged(1, "not a vehron sweep journal header (or of another journal format)"));
    };
    let mut offset = n as u64;
    let mut entries = Vec::new();
    let mut seen = vec![false; header.total as usize];
    for line_no in 2.. {
        let n = read(&mut r, &mut line)?;
        if n == 0 {
            break;
        }
        let whole = line.strip_suffix(b"\n").and_then(record_body);
        let Some(body) = whole else {
            // torn by a crash only if nothing follows
            if r.fill_buf().map_err(|e| SweepError::io(path, "read", &e))?.is_empty() {
                break;
            }
            return Err(damaged(line_no, "a record whose check does not match"));
        };
        let v: Value = serde_json::from_slice(body).map_err(|e| damaged(line_no, &format!("not JSON: {e}")))?;
        let row = row::from_json(&header.layout, &v).map_err(|e| damaged(line_no, &e))?;
        if row.index >= header.total || !header.shard.contains(row.index) || std::mem::replace(&mut seen[row.index as usize], true) {
            return Err(damaged(line_no, &format!("case {} is not one of this shard's or is there twice", row.index)));
        }
        entries.push(Entry { index: row.index, ok: row.ok(&header.layout), offset: offset + (CHECK_PREFIX.len() + CHECK_HEX + CASE_PREFIX.len()) as u64, len: body.len() as u32 });
        offset += n as u64;
    }
    Ok(Scan { header, entries, good_len: offset })
}

/// An open journal being appended to; holds an exclusive lock on the file.
pub struct Journal {
    path: PathBuf,
    file: File,
    buf: Vec<u8>,
    pending: usize,
    last_commit: Instant,
    policy: SyncPolicy,
}

impl Journal {
    /// Opens `dir`'s journal for `header`, creating it, or continuing one
    /// of the same sweep (after cutting a torn last line). Returns the
    /// cases it already holds.
    pub fn open(dir: &Path, header: &Header, policy: SyncPolicy) -> Result<(Journal, Vec<Entry>), SweepError> {
        let path = dir.join(JOURNAL_FILE);
        let file = OpenOptions::new().read(true).append(true).create(true).open(&path).map_err(|e| SweepError::io(&path, "open", &e))?;
        if file.try_lock().is_err() {
            return Err(SweepError::input(format!("another vehron sweep is writing {}", dir.display()), "wait for it to finish, or give this one another --output"));
        }
        let len = file.metadata().map_err(|e| SweepError::io(&path, "read", &e))?.len();
        let mut j = Journal { path: path.clone(), file, buf: Vec::new(), pending: 0, last_commit: Instant::now(), policy };
        if len == 0 {
            j.start(header)?;
            // the new file's name, durable too
            File::open(dir).and_then(|d| d.sync_all()).map_err(|e| SweepError::io(dir, "sync", &e))?;
            return Ok((j, Vec::new()));
        }
        let s = scan(&path)?;
        if let Some(e) = s.header.mismatch(header, &path) {
            return Err(e);
        }
        if s.good_len < len {
            j.file.set_len(s.good_len).map_err(|e| SweepError::io(&path, "cut the torn end of", &e))?;
        }
        Ok((j, s.entries))
    }

    /// A new journal at `path` (which must not exist), for a merge.
    pub fn create(path: &Path, header: &Header, policy: SyncPolicy) -> Result<Journal, SweepError> {
        let file = OpenOptions::new().append(true).create_new(true).open(path).map_err(|e| SweepError::io(path, "create", &e))?;
        let mut j = Journal { path: path.to_path_buf(), file, buf: Vec::new(), pending: 0, last_commit: Instant::now(), policy };
        j.start(header)?;
        Ok(j)
    }

    fn start(&mut self, header: &Header) -> Result<(), SweepError> {
        self.buf = serde_json::to_vec(&header.to_json()).expect("a header serialises");
        self.buf.push(b'\n');
        self.commit()
    }

    /// Adds a finished case; commits when the batch is full or old.
    pub fn append(&mut self, row: &Row) -> Result<(), SweepError> {
        let body = serde_json::to_vec(&row::to_json(row)).expect("a row serialises");
        self.buf.extend_from_slice(CHECK_PREFIX);
        self.buf.extend_from_slice(check_of(&body).as_bytes());
        self.buf.extend_from_slice(CASE_PREFIX);
        self.buf.extend_from_slice(&body);
        self.buf.extend_from_slice(b"}\n");
        self.pending += 1;
        if self.pending >= self.policy.max_cases || self.last_commit.elapsed() >= self.policy.max_interval {
            self.commit()?;
        }
        Ok(())
    }

    /// How long until the current batch is due (for a waiting collector).
    pub fn due_in(&self) -> Duration {
        if self.pending == 0 {
            self.policy.max_interval
        } else {
            self.policy.max_interval.saturating_sub(self.last_commit.elapsed())
        }
    }

    /// Writes the batch and syncs it to disk.
    pub fn commit(&mut self) -> Result<(), SweepError> {
        if !self.buf.is_empty() {
            self.file.write_all(&self.buf).and_then(|_| self.file.sync_data()).map_err(|e| SweepError::io(&self.path, "write", &e))?;
            self.buf.clear();
        }
        self.pending = 0;
        self.last_commit = Instant::now();
        Ok(())
    }
}

/// Reads the rows of a journal back, in the order of `entries`.
pub struct RowReader {
    path: PathBuf,
    file: File,
    buf: Vec<u8>,
}

impl RowReader {
    pub fn open(path: &Path) -> Result<RowReader, SweepError> {
        let file = File::open(path).map_err(|e| SweepError::io(path, "open", &e))?;
        Ok(RowReader { path: path.to_path_buf(), file, buf: Vec::new() })
    }

    pub fn read(&mut self, layout: &Layout, e: &Entry) -> Result<Row, SweepError> {
        self.buf.resize(e.len as usize, 0);
        self.file.seek(SeekFrom::Start(e.offset)).and_then(|_| self.file.read_exact(&mut self.buf)).map_err(|err| SweepError::io(&self.path, "read", &err))?;
        let v: Value = serde_json::from_slice(&self.buf).map_err(|err| SweepError::input(format!("{}: changed while being read: {err}", self.path.display()), "run the sweep again"))?;
        row::from_json(layout, &v).map_err(|err| SweepError::input(format!("{}: changed while being read: {err}", self.path.display()), "run the sweep again"))
    }
}
