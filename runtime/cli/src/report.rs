//! What a person sees on stderr: the spec sheet, progress, the headline.
//! Names and messages from the inputs pass through [`shown`] so that no
//! control character (an escape sequence) reaches the terminal.

use std::io::{IsTerminal, Write};
use std::path::Path;
use vehron_config::{TestcaseConfig, VehicleConfig};
use vehron_core::Bus;
use vehron_engine::RunResult;

/// Input text for one line of the terminal.
pub fn shown(s: &str) -> String {
    vehron_core::text::terminal(s)
}

/// Prints a message that may span lines (an error or warning with its
/// hint) with every other control character made visible.
pub fn say(message: &impl std::fmt::Display) {
    eprintln!("{}", vehron_core::text::terminal_lines(&message.to_string()));
}

pub fn spec_sheet(v: &VehicleConfig, t: &TestcaseConfig) {
    let b = &v.body;
    let bat = &v.battery;
    let route = match &t.cycle {
        Some(c) => format!("drive cycle {} ({:.0} s, {:.3} km per pass)", shown(&c.name), c.duration_s(), c.distance_m() / 1000.0),
        None => format!("constant {:.1} km/h", t.route.target_speed_kmh),
    };
    eprintln!("vehicle   {} — {:.0} kg + {:.0} kg payload, CdA {:.3} m², Crr {}", shown(&b.name), v.mass_kg(), t.payload_kg(), b.drag_coefficient * b.frontal_area_m2, v.tyre.rolling_resistance_coeff);
    eprintln!("battery   {} {:.1} kWh @ {:.0} V, SoC {:.3} in [{}, {}]", bat.model, bat.capacity_kwh, bat.nominal_voltage_v, bat.soc_init, bat.soc_min, bat.soc_max);
    eprintln!("motor     {} {:.0} kW / {:.0} N·m, β = {}", v.motor.model, v.motor.peak_power_kw, v.motor.peak_torque_nm, v.motor.regen_blend_factor);
    eprintln!("testcase  {} — {route}, {:.1} °C, dt {} s", shown(&t.identity.name), t.environment.ambient_temp_c, t.simulation.dt_s);
}

pub struct Progress {
    quiet: bool,
    tty: bool,
    next_plain: f64,
}

impl Progress {
    pub fn new(quiet: bool) -> Self {
        Self { quiet, tty: std::io::stderr().is_terminal(), next_plain: 0.1 }
    }

    pub fn update(&mut self, fraction: f64, bus: &Bus) {
        if self.quiet {
            return;
        }
        let f = fraction.min(1.0);
        if self.tty {
            let filled = (f * 30.0) as usize;
            eprint!("\r[{}{}] {:5.1} %  {:8.3} km  SoC {:.4}", "#".repeat(filled), " ".repeat(30 - filled), f * 100.0, bus.distance_m / 1000.0, bus.soc);
            let _ = std::io::stderr().flush();
        } else if f >= self.next_plain {
            eprintln!("progress {:3.0} %  distance {:.3} km  soc {:.4}", f * 100.0, bus.distance_m / 1000.0, bus.soc);
            self.next_plain += 0.1;
        }
    }

    pub fn finish(&mut self) {
        if self.tty && !self.quiet {
            eprintln!();
        }
    }
}

pub fn headline(run: &RunResult, vehicle: &vehron_config::VehicleConfig, dir: &Path) {
    for w in &run.warnings {
        say(&format!("warning: {w}"));
    }
    eprintln!("distance  {:.3} km in {:.1} s ({})", run.distance_km(), run.sim_time_s(), run.stop.as_str());
    eprintln!("SoC       {:.4} → {:.4}", run.soc_initial, run.last().soc);
    if run.stop == vehron_engine::StopReason::SocMin {
        eprintln!("range     {:.1} km from SoC {:.3} to soc_min", run.distance_km(), run.soc_initial);
    }
    eprintln!("energy    {}", vehron_case::energy_terms::headline(&run.ledger));
    // Published WLTP figures are wall energy, so the headline gives both.
    let km = run.distance_km();
    let wall = if km > 0.0 { vehron_engine::plan::wall_energy_j(vehicle, &run.ledger) / 3.6e6 / km * 100.0 } else { 0.0 };
    eprintln!("          {:.2} kWh/100 km at the battery terminals, {wall:.2} at the wall", run.kwh_per_100km());
    eprintln!("case      {}", shown(&dir.display().to_string()));
}
