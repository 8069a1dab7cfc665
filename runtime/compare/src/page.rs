//! `index.html` of a comparison folder: one self-contained page (the
//! shared [`vehron_case::html::Page`]: inline SVG, no scripts, a CSP that
//! forbids every external load).

use crate::build::Comparison;
use crate::model::{Kind, Val};
use crate::table::{grid, ABSENT};
use vehron_case::html::{Cell, Page};

const SVG_NAMESPACE: &str = " xmlns=\"http://www.w3.org/2000/svg\"";

/// The page; `plots` are (caption, SVG text) in the order drawn, empty
/// when no package had a time series to plot.
pub fn index_html(c: &Comparison, plots: &[(String, String)]) -> String {
    let mut page = Page::new("VEHRON comparison");
    page.h1(&format!("Comparison of {} case packages", c.packages.len()));
    page.p("The baseline is A. Δ is a package's value minus A's; Δ% is relative to |A| (— when A is 0 or below 1e-9).", Some("note"));
    let legend: Vec<Vec<Cell>> = c
        .packages
        .iter()
        .map(|p| vec![Cell::Text(p.label.clone()), Cell::Html(format!("<code>{}</code>", vehron_case::html::escape(&p.name))), Cell::Text(p.vehicle.clone()), Cell::Text(p.testcase.clone())])
        .collect();
    page.table(&["label", "package", "vehicle", "testcase"], &legend);
    for w in &c.warnings {
        page.p(&format!("Warning: {w}"), Some("warn"));
    }
    let labels: Vec<String> = c.packages.iter().map(|p| p.label.clone()).collect();
    for s in &c.sections {
        page.h2(&s.title);
        if s.rows.is_empty() {
            page.p(if s.kind == Kind::Differences { "No differences." } else { "Nothing to compare." }, Some("note"));
        } else {
            let g = grid(s, &labels);
            let header: Vec<&str> = g.header.iter().map(String::as_str).collect();
            let rows: Vec<Vec<Cell>> = g
                .rows
                .into_iter()
                .zip(&s.rows)
                .map(|(cells, row)| {
                    cells
                        .into_iter()
                        .enumerate()
                        .map(|(i, text)| {
                            let numeric = i > 0 && (row.values.iter().any(|v| matches!(v, Some(Val::Num(_)))) || text == ABSENT);
                            if i == 0 {
                                Cell::Html(format!("<code>{}</code>", vehron_case::html::escape(&text)))
                            } else if numeric {
                                Cell::Num(text)
                            } else {
                                Cell::Text(text)
                            }
                        })
                        .collect()
                })
                .collect();
            page.table(&header, &rows);
        }
        if s.kind == Kind::Differences && s.same > 0 {
            page.p(&format!("{} keys the same in every package.", s.same), Some("note"));
        }
        for n in &s.notes {
            page.p(n, Some("note"));
        }
    }
    page.h2("Plots");
    if plots.is_empty() {
        page.p("No plots: none of the packages has a timeseries.csv.", Some("note"));
    }
    for (caption, svg) in plots {
        // Inline SVG in HTML needs no namespace declaration; without it
        // the page names no URL at all.
        page.svg_figure(&svg.replacen(SVG_NAMESPACE, "", 1), caption);
    }
    page.finish()
}
