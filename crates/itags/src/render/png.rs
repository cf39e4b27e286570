//! PNG pictures: the SVG of [`super::svg`] or a chart, rasterised with
//! resvg, so both formats show the same drawing.
//!
//! ```
//! let svg = r##"<svg xmlns="http://www.w3.org/2000/svg" width="40" height="20"><rect width="20" height="20" fill="#ff0000"/></svg>"##;
//! let picture = itags::render::png(svg, 2.0).unwrap();
//! assert_eq!(&picture.bytes[..8], b"\x89PNG\r\n\x1a\n");
//! assert_eq!((picture.width, picture.height), (80, 40));
//! ```

use resvg::{tiny_skia, usvg};

/// A rasterised picture.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Png {
    /// The encoded PNG file, ready to write to disk.
    pub bytes: Vec<u8>,
    /// Width in pixels: the SVG's width times the scale, rounded up.
    pub width: u32,
    /// Height in pixels: the SVG's height times the scale, rounded up.
    pub height: u32,
    /// False when the machine has no font, so labels are missing (install
    /// any TrueType font, e.g. Debian's fonts-dejavu-core).
    pub has_fonts: bool,
}

/// Families tried, in order, for the SVG's `sans-serif`.
const SANS: &[&str] = &[
    "DejaVu Sans",
    "Liberation Sans",
    "Noto Sans",
    "Arial",
    "Helvetica",
];

/// Turns SVGs into PNGs with the system's fonts, loaded once (loading scans
/// the font folders, so a report's figures share one rasteriser).
pub struct Rasteriser {
    options: usvg::Options<'static>,
    has_fonts: bool,
}

impl Rasteriser {
    /// Loads the system's fonts (slow: it scans the font folders) and picks
    /// the SVG's `sans-serif`: DejaVu Sans, Liberation Sans, Noto Sans,
    /// Arial or Helvetica, the first of them installed, else the first
    /// installed family by name.
    pub fn new() -> Rasteriser {
        let mut options = usvg::Options::default();
        let db = options.fontdb_mut();
        db.load_system_fonts();
        let has_fonts = !db.is_empty();
        let families: Vec<String> = db
            .faces()
            .flat_map(|f| f.families.iter().map(|(name, _)| name.clone()))
            .collect();
        if let Some(family) = SANS
            .iter()
            .find(|s| families.iter().any(|f| f == *s))
            .map(|s| s.to_string())
            .or_else(|| families.iter().min().cloned())
        {
            db.set_sans_serif_family(family.clone());
            options.font_family = family;
        }
        Rasteriser { options, has_fonts }
    }

    /// False when the machine has no font, so pictures have no labels.
    pub fn has_fonts(&self) -> bool {
        self.has_fonts
    }

    /// Rasterises `svg` at `scale` pixels per SVG unit.
    pub fn png(&self, svg: &str, scale: f32) -> Result<Png, PngError> {
        if !(scale.is_finite() && scale > 0.0) {
            return Err(PngError::Scale(scale));
        }
        let tree =
            usvg::Tree::from_str(svg, &self.options).map_err(|e| PngError::Svg(e.to_string()))?;
        let size = tree.size();
        let (w, h) = (
            f64::from((size.width() * scale).ceil()),
            f64::from((size.height() * scale).ceil()),
        );
        if w * h > MAX_PIXELS as f64 {
            return Err(PngError::TooLarge {
                width: w as u64,
                height: h as u64,
                scale,
            });
        }
        let (width, height) = (w as u32, h as u32);
        let mut pixmap =
            tiny_skia::Pixmap::new(width, height).ok_or(PngError::Size(width, height))?;
        resvg::render(
            &tree,
            tiny_skia::Transform::from_scale(scale, scale),
            &mut pixmap.as_mut(),
        );
        let bytes = pixmap
            .encode_png()
            .map_err(|e| PngError::Encode(e.to_string()))?;
        Ok(Png {
            bytes,
            width,
            height,
            has_fonts: self.has_fonts,
        })
    }
}

/// The most pixels a picture may have (1 GiB of RGBA), so that a large
/// `--scale` is an error and not an allocation failure that aborts.
pub const MAX_PIXELS: u64 = 1 << 28;

