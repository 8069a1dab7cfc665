//! A time series drawn per pixel column: a light band from the column's
//! minimum to its maximum and a solid line through its mean, both as
//! filled polygons computed here in pixel space. The backend is never
//! asked to stroke a thick polyline: plotters' bitmap backend turns each
//! sharp turn of one into a miter whose inner vertex can land far outside
//! the plot (the stray vertical lines of long runs in the PNG), while the
//! SVG viewer limits miters itself, so the two pictures differed. Every
//! vertex is clamped to the frame, the same polygons go to PNG and SVG, and
//! a series costs at most a few points per pixel column however long the
//! run.

use crate::envelope::Sample;
use plotters::prelude::*;

/// A plot's data rectangle in the pixel coordinates of the area drawn on:
/// columns `left..right`, rows `top..bottom` (y grows downwards).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Frame {
    pub left: i32,
    pub top: i32,
    pub right: i32,
    pub bottom: i32,
}

impl Frame {
    pub fn width(&self) -> i32 {
        self.right - self.left
    }

    /// Whether pixel `(x, y)` lies inside or on the frame's border.
    pub fn holds(&self, (x, y): (i32, i32)) -> bool {
        (self.left..=self.right).contains(&x) && (self.top..=self.bottom).contains(&y)
    }
}

/// One data sample mapped to pixels: its column and the rows of its
/// maximum (`top`), minimum (`bottom`) and mean.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelSample {
    pub x: f64,
    pub top: f64,
    pub bottom: f64,
    pub mean: f64,
}

/// What one pixel column shows, rows as in [`PixelSample`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Column {
    pub top: f64,
    pub bottom: f64,
    pub mean: f64,
}

/// Thickness of the mean line where it is flat, px.
pub const LINE_PX: f64 = 2.0;

/// A band is drawn only where some column's data spans more than this
/// beyond the line (a short run is just its line).
pub const BAND_MIN_SPAN_PX: f64 = 2.5;

/// Opacity of the min/max band under the solid mean line.
pub const BAND_OPACITY: f64 = 0.3;

/// Folds samples into the frame's pixel columns (index 0 is column
/// `frame.left`). A column with several samples takes their extremes and
/// the mean of their means; columns between two samples with none of
/// their own are interpolated, so a short run becomes a continuous line;
/// columns before the first or after the last sample stay empty.
pub fn columns(samples: &[PixelSample], frame: Frame) -> Vec<Option<Column>> {
    let n = frame.width().max(0) as usize;
    let mut acc: Vec<Option<(Column, u32)>> = vec![None; n];
    let index = |x: f64| ((x.round() as i64 - i64::from(frame.left)).clamp(0, n as i64 - 1)) as usize;
    for s in samples.iter().filter(|s| [s.x, s.top, s.bottom, s.mean].iter().all(|v| v.is_finite())) {
        if n == 0 {
            break;
        }
        let slot = &mut acc[index(s.x)];
        *slot = Some(match *slot {
            None => (Column { top: s.top, bottom: s.bottom, mean: s.mean }, 1),
            Some((c, k)) => (Column { top: c.top.min(s.top), bottom: c.bottom.max(s.bottom), mean: c.mean + s.mean }, k + 1),
        });
    }
    let mut cols: Vec<Option<Column>> = acc.into_iter().map(|a| a.map(|(c, k)| Column { mean: c.mean / f64::from(k), ..c })).collect();
    let filled: Vec<usize> = (0..n).filter(|&i| cols[i].is_some()).collect();
    for w in filled.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (ya, yb) = (cols[a].map_or(0.0, |c| c.mean), cols[b].map_or(0.0, |c| c.mean));
        for i in a + 1..b {
            let y = ya + (yb - ya) * (i - a) as f64 / (b - a) as f64;
            cols[i] = Some(Column { top: y, bottom: y, mean: y });
        }
    }
    cols
}

/// Row extent `(top, bottom)` of each column, widened to meet its
/// neighbours' means halfway so that steep changes stay connected.
fn connected(cols: &[Option<Column>], extent: impl Fn(&Column) -> (f64, f64)) -> Vec<Option<(f64, f64)>> {
    (0..cols.len())
        .map(|i| {
            let c = cols[i]?;
            let (mut top, mut bottom) = extent(&c);
            for j in [i.wrapping_sub(1), i + 1] {
                if let Some(Some(nb)) = cols.get(j) {
                    let mid = (c.mean + nb.mean) / 2.0;
                    top = top.min(mid);
                    bottom = bottom.max(mid);
                }
            }
            Some((top, bottom))
        })
        .collect()
}

