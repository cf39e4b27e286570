//! ROS `map_server` occupancy grids: a YAML file of metadata and a PGM or
//! PNG image, as `map_saver` writes them and Nav2 reads them.
//!
//! The YAML keys are read as `map_server` reads them: `image` (relative to
//! the YAML file's folder), `resolution` (metres per cell), `origin`
//! `[x, y, yaw]` (the lower-left corner of the lower-left cell), `negate`,
//! `occupied_thresh`, `free_thresh` and the optional `mode` (`trinary`,
//! `scale` or `raw`). The image's first row is the top of the map (largest
//! y). Each pixel becomes the value Nav2's `map_server` publishes: 0 to 100,
//! or -1 for unknown (see [`occupancy`]). A cell *blocks* at 100
//! (occupied) and, unless the problem frees them, at -1 (unknown); any
//! other value is free, as in Nav2's costmap with its default lethal
//! threshold of 100.
//!
//! The blocked cells become obstacle polygons (`outline.rs`), so every
//! planner and the verifier work on a grid map as on any polygon map.

use std::path::{Path, PathBuf};

use super::diagnostic::edit_distance;
use super::outline;
use crate::geometry::{Point, Rect};

/// The file label errors carry for YAML text given to [`read_yaml`].
pub const YAML_LABEL: &str = "<yaml>";

/// The most pixels an image may have (a 10 000 x 10 000 map); beyond it
/// reading is refused rather than running out of memory.
pub const MAX_PIXELS: usize = 100_000_000;

/// How `map_server` turns a pixel into occupancy (`mode`).
#[derive(
    Clone,
    Copy,
    Debug,
    Default,
    PartialEq,
    Eq,
    strum::Display,
    strum::EnumIter,
    strum::EnumString,
    strum::IntoStaticStr,
)]
pub enum MapMode {
    /// Occupied above `occupied_thresh`, free below `free_thresh`, unknown
    /// between (the default).
    #[default]
    #[strum(serialize = "trinary")]
    Trinary,
    /// As trinary, but between the thresholds a graded 0 to 100, and a
    /// pixel that is not opaque is unknown.
    #[strum(serialize = "scale")]
    Scale,
    /// The grey value itself is the occupancy: 0 to 100, anything above
    /// unknown.
    #[strum(serialize = "raw")]
    Raw,
}

/// What unknown cells (-1) are for robots (`map.unknown`).
#[derive(
    Clone,
    Copy,
    Debug,
    Default,
    PartialEq,
    Eq,
    strum::Display,
    strum::EnumIter,
    strum::EnumString,
    strum::IntoStaticStr,
)]
#[strum(parse_err_ty = crate::names::UnknownName, parse_err_fn = unknown_cells_name)]
pub enum UnknownCells {
    /// Unknown cells block like occupied ones (the default: nobody has seen
    /// them free).
    #[default]
    #[strum(serialize = "blocked")]
    Blocked,
    /// Unknown cells are free.
    #[strum(serialize = "free")]
    Free,
}

fn unknown_cells_name(s: &str) -> crate::names::UnknownName {
    crate::names::unknown::<UnknownCells>("value of \"unknown\"", s)
}

impl UnknownCells {
    /// The name in files (`map.unknown`).
    pub fn name(self) -> &'static str {
        self.into()
    }
}

/// The metadata of a map, as its YAML file gives it.
#[derive(Clone, Debug, PartialEq)]
pub struct MapYaml {
    /// `image`: the image file, as written (relative to the YAML's folder,
    /// or absolute).
    pub image: String,
    /// `resolution`: metres per cell (positive).
    pub resolution: f64,
    /// `origin`: x and y of the lower-left corner of the lower-left cell,
    /// and the yaw (only 0 is read).
    pub origin: [f64; 3],
    /// `negate`: white is occupied and black free.
    pub negate: bool,
    /// `occupied_thresh`: occupancy probability above which a pixel is
    /// occupied.
    pub occupied_thresh: f64,
    /// `free_thresh`: occupancy probability below which a pixel is free.
    pub free_thresh: f64,
    /// `mode`, default trinary.
    pub mode: MapMode,
}

