use super::band::{draw_band, Frame};
use super::legend::LEGEND_GAP_PX;
use super::style::{register_font, series_color, tint_color, tint_label, TINTS};
use super::*;
use crate::energy_terms::Tint;

/// A synthetic run of `hours` at 10 Hz: every channel a fast sawtooth
/// with rare spikes, the kind of signal that fills a long plot.
fn long_run(hours: f64) -> PlotData {
    let mut e = Envelope::new();
    let rows = (hours * 36_000.0) as u64;
    for i in 0..rows {
        let y = if i % 9_973 == 0 { 150.0 } else { (i % 37) as f64 - 18.0 };
        e.push(i as f64 * 0.1, &[y; 14]);
    }
    let energy = vec![("road", 10.0, Tint::RoadLoad), ("loss", 3.0, Tint::Loss), ("bus", -4.0, Tint::DcBus), ("net", 9.0, Tint::Battery), ("more loss", 1.0, Tint::Loss)];
    PlotData::from_envelope(&e, energy, "synthetic".into())
}

fn svg_and_frames(d: &PlotData, name: &str, size: (u32, u32)) -> (String, Vec<Frame>) {
    register_font();
    let mut s = String::new();
    let frames = {
        let root = SVGBackend::with_string(&mut s, size).into_drawing_area();
        let f = draw(d, name, &root).unwrap();
        root.present().unwrap();
        f
    };
    (s, frames)
}

fn rgb_and_frames(d: &PlotData, name: &str, size: (u32, u32)) -> (Vec<u8>, Vec<Frame>) {
    register_font();
    let mut buf = vec![0u8; (size.0 * size.1 * 3) as usize];
    let frames = {
        let root = BitMapBackend::with_buffer(&mut buf, size).into_drawing_area();
        let f = draw(d, name, &root).unwrap();
        root.present().unwrap();
        f
    };
    (buf, frames)
}

fn hex(c: RGBColor) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

/// Value of attribute `name` in an SVG element's text.
fn attr<'a>(element: &'a str, name: &str) -> Option<&'a str> {
    let start = element.find(&format!(" {name}=\""))? + name.len() + 3;
    element[start..].split('"').next()
}

/// The `points` of every polygon or polyline filled or stroked in `color`.
fn shapes_in(svg: &str, color: RGBColor) -> Vec<Vec<(i32, i32)>> {
    let h = hex(color);
    svg.split('<')
        .filter(|e| e.starts_with("polygon") || e.starts_with("polyline"))
        .filter(|e| attr(e, "fill") == Some(h.as_str()) || attr(e, "stroke") == Some(h.as_str()))
        .map(|e| {
            attr(e, "points")
                .unwrap_or("")
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect()
        })
        .collect()
}

#[test]
fn a_long_run_is_drawn_inside_its_frames_with_points_bounded_by_the_width() {
    let short = long_run(0.5);
    let long = long_run(12.0);
    for (name, size) in [("power", (1100, 900)), ("motion", (1100, 900)), ("temperatures", (1100, 550))] {
        let (svg, frames) = svg_and_frames(&long, name, size);
        assert!(!frames.is_empty(), "{name}");
        let mut total = 0;
        for i in 0..5 {
            for shape in shapes_in(&svg, series_color(i)) {
                assert!(frames.iter().any(|f| shape.iter().all(|&p| f.holds(p))), "{name}: a shape leaves every frame: {shape:?}");
                total += shape.len();
            }
        }
        let width = frames[0].width() as usize;
        assert!(total > 0, "{name}: something is drawn");
        // Band and line, each up to 4 vertices per column, per series.
        let series = if name == "temperatures" { 5 } else { 3 };
        assert!(total <= series * 8 * width, "{name}: {total} points for {width} px");
        let (short_svg, _) = svg_and_frames(&short, name, size);
        assert!(svg.len() < short_svg.len() * 3, "{name}: SVG size follows the width, not the run ({} vs {})", svg.len(), short_svg.len());
    }
}

