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
    out
}
