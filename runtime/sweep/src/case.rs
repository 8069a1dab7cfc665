//! The contract between case generation and the runner.

use vehron_config::{TestcaseConfig, VehicleConfig};

/// One swept value as it appears in the result tables.
#[derive(Clone, Debug, PartialEq)]
pub enum SweptValue {
    Number(f64),
    Text(String),
    Bool(bool),
}

impl SweptValue {
    pub fn kind(&self) -> ValueKind {
        match self {
            SweptValue::Number(_) => ValueKind::Number,
            SweptValue::Text(_) => ValueKind::Text,
            SweptValue::Bool(_) => ValueKind::Bool,
        }
    }
}

/// What a parameter's values are, which fixes its column type in the
/// tables before any case runs (so every shard writes the same schema).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ValueKind {
    Number,
    Text,
    Bool,
}

/// A case ready to run.
pub struct PreparedCase {
    /// Position in the sweep, from 0; the tables are sorted by it.
    pub index: u64,
    /// Stable, human-readable id (the same on every machine and shard).
    pub id: String,
    /// Which base files it came from, as the sweep file names them.
    pub vehicle_label: String,
    pub testcase_label: String,
    /// The swept values, in the order of [`CaseSource::parameter_names`].
    pub values: Vec<SweptValue>,
    pub vehicle: VehicleConfig,
    pub testcase: TestcaseConfig,
}

/// A numbered list of cases. `prepare` is called from several threads at
/// once, so a source must be `Sync`; it must give the same case for the
/// same index every time (shards on other machines rely on it).
pub trait CaseSource: Sync {
    /// Number of cases; indices run from 0 to `len() - 1`.
    fn len(&self) -> u64;
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Column names of the swept values (for example `battery.capacity_kwh`).
    fn parameter_names(&self) -> &[String];
    /// Builds case `index`. Every case is validated before a sweep runs,
    /// so an error here is reported against that case alone.
    fn prepare(&self, index: u64) -> Result<PreparedCase, String>;
    /// The kind of each parameter, in the order of
    /// [`parameter_names`](Self::parameter_names). A source that knows
    /// them (a sweep file does) should say so; this default reads them
    /// from the first case, by index, that prepares, so it is the same on
    /// every shard, and takes text when none of the first thousand prepares.
    fn parameter_kinds(&self) -> Vec<ValueKind> {
        let n = self.parameter_names().len();
        (0..self.len().min(1000))
            .find_map(|i| self.prepare(i).ok())
            .map(|c| c.values.iter().map(SweptValue::kind).collect::<Vec<_>>())
            .filter(|k| k.len() == n)
            .unwrap_or_else(|| vec![ValueKind::Text; n])
    }
}
