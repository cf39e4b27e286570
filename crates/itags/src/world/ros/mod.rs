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
//!
//! A map may instead be read as grstapse reads it ([`MapConvention::Grstapse`],
//! for problems imported from it): only `image`, `resolution` and the origin's
//! x and y are read, the image must be a PGM of at most 255 grey levels, its
//! first row is the *bottom* of the map (row j from the top holds y in
//! `[y0 + j res, y0 + (j + 1) res)`), and a sample below 127 is occupied,
//! any other free (no unknown cells).

use std::path::{Path, PathBuf};

mod pgm;
mod yaml;

pub use yaml::{read_yaml, read_yaml_as};

use super::outline;
use crate::geometry::{Point, Rect};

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

/// How a ROS map's YAML file and image are read (`map.convention`).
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
#[strum(parse_err_ty = crate::names::UnknownName, parse_err_fn = convention_name)]
pub enum MapConvention {
    /// As Nav2's `map_server` (the default): the first image row is the top
    /// of the map, occupancy from `negate` and the thresholds.
    #[default]
    #[strum(serialize = "map_server")]
    MapServer,
    /// As grstapse's PGM environment: the first image row is the bottom of
    /// the map, a sample below [`GRSTAPSE_OBSTACLE_BELOW`] is occupied and
    /// any other free; `negate`, the thresholds and `mode` are not read.
    #[strum(serialize = "grstapse")]
    Grstapse,
}

fn convention_name(s: &str) -> crate::names::UnknownName {
    crate::names::unknown::<MapConvention>("value of \"convention\"", s)
}

impl MapConvention {
    /// The name in files (`map.convention`).
    pub fn name(self) -> &'static str {
        self.into()
    }
}

/// grstapse's obstacle test: a PGM sample below this is an obstacle.
pub const GRSTAPSE_OBSTACLE_BELOW: u16 = 127;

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
        /// The path, or the label given to [`read_yaml`] or [`decode_image`].
        file: String,
        /// The line at fault, from 1, where there is one.
        line: Option<usize>,
        /// What is wrong and how to fix it.
        message: String,
    },
}

pub(super) fn format_error(
    file: &str,
    line: Option<usize>,
    message: impl Into<String>,
) -> RosMapError {
    RosMapError::Format {
        file: file.to_string(),
        line,
        message: message.into(),
    }
}

/// Checks an image's size against [`MAX_PIXELS`].
pub(super) fn check_pixels(width: usize, height: usize) -> Result<(), String> {
    match width.checked_mul(height) {
        Some(0) => Err(format!("the image is {width} x {height} pixels: empty")),
        Some(n) if n <= MAX_PIXELS => Ok(()),
        _ => Err(format!(
            "the image is {width} x {height} pixels; at most {MAX_PIXELS} pixels are read"
        )),
    }
}

/// Decodes a PGM (`P2`, `P5`) or PNG image; errors carry `file`.
pub fn decode_image(bytes: &[u8], file: &str) -> Result<Image, RosMapError> {
    if pgm::is_pgm(bytes) {
        return pgm::parse(bytes).map_err(|(line, m)| format_error(file, line, m));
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

/// The occupancy grid of a decoded PGM image as grstapse reads it: the
/// image's first row becomes the grid's bottom row, a sample below
/// [`GRSTAPSE_OBSTACLE_BELOW`] is occupied (100), any other free (0).
/// Refuses images of more than 255 grey levels, which grstapse reads one
/// byte at a time.
pub fn grstapse_grid(
    meta: &MapYaml,
    image: &Image,
    file: &str,
) -> Result<OccupancyGrid, RosMapError> {
    if image.channels != 1 || image.max > 255 {
        return Err(format_error(
            file,
            None,
            "grstapse reads greyscale PGM images of one byte per sample (a maximum value of at most 255)",
        ));
    }
    let data = image
        .samples
        .iter()
        .map(|&v| if v < GRSTAPSE_OBSTACLE_BELOW { 100 } else { 0 })
        .collect();
    Ok(OccupancyGrid {
        width: image.width,
        height: image.height,
        resolution: meta.resolution,
        origin: Point::new(meta.origin[0], meta.origin[1]),
        data,
    })
}

/// Reads a map: its YAML file at `path`, then the image it names (relative
/// to the YAML file's folder). Errors name the file, and the line where
/// there is one.
pub fn load(path: &Path) -> Result<OccupancyGrid, RosMapError> {
    load_as(path, MapConvention::MapServer)
}

/// Reads a map as [`load`] does, under `convention`.
pub fn load_as(path: &Path, convention: MapConvention) -> Result<OccupancyGrid, RosMapError> {
    let read = |p: &Path| {
        crate::files::read(p).map_err(|source| RosMapError::Io {
            path: p.to_path_buf(),
            source,
        })
    };
    let bytes = read(path)?;
    let label = path.display().to_string();
    let text = String::from_utf8(bytes)
        .map_err(|_| format_error(&label, None, "the YAML file is not UTF-8 text"))?;
    let meta = read_yaml_as(&text, &label, convention)?;
    let image_path = path.parent().unwrap_or(Path::new(".")).join(&meta.image);
    let bytes = read(&image_path)?;
    let image_label = image_path.display().to_string();
    match convention {
        MapConvention::MapServer => Ok(grid(&meta, &decode_image(&bytes, &image_label)?)),
        MapConvention::Grstapse if !pgm::is_pgm(&bytes) => Err(format_error(
            &image_label,
            None,
            "grstapse reads PGM images only (P2 or P5)",
        )),
        MapConvention::Grstapse => {
            grstapse_grid(&meta, &decode_image(&bytes, &image_label)?, &image_label)
        }
    }
}
