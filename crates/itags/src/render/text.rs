//! Text in pictures: how much room a line takes, estimated without a font
//! (the SVG is written before any font is chosen), and escaping.
//!
//! ```
//! use itags::render::text::{line_box, width};
//! assert_eq!(width("fire-1", 10.0), 36.0);
//! let b = line_box(100.0, 50.0, "fire-1", 10.0);
//! assert_eq!((b.min.y, b.max.y), (42.0, 52.5));
//! ```

use crate::geometry::{Point, Rect};

/// Width of `text` at font `size`: 0.6 em a character, a little more than
/// the mean advance of DejaVu Sans and Liberation Sans (about 0.55 em), so
/// that estimated boxes hold the drawn text.
pub fn width(text: &str, size: f64) -> f64 {
    0.6 * size * text.chars().count() as f64
}

/// The box of one line of `text` drawn at baseline (`x`, `y`), anchored at
/// its start: ascenders reach 0.8 em above the baseline, descenders 0.25
/// em below.
pub fn line_box(x: f64, y: f64, text: &str, size: f64) -> Rect {
    Rect {
        min: Point::new(x, y - 0.8 * size),
        max: Point::new(x + width(text, size), y + 0.25 * size),
    }
}

/// `s` with the characters XML gives meaning to escaped.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
