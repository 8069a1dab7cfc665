//! Titles that never run off the picture: measured with the plot's own
//! font, shrunk a little, then wrapped onto a second line at a word break,
//! and only then shortened with an ellipsis.

use super::style::text;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

/// Font sizes tried, largest first.
pub const TITLE_SIZES_PX: [u32; 4] = [22, 20, 18, 16];

/// Horizontal room kept free on each side of a title.
pub const TITLE_SIDE_PX: u32 = 12;

/// A title laid out to fit: its font size and one or two lines.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FittedTitle {
    pub size_px: u32,
    pub lines: Vec<String>,
}

impl FittedTitle {
    /// Height the title needs, including a small margin.
    pub fn height_px(&self) -> u32 {
        line_height(self.size_px) * self.lines.len() as u32 + 14
    }
}

fn line_height(size_px: u32) -> u32 {
    size_px * 5 / 4
}

/// Lays `title` out within `width_px`, `measure(text, size_px)` giving the
/// drawn width of a text. One line if any size fits; else two lines split
/// at the word break that best balances them; else the second line (or
/// the only one, without a break) ends in "…" where it must.
pub fn fit_title(title: &str, width_px: u32, measure: &dyn Fn(&str, u32) -> u32) -> FittedTitle {
    let room = width_px.saturating_sub(2 * TITLE_SIDE_PX);
    let fits = |t: &str, size: u32| measure(t, size) <= room;
    for size in TITLE_SIZES_PX {
        if fits(title, size) {
            return FittedTitle { size_px: size, lines: vec![title.to_string()] };
        }
    }
    let size = TITLE_SIZES_PX[TITLE_SIZES_PX.len() - 1];
    let breaks: Vec<usize> = title.char_indices().filter(|&(_, c)| c == ' ').map(|(i, _)| i).collect();
    // Balanced split where both halves fit: the one with the shorter longer half.
    let split = |i: usize| (title[..i].trim_end(), title[i..].trim_start());
    let best = breaks.iter().map(|&i| split(i)).filter(|(a, b)| !a.is_empty() && !b.is_empty() && fits(a, size) && fits(b, size)).min_by_key(|(a, b)| measure(a, size).max(measure(b, size)));
    if let Some((a, b)) = best {
        return FittedTitle { size_px: size, lines: vec![a.to_string(), b.to_string()] };
    }
    // Otherwise the longest first line that fits, and the rest shortened.
    let first = breaks.iter().rev().map(|&i| split(i)).find(|(a, _)| !a.is_empty() && fits(a, size));
    match first {
        Some((a, b)) => FittedTitle { size_px: size, lines: vec![a.to_string(), ellipsize(b, size, &fits)] },
        None => FittedTitle { size_px: size, lines: vec![ellipsize(title, size, &fits)] },
    }
}

/// `text` cut at the end, with "…", until it fits (at worst "…" alone).
pub fn ellipsize(text: &str, size_px: u32, fits: &dyn Fn(&str, u32) -> bool) -> String {
    if fits(text, size_px) {
        return text.to_string();
    }
    let chars: Vec<char> = text.chars().collect();
    // Binary search on the number of characters kept.
    let (mut lo, mut hi) = (0usize, chars.len());
    while lo < hi {
        let mid = (lo + hi).div_ceil(2);
        let candidate: String = chars[..mid].iter().collect::<String>().trim_end().to_string() + "…";
        if fits(&candidate, size_px) {
            lo = mid;
        } else {
            hi = mid - 1;
        }
    }
    chars[..lo].iter().collect::<String>().trim_end().to_string() + "…"
}

/// Drawn width of title text at `size_px` on `area`'s backend. Titles are
/// not bold: the embedded font has no bold face, so the PNG would draw
/// them regular while an SVG viewer would pick a wider bold system font.
pub fn measure_title<DB: DrawingBackend>(area: &DrawingArea<DB, plotters::coord::Shift>, text_str: &str, size_px: u32) -> u32 {
    area.estimate_text_size(text_str, &text(size_px, HPos::Left, VPos::Top)).map_or(u32::MAX, |(w, _)| w)
}

/// Splits a title band off the top of `root`, draws the fitted `title`
/// centred in it and returns the rest of the picture.
pub fn draw_title<DB: DrawingBackend>(root: &DrawingArea<DB, plotters::coord::Shift>, title: &str) -> Result<DrawingArea<DB, plotters::coord::Shift>, String> {
    let (w, _) = root.dim_in_pixel();
    let fitted = fit_title(title, w, &|t, size| measure_title(root, t, size));
    let (top, body) = root.split_vertically(fitted.height_px());
    let style = text(fitted.size_px, HPos::Center, VPos::Top);
    for (k, line) in fitted.lines.iter().enumerate() {
        let y = 8 + (k as u32 * line_height(fitted.size_px)) as i32;
        top.draw_text(line, &style, (w as i32 / 2, y)).map_err(|e| e.to_string())?;
    }
    Ok(body)
}
