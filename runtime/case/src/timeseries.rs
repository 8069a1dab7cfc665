//! `timeseries.csv`: the columns declared in [`COLUMNS`] (VEHRON's 49 in
//! its order, then ours, units in the names), then the models' extra
//! channels.
//!
//! Rows are formatted straight into byte buffers with `ryu`. A run's rows
//! are streamed ([`TimeseriesWriter`]: formatted and written on a second
//! thread while the run goes on, in bounded memory); rows kept in memory
//! are split into chunks formatted on several threads ([`write_timeseries`]).
//! Each row's text depends only on the row, so the bytes are identical
//! whichever way they were written.

use crate::columns::{Value, COLUMNS};
use crate::envelope::{self, Envelope};
use crate::{io_err, CaseError};
use sha2::{Digest, Sha256};
use std::io::{self, Write};
use std::path::PathBuf;
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use vehron_engine::{Row, RowSink, RunResult};

/// Every column name of the file, in order.
pub fn header(run: &RunResult) -> Vec<String> {
    header_for(&run.extra_columns)
}

/// Every column name of a file whose models add `extra_columns`.
pub fn header_for(extra_columns: &[String]) -> Vec<String> {
    COLUMNS.iter().map(|c| c.name.to_string()).chain(extra_columns.iter().cloned()).collect()
}

/// Rows per chunk when formatting on several threads.
const CHUNK_ROWS: usize = 2048;

/// Writes the whole CSV (header and one line per recorded row).
pub fn write_timeseries(run: &RunResult, out: &mut impl Write) -> io::Result<()> {
    let mut head = Vec::with_capacity(1024);
    write_header(run, &mut head);
    out.write_all(&head)?;
    let n_extra = run.extra_columns.len();
    let extra_of = |i: usize| -> &[f64] {
        if n_extra == 0 {
            &[]
        } else {
            run.extra.get(i * n_extra..(i + 1) * n_extra).unwrap_or(&[])
        }
    };
    let dt = run.dt_s;
    let rows = &run.rows;
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(8);
    if rows.len() <= CHUNK_ROWS || threads == 1 {
        let mut buf = Vec::with_capacity(rows.len().min(CHUNK_ROWS) * 1200);
        let mut cache = RowCache::new(n_extra);
        for (i, row) in rows.iter().enumerate() {
            write_row(&mut buf, &mut cache, dt, row, extra_of(i));
            if buf.len() > 1 << 20 {
                out.write_all(&buf)?;
                buf.clear();
            }
        }
        return out.write_all(&buf);
    }
    // Contiguous chunk ranges, formatted in parallel, written in order.
    let n_chunks = rows.len().div_ceil(CHUNK_ROWS);
    let mut bufs: Vec<Vec<u8>> = vec![Vec::new(); n_chunks];
    let per_thread = n_chunks.div_ceil(threads);
    std::thread::scope(|s| {
        for (t, group) in bufs.chunks_mut(per_thread).enumerate() {
            let extra_of = &extra_of;
            s.spawn(move || {
                let mut cache = RowCache::new(n_extra);
                for (j, buf) in group.iter_mut().enumerate() {
                    let c = t * per_thread + j;
                    let lo = c * CHUNK_ROWS;
                    let hi = (lo + CHUNK_ROWS).min(rows.len());
                    buf.reserve((hi - lo) * (80 + 16 * n_extra) * 12);
                    for (i, row) in rows[lo..hi].iter().enumerate() {
                        write_row(buf, &mut cache, dt, row, extra_of(lo + i));
                    }
                }
            });
        }
    });
    for b in &bufs {
        out.write_all(b)?;
    }
    Ok(())
}

fn write_header(run: &RunResult, buf: &mut Vec<u8>) {
    write_header_for(&run.extra_columns, buf);
}

fn write_header_for(extra_columns: &[String], buf: &mut Vec<u8>) {
    for (i, name) in header_for(extra_columns).iter().enumerate() {
        if i > 0 {
            buf.push(b',');
        }
        write_field(buf, name);
    }
    buf.push(b'\n');
}

