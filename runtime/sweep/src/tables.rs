//! `results.csv` and `results.parquet`: one row per case, in case order.
//!
//! Both are written to hidden temporary files beside their final names,
//! synced, and renamed into place only when every row is in: a reader
//! (or a rerun) never sees half a table, and an earlier table stays until
//! the new one is complete.
//!
//! Format versions: the Parquet file carries [`TABLES_FORMAT`] in its
//! key-value metadata (`vehron.tables_format_version`). The CSV's first
//! line stays its header, because a comment line or a version column
//! trips the usual readers (pandas, polars, DuckDB, spreadsheets); its
//! version is the `tables.format_version` of the `sweep.json` beside it,
//! which is written with it. Bump the number when a column is renamed,
//! removed, reordered or changes type or meaning (a column appended
//! before `status` is also a new format: positions move).
//!
//! Numbers in the CSV are the shortest text that reads back to the same
//! f64 (`ryu`, as the project's other CSV writers); a null is an empty
//! field. Every byte is a function of the rows and the sweep's identity:
//! no time, host or path is written, and the Parquet writer's
//! `created_by` is fixed.

use crate::columns::{Kind, Layout};
use crate::error::SweepError;
use crate::row::{Cell, Row};
use arrow_array::builder::{ArrayBuilder, BooleanBuilder, Float64Builder, Int64Builder, StringBuilder};
use arrow_array::{ArrayRef, RecordBatch};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;

pub const CSV_FILE: &str = "results.csv";
pub const PARQUET_FILE: &str = "results.parquet";
/// The format of both tables (see the module documentation).
pub const TABLES_FORMAT: u64 = 1;

/// Rows per Arrow batch handed to the Parquet writer, and per row group:
/// memory stays bounded whatever the number of cases.
const BATCH_ROWS: usize = 4096;
const ROW_GROUP_ROWS: usize = 65_536;

enum Builder {
    Text(StringBuilder),
    Float(Float64Builder),
    Int(Int64Builder),
    Bool(BooleanBuilder),
}

impl Builder {
    fn of(kind: Kind) -> Builder {
        match kind {
            Kind::Text => Builder::Text(StringBuilder::new()),
            Kind::Float => Builder::Float(Float64Builder::new()),
            Kind::Int => Builder::Int(Int64Builder::new()),
            Kind::Bool => Builder::Bool(BooleanBuilder::new()),
        }
    }

    fn push(&mut self, c: &Cell) {
        match (self, c) {
            (Builder::Text(b), Cell::Text(s)) => b.append_value(s),
            (Builder::Float(b), Cell::Float(x)) => b.append_value(*x),
            (Builder::Int(b), Cell::Int(i)) => b.append_value(*i),
            (Builder::Bool(b), Cell::Bool(v)) => b.append_value(*v),
            // a row's cells are made for its layout; a null is the only other case
            (Builder::Text(b), _) => b.append_null(),
            (Builder::Float(b), _) => b.append_null(),
            (Builder::Int(b), _) => b.append_null(),
            (Builder::Bool(b), _) => b.append_null(),
        }
    }

    fn finish(&mut self) -> ArrayRef {
        match self {
            Builder::Text(b) => Arc::new(b.finish()),
            Builder::Float(b) => Arc::new(b.finish()),
            Builder::Int(b) => Arc::new(b.finish()),
            Builder::Bool(b) => Arc::new(b.finish()),
        }
    }

    fn len(&self) -> usize {
        match self {
            Builder::Text(b) => b.len(),
            Builder::Float(b) => b.len(),
            Builder::Int(b) => b.len(),
            Builder::Bool(b) => b.len(),
        }
    }
}

fn schema(layout: &Layout) -> Arc<Schema> {
    let fields: Vec<Field> = layout
        .columns
        .iter()
        .map(|c| {
            let t = match c.kind {
                Kind::Text => DataType::Utf8,
                Kind::Float => DataType::Float64,
                Kind::Int => DataType::Int64,
                Kind::Bool => DataType::Boolean,
            };
            Field::new(&c.name, t, true)
        })
        .collect();
    Arc::new(Schema::new(fields))
}

/// A temporary file renamed onto its final name by [`Temp::keep`], and
/// removed if dropped before.
struct Temp {
    tmp: PathBuf,
    dest: PathBuf,
    kept: bool,
}

impl Temp {
    fn new(dir: &Path, name: &str) -> Temp {
        Temp { tmp: dir.join(format!(".{name}.partial")), dest: dir.join(name), kept: false }
    }

    fn keep(mut self) -> Result<(), SweepError> {
        std::fs::rename(&self.tmp, &self.dest).map_err(|e| SweepError::io(&self.dest, "write", &e))?;
        self.kept = true;
        Ok(())
    }
}

