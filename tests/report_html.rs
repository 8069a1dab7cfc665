//! `report.html` in a real browser: headless Chromium (driven over the
//! DevTools pipe, see report_html/cdp.rs) loads a package's page and must
//! see no console message, no exception, no warning in its log and no
//! request but the page itself; a screenshot must come out. The same
//! checker must flag a page that loads from outside and logs an error,
//! which shows the checks can fail. Chromium missing fails the test with
//! the install command (`apt-get install -y chromium`); it never skips.

#[path = "report_html/cdp.rs"]
mod cdp;
#[path = "report_html/png.rs"]
mod png;

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;

/// One browser at a time: the machine is small and the tests are not
/// about concurrency.
static BROWSER: Mutex<()> = Mutex::new(());

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn vehron(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_vehron")).args(args).output().unwrap();
    assert!(out.status.success(), "vehron {args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
}

/// The one package `vehron` wrote under `parent`.
fn package_in(parent: &Path) -> PathBuf {
    let dirs: Vec<PathBuf> = std::fs::read_dir(parent).unwrap().map(|e| e.unwrap().path()).filter(|p| p.is_dir()).collect();
    assert_eq!(dirs.len(), 1, "expected one package in {}: {dirs:?}", parent.display());
    dirs[0].clone()
}

fn file_url(path: &Path) -> String {
    format!("file://{}", path.canonicalize().unwrap().display())
}

fn assert_screenshot(loaded: &cdp::Loaded, at_least: (u32, u32)) {
    let (w, h) = png::png_size(&loaded.screenshot_png).unwrap_or_else(|e| panic!("the screenshot of {}: {e}", loaded.url));
    assert!(w >= at_least.0 && h >= at_least.1, "screenshot of {} is only {w}×{h}", loaded.url);
}

#[test]
fn a_packaged_run_s_report_loads_clean_offline() {
    let _one = BROWSER.lock().unwrap_or_else(|e| e.into_inner());
    let tmp = tempfile::tempdir().unwrap();
    vehron(&["run-example", "case_a_compact_fastback_84kwh", "wltc_class3b", "--output", tmp.path().to_str().unwrap(), "-q"]);
    let pkg = package_in(tmp.path());
    let loaded = cdp::load(&file_url(&pkg.join("report.html")), (1200, 900), false);
    assert_eq!(cdp::problems(&loaded), Vec::<String>::new(), "report.html of {} is not clean", pkg.display());
    assert!(loaded.events.iter().any(|e| e["method"] == "Network.requestWillBeSent"), "the checker saw no request at all, not even the page's own: it is not listening");
    assert_screenshot(&loaded, (1200, 900));
    std::fs::write(tmp.path().join("report.png"), &loaded.screenshot_png).unwrap();
    // Every plot of the package is drawn on the page.
    for name in ["motion", "soc", "power", "temperatures", "energy_budget"] {
        assert!(pkg.join(format!("plots/{name}.svg")).exists());
    }
    assert_eq!(std::fs::read_to_string(pkg.join("report.html")).unwrap().matches("<figure>").count(), std::fs::read_dir(pkg.join("plots")).unwrap().filter(|e| e.as_ref().unwrap().path().extension().is_some_and(|x| x == "svg")).count());
}

#[test]
fn the_checker_flags_an_outside_load_and_a_console_error() {
    let _one = BROWSER.lock().unwrap_or_else(|e| e.into_inner());
    let tmp = tempfile::tempdir().unwrap();
    let bad = tmp.path().join("bad.html");
    std::fs::write(&bad, "<!DOCTYPE html><html><body><p>bad page</p><img src=\"http://example.invalid/x.png\"><script>console.error('planted error')</script></body></html>").unwrap();
    let loaded = cdp::load(&file_url(&bad), (800, 600), false);
    let found = cdp::problems(&loaded);
    assert!(found.iter().any(|p| p.starts_with("request: http://example.invalid/x.png")), "the outside image was not flagged: {found:?}");
    assert!(found.iter().any(|p| p.starts_with("console.error") && p.contains("planted error")), "console.error was not flagged: {found:?}");
    assert_screenshot(&loaded, (800, 600));

    // Under the reports' own policy the browser refuses the load; the
    // refusal itself must still be flagged.
    let policed = tmp.path().join("policed.html");
    let csp = vehron_case::html::CONTENT_SECURITY_POLICY;
    std::fs::write(&policed, format!("<!DOCTYPE html><html><head><meta http-equiv=\"Content-Security-Policy\" content=\"{csp}\"></head><body><img src=\"http://example.invalid/y.png\"></body></html>")).unwrap();
    let found = cdp::problems(&cdp::load(&file_url(&policed), (800, 600), false));
    assert!(found.iter().any(|p| p.contains("example.invalid/y.png")), "a load refused by the policy went unnoticed: {found:?}");
}

#[test]
fn a_wasm_package_with_a_warning_shows_its_figures_hashes_and_warning() {
    let _one = BROWSER.lock().unwrap_or_else(|e| e.into_inner());
    let tmp = tempfile::tempdir().unwrap();
    // MIDC (short) with a setting that warns: charging enabled, mode none.
    let cycle = root().join("resources/drive_cycles/midc.csv");
    let testcase = std::fs::read_to_string(root().join("resources/testcases/midc.yaml")).unwrap().replace("../drive_cycles/midc.csv", cycle.to_str().unwrap());
    let tc = tmp.path().join("midc_warns.yaml");
    std::fs::write(&tc, format!("{testcase}charging:\n  enabled: true\n  mode: none\n")).unwrap();
    let out = tmp.path().join("out");
    let vehicle = root().join("resources/vehicles/case_a_wasm_tables_motor.yaml");
    vehron(&["run", vehicle.to_str().unwrap(), tc.to_str().unwrap(), "--output", out.to_str().unwrap(), "-q"]);
    let pkg = package_in(&out);
    let summary: Value = serde_json::from_str(&std::fs::read_to_string(pkg.join("summary.json")).unwrap()).unwrap();
    let warnings = summary["warnings"].as_array().unwrap();
    assert!(!warnings.is_empty(), "the testcase was meant to warn");

    let loaded = cdp::load(&file_url(&pkg.join("report.html")), (1200, 900), false);
    assert_eq!(cdp::problems(&loaded), Vec::<String>::new());
    assert_screenshot(&loaded, (1200, 900));
    let text = &loaded.text;
    for (key, decimals) in [("distance_km", 3), ("kwh_per_100km", 2), ("kwh_per_100km_wall", 2), ("energy_wh", 2), ("regen_wh", 2), ("soc_final", 4), ("battery_temp_c", 2)] {
        let shown = format!("{:.*}", decimals, summary[key].as_f64().unwrap());
        assert!(text.contains(&shown), "{key} = {shown} is not on the page");
    }
    let wasm: Vec<&Value> = summary["models"].as_array().unwrap().iter().filter(|m| m["kind"] == "wasm").collect();
    assert!(wasm.len() >= 2);
    for m in wasm {
        let sha = m["sha256"].as_str().unwrap();
        assert!(text.contains(sha), "the {} model's sha256 {sha} is not on the page", m["slot"]);
    }
    assert!(text.contains("Warnings (1)") || text.contains(&format!("Warnings ({})", warnings.len())));
    assert!(text.contains("charging.enabled: is true but mode is `none`"), "the warning is not on the page");
    assert!(text.contains("vehron verify <package folder>"));
}