/// A decoded image: rows from the top, `channels` samples per pixel (1
/// grey, 2 grey and alpha, 3 RGB, 4 RGBA), each at most `max`.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Pixels per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Samples per pixel.
    pub channels: usize,
    /// The largest sample value (white, or opaque).
    pub max: u16,
    /// Row-major from the top-left pixel, `channels` per pixel.
    pub samples: Vec<u16>,
}

/// The state of a cell for robots.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CellState {
    /// Occupancy below 100: robots may be there.
    Free,
    /// Occupancy 100.
    Occupied,
    /// Occupancy -1: nobody knows.
    Unknown,
}

impl CellState {
    /// The word messages use: `occupied`, `unknown`, `free`.
    pub fn word(self) -> &'static str {
        match self {
            CellState::Free => "free",
            CellState::Occupied => "occupied",
            CellState::Unknown => "unknown",
        }
    }
}

/// An occupancy grid as `map_server` publishes it (`nav_msgs/OccupancyGrid`).
#[derive(Clone, Debug, PartialEq)]
pub struct OccupancyGrid {
    /// Cells per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Metres per cell.
    pub resolution: f64,
    /// The lower-left corner of the lower-left cell.
    pub origin: Point,
    /// Row-major from the bottom row (the image's last): 0 to 100, or -1.
    pub data: Vec<i8>,
}

impl OccupancyGrid {
    /// The state of the cell in `column`, `row` (rows from the bottom).
    pub fn state(&self, column: usize, row: usize) -> CellState {
        match self.data[row * self.width + column] {
            100 => CellState::Occupied,
            v if v < 0 => CellState::Unknown,
            _ => CellState::Free,
        }
    }

    /// The cell (column, row from the bottom) that holds `p`: the cell
    /// `[x0, x0 + resolution) x [y0, y0 + resolution)`, or the last one for
    /// a point on the far edges; None outside the grid.
    pub fn cell_at(&self, p: Point) -> Option<(usize, usize)> {
        let fx = (p.x - self.origin.x) / self.resolution;
        let fy = (p.y - self.origin.y) / self.resolution;
        let (w, h) = (self.width as f64, self.height as f64);
        if !(fx >= 0.0 && fy >= 0.0 && fx <= w && fy <= h) {
            return None;
        }
        let column = (fx.floor() as usize).min(self.width - 1);
        let row = (fy.floor() as usize).min(self.height - 1);
        Some((column, row))
    }

    /// The square of a cell.
    pub fn cell_rect(&self, column: usize, row: usize) -> Rect {
        let r = self.resolution;
        let min = Point::new(
            self.origin.x + column as f64 * r,
            self.origin.y + row as f64 * r,
        );
        Rect {
            min,
            max: Point::new(min.x + r, min.y + r),
        }
    }

    /// The rectangle the grid covers.
    pub fn extent(&self) -> Rect {
        Rect {
            min: self.origin,
            max: Point::new(
                self.origin.x + self.width as f64 * self.resolution,
                self.origin.y + self.height as f64 * self.resolution,
            ),
        }
    }

    /// Whether each cell blocks robots (row-major from the bottom): occupied
    /// cells, and unknown ones unless `unknown` frees them.
    pub fn blocked(&self, unknown: UnknownCells) -> Vec<bool> {
        self.data
            .iter()
            .map(|&v| v == 100 || (v < 0 && unknown == UnknownCells::Blocked))
            .collect()
    }

