//! The case README: what was run, the headline figures, the energy
//! budget, the warnings, the files and the columns of `timeseries.csv`,
//! and how to run it again.

use crate::columns::COLUMNS;
use crate::energy_terms::Section;
use crate::CaseInputs;
use std::fmt::Write;
use vehron_engine::RunResult;

fn wh(j: f64) -> f64 {
    j / vehron_core::J_PER_WH
}

/// Text from the inputs or from a model's self-description, made inert
/// for Markdown (no HTML, no emphasis, no broken table rows).
fn md(s: &str) -> String {
    vehron_core::text::markdown(s)
}

/// What each column of `timeseries.csv` holds: the declared columns
/// ([`COLUMNS`], in file order), then the models' channels.
fn columns_section(s: &mut String, run: &RunResult) {
    let _ = writeln!(s, "## Columns of `timeseries.csv`\n");
    let _ = writeln!(s, "| column | unit | what it holds |");
    let _ = writeln!(s, "|---|---|---|");
    for c in &COLUMNS {
        let _ = writeln!(s, "| `{}` | {} | {} |", c.name, c.unit, c.about);
    }
    for name in &run.extra_columns {
        let slot = name.split_once('.').map_or("a", |(slot, _)| slot);
        let _ = writeln!(s, "| {} | — | a channel of the {} model (a unit ends its name) |", md(name), md(slot));
    }
    s.push('\n');
}

