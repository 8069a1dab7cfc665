//! The page from hand-made sources: escaping, sections, determinism.

use super::{render, Sources};
use serde_json::json;

fn summary(vehicle: &str) -> serde_json::Value {
    json!({
        "vehicle_name": vehicle,
        "testcase_name": "WLTC & co",
        "route_mode": "drive_cycle",
        "route_distance_km_target": null,
        "steps": 18000,
        "sim_time_s": 1800.0,
        "distance_km": 23.266278,
        "soc_initial": 0.95,
        "soc_final": 0.916551951937394,
        "energy_wh": 3140.9048977678,
        "regen_wh": 1069.5331503226155,
        "idle_time_s": 234.7,
        "ambient_temp_c": 23.0,
        "battery_temp_c": 23.800518292088782,
        "motor_temp_c": null,
        "coolant_temp_c": 25.58,
        "cabin_temp_c": 22.0,
        "kwh_per_100km": 13.499816892789568,
        "stop_reason": "cycle_complete",
        "energy_breakdown_wh": { "aero": 937.9146453401978, "net": 3140.9048977678, "future_term": 1.5 },
        "balance": { "road_load_rel_residual": 2.96e-15, "dc_bus_rel_residual": 1.1e-15 },
        "trace_shortfall": { "seconds": 0.0 },
        "models": [
            { "slot": "battery", "name": "ecm<b>", "version": "0.2.0", "kind": "wasm", "rate_divisor": 5,
              "sha256": "6251a04d", "wit_package": "vehron:models@0.2.0", "world": "battery-model",
              "signer": { "fingerprint": "0123456789abcdef", "public_key": "ed25519:00", "valid": true } },
            { "slot": "motor", "name": "m", "version": "1", "kind": "wasm", "rate_divisor": 1, "sha256": "2efe", "signer": null },
            { "slot": "dynamics", "name": "longitudinal", "version": "0.1.0", "kind": "native", "rate_divisor": 1, "params": {} }
        ],
        "inputs": [ { "role": "vehicle", "path": "cars/<x>.yaml", "resolved_by": "as_written", "sha256": "80af", "size_bytes": 3114 } ],
        "program_version": "0.1.0",
        "dt_s": 0.1,
        "warnings": ["first warning\nsecond line", "<img src=x onerror=alert(1)>"],
        "kwh_per_100km_wall": 14.33037586488075,
        "format_version": 1
    })
}

fn sources(vehicle: &str, plots: Vec<(String, String)>) -> Sources {
    Sources {
        summary: summary(vehicle),
        resolved: vec![("vehicle_resolved.yaml".into(), "body:\n  name: \"</pre><script>x</script>\"\n".into())],
        plots,
    }
}

fn svg(label: &str) -> String {
    format!("<?xml version=\"1.0\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"10\" height=\"10\"><text>{label}</text></svg>\n")
}

#[test]
fn hostile_names_are_escaped() {
    let html = render(&sources("<script>alert('x')</script>", vec![]));
    assert!(!html.contains("<script"), "a script tag got through:\n{html}");
    assert!(!html.contains("<img"));
    assert!(!html.contains("<b>"));
    assert!(html.contains("<h1>&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt; · WLTC &amp; co</h1>"));
    assert!(html.contains("&lt;/pre&gt;&lt;script&gt;x&lt;/script&gt;"));
    assert!(html.contains("<code class=\"path\">cars/&lt;x&gt;.yaml</code>"));
}

#[test]
fn every_section_is_there_in_order() {
    let html = render(&sources("car", vec![("plots/soc.svg".into(), svg("S")), ("plots/motion.svg".into(), svg("M"))]));
    let heads = ["Headline figures", "Energy budget", "Models", "Inputs", "Warnings (2)", "Configuration that ran", "Plots", "Other figures of summary.json", "How to check this package"];
    let mut at = 0;
    for h in heads {
        let pos = html[at..].find(&format!("<h2>{h}</h2>")).unwrap_or_else(|| panic!("no section `{h}` after byte {at}"));
        at += pos;
    }
    // Plots in the order given, with their captions and without the prolog.
    let soc = html.find("<text>S</text>").expect("soc plot");
    let motion = html.find("<text>M</text>").expect("motion plot");
    assert!(soc < motion);
    assert!(!html.contains("<?xml"));
    assert!(html.contains("Battery state of charge over the run. (plots/soc.svg"));
    assert!(html.contains("<pre>vehron verify &lt;package folder&gt;</pre>"));
    assert!(html.contains("<details>\n<summary>vehicle_resolved.yaml</summary>"));
}

#[test]
fn figures_use_the_readme_decimals_and_missing_ones_a_dash() {
    let html = render(&sources("car", vec![]));
    assert!(html.contains("<td class=\"num\">23.266</td>"), "distance in km, 3 decimals");
    assert!(html.contains("<td class=\"num\">13.50</td>"));
    assert!(html.contains("<td class=\"num\">14.33</td>"));
    assert!(html.contains("<td class=\"num\">0.9166</td>"));
    assert!(html.contains("<td class=\"num\">937.91</td>"));
    assert!(html.contains("<td class=\"num\">2.96e-15</td>"));
    assert!(html.contains("<td>Final temperature, motor</td><td class=\"num\">—</td>"), "a null figure reads as a dash");
    assert!(html.contains("<td class=\"num\">1800.0 (18000 steps of 0.1 s)</td>"));
    assert!(html.contains("5 step(s) = 0.5 s"));
}

#[test]
fn models_show_hashes_signers_and_unknown_keys_still_appear() {
    let html = render(&sources("car", vec![]));
    assert!(html.contains("<code class=\"hash\">6251a04d</code>"));
    assert!(html.contains("<code class=\"hash\">0123456789abcdef</code> (signature valid)"));
    assert!(html.contains("<td>unsigned</td>"));
    assert!(html.contains("<td>built in</td>"));
    assert!(html.contains("<code>vehron:models@0.2.0 / battery-model</code>"));
    assert!(html.contains("ecm&lt;b&gt;"));
    // Keys this page has no code for are listed rather than dropped.
    assert!(html.contains("<code>future_term</code>"));
    assert!(html.contains("<td><code>idle_time_s</code></td><td class=\"num\">234.7</td>"));
    assert!(html.contains("<td><code>trace_shortfall.seconds</code></td><td class=\"num\">0.0</td>"));
    assert!(html.contains("(summary format 1)"));
}

#[test]
fn warnings_are_highlighted_and_none_says_so() {
    let html = render(&sources("car", vec![]));
    assert!(html.contains("<p class=\"warn\">first warning\nsecond line</p>"));
    assert!(html.contains("<p class=\"warn\">&lt;img src=x onerror=alert(1)&gt;</p>"));
    let mut quiet = sources("car", vec![]);
    quiet.summary["warnings"] = json!([]);
    let html = render(&quiet);
    assert!(html.contains("<h2>Warnings (0)</h2>\n<p>None.</p>"));
    assert!(!html.contains("class=\"warn\""));
}

#[test]
fn no_plots_gives_a_note_not_an_empty_section() {
    let html = render(&sources("car", vec![]));
    assert!(html.contains("This package has no plots"));
    assert!(!html.contains("<figure>"));
}

#[test]
fn the_same_sources_give_the_same_bytes() {
    let plots = || vec![("plots/power.svg".to_string(), svg("P"))];
    assert_eq!(render(&sources("car", plots())), render(&sources("car", plots())));
}