/// Each column's extent joined with its neighbours', so that a steep
/// stretch of line is three pixels wide, as a flat one is two high.
fn widen(extents: &[Option<(f64, f64)>]) -> Vec<Option<(f64, f64)>> {
    (0..extents.len())
        .map(|i| {
            let own = extents[i]?;
            let near = [i.wrapping_sub(1), i + 1].into_iter().filter_map(|j| extents.get(j).copied().flatten());
            Some(near.fold(own, |(t, b), (nt, nb)| (t.min(nt), b.max(nb))))
        })
        .collect()
}

/// Outline polygons (one per run of filled columns) of the given row
/// extents, each column a step of one pixel, clamped to the frame, with
/// repeated and collinear vertices left out.
fn outlines(extents: &[Option<(f64, f64)>], frame: Frame) -> Vec<Vec<(i32, i32)>> {
    let clamp_y = |y: f64| (y.round() as i32).clamp(frame.top, frame.bottom);
    let mut polygons = Vec::new();
    let mut i = 0;
    while i < extents.len() {
        if extents[i].is_none() {
            i += 1;
            continue;
        }
        let start = i;
        while i < extents.len() && extents[i].is_some() {
            i += 1;
        }
        let run: Vec<(i32, i32)> = extents[start..i].iter().map(|e| e.map_or((0, 0), |(t, b)| (clamp_y(t), clamp_y(b)))).collect();
        let x = |k: usize| (frame.left + (start + k) as i32).min(frame.right);
        let mut pts = Vec::with_capacity(4 * run.len());
        for (k, &(top, _)) in run.iter().enumerate() {
            pts.push((x(k), top));
            pts.push((x(k + 1), top));
        }
        for (k, &(_, bottom)) in run.iter().enumerate().rev() {
            pts.push((x(k + 1), bottom));
            pts.push((x(k), bottom));
        }
        polygons.push(simplify(pts));
    }
    polygons
}

/// Drops repeated vertices and the middle one of three on a horizontal or
/// vertical line.
fn simplify(pts: Vec<(i32, i32)>) -> Vec<(i32, i32)> {
    let mut out: Vec<(i32, i32)> = Vec::with_capacity(pts.len());
    for p in pts {
        if out.last() == Some(&p) {
            continue;
        }
        if out.len() >= 2 {
            let (a, b) = (out[out.len() - 2], out[out.len() - 1]);
            if (a.0 == b.0 && b.0 == p.0) || (a.1 == b.1 && b.1 == p.1) {
                out.pop();
            }
        }
        out.push(p);
    }
    out
}

/// The polygons of one series: the min/max band (empty when no column
/// spans more than [`BAND_MIN_SPAN_PX`] beyond the line) and the mean line.
pub fn shapes(samples: &[PixelSample], frame: Frame) -> (Vec<Vec<(i32, i32)>>, Vec<Vec<(i32, i32)>>) {
    let cols = columns(samples, frame);
    let half = LINE_PX / 2.0;
    let line = widen(&connected(&cols, |c| (c.mean - half, c.mean + half)));
    let band = connected(&cols, |c| (c.top, c.bottom));
    let wide = band.iter().zip(&line).any(|(b, l)| matches!((b, l), (Some(b), Some(l)) if (l.0 - b.0).max(b.1 - l.1) > BAND_MIN_SPAN_PX));
    let band = if wide { outlines(&band, frame) } else { Vec::new() };
    (band, outlines(&line, frame))
}

/// Draws `samples` as a band and mean line in `color` on `area`, mapping
/// data to pixels with `to_px(t, value)` (the chart's own mapping, so the
/// data meets its ticks). Returns the number of vertices drawn.
pub fn draw_band<DB: DrawingBackend>(area: &DrawingArea<DB, plotters::coord::Shift>, frame: Frame, samples: &[Sample], to_px: &dyn Fn(f64, f64) -> (f64, f64), color: RGBColor) -> Result<usize, String> {
    let pixels: Vec<PixelSample> = samples
        .iter()
        .map(|s| {
            let (x, top) = to_px((s.t0_s + s.t1_s) / 2.0, s.max);
            PixelSample { x, top, bottom: to_px(s.t0_s, s.min).1, mean: to_px(s.t0_s, s.mean).1 }
        })
        .collect();
    let (band, line) = shapes(&pixels, frame);
    let mut drawn = 0;
    for (polygons, style) in [(band, color.mix(BAND_OPACITY).filled()), (line, color.filled())] {
        for p in polygons {
            drawn += p.len();
            area.draw(&Polygon::new(p, style)).map_err(|e| e.to_string())?;
        }
    }
    Ok(drawn)
}
