//! The models that ran: what each slot held, how often it ran, and for a
//! WebAssembly component its hash, signer and WIT package.

use super::fields::{literal, num, text, MISSING};
use crate::html::{escape, Cell, Page};
use crate::readme::figure as f;
use serde_json::Value;

/// A slot's signer as summary.json records it: absent (a built-in model,
/// or a program that records no signers), `null` (unsigned) or the key's
/// fingerprint and whether the signature held.
fn signer(m: &Value) -> Cell {
    match m.get("signer") {
        None => Cell::Text(MISSING.into()),
        Some(Value::Null) => Cell::Text("unsigned".into()),
        Some(sig) => {
            let valid = match sig.get("valid").and_then(Value::as_bool) {
                Some(true) => "signature valid",
                Some(false) => "signature INVALID",
                None => "signature not checked",
            };
            Cell::Html(format!("<code class=\"hash\">{}</code> ({valid})", escape(&text(sig, "fingerprint"))))
        }
    }
}

/// Who made it and under which licence, when the component says so.
fn made_by(m: &Value) -> String {
    match m.get("provenance").filter(|p| p.is_object()) {
        Some(p) => format!("{}, {}", text(p, "author"), text(p, "license")),
        None => MISSING.into(),
    }
}

pub(super) fn models(page: &mut Page, s: &Value) {
    page.h2("Models");
    let dt_s = num(s, "dt_s");
    let list = s.get("models").and_then(Value::as_array).cloned().unwrap_or_default();
    let rows: Vec<Vec<Cell>> = list
        .iter()
        .map(|m| {
            let every = match (num(m, "rate_divisor"), dt_s) {
                (Some(rd), Some(dt)) => f::every(rd, dt),
                _ => m.get("rate_divisor").map_or_else(|| MISSING.into(), literal),
            };
            let sha = m.get("sha256").and_then(Value::as_str).map_or(Cell::Text("built in".into()), Cell::hash);
            let wit = match (m.get("wit_package").and_then(Value::as_str), m.get("world").and_then(Value::as_str)) {
                (Some(p), Some(w)) => Cell::code(&format!("{p} / {w}")),
                (Some(p), None) => Cell::code(p),
                _ => Cell::Text(MISSING.into()),
            };
            vec![Cell::Text(text(m, "slot")), Cell::Text(text(m, "name")), Cell::Text(text(m, "version")), Cell::Text(text(m, "kind")), Cell::nowrap(&every), sha, signer(m), wit, Cell::Text(made_by(m))]
        })
        .collect();
    page.table(&["slot", "model", "version", "kind", "runs every", "sha256", "signer", "WIT package / world", "made by"], &rows);
}
