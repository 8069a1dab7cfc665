//! The package's outputs come from their declarations: the CSV header,
//! the README's column list and energy budget, `summary.json`'s energy
//! keys and the terminal headline all follow `vehron_case::COLUMNS` and
//! `vehron_case::ENERGY_TERMS`, model channels after the fixed columns.

use crate::common::{vehron, visible_dirs};
use std::path::Path;
use std::time::Duration;
use vehron_case::energy_terms::{by_section, Section, Sign};
use vehron_case::{COLUMNS, ENERGY_TERMS};

/// Long enough for a debug build under load, short enough to catch a hang.
const DEADLINE: Duration = Duration::from_secs(300);

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The lines of the README section headed `heading`, up to the next one.
fn section<'a>(readme: &'a str, heading: &str) -> Vec<&'a str> {
    let start = readme.find(heading).unwrap_or_else(|| panic!("README lacks {heading:?}"));
    readme[start + heading.len()..].lines().take_while(|l| !l.starts_with("## ")).collect()
}

/// The first cell of each body row of a Markdown table.
fn first_cells(lines: &[&str]) -> Vec<String> {
    lines.iter().filter(|l| l.starts_with("| ") && !l.starts_with("|---")).skip(1).map(|l| l[2..].split(" | ").next().unwrap_or("").trim_matches('`').to_string()).collect()
}

#[test]
fn a_package_s_outputs_follow_the_declared_tables() {
    let tmp = tempfile::tempdir().expect("temporary folder");
    // A wasm battery and HVAC, so model channels follow the fixed columns.
    let r = vehron(tmp.path(), &["run-example", "case_a_wasm_ecm_heat_pump", "midc", "--output", "out"], DEADLINE);
    r.assert_ok();
    let pkgs = visible_dirs(&tmp.path().join("out"));
    assert_eq!(pkgs.len(), 1, "one package: {pkgs:?}");
    let pkg = &pkgs[0];

    let csv = read(&pkg.join("timeseries.csv"));
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let declared: Vec<&str> = COLUMNS.iter().map(|c| c.name).collect();
    assert_eq!(&header[..declared.len()], &declared[..], "the fixed columns, in declared order");
    let model = &header[declared.len()..];
    assert!(model.iter().any(|c| c.starts_with("battery.")) && model.iter().any(|c| c.starts_with("hvac.")), "model channels follow: {model:?}");
    for row in [lines.next().expect("a first row"), csv.lines().last().expect("a last row")] {
        assert_eq!(row.split(',').count(), header.len(), "every row fills every column: {row}");
    }

    let readme = read(&pkg.join("README.md"));

    assert_eq!(first_cells(&section(&readme, "## Columns of `timeseries.csv`")), header, "the README lists every column once, in file order");
    let budget = first_cells(&section(&readme, "## Energy budget"));
    let labels: Vec<String> = by_section().iter().map(|t| if t.section == Section::Total { format!("**{}** ({})", t.label, t.about) } else { t.label.to_string() }).collect();
    assert_eq!(budget, labels, "the README's energy budget is the declared terms by section");

    let summary: serde_json::Value = serde_json::from_str(&read(&pkg.join("summary.json"))).expect("summary parses");
    let keys: Vec<&str> = summary["energy_breakdown_wh"].as_object().expect("a breakdown").keys().map(|k| k.as_str()).collect();
    let declared: Vec<&str> = ENERGY_TERMS.iter().map(|t| t.key).collect();
    assert_eq!(keys, declared, "summary.json's breakdown is the declared terms, in order");

    // Each headline term with the summary's figure: the net first, spent
    // terms added, stored ones taken off.
    let headline = r.stderr.lines().find(|l| l.starts_with("energy ")).expect("an energy headline");
    for t in ENERGY_TERMS.iter().filter(|t| t.headline.is_some()) {
        let wh = summary["energy_breakdown_wh"][t.key].as_f64().expect("a figure");
        let name = t.headline.unwrap_or_default();
        let shown = match (t.section, t.sign) {
            (Section::Total, _) => format!("energy    {name} {wh:.1} Wh = "),
            (_, Sign::Stored) => format!(" − {name} {wh:.1}"),
            _ => format!(" {name} {wh:.1}"),
        };
        assert!(headline.contains(&shown), "headline lacks {shown:?}: {headline}");
        assert!(t.sign == Sign::Stored || !headline.contains(&format!("− {name} ")), "{name} is added: {headline}");
    }
}