/// Pixels that are not background in the strips where only background
/// belongs: between each frame and its legend, and just above each frame
/// (a miter spike or an out-of-range segment would cross them).
fn stray_pixels(buf: &[u8], width: u32, frames: &[Frame]) -> Vec<(i32, i32)> {
    let px = |x: i32, y: i32| {
        let i = ((y as u32 * width + x as u32) * 3) as usize;
        [buf[i], buf[i + 1], buf[i + 2]]
    };
    let mut stray = Vec::new();
    for f in frames {
        let right_gap = (f.top..=f.bottom).flat_map(|y| (f.right + 3..f.right + LEGEND_GAP_PX).map(move |x| (x, y)));
        let above = (f.top - 4..f.top - 2).flat_map(|y| (f.left..=f.right).map(move |x| (x, y)));
        stray.extend(right_gap.chain(above).filter(|&(x, y)| px(x, y) != [255, 255, 255]));
    }
    stray
}

#[test]
fn a_long_run_puts_no_data_pixels_outside_the_frames_in_the_png() {
    let d = long_run(12.0);
    let size = (1100, 900);
    let (buf, frames) = rgb_and_frames(&d, "power", size);
    assert_eq!(frames.len(), 3);
    let stray = stray_pixels(&buf, size.0, &frames);
    assert!(stray.is_empty(), "{} stray pixels, first {:?}", stray.len(), stray.first());
}

/// The check above would have caught the old drawing: plotters' own
/// 2 px polyline through the same min/max points, on the same frames.
#[test]
fn the_png_check_catches_a_thick_polyline_through_the_envelope() {
    let mut e = Envelope::new();
    for i in 0..432_000u64 {
        let y = if i % 9_973 == 0 { 150.0 } else { (i % 37) as f64 - 18.0 };
        e.push(i as f64 * 0.1, &[y; 14]);
    }
    let points = e.points(0);
    let size = (1100u32, 400u32);
    let mut buf = vec![0u8; (size.0 * size.1 * 3) as usize];
    let frame = {
        let root = BitMapBackend::with_buffer(&mut buf, size).into_drawing_area();
        root.fill(&WHITE).unwrap();
        let mut chart = ChartBuilder::on(&root).margin(40).margin_right(220).build_cartesian_2d(0.0..43_200.0, -25.0..160.0).unwrap();
        chart.draw_series(LineSeries::new(points.iter().copied(), series_color(0).stroke_width(2))).unwrap();
        let (xs, ys) = chart.plotting_area().get_pixel_range();
        root.present().unwrap();
        Frame { left: xs.start, top: ys.start, right: xs.end - 1, bottom: ys.end - 1 }
    };
    assert!(!stray_pixels(&buf, size.0, &[frame]).is_empty(), "the old drawing leaves the frame");
}

#[test]
fn the_data_layer_alone_stays_inside_its_frame_on_a_bitmap() {
    let mut e = Envelope::new();
    let bad = [1.0, f64::NAN, 1e300, -1e300, -5.0, f64::INFINITY, 3.0];
    for i in 0..432_000u64 {
        e.push(i as f64 * 0.1, &[bad[i as usize % bad.len()] * (i % 13) as f64; 14]);
    }
    let samples = e.samples(0);
    let size = (400u32, 300u32);
    let frame = Frame { left: 50, top: 40, right: 350, bottom: 260 };
    let mut buf = vec![255u8; (size.0 * size.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, size).into_drawing_area();
        // A mapping that overshoots on purpose: data beyond the axis range.
        let to_px = |t: f64, v: f64| (50.0 + t / 43_200.0 * 300.0, 150.0 - v * 1e-9);
        let drawn = draw_band(&root, frame, &samples, &to_px, RGBColor(31, 119, 180)).unwrap();
        assert!(drawn > 0 && drawn <= 8 * 300, "{drawn}");
        root.present().unwrap();
    }
    for y in 0..size.1 as i32 {
        for x in 0..size.0 as i32 {
            let i = ((y as u32 * size.0 + x as u32) * 3) as usize;
            if buf[i..i + 3] != [255, 255, 255] {
                assert!(frame.holds((x, y)), "data pixel ({x}, {y}) outside {frame:?}");
            }
        }
    }
}

