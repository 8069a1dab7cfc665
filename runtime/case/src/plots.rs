//! The case plots, as PNG and SVG, drawn with plotters and the embedded
//! DejaVu Sans (no system fonts needed). Series are min/max decimated to
//! at most [`MAX_POINTS`] points so peaks survive and drawing stays fast.

use plotters::prelude::*;
use std::sync::Once;
use vehron_core::ZERO_C_K;
use vehron_engine::RunResult;

/// DejaVu Sans Book (see assets/DejaVuSans-LICENSE.txt).
static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";

/// Upper bound of points drawn per series.
pub const MAX_POINTS: usize = 2000;

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType font, checked by a test.
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT);
        let _ = plotters::style::register_font(FAMILY, FontStyle::Bold, FONT);
    });
}

/// Series extracted once from the run, shared by all plots.
pub struct PlotData {
    /// Time of the motion, power and plain (evenly decimated) series, s.
    pub tm: Vec<f64>,
    pub tp: Vec<f64>,
    pub tq: Vec<f64>,
    pub v_kmh: Vec<f64>,
    pub a: Vec<f64>,
    pub dist_km: Vec<f64>,
    pub soc_pct: Vec<f64>,
    pub p_drive: Vec<f64>,
    pub p_regen: Vec<f64>,
    pub p_hvac: Vec<f64>,
    pub p_aux: Vec<f64>,
    pub p_batt: Vec<f64>,
    pub t_amb: Vec<f64>,
    pub t_batt: Vec<f64>,
    pub t_motor: Vec<f64>,
    pub t_cool: Vec<f64>,
    pub t_cabin: Vec<f64>,
    pub energy: Vec<(&'static str, f64, RGBColor)>,
    pub title: String,
}

/// Indices kept by min/max decimation of `y`: in each bucket the first,
/// the minimum and the maximum sample, in time order.
fn keep_indices(n: usize, ys: &[&[f64]]) -> Vec<usize> {
    if n <= MAX_POINTS {
        return (0..n).collect();
    }
    let buckets = MAX_POINTS / 3;
    let mut keep = Vec::with_capacity(MAX_POINTS + 2);
    for b in 0..buckets {
        let lo = b * n / buckets;
        let hi = ((b + 1) * n / buckets).max(lo + 1);
        let mut set = vec![lo];
        for y in ys {
            let (mut imin, mut imax) = (lo, lo);
            for i in lo..hi {
                if y[i] < y[imin] {
                    imin = i;
                }
                if y[i] > y[imax] {
                    imax = i;
                }
            }
            set.push(imin);
            set.push(imax);
        }
        set.sort_unstable();
        set.dedup();
        keep.extend(set);
    }
    if keep.last() != Some(&(n - 1)) {
        keep.push(n - 1);
    }
    keep
}

fn pick(v: &[f64], idx: &[usize]) -> Vec<f64> {
    idx.iter().map(|&i| v[i]).collect()
}

impl PlotData {
    pub fn new(run: &RunResult, title: String) -> Self {
        let col = |f: &dyn Fn(&vehron_engine::Row) -> f64| run.rows.iter().map(f).collect::<Vec<f64>>();
        let t = col(&|r| r.tick as f64 * run.dt_s);
        let v_kmh = col(&|r| r.bus.v_ms * 3.6);
        let a = col(&|r| r.bus.a_ms2);
        let soc = col(&|r| r.bus.soc * 100.0);
        let pd = col(&|r| r.bus.p_drive_w / 1000.0);
        let pr = col(&|r| r.bus.p_regen_w / 1000.0);
        let ph = col(&|r| r.bus.p_hvac_w / 1000.0);
        let pa = col(&|r| r.bus.p_aux_w / 1000.0);
        let pb = col(&|r| r.bus.p_batt_w / 1000.0);
        let n = t.len();
        // One index set per plot family keeps the extremes of its series.
        let idx_motion = keep_indices(n, &[&v_kmh, &a]);
        let idx_power = keep_indices(n, &[&pd, &pr, &pb, &ph]);
        let idx_plain = keep_indices(n, &[]);
        let c = |f: &dyn Fn(&vehron_engine::Row) -> f64| idx_plain.iter().map(|&i| f(&run.rows[i])).collect::<Vec<f64>>();
        let l = &run.ledger;
        let wh = |j: f64| j / vehron_core::J_PER_WH;
        let road = RGBColor(31, 119, 180);
        let loss = RGBColor(255, 127, 14);
        let dc = RGBColor(44, 160, 44);
        let batt = RGBColor(214, 39, 40);
        let mut energy = vec![
            ("Aerodynamic drag", wh(l.aero_j), road),
            ("Rolling resistance", wh(l.rolling_j), road),
            ("Grade", wh(l.grade_j), road),
            ("Inertia (net)", wh(l.inertia_j), road),
            ("Kinetic energy in (accel.)", wh(l.inertia_accel_j), road),
            ("Transmission loss", wh(l.transmission_loss_j), loss),
            ("Motor loss", wh(l.motor_loss_j), loss),
            ("Inverter loss", wh(l.inverter_loss_j), loss),
            ("Friction braking", wh(l.friction_brake_j), loss),
            ("Regen path loss", wh(l.regen_path_loss_j), loss),
            ("Drive (DC)", wh(l.drive_j), dc),
            ("Regen stored", -wh(l.regen_j), dc),
            ("Auxiliaries", wh(l.aux_j), dc),
            ("HVAC", wh(l.hvac_j), dc),
            ("Battery internal loss", wh(l.battery_loss_j), batt),
            ("Net from battery", wh(l.net_j()), batt),
        ];
        if l.charge_j > 0.0 {
            energy.push(("Charge stored", -wh(l.charge_j), batt));
        }
        if l.unserved_j > 0.0 {
            energy.push(("Unserved demand", wh(l.unserved_j), batt));
        }
        PlotData {
            t_amb: c(&|r| r.bus.t_ambient_k - ZERO_C_K),
            t_batt: c(&|r| r.bus.t_batt_k - ZERO_C_K),
            t_motor: c(&|r| r.bus.t_motor_k - ZERO_C_K),
            t_cool: c(&|r| r.bus.t_coolant_k - ZERO_C_K),
            t_cabin: c(&|r| r.bus.t_cabin_k - ZERO_C_K),
            dist_km: pick(&col(&|r| r.bus.distance_m / 1000.0), &idx_motion),
            soc_pct: pick(&soc, &idx_plain),
            v_kmh: pick(&v_kmh, &idx_motion),
            a: pick(&a, &idx_motion),
            p_drive: pick(&pd, &idx_power),
            p_regen: pick(&pr, &idx_power),
            p_hvac: pick(&ph, &idx_power),
            p_aux: pick(&pa, &idx_power),
            p_batt: pick(&pb, &idx_power),
            tm: pick(&t, &idx_motion),
            tp: pick(&t, &idx_power),
            tq: pick(&t, &idx_plain),
            energy,
            // No font draws a control character and XML 1.0 forbids most;
            // plotters escapes `<`, `&` and quotes itself.
            title: vehron_core::text::label(&title),
        }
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
        draw(data, name, &root)?;
        root.present().map_err(err)?;
    }
    Ok(s)
}

/// Renders plot `name` as a PNG file at `path`.
pub fn render_png(data: &PlotData, name: &str, size: (u32, u32), path: &std::path::Path) -> Res {
    register_font();
    let root = BitMapBackend::new(path, size).into_drawing_area();
    draw(data, name, &root)?;
    root.present().map_err(err)
}

fn draw<DB: DrawingBackend>(d: &PlotData, name: &str, root: &DrawingArea<DB, plotters::coord::Shift>) -> Res
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    let (title, body) = split_title(root, name, d);
    title.map_err(err)?;
    match name {
        "motion" => {
            let panels = body.split_evenly((3, 1));
            line_panel(&panels[0], "Speed", "Speed [km/h]", false, &d.tm, &[("speed", &d.v_kmh)])?;
            line_panel(&panels[1], "Acceleration", "Acceleration [m/s²]", false, &d.tm, &[("acceleration", &d.a)])?;
            line_panel(&panels[2], "Distance", "Distance [km]", true, &d.tm, &[("distance", &d.dist_km)])
        }
        "soc" => line_panel(&body, "Battery state of charge", "SoC [%]", true, &d.tq, &[("SoC", &d.soc_pct)]),
        "power" => line_panel(
            &body,
            "Electrical power on the DC bus",
            "Power [kW]",
            true,
            &d.tp,
            &[("drive", &d.p_drive), ("regen (recovered)", &d.p_regen), ("HVAC", &d.p_hvac), ("auxiliaries", &d.p_aux), ("battery terminals", &d.p_batt)],
        ),
        "temperatures" => {
            line_panel(&body, "Temperatures", "Temperature [°C]", true, &d.tq, &[("ambient", &d.t_amb), ("battery", &d.t_batt), ("motor", &d.t_motor), ("coolant", &d.t_cool), ("cabin", &d.t_cabin)])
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
    let text = format!("{heading} — {}", d.title);
    let style = TextStyle::from((FAMILY, 22).into_font().style(FontStyle::Bold))
        .color(&BLACK)
        .pos(plotters::style::text_anchor::Pos::new(plotters::style::text_anchor::HPos::Center, plotters::style::text_anchor::VPos::Center));
    let (w, h) = top.dim_in_pixel();
    let r = top.draw_text(&text, &style, (w as i32 / 2, h as i32 / 2 + 4)).map_err(err);
    (r, body)
}

fn range(ys: &[&[f64]], include_zero: bool) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for y in ys {
        for &v in y.iter().filter(|v| v.is_finite()) {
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
    let pad = if span > 0.0 { span * 0.06 } else { lo.abs().max(1.0) * 0.05 };
    (lo - pad, hi + pad)
}

fn line_panel<DB: DrawingBackend>(area: &Area<DB>, caption: &str, y_label: &str, legend_or_zero: bool, t: &[f64], series: &[(&str, &Vec<f64>)]) -> Res
where
    DB::ErrorType: 'static,
{
    let ys: Vec<&[f64]> = series.iter().map(|(_, v)| v.as_slice()).collect();
    let include_zero = series.len() > 1 && legend_or_zero;
    let (y0, y1) = range(&ys, include_zero);
    let t_end = t.last().copied().unwrap_or(1.0).max(1e-9);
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
    for (i, (label, y)) in series.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        chart
            .draw_series(LineSeries::new(t.iter().copied().zip(y.iter().copied()), color.stroke_width(2)))
            .map_err(err)?
            .label(*label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(3)));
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
