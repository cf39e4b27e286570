//! Netpbm greyscale images (PGM): `P5` (binary), which `map_saver` writes,
//! and `P2` (ASCII), which people write by hand.
//!
//! A header of four whitespace-separated fields (magic, width, height,
//! maximum value), with `#` comments running to the end of a line, then the
//! samples row by row from the top. `P5` samples are one byte each, or two
//! (most significant first) when the maximum value exceeds 255.

use super::Image;

/// Whether `bytes` start like a PGM file this module reads.
pub(super) fn is_pgm(bytes: &[u8]) -> bool {
    bytes.starts_with(b"P2") || bytes.starts_with(b"P5")
}

/// Why a PGM file cannot be read: the line (from 1) where known, and what
/// is wrong.
pub(super) type PgmError = (Option<usize>, String);

/// The line (from 1) of byte `at`.
fn line_of(bytes: &[u8], at: usize) -> usize {
    1 + bytes[..at.min(bytes.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
}

/// Reads the fields of a PGM file one by one, skipping whitespace and
/// comments.
struct Fields<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Fields<'a> {
    fn skip_space(&mut self) {
        while let Some(&b) = self.bytes.get(self.at) {
            if b == b'#' {
                while self.bytes.get(self.at).is_some_and(|&b| b != b'\n') {
                    self.at += 1;
                }
            } else if b.is_ascii_whitespace() {
                self.at += 1;
            } else {
                break;
            }
        }
    }

    /// The next field, as text, and the byte it starts at; None at the end.
    fn next(&mut self) -> Option<(&'a [u8], usize)> {
        self.skip_space();
        let start = self.at;
        while self
            .bytes
            .get(self.at)
            .is_some_and(|&b| !b.is_ascii_whitespace() && b != b'#')
        {
            self.at += 1;
        }
        (self.at > start).then(|| (&self.bytes[start..self.at], start))
    }

    /// The next field as a number no larger than `max`, for the error
    /// messages called `what`.
    fn number(&mut self, what: &str, max: u32) -> Result<u32, PgmError> {
        let Some((text, at)) = self.next() else {
            return Err((
                Some(line_of(self.bytes, self.at)),
                format!("the file ends before the {what}"),
            ));
        };
        let line = Some(line_of(self.bytes, at));
        let text = String::from_utf8_lossy(text);
        match text.parse::<u32>() {
            Ok(v) if v <= max => Ok(v),
            Ok(v) => Err((line, format!("the {what} is {v}; it must be at most {max}"))),
            Err(_) => Err((line, format!("the {what} \"{text}\" is not a whole number"))),
        }
    }
}

/// The largest width or height read (a guard against a corrupt header
/// asking for an absurd allocation; the pixel count has its own limit).
const MAX_SIDE: u32 = 1 << 20;

/// Reads a `P2` or `P5` PGM image.
pub(super) fn parse(bytes: &[u8]) -> Result<Image, PgmError> {
    let binary = bytes.starts_with(b"P5");
    if !is_pgm(bytes) {
        return Err((
            Some(1),
            "not a PGM file (it must start with P2 or P5)".into(),
        ));
    }
    let mut fields = Fields { bytes, at: 2 };
    if bytes
        .get(2)
        .is_some_and(|&b| !(b.is_ascii_whitespace() || b == b'#'))
    {
        return Err((
            Some(1),
            "the magic number P2 or P5 must be followed by whitespace".into(),
        ));
    }
    let width = fields.number("width", MAX_SIDE)? as usize;
    let height = fields.number("height", MAX_SIDE)? as usize;
    let max = fields.number("maximum value", 65535)?;
    if width == 0 || height == 0 || max == 0 {
        return Err((
            Some(line_of(bytes, fields.at)),
            format!("the image is {width} x {height} with maximum value {max}; none may be 0"),
        ));
    }
    super::check_pixels(width, height)
        .map_err(|message| (Some(line_of(bytes, fields.at)), message))?;
    let n = width * height;
    let samples = if binary {
        binary_samples(bytes, fields.at, n, max)?
    } else {
        let mut samples = Vec::with_capacity(n);
        for k in 0..n {
            let what = format!("sample {} (row {}, column {})", k + 1, k / width, k % width);
            samples.push(fields.number(&what, max)? as u16);
        }
        samples
    };
    Ok(Image {
        width,
        height,
        channels: 1,
        max: max as u16,
        samples,
    })
}

/// The samples of a `P5` image, after the header that ends at `at` (the
/// single whitespace byte that ends the maximum value is skipped).
fn binary_samples(bytes: &[u8], at: usize, n: usize, max: u32) -> Result<Vec<u16>, PgmError> {
    let start = at + 1;
    let wide = max > 255;
    let need = n * if wide { 2 } else { 1 };
    let raster = bytes.get(start..).unwrap_or(&[]);
    if raster.len() < need {
        return Err((
            None,
            format!(
                "the image data is {} bytes; {n} samples of {} byte(s) need {need}",
                raster.len(),
                if wide { 2 } else { 1 }
            ),
        ));
    }
    let samples: Vec<u16> = if wide {
        raster[..need]
            .chunks_exact(2)
            .map(|c| u16::from_be_bytes([c[0], c[1]]))
            .collect()
    } else {
        raster[..need].iter().map(|&b| u16::from(b)).collect()
    };
    if let Some(k) = samples.iter().position(|&v| u32::from(v) > max) {
        return Err((
            None,
            format!(
                "sample {} is {}, above the maximum value {max}",
                k + 1,
                samples[k]
            ),
        ));
    }
    Ok(samples)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ascii_with_comments() {
        let text = b"P2\n# made by hand\n3 2 # width height\n255\n0 128 255\n 205 254\n1\n";
        let image = parse(text).unwrap();
        assert_eq!((image.width, image.height, image.max), (3, 2, 255));
        assert_eq!(image.samples, vec![0, 128, 255, 205, 254, 1]);
    }

    #[test]
    fn binary_one_and_two_bytes() {
        let mut bytes = b"P5 2 1 255\n".to_vec();
        bytes.extend([7, 250]);
        assert_eq!(parse(&bytes).unwrap().samples, vec![7, 250]);
        let mut bytes = b"P5\n2 1\n65535\n".to_vec();
        bytes.extend([0x01, 0x02, 0xff, 0xff]);
        let image = parse(&bytes).unwrap();
        assert_eq!((image.max, image.samples), (65535, vec![0x0102, 0xffff]));
    }

    #[test]
    fn errors_name_the_line() {
        let (line, message) = parse(b"P2\n2 2\n255\n0 1\n2 x\n").unwrap_err();
        assert_eq!(line, Some(5));
        assert!(message.contains("sample 4 (row 1, column 1)"), "{message}");
        let (line, message) = parse(b"P2\n2 2\n100\n0 1\n2 101\n").unwrap_err();
        assert_eq!(line, Some(5));
        assert!(message.contains("at most 100"), "{message}");
        let (_, message) = parse(b"P5 2 2 255\n\x00\x01").unwrap_err();
        assert!(message.contains("need 4"), "{message}");
        let (_, message) = parse(b"P2 0 2 255\n").unwrap_err();
        assert!(message.contains("none may be 0"), "{message}");
        let (_, message) = parse(b"P2 2").unwrap_err();
        assert!(message.contains("ends before the height"), "{message}");
    }
}