    /// The blocked cells as obstacle polygons (simple rings, either
    /// orientation): together they cover exactly the blocked cells when
    /// `simplify` is false; simplified, every point of the traced outlines
    /// lies within half a cell of the polygons.
    pub fn obstacles(&self, unknown: UnknownCells, simplify: bool) -> Vec<Vec<Point>> {
        let blocked = self.blocked(unknown);
        let rings = outline::outlines(self.width, self.height, &blocked, simplify);
        let half = self.resolution / 2.0;
        rings
            .into_iter()
            .map(|ring| {
                ring.into_iter()
                    .map(|(x, y)| {
                        Point::new(
                            self.origin.x + x as f64 * half,
                            self.origin.y + y as f64 * half,
                        )
                    })
                    .collect()
            })
            .collect()
    }
}

/// Why a ROS map cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum RosMapError {
    /// A file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        /// The YAML file or its image.
        path: PathBuf,
        /// What the operating system reported.
        #[source]
        source: std::io::Error,
    },
    /// The YAML file or the image is not a map this reader takes.
    #[error("{file}{}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
    Format {
        /// The path, or [`YAML_LABEL`] for text given to [`read_yaml`].
        file: String,
        /// The line at fault, from 1, where there is one.
        line: Option<usize>,
        /// What is wrong and how to fix it.
        message: String,
    },
}

fn format_error(file: &str, line: Option<usize>, message: impl Into<String>) -> RosMapError {
    RosMapError::Format {
        file: file.to_string(),
        line,
        message: message.into(),
    }
}

/// Checks an image's size against [`MAX_PIXELS`].
pub(super) fn check_pixels(width: usize, height: usize) -> Result<(), String> {
    match width.checked_mul(height) {
        Some(n) if n <= MAX_PIXELS => Ok(()),
        _ => Err(format!(
            "the image is {width} x {height} pixels; at most {MAX_PIXELS} pixels are read"
        )),
    }
}

/// A value of the flat YAML `map_server` files use: a scalar (quotes
/// removed) or a flow list of scalars.
#[derive(Debug)]
enum Value {
    Scalar(String),
    List(Vec<String>),
}

/// The keys `map_server` reads, for typo detection.
const KEYS: [&str; 7] = [
    "image",
    "resolution",
    "origin",
    "negate",
    "occupied_thresh",
    "free_thresh",
    "mode",
];

/// The YAML file's `key: value` lines, each with its line number.
fn entries(text: &str, file: &str) -> Result<Vec<(String, usize, Value)>, RosMapError> {
    let mut out: Vec<(String, usize, Value)> = Vec::new();
    for (i, raw) in text.trim_start_matches('\u{feff}').lines().enumerate() {
        let line = i + 1;
        let err = |m: String| format_error(file, Some(line), m);
        let code = strip_comment(raw);
        let body = code.trim();
        if body.is_empty() || body == "---" || body == "..." {
            continue;
        }
        if code.starts_with([' ', '\t']) {
            return Err(err(
                "an indented line: nested values are not read (map_server's YAML is flat \"key: value\" lines)".into(),
            ));
        }
        if body.starts_with('-') {
            return Err(err(
                "a block list: write lists on one line, e.g. origin: [0.0, 0.0, 0.0]".into(),
            ));
        }
        let Some(colon) = key_end(body) else {
            return Err(err(format!("\"{body}\" is not a \"key: value\" line")));
        };
        let key = unquote_key(body[..colon].trim());
        let value =
            parse_value(body[colon + 1..].trim()).map_err(|m| err(format!("{key}: {m}")))?;
        if let Some((_, first, _)) = out.iter().find(|(k, _, _)| *k == key) {
            return Err(err(format!(
                "key \"{key}\" appears twice (first on line {first})"
            )));
        }
        out.push((key, line, value));
    }
    Ok(out)
}

/// The line without its comment: a `#` at the start or after whitespace,
/// outside quotes.
fn strip_comment(line: &str) -> &str {
    let (mut single, mut double) = (false, false);
    let mut prev = ' ';
    for (i, c) in line.char_indices() {
        match c {
            '\'' if !double => single = !single,
            '"' if !single => double = !double,
            '#' if !single && !double && prev.is_whitespace() => return &line[..i],
            _ => {}
        }
        prev = c;
    }
    line
}