/// Why an SVG could not be rasterised.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PngError {
    /// The scale is not a positive number.
    #[error("scale {0} must be positive")]
    Scale(f32),
    /// The text is not SVG that resvg reads.
    #[error("not a valid SVG: {0}")]
    Svg(String),
    /// The picture would be empty or too large.
    #[error("cannot make a {0} x {1} picture")]
    Size(u32, u32),
    /// The picture would have more than [`MAX_PIXELS`] pixels.
    #[error(
        "a {width} x {height} picture (scale {scale}) is more than {MAX_PIXELS} pixels; lower --scale, or draw an SVG"
    )]
    TooLarge {
        /// Pixels across.
        width: u64,
        /// Pixels down.
        height: u64,
        /// The scale asked for.
        scale: f32,
    },
    /// The PNG encoder failed.
    #[error("cannot encode the PNG: {0}")]
    Encode(String),
}

impl Default for Rasteriser {
    fn default() -> Self {
        Rasteriser::new()
    }
}

/// Rasterises one `svg` at `scale` pixels per SVG unit, with the system's
/// fonts (for many pictures, keep a [`Rasteriser`]).
pub fn png(svg: &str, scale: f32) -> Result<Png, PngError> {
    Rasteriser::new().png(svg, scale)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The pixel at (x, y) of a PNG, as RGBA.
    fn pixel(png: &Png, x: u32, y: u32) -> [u8; 4] {
        let pixmap = tiny_skia::Pixmap::decode_png(&png.bytes).unwrap();
        let c = pixmap.pixel(x, y).unwrap().demultiply();
        [c.red(), c.green(), c.blue(), c.alpha()]
    }

    #[test]
    fn a_problem_picture_shows_its_obstacle_where_the_svg_puts_it() {
        // The map spans [0, 100]^2 and is drawn 800 units wide after a
        // 20-unit margin: scale 8, so map (x, y) is at SVG (20 + 8x,
        // 20 + 8(100 - y)). The building [40, 60]^2 covers SVG x and y from
        // 340 to 500. Under the map: 10 units, the legend's two rows of 16,
        // and a 20-unit margin, so at scale 0.5 the PNG is 420 x 441 pixels.
        let problem = r#"{"format": "itags-problem/1", "name": "one-block", "traits": ["t"],
            "species": [{"name": "car", "space": "ground", "speed": 1, "radius": 0, "traits": {"t": 1}}],
            "robots": [{"name": "r", "species": "car", "at": [10, 10]}],
            "tasks": [{"name": "job", "from": [90, 90], "duration": 1, "requires": {"t": 1}}],
            "map": {"bounds": {"min": [0, 0], "max": [100, 100]},
                    "obstacles": [{"name": "block", "polygon": [[40, 40], [60, 40], [60, 60], [40, 60]], "blocks": ["ground"]}],
                    "regions": []}}"#;
        let (p, _) = crate::problem::Problem::parse(problem, None)
            .unwrap_or_else(|r| panic!("{}", r.render(None)));
        let picture = png(&super::super::svg(&p, None), 0.5).unwrap();
        assert_eq!((picture.width, picture.height), (420, 441));
        // The middle of the building (map 50, 50: SVG 420, 420): its grey.
        assert_eq!(pixel(&picture, 210, 210), [0x8a, 0x8a, 0x8a, 255]);
        // Free ground (map 25, 75: SVG 220, 220): the map's background.
        assert_eq!(pixel(&picture, 110, 110), [0xf7, 0xf7, 0xf2, 255]);
        // The margin (SVG 5, 5): white.
        assert_eq!(pixel(&picture, 2, 2), [255, 255, 255, 255]);
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(matches!(png("<svg", 1.0), Err(PngError::Svg(_))));
        assert!(
            png(
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"4\" height=\"4\"/>",
                0.0
            )
            .is_err()
        );
        // 840 x 640 units at scale 100: 84000 x 64000 pixels, refused
        // before anything is allocated.
        let big = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"840\" height=\"640\"/>";
        assert_eq!(
            png(big, 100.0),
            Err(PngError::TooLarge {
                width: 84000,
                height: 64000,
                scale: 100.0
            })
        );
        assert!(png(big, 1.0).is_ok());
    }
}
