//! The look shared by every VEHRON plot: the embedded font, the series
//! palette, the energy-budget colours and tick-label formatting. Public so
//! that other crates drawing VEHRON figures (the comparison's overlays)
//! match the package's plots.

use crate::energy_terms::Tint;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::sync::Once;

/// DejaVu Sans Book (see assets/DejaVuSans-LICENSE.txt).
static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// The font family every plot text uses; call [`register_font`] first.
pub const FAMILY: &str = "sans-serif";

/// Makes [`FAMILY`] the embedded DejaVu Sans, so no system font is needed
/// and text measures the same on every machine. Idempotent.
pub fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType font, checked by a test.
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT);
        let _ = plotters::style::register_font(FAMILY, FontStyle::Bold, FONT);
    });
}

/// Series colours, in order of use within one panel (colour-blind-safe
/// enough to tell apart the few series a panel holds).
pub const PALETTE: [RGBColor; 6] = [RGBColor(31, 119, 180), RGBColor(214, 39, 40), RGBColor(44, 160, 44), RGBColor(255, 127, 14), RGBColor(148, 103, 189), RGBColor(23, 190, 207)];

/// Colour of series `i` of a panel.
pub fn series_color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Frame and legend-border grey.
pub const FRAME: RGBColor = RGBColor(120, 120, 120);

/// The colour of an energy-budget bar group.
pub fn tint_color(tint: Tint) -> RGBColor {
    match tint {
        Tint::RoadLoad => RGBColor(31, 119, 180),
        Tint::Loss => RGBColor(255, 127, 14),
        Tint::DcBus => RGBColor(44, 160, 44),
        Tint::Battery => RGBColor(214, 39, 40),
    }
}

/// What an energy-budget colour stands for, as its legend says.
pub fn tint_label(tint: Tint) -> &'static str {
    match tint {
        Tint::RoadLoad => "road load (wheels)",
        Tint::Loss => "losses",
        Tint::DcBus => "DC bus",
        Tint::Battery => "battery",
    }
}

/// Every energy-budget colour group, in legend order.
pub const TINTS: [Tint; 4] = [Tint::RoadLoad, Tint::Loss, Tint::DcBus, Tint::Battery];

/// A text style in [`FAMILY`] at `size_px`, anchored at `h`/`v`.
pub fn text(size_px: u32, h: HPos, v: VPos) -> TextStyle<'static> {
    TextStyle::from((FAMILY, size_px).into_font()).color(&BLACK).pos(Pos::new(h, v))
}

/// Axis tick text without float noise (0.30000000000000004 → 0.3).
pub fn tick_label(x: f64) -> String {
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
