//! Legends placed beside a plot's frame, never over its data.

use super::band::BAND_OPACITY;
use super::style::text;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

/// Width reserved right of a frame for its legend, px.
pub const LEGEND_PX: u32 = 190;

/// Gap between a frame and its legend, px.
pub const LEGEND_GAP_PX: i32 = 12;

const ROW_PX: i32 = 20;
const SWATCH_PX: i32 = 22;
const LABEL_PX: u32 = 13;

/// How an entry's colour is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Swatch {
    /// A line over its light band, as a time series is drawn.
    Band,
    /// A filled box, as a bar is drawn.
    Box,
}

/// One legend row.
pub struct Entry<'a> {
    pub label: &'a str,
    pub color: RGBColor,
    pub swatch: Swatch,
}

/// The legend border colour (not a frame colour, so tests tell them apart).
pub const LEGEND_BORDER: RGBColor = RGBColor(200, 200, 200);

/// Draws `entries` in a bordered box whose top-left corner is `at` (in
/// `area`'s pixels), labels shortened with "…" to fit `LEGEND_PX`.
/// Returns the box as (left, top, right, bottom).
pub fn draw_legend<DB: DrawingBackend>(area: &DrawingArea<DB, plotters::coord::Shift>, at: (i32, i32), entries: &[Entry]) -> Result<(i32, i32, i32, i32), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let style = text(LABEL_PX, HPos::Left, VPos::Center);
    let label_room = LEGEND_PX as i32 - SWATCH_PX - 24;
    let fits = |t: &str, _size: u32| area.estimate_text_size(t, &style).is_ok_and(|(w, _)| w as i32 <= label_room);
    let (x0, y0) = at;
    let bottom = y0 + 8 + ROW_PX * entries.len() as i32;
    let right = x0 + LEGEND_PX as i32 - 4;
    area.draw(&Rectangle::new([(x0, y0), (right, bottom)], WHITE.filled())).map_err(e)?;
    area.draw(&Rectangle::new([(x0, y0), (right, bottom)], LEGEND_BORDER)).map_err(e)?;
    for (k, entry) in entries.iter().enumerate() {
        let y = y0 + 4 + ROW_PX * k as i32 + ROW_PX / 2;
        let (sx0, sx1) = (x0 + 8, x0 + 8 + SWATCH_PX);
        match entry.swatch {
            Swatch::Band => {
                area.draw(&Rectangle::new([(sx0, y - 6), (sx1, y + 6)], entry.color.mix(BAND_OPACITY).filled())).map_err(e)?;
                area.draw(&Rectangle::new([(sx0, y - 1), (sx1, y + 1)], entry.color.filled())).map_err(e)?;
            }
            Swatch::Box => area.draw(&Rectangle::new([(sx0, y - 6), (sx1, y + 6)], entry.color.mix(0.85).filled())).map_err(e)?,
        }
        let label = super::title::ellipsize(entry.label, LABEL_PX, &fits);
        area.draw_text(&label, &style, (sx1 + 8, y)).map_err(e)?;
    }
    Ok((x0, y0, right, bottom))
}
