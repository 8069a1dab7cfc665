//! Reading figures out of the summary value: a missing or null figure
//! (JSON has no NaN, so a non-finite one is written null) reads as a dash,
//! never as a panic or a made-up zero.

use serde_json::Value;

pub(super) const MISSING: &str = "—";

/// A number at `key`, if it is one.
pub(super) fn num(v: &Value, key: &str) -> Option<f64> {
    v.get(key).and_then(Value::as_f64)
}

/// A number at `key` written by `fmt`, or a dash.
pub(super) fn figure(v: &Value, key: &str, fmt: fn(f64) -> String) -> String {
    num(v, key).map_or_else(|| MISSING.to_string(), fmt)
}

/// A string at `key`, or a dash.
pub(super) fn text(v: &Value, key: &str) -> String {
    v.get(key).and_then(Value::as_str).unwrap_or(MISSING).to_string()
}

/// Any value as summary.json spells it (strings without their quotes).
pub(super) fn literal(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}