#[test]
fn a_title_wider_than_the_picture_is_wrapped_or_shortened_to_fit() {
    register_font();
    let mut s = String::new();
    let root = SVGBackend::with_string(&mut s, (1100, 100)).into_drawing_area();
    let measure = |t: &str, size: u32| title::measure_title(&root, t, size);
    let room = 1100 - 2 * title::TITLE_SIDE_PX;
    let two = "Power — Compact fastback sedan, 84 kWh RWD (IONIQ 6 LR-like) with a rather long name · WLTC class 3b range test (repeat to soc_min) at −7 °C, cabin heated";
    let fitted = title::fit_title(two, 1100, &measure);
    assert_eq!(fitted.lines.len(), 2, "{fitted:?}");
    assert_eq!(fitted.lines.join(" "), two, "wrapped, nothing lost");
    let long = format!("{two} {}", "and more words ".repeat(20));
    let fitted = title::fit_title(&long, 1100, &measure);
    assert!(fitted.lines.len() <= 2 && fitted.lines.last().unwrap().ends_with('…'), "{fitted:?}");
    let unbroken = "x".repeat(400);
    let fitted = title::fit_title(&unbroken, 1100, &measure);
    assert_eq!(fitted.lines.len(), 1);
    for f in [title::fit_title(two, 1100, &measure), title::fit_title(&long, 1100, &measure), fitted] {
        for line in &f.lines {
            assert!(measure(line, f.size_px) <= room, "{line:?} at {} px", f.size_px);
        }
    }
    let short = title::fit_title("Power — short", 1100, &measure);
    assert_eq!((short.size_px, short.lines.len()), (title::TITLE_SIZES_PX[0], 1));
}

#[test]
fn the_budget_has_a_legend_entry_for_every_colour_it_uses() {
    let d = long_run(0.1);
    let (svg, _) = svg_and_frames(&d, "energy_budget", (1100, 650));
    let rects: Vec<&str> = svg.split('<').filter(|e| e.starts_with("rect")).collect();
    for tint in TINTS {
        let bars = d.energy.iter().filter(|b| b.2 == tint).count();
        let h = hex(tint_color(tint));
        let filled = rects.iter().filter(|r| attr(r, "fill") == Some(h.as_str())).count();
        assert_eq!(filled, bars + 1, "{tint:?}: {bars} bars and one legend swatch in {h}");
        assert_eq!(text_y(&svg, tint_label(tint)).is_some(), bars > 0, "{tint:?}: legend label");
    }
}

/// The y coordinate of the SVG text element reading exactly `label`.
fn text_y(svg: &str, label: &str) -> Option<i32> {
    svg.split("<text").find(|e| e.split('>').nth(1).is_some_and(|t| t.trim_start().starts_with(label) && t.trim_start()[label.len()..].trim_start().starts_with("</text"))).and_then(|e| attr(e, "y")).and_then(|y| y.parse().ok())
}

#[test]
fn power_is_three_panels_each_with_its_own_series() {
    let d = long_run(0.2);
    let (svg, frames) = svg_and_frames(&d, "power", (1100, 900));
    assert_eq!(frames.len(), 3);
    let expected: [&[&str]; 3] = [&["drive", "regen"], &["battery terminals"], &["auxiliaries", "HVAC"]];
    for (frame, labels) in frames.iter().zip(expected) {
        for label in labels {
            let y = text_y(&svg, label).unwrap_or_else(|| panic!("legend `{label}`"));
            assert!((frame.top..=frame.bottom).contains(&y), "`{label}` at y {y} beside {frame:?}");
        }
        assert!(frames.iter().all(|f| f == frame || f.bottom < frame.top || f.top > frame.bottom), "panels do not overlap");
    }
    // Regen is drawn negative: its shapes lie below the zero line of panel one.
    assert!(svg.contains("Traction (drawn) and regen (recovered, negative)"));
}

#[test]
fn the_same_data_gives_the_same_svg_bytes() {
    let a = long_run(1.0);
    let b = long_run(1.0);
    for (name, size) in PLOTS {
        assert_eq!(render_svg(&a, name, size).unwrap(), render_svg(&b, name, size).unwrap(), "{name}");
    }
}

/// Plot data whose every channel holds NaN, ±inf and ±1e300 among
/// ordinary values, and non-finite energy terms.
fn hostile_data() -> PlotData {
    let mut e = Envelope::new();
    let bad = [1.0, f64::NAN, f64::INFINITY, -f64::INFINITY, 1e300, -1e300, 1e155, 3.0];
    for i in 0..5000 {
        let y = bad[i % bad.len()];
        e.push(i as f64 * 0.1, &[y; 14]);
    }
    let energy = vec![("nan", f64::NAN, Tint::Loss), ("inf", f64::INFINITY, Tint::Loss), ("huge", -1e300, Tint::Battery), ("ok", 12.0, Tint::DcBus)];
    PlotData::from_envelope(&e, energy, "hostile".into())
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
    let svg = render_svg(&hostile_data(), "power", (1100, 900)).unwrap();
    assert!(svg.contains("not drawn as they were"), "the plot says its data was altered");
}
