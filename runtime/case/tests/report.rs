//! `report.html` as the package writer leaves it: present with and
//! without plots, listed in the manifest, the same bytes for the same run,
//! every plot embedded in the order written, and a hostile testcase name
//! kept inert.

mod common;

use std::path::Path;
use vehron_case::{write_case, CaseInputs, WriteOptions};

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn write(name: &str, no_plots: bool, parent: &Path) -> std::path::PathBuf {
    let (v, t) = common::load(name, 30.0, 0.1);
    let run = common::simulate(&v, &t);
    let inputs = CaseInputs { vehicle: &v, testcase: &t, program_version: "0.1.0-test" };
    write_case(parent, &inputs, &run, &WriteOptions { created: Some("2026-01-01T00:00:00Z".into()), no_plots }).unwrap()
}

#[test]
fn every_plot_is_inlined_in_the_order_written_and_the_page_is_listed() {
    let parent = tempfile::tempdir().unwrap();
    let a = write("Cruise 90", false, parent.path());
    let b = write("Cruise 90", false, parent.path());
    let html = read(&a.join("report.html"));
    assert_eq!(html, read(&b.join("report.html")), "two writes of one run differ");
    assert!(html.contains("<h1>Test Hatch · Cruise 90</h1>"));

    let manifest = read(&a.join("manifest.json"));
    assert!(manifest.contains("\"path\": \"report.html\""), "manifest.json does not list report.html");
    let mut at = 0;
    for (name, _) in vehron_case::plots::PLOTS {
        let svg = read(&a.join(format!("plots/{name}.svg")));
        let body = svg[svg.find("<svg").unwrap()..].trim_end();
        let pos = html[at..].find(body).unwrap_or_else(|| panic!("plots/{name}.svg is not inlined (after byte {at}) as written"));
        at += pos + body.len();
    }
    assert_eq!(html.matches("<figure>").count(), vehron_case::plots::PLOTS.len());
    assert!(read(&a.join("README.md")).contains("`report.html`"));
}

#[test]
fn a_package_without_plots_still_has_a_report_with_a_note() {
    let parent = tempfile::tempdir().unwrap();
    let dir = write("Cruise 90", true, parent.path());
    let html = read(&dir.join("report.html"));
    assert!(html.contains("This package has no plots"));
    assert!(!html.contains("<figure>"));
    assert!(html.contains("<h2>Energy budget</h2>"));
}

#[test]
fn a_hostile_testcase_name_stays_text() {
    let parent = tempfile::tempdir().unwrap();
    let dir = write("<script>alert(1)</script>", false, parent.path());
    let html = read(&dir.join("report.html"));
    assert!(!html.contains("<script>"), "the name became markup");
    assert!(html.contains("&lt;script&gt;alert(1)&lt;/script&gt;"));
}
