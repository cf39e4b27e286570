//! Colours for robots and chart series: a fixed palette of 24 colours that
//! stay apart from one another and from the map's greys, and the text
//! colour that reads on each.
//!
//! The palette was chosen once, offline, by a farthest-point search in
//! CIELAB: sRGB colours on a 17-step grid with lightness 25-72 (dark enough
//! to show on the light map) and chroma at least 30 (no greys), each next
//! colour the one furthest (CIEDE2000) from those already taken and from
//! the map's background, road and obstacle greys and the task orange. The
//! closest pair differs by 17 CIEDE2000 units; for comparison Kelly's 20
//! colours of maximum contrast reach 10, and Tableau 20 reaches 12. Robots
//! past the 24th repeat colours, so the picture also names them beside
//! their paths.

/// The colours, most distinct first.
pub const PALETTE: [&str; 24] = [
    "#1100cc", "#880000", "#224400", "#00cc00", "#ff00ff", "#0077ff", "#ff3355", "#992266",
    "#00bbaa", "#888800", "#664400", "#00bbff", "#008844", "#dd99bb", "#776699", "#aaaaee",
    "#008899", "#cc4400", "#004477", "#ee9988", "#88aa77", "#8844ff", "#995555", "#ccaa55",
];

/// The colour of robot or series `i`; past the palette, colours repeat.
pub fn colour(i: usize) -> &'static str {
    PALETTE[i % PALETTE.len()]
}

/// Whether robot `i` shares its colour with an earlier robot.
pub fn repeats(i: usize) -> bool {
    i >= PALETTE.len()
}

/// Black or white, whichever contrasts more with `background` (a `#rrggbb`
/// colour) by the WCAG contrast ratio: the colour of text on a bar.
pub fn ink(background: &str) -> &'static str {
    let l = luminance(background);
    // Contrast with black: (l + 0.05) / 0.05; with white: 1.05 / (l + 0.05).
    if (l + 0.05) * (l + 0.05) > 1.05 * 0.05 {
        "#000000"
    } else {
        "#ffffff"
    }
}

