//! The optional table forms of the ECM's OCV and R0: linear interpolation
//! over one axis, bilinear over two, both clamped to the table's end
//! points (no extrapolation).
//!
//! The interpolation is the SDK's (`vehron_guest::Table`). The host has
//! already checked a table against its `table-spec` (axis names and units,
//! at least two strictly increasing finite points per axis, one finite
//! value per grid point); `Table1::new`/`Table2::new` check the shape
//! again so a bad table is an `init` error, not a panic.

use vehron_guest::{Table, TableAxis};

/// Values over one axis (the SDK's table, with the ECM's rule that every
/// value is > 0).
#[derive(Debug, Clone, PartialEq)]
pub struct Table1(Table);

/// Values over two axes, row-major (the first axis varies slowest).
#[derive(Debug, Clone, PartialEq)]
pub struct Table2(Table);

/// The tables an ECM may be given; `None` keeps the scalar form.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct EcmTables {
    /// OCV over SoC, V.
    pub ocv_v: Option<Table1>,
    /// R0 over pack temperature (K) × SoC, ohm.
    pub r0_ohm: Option<Table2>,
}

fn axis(name: &str, points: Vec<f64>) -> TableAxis {
    TableAxis { name: name.into(), unit: String::new(), points }
}

/// The shape is the SDK's check; resistances and voltages must also be > 0.
fn positive(what: &str, table: Table) -> Result<Table, String> {
    if table.values().iter().any(|v| *v <= 0.0) {
        return Err(format!("{what}: every value must be finite and > 0"));
    }
    Ok(table)
}

impl Table1 {
    pub fn new(what: &str, axis_name: &str, points: Vec<f64>, values: Vec<f64>) -> Result<Self, String> {
        positive(what, Table::new(what, vec![axis(axis_name, points)], values)?).map(Self)
    }

    /// Linear interpolation at `x`, clamped to the end points.
    pub fn at(&self, x: f64) -> f64 {
        self.0.at(x)
    }
}

impl Table2 {
    pub fn new(what: &str, axes: [&str; 2], xs: Vec<f64>, ys: Vec<f64>, values: Vec<f64>) -> Result<Self, String> {
        positive(what, Table::new(what, vec![axis(axes[0], xs), axis(axes[1], ys)], values)?).map(Self)
    }

    /// Bilinear interpolation at `(x, y)`, each clamped to its axis ends.
    pub fn at(&self, x: f64, y: f64) -> f64 {
        self.0.at2(x, y)
    }
}
