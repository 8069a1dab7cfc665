//! `params:` of a model slot (`battery:`, `hvac:`, `motor:`): per name, a
//! number or a table over one or two named, unit-carrying axes, given
//! inline or as a CSV file next to the vehicle file. A CSV table is an
//! input like a drive cycle: found by the same lookup rules, read with a
//! size cap, copied into the case package and hashed in its manifest.
//!
//! The section reader only checks that `params:` is a mapping; the entries
//! are read here, where the file system is at hand and each fault can be
//! located at its own key, list item or CSV line.

use crate::diag::{did_you_mean, excerpt, ConfigError, Diags};
use crate::files::{FileSource, InputFile};
use crate::schema::{compact, found, Check, FieldType};
use crate::yaml::{Key, Node, Pos, Value};
use serde_json::{json, Value as Json};
use std::path::Path;
pub use vehron_core::params::{ParamValue, Table, TableAxis};

/// A slot's parameters, in YAML order.
pub type ParamMap = Vec<(String, ParamValue)>;

/// Longest parameter or axis name, in characters.
pub const MAX_PARAM_NAME_CHARS: usize = 64;

const FORMS: &str = "a parameter is a number, an inline table (`axes:` and `values:`) or `{ csv: file.csv }`; see docs/writing-a-model.md";
const CSV_ROWS: &str = "axis[unit],value[unit]";
const SHAPE_RULE: &str = "a table has 1 or 2 axes, each with at least 2 finite, strictly increasing points, and one finite value per grid point";

/// The section reader's view of `params:`: a mapping (or nothing); its
/// entries are read by [`read_params`].
impl FieldType for ParamMap {
    fn schema_type() -> Json {
        json!("object")
    }
    fn from_node(node: &Node) -> Result<Self, String> {
        match &node.value {
            Value::Map(_) | Value::Null => Ok(Vec::new()),
            _ => Err(format!("expected a mapping of parameter names to numbers or tables, found {}", found(node))),
        }
    }
    fn check(&self, _: Check) -> Result<(), String> {
        Ok(())
    }
    fn to_json(&self) -> Json {
        params_json(self)
    }
    fn placeholder() -> Self {
        Vec::new()
    }
    fn schema_extra() -> Option<Json> {
        let numbers = json!({"type": "array", "items": {"type": "number"}});
        let axis = json!({
            "type": "object",
            "properties": {"name": {"type": "string", "pattern": NAME_PATTERN}, "unit": {"type": "string"}, "points": numbers},
            "required": ["name", "unit", "points"],
            "additionalProperties": false,
        });
        let inline = json!({
            "type": "object",
            "description": "A table: 1 or 2 axes; values are numbers (1-D) or one row per first-axis point (2-D)",
            "properties": {"axes": {"type": "array", "items": axis, "minItems": 1, "maxItems": 2}, "values": {"type": "array", "items": {"type": ["number", "array"]}}},
            "required": ["axes", "values"],
            "additionalProperties": false,
        });
        let csv =
            json!({"type": "object", "description": "A table CSV file, relative to the vehicle file", "properties": {"csv": {"type": "string"}}, "required": ["csv"], "additionalProperties": false});
        Some(json!({"propertyNames": {"pattern": NAME_PATTERN}, "additionalProperties": {"oneOf": [{"type": "number"}, inline, csv]}}))
    }
}

/// JSON Schema pattern of a parameter or axis name.
const NAME_PATTERN: &str = "^[a-z0-9_]{1,64}$";

/// Whether `name` may name a parameter or an axis: `[a-z0-9_]+`, at most
/// [`MAX_PARAM_NAME_CHARS`] characters (it reaches a model's `init` and
/// CSV headers, so it stays plain).
pub fn valid_param_name(name: &str) -> bool {
    !name.is_empty() && name.len() <= MAX_PARAM_NAME_CHARS && name.bytes().all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'_')
}

fn name_rule() -> String {
    format!("1 to {MAX_PARAM_NAME_CHARS} characters of a-z, 0-9 and _")
}

/// The JSON form of a parameter map, as the resolved YAML shows it: a
/// number, or the table itself (a CSV table is written out inline, so the
/// resolved file states the numbers the run used).
pub fn params_json(params: &[(String, ParamValue)]) -> Json {
    Json::Object(params.iter().map(|(k, v)| (k.clone(), value_json(v))).collect())
}