/// The sRGB channels of `#rrggbb`, 0 to 1, linearised.
fn linear(hex: &str) -> [f64; 3] {
    let channel = |i: usize| {
        let c = f64::from(u8::from_str_radix(&hex[i..i + 2], 16).unwrap_or(0)) / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    [channel(1), channel(3), channel(5)]
}

/// WCAG relative luminance of `#rrggbb`.
fn luminance(hex: &str) -> f64 {
    let [r, g, b] = linear(hex);
    0.2126 * r + 0.7152 * g + 0.0722 * b
}

#[cfg(test)]
mod tests {
    use super::*;

    /// CIELAB (D65) of `#rrggbb`.
    fn lab(hex: &str) -> [f64; 3] {
        let [r, g, b] = linear(hex);
        let x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047;
        let y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
        let z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
        let f = |t: f64| {
            if t > 216.0 / 24389.0 {
                t.cbrt()
            } else {
                (24389.0 / 27.0 * t + 16.0) / 116.0
            }
        };
        let (fx, fy, fz) = (f(x), f(y), f(z));
        [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
    }

    /// The CIEDE2000 difference of two `#rrggbb` colours.
    fn delta_e(a: &str, b: &str) -> f64 {
        ciede2000(lab(a), lab(b))
    }

    /// The CIEDE2000 colour difference of two CIELAB colours (Sharma, Wu
    /// and Dalal, 2005).
    fn ciede2000([l1, a1, b1]: [f64; 3], [l2, a2, b2]: [f64; 3]) -> f64 {
        let c_mean = (a1.hypot(b1) + a2.hypot(b2)) / 2.0;
        let g = 0.5 * (1.0 - (c_mean.powi(7) / (c_mean.powi(7) + 25f64.powi(7))).sqrt());
        let (a1, a2) = ((1.0 + g) * a1, (1.0 + g) * a2);
        let (c1, c2) = (a1.hypot(b1), a2.hypot(b2));
        let hue = |b: f64, a: f64| b.atan2(a).to_degrees().rem_euclid(360.0);
        let (h1, h2) = (hue(b1, a1), hue(b2, a2));
        let mut dh = h2 - h1;
        if c1 * c2 == 0.0 {
            dh = 0.0;
        } else if dh > 180.0 {
            dh -= 360.0;
        } else if dh < -180.0 {
            dh += 360.0;
        }
        let dl = l2 - l1;
        let dc = c2 - c1;
        let dh = 2.0 * (c1 * c2).sqrt() * (dh / 2.0).to_radians().sin();
        let l_mean = (l1 + l2) / 2.0;
        let c_mean = (c1 + c2) / 2.0;
        let h_mean = if c1 * c2 == 0.0 {
            h1 + h2
        } else if (h1 - h2).abs() <= 180.0 {
            (h1 + h2) / 2.0
        } else if h1 + h2 < 360.0 {
            (h1 + h2 + 360.0) / 2.0
        } else {
            (h1 + h2 - 360.0) / 2.0
        };
        let cos = |d: f64| d.to_radians().cos();
        let t = 1.0 - 0.17 * cos(h_mean - 30.0)
            + 0.24 * cos(2.0 * h_mean)
            + 0.32 * cos(3.0 * h_mean + 6.0)
            - 0.20 * cos(4.0 * h_mean - 63.0);
        let theta = 30.0 * (-((h_mean - 275.0) / 25.0).powi(2)).exp();
        let rc = 2.0 * (c_mean.powi(7) / (c_mean.powi(7) + 25f64.powi(7))).sqrt();
        let sl = 1.0 + 0.015 * (l_mean - 50.0).powi(2) / (20.0 + (l_mean - 50.0).powi(2)).sqrt();
        let sc = 1.0 + 0.045 * c_mean;
        let sh = 1.0 + 0.015 * c_mean * t;
        let rt = -(2.0 * theta).to_radians().sin() * rc;
        ((dl / sl).powi(2) + (dc / sc).powi(2) + (dh / sh).powi(2) + rt * (dc / sc) * (dh / sh))
            .sqrt()
    }

    #[test]
    fn delta_e_matches_the_published_test_data() {
        // Pairs 1, 7, 17 and 25 of Sharma et al.'s table 1.
        let pairs = [
            ([50.0, 2.6772, -79.7751], [50.0, 0.0, -82.7485], 2.0425),
            ([50.0, 0.0, 0.0], [50.0, -1.0, 2.0], 2.3669),
            ([50.0, 2.5, 0.0], [73.0, 25.0, -18.0], 27.1492),
            (
                [60.2574, -34.0099, 36.2677],
                [60.4626, -34.1751, 39.4387],
                1.2644,
            ),
        ];
        for (a, b, expected) in pairs {
            let d = ciede2000(a, b);
            assert!((d - expected).abs() < 1e-4, "{a:?} {b:?}: {d}");
        }
        assert!((delta_e("#000000", "#ffffff") - 100.0).abs() < 0.01);
    }

    #[test]
    fn colours_repeat_past_the_palette() {
        assert_eq!(colour(1), PALETTE[1]);
        assert_eq!(colour(PALETTE.len() + 1), PALETTE[1]);
        assert!(!repeats(PALETTE.len() - 1) && repeats(PALETTE.len()));
    }

    #[test]
    fn palette_colours_are_far_apart() {
        // About 1 CIEDE2000 unit is a just-noticeable difference between
        // patches side by side; thin lines apart on a map need many times
        // that. 15 is more than the closest pair of the well-known
        // 20-colour palettes (Kelly's 10, Tableau 20's 12).
        let mut closest = (f64::INFINITY, "", "");
        for (i, a) in PALETTE.iter().enumerate() {
            for b in &PALETTE[i + 1..] {
                let d = delta_e(a, b);
                if d < closest.0 {
                    closest = (d, a, b);
                }
            }
        }
        assert!(PALETTE.len() >= 20);
        assert!(closest.0 >= 15.0, "{closest:?}");
    }

    #[test]
    fn palette_colours_stand_out_from_the_map() {
        // The map background, roads, obstacles and task markers.
        for grey in ["#f7f7f2", "#dcdcdc", "#8a8a8a", "#e08000"] {
            for c in PALETTE {
                let d = delta_e(c, grey);
                assert!(d >= 15.0, "{c} against {grey}: {d}");
            }
        }
    }

    #[test]
    fn ink_contrasts_with_its_background() {
        assert_eq!(ink("#1100cc"), "#ffffff");
        assert_eq!(ink("#00cc00"), "#000000");
        assert_eq!(ink("#ffffff"), "#000000");
        assert_eq!(ink("#000000"), "#ffffff");
        for c in PALETTE {
            let l = luminance(c);
            let contrast = match ink(c) {
                "#000000" => (l + 0.05) / 0.05,
                _ => 1.05 / (l + 0.05),
            };
            // WCAG's minimum for large text is 3.
            assert!(contrast >= 3.0, "{c}: {contrast}");
        }
    }
}
