//! Text in pictures: how much room a line takes, estimated without a font
//! (the SVG is written before any font is chosen), and escaping.

/// Width of `text` at font `size`: 0.6 em a character, a little more than
/// the mean advance of DejaVu Sans and Liberation Sans (about 0.55 em), so
/// that estimated boxes hold the drawn text.
pub fn width(text: &str, size: f64) -> f64 {
    0.6 * size * text.chars().count() as f64
}

/// How far a line's ascenders reach above its baseline, in em.
pub const ASCENT: f64 = 0.8;
/// How far its descenders reach below, in em.
pub const DESCENT: f64 = 0.25;

/// `s` with the characters XML gives meaning to escaped.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_takes_its_estimated_room() {
        assert_eq!(width("fire-1", 10.0), 36.0);
        assert_eq!(width("é<ß>", 10.0), 24.0);
        assert_eq!(escape(r#"a<b & "c">"#), "a&lt;b &amp; &quot;c&quot;&gt;");
    }
}
