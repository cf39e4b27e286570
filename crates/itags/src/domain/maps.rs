//! Generated maps: buildings scattered in an open square ([`blocks`]), like
//! the maps of the ITAGS paper, and a street grid ([`city`]).
//!
//! Both generators are deterministic (the same parameters and seed give the
//! same map) and return a [`MapObject`] (bounds and obstacles, no regions),
//! so that generated problem files can embed them as they are. Every
//! polygon is a simple ring, and buildings keep a set distance from each
//! other and from the bounds, so that corridors stay open: a ground robot
//! whose diameter is below that distance can reach every free point.
//! [`free_points`] samples points where a robot of a given radius can stand,
//! for tests, benchmarks and problem generators.
//!
//! Coordinates are rounded to 1/100 so that files read well; the distances
//! are checked after rounding.
//!
//! ```
//! use itags::domain::maps::{city, free_points, CityMap};
//! let map = city(&CityMap::default(), 1);
//! assert!(map.obstacles.len() >= 300);
//! let starts = free_points(&map, "ground", 1.0, 10, 2);
//! assert_eq!(starts.len(), 10);
//! ```

use rand::seq::index::sample;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

use crate::geometry::{
    Point, Rect, check_ring, ring_boundary_distance, ring_contains, ring_contains_or_touches,
    ring_edges, segment_segment_distance,
};
use crate::problem::file::{BoundsSpec, MapObject, ObstacleSpec};

/// Parameters of [`blocks`]: polygon buildings scattered in a square.
#[derive(Clone, Debug, PartialEq)]
pub struct BlocksMap {
    /// Side of the square map `[0, size]^2`.
    pub size: f64,
    /// How many buildings to place (fewer when they do not fit).
    pub buildings: usize,
    /// Radius of the circle around a building, drawn in
    /// `[min_radius, max_radius]`.
    pub min_radius: f64,
    /// Largest radius of the circle around a building, in map units (at
    /// least 0.5 is used; a `min_radius` above it is lowered to it).
    /// Default 60.
    pub max_radius: f64,
    /// Least distance between two buildings, and between a building and the
    /// bounds.
    pub gap: f64,
    /// Share of the buildings that also block `air` (towers, no-fly zones).
    pub tall_share: f64,
}

impl Default for BlocksMap {
    fn default() -> Self {
        BlocksMap {
            size: 1000.0,
            buildings: 60,
            min_radius: 20.0,
            max_radius: 60.0,
            gap: 10.0,
            tall_share: 0.1,
        }
    }
}

/// Parameters of [`city`]: a street grid with buildings in every block.
#[derive(Clone, Debug, PartialEq)]
pub struct CityMap {
    /// Side of the square map `[0, size]^2`.
    pub size: f64,
    /// Blocks per side; streets run between blocks and along the bounds.
    pub blocks: usize,
    /// Width of the streets, and of the alleys between the buildings of a
    /// block: the least distance between two buildings.
    pub street: f64,
}

impl Default for CityMap {
    fn default() -> Self {
        CityMap {
            size: 1000.0,
            blocks: 10,
            street: 20.0,
        }
    }
}

/// Tries per building before [`blocks`] gives up on placing more.
const TRIES_PER_BUILDING: usize = 500;

/// Buildings of a city block are never thinner than this.
const MIN_SIDE: f64 = 6.0;

