//! The comparison as terminal text, Markdown and JSON.

use crate::build::Comparison;
use crate::model::{Kind, Section, Val};
use crate::table::{self, aligned, grid, shorten};
use serde_json::{json, Map, Value};

/// Widest key and value cell on the terminal: two packages fit in 100
/// columns, five stay aligned.
const MAX_KEY: usize = 34;
const MAX_CELL: usize = 26;
/// The line width a two-package difference list keeps to.
const WIDTH: usize = 100;

fn labels(c: &Comparison) -> Vec<String> {
    c.packages.iter().map(|p| p.label.clone()).collect()
}

/// Plain text for a terminal.
pub fn text(c: &Comparison) -> String {
    let term = vehron_core::text::terminal;
    let mut out = String::new();
    for p in &c.packages {
        let base = if p.label == "A" { "  (baseline)" } else { "" };
        out.push_str(&format!("{}  {}{base}\n   {}\n", p.label, term(&shorten(&p.name, 90)), term(&shorten(&format!("{} · {}", p.vehicle, p.testcase), 94))));
    }
    // Warnings go to stderr (the command prints them), not into the tables.
    let labels = labels(c);
    for s in &c.sections {
        out.push_str(&format!("\n{}\n", term(&s.title)));
        if s.rows.is_empty() {
            out.push_str(&format!("  {}\n", if s.kind == Kind::Differences { "no differences" } else { "nothing to compare" }));
        } else if s.kind == Kind::Differences && labels.len() == 2 {
            for r in &s.rows {
                let v = |i: usize| r.values[i].as_ref().map_or_else(|| table::ABSENT.to_string(), Val::shown);
                let key = shorten(&term(&r.key), MAX_KEY);
                // `  key: a → b` within the terminal's width, both sides cut alike
                let room = (WIDTH.saturating_sub(key.chars().count() + 7) / 2).max(12);
                out.push_str(&format!("  {key}: {} → {}\n", shorten(&term(&v(0)), room), shorten(&term(&v(1)), room)));
            }
        } else {
            for line in aligned(&grid(s, &labels), MAX_KEY, MAX_CELL) {
                out.push_str(&line);
                out.push('\n');
            }
        }
        for line in footer(s) {
            for part in wrap(&format!("({})", term(&line)), WIDTH - 2) {
                out.push_str(&format!("  {part}\n"));
            }
        }
    }
    out
}

/// Words of `text` in lines of at most `width` characters (a longer word
/// stays whole on its own line); continuation lines get one space more.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for word in text.split(' ') {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > width {
            lines.push(std::mem::take(&mut line));
            line.push(' ');
        }
        if !line.trim().is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    lines.push(line);
    lines
}

/// The notes under a section's table.
fn footer(s: &Section) -> Vec<String> {
    let mut lines = Vec::new();
    if s.kind == Kind::Differences && s.same > 0 {
        lines.push(format!("{} key{} the same in every package", s.same, if s.same == 1 { "" } else { "s" }));
    }
    lines.extend(s.notes.iter().cloned());
    lines
}

/// Markdown: a legend, then one table per section.
pub fn markdown(c: &Comparison) -> String {
    let md = vehron_core::text::markdown;
    let mut out = String::from("# Comparison of case packages\n\n| label | package | vehicle | testcase |\n|---|---|---|---|\n");
    for p in &c.packages {
        out.push_str(&format!("| {} | {} | {} | {} |\n", p.label, md(&p.name), md(&p.vehicle), md(&p.testcase)));
    }
    out.push_str("\nThe baseline is A; Δ is a package's value minus A's, Δ% relative to |A| (— when A is 0 or below 1e-9).\n");
    for w in &c.warnings {
        out.push_str(&format!("\n> **Warning:** {}\n", md(w)));
    }
    let labels = labels(c);
    for s in &c.sections {
        out.push_str(&format!("\n## {}\n\n", md(&s.title)));
        if s.rows.is_empty() {
            out.push_str(if s.kind == Kind::Differences { "No differences.\n" } else { "Nothing to compare.\n" });
        } else {
            let g = grid(s, &labels);
            let row = |cells: &[String]| format!("| {} |\n", cells.iter().map(|c| md(c)).collect::<Vec<_>>().join(" | "));
            out.push_str(&row(&g.header));
            out.push_str(&format!("|{}\n", (0..g.header.len()).map(|i| if i == 0 { "---|" } else { "---:|" }).collect::<String>()));
            for r in &g.rows {
                out.push_str(&row(r));
            }
        }
        for line in footer(s) {
            out.push_str(&format!("\n_{}_\n", md(&line)));
        }
    }
    out
}

fn val_json(v: &Option<Val>) -> Value {
    match v {
        Some(Val::Num(x)) => json!(x),
        Some(Val::Text(t)) => json!(t),
        None => Value::Null,
    }
}

