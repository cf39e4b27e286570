//! Synthetic indoor occupancy grids, like the maps a robot's SLAM saves:
//! rooms behind walls a few cells thick, doors, corridors, furniture, some
//! rooms never explored and unknown space beyond the outer walls; and
//! writing them as ROS `map_server` maps (a PGM image and its YAML file).
//!
//! ```
//! use itags::domain::indoor::{indoor, IndoorMap, FREE};
//! let params = IndoorMap { width: 200, height: 150, ..IndoorMap::small() };
//! let image = indoor(&params, 1);
//! assert_eq!(image.pixels.len(), 200 * 150);
//! assert!(image.pixels.contains(&FREE));
//! assert_eq!(image, indoor(&params, 1), "same seed, same map");
//! ```

use std::ops::RangeInclusive;
use std::path::{Path, PathBuf};

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

use crate::geometry::Point;

/// The grey value `map_saver` writes for a free cell.
pub const FREE: u8 = 254;
/// The grey value of an occupied cell.
pub const OCCUPIED: u8 = 0;
/// The grey value of an unknown cell.
pub const UNKNOWN: u8 = 205;

/// The shape of a synthetic indoor map, in cells.
#[derive(Clone, Debug, PartialEq)]
pub struct IndoorMap {
    /// Cells per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Unknown cells between the grid's edge and the outer walls.
    pub margin: usize,
    /// Wall thickness, drawn per wall.
    pub wall: RangeInclusive<usize>,
    /// Spaces are split into rooms until no side is longer than this.
    pub room: usize,
    /// Width of a door.
    pub door: usize,
    /// Width of a corridor; a space more than three rooms long is split by
    /// a corridor with doors every room or so.
    pub corridor: usize,
    /// Furniture per room, at most (boxes, tilted boxes, round tables), each
    /// kept `keep` cells from walls and other furniture.
    pub clutter: usize,
    /// Free cells kept around each piece of furniture.
    pub keep: usize,
    /// Rooms left unexplored (unknown), at most.
    pub unexplored: usize,
    /// Chance that a free cell along a wall becomes occupied (scan noise).
    pub bumps: f64,
}

impl Default for IndoorMap {
    /// The benchmark's map: 1000 x 1700 cells (30 m x 51 m at 0.03 m),
    /// walls 3 to 6 cells thick.
    fn default() -> IndoorMap {
        IndoorMap {
            width: 1000,
            height: 1700,
            margin: 40,
            wall: 3..=6,
            room: 220,
            door: 34,
            corridor: 70,
            clutter: 3,
            keep: 24,
            unexplored: 2,
            bumps: 0.004,
        }
    }
}

impl IndoorMap {
    /// A small map's proportions (0.05 m cells): a few rooms and a corridor.
    pub fn small() -> IndoorMap {
        IndoorMap {
            width: 200,
            height: 150,
            margin: 6,
            wall: 2..=3,
            room: 60,
            door: 14,
            corridor: 22,
            clutter: 1,
            keep: 10,
            unexplored: 1,
            bumps: 0.0,
        }
    }
}

/// An 8-bit greyscale image, rows from the top.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GreyImage {
    /// Pixels per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Row-major from the top-left pixel.
    pub pixels: Vec<u8>,
}

/// A rectangle of cells: columns `x0..x1`, image rows `y0..y1`.
#[derive(Clone, Copy, Debug)]
struct Cells {
    x0: usize,
    y0: usize,
    x1: usize,
    y1: usize,
}

struct Draw<'a> {
    p: &'a IndoorMap,
    image: GreyImage,
    rng: Pcg64Mcg,
    rooms: Vec<Cells>,
    /// Doors to carve once every wall stands.
    doors: Vec<Cells>,
}