fn value_json(v: &ParamValue) -> Json {
    match v {
        ParamValue::Scalar(x) => json!(x),
        ParamValue::Table(t) => {
            let axes: Vec<Json> = t.axes.iter().map(|a| json!({"name": a.name, "unit": a.unit, "points": a.points})).collect();
            let values = match t.axes.get(1) {
                Some(cols) if !cols.points.is_empty() => json!(t.values.chunks(cols.points.len()).collect::<Vec<_>>()),
                _ => json!(t.values),
            };
            json!({"axes": axes, "values": values})
        }
    }
}

/// Where a slot's tables are read from.
pub(crate) struct ParamFiles<'a> {
    pub files: &'a dyn FileSource,
    pub base_dir: &'a Path,
}

/// Reads `params:` of the section `slot`, pushing each CSV table it names
/// onto `inputs`. Faults are reported into `d`; the map holds the good ones.
pub(crate) fn read_params(d: &mut Diags, section: Option<&Node>, slot: &str, src: &ParamFiles<'_>, inputs: &mut Vec<InputFile>) -> ParamMap {
    let Some((_, node)) = section.and_then(|s| crate::entry(s, &["params"])) else { return Vec::new() };
    // Anything but a mapping was reported by the section reader.
    let Value::Map(entries) = &node.value else { return Vec::new() };
    read_entries(d, entries, &format!("{slot}.params."), src, inputs)
}

/// A file holding one slot's parameters alone (`vehron model test
/// --params FILE`): a YAML mapping shaped as a vehicle slot's `params:`,
/// read by the same code, its CSV tables found relative to the file. The
/// map is in file order; `inputs` holds the tables it read.
pub fn parse_param_file(bytes: &[u8], display: &str, base_dir: &Path, files: &dyn FileSource) -> Result<(ParamMap, Vec<InputFile>), ConfigError> {
    let root = crate::parse_root(bytes, display, crate::yaml::Limits::default())?;
    // parse_root refuses anything but a mapping.
    let Value::Map(entries) = &root.value else { return Ok((Vec::new(), Vec::new())) };
    let mut d = Diags::new(display);
    let mut inputs = Vec::new();
    let map = read_entries(&mut d, entries, "", &ParamFiles { files, base_dir }, &mut inputs);
    d.finish()?;
    Ok((map, inputs))
}

/// The entries of a parameter mapping; `prefix` starts each YAML path.
fn read_entries(d: &mut Diags, entries: &[(Key, Node)], prefix: &str, src: &ParamFiles<'_>, inputs: &mut Vec<InputFile>) -> ParamMap {
    let mut out = Vec::new();
    for (key, value) in entries {
        let path = format!("{prefix}{}", excerpt(&key.name));
        if !valid_param_name(&key.name) {
            d.error(Some(key.pos), &path, format!("parameter name `{}` is not {}", excerpt(&key.name), name_rule()), Some("model parameters are named like `r0_ohm` or `ocv_v`".into()));
            continue;
        }
        if let Some(v) = read_value(d, key, value, &path, src, inputs) {
            out.push((key.name.clone(), v));
        }
    }
    out
}

fn read_value(d: &mut Diags, key: &Key, node: &Node, path: &str, src: &ParamFiles<'_>, inputs: &mut Vec<InputFile>) -> Option<ParamValue> {
    let table = match &node.value {
        Value::Number(x) if x.is_finite() => return Some(ParamValue::Scalar(*x)),
        Value::Number(x) => {
            d.error(Some(node.pos), path, format!("expected a finite number, found {}", compact(*x)), Some(FORMS.into()));
            return None;
        }
        Value::Map(entries) if entries.iter().any(|(k, _)| k.name == "csv") => csv_table(d, entries, path, src, inputs)?,
        Value::Map(entries) => inline_table(d, entries, node, path)?,
        _ => {
            d.error(Some(node.pos), path, format!("expected a number or a table, found {}", found(node)), Some(FORMS.into()));
            return None;
        }
    };
    if let Some(problem) = table.shape_problem() {
        d.error(Some(key.pos), path, problem, Some(SHAPE_RULE.into()));
        return None;
    }
    Some(ParamValue::Table(table))
}

