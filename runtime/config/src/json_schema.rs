//! JSON Schema (Draft 7) of the vehicle and testcase files, generated from
//! the same field declarations the reader uses. yaml-language-server and
//! VS Code use it for completion and checking.

use crate::schema::{object_schema, FieldSpec};
use crate::testcase::*;
use crate::vehicle::*;
use serde_json::{json, Value as Json};

fn inert_props(items: &[(&str, &str)]) -> Vec<(&'static str, Json)> {
    items.iter().map(|(k, why)| (leak(k), json!({"description": format!("Accepted for VEHRON files; has no effect: {why}")}))).collect()
}

// Schema generation runs once per process; leaking the few key names
// keeps `object_schema` simple.
fn leak(s: &str) -> &'static str {
    Box::leak(s.to_owned().into_boxed_str())
}

/// One section of a config file as the generated documents see it.
pub struct SectionDecl {
    /// YAML path of the section (`simulation.rate_divisors` is nested).
    pub name: &'static str,
    /// Its title in the JSON Schema.
    pub title: &'static str,
    pub fields: fn() -> Vec<FieldSpec>,
    /// Keys VEHRON files carry there that load with a warning.
    pub inert: &'static [(&'static str, &'static str)],
}

const fn decl(name: &'static str, title: &'static str, fields: fn() -> Vec<FieldSpec>, inert: &'static [(&'static str, &'static str)]) -> SectionDecl {
    SectionDecl { name, title, fields, inert }
}

/// The vehicle file's sections, in file order: the one list the schema,
/// the README reference and their tests walk.
pub const VEHICLE_FILE: &[SectionDecl] = &[
    decl("vehicle", "Body and driveline", Body::fields, &[]),
    decl("battery", "Traction battery and its model", Battery::fields, &[]),
    decl("motor", "Motor envelope, efficiency, inverter and regen path", Motor::fields, &[]),
    decl("tyre", "Rolling resistance", Tyre::fields, &[]),
    decl("hvac", "Cabin and HVAC", Hvac::fields, HVAC_INERT),
    decl("charging", "Charger capability", Charging::fields, &[]),
    decl("aux_loads", "Constant auxiliary loads", AuxLoads::fields, &[]),
    decl("thermal", "Thermal trend constants", Thermal::fields, THERMAL_INERT),
    decl("road_load", "Aero and rolling force model", RoadLoad::fields, &[]),
];

/// The testcase file's sections, in file order (`simulation.rate_divisors`
/// nests inside `simulation`).
pub const TESTCASE_FILE: &[SectionDecl] = &[
    decl("testcase", "Identity", Identity::fields, &[]),
    decl("environment", "Ambient conditions", Environment::fields, &[]),
    decl("route", "Route or drive cycle", Route::fields, &[]),
    decl("payload", "Passengers and cargo", Payload::fields, &[]),
    decl("simulation", "Clock and limits", Simulation::fields, &[]),
    decl("simulation.rate_divisors", "Master steps between module steps", RateDivisors::fields, &[]),
    decl("charging", "Plug-in window", ChargingUse::fields, &[]),
];

/// The JSON Schema properties of a file's sections, nested ones inside
/// their parent.
fn section_props(file: &[SectionDecl]) -> serde_json::Map<String, Json> {
    // Children are built before their parent takes them in.
    let mut built: std::collections::HashMap<&str, Json> = std::collections::HashMap::new();
    for s in file.iter().rev() {
        let mut extra = inert_props(s.inert);
        for c in file {
            if let Some(child) = c.name.strip_prefix(s.name).and_then(|r| r.strip_prefix('.')) {
                extra.extend(built.remove(c.name).map(|schema| (child, schema)));
            }
        }
        built.insert(s.name, object_schema(s.title, &(s.fields)(), extra));
    }
    file.iter().filter_map(|s| built.remove(s.name).map(|schema| (s.name.to_string(), schema))).collect()
}

pub fn vehicle_schema() -> Json {
    let mut props = section_props(VEHICLE_FILE);
    for (k, why) in SECTION_INERT {
        props.insert((*k).into(), json!({"description": format!("Accepted for VEHRON files; has no effect: {why}")}));
    }
    props.insert(crate::trust::TRUSTED_SIGNERS.into(), crate::trust::trusted_signers_schema());
    root("VEHRON vehicle", props, &["vehicle", "battery", "motor"])
}

