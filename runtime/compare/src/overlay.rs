//! Overlay plots: one line per package on a shared time axis, the legend
//! in its own column to the right of the data, PNG and SVG drawn from the
//! same points (each package's per-pixel min/max envelope).

use crate::model::fmt_num;
use crate::series::Series;
use crate::table::shorten;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::sync::Once;

/// The case writer's embedded DejaVu Sans (see its assets/ licence
/// file), so plots look the same on every machine without system fonts.
static FONT: &[u8] = include_bytes!("../../case/assets/DejaVuSans.ttf");
/// The name SVG viewers see as `font-family`, so they fall back to
/// their own sans-serif; registering the case crate's same bytes under
/// it again is harmless.
const FAMILY: &str = "sans-serif";

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are the case crate's font, which its own test checks.
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT);
        let _ = plotters::style::register_font(FAMILY, FontStyle::Bold, FONT);
    });
}

/// One overlay plot: file stem, title, y-axis label, panels (column and
/// panel caption), pixel size.
pub struct Overlay {
    pub name: &'static str,
    pub title: &'static str,
    pub y_label: &'static str,
    pub panels: &'static [(&'static str, &'static str)],
    pub size: (u32, u32),
}

/// The overlay plots of a comparison folder, in this order.
pub const OVERLAYS: [Overlay; 4] = [
    Overlay { name: "speed", title: "Vehicle speed", y_label: "Speed [km/h]", panels: &[("v_kmh", "")], size: (1100, 480) },
    Overlay { name: "soc", title: "Battery state of charge", y_label: "SoC [%]", panels: &[("soc", "")], size: (1100, 480) },
    Overlay { name: "battery_power", title: "Power at the battery terminals (discharge positive)", y_label: "Power [kW]", panels: &[("p_batt_w", "")], size: (1100, 480) },
    Overlay { name: "temperatures", title: "Temperatures", y_label: "Temperature [°C]", panels: &[("t_batt_c", "Battery"), ("t_motor_c", "Motor"), ("t_cabin_c", "Cabin")], size: (1100, 860) },
];

/// Distinct line colours, one per package (cycled beyond eight).
const PALETTE: [RGBColor; 8] =
    [RGBColor(31, 119, 180), RGBColor(214, 39, 40), RGBColor(44, 160, 44), RGBColor(255, 127, 14), RGBColor(148, 103, 189), RGBColor(23, 190, 207), RGBColor(140, 86, 75), RGBColor(227, 119, 194)];

/// A package's line: its label and legend text, and its series.
pub struct Line<'a> {
    pub label: String,
    pub caption: [String; 2],
    pub series: &'a Series,
}

type Area<DB> = DrawingArea<DB, plotters::coord::Shift>;
type Res = Result<(), String>;
const LEGEND_W: u32 = 250;
const GREY_TEXT: RGBColor = RGBColor(85, 96, 108);

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// The SVG text of `plot`.
pub fn svg(plot: &Overlay, lines: &[Line]) -> Result<String, String> {
    register_font();
    let mut s = String::with_capacity(256 * 1024);
    {
        let root = SVGBackend::with_string(&mut s, plot.size).into_drawing_area();
        draw(plot, lines, &root, false)?;
        root.present().map_err(err)?;
    }
    Ok(s)
}

/// `plot` as a PNG file at `path`.
pub fn png(plot: &Overlay, lines: &[Line], path: &std::path::Path) -> Res {
    register_font();
    let root = BitMapBackend::new(path, plot.size).into_drawing_area();
    draw(plot, lines, &root, true)?;
    root.present().map_err(err)
}