impl Draw<'_> {
    fn fill(&mut self, r: Cells, v: u8) {
        let w = self.image.width;
        for y in r.y0..r.y1.min(self.image.height) {
            let row = &mut self.image.pixels[y * w..(y + 1) * w];
            row[r.x0.min(w)..r.x1.min(w)].fill(v);
        }
    }

    fn wall(&mut self) -> usize {
        self.rng.gen_range(self.p.wall.clone())
    }

    /// A door through a wall: across it from `a` to `b` (one coordinate
    /// range) at `along` on the other axis, reaching a door's width into
    /// both sides so that walls ending at it do not narrow it.
    fn door(&mut self, vertical_wall: bool, across: (usize, usize), span: (usize, usize)) {
        let d = self.p.door;
        if span.1 < span.0 + d + 2 {
            return;
        }
        let at = self.rng.gen_range(span.0 + 1..span.1 - d);
        let (a, b) = (across.0.saturating_sub(d / 2), across.1 + d / 2);
        self.doors.push(if vertical_wall {
            Cells {
                x0: a,
                x1: b,
                y0: at,
                y1: at + d,
            }
        } else {
            Cells {
                x0: at,
                x1: at + d,
                y0: a,
                y1: b,
            }
        });
    }

    /// Splits free space `r` into rooms (binary space partition), with a
    /// corridor across spaces much longer than a room.
    fn split(&mut self, r: Cells, depth: usize) {
        let (w, h) = (r.x1 - r.x0, r.y1 - r.y0);
        let room = self.p.room;
        if (w <= room && h <= room) || depth > 12 {
            self.rooms.push(r);
            return;
        }
        let vertical = w >= h; // the cut runs vertically (splits x)
        let (lo, hi) = if vertical { (r.x0, r.x1) } else { (r.y0, r.y1) };
        let (across_lo, across_hi) = if vertical { (r.y0, r.y1) } else { (r.x0, r.x1) };
        let long = hi - lo;
        let corridor = long > 3 * room;
        let (t1, t2) = (self.wall(), self.wall());
        let gap = if corridor {
            self.p.corridor + t1 + t2
        } else {
            t1
        };
        let third = long / 3;
        let at = self.rng.gen_range(lo + third..hi - third - gap);
        let part = |a: usize, b: usize| {
            if vertical {
                Cells { x0: a, x1: b, ..r }
            } else {
                Cells { y0: a, y1: b, ..r }
            }
        };
        if corridor {
            let c = self.p.corridor;
            self.fill(part(at + t1, at + t1 + c), FREE);
            for (wall_lo, wall_hi) in [(at, at + t1), (at + t1 + c, at + gap)] {
                // A door every room or so along each corridor wall.
                let doors = ((across_hi - across_lo) / room).max(1);
                let step = (across_hi - across_lo) / doors;
                for k in 0..doors {
                    let s = across_lo + k * step;
                    self.door(vertical, (wall_lo, wall_hi), (s, s + step));
                }
            }
        } else {
            self.door(vertical, (at, at + t1), (across_lo, across_hi));
        }
        self.split(part(lo, at), depth + 1);
        self.split(part(at + gap, hi), depth + 1);
    }

    /// Whether every cell of `r`, grown by `keep`, is free.
    fn clear(&self, r: Cells, keep: usize) -> bool {
        let w = self.image.width;
        let (x0, y0) = (r.x0.saturating_sub(keep), r.y0.saturating_sub(keep));
        let (x1, y1) = ((r.x1 + keep).min(w), (r.y1 + keep).min(self.image.height));
        (y0..y1).all(|y| {
            self.image.pixels[y * w + x0..y * w + x1]
                .iter()
                .all(|&v| v == FREE)
        })
    }

    /// Furniture in `room`: boxes, tilted boxes and round tables.
    fn furnish(&mut self, room: Cells) {
        let keep = self.p.keep;
        for _ in 0..self.p.clutter {
            let size = self.rng.gen_range(6..=(self.p.room / 6).max(7));
            let (w, h) = (size, self.rng.gen_range(size / 2..=size));
            let (rw, rh) = (room.x1 - room.x0, room.y1 - room.y0);
            if rw < w + 2 * keep + 2 || rh < w + 2 * keep + 2 {
                continue;
            }
            let x0 = room.x0 + keep + self.rng.gen_range(0..rw - w - 2 * keep);
            let y0 = room.y0 + keep + self.rng.gen_range(0..rh - w - 2 * keep);
            let spot = Cells {
                x0,
                y0,
                x1: x0 + w,
                y1: y0 + w,
            };
            if !self.clear(spot, keep) {
                continue;
            }
            let kind = self.rng.gen_range(0..3);
            let angle: f64 = self.rng.gen_range(0.2..1.3);
            let (cx, cy) = (x0 as f64 + w as f64 / 2.0, y0 as f64 + w as f64 / 2.0);
            let width = self.image.width;
            for y in y0..y0 + w {
                for x in x0..x0 + w {
                    let (dx, dy) = (x as f64 + 0.5 - cx, y as f64 + 0.5 - cy);
                    let inside = match kind {
                        0 => y < y0 + h,
                        1 => {
                            let (u, v) = (
                                dx * angle.cos() + dy * angle.sin(),
                                -dx * angle.sin() + dy * angle.cos(),
                            );
                            u.abs() <= w as f64 / 2.0 && v.abs() <= h as f64 / 4.0
                        }
                        _ => dx.hypot(dy) <= w as f64 / 2.0,
                    };
                    if inside {
                        self.image.pixels[y * width + x] = OCCUPIED;
                    }
                }
            }
        }
    }

    /// Scan noise: free cells beside an occupied one turn occupied now and
    /// then.
    fn bumps(&mut self) {
        let (w, h) = (self.image.width, self.image.height);
        let before = self.image.pixels.clone();
        for y in 1..h - 1 {
            for x in 1..w - 1 {
                let i = y * w + x;
                let beside = [i - 1, i + 1, i - w, i + w]
                    .iter()
                    .any(|&j| before[j] == OCCUPIED);
                if before[i] == FREE && beside && self.rng.gen_bool(self.p.bumps) {
                    self.image.pixels[i] = OCCUPIED;
                }
            }
        }
    }
}