impl Drop for Temp {
    fn drop(&mut self) {
        if !self.kept {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Writes a file atomically: temp, sync, rename.
pub fn write_atomic(dir: &Path, name: &str, bytes: &[u8]) -> Result<(), SweepError> {
    let t = Temp::new(dir, name);
    let mut f = File::create(&t.tmp).map_err(|e| SweepError::io(&t.tmp, "create", &e))?;
    f.write_all(bytes).and_then(|_| f.sync_all()).map_err(|e| SweepError::io(&t.tmp, "write", &e))?;
    t.keep()
}

/// Both tables, being filled row by row in case order.
pub struct Tables {
    csv: csv::Writer<BufWriter<File>>,
    csv_temp: Temp,
    parquet: ArrowWriter<File>,
    parquet_temp: Temp,
    schema: Arc<Schema>,
    builders: Vec<Builder>,
    ryu: ryu::Buffer,
}

/// What the Parquet metadata says about the sweep.
pub struct TableMeta<'a> {
    pub program_version: &'a str,
    pub spec_sha256: &'a str,
}

impl Tables {
    pub fn create(dir: &Path, layout: &Layout, meta: &TableMeta) -> Result<Tables, SweepError> {
        let csv_temp = Temp::new(dir, CSV_FILE);
        let f = File::create(&csv_temp.tmp).map_err(|e| SweepError::io(&csv_temp.tmp, "create", &e))?;
        let mut csv = csv::WriterBuilder::new().terminator(csv::Terminator::Any(b'\n')).from_writer(BufWriter::with_capacity(1 << 16, f));
        csv.write_record(layout.columns.iter().map(|c| c.name.as_bytes())).map_err(|e| csv_err(&csv_temp.tmp, e))?;
        let parquet_temp = Temp::new(dir, PARQUET_FILE);
        let f = File::create(&parquet_temp.tmp).map_err(|e| SweepError::io(&parquet_temp.tmp, "create", &e))?;
        let kv = |k: &str, v: &str| KeyValue::new(k.to_string(), v.to_string());
        let props = WriterProperties::builder()
            .set_created_by("vehron-sweep".into())
            .set_max_row_group_row_count(Some(ROW_GROUP_ROWS))
            .set_key_value_metadata(Some(vec![
                kv("vehron.tables_format_version", &TABLES_FORMAT.to_string()),
                kv("vehron.program_version", meta.program_version),
                kv("vehron.spec_sha256", meta.spec_sha256),
            ]))
            .build();
        let schema = schema(layout);
        let parquet = ArrowWriter::try_new(f, schema.clone(), Some(props)).map_err(|e| pq_err(&parquet_temp.tmp, e))?;
        let builders = layout.columns.iter().map(|c| Builder::of(c.kind)).collect();
        Ok(Tables { csv, csv_temp, parquet, parquet_temp, schema, builders, ryu: ryu::Buffer::new() })
    }

    pub fn push(&mut self, row: &Row) -> Result<(), SweepError> {
        for (cell, b) in row.cells.iter().zip(&mut self.builders) {
            b.push(cell);
            let int;
            let text: &[u8] = match cell {
                Cell::Null => b"",
                Cell::Text(s) => s.as_bytes(),
                Cell::Float(x) => self.ryu.format(*x).as_bytes(),
                Cell::Int(i) => {
                    int = i.to_string();
                    int.as_bytes()
                }
                Cell::Bool(v) => {
                    if *v {
                        b"true"
                    } else {
                        b"false"
                    }
                }
            };
            self.csv.write_field(text).map_err(|e| csv_err(&self.csv_temp.tmp, e))?;
        }
        self.csv.write_record(None::<&[u8]>).map_err(|e| csv_err(&self.csv_temp.tmp, e))?;
        if self.builders[0].len() >= BATCH_ROWS {
            self.flush_batch()?;
        }
        Ok(())
    }

    fn flush_batch(&mut self) -> Result<(), SweepError> {
        if self.builders[0].len() == 0 {
            return Ok(());
        }
        let arrays: Vec<ArrayRef> = self.builders.iter_mut().map(Builder::finish).collect();
        let batch = RecordBatch::try_new(self.schema.clone(), arrays).map_err(|e| SweepError {
            message: format!("internal error: a results batch does not fit its schema: {e}"),
            hint: None,
            is_input: false,
        })?;
        self.parquet.write(&batch).map_err(|e| pq_err(&self.parquet_temp.tmp, e))
    }

    /// Completes both tables and renames them into place.
    pub fn finish(mut self) -> Result<(), SweepError> {
        self.flush_batch()?;
        let Tables { csv, csv_temp, parquet, parquet_temp, .. } = self;
        let w = csv.into_inner().map_err(|e| SweepError::io(&csv_temp.tmp, "write", e.error()))?;
        let f = w.into_inner().map_err(|e| SweepError::io(&csv_temp.tmp, "write", e.error()))?;
        f.sync_all().map_err(|e| SweepError::io(&csv_temp.tmp, "write", &e))?;
        let f = parquet.into_inner().map_err(|e| pq_err(&parquet_temp.tmp, e))?;
        f.sync_all().map_err(|e| SweepError::io(&parquet_temp.tmp, "write", &e))?;
        csv_temp.keep()?;
        parquet_temp.keep()
    }
}

fn csv_err(path: &Path, e: csv::Error) -> SweepError {
    SweepError { message: format!("cannot write {}: {e}", path.display()), hint: None, is_input: false }
}

fn pq_err(path: &Path, e: parquet::errors::ParquetError) -> SweepError {
    SweepError { message: format!("cannot write {}: {e}", path.display()), hint: None, is_input: false }
}
