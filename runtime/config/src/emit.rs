//! Writes a JSON value as block YAML: used for `*_resolved.yaml`, where
//! every default is filled in. Keys keep their declared order; strings
//! are quoted whenever a plain scalar could be read back as something else.

use serde_json::Value;
use std::fmt::Write;

/// A field of a resolved config that names a file read as `role`
/// (`section.key`), as [`VehicleConfig::file_fields`](crate::VehicleConfig::file_fields) lists them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FileField {
    pub section: &'static str,
    pub key: &'static str,
    /// The role of the input the field's file was recorded under.
    pub role: &'static str,
}

/// Points each of `fields` in `resolved` at the copy `copy_of(role)`
/// names (a path relative to the resolved file, e.g. `inputs/x.wasm`), so
/// a case package's resolved files run with nothing outside the package.
/// A field whose role has no copy keeps the path the user wrote.
pub fn point_at_copies(resolved: &mut Value, fields: &[FileField], copy_of: &dyn Fn(&str) -> Option<String>) {
    for f in fields {
        if let Some(copy) = copy_of(f.role) {
            if let Some(section) = resolved.get_mut(f.section).and_then(Value::as_object_mut) {
                section.insert(f.key.to_string(), Value::String(copy));
            }
        }
    }
}

pub fn to_yaml(value: &Value) -> String {
    let mut out = String::new();
    match value {
        Value::Object(m) if !m.is_empty() => write_map(&mut out, m, 0),
        other => {
            out.push_str(&scalar(other));
            out.push('\n');
        }
    }
    out
}

fn write_map(out: &mut String, m: &serde_json::Map<String, Value>, indent: usize) {
    for (k, v) in m {
        let pad = " ".repeat(indent);
        match v {
            Value::Object(child) if !child.is_empty() => {
                let _ = writeln!(out, "{pad}{}:", key(k));
                write_map(out, child, indent + 2);
            }
            Value::Array(items) if !items.is_empty() => {
                let _ = writeln!(out, "{pad}{}:", key(k));
                for item in items {
                    match item {
                        Value::Object(child) if !child.is_empty() => {
                            let _ = writeln!(out, "{pad}  -");
                            write_map(out, child, indent + 4);
                        }
                        other => {
                            let _ = writeln!(out, "{pad}  - {}", scalar(other));
                        }
                    }
                }
            }
            other => {
                let _ = writeln!(out, "{pad}{}: {}", key(k), scalar(other));
            }
        }
    }
}

fn key(k: &str) -> String {
    if k.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.') && !k.is_empty() {
        k.to_owned()
    } else {
        quote(k)
    }
}

fn scalar(v: &Value) -> String {
    match v {
        Value::Null => "null".into(),
        Value::Bool(b) => b.to_string(),
        Value::Number(n) => match n.as_f64() {
            Some(x) if x.is_finite() && x.fract() == 0.0 && x.abs() < 1e15 && n.is_f64() => format!("{x:.1}"),
            _ => n.to_string(),
        },
        Value::String(s) => quote(s),
        // Only lists inside lists get here (the rows of a 2-D table): flow style.
        Value::Array(items) => format!("[{}]", items.iter().map(scalar).collect::<Vec<_>>().join(", ")),
        Value::Object(_) => "{}".into(),
    }
}

fn quote(s: &str) -> String {
    let mut q = String::with_capacity(s.len() + 2);
    q.push('"');
    for c in s.chars() {
        match c {
            '"' => q.push_str("\\\""),
            '\\' => q.push_str("\\\\"),
            '\n' => q.push_str("\\n"),
            '\t' => q.push_str("\\t"),
            c if c.is_control() => {
                let _ = write!(q, "\\u{:04x}", c as u32);
            }
            c => q.push(c),
        }
    }
    q.push('"');
    q
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn nested_maps_lists_and_quoting() {
        let v = json!({"vehicle": {"name": "Car: \"A\"", "mass_kg": 1600.0, "ratio": 3.45, "n": 2, "tags": ["a", "b"], "none": null, "empty": {}}});
        assert_eq!(to_yaml(&v), "vehicle:\n  name: \"Car: \\\"A\\\"\"\n  mass_kg: 1600.0\n  ratio: 3.45\n  n: 2\n  tags:\n    - \"a\"\n    - \"b\"\n  none: null\n  empty: {}\n");
        assert_eq!(to_yaml(&json!({"values": [[0.2, 1.0], [0.1, 2.0]]})), "values:\n  - [0.2, 1.0]\n  - [0.1, 2.0]\n");
    }

    #[test]
    fn file_fields_point_at_their_copies_and_others_stay() {
        let mut v = json!({"route": {"mode": "drive_cycle", "drive_cycle_file": "../drive_cycles/x.csv"}, "motor": {"map_file": "m.csv"}});
        let fields = [FileField { section: "route", key: "drive_cycle_file", role: "drive_cycle" }, FileField { section: "motor", key: "map_file", role: "motor_map" }];
        point_at_copies(&mut v, &fields, &|role| (role == "drive_cycle").then(|| "inputs/x.csv".to_string()));
        assert_eq!(v["route"]["drive_cycle_file"], "inputs/x.csv");
        assert_eq!(v["motor"]["map_file"], "m.csv");
    }
}
