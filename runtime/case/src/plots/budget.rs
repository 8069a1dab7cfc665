//! The energy budget as horizontal bars, one colour per group of terms,
//! with a legend naming every colour drawn.

use super::legend::{draw_legend, Entry, Swatch, LEGEND_GAP_PX, LEGEND_PX};
use super::style::{text, tick_label, tint_color, tint_label, FAMILY, TINTS};
use crate::energy_terms::Tint;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

/// One bar: its label, energy in Wh and colour group.
pub type Bar = (&'static str, f64, Tint);

/// Draws `bars` on `area`, the first at the top.
pub fn draw_budget<DB: DrawingBackend>(area: &DrawingArea<DB, plotters::coord::Shift>, bars: &[Bar]) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    // The bars get the same guard as the lines: finite, bounded values.
    let bounded = |v: f64| if v.is_finite() { v.clamp(-crate::envelope::CLAMP_ABS, crate::envelope::CLAMP_ABS) } else { 0.0 };
    let terms: Vec<Bar> = bars.iter().map(|&(name, v, t)| (name, bounded(v), t)).collect();
    let n = terms.len() as i32;
    let lo = terms.iter().map(|t| t.1).fold(0.0f64, f64::min);
    let hi = terms.iter().map(|t| t.1).fold(0.0f64, f64::max);
    let span = (hi - lo).max(1.0);
    let (x0, x1) = (lo - span * if lo < 0.0 { 0.18 } else { 0.02 }, hi + span * 0.18);
    let mut chart = ChartBuilder::on(area)
        .caption("Energy terms of the run (regen and charge stored shown negative)", (FAMILY, 16))
        .margin(8)
        .margin_right(LEGEND_PX + LEGEND_GAP_PX as u32)
        .x_label_area_size(40)
        .y_label_area_size(180)
        .build_cartesian_2d(x0..x1, (0..n.max(1) - 1).into_segmented())
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_y_mesh()
        .x_desc("Energy [Wh]")
        .label_style((FAMILY, 13))
        .axis_desc_style((FAMILY, 14))
        .light_line_style(RGBColor(240, 240, 240))
        .bold_line_style(RGBColor(210, 210, 210))
        .y_labels(terms.len())
        .x_label_formatter(&|x| tick_label(*x))
        .y_label_formatter(&|y| match y {
            SegmentValue::CenterOf(i) | SegmentValue::Exact(i) => {
                // index 0 at the bottom: list the first term at the top
                let k = n - 1 - *i;
                usize::try_from(k).ok().and_then(|k| terms.get(k)).map_or(String::new(), |t| t.0.to_string())
            }
            SegmentValue::Last => String::new(),
        })
        .draw()
        .map_err(err)?;
    let rects = terms.iter().enumerate().map(|(k, &(_, v, tint))| {
        let i = n - 1 - k as i32;
        let mut r = Rectangle::new([(0.0, SegmentValue::Exact(i)), (v, SegmentValue::Exact(i + 1))], tint_color(tint).mix(0.85).filled());
        r.set_margin(4, 4, 0, 0);
        r
    });
    chart.draw_series(rects).map_err(err)?;
    let labels = terms.iter().enumerate().map(|(k, &(_, v, _))| {
        let i = n - 1 - k as i32;
        let anchor = if v >= 0.0 { HPos::Left } else { HPos::Right };
        let gap = span * 0.01 * if v >= 0.0 { 1.0 } else { -1.0 };
        Text::new(format!("{:.1}", v + 0.0), (v + gap, SegmentValue::CenterOf(i)), text(12, anchor, VPos::Center))
    });
    chart.draw_series(labels).map_err(err)?;
    let used: Vec<Tint> = TINTS.into_iter().filter(|t| terms.iter().any(|b| b.2 == *t)).collect();
    let entries: Vec<Entry> = used.iter().map(|&t| Entry { label: tint_label(t), color: tint_color(t), swatch: Swatch::Box }).collect();
    let (xs, ys) = chart.plotting_area().get_pixel_range();
    let base = area.get_base_pixel();
    draw_legend(area, (xs.end - base.0 + LEGEND_GAP_PX, ys.start - base.1), &entries)?;
    Ok(())
}