/// Refuses keys of a table mapping other than `known`.
fn only_keys(d: &mut Diags, entries: &[(Key, Node)], known: &[&str], path: &str) -> bool {
    let mut ok = true;
    for (k, _) in entries.iter().filter(|(k, _)| !known.contains(&k.name.as_str())) {
        let hint = did_you_mean(&k.name, known.iter().copied()).map_or_else(|| format!("a table has only {}", crate::schema::quote_list(known)), |s| format!("did you mean `{s}`?"));
        d.error(Some(k.pos), &format!("{path}.{}", excerpt(&k.name)), format!("unknown key `{}`", excerpt(&k.name)), Some(hint));
        ok = false;
    }
    ok
}

fn get<'n>(entries: &'n [(Key, Node)], key: &str) -> Option<&'n Node> {
    entries.iter().find(|(k, _)| k.name == key).map(|(_, v)| v)
}

fn inline_table(d: &mut Diags, entries: &[(Key, Node)], node: &Node, path: &str) -> Option<Table> {
    if !only_keys(d, entries, &["axes", "values"], path) {
        return None;
    }
    let (Some(axes_node), Some(values_node)) = (get(entries, "axes"), get(entries, "values")) else {
        d.error(Some(node.pos), path, "a table needs both `axes:` and `values:`", Some(FORMS.into()));
        return None;
    };
    let axes_path = format!("{path}.axes");
    let Value::Seq(items) = &axes_node.value else {
        d.error(
            Some(axes_node.pos),
            &axes_path,
            format!("expected a list of axes, found {}", axes_node.type_name()),
            Some("`- { name: soc, unit: \"1\", points: [0.0, 0.5, 1.0] }`, one item per axis".into()),
        );
        return None;
    };
    let axes: Vec<TableAxis> = items.iter().enumerate().map(|(i, a)| read_axis(d, a, &format!("{axes_path}[{i}]"))).collect::<Option<_>>()?;
    let values = read_values(d, values_node, &format!("{path}.values"), &axes)?;
    Some(Table { axes, values })
}

fn read_axis(d: &mut Diags, node: &Node, path: &str) -> Option<TableAxis> {
    let Value::Map(entries) = &node.value else {
        d.error(Some(node.pos), path, format!("expected an axis mapping, found {}", node.type_name()), Some("an axis is `{ name: soc, unit: \"1\", points: [0.0, 1.0] }`".into()));
        return None;
    };
    if !only_keys(d, entries, &["name", "unit", "points"], path) {
        return None;
    }
    let text = |d: &mut Diags, key: &str| -> Option<String> {
        match get(entries, key).and_then(crate::choice::choice_text) {
            Some(t) => Some(t),
            None => {
                d.error(Some(node.pos), &format!("{path}.{key}"), format!("an axis needs `{key}:` (a text)"), Some("an axis is `{ name: soc, unit: \"1\", points: [0.0, 1.0] }`".into()));
                None
            }
        }
    };
    let (name, unit) = (text(d, "name")?, text(d, "unit")?);
    if !valid_param_name(&name) {
        d.error(Some(node.pos), &format!("{path}.name"), format!("axis name `{}` is not {}", excerpt(&name), name_rule()), Some("axes are named like `soc` or `temperature`".into()));
        return None;
    }
    if let Err(e) = crate::text_rules::check_text(&unit, false, crate::schema::MAX_NAME_CHARS, &[]) {
        d.error(
            Some(node.pos),
            &format!("{path}.unit"),
            format!("expected a unit of at most {} characters, no control characters, found {e}", crate::schema::MAX_NAME_CHARS),
            Some("write SI units such as `K`, `V`, or `1` for a fraction".into()),
        );
        return None;
    }
    let Some(points) = get(entries, "points") else {
        d.error(Some(node.pos), &format!("{path}.points"), "an axis needs `points:` (a list of numbers)", Some("`points: [0.0, 0.5, 1.0]`, strictly increasing".into()));
        return None;
    };
    let points = numbers(d, points, &format!("{path}.points"))?;
    Some(TableAxis { name, unit, points })
}