/// Random polygon buildings in an open square, at least `params.gap` apart
/// and from the bounds. Buildings are convex polygons of 5 to 8 vertices
/// (points on a stretched, rotated circle) or rotated rectangles; a sample
/// too close to another building or the bounds is drawn again. Every
/// building blocks `ground`; `round(tall_share * count)` of them block `air`
/// too. When the square is too crowded, fewer buildings than asked are
/// placed.
///
/// ```
/// use itags::domain::maps::{blocks, BlocksMap};
/// let map = blocks(&BlocksMap::default(), 7);
/// assert_eq!(map.obstacles.len(), 60);
/// assert_eq!(map, blocks(&BlocksMap::default(), 7), "same seed, same map");
/// let tall = map.obstacles.iter().filter(|o| o.blocks.iter().any(|s| s == "air"));
/// assert_eq!(tall.count(), 6);
/// ```
pub fn blocks(params: &BlocksMap, seed: u64) -> MapObject {
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let (size, gap) = (params.size, params.gap.max(0.0));
    let (r_lo, r_hi) = (
        params.min_radius.max(0.5).min(params.max_radius.max(0.5)),
        params.max_radius.max(0.5),
    );
    // Placed buildings with their centre and circle radius, to skip far
    // pairs quickly.
    let mut placed: Vec<(Vec<Point>, Point, f64)> = Vec::new();
    let mut tries = 0;
    while placed.len() < params.buildings && tries < params.buildings * TRIES_PER_BUILDING {
        tries += 1;
        let r = if r_hi > r_lo {
            rng.gen_range(r_lo..=r_hi)
        } else {
            r_lo
        };
        let (lo, hi) = (gap + r, size - gap - r);
        if lo >= hi {
            continue;
        }
        let centre = Point::new(rng.gen_range(lo..hi), rng.gen_range(lo..hi));
        let ring = building_shape(&mut rng, centre, r);
        let inside = ring
            .iter()
            .all(|p| p.x >= gap && p.x <= size - gap && p.y >= gap && p.y <= size - gap);
        if !inside || check_ring(&ring).is_err() {
            continue;
        }
        // The rounded ring may stick out of its circle by a rounding step.
        let reach = r + 0.01;
        let clear = placed.iter().all(|(other, c, rc)| {
            centre.distance(*c) >= reach + rc + gap || rings_distance(&ring, other) >= gap
        });
        if clear {
            placed.push((ring, centre, reach));
        }
    }
    let n = placed.len();
    let tall_count = ((params.tall_share.clamp(0.0, 1.0) * n as f64).round() as usize).min(n);
    let mut tall = vec![false; n];
    for i in sample(&mut rng, n, tall_count) {
        tall[i] = true;
    }
    let obstacles = placed
        .into_iter()
        .zip(tall)
        .enumerate()
        .map(|(i, ((polygon, _, _), tall))| ObstacleSpec {
            name: Some(format!("building-{i}")),
            polygon,
            blocks: if tall {
                vec!["ground".to_string(), "air".to_string()]
            } else {
                vec!["ground".to_string()]
            },
        })
        .collect();
    square_map(size, obstacles)
}

/// A convex polygon (5-8 points on a stretched circle) or a rectangle, all
/// within `r` of `centre`, rotated at random, rounded to 1/100.
fn building_shape(rng: &mut Pcg64Mcg, centre: Point, r: f64) -> Vec<Point> {
    let rotation = rng.gen_range(0.0..std::f64::consts::TAU);
    let local: Vec<(f64, f64)> = if rng.gen_bool(0.3) {
        // Half diagonal r; the angle of the diagonal sets the aspect.
        let phi: f64 = rng.gen_range(0.35..1.2);
        let (hw, hh) = (r * phi.cos(), r * phi.sin());
        vec![(-hw, -hh), (hw, -hh), (hw, hh), (-hw, hh)]
    } else {
        // Points on a circle, in angular order, are in convex position; a
        // stretch along one axis keeps them so.
        let k = rng.gen_range(5..=8);
        let step = std::f64::consts::TAU / k as f64;
        let aspect = rng.gen_range(0.6..=1.0);
        (0..k)
            .map(|i| {
                let a = i as f64 * step + rng.gen_range(-0.35..0.35) * step;
                (r * a.cos(), r * aspect * a.sin())
            })
            .collect()
    };
    let (sin, cos) = rotation.sin_cos();
    local
        .into_iter()
        .map(|(x, y)| {
            Point::new(
                round(centre.x + x * cos - y * sin),
                round(centre.y + x * sin + y * cos),
            )
        })
        .collect()
}