/// Where the key ends: the first `:` outside quotes followed by whitespace
/// or the end of the line.
fn key_end(body: &str) -> Option<usize> {
    let bytes = body.as_bytes();
    let (mut single, mut double) = (false, false);
    for (i, &b) in bytes.iter().enumerate() {
        match b {
            b'\'' if !double => single = !single,
            b'"' if !single => double = !double,
            b':' if !single && !double => {
                if bytes.get(i + 1).is_none_or(|c| c.is_ascii_whitespace()) {
                    return Some(i);
                }
            }
            _ => {}
        }
    }
    None
}

fn unquote_key(key: &str) -> String {
    parse_scalar(key).unwrap_or_else(|_| key.to_string())
}

/// A value: a flow list `[a, b, c]` or a scalar.
fn parse_value(v: &str) -> Result<Value, String> {
    if v.is_empty() {
        return Err("the key has no value".into());
    }
    if let Some(inner) = v.strip_prefix('[') {
        let Some(inner) = inner.strip_suffix(']') else {
            return Err("a list must close with ] on the same line".into());
        };
        if inner.trim().is_empty() {
            return Ok(Value::List(Vec::new()));
        }
        return split_list(inner)?
            .into_iter()
            .map(|item| parse_scalar(item.trim()))
            .collect::<Result<_, _>>()
            .map(Value::List);
    }
    if v.starts_with(['{', '|', '>', '&', '*', '!']) {
        return Err(format!(
            "\"{v}\": mappings, block scalars, anchors and tags are not read; write a plain value"
        ));
    }
    parse_scalar(v).map(Value::Scalar)
}

/// The items of a flow list, split at commas outside quotes.
fn split_list(inner: &str) -> Result<Vec<&str>, String> {
    let mut items = Vec::new();
    let (mut single, mut double, mut start) = (false, false, 0);
    for (i, c) in inner.char_indices() {
        match c {
            '\'' if !double => single = !single,
            '"' if !single => double = !double,
            ',' if !single && !double => {
                items.push(&inner[start..i]);
                start = i + 1;
            }
            '[' | ']' | '{' | '}' if !single && !double => {
                return Err("nested lists are not read".into());
            }
            _ => {}
        }
    }
    items.push(&inner[start..]);
    if items.iter().any(|s| s.trim().is_empty()) {
        return Err("a list item is empty".into());
    }
    Ok(items)
}

/// A scalar: plain, 'single-quoted' or "double-quoted" (quotes removed:
/// like yaml-cpp, a quoted number still reads as a number).
fn parse_scalar(s: &str) -> Result<String, String> {
    if let Some(rest) = s.strip_prefix('\'') {
        let Some(inner) = rest.strip_suffix('\'') else {
            return Err(format!("{s}: the quote is not closed"));
        };
        return Ok(inner.replace("''", "'"));
    }
    if let Some(rest) = s.strip_prefix('"') {
        let mut out = String::new();
        let mut chars = rest.chars();
        while let Some(c) = chars.next() {
            match c {
                '"' => {
                    return match chars.as_str().trim() {
                        "" => Ok(out),
                        after => Err(format!("\"{after}\" after the closing quote")),
                    }
                }
                '\\' => out.push(match chars.next() {
                    Some('n') => '\n',
                    Some('t') => '\t',
                    Some(c @ ('"' | '\\' | '/')) => c,
                    other => {
                        return Err(format!(
                            "unknown escape \\{}",
                            other.map(String::from).unwrap_or_default()
                        ))
                    }
                }),
                c => out.push(c),
            }
        }
        return Err(format!("{s}: the quote is not closed"));
    }
    Ok(s.to_string())
}

/// The typed keys of a YAML file, with the line each came from.
struct Keys<'a> {
    file: &'a str,
    entries: Vec<(String, usize, Value)>,
}

