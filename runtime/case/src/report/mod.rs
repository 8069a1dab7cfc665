//! `report.html`: the package on one page a reviewer can open anywhere.
//!
//! The page is a pure function of files the package already holds
//! ([`Sources`]): the summary as a JSON value (so a key another part of the
//! program adds, such as a model's `signer`, reaches the page without code
//! here), the resolved configuration and the plots' SVG text in the order
//! they were written. It has no clock and no path of the machine in it, so
//! the same run gives the same bytes. Every text from the inputs goes
//! through [`crate::html::escape`]; the page's policy forbids scripts and
//! every load from outside.

mod fields;
mod headline;
mod models;
mod tables;
#[cfg(test)]
mod tests;

use crate::html::Page;
use crate::{CaseError, PendingCase};
use serde_json::Value;

/// What the page is built from.
pub struct Sources {
    /// `summary.json` as written.
    pub summary: Value,
    /// The resolved configuration: (file name in the package, text).
    pub resolved: Vec<(String, String)>,
    /// The plots: (path in the package, SVG text), in the order written.
    pub plots: Vec<(String, String)>,
}

/// The files of the package the page shows, besides the plots.
const RESOLVED: [&str; 2] = ["vehicle_resolved.yaml", "testcase_resolved.yaml"];

/// The finished page.
pub fn render(src: &Sources) -> String {
    let s = &src.summary;
    let title = headline::title(s);
    let mut page = Page::new(&format!("{title} — VEHRON report"));
    page.h1(&title);
    page.p(&headline::written_by(s), Some("note"));
    headline::section(&mut page, s);
    tables::energy_budget(&mut page, s);
    models::models(&mut page, s);
    tables::inputs(&mut page, s);
    warnings(&mut page, s);
    configuration(&mut page, &src.resolved);
    plots(&mut page, &src.plots);
    tables::other_figures(&mut page, s);
    how_to_check(&mut page);
    page.finish()
}

fn warnings(page: &mut Page, s: &Value) {
    let list: Vec<&str> = s.get("warnings").and_then(Value::as_array).map_or_else(Vec::new, |a| a.iter().filter_map(Value::as_str).collect());
    page.h2(&format!("Warnings ({})", list.len()));
    if list.is_empty() {
        page.p("None.", None);
    }
    for w in list {
        page.p(w, Some("warn"));
    }
}

fn configuration(page: &mut Page, resolved: &[(String, String)]) {
    page.h2("Configuration that ran");
    page.p("Every setting with its default filled in, as the package's *_resolved.yaml files hold it (click to open).", Some("note"));
    for (name, text) in resolved {
        page.details(name, text);
    }
}

/// What a plot shows, by its file stem; a plot this list does not know
/// is captioned with its file name alone.
fn caption(path: &str) -> String {
    let stem = path.rsplit('/').next().unwrap_or(path).trim_end_matches(".svg");
    let what = match stem {
        "motion" => "Speed, acceleration and distance over the run.",
        "soc" => "Battery state of charge over the run.",
        "power" => "Electrical power over the run: traction and regen, the battery terminals, auxiliaries and HVAC.",
        "temperatures" => "Ambient, battery, motor, coolant and cabin temperatures over the run.",
        "energy_budget" => "Where the energy went, Wh (energy stored in the battery drawn below zero).",
        _ => "",
    };
    if what.is_empty() {
        path.to_string()
    } else {
        format!("{what} ({path}; a PNG of it is beside it)")
    }
}

fn plots(page: &mut Page, plots: &[(String, String)]) {
    page.h2("Plots");
    if plots.is_empty() {
        page.p("This package has no plots: the run recorded no time series, or it was written without plots.", Some("note"));
    }
    for (path, svg) in plots {
        page.svg_figure(svg, &caption(path));
    }
}

fn how_to_check(page: &mut Page) {
    page.h2("How to check this package");
    page.p(
        "manifest.json lists the size and SHA-256 of every file of the package, this page included. \
         To check that no file was changed and that the run gives the same results again, run:",
        None,
    );
    page.pre("vehron verify <package folder>");
}

/// Builds the page from the files already in the package and writes it
/// as `report.html` (before manifest.json, which then lists it).
pub(crate) fn write(pkg: &mut PendingCase) -> Result<(), CaseError> {
    let read = |rel: &str| -> Result<String, CaseError> {
        let path = pkg.root().join(rel);
        std::fs::read_to_string(&path).map_err(|e| crate::io_err(&path, "read back", e))
    };
    let summary_text = read("summary.json")?;
    let summary = serde_json::from_str(&summary_text)
        .map_err(|e| CaseError { path: pkg.root().join("summary.json"), action: "read back", reason: format!("not JSON: {e}") })?;
    let mut resolved = Vec::new();
    for name in RESOLVED {
        resolved.push((name.to_string(), read(name)?));
    }
    let mut plots = Vec::new();
    let svgs: Vec<String> = pkg.files.iter().map(|(rel, _, _)| rel.clone()).filter(|rel| rel.starts_with("plots/") && rel.ends_with(".svg")).collect();
    for rel in svgs {
        let svg = read(&rel)?;
        plots.push((rel, svg));
    }
    let html = render(&Sources { summary, resolved, plots });
    pkg.write("report.html", html.as_bytes())
}
