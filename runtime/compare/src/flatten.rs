//! Trees (JSON values, YAML documents) as flat lists of key paths and
//! leaf values, so two trees compare key by key: `battery.capacity_kwh`,
//! `cycle.points[3]`. Keys keep the tree's order.

use crate::model::{Row, Val};
use serde_json::Value;
use vehron_config::yaml::{Node, Value as Yaml};

/// Leaves of a JSON value under `prefix` (empty: the root).
pub fn json(prefix: &str, v: &Value, out: &mut Vec<(String, Val)>) {
    match v {
        Value::Object(m) if !m.is_empty() => {
            for (k, child) in m {
                json(&join(prefix, k), child, out);
            }
        }
        Value::Array(items) if !items.is_empty() => {
            for (i, child) in items.iter().enumerate() {
                json(&format!("{prefix}[{i}]"), child, out);
            }
        }
        other => out.push((prefix.to_string(), json_leaf(other))),
    }
}

/// A JSON leaf as a value: numbers stay numbers.
pub fn json_leaf(v: &Value) -> Val {
    match v {
        Value::Number(n) => n.as_f64().map_or_else(|| Val::Text(n.to_string()), Val::Num),
        Value::String(s) => Val::Text(s.clone()),
        Value::Object(_) => Val::Text("{}".into()),
        Value::Array(_) => Val::Text("[]".into()),
        other => Val::Text(other.to_string()),
    }
}

/// Leaves of a YAML tree under `prefix`.
pub fn yaml(prefix: &str, node: &Node, out: &mut Vec<(String, Val)>) {
    match &node.value {
        Yaml::Map(entries) if !entries.is_empty() => {
            for (k, child) in entries {
                yaml(&join(prefix, &k.name), child, out);
            }
        }
        Yaml::Seq(items) if !items.is_empty() => {
            for (i, child) in items.iter().enumerate() {
                yaml(&format!("{prefix}[{i}]"), child, out);
            }
        }
        Yaml::Map(_) => out.push((prefix.into(), Val::Text("{}".into()))),
        Yaml::Seq(_) => out.push((prefix.into(), Val::Text("[]".into()))),
        Yaml::Null => out.push((prefix.into(), Val::Text("null".into()))),
        Yaml::Bool(b) => out.push((prefix.into(), Val::Text(b.to_string()))),
        Yaml::Number(x) => out.push((prefix.into(), Val::Num(*x))),
        Yaml::Str { text, .. } => out.push((prefix.into(), Val::Text(text.clone()))),
    }
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

/// Rows from one flat list per package (`None`: the package has no such
/// tree): the union of keys, one value per package. A key only a later
/// package has is placed after that package's previous key, so a
/// model's extra parameters sit beside the ones the baseline has.
pub fn rows(per_package: &[Option<Vec<(String, Val)>>]) -> Vec<Row> {
    let mut keys: Vec<&str> = Vec::new();
    for list in per_package.iter().flatten() {
        let mut at = 0;
        for (k, _) in list {
            match keys.iter().position(|x| x == k) {
                Some(p) => at = p + 1,
                None => {
                    keys.insert(at, k);
                    at += 1;
                }
            }
        }
    }
    let lookups: Vec<Option<std::collections::HashMap<&str, &Val>>> = per_package.iter().map(|l| l.as_ref().map(|l| l.iter().map(|(k, v)| (k.as_str(), v)).collect())).collect();
    keys.iter().map(|k| Row { key: k.to_string(), values: lookups.iter().map(|m| m.as_ref().and_then(|m| m.get(k)).map(|v| (*v).clone())).collect() }).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Kind, Section};

    fn tree(text: &str) -> Vec<(String, Val)> {
        let node = vehron_config::yaml::parse(text, Default::default()).unwrap();
        let mut out = Vec::new();
        yaml("", &node, &mut out);
        out
    }

    #[test]
    fn two_configurations_differ_at_the_changed_keys_only() {
        let a = tree("battery:\n  capacity_kwh: 84\n  model: rint\nlist: [1, 2]\nonly_a: x\n");
        let b = tree("battery:\n  capacity_kwh: 70\n  model: rint\nlist: [1, 3]\n");
        let s = Section::new("config", "Config", Kind::Differences, rows(&[Some(a), Some(b)]));
        let keys: Vec<&str> = s.rows.iter().map(|r| r.key.as_str()).collect();
        assert_eq!(keys, ["battery.capacity_kwh", "list[1]", "only_a"]);
        assert_eq!(s.rows[0].values, [Some(Val::Num(84.0)), Some(Val::Num(70.0))]);
        assert_eq!(s.rows[2].values, [Some(Val::Text("x".into())), None], "a key one side lacks");
        assert_eq!(s.same, 2, "battery.model and list[0]");
    }

    #[test]
    fn a_key_only_a_later_package_has_sits_beside_its_neighbours() {
        let a = tree("m:\n  name: x\n  kind: native\nz: 1\n");
        let b = tree("m:\n  name: y\n  extra: 2\n  kind: wasm\nz: 1\n");
        let keys: Vec<String> = rows(&[Some(a), Some(b)]).into_iter().map(|r| r.key).collect();
        assert_eq!(keys, ["m.name", "m.extra", "m.kind", "z"]);
    }

    #[test]
    fn a_missing_tree_lacks_every_key() {
        let a = tree("k: 1\n");
        let r = rows(&[Some(a), None]);
        assert_eq!(r[0].values, [Some(Val::Num(1.0)), None]);
    }

    #[test]
    fn json_leaves_keep_numbers_and_order() {
        let v: Value = serde_json::from_str(r#"{"b":{"y":2,"x":"s"},"a":[true,null],"e":{}}"#).unwrap();
        let mut out = Vec::new();
        json("", &v, &mut out);
        let keys: Vec<&str> = out.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(keys, ["b.y", "b.x", "a[0]", "a[1]", "e"]);
        assert_eq!(out[0].1, Val::Num(2.0));
        assert_eq!(out[2].1, Val::Text("true".into()));
    }
}
