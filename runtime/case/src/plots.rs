//! The case plots, as PNG and SVG, drawn with plotters and the embedded
//! DejaVu Sans (no system fonts needed). Series come from the run's
//! [`Envelope`]: about one min/max pair per pixel of width, so peaks
//! survive, drawing stays fast and memory does not grow with the run.
//! Plotters is only ever given finite values with a finite axis span
//! (its tick search does not end on a non-finite range); a plot whose
//! data had non-finite or clamped values says so in its caption.

use crate::energy_terms::Tint;
use crate::envelope::{Envelope, CHANNELS};
use plotters::prelude::*;
use std::sync::Once;
use vehron_engine::RunResult;

/// DejaVu Sans Book (see assets/DejaVuSans-LICENSE.txt).
static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";

/// Upper bound of points drawn per series.
pub const MAX_POINTS: usize = 2 * crate::envelope::BUCKETS + 2;

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType font, checked by a test.
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT);
        let _ = plotters::style::register_font(FAMILY, FontStyle::Bold, FONT);
    });
}

/// One drawn series: (time s, value) points, all finite.
pub type Points = Vec<(f64, f64)>;

/// Series extracted once from the run, shared by all plots.
pub struct PlotData {
    /// Points of each channel, in [`CHANNELS`]' order.
    pub series: Vec<Points>,
    /// Per channel: values not drawn (non-finite) or clamped.
    pub altered: Vec<u64>,
    pub t_end_s: f64,
    pub energy: Vec<(&'static str, f64, RGBColor)>,
    pub title: String,
}

fn channel(name: &str) -> usize {
    CHANNELS.iter().position(|c| c.column == name).expect("a plotted channel")
}

impl PlotData {
    pub fn new(run: &RunResult, envelope: &Envelope, title: String) -> Self {
        let series = (0..CHANNELS.len()).map(|c| envelope.points(c)).collect();
        let altered = (0..CHANNELS.len()).map(|c| envelope.dropped(c)).map(|d| d.non_finite + d.clamped).collect();
        PlotData {
            series,
            altered,
            t_end_s: envelope.t_end_s(),
            energy: energy_terms(run),
            // No font draws a control character and XML 1.0 forbids most;
            // plotters escapes `<`, `&` and quotes itself.
            title: vehron_core::text::label(&title),
        }
    }

    fn get(&self, name: &str) -> &Points {
        &self.series[channel(name)]
    }

