//! Names and free text from a file: bounded and free of control
//! characters at load (a located error, exit 2, before any simulation),
//! and escaped wherever they are shown (terminal, README, SVG). Folder
//! names derived from names always fit.

use crate::common::{vehron, visible_dirs, write, Run};
use std::path::Path;
use std::time::Duration;

const DEADLINE: Duration = Duration::from_secs(120);

fn vehicle(name: &str, archetype: &str) -> String {
    format!(
        "vehicle:\n  name: {name}\n  archetype: {archetype}\n  mass_kg: 1500\n  frontal_area_m2: 2.2\n  drag_coefficient: 0.28\n  wheel_radius_m: 0.32\n  primary_reduction_ratio: 9\n\
         battery:\n  capacity_kwh: 60\n  nominal_voltage_v: 400\n  internal_resistance_ohm: 0.05\n\
         motor:\n  peak_power_kw: 150\n  peak_torque_nm: 300\n  max_speed_rpm: 15000\n"
    )
}

fn testcase(name: &str, description: &str) -> String {
    format!("testcase:\n  name: {name}\n  description: {description}\nroute:\n  mode: parametric\n  distance_km: 0.5\n  target_speed_kmh: 60\n")
}

/// Writes the pair into `dir` and runs it with packages under `dir/out`.
fn run_pair(dir: &Path, vehicle_yaml: &str, testcase_yaml: &str) -> Run {
    write(dir, "v.yaml", vehicle_yaml);
    write(dir, "t.yaml", testcase_yaml);
    vehron(dir, &["run", "--vehicle", "v.yaml", "--testcase", "t.yaml", "--output", "out"], DEADLINE)
}

fn assert_no_raw_controls(text: &str) {
    let bad: Vec<char> = text.chars().filter(|c| c.is_control() && !matches!(c, '\n' | '\t')).collect();
    assert!(bad.is_empty(), "raw control characters {bad:?} reached the terminal:\n{text:?}");
}

#[test]
fn a_250_character_testcase_name_is_refused_at_load_not_after_the_run() {
    let tmp = tempfile::tempdir().unwrap();
    let long = "n".repeat(250);
    let r = run_pair(tmp.path(), &vehicle("car", "car"), &testcase(&long, "x"));
    r.assert_refused().assert_stderr_contains("t.yaml:2:9: testcase.name: expected a name of 1 to 120 characters, no control characters, found 250 characters");
    assert!(!tmp.path().join("out").exists(), "nothing written for bad input");
}

#[test]
fn a_one_megabyte_name_gives_a_short_error() {
    let tmp = tempfile::tempdir().unwrap();
    let huge = "m".repeat(1 << 20);
    let r = run_pair(tmp.path(), &vehicle(&huge, "car"), &testcase("t", "x"));
    r.assert_refused().assert_stderr_contains("vehicle.name: expected a name of 1 to 120 characters");
    assert!(r.stderr.len() < 4096, "the message repeats the name: {} bytes", r.stderr.len());
}

#[test]
fn control_characters_in_names_are_refused_and_never_printed_raw() {
    let tmp = tempfile::tempdir().unwrap();
    // Window-title (OSC) and colour/clear (CSI) sequences, a NUL, a C1 CSI.
    for (i, name) in [r#""Car \e]0;owned\a""#, r#""Car \e[2J\e[31mred""#, r#""Car\0nul""#, r#""Car \u009b31m""#].iter().enumerate() {
        let dir = tmp.path().join(format!("v{i}"));
        let r = run_pair(&dir, &vehicle(name, "car"), &testcase("t", "x"));
        r.assert_refused().assert_stderr_contains("vehicle.name: expected a name of 1 to 120 characters, no control characters, found the control character U+");
        assert_no_raw_controls(&r.stderr);
        let r = run_pair(&dir, &vehicle("car", name), &testcase("t", "x"));
        r.assert_refused().assert_stderr_contains("vehicle.archetype: expected text of at most 120 characters, no control characters, found the control character U+");
        assert_no_raw_controls(&r.stderr);
        let r = run_pair(&dir, &vehicle("car", "car"), &testcase(name, "x"));
        r.assert_refused().assert_stderr_contains("testcase.name: expected a name of 1 to 120 characters, no control characters, found the control character U+");
        assert_no_raw_controls(&r.stderr);
    }
}