/// A list of numbers (finite or not: the shape check names a non-finite one).
fn numbers(d: &mut Diags, node: &Node, path: &str) -> Option<Vec<f64>> {
    let Value::Seq(items) = &node.value else {
        d.error(Some(node.pos), path, format!("expected a list of numbers, found {}", node.type_name()), Some("write `[0.0, 0.5, 1.0]`".into()));
        return None;
    };
    items
        .iter()
        .enumerate()
        .map(|(i, n)| match n.value {
            Value::Number(x) => Some(x),
            _ => {
                d.error(Some(n.pos), &format!("{path}[{i}]"), format!("expected a number, found {}", found(n)), Some("table points and values are plain numbers such as `0.5`".into()));
                None
            }
        })
        .collect()
}

/// `values:` of a 1-D table is a list of numbers; of a 2-D table, one row
/// (a list) per point of the first axis.
fn read_values(d: &mut Diags, node: &Node, path: &str, axes: &[TableAxis]) -> Option<Vec<f64>> {
    if axes.len() != 2 {
        return numbers(d, node, path);
    }
    let (rows_axis, cols_axis) = (&axes[0], &axes[1]);
    let Value::Seq(rows) = &node.value else { return numbers(d, node, path) };
    let mut out = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        let row_path = format!("{path}[{i}]");
        if !matches!(row.value, Value::Seq(_)) {
            d.error(
                Some(row.pos),
                &row_path,
                format!("expected a row (a list of numbers), found {}", found(row)),
                Some(format!("a 2-D table gives one row per `{}` point, each with one number per `{}` point", rows_axis.name, cols_axis.name)),
            );
            return None;
        }
        let values = numbers(d, row, &row_path)?;
        if values.len() != cols_axis.points.len() {
            d.error(
                Some(row.pos),
                &row_path,
                format!("row {} has {} values; axis `{}` has {} points", i + 1, values.len(), cols_axis.name, cols_axis.points.len()),
                Some(format!("each row holds one value per `{}` point", cols_axis.name)),
            );
            return None;
        }
        out.extend(values);
    }
    Some(out)
}

fn csv_table(d: &mut Diags, entries: &[(Key, Node)], path: &str, src: &ParamFiles<'_>, inputs: &mut Vec<InputFile>) -> Option<Table> {
    if !only_keys(d, entries, &["csv"], path) {
        return None;
    }
    let file_node = get(entries, "csv")?;
    let csv_path = format!("{path}.csv");
    let rel = match &file_node.value {
        Value::Str { text, .. } if crate::text_rules::check_text(text, true, crate::schema::MAX_PATH_CHARS, &[]).is_ok() => text.clone(),
        _ => {
            d.error(Some(file_node.pos), &csv_path, format!("expected a file path, found {}", found(file_node)), Some("`csv: r0_table.csv`, relative to the vehicle file's folder".into()));
            return None;
        }
    };
    let reference = crate::Reference {
        files: src.files,
        base_dir: src.base_dir,
        kind: "param_table",
        role: "param_table".into(),
        pos: Some(file_node.pos),
        yaml_path: &csv_path,
        hint: "relative paths are resolved against the vehicle file's folder",
    };
    reference.read_parsed(&rel, d, inputs, parse_table_csv)
}

/// `name[unit]` of a CSV header cell.
fn label(cell: &str) -> Option<(String, String)> {
    let (name, rest) = cell.trim().split_once('[')?;
    let unit = rest.strip_suffix(']')?;
    (valid_param_name(name) && !unit.contains(['[', ']'])).then(|| (name.to_string(), unit.to_string()))
}