    /// Values of the named channels that could not be drawn as they were.
    fn altered_in(&self, names: &[&str]) -> u64 {
        names.iter().map(|n| self.altered[channel(n)]).sum()
    }
}

/// The energy-budget bars of the run, coloured by their group.
fn energy_terms(run: &RunResult) -> Vec<(&'static str, f64, RGBColor)> {
    crate::energy_terms::bars(&run.ledger).into_iter().map(|(label, wh, tint)| (label, wh, tint_color(tint))).collect()
}

fn tint_color(tint: Tint) -> RGBColor {
    match tint {
        Tint::RoadLoad => RGBColor(31, 119, 180),
        Tint::Loss => RGBColor(255, 127, 14),
        Tint::DcBus => RGBColor(44, 160, 44),
        Tint::Battery => RGBColor(214, 39, 40),
    }
}

/// The plots of a case: file stem and pixel size.
pub const PLOTS: [(&str, (u32, u32)); 5] = [("motion", (1100, 900)), ("soc", (1100, 500)), ("power", (1100, 600)), ("temperatures", (1100, 550)), ("energy_budget", (1100, 650))];

const PALETTE: [RGBColor; 6] = [RGBColor(31, 119, 180), RGBColor(214, 39, 40), RGBColor(44, 160, 44), RGBColor(255, 127, 14), RGBColor(148, 103, 189), RGBColor(23, 190, 207)];

type Res = Result<(), String>;

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Renders plot `name` as SVG text.
pub fn render_svg(data: &PlotData, name: &str, size: (u32, u32)) -> Result<String, String> {
    register_font();
    let mut s = String::with_capacity(256 * 1024);
    {
        let root = SVGBackend::with_string(&mut s, size).into_drawing_area();
        draw(data, name, &root, Joins::Polyline)?;
        root.present().map_err(err)?;
    }
    Ok(s)
}

/// Renders plot `name` as a PNG file at `path`.
pub fn render_png(data: &PlotData, name: &str, size: (u32, u32), path: &std::path::Path) -> Res {
    register_font();
    let root = BitMapBackend::new(path, size).into_drawing_area();
    draw(data, name, &root, Joins::Segments)?;
    root.present().map_err(err)
}

/// How a thick line is drawn. The bitmap backend joins the segments of a
/// polyline with unlimited miters, so the sharp turns of a min/max
/// envelope shoot spikes across the plot; drawn as separate segments they
/// cannot. SVG viewers limit miters themselves, and one polyline is small.
#[derive(Clone, Copy)]
enum Joins {
    Polyline,
    Segments,
}

fn draw<DB: DrawingBackend>(d: &PlotData, name: &str, root: &DrawingArea<DB, plotters::coord::Shift>, joins: Joins) -> Res
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    let (title, body) = split_title(root, name, d);
    title.map_err(err)?;
    let t_end = d.t_end_s;
    let panel = |area: &Area<DB>, caption: &str, y_label: &str, zero: bool, names: &[(&str, &str)]| -> Res {
        let chans: Vec<&str> = names.iter().map(|(c, _)| *c).collect();
        let altered = d.altered_in(&chans);
        let caption = if altered > 0 { format!("{caption} ({altered} non-finite or out-of-range values not drawn as they were)") } else { caption.to_string() };
        let series: Vec<(&str, &Points)> = names.iter().map(|(c, label)| (*label, d.get(c))).collect();
        line_panel(area, &caption, y_label, zero, (t_end, joins), &series)
    };
    match name {
        "motion" => {
            let panels = body.split_evenly((3, 1));
            panel(&panels[0], "Speed", "Speed [km/h]", false, &[("v_kmh", "speed")])?;
            panel(&panels[1], "Acceleration", "Acceleration [m/s²]", false, &[("a_ms2", "acceleration")])?;
            panel(&panels[2], "Distance", "Distance [km]", true, &[("distance_km", "distance")])
        }
        "soc" => panel(&body, "Battery state of charge", "SoC [%]", true, &[("soc", "SoC")]),
        "power" => panel(
            &body,
            "Electrical power on the DC bus",
            "Power [kW]",
            true,
            &[("p_drive_w", "drive"), ("p_regen_w", "regen (recovered)"), ("p_hvac_w", "HVAC"), ("p_aux_w", "auxiliaries"), ("p_batt_w", "battery terminals")],
        ),
        "temperatures" => {
            panel(&body, "Temperatures", "Temperature [°C]", true, &[("t_ambient_c", "ambient"), ("t_batt_c", "battery"), ("t_motor_c", "motor"), ("t_coolant_c", "coolant"), ("t_cabin_c", "cabin")])
        }
        "energy_budget" => energy_bars(&body, &d.energy),
        other => Err(format!("unknown plot `{other}`")),
    }
}

type Area<DB> = DrawingArea<DB, plotters::coord::Shift>;

fn split_title<DB: DrawingBackend>(root: &Area<DB>, name: &str, d: &PlotData) -> (Result<(), String>, Area<DB>) {
    let heading = match name {
        "motion" => "Motion",
        "soc" => "State of charge",
        "power" => "Power",
        "temperatures" => "Temperatures",
        _ => "Energy budget",
    };
    let (top, body) = root.split_vertically(44);
    let (w, h) = top.dim_in_pixel();
    let style = |size: u32| {
        TextStyle::from((FAMILY, size).into_font().style(FontStyle::Bold))
            .color(&BLACK)
            .pos(plotters::style::text_anchor::Pos::new(plotters::style::text_anchor::HPos::Center, plotters::style::text_anchor::VPos::Center))
    };
    // A long vehicle or testcase name must not run off the picture: the
    // title shrinks to 14 px, then loses its tail to an ellipsis.
    let fits = |text: &str, size: u32| top.estimate_text_size(text, &style(size)).is_ok_and(|(tw, _)| tw + 24 <= w);
    let mut text = format!("{heading} — {}", d.title);
    let size = [22, 20, 18, 16, 14].into_iter().find(|&sz| fits(&text, sz)).unwrap_or(14);
    while !fits(&text, size) && text.chars().count() > heading.chars().count() + 4 {
        let keep = text.chars().count() - 2;
        text = text.chars().take(keep).collect::<String>() + "…";
    }
    let r = top.draw_text(&text, &style(size), (w as i32 / 2, h as i32 / 2 + 4)).map_err(err);
    (r, body)
}

