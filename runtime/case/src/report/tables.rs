//! The energy budget, the inputs and every other figure of the summary.

use super::fields::{literal, num, text, MISSING};
use crate::energy_terms::{by_section, Section, ENERGY_TERMS, ENERGY_UNIT};
use crate::html::{escape, Cell, Page};
use crate::readme::figure as f;
use serde_json::Value;

fn section_name(section: Section) -> &'static str {
    match section {
        Section::Wheel => "wheels",
        Section::Drivetrain => "drivetrain losses",
        Section::DcBus => "DC bus",
        Section::Battery => "battery",
        Section::Total => "total",
    }
}

fn wh_cell(breakdown: &Value, key: &str) -> String {
    num(breakdown, key).map_or_else(|| MISSING.to_string(), f::wh)
}

/// Every term of `energy_breakdown_wh` with its label, in the README's
/// order; a key this program does not declare (a package of another
/// version) is still listed, under its key. Then the balance residuals.
pub(super) fn energy_budget(page: &mut Page, s: &Value) {
    page.h2("Energy budget");
    let breakdown = s.get("energy_breakdown_wh").cloned().unwrap_or(Value::Null);
    let mut rows: Vec<Vec<Cell>> = Vec::new();
    for term in by_section() {
        let label = if term.section == Section::Total { format!("<strong>{}</strong>", escape(term.label)) } else { escape(term.label) };
        rows.push(vec![
            Cell::Text(section_name(term.section).into()),
            Cell::Html(label),
            Cell::code(term.key),
            Cell::Num(wh_cell(&breakdown, term.key)),
            Cell::Text(term.about.into()),
        ]);
    }
    if let Some(map) = breakdown.as_object() {
        for (key, _) in map.iter().filter(|(k, _)| !ENERGY_TERMS.iter().any(|t| t.key == k.as_str())) {
            rows.push(vec![
                Cell::Text(MISSING.into()),
                Cell::Text(key.clone()),
                Cell::code(key),
                Cell::Num(wh_cell(&breakdown, key)),
                Cell::Text("a term this program version does not declare".into()),
            ]);
        }
    }
    let unit = format!("energy [{ENERGY_UNIT}]");
    page.table(&["where", "term", "key", &unit, "how to read it"], &rows);

    let balance = s.get("balance").and_then(Value::as_object);
    let mut residuals: Vec<Vec<Cell>> = Vec::new();
    for (key, value) in balance.into_iter().flatten() {
        let shown = value.as_f64().map_or_else(|| literal(value), f::residual);
        residuals.push(vec![Cell::code(key), Cell::Num(shown)]);
    }
    page.p("Balance residuals (relative; near zero when the books close):", None);
    page.table(&["residual", "value"], &residuals);
}

/// Every input file: its role, where it was found, hash and size.
pub(super) fn inputs(page: &mut Page, s: &Value) {
    page.h2("Inputs");
    let list = s.get("inputs").and_then(Value::as_array).cloned().unwrap_or_default();
    let rows: Vec<Vec<Cell>> = list
        .iter()
        .map(|i| {
            vec![
                Cell::Text(text(i, "role")),
                Cell::path(&text(i, "path")),
                Cell::Text(text(i, "resolved_by").replace('_', " ")),
                Cell::hash(&text(i, "sha256")),
                Cell::Num(i.get("size_bytes").map_or_else(|| MISSING.into(), literal)),
            ]
        })
        .collect();
    page.table(&["role", "path", "found", "sha256", "size [bytes]"], &rows);
    page.p("Copies of these files are in the package (vehicle.yaml, testcase.yaml and inputs/).", Some("note"));
}

/// Flattens `value` under `key` into (dotted key, text) rows.
fn flatten(key: &str, value: &Value, out: &mut Vec<(String, String)>) {
    match value {
        Value::Object(map) if !map.is_empty() => {
            for (k, v) in map {
                flatten(&format!("{key}.{k}"), v, out);
            }
        }
        other => out.push((key.to_string(), literal(other))),
    }
}

/// Every top-level figure of summary.json not shown elsewhere on the page
/// (trace shortfall, idle time, keys a newer program added...), as the
/// file spells it, so nothing in the summary is hidden from the reader.
pub(super) fn other_figures(page: &mut Page, s: &Value) {
    const ELSEWHERE: [&str; 5] = ["energy_breakdown_wh", "balance", "models", "inputs", "warnings"];
    let mut rows = Vec::new();
    for (key, value) in s.as_object().into_iter().flatten() {
        if super::headline::SHOWN.contains(&key.as_str()) || ELSEWHERE.contains(&key.as_str()) {
            continue;
        }
        flatten(key, value, &mut rows);
    }
    page.h2("Other figures of summary.json");
    let rows: Vec<Vec<Cell>> = rows.into_iter().map(|(k, v)| vec![Cell::code(&k), Cell::Num(v)]).collect();
    page.table(&["key", "value"], &rows);
}