fn draw<DB: DrawingBackend>(plot: &Overlay, lines: &[Line], root: &Area<DB>, segments: bool) -> Res
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    let (top, body) = root.split_vertically(44);
    let (w, h) = top.dim_in_pixel();
    let title = TextStyle::from((FAMILY, 20).into_font().style(FontStyle::Bold)).color(&BLACK).pos(Pos::new(HPos::Center, VPos::Center));
    top.draw_text(&format!("{} — {} runs", plot.title, lines.len()), &title, (w as i32 / 2, h as i32 / 2 + 4)).map_err(err)?;
    let (bw, _) = body.dim_in_pixel();
    let (charts, legend) = body.split_horizontally(bw.saturating_sub(LEGEND_W));
    draw_legend(&legend, lines)?;
    let t_end = lines.iter().map(|l| l.series.t_end_s).fold(0.0f64, f64::max).max(1e-9);
    let panels = charts.split_evenly((plot.panels.len(), 1));
    for (area, (column, caption)) in panels.iter().zip(plot.panels) {
        let points: Vec<Vec<(f64, f64)>> = lines.iter().map(|l| l.series.points(column)).collect();
        panel(area, caption, plot.y_label, t_end, &points, segments)?;
    }
    Ok(())
}

fn y_range(points: &[Vec<(f64, f64)>]) -> (f64, f64) {
    let (lo, hi) = points.iter().flatten().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p.1), hi.max(p.1)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    // A flat line still gets a visible band around it.
    let pad = if span > lo.abs().max(hi.abs()) * 1e-9 { span * 0.06 } else { lo.abs().max(1.0) * 0.05 };
    (lo - pad, hi + pad)
}

fn panel<DB: DrawingBackend>(area: &Area<DB>, caption: &str, y_label: &str, t_end: f64, points: &[Vec<(f64, f64)>], segments: bool) -> Res
where
    DB::ErrorType: 'static,
{
    let (y0, y1) = y_range(points);
    let mut builder = ChartBuilder::on(area);
    builder.margin(10).margin_right(16).x_label_area_size(42).y_label_area_size(72);
    if !caption.is_empty() {
        builder.caption(caption, (FAMILY, 16));
    }
    let mut chart = builder.build_cartesian_2d(0.0..t_end, y0..y1).map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("Time [s]")
        .y_desc(y_label)
        .label_style((FAMILY, 13))
        .axis_desc_style((FAMILY, 14))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(205, 205, 205))
        .x_label_formatter(&|x| fmt_num(*x))
        .y_label_formatter(&|y| fmt_num(*y))
        .draw()
        .map_err(err)?;
    for (i, pts) in points.iter().enumerate() {
        let style = PALETTE[i % PALETTE.len()].stroke_width(2);
        if segments {
            // The bitmap backend joins a polyline with unlimited miters:
            // an envelope's sharp turns would spike; segments cannot.
            chart.draw_series(pts.windows(2).map(|w| PathElement::new(vec![w[0], w[1]], style))).map_err(err)?;
        } else {
            chart.draw_series(LineSeries::new(pts.iter().copied(), style)).map_err(err)?;
        }
    }
    Ok(())
}

fn draw_legend<DB: DrawingBackend>(area: &Area<DB>, lines: &[Line]) -> Res
where
    DB::ErrorType: 'static,
{
    let left = |size: u32, color: &'static RGBColor| TextStyle::from((FAMILY, size).into_font()).color(color).pos(Pos::new(HPos::Left, VPos::Center));
    area.draw_text("Runs", &TextStyle::from((FAMILY, 14).into_font().style(FontStyle::Bold)).color(&BLACK).pos(Pos::new(HPos::Left, VPos::Center)), (8, 24)).map_err(err)?;
    for (i, l) in lines.iter().enumerate() {
        let y = 52 + 46 * i as i32;
        let color = PALETTE[i % PALETTE.len()];
        area.draw(&PathElement::new(vec![(8, y), (32, y)], color.stroke_width(3))).map_err(err)?;
        let first = format!("{}  {}", l.label, shorten(&vehron_core::text::label(&l.caption[0]), 26));
        area.draw_text(&first, &left(13, &BLACK), (40, y)).map_err(err)?;
        area.draw_text(&shorten(&vehron_core::text::label(&l.caption[1]), 30), &left(12, &GREY_TEXT), (40, y + 17)).map_err(err)?;
    }
    Ok(())
}