pub fn readme(inputs: &CaseInputs, run: &RunResult, with_plots: bool) -> String {
    let v = inputs.vehicle;
    let t = inputs.testcase;
    let l = &run.ledger;
    let last = run.last();
    let mut s = String::with_capacity(8192);
    let _ = writeln!(s, "# VEHRON Case Package\n");
    let _ = writeln!(s, "Written by VEHRON-rs {}.\n", inputs.program_version);

    let _ = writeln!(s, "## What was run\n");
    let _ = writeln!(s, "- Vehicle: **{}** ({}, {})", md(&v.body.name), md(&v.body.powertrain), md(&v.body.archetype));
    let _ = writeln!(s, "- Testcase: **{}**", md(&t.identity.name));
    if !t.identity.description.is_empty() {
        let _ = writeln!(s, "- Description: {}", md(&t.identity.description));
    }
    let _ = writeln!(s, "- Route mode: {}", md(&t.route.mode));
    match t.route.distance_km {
        Some(d) => {
            let _ = writeln!(s, "- Target distance: {d} km");
        }
        None => {
            let _ = writeln!(s, "- Target distance: none");
        }
    }
    let _ = writeln!(s, "- Time step: {} s ({} steps, {:.1} s simulated)", run.dt_s, run.steps, run.sim_time_s());
    let _ = writeln!(s, "- Stopped because: {}\n", run.stop.as_str().replace('_', " "));

    let _ = writeln!(s, "### Models\n");
    let _ = writeln!(s, "| slot | model | version | kind | runs every | source |");
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    for m in &run.modules {
        let every = (m.rate_divisor as f64 * run.dt_s * 1e9).round() / 1e9;
        // An unsigned component reads as before; a signed one names its signer's key.
        let src = m.info.source.as_ref().map_or(String::new(), |src| {
            let signed = src.signer.as_ref().map_or(String::new(), |k| format!(", signed by {}", md(&k.fingerprint)));
            format!("{} (sha256 {}…{signed})", md(&src.path), md(&src.sha256[..src.sha256.len().min(12)]))
        });
        let _ = writeln!(s, "| {} | {} | {} | {} | {} step(s) = {} s | {} |", m.slot, md(&m.info.name), md(&m.info.version), md(&m.info.kind), m.rate_divisor, every, src);
    }
    // Who made each component that says so (WIT 0.2.0 models), so a
    // reader of the package knows under which terms it was shared.
    let stated: Vec<_> = run.modules.iter().filter_map(|m| m.info.provenance.as_ref().map(|p| (m, p))).collect();
    if !stated.is_empty() {
        let _ = writeln!(s);
        for (m, p) in stated {
            let url = p.url.as_ref().map_or(String::new(), |u| format!(", {}", md(u)));
            let _ = writeln!(s, "- {} model `{}`: by {}, licence {}{url}", m.slot, md(&m.info.name), md(&p.author), md(&p.license));
        }
    }

    let _ = writeln!(s, "\n## Results\n");
    let _ = writeln!(s, "- Final distance: {:.3} km", run.distance_km());
    let _ = writeln!(s, "- Initial SoC: {:.4}", run.soc_initial);
    let _ = writeln!(s, "- Final SoC: {:.4}", last.soc);
    let _ = writeln!(s, "- Net energy: {:.2} Wh", wh(l.net_j()));
    let km = run.distance_km();
    let wall = if km > 0.0 { vehron_engine::plan::wall_energy_j(v, l) / 3.6e6 / km * 100.0 } else { 0.0 };
    let _ = writeln!(s, "- Consumption: {:.2} kWh/100 km at the battery terminals, {wall:.2} kWh/100 km at the wall (`kwh_per_100km_wall`)", run.kwh_per_100km());
    let _ = writeln!(s, "- Regen stored: {:.2} Wh", wh(l.regen_j));
    if let Some(p) = run.cycle_passes {
        let _ = writeln!(s, "- Drive-cycle passes: {p:.3}");
    }
    let _ = writeln!(
        s,
        "- Final temperatures: battery {:.2} °C, motor {:.2} °C, coolant {:.2} °C, cabin {:.2} °C (ambient {:.2} °C)\n",
        last.t_batt_k - vehron_core::ZERO_C_K,
        last.t_motor_k - vehron_core::ZERO_C_K,
        last.t_coolant_k - vehron_core::ZERO_C_K,
        last.t_cabin_k - vehron_core::ZERO_C_K,
        last.t_ambient_k - vehron_core::ZERO_C_K
    );

    let _ = writeln!(s, "## Energy budget\n");
    let _ = writeln!(s, "| term | energy [Wh] |");
    let _ = writeln!(s, "|---|---:|");
    for term in crate::energy_terms::by_section() {
        if term.section == Section::Total {
            let _ = writeln!(s, "| **{}** ({}) | **{:.2}** |", term.label, term.about, term.wh(l));
        } else {
            let _ = writeln!(s, "| {} | {:.2} |", term.label, term.wh(l));
        }
    }
    let [road, dc] = l.balance_residuals();
    let _ = writeln!(s, "\nBalance residuals (relative): road load {road:.2e}, DC bus {dc:.2e}.\n");

    let warnings = crate::summary::warnings(inputs, run);
    let _ = writeln!(s, "## Warnings\n");
    if warnings.is_empty() {
        let _ = writeln!(s, "None.\n");
    } else {
        for w in &warnings {
            let lines: Vec<String> = w.lines().map(md).collect();
            let _ = writeln!(s, "- {}", lines.join("\n  "));
        }
        s.push('\n');
    }

    let _ = writeln!(s, "## Files\n");
    let _ = writeln!(s, "- `summary.json`: headline figures, energy books, models, input hashes");
    let _ = writeln!(s, "- `timeseries.csv`: one row per recorded step");
    if with_plots {
        let _ = writeln!(s, "- `plots/`: motion, soc, power, temperatures, energy_budget (PNG and SVG)");
    }
    let _ = writeln!(s, "- `vehicle.yaml` / `testcase.yaml`: the inputs as given; referenced files are under `inputs/`");
    let _ = writeln!(s, "- `vehicle_resolved.yaml` / `testcase_resolved.yaml`: every setting with its default filled in");
    let _ = writeln!(s, "- `manifest.json`: size and SHA-256 of every file\n");
    columns_section(&mut s, run);

    let _ = writeln!(s, "## Run it again\n");
    let _ = writeln!(s, "From this folder (the new package goes beside this one, never inside it):\n");
    let _ = writeln!(s, "```sh\nvehron run --vehicle vehicle.yaml --testcase testcase.yaml --output ..\n```");
    let has_refs = crate::input_files(inputs).iter().any(|(d, _)| d.starts_with("inputs/"));
    if has_refs {
        let _ = writeln!(
            s,
            "\nThe YAML files name their drive cycle, motor map or models by their original paths; copies are in `inputs/`. \
             A file that sits beside the YAML under the same name is found too, so copy them next to the YAML (or fix the paths) if the originals are gone."
        );
    }
    s
}
