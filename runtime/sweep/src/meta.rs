//! `sweep.json`: what was swept (the spec as the caller resolved it, and
//! every input with its sha256), by which program, which shard, with
//! what counts, and the tables' format and columns. Written last, after
//! the tables: its presence says the folder is complete. Nothing in it
//! depends on the clock, the host or the folder, so a merged sweep's
//! `sweep.json` equals a single machine's.

use crate::columns::Layout;
use crate::error::SweepError;
use crate::shard::Shard;
use crate::tables::{self, CSV_FILE, PARQUET_FILE, TABLES_FORMAT};
use serde_json::{json, Value};
use sha2::{Digest, Sha256};
use std::path::Path;

pub const SWEEP_FILE: &str = "sweep.json";
/// sweep.json's own format.
pub const SWEEP_FORMAT: u64 = 1;

/// One input file of the sweep (the sweep file, a base vehicle, a drive
/// cycle, a model...), as the caller read it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InputRecord {
    pub role: String,
    /// Relative to the sweep's root, so it is the same on every machine.
    pub path: String,
    pub sha256: String,
    pub size_bytes: u64,
}

/// What identifies a sweep: a journal, a shard or a merge is refused
/// when this differs.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepIdentity {
    /// The sweep as the caller resolved it (the spec file's content).
    pub spec: Value,
    pub inputs: Vec<InputRecord>,
    pub program_version: String,
}

impl SweepIdentity {
    fn inputs_json(&self) -> Value {
        Value::Array(self.inputs.iter().map(|i| json!({"role": i.role, "path": i.path, "sha256": i.sha256, "size_bytes": i.size_bytes})).collect())
    }

    /// SHA-256 of the spec and inputs (not the program version: that is
    /// checked apart, with its own message).
    pub fn spec_sha256(&self) -> String {
        let text = serde_json::to_vec(&json!({"spec": self.spec, "inputs": self.inputs_json()})).expect("JSON serialises");
        Sha256::digest(&text).iter().map(|b| format!("{b:02x}")).collect()
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Counts {
    /// Cases in the whole sweep.
    pub total: u64,
    /// Cases of this shard (the total when unsharded or merged).
    pub shard: u64,
    pub ok: u64,
    pub failed: u64,
}

pub fn sweep_json(id: &SweepIdentity, shard: Shard, counts: Counts, layout: &Layout) -> Value {
    json!({
        "format_version": SWEEP_FORMAT,
        "program": "vehron",
        "program_version": id.program_version,
        "spec_sha256": id.spec_sha256(),
        "spec": id.spec,
        "inputs": id.inputs_json(),
        "shard": format!("{}/{}", shard.index, shard.count),
        "counts": {"total": counts.total, "shard": counts.shard, "ok": counts.ok, "failed": counts.failed},
        "tables": {
            "format_version": TABLES_FORMAT,
            "csv": CSV_FILE,
            "parquet": PARQUET_FILE,
            "parameters": layout.n_params,
            "columns": layout.to_json(),
        },
    })
}

pub fn write(dir: &Path, id: &SweepIdentity, shard: Shard, counts: Counts, layout: &Layout) -> Result<(), SweepError> {
    let mut bytes = serde_json::to_vec_pretty(&sweep_json(id, shard, counts, layout)).expect("JSON serialises");
    bytes.push(b'\n');
    tables::write_atomic(dir, SWEEP_FILE, &bytes)
}

/// A finished sweep folder as its sweep.json describes it.
#[derive(Clone, Debug)]
pub struct SweepMeta {
    pub identity: SweepIdentity,
    pub spec_sha256: String,
    pub shard: Shard,
    pub counts: Counts,
    pub layout: Layout,
}

/// Reads `dir/sweep.json`; refuses another format.
pub fn read(dir: &Path) -> Result<SweepMeta, SweepError> {
    let path = dir.join(SWEEP_FILE);
    let bytes = std::fs::read(&path).map_err(|e| {
        if e.kind() == std::io::ErrorKind::NotFound {
            SweepError::input(
                format!("{} has no {SWEEP_FILE}: it is not a finished sweep folder", dir.display()),
                "a shard writes sweep.json when its last case is done; rerun that shard to finish it",
            )
        } else {
            SweepError::io(&path, "read", &e)
        }
    })?;
    let bad = |what: &str| SweepError::input(format!("{}: {what}", path.display()), "it was not written by `vehron sweep`, or was edited");
    let v: Value = serde_json::from_slice(&bytes).map_err(|e| bad(&format!("not JSON: {e}")))?;
    let format = v.get("format_version").and_then(Value::as_u64).ok_or_else(|| bad("no format_version"))?;
    let tables_format = v.pointer("/tables/format_version").and_then(Value::as_u64).ok_or_else(|| bad("no tables.format_version"))?;
    if format != SWEEP_FORMAT || tables_format != TABLES_FORMAT {
        return Err(SweepError::input(
            format!("{} is of sweep format {format} with tables format {tables_format}; this program reads sweep format {SWEEP_FORMAT}, tables format {TABLES_FORMAT}", path.display()),
            "merge shards written by one version of vehron",
        ));
    }
    let get = |p: &str| v.pointer(p).ok_or_else(|| bad(&format!("no {}", p.trim_start_matches('/').replace('/', "."))));
    let text = |p: &str| get(p).and_then(|x| x.as_str().map(str::to_string).ok_or_else(|| bad(&format!("{p} is not text"))));
    let count = |p: &str| get(p).and_then(|x| x.as_u64().ok_or_else(|| bad(&format!("{p} is not a count"))));
    let inputs = get("/inputs")?
        .as_array()
        .ok_or_else(|| bad("inputs is not a list"))?
        .iter()
        .map(|i| {
            Some(InputRecord { role: i.get("role")?.as_str()?.into(), path: i.get("path")?.as_str()?.into(), sha256: i.get("sha256")?.as_str()?.into(), size_bytes: i.get("size_bytes")?.as_u64()? })
        })
        .collect::<Option<Vec<_>>>()
        .ok_or_else(|| bad("an input without role, path, sha256 or size_bytes"))?;
    let n_params = count("/tables/parameters")? as usize;
    let layout = Layout::from_json(get("/tables/columns")?, n_params).ok_or_else(|| bad("tables.columns is not a column list"))?;
    let shard = Shard::parse(&text("/shard")?).map_err(|e| bad(&e))?;
    let identity = SweepIdentity { spec: get("/spec")?.clone(), inputs, program_version: text("/program_version")? };
    let counts = Counts { total: count("/counts/total")?, shard: count("/counts/shard")?, ok: count("/counts/ok")?, failed: count("/counts/failed")? };
    Ok(SweepMeta { spec_sha256: text("/spec_sha256")?, identity, shard, counts, layout })
}