fn range(series: &[(&str, &Points)], include_zero: bool) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for (_, pts) in series {
        for &(_, v) in pts.iter().filter(|p| p.1.is_finite()) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if include_zero {
        lo = lo.min(0.0);
        hi = hi.max(0.0);
    }
    let span = hi - lo;
    // A span too small to tell from rounding is drawn as a flat band.
    let pad = if span > lo.abs().max(hi.abs()) * 1e-9 { span * 0.06 } else { lo.abs().max(1.0) * 0.05 };
    (lo - pad, hi + pad)
}

fn line_panel<DB: DrawingBackend>(area: &Area<DB>, caption: &str, y_label: &str, legend_or_zero: bool, (t_end, joins): (f64, Joins), series: &[(&str, &Points)]) -> Res
where
    DB::ErrorType: 'static,
{
    let include_zero = series.len() > 1 && legend_or_zero;
    let (y0, y1) = range(series, include_zero);
    let t_end = if t_end.is_finite() { t_end.max(1e-9) } else { 1.0 };
    let mut chart =
        ChartBuilder::on(area).caption(caption, (FAMILY, 17)).margin(10).margin_right(24).x_label_area_size(42).y_label_area_size(72).build_cartesian_2d(0.0..t_end, y0..y1).map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("Time [s]")
        .y_desc(y_label)
        .label_style((FAMILY, 13))
        .axis_desc_style((FAMILY, 14))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(205, 205, 205))
        .x_label_formatter(&|x| tick_label(*x))
        .y_label_formatter(&|y| tick_label(*y))
        .draw()
        .map_err(err)?;
    for (i, (label, pts)) in series.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let style = color.stroke_width(2);
        let drawn = match joins {
            Joins::Polyline => chart.draw_series(LineSeries::new(pts.iter().copied(), style)),
            Joins::Segments => chart.draw_series(pts.windows(2).map(|w| PathElement::new(vec![w[0], w[1]], style))),
        };
        drawn.map_err(err)?.label(*label).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(3)));
    }
    if series.len() > 1 {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .label_font((FAMILY, 13))
            .draw()
            .map_err(err)?;
    }
    Ok(())
}