impl Keys<'_> {
    fn get(&self, key: &str) -> Option<(usize, &Value)> {
        self.entries
            .iter()
            .find(|(k, _, _)| k == key)
            .map(|(_, l, v)| (*l, v))
    }

    fn required(&self, key: &str, hint: &str) -> Result<(usize, &Value), RosMapError> {
        self.get(key).ok_or_else(|| {
            format_error(
                self.file,
                None,
                format!("missing key \"{key}\" (map_server requires it; {hint})"),
            )
        })
    }

    fn scalar<'v>(&self, key: &str, line: usize, v: &'v Value) -> Result<&'v str, RosMapError> {
        match v {
            Value::Scalar(s) => Ok(s),
            Value::List(_) => Err(format_error(
                self.file,
                Some(line),
                format!("{key} is a list; it must be a single value"),
            )),
        }
    }

    fn number(&self, key: &str, hint: &str) -> Result<(usize, f64), RosMapError> {
        let (line, v) = self.required(key, hint)?;
        let s = self.scalar(key, line, v)?;
        match number(s) {
            Some(x) => Ok((line, x)),
            None => Err(format_error(
                self.file,
                Some(line),
                format!("{key} is \"{s}\"; it must be a finite number"),
            )),
        }
    }
}

/// A finite YAML number (plain digits, sign, decimal point, exponent).
fn number(s: &str) -> Option<f64> {
    let ok = !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_digit() || matches!(c, '+' | '-' | '.' | 'e' | 'E'));
    s.parse::<f64>().ok().filter(|x| ok && x.is_finite())
}

/// Reads the metadata of a map from its YAML text; errors carry `file` and
/// the line.
pub fn read_yaml(text: &str, file: &str) -> Result<MapYaml, RosMapError> {
    let keys = Keys {
        file,
        entries: entries(text, file)?,
    };
    for (key, line, _) in &keys.entries {
        if KEYS.contains(&key.as_str()) {
            continue;
        }
        if let Some(known) = KEYS.iter().find(|k| edit_distance(key, k) <= 2) {
            return Err(format_error(
                file,
                Some(*line),
                format!("unknown key \"{key}\"; did you mean \"{known}\"? (a misspelt key would be ignored)"),
            ));
        }
    }
    let err = |line: usize, m: String| format_error(file, Some(line), m);
    let (line, v) = keys.required("image", "the image file's name, e.g. image: map.pgm")?;
    let image = keys.scalar("image", line, v)?.to_string();
    if image.is_empty() {
        return Err(err(line, "image is empty; name the PGM or PNG file".into()));
    }
    let (line, resolution) = keys.number("resolution", "metres per cell, e.g. 0.05")?;
    if resolution <= 0.0 {
        return Err(err(
            line,
            format!("resolution is {resolution}; it must be a positive number of metres per cell"),
        ));
    }
    let origin = origin(&keys)?;
    let negate = negate(&keys)?;
    let (occ_line, occupied_thresh) = keys.number("occupied_thresh", "e.g. 0.65")?;
    let (_, free_thresh) = keys.number("free_thresh", "e.g. 0.196")?;
    if !(0.0..=1.0).contains(&occupied_thresh)
        || !(0.0..=1.0).contains(&free_thresh)
        || free_thresh > occupied_thresh
    {
        return Err(err(
            occ_line,
            format!("occupied_thresh {occupied_thresh} and free_thresh {free_thresh}: both must be probabilities in [0, 1], free_thresh no larger than occupied_thresh"),
        ));
    }
    let mode = match keys.get("mode") {
        None => MapMode::Trinary,
        Some((line, v)) => {
            let s = keys.scalar("mode", line, v)?;
            s.parse().map_err(|_| {
                err(
                    line,
                    format!("mode \"{s}\" is not one of trinary, scale, raw"),
                )
            })?
        }
    };
    Ok(MapYaml {
        image,
        resolution,
        origin,
        negate,
        occupied_thresh,
        free_thresh,
        mode,
    })
}

