//! A case's values set into a base file's YAML tree, and the loader's
//! findings about them moved to the sweep file, where the values are
//! written.

use vehron_config::yaml::{Key, Node, Pos, Value};
use vehron_config::Diagnostic;

/// Sets the key at `path` (mapping keys from the root) to `value`,
/// making the mappings on the way when the file has none. Positions stay
/// in the base file's terms: a replaced value takes its key's position,
/// a new key and value their parent's, so no sweep-file line is ever
/// shown under the base file's name (findings about the value itself are
/// moved to the sweep file by [`relocate`]).
///
/// `Err` names the part of the path that is not a mapping.
pub fn set(root: &mut Node, path: &[String], value: Value) -> Result<(), String> {
    let (last, parents) = path.split_last().ok_or("the path is empty")?;
    let mut node = root;
    for (depth, name) in parents.iter().enumerate() {
        if node.value == Value::Null {
            node.value = Value::Map(Vec::new());
        }
        let parent_pos = node.pos;
        if !matches!(node.value, Value::Map(_)) {
            return Err(not_a_map(&path[..depth], node));
        }
        let Value::Map(entries) = &mut node.value else { unreachable!("checked just above") };
        let at = match entries.iter().position(|(k, _)| k.name == *name) {
            Some(i) => i,
            None => {
                entries.push((Key { name: name.clone(), pos: parent_pos }, Node { value: Value::Map(Vec::new()), pos: parent_pos }));
                entries.len() - 1
            }
        };
        node = &mut entries[at].1;
    }
    if node.value == Value::Null {
        node.value = Value::Map(Vec::new());
    }
    let parent_pos = node.pos;
    if !matches!(node.value, Value::Map(_)) {
        return Err(not_a_map(parents, node));
    }
    let Value::Map(entries) = &mut node.value else { unreachable!("checked just above") };
    match entries.iter_mut().find(|(k, _)| k.name == *last) {
        Some((k, v)) => *v = Node { value, pos: k.pos },
        None => entries.push((Key { name: last.clone(), pos: parent_pos }, Node { value, pos: parent_pos })),
    }
    Ok(())
}

fn not_a_map(path: &[String], node: &Node) -> String {
    let what = if path.is_empty() { "the file".to_string() } else { format!("`{}`", path.join(".")) };
    format!("{what} is {} at line {}, not a mapping of keys", node.type_name(), node.pos.line)
}

/// Where a case's value for one key of a base file comes from.
#[derive(Debug, Clone)]
pub struct Origin {
    /// The key in the base file, dotted (`battery.capacity_kwh`).
    pub key: String,
    /// The parameter's YAML path in the sweep file.
    pub sweep_path: String,
    /// Where this case's value is written in the sweep file.
    pub pos: Pos,
}

/// Moves every finding of `base` about a key a case set (or a key inside
/// it) to the sweep file, at the value's line, under the parameter's
/// path; the loader's message and hint stay. Findings about other keys
/// stay located in the base file.
pub fn relocate(diagnostics: &mut [Diagnostic], base: &str, sweep: &str, origins: &[Origin]) {
    for d in diagnostics.iter_mut().filter(|d| d.file == base) {
        let key = &d.yaml_path;
        let hit = origins.iter().find(|o| key == &o.key || (key.starts_with(&o.key) && key.as_bytes().get(o.key.len()) == Some(&b'.')));
        if let Some(o) = hit {
            d.file = sweep.to_string();
            d.pos = Some(o.pos);
            d.yaml_path = o.sweep_path.clone();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vehron_config::yaml::{parse, Limits};

    fn path(p: &str) -> Vec<String> {
        p.split('.').map(String::from).collect()
    }

    fn get<'n>(root: &'n Node, p: &str) -> &'n Node {
        vehron_config::entry(root, &p.split('.').collect::<Vec<_>>()).unwrap().1
    }

    #[test]
    fn values_replace_keys_or_join_their_section() {
        let mut root = parse("battery:\n  capacity_kwh: 60\nmotor:\n", Limits::default()).unwrap();
        set(&mut root, &path("battery.capacity_kwh"), Value::Number(70.0)).unwrap();
        set(&mut root, &path("battery.soc_min"), Value::Number(0.1)).unwrap();
        set(&mut root, &path("motor.peak_power_kw"), Value::Number(150.0)).unwrap();
        set(&mut root, &path("simulation.rate_divisors.thermal"), Value::Number(10.0)).unwrap();
        assert_eq!(get(&root, "battery.capacity_kwh").value, Value::Number(70.0));
        assert_eq!(get(&root, "battery.capacity_kwh").pos, Pos { line: 2, col: 3 });
        assert_eq!(get(&root, "battery.soc_min").pos, Pos { line: 2, col: 3 }, "a new key takes its section's position");
        assert_eq!(get(&root, "motor.peak_power_kw").value, Value::Number(150.0));
        assert_eq!(get(&root, "simulation.rate_divisors.thermal").value, Value::Number(10.0));
    }

    #[test]
    fn a_path_through_a_value_is_refused() {
        let mut root = parse("battery: [1, 2]\n", Limits::default()).unwrap();
        assert_eq!(set(&mut root, &path("battery.capacity_kwh"), Value::Null).unwrap_err(), "`battery` is a list at line 1, not a mapping of keys");
    }

    #[test]
    fn findings_about_a_set_key_move_to_the_sweep_file() {
        let mut diags = vehron_config::ConfigError::single("car.yaml", Some(Pos { line: 9, col: 17 }), "battery.capacity_kwh", "expected a number > 0, found -1", None).diagnostics;
        diags.extend(vehron_config::ConfigError::single("car.yaml", Some(Pos { line: 3, col: 3 }), "battery.capacity_kwh_x", "other", None).diagnostics);
        let origins = [Origin { key: "battery.capacity_kwh".into(), sweep_path: "sweep.parameters.battery.capacity_kwh".into(), pos: Pos { line: 6, col: 30 } }];
        relocate(&mut diags, "car.yaml", "s.yaml", &origins);
        assert_eq!(diags[0].to_string(), "error: s.yaml:6:30: sweep.parameters.battery.capacity_kwh: expected a number > 0, found -1");
        assert_eq!(diags[1].file, "car.yaml");
    }
}
