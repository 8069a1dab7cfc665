//! `timeseries.csv`: VEHRON's 49 columns in its order, then ours (units in
//! the names), then the models' extra channels.
//!
//! Rows are formatted straight into byte buffers with `ryu`. A run's rows
//! are streamed ([`TimeseriesWriter`]: formatted and written on a second
//! thread while the run goes on, in bounded memory); rows kept in memory
//! are split into chunks formatted on several threads ([`write_timeseries`]).
//! Each row's text depends only on the row, so the bytes are identical
//! whichever way they were written.

use crate::envelope::{self, Envelope};
use crate::{io_err, CaseError};
use sha2::{Digest, Sha256};
use std::io::{self, Write};
use std::path::PathBuf;
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use vehron_core::{Bus, ZERO_C_K};
use vehron_engine::{Row, RowSink, RunResult};

/// VEHRON 0.2.2's columns, in its order.
pub const VEHRON_COLUMNS: [&str; 49] = [
    "t",
    "step_count",
    "v_ms",
    "v_kmh",
    "a_ms2",
    "distance_m",
    "distance_km",
    "grade_rad",
    "throttle",
    "brake",
    "target_v_ms",
    "target_v_kmh",
    "soc",
    "v_batt_v",
    "i_batt_a",
    "p_batt_w",
    "motor_torque_nm",
    "motor_speed_rads",
    "motor_efficiency",
    "engine_speed_rads",
    "fuel_flow_kgs",
    "fuel_consumed_kg",
    "fc_power_w",
    "h2_consumed_kg",
    "t_batt_k",
    "t_batt_c",
    "t_motor_k",
    "t_motor_c",
    "t_coolant_k",
    "t_coolant_c",
    "t_cabin_k",
    "t_cabin_c",
    "t_ambient_k",
    "t_ambient_c",
    "p_drive_w",
    "p_regen_w",
    "p_hvac_w",
    "p_aux_w",
    "p_thermal_mgmt_w",
    "p_external_charge_w",
    "charger_input_power_w",
    "is_plugged_in",
    "charger_mode",
    "charge_state",
    "e_drive_wh",
    "e_regen_wh",
    "e_hvac_wh",
    "e_aux_wh",
    "total_energy_wh",
];

/// Our columns after VEHRON's.
pub const EXTRA_COLUMNS: [&str; 15] = [
    "wheel_power_w",
    "wheel_torque_nm",
    "f_aero_n",
    "f_roll_n",
    "f_grade_n",
    "f_inertia_n",
    "motor_torque_limit_nm",
    "motor_loss_w",
    "traction_short_w",
    "p_friction_brake_w",
    "q_hvac_w",
    "hvac_mode",
    "v_ocv_v",
    "p_batt_loss_w",
    "inverter_efficiency",
];

/// Every column name of the file, in order.
pub fn header(run: &RunResult) -> Vec<String> {
    header_for(&run.extra_columns)
}

