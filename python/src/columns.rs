//! A run's time series as an Arrow record batch: the columns of
//! `timeseries.csv` with the same names and values (words such as
//! `hvac_mode` dictionary-encoded, so pandas and polars see categories),
//! gathered block by block as the engine makes the rows (no run's worth
//! of rows is kept) and handed to pyarrow without a copy. Each field carries its SI unit and description as metadata.

use arrow_array::types::UInt8Type;
use arrow_array::{ArrayRef, DictionaryArray, Float64Array, RecordBatch, StringArray, UInt64Array, UInt8Array};
use arrow_schema::{ArrowError, DataType, Field, Schema};
use std::collections::HashMap;
use std::sync::Arc;
use vehron_case::columns::{Value, COLUMNS};
use vehron_engine::{Row, RowSink, RunResult};

/// One column's values as they are gathered.
enum Gathered {
    Numbers(Vec<f64>),
    Counts(Vec<u64>),
    /// Words from a small fixed set (a mode, a state): each row's key
    /// into the distinct words seen, in order of first appearance.
    Words(Words),
    Zeros,
}

struct Words {
    keys: Vec<u8>,
    values: Vec<&'static str>,
}

impl Words {
    /// The word's key; words are compared by address first, as each
    /// comes from one of a few string constants.
    #[inline]
    fn push(&mut self, word: &'static str) {
        let same = |v: &&str| std::ptr::eq(*v, word) || *v == word;
        let key = match self.values.iter().position(same) {
            Some(k) => k,
            None => {
                self.values.push(word);
                self.values.len() - 1
            }
        };
        // A column's words are a handful of states; 256 would be a bug.
        self.keys.push(u8::try_from(key).expect("fewer than 256 distinct words in a column"));
    }
}

/// Rows are gathered a block at a time: each column takes its values from
/// a block still in the cache (256 rows, about 135 kB). Measured: per-row
/// gathering was slower, and so was transposing a whole run's rows after
/// it; blocks of 128 to 2048 rows were within this machine's noise.
const BLOCK_ROWS: usize = 256;

/// Appends the values of column `I` of `block`. `I` is a constant, so
/// the column's accessor is known at compile time and inlined: a field
/// load per row instead of a call through a pointer (which made
/// gathering the table cost more than the run itself).
#[inline(always)]
fn gather<const I: usize>(out: &mut Gathered, block: &[Row], dt_s: f64) {
    match (out, const { COLUMNS[I].value }) {
        (Gathered::Numbers(v), Value::Number(f)) => v.extend(block.iter().map(|r| f(r, dt_s))),
        (Gathered::Counts(v), Value::Count(f)) => v.extend(block.iter().map(f)),
        (Gathered::Words(w), Value::Word(f)) => block.iter().for_each(|r| w.push(f(r))),
        _ => {}
    }
}

/// `gather::<I>` of every listed column.
macro_rules! gather_all {
    ($out:expr, $block:expr, $dt:expr; $($i:literal)*) => {
        $( gather::<$i>(&mut $out[$i], $block, $dt); )*
    };
}

// gather_all! lists every index of COLUMNS: a column added there must be
// added to the list (this stops the build until it is).
const _: () = assert!(COLUMNS.len() == 64, "list the new column's index in gather_all! below");

/// Gathers a run's columns as the rows are made (each row is read once,
/// while it is still in the cache), up to `cap_rows` rows.
pub struct ColumnSink {
    gathered: Vec<Gathered>,
    /// Rows not gathered yet (at most [`BLOCK_ROWS`]).
    block: Vec<Row>,
    extra: Vec<f64>,
    dt_s: f64,
    rows: usize,
    cap_rows: usize,
    truncated: bool,
}

