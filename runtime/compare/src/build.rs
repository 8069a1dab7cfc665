//! From packages to sections: which summary keys go where, models and
//! inputs matched by slot and role, configurations key by key.
//!
//! Keys are taken generically: a key only some packages have shows `—`
//! for the others, and a key this version does not know (a newer
//! package's) still lands in a section, so nothing is hidden.

use crate::flatten;
use crate::model::{Kind, Row, Section, Val};
use crate::package::Package;
use serde_json::Value;

/// The headline figures, in this order; every other top-level scalar of
/// summary.json follows them in the file's order.
pub const HEADLINE: [&str; 19] = [
    "distance_km",
    "sim_time_s",
    "energy_wh",
    "kwh_per_100km",
    "wall_energy_wh",
    "kwh_per_100km_wall",
    "soc_initial",
    "soc_final",
    "soc_drop",
    "regen_wh",
    "ambient_temp_c",
    "battery_temp_c",
    "motor_temp_c",
    "coolant_temp_c",
    "cabin_temp_c",
    "stop_reason",
    "steps",
    "dt_s",
    "record_stride",
];

/// Top-level arrays matched entry by entry under a key field.
const KEYED: [(&str, &str, &str); 2] = [("models", "slot", "Models (by slot)"), ("inputs", "role", "Inputs (by role)")];

/// One compared package as the outputs name it.
#[derive(Debug, Clone)]
pub struct Labelled {
    /// `A`, `B`, ... (the baseline is `A`).
    pub label: String,
    pub name: String,
    pub path: String,
    pub vehicle: String,
    pub testcase: String,
}

/// The whole comparison.
#[derive(Debug, Clone)]
pub struct Comparison {
    pub packages: Vec<Labelled>,
    pub sections: Vec<Section>,
    /// Said on stderr and in every output: different testcases, dt, ...
    pub warnings: Vec<String>,
}

/// `A`..`Z`, then `P27`, `P28`, ...
pub fn label(i: usize) -> String {
    if i < 26 {
        char::from(b'A' + i as u8).to_string()
    } else {
        format!("P{}", i + 1)
    }
}

pub fn compare(packages: &[Package]) -> Comparison {
    let labelled = packages
        .iter()
        .enumerate()
        .map(|(i, p)| Labelled { label: label(i), name: p.name.clone(), path: p.path.display().to_string(), vehicle: p.text("vehicle_name").into(), testcase: p.text("testcase_name").into() })
        .collect();
    let mut sections = vec![headline(packages)];
    sections.extend(objects(packages));
    for (key, field, title) in KEYED {
        sections.push(keyed(packages, key, field, title));
    }
    sections.extend(other_arrays(packages));
    sections.push(config(packages, "vehicle_config", "Vehicle configuration (vehicle_resolved.yaml)", |p| p.vehicle.as_ref(), "vehicle_resolved.yaml"));
    sections.push(config(packages, "testcase_config", "Testcase configuration (testcase_resolved.yaml)", |p| p.testcase.as_ref(), "testcase_resolved.yaml"));
    Comparison { packages: labelled, sections, warnings: warnings(packages) }
}

/// Keys of the top-level entries of `pred`'s kind, the union in first-seen order.
fn top_keys(packages: &[Package], pred: impl Fn(&Value) -> bool) -> Vec<String> {
    let mut keys: Vec<String> = Vec::new();
    for p in packages {
        for (k, v) in &p.summary {
            if pred(v) && !keys.contains(k) {
                keys.push(k.clone());
            }
        }
    }
    keys
}

fn is_scalar(v: &Value) -> bool {
    !matches!(v, Value::Object(_) | Value::Array(_))
}

fn headline(packages: &[Package]) -> Section {
    let mut keys: Vec<String> = HEADLINE.iter().map(|k| k.to_string()).collect();
    for k in top_keys(packages, is_scalar) {
        // The names head every output already (the legend).
        if !keys.contains(&k) && k != "vehicle_name" && k != "testcase_name" {
            keys.push(k);
        }
    }
    let rows = keys
        .into_iter()
        .filter(|k| packages.iter().any(|p| p.get(k).is_some()))
        .map(|k| {
            let values = packages.iter().map(|p| p.get(&k).filter(|v| is_scalar(v)).map(flatten::json_leaf)).collect();
            Row { key: k, values }
        })
        .collect();
    Section::new("headline", "Headline figures", Kind::Figures, rows)
}