/// `origin: [x, y, yaw]`, with yaw 0.
fn origin(keys: &Keys) -> Result<[f64; 3], RosMapError> {
    let file = keys.file;
    let (line, v) = keys.required(
        "origin",
        "the lower-left corner and yaw, e.g. [0.0, 0.0, 0.0]",
    )?;
    let items: Vec<Option<f64>> = match v {
        Value::List(items) => items.iter().map(|s| number(s)).collect(),
        Value::Scalar(..) => Vec::new(),
    };
    let [Some(x), Some(y), Some(yaw)] = items[..] else {
        return Err(format_error(
            file,
            Some(line),
            "origin must be a list of three numbers [x, y, yaw]",
        ));
    };
    if yaw != 0.0 {
        return Err(format_error(
            file,
            Some(line),
            format!("origin yaw is {yaw}; itags reads only maps that are not rotated (yaw 0): rotate the image and set the yaw to 0"),
        ));
    }
    Ok([x, y, yaw])
}

/// `negate`: 0 or 1 (map_server's integer), or true or false.
fn negate(keys: &Keys) -> Result<bool, RosMapError> {
    let (line, v) = keys.required("negate", "0 keeps black occupied and white free")?;
    match keys.scalar("negate", line, v)? {
        "0" | "false" | "False" | "FALSE" => Ok(false),
        "1" | "true" | "True" | "TRUE" => Ok(true),
        s => Err(format_error(
            keys.file,
            Some(line),
            format!("negate is \"{s}\"; it must be 0 or 1"),
        )),
    }
}

/// Decodes a PGM (`P2`, `P5`) or PNG image; errors carry `file`.
pub fn decode_image(bytes: &[u8], file: &str) -> Result<Image, RosMapError> {
    if super::pgm::is_pgm(bytes) {
        return super::pgm::parse(bytes).map_err(|(line, m)| format_error(file, line, m));
    }
    if bytes.starts_with(b"\x89PNG\r\n\x1a\n") {
        return decode_png(bytes).map_err(|m| format_error(file, None, m));
    }
    Err(format_error(
        file,
        None,
        "the image is neither PGM (P2, P5) nor PNG; save the map with map_saver, or convert it",
    ))
}

/// A PNG image: palettes and bit depths below 8 expanded, transparency as
/// an alpha channel, 16-bit samples kept.
fn decode_png(bytes: &[u8]) -> Result<Image, String> {
    let mut decoder = png::Decoder::new_with_limits(
        bytes,
        png::Limits {
            bytes: MAX_PIXELS * 8,
        },
    );
    decoder.set_transformations(png::Transformations::EXPAND);
    let mut reader = decoder.read_info().map_err(|e| format!("bad PNG: {e}"))?;
    let (width, height) = (reader.info().width as usize, reader.info().height as usize);
    check_pixels(width, height)?;
    let mut buffer = vec![0; reader.output_buffer_size()];
    let frame = reader
        .next_frame(&mut buffer)
        .map_err(|e| format!("bad PNG: {e}"))?;
    let channels = frame.color_type.samples();
    let wide = frame.bit_depth == png::BitDepth::Sixteen;
    let mut samples = Vec::with_capacity(width * height * channels);
    for row in buffer[..frame.buffer_size()].chunks_exact(frame.line_size) {
        let row = &row[..width * channels * if wide { 2 } else { 1 }];
        if wide {
            samples.extend(
                row.chunks_exact(2)
                    .map(|c| u16::from_be_bytes([c[0], c[1]])),
            );
        } else {
            samples.extend(row.iter().map(|&b| u16::from(b)));
        }
    }
    Ok(Image {
        width,
        height,
        channels,
        max: if wide { u16::MAX } else { 255 },
        samples,
    })
}

