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

pub fn vehicle_schema() -> Json {
    let mut props = serde_json::Map::new();
    type Section<'a> = (&'a str, &'a str, Vec<FieldSpec>, &'a [(&'a str, &'a str)]);
    let sections: Vec<Section> = vec![
        ("vehicle", "Body and driveline", Body::fields(), &[]),
        ("battery", "Traction battery and its model", Battery::fields(), &[]),
        ("motor", "Motor envelope, efficiency, inverter and regen path", Motor::fields(), &[]),
        ("tyre", "Rolling resistance", Tyre::fields(), &[]),
        ("hvac", "Cabin and HVAC", Hvac::fields(), HVAC_INERT),
        ("charging", "Charger capability", Charging::fields(), &[]),
        ("aux_loads", "Constant auxiliary loads", AuxLoads::fields(), &[]),
        ("thermal", "Thermal trend constants", Thermal::fields(), THERMAL_INERT),
    ];
    for (name, desc, fields, inert) in sections {
        props.insert(name.into(), object_schema(desc, &fields, inert_props(inert)));
    }
    for (k, why) in SECTION_INERT {
        props.insert((*k).into(), json!({"description": format!("Accepted for VEHRON files; has no effect: {why}")}));
    }
    root("VEHRON vehicle", props, &["vehicle", "battery", "motor"])
}

pub fn testcase_schema() -> Json {
    let mut props = serde_json::Map::new();
    props.insert("testcase".into(), object_schema("Identity", &Identity::fields(), vec![]));
    props.insert("environment".into(), object_schema("Ambient conditions", &Environment::fields(), vec![]));
    props.insert("route".into(), object_schema("Route or drive cycle", &Route::fields(), vec![]));
    props.insert("payload".into(), object_schema("Passengers and cargo", &Payload::fields(), vec![]));
    let rates = object_schema("Master steps between module steps", &RateDivisors::fields(), vec![]);
    props.insert("simulation".into(), object_schema("Clock and limits", &Simulation::fields(), vec![("rate_divisors", rates)]));
    props.insert("charging".into(), object_schema("Plug-in window", &ChargingUse::fields(), vec![]));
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
    let vehicle: Vec<(&str, Vec<FieldSpec>)> = vec![
        ("vehicle", Body::fields()),
        ("battery", Battery::fields()),
        ("motor", Motor::fields()),
        ("tyre", Tyre::fields()),
        ("hvac", Hvac::fields()),
        ("charging", Charging::fields()),
        ("aux_loads", AuxLoads::fields()),
        ("thermal", Thermal::fields()),
    ];
    let testcase: Vec<(&str, Vec<FieldSpec>)> = vec![
        ("testcase", Identity::fields()),
        ("environment", Environment::fields()),
        ("route", Route::fields()),
        ("payload", Payload::fields()),
        ("simulation", Simulation::fields()),
        ("simulation.rate_divisors", RateDivisors::fields()),
        ("charging", ChargingUse::fields()),
    ];
    for (file, sections) in [("Vehicle file", vehicle), ("Testcase file", testcase)] {
        out.push_str(&format!("### {file}\n\n"));
        for (name, fields) in sections {
            out.push_str(&format!("`{name}:`\n\n| key | unit | default | allowed | meaning |\n|---|---|---|---|---|\n"));
            for f in fields {
                let default = match &f.default {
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