/// Reads a table CSV: 1-D is two columns under `axis[unit],value[unit]`;
/// 2-D is a grid whose first header cell is `rows[unit]\columns[unit]`
/// followed by the column axis' points, then one row per row-axis point.
pub fn parse_table_csv(text: &str, file: &str) -> Result<Table, ConfigError> {
    crate::diag::refuse_binary(file, text, CSV_ROWS)?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text.lines().enumerate().map(|(i, l)| (i as u32 + 1, l.trim_end_matches('\r').trim())).filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let fail = |line: u32, message: String, hint: &str| ConfigError::single(file, Some(Pos { line, col: 1 }), "", message, Some(hint.to_string()));
    let layout = "1-D: `soc[1],ocv[V]` then rows `0.5,700`; 2-D: `temperature[K]\\soc[1],0.0,0.5,1.0` then rows `263.15,0.20,0.15,0.16`";
    let Some((header_line, header)) = lines.next() else {
        return Err(ConfigError::single(file, None, "", "the table file is empty", Some(layout.into())));
    };
    let cells: Vec<&str> = header.split(',').map(str::trim).collect();
    let mut axes = Vec::new();
    let columns = match cells[0].split_once('\\') {
        Some((rows, cols)) => {
            for cell in [rows, cols] {
                let (name, unit) = label(cell).ok_or_else(|| fail(header_line, format!("header cell `{}` is not `name[unit]`", excerpt(cell)), layout))?;
                axes.push(TableAxis { name, unit, points: Vec::new() });
            }
            let points =
                cells[1..].iter().map(|c| c.parse::<f64>().map_err(|_| fail(header_line, format!("column point `{}` is not a number", excerpt(c)), layout))).collect::<Result<Vec<f64>, _>>()?;
            axes[1].points = points;
            axes[1].points.len()
        }
        None => {
            if cells.len() != 2 || label(cells[1]).is_none() {
                return Err(fail(header_line, format!("unexpected header `{}`", excerpt(header)), layout));
            }
            let (name, unit) = label(cells[0]).ok_or_else(|| fail(header_line, format!("header cell `{}` is not `name[unit]`", excerpt(cells[0])), layout))?;
            axes.push(TableAxis { name, unit, points: Vec::new() });
            1
        }
    };
    let mut values = Vec::new();
    for (line_no, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != columns + 1 {
            return Err(fail(line_no, format!("expected {} cells, found {}", columns + 1, cells.len()), "every row is the row-axis point followed by one value per column"));
        }
        let nums: Vec<f64> = cells
            .iter()
            .map(|c| c.parse::<f64>().ok().filter(|x| x.is_finite()))
            .collect::<Option<_>>()
            .ok_or_else(|| fail(line_no, format!("`{}` has a cell that is not a finite number", excerpt(line)), layout))?;
        axes[0].points.push(nums[0]);
        values.extend_from_slice(&nums[1..]);
    }
    let table = Table { axes, values };
    match table.shape_problem() {
        Some(problem) => Err(fail(header_line, problem, SHAPE_RULE)),
        None => Ok(table),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_and_two_axis_csv_tables_read_row_major() {
        let t = parse_table_csv("soc[1],ocv[V]\n0.0,620\n0.5,700\n1.0,790\n", "t.csv").unwrap();
        assert_eq!((t.axes[0].name.as_str(), t.axes[0].unit.as_str(), t.values.clone()), ("soc", "1", vec![620.0, 700.0, 790.0]));
        let g = parse_table_csv("temperature[K]\\soc[1],0.0,0.5,1.0\n263.15,0.20,0.15,0.16\n298.15,0.10,0.08,0.09\n", "g.csv").unwrap();
        assert_eq!(g.axes[1].points, vec![0.0, 0.5, 1.0]);
        assert_eq!(g.values, vec![0.20, 0.15, 0.16, 0.10, 0.08, 0.09]);
    }

    #[test]
    fn csv_faults_name_the_line() {
        let e = parse_table_csv("soc[1],ocv[V]\n0.0,620\n0.5,x\n", "t.csv").unwrap_err().to_string();
        assert!(e.contains("t.csv:3:1: `0.5,x` has a cell that is not a finite number"), "{e}");
        let e = parse_table_csv("soc[1],ocv[V]\n0.5,620\n0.5,700\n", "t.csv").unwrap_err().to_string();
        assert!(e.contains("t.csv:1:1: axis `soc` is not strictly increasing at point 2"), "{e}");
        let e = parse_table_csv("soc,ocv\n0,1\n1,2\n", "t.csv").unwrap_err().to_string();
        assert!(e.contains("unexpected header `soc,ocv`"), "{e}");
    }

    #[test]
    fn names_are_plain_and_short() {
        assert!(valid_param_name("r0_ohm"));
        for bad in ["", "R0", "r0-ohm", "ocv v", &"x".repeat(65)] {
            assert!(!valid_param_name(bad), "{bad}");
        }
    }
}
