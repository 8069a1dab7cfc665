//! The case plots, as PNG and SVG, drawn with plotters and the embedded
//! DejaVu Sans (no system fonts needed). Series come from the run's
//! [`Envelope`]: at most [`crate::envelope::BUCKETS`] min/max/mean
//! buckets, folded again into pixel columns ([`band`]), so peaks survive,
//! drawing stays fast and neither memory nor file size grows with the run.
//! Plotters is only ever given finite values with a finite axis span
//! (its tick search does not end on a non-finite range); a plot whose
//! data had non-finite or clamped values says so in its caption.
//!
//! The drawing primitives (title fitting, band drawing, legends, palette)
//! are public for other crates drawing VEHRON figures.

pub mod band;
pub mod budget;
pub mod legend;
pub mod panels;
pub mod style;
pub mod title;
#[cfg(test)]
mod tests;

use crate::envelope::{Envelope, Sample, CHANNELS};
use band::Frame;
use panels::{draw_panel, Panel, Series};
use plotters::prelude::*;
use vehron_engine::RunResult;

/// Series extracted once from the run, shared by all plots.
pub struct PlotData {
    /// Samples of each channel, in [`CHANNELS`]' order.
    pub series: Vec<Vec<Sample>>,
    /// Per channel: values not drawn (non-finite) or clamped.
    pub altered: Vec<u64>,
    pub t_end_s: f64,
    pub energy: Vec<budget::Bar>,
    pub title: String,
}

fn channel(name: &str) -> usize {
    CHANNELS.iter().position(|c| c.column == name).expect("a plotted channel")
}

impl PlotData {
    pub fn new(run: &RunResult, envelope: &Envelope, title: String) -> Self {
        let energy = crate::energy_terms::bars(&run.ledger);
        Self::from_envelope(envelope, energy, title)
    }

    /// Plot data of `envelope` with energy-budget `energy`.
    pub fn from_envelope(envelope: &Envelope, energy: Vec<budget::Bar>, title: String) -> Self {
        PlotData {
            series: (0..CHANNELS.len()).map(|c| envelope.samples(c)).collect(),
            altered: (0..CHANNELS.len()).map(|c| envelope.dropped(c)).map(|d| d.non_finite + d.clamped).collect(),
            t_end_s: envelope.t_end_s(),
            energy,
            // No font draws a control character and XML 1.0 forbids most;
            // plotters escapes `<`, `&` and quotes itself.
            title: vehron_core::text::label(&title),
        }
    }

    fn get(&self, name: &str) -> &[Sample] {
        &self.series[channel(name)]
    }

    /// Values of the named channels that could not be drawn as they were.
    fn altered_in(&self, names: &[&str]) -> u64 {
        names.iter().map(|n| self.altered[channel(n)]).sum()
    }
}

/// The plots of a case: file stem and pixel size.
pub const PLOTS: [(&str, (u32, u32)); 5] = [("motion", (1100, 900)), ("soc", (1100, 500)), ("power", (1100, 900)), ("temperatures", (1100, 550)), ("energy_budget", (1100, 650))];

/// Renders plot `name` as SVG text.
pub fn render_svg(data: &PlotData, name: &str, size: (u32, u32)) -> Result<String, String> {
    style::register_font();
    let mut s = String::with_capacity(256 * 1024);
    {
        let root = SVGBackend::with_string(&mut s, size).into_drawing_area();
        draw(data, name, &root)?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(s)
}

/// Renders plot `name` as a PNG file at `path`.
pub fn render_png(data: &PlotData, name: &str, size: (u32, u32), path: &std::path::Path) -> Result<(), String> {
    style::register_font();
    let root = BitMapBackend::new(path, size).into_drawing_area();
    draw(data, name, &root)?;
    root.present().map_err(|e| e.to_string())
}

/// A panel's channels: (column, legend label, drawn negated).
type Channels<'a> = &'a [(&'a str, &'a str, bool)];

/// Draws plot `name` on `root`; returns the data frame of each panel.
fn draw<DB: DrawingBackend>(d: &PlotData, name: &str, root: &DrawingArea<DB, plotters::coord::Shift>) -> Result<Vec<Frame>, String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let heading = match name {
        "motion" => "Motion",
        "soc" => "State of charge",
        "power" => "Power",
        "temperatures" => "Temperatures",
        "energy_budget" => "Energy budget",
        other => return Err(format!("unknown plot `{other}`")),
    };
    let body = title::draw_title(root, &format!("{heading} — {}", d.title))?;
    // Negated channels are stored once per plot call, beside the originals.
    let negated: Vec<Vec<Sample>> = CHANNELS.iter().enumerate().map(|(c, _)| d.series[c].iter().map(|s| Sample { min: -s.max, max: -s.min, mean: -s.mean, ..*s }).collect()).collect();
    let panel = |area: &DrawingArea<DB, plotters::coord::Shift>, caption: &str, y_label: &str, include_zero: bool, legend: bool, chans: Channels| {
        let names: Vec<&str> = chans.iter().map(|c| c.0).collect();
        let altered = d.altered_in(&names);
        let caption = if altered > 0 { format!("{caption} ({altered} non-finite or out-of-range values not drawn as they were)") } else { caption.to_string() };
        let series = chans.iter().map(|&(c, label, neg)| Series { label, samples: if neg { &negated[channel(c)] } else { d.get(c) } }).collect();
        draw_panel(area, &Panel { caption: &caption, y_label, include_zero, series, t_end_s: d.t_end_s, legend })
    };
    match name {
        "motion" => {
            let p = body.split_evenly((3, 1));
            Ok(vec![
                panel(&p[0], "Speed", "Speed [km/h]", false, false, &[("v_kmh", "speed", false)])?,
                panel(&p[1], "Acceleration", "Acceleration [m/s²]", false, false, &[("a_ms2", "acceleration", false)])?,
                panel(&p[2], "Distance", "Distance [km]", true, false, &[("distance_km", "distance", false)])?,
            ])
        }
        "soc" => Ok(vec![panel(&body, "Battery state of charge", "SoC [%]", true, false, &[("soc", "SoC", false)])?]),
        "power" => {
            let p = body.split_evenly((3, 1));
            Ok(vec![
                panel(&p[0], "Traction (drawn) and regen (recovered, negative) at the DC bus", "Power [kW]", true, true, &[("p_drive_w", "drive", false), ("p_regen_w", "regen", true)])?,
                panel(&p[1], "Battery terminals (negative while charging)", "Power [kW]", true, true, &[("p_batt_w", "battery terminals", false)])?,
                panel(&p[2], "Auxiliaries and HVAC (electric)", "Power [kW]", true, true, &[("p_aux_w", "auxiliaries", false), ("p_hvac_w", "HVAC", false)])?,
            ])
        }
        "temperatures" => {
            let chans = [("t_ambient_c", "ambient", false), ("t_batt_c", "battery", false), ("t_motor_c", "motor", false), ("t_coolant_c", "coolant", false), ("t_cabin_c", "cabin", false)];
            Ok(vec![panel(&body, "Ambient, battery, motor, coolant and cabin", "Temperature [°C]", false, true, &chans)?])
        }
        _ => budget::draw_budget(&body, &d.energy).map(|()| Vec::new()),
    }
}