/// Every column name of a file whose models add `extra_columns`.
pub fn header_for(extra_columns: &[String]) -> Vec<String> {
    VEHRON_COLUMNS.iter().chain(EXTRA_COLUMNS.iter()).map(|s| s.to_string()).chain(extra_columns.iter().cloned()).collect()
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
        let mut cache = vec![NO_CACHE; 64 + n_extra];
        for (i, row) in rows.iter().enumerate() {
            write_row(&mut buf, &mut cache, dt, row, extra_of(i), n_extra);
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
                let mut cache = vec![NO_CACHE; 64 + n_extra];
                for (j, buf) in group.iter_mut().enumerate() {
                    let c = t * per_thread + j;
                    let lo = c * CHUNK_ROWS;
                    let hi = (lo + CHUNK_ROWS).min(rows.len());
                    buf.reserve((hi - lo) * (80 + 16 * n_extra) * 12);
                    for (i, row) in rows[lo..hi].iter().enumerate() {
                        write_row(buf, &mut cache, dt, row, extra_of(lo + i), n_extra);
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

struct Cells<'a> {
    buf: &'a mut Vec<u8>,
    ryu: ryu::Buffer,
    cache: &'a mut [Cached],
    col: usize,
}

impl Cells<'_> {
    #[inline]
    fn f(&mut self, x: f64) {
        let col = self.col;
        self.col += 1;
        let Cells { buf, ryu, cache, .. } = self;
        if let Some(c) = cache.get_mut(col) {
            if c.bits == x.to_bits() {
                buf.extend_from_slice(&c.text[..c.len as usize]);
                return;
            }
            let start = buf.len();
            fmt_f64(buf, ryu, x);
            let written = &buf[start..];
            if written.len() <= 24 {
                c.bits = x.to_bits();
                c.len = written.len() as u8;
                c.text[..written.len()].copy_from_slice(written);
            }
        } else {
            fmt_f64(buf, ryu, x);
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

fn write_row(buf: &mut Vec<u8>, cache: &mut [Cached], dt: f64, row: &Row, extra: &[f64], n_extra: usize) {
    let b: &Bus = &row.bus;
    let e = &row.energy;
    let mut c = Cells { buf, ryu: ryu::Buffer::new(), cache, col: 0 };
    c.f(row.tick as f64 * dt);
    c.u(row.tick);
    c.f(b.v_ms);
    c.f(b.v_ms * 3.6);
    c.f(b.a_ms2);
    c.f(b.distance_m);
    c.f(b.distance_m / 1000.0);
    c.f(b.grade_rad);
    c.f(b.throttle);
    c.f(b.brake);
    c.f(b.target_v_ms);
    c.f(b.target_v_ms * 3.6);
    c.f(b.soc);
    c.f(b.v_batt_v);
    c.f(b.i_batt_a);
    c.f(b.p_batt_w);
    c.f(b.motor_torque_nm);
    c.f(b.motor_speed_rads);
    c.f(b.motor_efficiency);
    // engine_speed_rads, fuel_flow_kgs, fuel_consumed_kg, fc_power_w, h2_consumed_kg
    c.buf.extend_from_slice(b"0.0,0.0,0.0,0.0,0.0,");
    for k in [b.t_batt_k, b.t_motor_k, b.t_coolant_k, b.t_cabin_k, b.t_ambient_k] {
        c.f(k);
        c.f(k - ZERO_C_K);
    }
    c.f(b.p_drive_w);
    c.f(b.p_regen_w);
    c.f(b.p_hvac_w);
    c.f(b.p_aux_w);
    c.buf.extend_from_slice(b"0.0,"); // p_thermal_mgmt_w
    c.f(b.p_external_charge_w);
    c.f(b.charger_input_power_w);
    c.s(if b.is_plugged_in { "True" } else { "False" });
    c.s(b.charger_mode.as_str());
    c.s(b.charge_state.as_str());
    c.f(e.drive_wh);
    c.f(e.regen_wh);
    c.f(e.hvac_wh);
    c.f(e.aux_wh);
    c.f(e.net_wh);
    // ours
    c.f(b.wheel_power_w);
    c.f(b.wheel_torque_nm);
    c.f(b.f_aero_n);
    c.f(b.f_roll_n);
    c.f(b.f_grade_n);
    c.f(b.f_inertia_n);
    c.f(b.motor_torque_limit_nm);
    c.f(b.motor_loss_w);
    c.f(b.traction_short_w);
    c.f(b.p_friction_brake_w);
    c.f(b.q_hvac_w);
    c.s(b.hvac_mode.as_str());
    c.f(b.v_ocv_v);
    c.f(b.p_batt_loss_w);
    c.f(b.inverter_efficiency);
    for i in 0..n_extra {
        c.f(extra.get(i).copied().unwrap_or(f64::NAN));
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
    let mut cache = vec![NO_CACHE; 64 + n_extra];
    let mut buf = Vec::with_capacity(STREAM_CHUNK_ROWS * (900 + 20 * n_extra));
    for chunk in rx {
        buf.clear();
        for (i, row) in chunk.rows.iter().enumerate() {
            let extra = if n_extra == 0 { &[][..] } else { chunk.extra.get(i * n_extra..(i + 1) * n_extra).unwrap_or(&[]) };
            write_row(&mut buf, &mut cache, dt_s, row, extra, n_extra);
            envelope.push(row.tick as f64 * dt_s, &envelope::channels(row));
        }
        out(&buf)?;
    }
    let digest = hash.finalize();
    let sha256 = digest.iter().map(|b| format!("{b:02x}")).collect();
    Ok(Streamed { size_bytes: size, sha256, envelope })
}