/// A text field, quoted when it holds a separator, quote or newline.
fn write_field(buf: &mut Vec<u8>, s: &str) {
    if s.bytes().any(|b| matches!(b, b',' | b'"' | b'\n' | b'\r')) {
        buf.push(b'"');
        for b in s.bytes() {
            if b == b'"' {
                buf.push(b'"');
            }
            buf.push(b);
        }
        buf.push(b'"');
    } else {
        buf.extend_from_slice(s.as_bytes());
    }
}

/// Last value formatted in each float column, with its text: slowly
/// changing channels (temperatures, constant loads) skip `ryu`.
#[derive(Clone, Copy)]
struct Cached {
    bits: u64,
    len: u8,
    text: [u8; 24],
}

const NO_CACHE: Cached = Cached { bits: u64::MAX, len: 0, text: [0; 24] };

/// One [`Cached`] slot per column of a file: [`COLUMNS`], then the
/// models' `n_extra` channels.
struct RowCache(Vec<Cached>);

impl RowCache {
    fn new(n_extra: usize) -> Self {
        RowCache(vec![NO_CACHE; COLUMNS.len() + n_extra])
    }
}

/// Appends one cell and its separator to a row's text.
struct Cells<'a> {
    buf: &'a mut Vec<u8>,
    ryu: ryu::Buffer,
}

impl Cells<'_> {
    /// A number, through its column's `cache` slot.
    #[inline]
    fn f(&mut self, cache: &mut Cached, x: f64) {
        let Cells { buf, ryu } = self;
        if cache.bits == x.to_bits() {
            buf.extend_from_slice(&cache.text[..cache.len as usize]);
            return;
        }
        let start = buf.len();
        fmt_f64(buf, ryu, x);
        let written = &buf[start..];
        if written.len() <= 24 {
            cache.bits = x.to_bits();
            cache.len = written.len() as u8;
            cache.text[..written.len()].copy_from_slice(written);
        }
    }

    #[inline]
    fn u(&mut self, mut n: u64) {
        let mut tmp = [0u8; 20];
        let mut i = tmp.len();
        loop {
            i -= 1;
            tmp[i] = b'0' + (n % 10) as u8;
            n /= 10;
            if n == 0 {
                break;
            }
        }
        self.buf.extend_from_slice(&tmp[i..]);
        self.buf.push(b',');
    }

    #[inline]
    fn s(&mut self, s: &str) {
        self.buf.extend_from_slice(s.as_bytes());
        self.buf.push(b',');
    }
}

#[inline]
fn fmt_f64(buf: &mut Vec<u8>, ryu: &mut ryu::Buffer, x: f64) {
    if x == 0.0 {
        // also -0.0, which is rounding noise in these channels
        buf.extend_from_slice(b"0.0,");
    } else if x.is_finite() {
        buf.extend_from_slice(ryu.format_finite(x).as_bytes());
        buf.push(b',');
    } else if x.is_nan() {
        buf.extend_from_slice(b"nan,");
    } else if x > 0.0 {
        buf.extend_from_slice(b"inf,");
    } else {
        buf.extend_from_slice(b"-inf,");
    }
}

/// One line of the file: every declared column, then the cache's model
/// channels from `extra` (NaN for any missing).
fn write_row(buf: &mut Vec<u8>, cache: &mut RowCache, dt: f64, row: &Row, extra: &[f64]) {
    let mut c = Cells { buf, ryu: ryu::Buffer::new() };
    let (fixed, model) = cache.0.split_at_mut(COLUMNS.len());
    for (col, slot) in COLUMNS.iter().zip(fixed) {
        match col.value {
            Value::Number(f) => c.f(slot, f(row, dt)),
            Value::Count(f) => c.u(f(row)),
            Value::Word(f) => c.s(f(row)),
            Value::Unmodelled => c.buf.extend_from_slice(b"0.0,"),
        }
    }
    for (i, slot) in model.iter_mut().enumerate() {
        c.f(slot, extra.get(i).copied().unwrap_or(f64::NAN));
    }
    // replace the trailing separator with the line end
    if let Some(last) = c.buf.last_mut() {
        *last = b'\n';
    }
}

/// Rows handed to the writing thread at a time, and chunks in flight:
/// together they bound the memory of a streamed run (a few MB).
const STREAM_CHUNK_ROWS: usize = 2048;
const CHUNKS_IN_FLIGHT: usize = 2;

struct Chunk {
    rows: Vec<Row>,
    extra: Vec<f64>,
}