/// Draws an indoor map: the building inside the margin, outer walls,
/// rooms split off by walls with doors, corridors, furniture, unexplored
/// rooms, scan noise. Rooms connect through doors a door's width wide,
/// except where an unexplored room was the only way through.
pub fn indoor(params: &IndoorMap, seed: u64) -> GreyImage {
    let (w, h, m) = (params.width, params.height, params.margin);
    let mut d = Draw {
        p: params,
        image: GreyImage {
            width: w,
            height: h,
            pixels: vec![UNKNOWN; w * h],
        },
        rng: Pcg64Mcg::seed_from_u64(seed),
        rooms: Vec::new(),
        doors: Vec::new(),
    };
    let building = Cells {
        x0: m,
        y0: m,
        x1: w - m,
        y1: h - m,
    };
    d.fill(building, OCCUPIED);
    let t = d.wall();
    let inside = Cells {
        x0: m + t,
        y0: m + t,
        x1: w - m - t,
        y1: h - m - t,
    };
    d.fill(inside, OCCUPIED);
    // Rooms first (walls are what is left), then the doors through them.
    d.split(inside, 0);
    let rooms = std::mem::take(&mut d.rooms);
    for &r in &rooms {
        d.fill(r, FREE);
    }
    let doors = std::mem::take(&mut d.doors);
    for r in doors {
        let clipped = Cells {
            x0: r.x0.max(inside.x0),
            y0: r.y0.max(inside.y0),
            x1: r.x1.min(inside.x1),
            y1: r.y1.min(inside.y1),
        };
        d.fill(clipped, FREE);
    }
    let unexplored = params.unexplored.min(rooms.len());
    for k in 0..unexplored {
        let r = rooms[(k * 7919 + seed as usize) % rooms.len()];
        d.fill(r, UNKNOWN);
    }
    for r in rooms {
        d.furnish(r);
    }
    if params.bumps > 0.0 {
        d.bumps();
    }
    d.image
}

/// The image as a binary PGM (`P5`), as `map_saver` writes it.
pub fn pgm_bytes(image: &GreyImage) -> Vec<u8> {
    let mut out = format!("P5\n{} {}\n255\n", image.width, image.height).into_bytes();
    out.extend_from_slice(&image.pixels);
    out
}

/// The YAML file of a map whose image is `image_file`, as `map_saver`
/// writes it (trinary thresholds 0.65 and 0.196).
pub fn yaml_text(image_file: &str, resolution: f64, origin: Point) -> String {
    format!(
        "image: {image_file}\nresolution: {resolution:.6}\norigin: [{:.6}, {:.6}, 0.000000]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
        origin.x, origin.y
    )
}

/// Writes `<name>.pgm` and `<name>.yaml` in `dir`; returns the YAML's path.
pub fn write_ros_map(
    dir: &Path,
    name: &str,
    image: &GreyImage,
    resolution: f64,
    origin: Point,
) -> std::io::Result<PathBuf> {
    let pgm = format!("{name}.pgm");
    std::fs::write(dir.join(&pgm), pgm_bytes(image))?;
    let yaml = dir.join(format!("{name}.yaml"));
    std::fs::write(&yaml, yaml_text(&pgm, resolution, origin))?;
    Ok(yaml)
}