/// A street grid: `params.blocks` x `params.blocks` blocks between streets
/// of width `params.street` (streets also run along the bounds). Each block
/// is cut into 2 to 5 lots by alleys as wide as the streets (fewer when the
/// block is too small), and each lot holds one building: a rectangle set
/// back from the lot's edges by a random amount, or an L-shaped polygon.
/// Every building blocks `ground`; any two are at least `params.street`
/// apart, and at least that far from the bounds.
///
/// With the defaults (1 km square, 10 x 10 blocks, 20 m streets) there are
/// at least 300 buildings: blocks get more lots until the average is 3.
///
/// ```
/// use itags::domain::maps::{city, CityMap};
/// let map = city(&CityMap::default(), 3);
/// assert!(map.obstacles.len() >= 300);
/// assert_eq!(map.obstacles[0].name.as_deref(), Some("building-0"));
/// assert!(map.obstacles.iter().all(|o| o.blocks == ["ground"]));
/// ```
pub fn city(params: &CityMap, seed: u64) -> MapObject {
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let (size, street, n) = (params.size, params.street.max(0.0), params.blocks);
    let mut obstacles = Vec::new();
    if n > 0 {
        let pitch = (size - street) / n as f64;
        let side = pitch - street;
        let blocks: Vec<Rect> = (0..n * n)
            .map(|k| {
                let (i, j) = ((k / n) as f64, (k % n) as f64);
                let min = Point::new(street + i * pitch, street + j * pitch);
                Rect {
                    min,
                    max: Point::new(min.x + side, min.y + side),
                }
            })
            .collect();
        // Lots per block: 2-5 at random, then more where the average is
        // below 3, so that a city always has at least 3 per block.
        let mut lots: Vec<usize> = blocks.iter().map(|_| rng.gen_range(2..=5)).collect();
        let mut cells: Vec<Vec<Rect>> = blocks
            .iter()
            .zip(&lots)
            .map(|(b, &k)| split_block(&mut rng, *b, k, street))
            .collect();
        let mut total: usize = cells.iter().map(Vec::len).sum();
        let mut order: Vec<usize> = (0..blocks.len()).collect();
        while total < 3 * blocks.len() {
            let mut grew = false;
            rand::seq::SliceRandom::shuffle(order.as_mut_slice(), &mut rng);
            for &b in &order {
                if total >= 3 * blocks.len() {
                    break;
                }
                if lots[b] >= 5 || cells[b].len() < lots[b] {
                    continue; // full, or cannot be cut further
                }
                lots[b] += 1;
                let more = split_block(&mut rng, blocks[b], lots[b], street);
                if more.len() > cells[b].len() {
                    total += more.len() - cells[b].len();
                    cells[b] = more;
                    grew = true;
                }
            }
            if !grew {
                break;
            }
        }
        for lot in cells.into_iter().flatten() {
            if let Some(polygon) = lot_building(&mut rng, lot) {
                obstacles.push(ObstacleSpec {
                    name: Some(format!("building-{}", obstacles.len())),
                    polygon,
                    blocks: vec!["ground".to_string()],
                });
            }
        }
    }
    square_map(size, obstacles)
}

/// Cuts a block into up to `k` lots: the largest lot is cut across its
/// longer side, leaving an alley of width `alley`, while both parts stay at
/// least [`MIN_SIDE`] long.
fn split_block(rng: &mut Pcg64Mcg, block: Rect, k: usize, alley: f64) -> Vec<Rect> {
    if block.width() < MIN_SIDE || block.height() < MIN_SIDE {
        return Vec::new();
    }
    let mut cells = vec![block];
    while cells.len() < k {
        let (idx, c) = cells
            .iter()
            .copied()
            .enumerate()
            .max_by(|a, b| {
                let area = |r: &Rect| r.width() * r.height();
                area(&a.1).total_cmp(&area(&b.1)).then(b.0.cmp(&a.0))
            })
            .expect("cells is not empty");
        let along_x = c.width() >= c.height();
        let len = if along_x { c.width() } else { c.height() };
        let free = len - alley;
        if free < 2.0 * MIN_SIDE {
            break;
        }
        let lo = 0.35f64.max(MIN_SIDE / free);
        let hi = 0.65f64.min(1.0 - MIN_SIDE / free);
        let t = if hi > lo { rng.gen_range(lo..hi) } else { 0.5 };
        let first = free * t;
        let (a, b) = if along_x {
            let cut = c.min.x + first;
            (
                Rect {
                    min: c.min,
                    max: Point::new(cut, c.max.y),
                },
                Rect {
                    min: Point::new(cut + alley, c.min.y),
                    max: c.max,
                },
            )
        } else {
            let cut = c.min.y + first;
            (
                Rect {
                    min: c.min,
                    max: Point::new(c.max.x, cut),
                },
                Rect {
                    min: Point::new(c.min.x, cut + alley),
                    max: c.max,
                },
            )
        };
        cells[idx] = a;
        cells.push(b);
    }
    cells
}

