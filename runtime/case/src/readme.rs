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

/// How each kind of figure is written, shared by this README and
/// `report.html` so a number reads the same in both.
pub(crate) mod figure {
    pub fn km(x: f64) -> String {
        format!("{x:.3}")
    }
    pub fn soc(x: f64) -> String {
        format!("{x:.4}")
    }
    pub fn wh(x: f64) -> String {
        format!("{x:.2}")
    }
    pub fn kwh_per_100km(x: f64) -> String {
        format!("{x:.2}")
    }
    pub fn celsius(x: f64) -> String {
        format!("{x:.2}")
    }
    pub fn seconds(x: f64) -> String {
        format!("{x:.1}")
    }
    pub fn passes(x: f64) -> String {
        format!("{x:.3}")
    }
    /// How often a model runs: `N step(s) = T s` (T rounded to 1e-9 s so
    /// 3 × 0.1 s reads 0.3 s).
    pub fn every(rate_divisor: f64, dt_s: f64) -> String {
        let every_s = (rate_divisor * dt_s * 1e9).round() / 1e9;
        format!("{rate_divisor} step(s) = {every_s} s")
    }
    /// A balance residual (relative, tiny when the books close).
    pub fn residual(x: f64) -> String {
        format!("{x:.2e}")
    }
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
    let _ = writeln!(s, "- Time step: {} s ({} steps, {} s simulated)", run.dt_s, run.steps, figure::seconds(run.sim_time_s()));
    let _ = writeln!(s, "- Stopped because: {}\n", run.stop.as_str().replace('_', " "));

    let _ = writeln!(s, "### Models\n");
    let _ = writeln!(s, "| slot | model | version | kind | runs every | source |");
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    for m in &run.modules {
        let every = figure::every(m.rate_divisor as f64, run.dt_s);
        // An unsigned component reads as before; a signed one names its signer's key.
        let src = m.info.source.as_ref().map_or(String::new(), |src| {
            let signed = src.signer.as_ref().map_or(String::new(), |k| format!(", signed by {}", md(&k.fingerprint)));
            format!("{} (sha256 {}…{signed})", md(&src.path), md(&src.sha256[..src.sha256.len().min(12)]))
        });
        let _ = writeln!(s, "| {} | {} | {} | {} | {every} | {} |", m.slot, md(&m.info.name), md(&m.info.version), md(&m.info.kind), src);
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
    let _ = writeln!(s, "- Final distance: {} km", figure::km(run.distance_km()));
    let _ = writeln!(s, "- Initial SoC: {}", figure::soc(run.soc_initial));
    let _ = writeln!(s, "- Final SoC: {}", figure::soc(last.soc));
    let _ = writeln!(s, "- Net energy: {} Wh", figure::wh(wh(l.net_j())));
    let km = run.distance_km();
    let wall = if km > 0.0 { vehron_engine::plan::wall_energy_j(v, l) / 3.6e6 / km * 100.0 } else { 0.0 };
    let _ = writeln!(
        s,
        "- Consumption: {} kWh/100 km at the battery terminals, {} kWh/100 km at the wall (`kwh_per_100km_wall`)",
        figure::kwh_per_100km(run.kwh_per_100km()),
        figure::kwh_per_100km(wall)
    );
    let _ = writeln!(s, "- Regen stored: {} Wh", figure::wh(wh(l.regen_j)));
    if let Some(p) = run.cycle_passes {
        let _ = writeln!(s, "- Drive-cycle passes: {}", figure::passes(p));
    }
    let _ = writeln!(
        s,
        "- Final temperatures: battery {} °C, motor {} °C, coolant {} °C, cabin {} °C (ambient {} °C)\n",
        figure::celsius(last.t_batt_k - vehron_core::ZERO_C_K),
        figure::celsius(last.t_motor_k - vehron_core::ZERO_C_K),
        figure::celsius(last.t_coolant_k - vehron_core::ZERO_C_K),
        figure::celsius(last.t_cabin_k - vehron_core::ZERO_C_K),
        figure::celsius(last.t_ambient_k - vehron_core::ZERO_C_K)
    );

    let _ = writeln!(s, "## Energy budget\n");
    let _ = writeln!(s, "| term | energy [Wh] |");
    let _ = writeln!(s, "|---|---:|");
    for term in crate::energy_terms::by_section() {
        if term.section == Section::Total {
            let _ = writeln!(s, "| **{}** ({}) | **{}** |", term.label, term.about, figure::wh(term.wh(l)));
        } else {
            let _ = writeln!(s, "| {} | {} |", term.label, figure::wh(term.wh(l)));
        }
    }
    let [road, dc] = l.balance_residuals();
    let _ = writeln!(s, "\nBalance residuals (relative): road load {}, DC bus {}.\n", figure::residual(road), figure::residual(dc));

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
    let _ = writeln!(s, "- `report.html`: the same figures, models, inputs and plots on one page that opens offline in any browser");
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