impl ColumnSink {
    /// Room for `expect_rows` rows (a run's `max_rows`) is reserved up to
    /// the cap.
    pub fn new(dt_s: f64, n_extra: usize, expect_rows: u64, cap_rows: usize) -> Self {
        let n = expect_rows.min(cap_rows as u64) as usize;
        let gathered = COLUMNS
            .iter()
            .map(|c| match c.value {
                Value::Number(_) => Gathered::Numbers(Vec::with_capacity(n)),
                Value::Count(_) => Gathered::Counts(Vec::with_capacity(n)),
                Value::Word(_) => Gathered::Words(Words { keys: Vec::with_capacity(n), values: Vec::new() }),
                Value::Unmodelled => Gathered::Zeros,
            })
            .collect();
        Self { gathered, block: Vec::with_capacity(BLOCK_ROWS), extra: Vec::with_capacity(n * n_extra), dt_s, rows: 0, cap_rows, truncated: false }
    }

    /// Whether rows beyond the cap were dropped.
    pub fn truncated(&self) -> bool {
        self.truncated
    }

    /// Every fixed column, then the models' extra channels (names and
    /// units from the run's models).
    pub fn finish(mut self, run: &RunResult) -> Result<RecordBatch, ArrowError> {
        self.flush();
        let n = self.rows;
        let zeros: ArrayRef = Arc::new(Float64Array::from(vec![0.0; n]));
        let mut fields = Vec::with_capacity(COLUMNS.len() + run.extra_columns.len());
        let mut arrays: Vec<ArrayRef> = Vec::with_capacity(fields.capacity());
        for (c, g) in COLUMNS.iter().zip(self.gathered) {
            let (array, data_type): (ArrayRef, DataType) = match g {
                Gathered::Numbers(v) => (Arc::new(Float64Array::from(v)), DataType::Float64),
                Gathered::Counts(v) => (Arc::new(UInt64Array::from(v)), DataType::UInt64),
                Gathered::Words(w) => {
                    let values = Arc::new(StringArray::from_iter_values(w.values));
                    (Arc::new(DictionaryArray::<UInt8Type>::try_new(UInt8Array::from(w.keys), values)?), DataType::Dictionary(Box::new(DataType::UInt8), Box::new(DataType::Utf8)))
                }
                // VEHRON's always-zero columns share one buffer.
                Gathered::Zeros => (zeros.clone(), DataType::Float64),
            };
            fields.push(field(c.name, data_type, c.unit, c.about));
            arrays.push(array);
        }
        let n_extra = run.extra_columns.len();
        for (j, name) in run.extra_columns.iter().enumerate() {
            let values: Vec<f64> = self.extra.iter().skip(j).step_by(n_extra).copied().collect();
            let unit = run.modules.iter().flat_map(|m| m.info.channels.iter().map(move |c| (c.column(m.slot), c.unit.as_str()))).find(|(c, _)| c == name).map_or("", |(_, u)| u);
            fields.push(field(name, DataType::Float64, unit, "a channel the model declares"));
            arrays.push(Arc::new(Float64Array::from(values)));
        }
        let meta = HashMap::from([("dt_s".to_string(), ryu::Buffer::new().format(self.dt_s).to_string()), ("rows_truncated".to_string(), self.truncated.to_string())]);
        RecordBatch::try_new(Arc::new(Schema::new_with_metadata(fields, meta)), arrays)
    }
}

impl ColumnSink {
    fn flush(&mut self) {
        gather_all!(self.gathered, &self.block, self.dt_s;
            0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31
            32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63);
        self.block.clear();
    }
}

impl RowSink for ColumnSink {
    fn row(&mut self, row: &Row, extra: &[f64]) -> bool {
        if self.rows == self.cap_rows {
            self.truncated = true;
            return true;
        }
        self.block.push(*row);
        if self.block.len() == BLOCK_ROWS {
            self.flush();
        }
        self.extra.extend_from_slice(extra);
        self.rows += 1;
        true
    }
}

fn field(name: &str, data_type: DataType, unit: &str, about: &str) -> Field {
    Field::new(name, data_type, false).with_metadata(HashMap::from([("unit".to_string(), unit.to_string()), ("about".to_string(), about.to_string())]))
}