/// The building of one lot: the lot set back on each side by up to 15% of
/// its shorter side (rounded inwards to 1/100), and in three cases out of
/// ten an L shape (one corner cut away). None for a lot too small.
fn lot_building(rng: &mut Pcg64Mcg, lot: Rect) -> Option<Vec<Point>> {
    let most = 0.15 * lot.width().min(lot.height());
    let mut setback = || rng.gen_range(0.0..=most);
    let (x0, y0) = (
        round_up(lot.min.x + setback()),
        round_up(lot.min.y + setback()),
    );
    let (x1, y1) = (
        round_down(lot.max.x - setback()),
        round_down(lot.max.y - setback()),
    );
    let (w, h) = (x1 - x0, y1 - y0);
    if w < 1.0 || h < 1.0 {
        return None;
    }
    // Counter-clockwise from the lower left.
    let corners = [
        Point::new(x0, y0),
        Point::new(x1, y0),
        Point::new(x1, y1),
        Point::new(x0, y1),
    ];
    if w < 12.0 || h < 12.0 || !rng.gen_bool(0.3) {
        return Some(corners.to_vec());
    }
    // Cut away corner k: it becomes three points, on the edge coming in, the
    // inner corner, and on the edge going out.
    let k = rng.gen_range(0..4);
    let (cw, ch) = (
        round(w * rng.gen_range(0.3..0.6)),
        round(h * rng.gen_range(0.3..0.6)),
    );
    let c = corners[k];
    let inner = Point::new(
        if c.x == x1 { x1 - cw } else { x0 + cw },
        if c.y == y1 { y1 - ch } else { y0 + ch },
    );
    let on_edge = |other: Point| {
        if other.x == c.x {
            Point::new(c.x, inner.y)
        } else {
            Point::new(inner.x, c.y)
        }
    };
    let mut ring = Vec::with_capacity(6);
    for (i, &p) in corners.iter().enumerate() {
        if i == k {
            ring.push(on_edge(corners[(k + 3) % 4]));
            ring.push(inner);
            ring.push(on_edge(corners[(k + 1) % 4]));
        } else {
            ring.push(p);
        }
    }
    Some(ring)
}

fn square_map(size: f64, obstacles: Vec<ObstacleSpec>) -> MapObject {
    MapObject {
        bounds: Some(BoundsSpec {
            min: Point::new(0.0, 0.0),
            max: Point::new(size, size),
        }),
        obstacles,
        ..MapObject::default()
    }
}

/// Distance between two simple rings (0 when they overlap or one holds the
/// other).
fn rings_distance(a: &[Point], b: &[Point]) -> f64 {
    if a.iter().any(|&p| ring_contains_or_touches(b, p))
        || b.iter().any(|&p| ring_contains_or_touches(a, p))
    {
        return 0.0;
    }
    ring_edges(a)
        .flat_map(|(p, q)| ring_edges(b).map(move |(r, s)| segment_segment_distance(p, q, r, s)))
        .fold(f64::INFINITY, f64::min)
}

/// The map's bounds as a rectangle (None when it has none).
///
/// ```
/// use itags::domain::maps::{city, map_bounds, CityMap};
/// let b = map_bounds(&city(&CityMap::default(), 0)).unwrap();
/// assert_eq!((b.width(), b.height()), (1000.0, 1000.0));
/// ```
pub fn map_bounds(map: &MapObject) -> Option<Rect> {
    map.bounds.as_ref().map(|b| Rect {
        min: b.min,
        max: b.max,
    })
}

/// The polygons of the obstacles that block `space`, ready for
/// [`crate::motion::FreeSpace::new`].
///
/// ```
/// use itags::domain::maps::{blocks, blocking_polygons, BlocksMap};
/// let map = blocks(&BlocksMap::default(), 0);
/// assert_eq!(blocking_polygons(&map, "ground").len(), 60);
/// assert_eq!(blocking_polygons(&map, "air").len(), 6);
/// ```
pub fn blocking_polygons(map: &MapObject, space: &str) -> Vec<Vec<Point>> {
    map.obstacles
        .iter()
        .filter(|o| o.blocks.iter().any(|s| s == space))
        .map(|o| o.polygon.clone())
        .collect()
}

