//! The README's YAML reference and the committed JSON Schemas are
//! generated; this fails when they drift. Regenerate with
//! `UPDATE_DOCS=1 cargo test -p vehron-config --test docs_in_sync`.

use std::path::Path;
use vehron_config::json_schema::*;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn check(path: &Path, expected: &str) {
    let current = std::fs::read_to_string(path).unwrap_or_default();
    if current != expected {
        if std::env::var_os("UPDATE_DOCS").is_some() {
            std::fs::write(path, expected).unwrap();
        } else {
            panic!("{} is out of date; run UPDATE_DOCS=1 cargo test -p vehron-config --test docs_in_sync", path.display());
        }
    }
}

#[test]
fn json_schemas_are_committed() {
    for (file, schema) in [("vehicle.schema.json", vehicle_schema()), ("testcase.schema.json", testcase_schema())] {
        check(&root().join("resources/schemas").join(file), &(serde_json::to_string_pretty(&schema).unwrap() + "\n"));
    }
}

#[test]
fn readme_yaml_reference_is_current() {
    let path = root().join("README.md");
    let readme = std::fs::read_to_string(&path).unwrap();
    let (start, end) = ("<!-- yaml-reference:start -->\n", "<!-- yaml-reference:end -->");
    let a = readme.find(start).expect("start marker") + start.len();
    let b = readme.find(end).expect("end marker");
    let expected = format!("{}{}{}", &readme[..a], markdown_reference(), &readme[b..]);
    check(&path, &expected);
}

/// The reference's "allowed" column follows the field's type: only
/// numeric fields talk about numbers.
#[test]
fn allowed_column_follows_the_field_type() {
    let sections = VEHICLE_FILE.iter().chain(TESTCASE_FILE).map(|s| (s.fields)());
    for f in sections.flatten() {
        let types = f.schema_type.to_string();
        let numeric = types.contains("number") || types.contains("integer");
        let allowed = f.allowed();
        let talks_numbers = allowed.replace("name: number", "").contains("number") || allowed.contains("fraction");
        assert_eq!(numeric, talks_numbers, "{}: {types} described as `{allowed}`", f.name);
        if types.contains("boolean") {
            assert_eq!(allowed, "`true` or `false`", "{}", f.name);
        }
    }
}