#[test]
fn descriptions_may_break_lines_but_carry_no_other_control_characters() {
    let tmp = tempfile::tempdir().unwrap();
    let r = run_pair(&tmp.path().join("ok"), &vehicle("car", "car"), &testcase("t", r#""two\nlines\tand a tab""#));
    r.assert_ok();
    let r = run_pair(&tmp.path().join("esc"), &vehicle("car", "car"), &testcase("t", r#""bell \a here""#));
    r.assert_refused().assert_stderr_contains(
        "testcase.description: expected text of at most 4000 characters (line breaks and tabs are the only control characters allowed), found the control character U+0007 at character 6",
    );
    let r = run_pair(&tmp.path().join("long"), &vehicle("car", "car"), &testcase("t", &"d".repeat(4001)));
    r.assert_refused().assert_stderr_contains("found 4001 characters");
}

#[test]
fn hostile_text_outside_names_is_escaped_on_the_terminal() {
    let tmp = tempfile::tempdir().unwrap();
    // A quoted key and a wrong-typed value, each carrying an escape sequence.
    let v = vehicle("car", "car").replace("  mass_kg: 1500\n", "  mass_kg: \"\\e[2J1500\"\n  \"\\e]0;key\\a\": 1\n");
    let r = run_pair(tmp.path(), &v, &testcase("t", "x"));
    r.assert_refused().assert_stderr_contains("vehicle.mass_kg: expected a number, found the string \"\\u{1b}[2J1500\"");
    assert_no_raw_controls(&r.stderr);
    // A path with a control character is refused before it is looked up.
    let t = "testcase:\n  name: t\nroute:\n  mode: drive_cycle\n  drive_cycle_file: \"cycle\\e[2J.csv\"\n";
    let r = run_pair(tmp.path(), &vehicle("car", "car"), t);
    r.assert_refused().assert_stderr_contains("route.drive_cycle_file: expected a file path (relative to this file), found the control character U+001B");
    assert_no_raw_controls(&r.stderr);
}

#[test]
fn markup_in_names_is_inert_in_the_readme_and_the_plots() {
    let tmp = tempfile::tempdir().unwrap();
    let r = run_pair(tmp.path(), &vehicle(r#""<script>alert(1)</script> | `x` & co""#, "car"), &testcase(r#""<img src=x onerror=alert(2)>""#, r#""<b>bold</b>""#));
    r.assert_ok();
    let cases = visible_dirs(&tmp.path().join("out"));
    assert_eq!(cases.len(), 1, "{cases:?}");
    let readme = std::fs::read_to_string(cases[0].join("README.md")).unwrap();
    for raw in ["<script>", "<img", "<b>"] {
        assert!(!readme.contains(raw), "raw HTML {raw} in the README:\n{readme}");
    }
    assert!(readme.contains("**&lt;script&gt;alert(1)&lt;/script&gt; \\| \\`x\\` &amp; co**"), "{readme}");
    assert!(readme.contains("&lt;img src=x onerror=alert(2)&gt;") && readme.contains("&lt;b&gt;bold&lt;/b&gt;"), "{readme}");
    for svg in ["motion", "soc", "power", "temperatures", "energy_budget"] {
        let text = std::fs::read_to_string(cases[0].join(format!("plots/{svg}.svg"))).unwrap();
        assert!(!text.contains("<script") && !text.contains("<img") && text.contains("&lt;script&gt;"), "{svg}.svg");
        assert!(!text.chars().any(|c| c.is_control() && !matches!(c, '\n' | '\t' | '\r')), "{svg}.svg holds a control character");
    }
}

#[test]
fn long_names_run_and_give_distinct_folder_names_that_fit() {
    let tmp = tempfile::tempdir().unwrap();
    let base = "A very long testcase name that keeps going past any sensible folder length ".repeat(2);
    for tail in ["one", "two"] {
        let name = format!("{}{tail}", &base[..110]);
        let r = run_pair(tmp.path(), &vehicle(&"Long vehicle name ".repeat(7)[..120], &"sport utility ".repeat(9)[..118]), &testcase(&name, "x"));
        r.assert_ok();
    }
    let cases = visible_dirs(&tmp.path().join("out"));
    assert_eq!(cases.len(), 2, "{cases:?}");
    let names: Vec<String> = cases.iter().map(|c| c.file_name().unwrap().to_string_lossy().into_owned()).collect();
    for n in &names {
        assert!(n.len() <= 84, "{n} is {} bytes", n.len());
        assert!(n.starts_with("case_bev_sport_utility_"), "{n}");
        assert!(n.ends_with("_001"), "different names, so no counter clash: {n}");
    }
    assert_ne!(names[0], names[1]);
}