/// What streaming the time series produced: the file's size and hash for
/// the manifest, and the plots' envelope.
pub struct Streamed {
    pub size_bytes: u64,
    pub sha256: String,
    pub envelope: Envelope,
}

/// Writes `timeseries.csv` as the run goes: the run's thread collects rows
/// into chunks, a second thread formats and writes them, hashes the bytes
/// and folds the rows into the plots' [`Envelope`].
pub struct TimeseriesWriter {
    chunk: Chunk,
    n_extra: usize,
    tx: Option<SyncSender<Chunk>>,
    worker: Option<std::thread::JoinHandle<Result<Streamed, CaseError>>>,
}

impl TimeseriesWriter {
    /// Starts writing to `file` (already created at `path`).
    pub(crate) fn start(file: std::fs::File, path: PathBuf, extra_columns: &[String], dt_s: f64) -> Self {
        let n_extra = extra_columns.len();
        let mut head = Vec::with_capacity(1024);
        write_header_for(extra_columns, &mut head);
        let (tx, rx) = sync_channel::<Chunk>(CHUNKS_IN_FLIGHT);
        let worker = std::thread::spawn(move || write_chunks(file, path, head, rx, dt_s, n_extra));
        Self { chunk: Self::empty_chunk(n_extra), n_extra, tx: Some(tx), worker: Some(worker) }
    }

    fn empty_chunk(n_extra: usize) -> Chunk {
        Chunk { rows: Vec::with_capacity(STREAM_CHUNK_ROWS), extra: Vec::with_capacity(STREAM_CHUNK_ROWS * n_extra) }
    }

    fn send(&mut self) -> bool {
        let full = std::mem::replace(&mut self.chunk, Self::empty_chunk(self.n_extra));
        // A send fails only when the writer stopped on an error.
        self.tx.as_ref().is_some_and(|tx| tx.send(full).is_ok())
    }

    /// Writes what is left and waits for the file to be complete.
    pub fn finish(mut self) -> Result<Streamed, CaseError> {
        if !self.chunk.rows.is_empty() {
            self.send();
        }
        drop(self.tx.take());
        let worker = self.worker.take().expect("finish runs once");
        worker.join().unwrap_or_else(|_| Err(CaseError { path: PathBuf::from("timeseries.csv"), action: "write", reason: "the writing thread panicked".into() }))
    }
}

impl RowSink for TimeseriesWriter {
    fn row(&mut self, row: &Row, extra: &[f64]) -> bool {
        self.chunk.rows.push(*row);
        self.chunk.extra.extend_from_slice(extra);
        self.chunk.rows.len() < STREAM_CHUNK_ROWS || self.send()
    }
}

impl Drop for TimeseriesWriter {
    fn drop(&mut self) {
        drop(self.tx.take());
        if let Some(w) = self.worker.take() {
            let _ = w.join();
        }
    }
}

fn write_chunks(mut file: std::fs::File, path: PathBuf, head: Vec<u8>, rx: Receiver<Chunk>, dt_s: f64, n_extra: usize) -> Result<Streamed, CaseError> {
    let mut hash = Sha256::new();
    let mut size = 0u64;
    let mut out = |bytes: &[u8]| -> Result<(), CaseError> {
        file.write_all(bytes).map_err(|e| io_err(&path, "write", e))?;
        hash.update(bytes);
        size += bytes.len() as u64;
        Ok(())
    };
    out(&head)?;
    let mut envelope = Envelope::new();
    let mut cache = RowCache::new(n_extra);
    let mut buf = Vec::with_capacity(STREAM_CHUNK_ROWS * (900 + 20 * n_extra));
    for chunk in rx {
        buf.clear();
        for (i, row) in chunk.rows.iter().enumerate() {
            let extra = if n_extra == 0 { &[][..] } else { chunk.extra.get(i * n_extra..(i + 1) * n_extra).unwrap_or(&[]) };
            write_row(&mut buf, &mut cache, dt_s, row, extra);
            envelope.push(row.tick as f64 * dt_s, &envelope::channels(row, dt_s));
        }
        out(&buf)?;
    }
    let digest = hash.finalize();
    let sha256 = digest.iter().map(|b| format!("{b:02x}")).collect();
    Ok(Streamed { size_bytes: size, sha256, envelope })
}
