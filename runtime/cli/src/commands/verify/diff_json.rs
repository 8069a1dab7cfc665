//! summary.json of a package against its rerun, key by key: the first
//! difference (for "rerun differs") and every difference (the field
//! report for a package of another version).

use serde_json::Value;

/// One leaf of a JSON document: its key path and value.
type Leaf<'a> = (String, &'a Value);

/// A key whose value differs, or that only one document has.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldDiff {
    /// `energy_breakdown_wh.aero_wh`, `models[0].sha256`.
    pub path: String,
    /// In the package (`None`: only the rerun has it).
    pub old: Option<Value>,
    /// In the rerun (`None`: only the package has it).
    pub new: Option<Value>,
}

impl FieldDiff {
    /// (new − old) / |old| for two numbers with old ≠ 0.
    pub fn relative_change(&self) -> Option<f64> {
        let (a, b) = (self.old.as_ref()?.as_f64()?, self.new.as_ref()?.as_f64()?);
        (a != 0.0).then(|| (b - a) / a.abs())
    }

    /// One line: `path: OLD in the package, NEW rerun (+1.2e-3 relative)`.
    pub fn describe(&self) -> String {
        match (&self.old, &self.new) {
            (Some(o), Some(n)) => {
                let rel = self.relative_change().map_or(String::new(), |r| format!(" ({r:+.3e} relative)"));
                format!("{}: {} in the package, {} rerun{rel}", self.path, shown(o), shown(n))
            }
            (Some(o), None) => format!("{}: {} in the package, absent from the rerun", self.path, shown(o)),
            (None, Some(n)) => format!("{}: absent from the package, {} rerun", self.path, shown(n)),
            (None, None) => self.path.clone(),
        }
    }
}

/// A value as one short line of JSON.
fn shown(v: &Value) -> String {
    let s = v.to_string();
    if s.chars().count() > 120 {
        format!("{}…", s.chars().take(120).collect::<String>())
    } else {
        s
    }
}

/// The leaves of `v` in document order. An empty object or array is a
/// leaf of its own, so `[]` against `[1]` is seen.
fn leaves<'a>(v: &'a Value, path: &str, out: &mut Vec<Leaf<'a>>) {
    match v {
        Value::Object(m) if !m.is_empty() => {
            for (k, child) in m {
                let p = if path.is_empty() { k.clone() } else { format!("{path}.{k}") };
                leaves(child, &p, out);
            }
        }
        Value::Array(items) if !items.is_empty() => {
            for (i, child) in items.iter().enumerate() {
                leaves(child, &format!("{path}[{i}]"), out);
            }
        }
        other => out.push((path.to_string(), other)),
    }
}

/// Every differing key: the package's keys in its order, then keys only
/// the rerun has, in the rerun's order.
pub fn field_diffs(package: &Value, rerun: &Value) -> Vec<FieldDiff> {
    let (mut a, mut b) = (Vec::new(), Vec::new());
    leaves(package, "", &mut a);
    leaves(rerun, "", &mut b);
    let in_b: std::collections::HashMap<&str, &Value> = b.iter().map(|(p, v)| (p.as_str(), *v)).collect();
    let in_a: std::collections::HashSet<&str> = a.iter().map(|(p, _)| p.as_str()).collect();
    let mut out = Vec::new();
    for (p, old) in &a {
        match in_b.get(p.as_str()) {
            Some(new) if same(old, new) => {}
            new => out.push(FieldDiff { path: p.clone(), old: Some((*old).clone()), new: new.map(|n| (*n).clone()) }),
        }
    }
    for (p, new) in &b {
        if !in_a.contains(p.as_str()) {
            out.push(FieldDiff { path: p.clone(), old: None, new: Some((*new).clone()) });
        }
    }
    out
}

/// Equal as JSON values; `1.0` and `1` are the same number.
fn same(a: &Value, b: &Value) -> bool {
    match (a.as_f64(), b.as_f64()) {
        (Some(x), Some(y)) if a.is_number() && b.is_number() => x == y,
        _ => a == b,
    }
}

/// Where summary.json key order differs while every value agrees: the
/// first position whose key path is not the same in both.
pub fn first_order_difference(package: &Value, rerun: &Value) -> Option<String> {
    let (mut a, mut b) = (Vec::new(), Vec::new());
    leaves(package, "", &mut a);
    leaves(rerun, "", &mut b);
    let at = a.iter().zip(&b).position(|((p, _), (q, _))| p != q)?;
    Some(format!("key {} is `{}` in the package, `{}` rerun", at + 1, a[at].0, b[at].0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn the_first_difference_is_named_by_its_key_path_with_both_values() {
        let a = json!({"steps": 10, "energy_breakdown_wh": {"aero_wh": 1234.5, "rolling_wh": 10.0}, "models": [{"name": "x"}]});
        let b = json!({"steps": 10, "energy_breakdown_wh": {"aero_wh": 1234.6, "rolling_wh": 10.0}, "models": [{"name": "y"}]});
        let d = field_diffs(&a, &b);
        assert_eq!(d.len(), 2);
        assert_eq!(d[0].describe(), "energy_breakdown_wh.aero_wh: 1234.5 in the package, 1234.6 rerun (+8.100e-5 relative)");
        assert_eq!(d[1].path, "models[0].name");
        assert_eq!(d[1].relative_change(), None);
    }

    #[test]
    fn keys_in_one_document_only_are_reported_and_equal_numbers_are_equal() {
        let a = json!({"a": 1.0, "gone": [1, 2], "same": {}});
        let b = json!({"a": 1, "same": {}, "new": {"x": null}});
        let d = field_diffs(&a, &b);
        let lines: Vec<String> = d.iter().map(FieldDiff::describe).collect();
        assert_eq!(lines, ["gone[0]: 1 in the package, absent from the rerun", "gone[1]: 2 in the package, absent from the rerun", "new.x: absent from the package, null rerun"]);
        assert!(field_diffs(&a, &a).is_empty());
    }

    #[test]
    fn a_reordering_is_found_when_the_values_agree() {
        let a = json!({"x": 1, "y": 2});
        let b = json!({"y": 2, "x": 1});
        assert!(field_diffs(&a, &b).is_empty());
        assert_eq!(first_order_difference(&a, &b).unwrap(), "key 1 is `x` in the package, `y` rerun");
    }
}