/// The value Nav2's `map_server` gives a pixel (its `samples`), for an
/// image whose largest sample is `max`, with `alpha` when the last sample
/// is opacity: the brightness is the mean of the colour samples (in
/// trinary mode the alpha is averaged in too); p, the occupancy
/// probability, is 1 - brightness, or the brightness itself with `negate`.
///
/// - trinary: 100 when p > occupied_thresh, 0 when p < free_thresh, else -1;
/// - scale: -1 when the pixel is not opaque, else as trinary but between
///   the thresholds the linear grade 0 to 100 (rounded to even);
/// - raw: the brightness times 255, rounded: itself when 0 to 100, else -1
///   (negate does not apply).
pub fn occupancy(meta: &MapYaml, samples: &[u16], max: u16, alpha: bool) -> i8 {
    let max = f64::from(max);
    let colours = if alpha {
        &samples[..samples.len() - 1]
    } else {
        samples
    };
    // The mean of red, green and blue (a grey sample counts for all three),
    // with the alpha averaged in in trinary mode, as Nav2 does.
    let (mut sum, mut count) = match colours {
        [g] => (3.0 * f64::from(*g), 3.0),
        rgb => (
            rgb.iter().map(|&v| f64::from(v)).sum::<f64>(),
            rgb.len() as f64,
        ),
    };
    if alpha && meta.mode == MapMode::Trinary {
        sum += f64::from(samples[samples.len() - 1]);
        count += 1.0;
    }
    let brightness = sum / count;
    if meta.mode == MapMode::Raw {
        let v = (brightness / max * 255.0).round();
        return if (0.0..=100.0).contains(&v) {
            v as i8
        } else {
            -1
        };
    }
    let p = if meta.negate {
        brightness / max
    } else {
        (max - brightness) / max
    };
    let opaque = !alpha || samples[samples.len() - 1] == max as u16;
    if meta.mode == MapMode::Scale && !opaque {
        -1
    } else if p > meta.occupied_thresh {
        100
    } else if p < meta.free_thresh {
        0
    } else if meta.mode == MapMode::Trinary {
        -1
    } else {
        let grade = (p - meta.free_thresh) / (meta.occupied_thresh - meta.free_thresh);
        (grade * 100.0).round_ties_even() as i8
    }
}

/// The occupancy grid of a decoded image under its metadata: the image's
/// first row becomes the grid's top row.
pub fn grid(meta: &MapYaml, image: &Image) -> OccupancyGrid {
    let (w, h, k) = (image.width, image.height, image.channels);
    let alpha = k == 2 || k == 4;
    let mut data = vec![0i8; w * h];
    for (j, row) in image.samples.chunks_exact(w * k).enumerate() {
        let out = &mut data[(h - 1 - j) * w..(h - j) * w];
        for (cell, pixel) in out.iter_mut().zip(row.chunks_exact(k)) {
            *cell = occupancy(meta, pixel, image.max, alpha);
        }
    }
    OccupancyGrid {
        width: w,
        height: h,
        resolution: meta.resolution,
        origin: Point::new(meta.origin[0], meta.origin[1]),
        data,
    }
}

/// Reads a map: its YAML file at `path`, then the image it names (relative
/// to the YAML file's folder). Errors name the file, and the line where
/// there is one.
pub fn load(path: &Path) -> Result<OccupancyGrid, RosMapError> {
    let read = |p: &Path| {
        std::fs::read(p).map_err(|source| RosMapError::Io {
            path: p.to_path_buf(),
            source,
        })
    };
    let bytes = read(path)?;
    let label = path.display().to_string();
    let text = String::from_utf8(bytes)
        .map_err(|_| format_error(&label, None, "the YAML file is not UTF-8 text"))?;
    let meta = read_yaml(&text, &label)?;
    let image_path = path.parent().unwrap_or(Path::new(".")).join(&meta.image);
    let image = decode_image(&read(&image_path)?, &image_path.display().to_string())?;
    Ok(grid(&meta, &image))
}
