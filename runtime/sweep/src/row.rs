//! One case's row: its cells in [`Layout`] order, made from the case and
//! its `summary.json`, and written to or read from the journal as JSON.

use crate::case::{PreparedCase, SweptValue};
use crate::columns::{Kind, Layout, CASE_ID, CASE_INDEX, ENERGY_BREAKDOWN, SUMMARY_SKIPPED};
use serde_json::Value;

#[derive(Clone, Debug, PartialEq)]
pub enum Cell {
    Null,
    Text(String),
    Float(f64),
    Int(i64),
    Bool(bool),
}

/// A finished case, ok or failed.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub index: u64,
    pub cells: Vec<Cell>,
}

impl Row {
    pub fn ok(&self, layout: &Layout) -> bool {
        self.cells[layout.status()] == Cell::Text(STATUS_OK.into())
    }
}

pub const STATUS_OK: &str = "ok";
pub const STATUS_FAILED: &str = "failed";

/// The identity and swept values of a case; the rest null, status ok.
pub fn start(layout: &Layout, case: &PreparedCase) -> Result<Row, (Row, String)> {
    let mut row = failed_row(layout, case.index, Some(&case.id), String::new());
    row.cells[2] = Cell::Text(case.vehicle_label.clone());
    row.cells[3] = Cell::Text(case.testcase_label.clone());
    if case.values.len() != layout.n_params {
        let why = format!("case {} has {} swept values for {} parameters", case.id, case.values.len(), layout.n_params);
        return Err((row, why));
    }
    for (k, v) in case.values.iter().enumerate() {
        let col = &layout.columns[4 + k];
        row.cells[4 + k] = match (col.kind, v) {
            // a non-finite value reads back from the journal as null: make it null now
            (Kind::Float, SweptValue::Number(x)) => {
                if x.is_finite() {
                    Cell::Float(*x)
                } else {
                    Cell::Null
                }
            }
            (Kind::Text, SweptValue::Text(s)) => Cell::Text(s.clone()),
            (Kind::Bool, SweptValue::Bool(b)) => Cell::Bool(*b),
            _ => return Err((row, format!("parameter `{}` is a {:?} here but its column holds {} values", col.name, v.kind(), col.kind.as_str()))),
        };
    }
    row.cells[layout.status()] = Cell::Text(STATUS_OK.into());
    Ok(row)
}

/// A row for a case that failed with `error`, known only by its index
/// and, if it could be built, its id.
pub fn failed_row(layout: &Layout, index: u64, id: Option<&str>, error: String) -> Row {
    let mut cells = vec![Cell::Null; layout.len()];
    cells[CASE_ID] = id.map_or(Cell::Null, |id| Cell::Text(id.to_string()));
    cells[CASE_INDEX] = Cell::Int(index as i64);
    cells[layout.status()] = Cell::Text(STATUS_FAILED.into());
    cells[layout.error()] = Cell::Text(error);
    Row { index, cells }
}

/// Marks a row failed with `error`, keeping what it already holds.
pub fn fail(layout: &Layout, row: &mut Row, error: String) {
    row.cells[layout.status()] = Cell::Text(STATUS_FAILED.into());
    row.cells[layout.error()] = Cell::Text(error);
}

/// Fills the summary columns from `summary.json`. A key with no column
/// is an error: the table would silently lose a figure.
pub fn fill_summary(layout: &Layout, row: &mut Row, summary: &Value) -> Result<(), String> {
    let Value::Object(m) = summary else { return Err("the summary is not a JSON object".into()) };
    let mut cursor = layout.first_summary();
    for (key, v) in m {
        if SUMMARY_SKIPPED.contains(&key.as_str()) {
            continue;
        }
        match v {
            Value::Object(inner) => {
                for (k2, v2) in inner {
                    put(layout, row, &mut cursor, &format!("{key}.{k2}"), v2)?;
                }
            }
            Value::Array(items) if key == "warnings" => {
                let text: Vec<&str> = items.iter().filter_map(Value::as_str).collect();
                let cell = if text.is_empty() { Value::Null } else { Value::String(text.join("; ")) };
                put(layout, row, &mut cursor, key, &cell)?;
            }
            _ => put(layout, row, &mut cursor, key, v)?,
        }
    }
    Ok(())
}

/// Puts one summary figure in its column. Keys come in layout order, so
/// the search starts where the last one was found.
fn put(layout: &Layout, row: &mut Row, cursor: &mut usize, name: &str, v: &Value) -> Result<(), String> {
    let end = layout.status();
    let found = (*cursor..end).chain(layout.first_summary()..*cursor).find(|&i| layout.columns[i].name == name);
    let Some(i) = found else {
        let hint = if name.starts_with(ENERGY_BREAKDOWN) { "an energy term" } else { "a summary key" };
        return Err(format!("internal error: {hint} `{name}` has no column in the sweep tables (vehron-sweep's SUMMARY_COLUMNS needs it)"));
    };
    *cursor = i + 1;
    row.cells[i] = cell_of(layout.columns[i].kind, v).ok_or_else(|| format!("internal error: summary key `{name}` is {v}, not a {} value", layout.columns[i].kind.as_str()))?;
    Ok(())
}

/// A JSON value as a cell of `kind` (None when it does not fit).
pub fn cell_of(kind: Kind, v: &Value) -> Option<Cell> {
    Some(match (kind, v) {
        (_, Value::Null) => Cell::Null,
        (Kind::Text, Value::String(s)) => Cell::Text(s.clone()),
        (Kind::Float, Value::Number(n)) => Cell::Float(n.as_f64()?),
        (Kind::Int, Value::Number(n)) => Cell::Int(n.as_i64()?),
        (Kind::Bool, Value::Bool(b)) => Cell::Bool(*b),
        _ => return None,
    })
}

pub fn cell_json(c: &Cell) -> Value {
    match c {
        Cell::Null => Value::Null,
        Cell::Text(s) => Value::String(s.clone()),
        // serde_json writes the shortest text that reads back to the
        // same f64; a non-finite figure becomes null, as in summary.json.
        Cell::Float(x) => serde_json::Number::from_f64(*x).map_or(Value::Null, Value::Number),
        Cell::Int(i) => Value::from(*i),
        Cell::Bool(b) => Value::Bool(*b),
    }
}

/// The row as the journal stores it: `{"index":I,"cells":[...]}`.
pub fn to_json(row: &Row) -> Value {
    serde_json::json!({"index": row.index, "cells": row.cells.iter().map(cell_json).collect::<Vec<_>>()})
}

pub fn from_json(layout: &Layout, v: &Value) -> Result<Row, String> {
    let index = v.get("index").and_then(Value::as_u64).ok_or("no `index`")?;
    let cells = v.get("cells").and_then(Value::as_array).ok_or("no `cells`")?;
    if cells.len() != layout.len() {
        return Err(format!("{} cells for {} columns", cells.len(), layout.len()));
    }
    let cells = cells.iter().zip(&layout.columns).map(|(c, col)| cell_of(col.kind, c).ok_or_else(|| format!("column `{}` holds {c}", col.name))).collect::<Result<Vec<_>, _>>()?;
    Ok(Row { index, cells })
}
