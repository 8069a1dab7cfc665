//! Overlay plots: one series per package on a shared time axis, drawn
//! with the case writer's own panels (per-pixel min/max band and mean
//! line, legend beside the frame, fitted title), so a comparison reads
//! like the packages it compares and PNG and SVG show the same shapes.

use crate::series::Series;
use crate::table::shorten;
use plotters::prelude::*;
use vehron_case::envelope::Sample;
use vehron_case::plots::panels::{draw_panel, Panel, Series as PanelSeries};
use vehron_case::plots::{style, title};

/// One overlay plot: file stem, title, y-axis label, whether the value
/// axis reaches zero, panels (column and panel caption), pixel size.
pub struct Overlay {
    pub name: &'static str,
    pub title: &'static str,
    pub y_label: &'static str,
    pub include_zero: bool,
    pub panels: &'static [(&'static str, &'static str)],
    pub size: (u32, u32),
}

/// The overlay plots of a comparison folder, in this order.
pub const OVERLAYS: [Overlay; 4] = [
    Overlay { name: "speed", title: "Vehicle speed", y_label: "Speed [km/h]", include_zero: true, panels: &[("v_kmh", "Speed")], size: (1100, 480) },
    Overlay { name: "soc", title: "Battery state of charge", y_label: "SoC [%]", include_zero: true, panels: &[("soc", "State of charge")], size: (1100, 480) },
    Overlay {
        name: "battery_power",
        title: "Power at the battery terminals",
        y_label: "Power [kW]",
        include_zero: true,
        panels: &[("p_batt_w", "Battery terminals (discharge positive)")],
        size: (1100, 480),
    },
    Overlay {
        name: "temperatures",
        title: "Temperatures",
        y_label: "Temperature [°C]",
        include_zero: false,
        panels: &[("t_batt_c", "Battery"), ("t_motor_c", "Motor"), ("t_cabin_c", "Cabin")],
        size: (1100, 860),
    },
];

/// A package's line: its label (A, B, ...), vehicle and testcase names,
/// and its series.
pub struct Line<'a> {
    pub label: String,
    pub caption: [String; 2],
    pub series: &'a Series,
}

type Area<DB> = DrawingArea<DB, plotters::coord::Shift>;

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// The SVG text of `plot`.
pub fn svg(plot: &Overlay, lines: &[Line]) -> Result<String, String> {
    style::register_font();
    let mut s = String::with_capacity(256 * 1024);
    {
        let root = SVGBackend::with_string(&mut s, plot.size).into_drawing_area();
        draw(plot, lines, &root)?;
        root.present().map_err(err)?;
    }
    Ok(s)
}

/// `plot` as a PNG file at `path`.
pub fn png(plot: &Overlay, lines: &[Line], path: &std::path::Path) -> Result<(), String> {
    style::register_font();
    let root = BitMapBackend::new(path, plot.size).into_drawing_area();
    draw(plot, lines, &root)?;
    root.present().map_err(err)
}

fn draw<DB: DrawingBackend>(plot: &Overlay, lines: &[Line], root: &Area<DB>) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    let body = title::draw_title(root, &format!("{} — {} runs", plot.title, lines.len()))?;
    // The legend names each run by its letter and vehicle; the page's
    // table says which package each letter is.
    let labels: Vec<String> = lines.iter().map(|l| format!("{} · {}", l.label, shorten(&vehron_core::text::label(&l.caption[0]), 40))).collect();
    let t_end_s = lines.iter().map(|l| l.series.t_end_s()).fold(0.0f64, f64::max);
    let areas = body.split_evenly((plot.panels.len(), 1));
    for (area, (column, caption)) in areas.iter().zip(plot.panels) {
        let samples: Vec<Vec<Sample>> = lines.iter().map(|l| l.series.samples(column)).collect();
        let series = labels.iter().zip(&samples).map(|(label, s)| PanelSeries { label, samples: s }).collect();
        draw_panel(area, &Panel { caption, y_label: plot.y_label, include_zero: plot.include_zero, series, t_end_s, legend: true })?;
    }
    Ok(())
}