/// One figures section per top-level object (`energy_breakdown_wh`,
/// `balance`, `trace_shortfall`, and any a newer package adds).
fn objects(packages: &[Package]) -> Vec<Section> {
    top_keys(packages, Value::is_object)
        .into_iter()
        .map(|key| {
            let lists: Vec<Option<Vec<(String, Val)>>> = packages
                .iter()
                .map(|p| {
                    p.get(&key).filter(|v| v.is_object()).map(|v| {
                        let mut out = Vec::new();
                        flatten::json("", v, &mut out);
                        out
                    })
                })
                .collect();
            let title = match key.as_str() {
                "energy_breakdown_wh" => "Energy budget (Wh, energy_breakdown_wh)".to_string(),
                "balance" => "Balance residuals (relative)".to_string(),
                "trace_shortfall" => "Trace shortfall (trace_shortfall)".to_string(),
                _ => key.clone(),
            };
            Section::new(&key, &title, Kind::Figures, flatten::rows(&lists))
        })
        .collect()
}

/// Entries of array `key` matched by their `field` (a repeated one gets
/// `#2`, `#3`), every other field compared; only differences are kept.
fn keyed(packages: &[Package], key: &str, field: &str, title: &str) -> Section {
    let lists: Vec<Option<Vec<(String, Val)>>> = packages
        .iter()
        .map(|p| {
            let items = p.get(key)?.as_array()?;
            let mut out = Vec::new();
            let mut names: Vec<String> = Vec::new();
            for item in items {
                let base = item.get(field).and_then(Value::as_str).unwrap_or("?").to_string();
                let n = names.iter().filter(|x| **x == base).count();
                let name = if n == 0 { base.clone() } else { format!("{base}#{}", n + 1) };
                names.push(base);
                let mut fields = item.clone();
                if let Value::Object(m) = &mut fields {
                    m.shift_remove(field);
                }
                flatten::json(&name, &fields, &mut out);
            }
            Some(out)
        })
        .collect();
    let all = flatten::rows(&lists);
    // Entries (slots, roles) equal in every package, for the note.
    let mut same_entries: Vec<String> = Vec::new();
    for r in &all {
        let entry = r.key.split(['.', '[']).next().unwrap_or("").to_string();
        if !same_entries.contains(&entry) && all.iter().filter(|o| o.key.split(['.', '[']).next() == Some(entry.as_str())).all(Row::all_same) {
            same_entries.push(entry);
        }
    }
    let mut s = Section::new(key, title, Kind::Differences, all);
    if !same_entries.is_empty() {
        s.notes.push(format!("the same in every package: {}", same_entries.join(", ")));
    }
    missing_notes(&mut s, packages, |p| p.get(key).is_some_and(Value::is_array), &format!("no `{key}` in summary.json"));
    s
}

/// Top-level arrays other than models and inputs (`warnings`, ...).
fn other_arrays(packages: &[Package]) -> Vec<Section> {
    top_keys(packages, Value::is_array)
        .into_iter()
        .filter(|k| !KEYED.iter().any(|(key, _, _)| key == k))
        .map(|key| {
            let lists: Vec<Option<Vec<(String, Val)>>> = packages
                .iter()
                .map(|p| {
                    let mut out = Vec::new();
                    flatten::json(&key, p.get(&key)?, &mut out);
                    Some(out.into_iter().filter(|(k, _)| k != &key).collect())
                })
                .collect();
            Section::new(&key, &key, Kind::Differences, flatten::rows(&lists))
        })
        .collect()
}

fn config(packages: &[Package], id: &str, title: &str, tree: impl Fn(&Package) -> Option<&vehron_config::yaml::Node>, file: &str) -> Section {
    let lists: Vec<Option<Vec<(String, Val)>>> = packages
        .iter()
        .map(|p| {
            tree(p).map(|n| {
                let mut out = Vec::new();
                flatten::yaml("", n, &mut out);
                out
            })
        })
        .collect();
    let mut s = Section::new(id, title, Kind::Differences, flatten::rows(&lists));
    missing_notes(&mut s, packages, |p| tree(p).is_some(), &format!("no {file}"));
    s
}

fn missing_notes(s: &mut Section, packages: &[Package], has: impl Fn(&Package) -> bool, what: &str) {
    for (i, p) in packages.iter().enumerate() {
        if !has(p) {
            s.notes.push(format!("{}: {what}", label(i)));
        }
    }
}

/// What makes a comparison less like for like.
fn warnings(packages: &[Package]) -> Vec<String> {
    let mut out = Vec::new();
    let differ = |key: &str| packages.windows(2).any(|w| w[0].get(key) != w[1].get(key));
    let list = |key: &str| {
        packages.iter().enumerate().map(|(i, p)| format!("{} {}", label(i), p.get(key).map_or("—".into(), |v| v.as_str().map_or_else(|| v.to_string(), str::to_string)))).collect::<Vec<_>>().join(", ")
    };
    if differ("testcase_name") {
        out.push(format!("the packages ran different testcases ({})", list("testcase_name")));
    }
    if differ("dt_s") {
        out.push(format!("the packages ran with different time steps dt_s ({})", list("dt_s")));
    }
    for (i, p) in packages.iter().enumerate() {
        if p.series.is_none() {
            out.push(format!("{} ({}) has no timeseries.csv: it is left out of the plots", label(i), p.name));
        }
    }
    out
}