/// Axis tick text without float noise (0.30000000000000004 → 0.3).
fn tick_label(x: f64) -> String {
    let a = x.abs();
    let s = if a == 0.0 {
        "0".to_string()
    } else if !(1e-3..1e5).contains(&a) {
        format!("{x:.1e}")
    } else if a >= 100.0 {
        format!("{x:.0}")
    } else if a >= 10.0 {
        format!("{x:.1}")
    } else if a >= 1.0 {
        format!("{x:.2}")
    } else {
        format!("{x:.3}")
    };
    if s.contains('.') && !s.contains('e') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

fn energy_bars<DB: DrawingBackend>(area: &Area<DB>, terms: &[(&'static str, f64, RGBColor)]) -> Res
where
    DB::ErrorType: 'static,
{
    // The bars get the same guard as the lines: finite, bounded values.
    let bounded = |v: f64| if v.is_finite() { v.clamp(-crate::envelope::CLAMP_ABS, crate::envelope::CLAMP_ABS) } else { 0.0 };
    let terms: Vec<(&str, f64, RGBColor)> = terms.iter().map(|&(name, v, c)| (name, bounded(v), c)).collect();
    let terms = terms.as_slice();
    let n = terms.len() as i32;
    let lo = terms.iter().map(|t| t.1).fold(0.0f64, f64::min);
    let hi = terms.iter().map(|t| t.1).fold(0.0f64, f64::max);
    let span = (hi - lo).max(1.0);
    let (x0, x1) = (lo - span * if lo < 0.0 { 0.18 } else { 0.02 }, hi + span * 0.18);
    let mut chart = ChartBuilder::on(area)
        .caption("Energy terms of the run (regen and charge stored shown negative)", (FAMILY, 17))
        .margin(10)
        .margin_right(24)
        .x_label_area_size(42)
        .y_label_area_size(170)
        .build_cartesian_2d(x0..x1, (0..n - 1).into_segmented())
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
    let bars = terms.iter().enumerate().map(|(k, (_, v, c))| {
        let i = n - 1 - k as i32;
        let mut r = Rectangle::new([(0.0, SegmentValue::Exact(i)), (*v, SegmentValue::Exact(i + 1))], c.mix(0.85).filled());
        r.set_margin(4, 4, 0, 0);
        r
    });
    chart.draw_series(bars).map_err(err)?;
    let labels = terms.iter().enumerate().map(|(k, (_, v, _))| {
        let i = n - 1 - k as i32;
        let text = format!("{:.1}", *v + 0.0);
        let anchor = if *v >= 0.0 { plotters::style::text_anchor::HPos::Left } else { plotters::style::text_anchor::HPos::Right };
        let style = TextStyle::from((FAMILY, 12).into_font()).color(&BLACK).pos(plotters::style::text_anchor::Pos::new(anchor, plotters::style::text_anchor::VPos::Center));
        let gap = span * 0.01 * if *v >= 0.0 { 1.0 } else { -1.0 };
        Text::new(text, (*v + gap, SegmentValue::CenterOf(i)), style)
    });
    chart.draw_series(labels).map_err(err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Plot data whose every channel holds NaN, ±inf and ±1e300 among
    /// ordinary values, and non-finite energy terms.
    fn hostile_data() -> PlotData {
        let mut e = Envelope::new();
        let bad = [1.0, f64::NAN, f64::INFINITY, -f64::INFINITY, 1e300, -1e300, 1e155, 3.0];
        for i in 0..5000 {
            let y = bad[i % bad.len()];
            e.push(i as f64 * 0.1, &[y; 14]);
        }
        let series = (0..CHANNELS.len()).map(|c| e.points(c)).collect();
        let altered = (0..CHANNELS.len()).map(|c| e.dropped(c).non_finite + e.dropped(c).clamped).collect();
        let black = RGBColor(0, 0, 0);
        let energy = vec![("nan", f64::NAN, black), ("inf", f64::INFINITY, black), ("huge", -1e300, black), ("ok", 12.0, black)];
        PlotData { series, altered, t_end_s: e.t_end_s(), energy, title: "hostile".into() }
    }

    #[test]
    fn non_finite_data_renders_quickly() {
        let (tx, rx) = std::sync::mpsc::channel();
        let dir = tempfile::tempdir().unwrap();
        let png_dir = dir.path().to_path_buf();
        std::thread::spawn(move || {
            let data = hostile_data();
            for (name, size) in PLOTS {
                let svg = render_svg(&data, name, size);
                let png = render_png(&data, name, size, &png_dir.join(format!("{name}.png")));
                let _ = tx.send((name, svg.map(|s| s.len()), png));
            }
        });
        for _ in PLOTS {
            // generous: a plot renders in well under a second; a hang never ends
            let (name, svg, png) = rx.recv_timeout(std::time::Duration::from_secs(60)).expect("a plot hung on non-finite data");
            assert!(svg.is_ok_and(|n| n > 0), "{name}");
            assert!(png.is_ok(), "{name}: {png:?}");
        }
        let svg = render_svg(&hostile_data(), "power", (1100, 600)).unwrap();
        assert!(svg.contains("not drawn as they were"), "the plot says its data was altered");
    }
}
