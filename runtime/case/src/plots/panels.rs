//! One time-series panel: caption, axes with units, a framed data area
//! holding each series as a band and mean line, and a legend beside it.

use super::band::{draw_band, Frame};
use super::legend::{draw_legend, Entry, Swatch, LEGEND_GAP_PX, LEGEND_PX};
use super::style::{series_color, tick_label, FAMILY, FRAME};
use crate::envelope::Sample;
use plotters::prelude::*;

/// One series of a panel.
pub struct Series<'a> {
    pub label: &'a str,
    pub samples: &'a [Sample],
}

/// What a panel shows.
pub struct Panel<'a> {
    pub caption: &'a str,
    pub y_label: &'a str,
    /// Whether the value axis reaches zero (power, distance, SoC).
    pub include_zero: bool,
    pub series: Vec<Series<'a>>,
    /// End of the time axis, s.
    pub t_end_s: f64,
    /// Whether to leave room for, and draw, a legend (panels of one plot
    /// all reserve it, so their time axes line up).
    pub legend: bool,
}

/// The value range of `series`, padded; finite and non-empty whatever
/// the data.
pub fn value_range(series: &[Series], include_zero: bool) -> (f64, f64) {
    let lo = series.iter().flat_map(|s| s.samples.iter().map(|p| p.min)).filter(|v| v.is_finite()).fold(f64::INFINITY, f64::min);
    let hi = series.iter().flat_map(|s| s.samples.iter().map(|p| p.max)).filter(|v| v.is_finite()).fold(f64::NEG_INFINITY, f64::max);
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    let (lo, hi) = if include_zero { (lo.min(0.0), hi.max(0.0)) } else { (lo, hi) };
    let span = hi - lo;
    // A span too small to tell from rounding is drawn as a flat band.
    let pad = if span > lo.abs().max(hi.abs()) * 1e-9 { span * 0.06 } else { lo.abs().max(1.0) * 0.05 };
    (lo - pad, hi + pad)
}

/// Draws `panel` on `area` and returns its data frame in the pixels of
/// the whole picture.
pub fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, plotters::coord::Shift>, panel: &Panel) -> Result<Frame, String>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let (y0, y1) = value_range(&panel.series, panel.include_zero);
    let t_end = if panel.t_end_s.is_finite() && panel.t_end_s > 0.0 { panel.t_end_s } else { 1.0 };
    let right = if panel.legend { LEGEND_PX + LEGEND_GAP_PX as u32 } else { 24 };
    let mut chart = ChartBuilder::on(area)
        .caption(panel.caption, (FAMILY, 16))
        .margin(8)
        .margin_right(right)
        .x_label_area_size(40)
        .y_label_area_size(76)
        .build_cartesian_2d(0.0..t_end, y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("Time [s]")
        .y_desc(panel.y_label)
        .label_style((FAMILY, 13))
        .axis_desc_style((FAMILY, 14))
        // Few light lines: dense ones turn the frame grey once antialiased.
        .max_light_lines(4)
        .light_line_style(RGBColor(240, 240, 240))
        .bold_line_style(RGBColor(212, 212, 212))
        .x_label_formatter(&|x| tick_label(*x))
        .y_label_formatter(&|y| tick_label(*y))
        .draw()
        .map_err(err)?;
    let plot = chart.plotting_area();
    let (xs, ys) = plot.get_pixel_range();
    let (ox, oy) = (xs.start, ys.start);
    // The data is drawn one pixel inside the frame line.
    let frame = Frame { left: 1, top: 1, right: xs.end - xs.start - 2, bottom: ys.end - ys.start - 2 };
    let pixels = plot.strip_coord_spec();
    let to_px = |t: f64, v: f64| {
        let (x, y) = chart.backend_coord(&(t, v));
        (f64::from(x - ox), f64::from(y - oy))
    };
    for (i, s) in panel.series.iter().enumerate() {
        draw_band(&pixels, frame, s.samples, &to_px, series_color(i))?;
    }
    pixels.draw(&Rectangle::new([(0, 0), (frame.right + 1, frame.bottom + 1)], FRAME)).map_err(err)?;
    if panel.legend && !panel.series.is_empty() {
        let entries: Vec<Entry> = panel.series.iter().enumerate().map(|(i, s)| Entry { label: s.label, color: series_color(i), swatch: Swatch::Band }).collect();
        // On the panel's own area: the legend lies outside the plotting area.
        let base = area.get_base_pixel();
        draw_legend(area, (ox - base.0 + frame.right + 1 + LEGEND_GAP_PX, oy - base.1), &entries)?;
    }
    Ok(Frame { left: ox + frame.left, top: oy + frame.top, right: ox + frame.right, bottom: oy + frame.bottom })
}