/// One JSON document: packages, warnings, then each section with its
/// rows; every row has `values` (one per package, `null` when absent)
/// and, in figure sections, `deltas` (one per package after the
/// baseline: `{"abs": .., "rel_pct": ..}` or `null`).
pub fn json_value(c: &Comparison) -> Value {
    let packages: Vec<Value> = c.packages.iter().map(|p| json!({"label": p.label, "name": p.name, "path": p.path, "vehicle_name": p.vehicle, "testcase_name": p.testcase})).collect();
    let mut sections = Map::new();
    for s in &c.sections {
        let rows: Vec<Value> = s
            .rows
            .iter()
            .map(|r| {
                let mut o = Map::new();
                o.insert("key".into(), json!(r.key));
                o.insert("values".into(), Value::Array(r.values.iter().map(val_json).collect()));
                if s.kind == Kind::Figures {
                    let deltas = (1..r.values.len()).map(|i| r.delta(i).map_or(Value::Null, |d| json!({"abs": d.abs, "rel_pct": d.rel_pct}))).collect();
                    o.insert("deltas".into(), Value::Array(deltas));
                }
                Value::Object(o)
            })
            .collect();
        let kind = if s.kind == Kind::Figures { "figures" } else { "differences" };
        let mut o = json!({"title": s.title, "kind": kind, "rows": rows});
        if s.kind == Kind::Differences {
            o["same_count"] = json!(s.same);
        }
        o["notes"] = json!(s.notes);
        sections.insert(s.id.clone(), o);
    }
    json!({"comparison_format_version": 1, "baseline": "A", "packages": packages, "warnings": c.warnings, "sections": sections})
}

pub fn json_text(c: &Comparison) -> String {
    let mut s = serde_json::to_string_pretty(&json_value(c)).expect("a JSON value always serialises");
    s.push('\n');
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::build::Labelled;
    use crate::model::Row;

    fn comparison() -> Comparison {
        let p = |l: &str| Labelled { label: l.into(), name: format!("case_{l}"), path: format!("out/case_{l}"), vehicle: "V".into(), testcase: "T".into() };
        let figures = Section::new("headline", "Headline", Kind::Figures, vec![Row { key: "energy_wh".into(), values: vec![Some(Val::Num(100.0)), Some(Val::Num(110.0)), None] }]);
        let mut models = Section::new(
            "models",
            "Models",
            Kind::Differences,
            vec![Row { key: "battery.kind".into(), values: vec![Some(Val::Text("native".into())), Some(Val::Text("wasm".into())), Some(Val::Text("native".into()))] }],
        );
        models.notes.push("the same in every package: a, b".into());
        Comparison { packages: vec![p("A"), p("B"), p("C")], sections: vec![figures, models], warnings: vec!["w".into()] }
    }

    #[test]
    fn the_json_document_has_a_stable_shape() {
        let v = json_value(&comparison());
        let keys: Vec<&String> = v.as_object().unwrap().keys().collect();
        assert_eq!(keys, ["comparison_format_version", "baseline", "packages", "warnings", "sections"]);
        assert_eq!(v["packages"][1], serde_json::json!({"label": "B", "name": "case_B", "path": "out/case_B", "vehicle_name": "V", "testcase_name": "T"}));
        let row = &v["sections"]["headline"]["rows"][0];
        assert_eq!(row["values"], serde_json::json!([100.0, 110.0, null]), "numbers stay numbers, absent is null");
        assert_eq!(row["deltas"], serde_json::json!([{"abs": 10.0, "rel_pct": 10.0}, null]), "one per package after the baseline");
        let models = &v["sections"]["models"];
        assert_eq!(models["kind"], "differences");
        assert_eq!(models["same_count"], 0);
        assert!(models["rows"][0].get("deltas").is_none());
        assert_eq!(json_text(&comparison()), json_text(&comparison()), "deterministic");
    }

    #[test]
    fn long_notes_wrap_within_the_width() {
        let words = vec!["slot_name"; 30].join(", ");
        let lines = wrap(&words, 40);
        assert!(lines.len() > 3);
        assert!(lines.iter().all(|l| l.chars().count() <= 40), "{lines:?}");
        assert_eq!(lines.join(" ").split_whitespace().collect::<Vec<_>>(), words.split_whitespace().collect::<Vec<_>>());
    }

    #[test]
    fn markdown_tables_have_a_header_rule_and_right_aligned_values() {
        let md = markdown(&comparison());
        assert!(md.contains("| key | A | B | ΔB | C | ΔC |\n|---|---:|---:|---:|---:|---:|\n| energy_wh | 100 | 110 | +10 (+10%) | — | — |"), "{md}");
        assert!(md.contains("| battery.kind | native | wasm | native |"), "{md}");
        assert!(md.contains("> **Warning:** w"), "{md}");
    }
}