pub fn testcase_schema() -> Json {
    let mut props = section_props(TESTCASE_FILE);
    for (k, why) in OUTPUTS_INERT {
        props.insert((*k).into(), json!({"description": format!("Accepted for VEHRON files; has no effect: {why}")}));
    }
    root("VEHRON testcase", props, &["testcase", "route"])
}

fn root(title: &str, props: serde_json::Map<String, Json>, required: &[&str]) -> Json {
    json!({
        "$schema": "http://json-schema.org/draft-07/schema#",
        "title": title,
        "type": "object",
        "properties": props,
        "required": required,
        "additionalProperties": false,
    })
}

/// The YAML reference as Markdown tables, one per section, from the same
/// declarations; embedded in README.md and kept in sync by a test.
pub fn markdown_reference() -> String {
    let mut out = String::new();
    for (file, sections) in [("Vehicle file", VEHICLE_FILE), ("Testcase file", TESTCASE_FILE)] {
        out.push_str(&format!("### {file}\n\n"));
        if file == "Vehicle file" {
            out.push_str(crate::trust::TRUSTED_SIGNERS_REFERENCE);
        }
        for s in sections {
            let (name, fields) = (s.name, (s.fields)());
            out.push_str(&format!("`{name}:`\n\n| key | unit | default | allowed | meaning |\n|---|---|---|---|---|\n"));
            for f in fields {
                let default = match &f.default {
                    None if f.derived => "derived".to_string(),
                    None => "**required**".to_string(),
                    Some(Json::Null) => "–".to_string(),
                    Some(v) => format!("`{v}`"),
                };
                let unit = if f.unit.is_empty() { String::new() } else { f.unit.replace('*', "·") };
                // A `|` in a description would end the table cell.
                out.push_str(&format!("| `{}` | {unit} | {default} | {} | {} |\n", f.name, f.allowed(), f.doc.replace('|', "\\|")));
            }
            out.push('\n');
        }
    }
    out.push_str(TABLE_PARAMETERS);
    out
}

/// How `params:` takes tables, for the reference (the reader is `params.rs`).
const TABLE_PARAMETERS: &str = "### Table parameters

`params:` of `battery:`, `hvac:` and `motor:` gives each key (1 to 64 characters of `a-z`, `0-9`, `_`) a number, or a table over one or two named axes with units:

```yaml
params:
  c1_f: 9000                          # a number
  ocv_v:                              # 1-D, inline
    axes:
      - { name: soc, unit: \"1\", points: [0.0, 0.5, 1.0] }
    values: [620.0, 700.0, 790.0]
  r0_ohm:                             # 2-D, inline: one row per point of the first axis
    axes:
      - { name: temperature, unit: K, points: [263.15, 298.15] }
      - { name: soc, unit: \"1\", points: [0.0, 0.5, 1.0] }
    values: [[0.20, 0.15, 0.16], [0.10, 0.08, 0.09]]
  r0_hot_ohm: { csv: r0_table.csv }   # a CSV file, relative to the vehicle file's folder
```

A table CSV (at most 8 MiB; `#` lines and blank lines are skipped) is, for 1-D, two columns under the header `soc[1],ocv[V]` (axis `name[unit]`, value `name[unit]`), one row per point; for 2-D, a grid whose first header cell is `temperature[K]\\soc[1]` followed by the second axis' points, then one row per first-axis point (`263.15,0.20,0.15,0.16`). Every axis needs at least 2 finite, strictly increasing points and the table one finite value per grid point. A CSV table is copied into the case package's `inputs/` and hashed in its manifest; `*_resolved.yaml` writes every table inline.

The native `rint` and `ecm_2rc` packs read these tables from `battery.params` in place of their scalars, over `soc` [\"1\"], `temperature` [\"K\"] (the pack temperature) or `temperature` then `soc`, linear or bilinear and held at the grid's edges (never extrapolated): `ocv_table_v` and `r0_table_ohm` (both), `r1_table_ohm`, `c1_table_f`, `r2_table_ohm`, `c2_table_f` (ecm_2rc), `max_charge_power_table_w` / `max_discharge_power_table_w` and `max_charge_current_table_a` / `max_discharge_current_table_a` (both; the current tables lower the C-rate limits), which cap what the pack states it can take and give each window, so they limit regen, charging and traction. Any other name, or a number, is refused for a native pack.

";