/// `n` points (rounded to 1/100) where a robot of `radius` moving in `space`
/// can stand with room to spare: each is at least `radius + 1` from every
/// obstacle that blocks `space` and from the bounds (or, for a map without
/// bounds, inside the box around its obstacles). Rejection sampling,
/// deterministic in `seed`; fewer than `n` points when free space is too
/// scarce to find them in `1000 n + 1000` draws.
///
/// ```
/// use itags::domain::maps::{blocks, free_points, BlocksMap};
/// use itags::geometry::{ring_boundary_distance, ring_contains};
/// let map = blocks(&BlocksMap::default(), 4);
/// let points = free_points(&map, "ground", 2.0, 50, 9);
/// assert_eq!(points.len(), 50);
/// for p in &points {
///     for o in &map.obstacles {
///         assert!(!ring_contains(&o.polygon, *p));
///         assert!(ring_boundary_distance(&o.polygon, *p) >= 3.0);
///     }
/// }
/// assert_eq!(points, free_points(&map, "ground", 2.0, 50, 9));
/// ```
pub fn free_points(map: &MapObject, space: &str, radius: f64, n: usize, seed: u64) -> Vec<Point> {
    let clearance = radius.max(0.0) + 1.0;
    let polygons: Vec<(Vec<Point>, Rect)> = blocking_polygons(map, space)
        .into_iter()
        .filter_map(|ring| {
            let r = Rect::around(ring.iter().copied())?;
            Some((ring, r.expanded(clearance)))
        })
        .collect();
    let area = map_bounds(map)
        .or_else(|| {
            Rect::around(map.obstacles.iter().flat_map(|o| o.polygon.iter().copied()))
                .map(|r| r.expanded(clearance))
        })
        .unwrap_or(Rect {
            min: Point::new(0.0, 0.0),
            max: Point::new(1.0, 1.0),
        });
    let (lo, hi) = (
        Point::new(area.min.x + clearance, area.min.y + clearance),
        Point::new(area.max.x - clearance, area.max.y - clearance),
    );
    sample_points(lo, hi, n, seed, |p| {
        let inside = p.x - clearance >= area.min.x
            && p.x + clearance <= area.max.x
            && p.y - clearance >= area.min.y
            && p.y + clearance <= area.max.y;
        inside
            && polygons.iter().all(|(ring, near)| {
                !within(near, p)
                    || (!ring_contains(ring, p) && ring_boundary_distance(ring, p) >= clearance)
            })
    })
}

/// Up to `n` points (rounded to 1/100) drawn uniformly from `[lo, hi)`
/// that `accept` takes, in at most `1000 n + 1000` draws; deterministic in
/// `seed`. Empty when the box is.
pub(super) fn sample_points(
    lo: Point,
    hi: Point,
    n: usize,
    seed: u64,
    accept: impl Fn(Point) -> bool,
) -> Vec<Point> {
    let mut out = Vec::with_capacity(n);
    if lo.x >= hi.x || lo.y >= hi.y {
        return out;
    }
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let mut draws = 0;
    while out.len() < n && draws < 1000 * n + 1000 {
        draws += 1;
        let p = Point::new(
            round(rng.gen_range(lo.x..hi.x)),
            round(rng.gen_range(lo.y..hi.y)),
        );
        if accept(p) {
            out.push(p);
        }
    }
    out
}

/// Whether `p` is in the closed rectangle.
pub(super) fn within(r: &Rect, p: Point) -> bool {
    p.x >= r.min.x && p.x <= r.max.x && p.y >= r.min.y && p.y <= r.max.y
}

/// Rounds to 1/100, so that generated files read well.
pub(super) fn round(v: f64) -> f64 {
    (v * 100.0).round() / 100.0
}

/// Rounds up to 1/100 (never below `v`).
fn round_up(v: f64) -> f64 {
    let r = (v * 100.0).ceil() / 100.0;
    if r < v { r + 0.01 } else { r }
}

/// Rounds down to 1/100 (never above `v`).
fn round_down(v: f64) -> f64 {
    let r = (v * 100.0).floor() / 100.0;
    if r > v { r - 0.01 } else { r }
}
