//! Plane geometry shared by validation, motion planning and verification.
//!
//! Plain functions on [`Point`] and slices of points; polygons are simple
//! rings in either orientation, not closed (the last point is not repeated).

use serde::{Deserialize, Serialize};

/// Lengths closer than this are treated as equal (map units).
pub const LENGTH_EPS: f64 = 1e-9;

/// How far beside the middle of a *piece* of a point robot's segment (a
/// stretch between the places it touches walls) the two probes lie that
/// tell whether blocked space lies on both sides of it, a seam such as two
/// touching obstacles or an obstacle touching the bounds. The motion layer
/// and the verifier both use it, so that they agree on which seams are
/// closed.
///
/// A thousandth of the piece, at least `10 * LENGTH_EPS` so that a probe is
/// beyond the tolerance of the point tests (a probe within `LENGTH_EPS` of
/// an obstacle's edge is not inside it), and at most 1e-7; but never more
/// than an eighth of the piece, so that the probes stay beside it: a longer
/// probe off a short piece reaches past its ends, and at a corner of the
/// bounds it would find blocked space on both sides of a piece that leaves
/// the corner into the open. (So a seam shorter than `8 * LENGTH_EPS` is
/// below the resolution and may pass as free.)
pub fn seam_probe(piece: f64) -> f64 {
    (piece * 1e-3)
        .clamp(10.0 * LENGTH_EPS, 1e-7)
        .min(piece / 8.0)
}

/// A point of the plane, in map units (metres). Files write it as `[x, y]`.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(from = "[f64; 2]", into = "[f64; 2]")]
pub struct Point {
    /// Abscissa, in map units; grows to the right in pictures.
    pub x: f64,
    /// Ordinate, in map units; grows upwards in pictures.
    pub y: f64,
}

impl Point {
    /// The point `[x, y]`; usable in constants.
    pub const fn new(x: f64, y: f64) -> Point {
        Point { x, y }
    }

    /// Whether neither coordinate is NaN or infinite, as the format requires
    /// of every number.
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }

    /// Euclidean distance to `other`, in map units.
    pub fn distance(self, other: Point) -> f64 {
        (self.x - other.x).hypot(self.y - other.y)
    }

    /// The vector from `other` to `self`, as a point.
    pub fn minus(self, other: Point) -> Point {
        Point::new(self.x - other.x, self.y - other.y)
    }

    /// Dot product, treating both points as vectors from the origin.
    pub fn dot(self, other: Point) -> f64 {
        self.x * other.x + self.y * other.y
    }
}

impl From<[f64; 2]> for Point {
    fn from([x, y]: [f64; 2]) -> Point {
        Point { x, y }
    }
}

impl From<Point> for [f64; 2] {
    fn from(p: Point) -> [f64; 2] {
        [p.x, p.y]
    }
}

/// `v` as people write it: plain when moderate (`0.5`, `1200`), else in
/// exponent form (`1e308`, `5e-324`), never hundreds of digits.
pub fn num(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-4..1e7).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

impl std::fmt::Display for Point {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "({}, {})", num(self.x), num(self.y))
    }
}

/// An axis-aligned rectangle, in map units: map bounds, bounding boxes,
/// what a picture shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    /// The corner with the smallest x and y.
    pub min: Point,
    /// The corner with the largest x and y (>= `min` in both for a
    /// non-empty rectangle).
    pub max: Point,
}

impl Rect {
    /// The rectangle grown by `d` on every side.
    pub fn expanded(&self, d: f64) -> Rect {
        Rect {
            min: Point::new(self.min.x - d, self.min.y - d),
            max: Point::new(self.max.x + d, self.max.y + d),
        }
    }

    /// The smallest rectangle holding every point (None when there is none).
    pub fn around(points: impl IntoIterator<Item = Point>) -> Option<Rect> {
        let mut it = points.into_iter();
        let first = it.next()?;
        Some(it.fold(
            Rect {
                min: first,
                max: first,
            },
            |r, p| Rect {
                min: Point::new(r.min.x.min(p.x), r.min.y.min(p.y)),
                max: Point::new(r.max.x.max(p.x), r.max.y.max(p.y)),
            },
        ))
    }

    /// Whether the disc of radius `r` around `p` lies inside the rectangle.
    pub fn contains_disc(&self, p: Point, r: f64) -> bool {
        p.x - r >= self.min.x - LENGTH_EPS
            && p.x + r <= self.max.x + LENGTH_EPS
            && p.y - r >= self.min.y - LENGTH_EPS
            && p.y + r <= self.max.y + LENGTH_EPS
    }

    /// Extent along x, in map units.
    pub fn width(&self) -> f64 {
        self.max.x - self.min.x
    }

    /// Extent along y, in map units.
    pub fn height(&self) -> f64 {
        self.max.y - self.min.y
    }
}

/// Twice the signed area of triangle (a, b, c): positive when counter-clockwise.
pub fn orient(a: Point, b: Point, c: Point) -> f64 {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

/// Signed area of a ring (positive when counter-clockwise).
pub fn signed_area(ring: &[Point]) -> f64 {
    let n = ring.len();
    (0..n)
        .map(|i| {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            a.x * b.y - b.x * a.y
        })
        .sum::<f64>()
        / 2.0
}

/// Distance from `p` to the segment a-b.
pub fn point_segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let ab = b.minus(a);
    let len2 = ab.dot(ab);
    if len2 == 0.0 {
        return p.distance(a);
    }
    let t = (p.minus(a).dot(ab) / len2).clamp(0.0, 1.0);
    p.distance(Point::new(a.x + t * ab.x, a.y + t * ab.y))
}

/// Edges of a ring as point pairs, the closing edge last.
pub fn ring_edges(ring: &[Point]) -> impl Iterator<Item = (Point, Point)> + '_ {
    (0..ring.len()).map(move |i| (ring[i], ring[(i + 1) % ring.len()]))
}

/// Whether `p` lies strictly inside the ring (points on the boundary are not).
///
/// ```
/// use itags::geometry::{Point, ring_contains};
/// let square = [Point::new(0.0, 0.0), Point::new(2.0, 0.0), Point::new(2.0, 2.0), Point::new(0.0, 2.0)];
/// assert!(ring_contains(&square, Point::new(1.0, 1.0)));
/// assert!(!ring_contains(&square, Point::new(2.0, 1.0)));
/// assert!(!ring_contains(&square, Point::new(3.0, 1.0)));
/// ```
pub fn ring_contains(ring: &[Point], p: Point) -> bool {
    if ring_boundary_distance(ring, p) <= LENGTH_EPS {
        return false;
    }
    let mut inside = false;
    for (a, b) in ring_edges(ring) {
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if x > p.x {
                inside = !inside;
            }
        }
    }
    inside
}

/// Distance from `p` to the boundary of the ring.
pub fn ring_boundary_distance(ring: &[Point], p: Point) -> f64 {
    ring_edges(ring)
        .map(|(a, b)| point_segment_distance(p, a, b))
        .fold(f64::INFINITY, f64::min)
}

/// Whether the disc of radius `r` around `p` overlaps the interior of the ring.
/// A disc that only touches the boundary does not.
pub fn disc_hits_ring(ring: &[Point], p: Point, r: f64) -> bool {
    ring_contains(ring, p) || ring_boundary_distance(ring, p) < r - LENGTH_EPS
}

fn on_segment(a: Point, b: Point, p: Point) -> bool {
    p.x >= a.x.min(b.x) - LENGTH_EPS
        && p.x <= a.x.max(b.x) + LENGTH_EPS
        && p.y >= a.y.min(b.y) - LENGTH_EPS
        && p.y <= a.y.max(b.y) + LENGTH_EPS
}

/// Whether the closed segments a-b and c-d have a point in common.
pub fn segments_intersect(a: Point, b: Point, c: Point, d: Point) -> bool {
    let (d1, d2) = (orient(c, d, a), orient(c, d, b));
    let (d3, d4) = (orient(a, b, c), orient(a, b, d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && on_segment(c, d, a))
        || (d2 == 0.0 && on_segment(c, d, b))
        || (d3 == 0.0 && on_segment(a, b, c))
        || (d4 == 0.0 && on_segment(a, b, d))
}

/// What makes a ring unusable as a polygon.
#[derive(Clone, Debug, PartialEq)]
pub enum RingDefect {
    /// The ring has this many points, fewer than the 3 a polygon needs.
    TooFewPoints(usize),
    /// The point at this index (from 0) has a NaN or infinite coordinate.
    NotFinite(usize),
    /// The same point appears twice (a closed ring, which repeats its first
    /// point at the end, is reported this way).
    RepeatedPoint {
        /// Index of the first occurrence, from 0.
        first: usize,
        /// Index of the repeat, greater than `first`.
        second: usize,
    },
    /// Edges `first` and `second` (edge i runs from point i to point i + 1)
    /// cross or overlap.
    SelfIntersection {
        /// The lower-numbered edge.
        first: usize,
        /// The higher-numbered edge.
        second: usize,
    },
    /// All points lie on one line.
    ZeroArea,
    /// The enclosed area (square map units) is not zero but at most
    /// [`LENGTH_EPS`]: too small, or too thin, to work with.
    TooSmall {
        /// The area enclosed.
        area: f64,
    },
}

/// Checks that a ring is a simple polygon: at least 3 finite, distinct points,
/// no two non-adjacent edges touching, adjacent edges meeting only at their
/// shared point, not all on one line, non-zero area. Returns the first
/// defect found.
///
/// O(n^2) in the number of points; fine for hand-written and generated maps.
pub fn check_ring(ring: &[Point]) -> Result<(), RingDefect> {
    let n = ring.len();
    if n < 3 {
        return Err(RingDefect::TooFewPoints(n));
    }
    if let Some(i) = ring.iter().position(|p| !p.is_finite()) {
        return Err(RingDefect::NotFinite(i));
    }
    for i in 0..n {
        for j in i + 1..n {
            if ring[i] == ring[j] {
                return Err(RingDefect::RepeatedPoint {
                    first: i,
                    second: j,
                });
            }
        }
    }
    if ring.iter().all(|&p| orient(ring[0], ring[1], p) == 0.0) {
        return Err(RingDefect::ZeroArea);
    }
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        for j in i + 1..n {
            let (c, d) = (ring[j], ring[(j + 1) % n]);
            let adjacent_after = j == i + 1;
            let adjacent_before = i == 0 && j == n - 1;
            let touch = if adjacent_after {
                // Shared point b == c; they overlap when d lies back on a-b.
                orient(a, b, d) == 0.0 && (d.minus(b)).dot(a.minus(b)) > 0.0
            } else if adjacent_before {
                // Shared point a == d; overlap when c lies back on a-b.
                orient(a, b, c) == 0.0 && (c.minus(a)).dot(b.minus(a)) > 0.0
            } else {
                segments_intersect(a, b, c, d)
            };
            if touch {
                return Err(RingDefect::SelfIntersection {
                    first: i,
                    second: j,
                });
            }
        }
    }
    let area = signed_area(ring).abs();
    if area <= LENGTH_EPS {
        return Err(RingDefect::TooSmall { area });
    }
    Ok(())
}

/// Whether `p` lies inside the ring or on its boundary.
pub fn ring_contains_or_touches(ring: &[Point], p: Point) -> bool {
    ring_boundary_distance(ring, p) <= LENGTH_EPS || ring_contains(ring, p)
}

/// Distance between the segments a-b and c-d (0 when they meet).
pub fn segment_segment_distance(a: Point, b: Point, c: Point, d: Point) -> f64 {
    if segments_intersect(a, b, c, d) {
        return 0.0;
    }
    point_segment_distance(a, c, d)
        .min(point_segment_distance(b, c, d))
        .min(point_segment_distance(c, a, b))
        .min(point_segment_distance(d, a, b))
}

/// Whether a-b and c-d cross at a single point interior to both (not at an
/// end point, not collinear).
pub fn segments_cross(a: Point, b: Point, c: Point, d: Point) -> bool {
    let (d1, d2) = (orient(c, d, a), orient(c, d, b));
    let (d3, d4) = (orient(a, b, c), orient(a, b, d));
    ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
}

/// Parameter t in [0, 1] of the point of a-b closest to `p`.
pub fn project_onto_segment(p: Point, a: Point, b: Point) -> f64 {
    let ab = b.minus(a);
    let len2 = ab.dot(ab);
    if len2 == 0.0 {
        0.0
    } else {
        (p.minus(a).dot(ab) / len2).clamp(0.0, 1.0)
    }
}

/// The point a + t (b - a).
pub fn lerp(a: Point, b: Point, t: f64) -> Point {
    Point::new(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y))
}

/// Whether the segment a-b meets the rectangle (Liang-Barsky clipping).
pub fn segment_meets_rect(a: Point, b: Point, r: &Rect) -> bool {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.x - r.min.x),
        (dx, r.max.x - a.x),
        (-dy, a.y - r.min.y),
        (dy, r.max.y - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// Length of a polyline: 0 (not -0) for one point or none.
///
/// ```
/// use itags::geometry::{polyline_length, Point};
/// let p = |x, y| Point { x, y };
/// assert_eq!(polyline_length(&[p(0.0, 0.0), p(3.0, 4.0), p(3.0, 5.0)]), 6.0);
/// assert!(polyline_length(&[p(1.0, 1.0)]).is_sign_positive());
/// ```
pub fn polyline_length(points: &[Point]) -> f64 {
    // + 0.0: an empty f64 sum is -0, which prints as "-0".
    points.windows(2).map(|w| w[0].distance(w[1])).sum::<f64>() + 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ring(points: &[[f64; 2]]) -> Vec<Point> {
        points.iter().map(|&p| p.into()).collect()
    }

    #[test]
    fn simple_rings_pass_and_defects_are_named() {
        let square = ring(&[[0., 0.], [4., 0.], [4., 4.], [0., 4.]]);
        assert_eq!(check_ring(&square), Ok(()));
        let l_shape = ring(&[[0., 0.], [4., 0.], [4., 1.], [1., 1.], [1., 4.], [0., 4.]]);
        assert_eq!(check_ring(&l_shape), Ok(()));
        assert_eq!(
            check_ring(&ring(&[[0., 0.], [1., 0.]])),
            Err(RingDefect::TooFewPoints(2))
        );
        assert_eq!(
            check_ring(&ring(&[[0., 0.], [1., 0.], [1., 1.], [0., 0.]])),
            Err(RingDefect::RepeatedPoint {
                first: 0,
                second: 3
            })
        );
        // A bow tie: edges 0 (0,0)-(2,2) and 2 (2,0)-(0,2) cross.
        assert_eq!(
            check_ring(&ring(&[[0., 0.], [2., 2.], [2., 0.], [0., 2.]])),
            Err(RingDefect::SelfIntersection {
                first: 0,
                second: 2
            })
        );
        // A spike doubling back along its own edge.
        assert!(matches!(
            check_ring(&ring(&[[0., 0.], [4., 0.], [2., 0.], [2., 3.]])),
            Err(RingDefect::SelfIntersection { .. })
        ));
        assert_eq!(
            check_ring(&ring(&[[0., 0.], [1., 1.], [3., 3.]])),
            Err(RingDefect::ZeroArea)
        );
        // Not on a line, but a square 1e-5 across encloses 1e-10.
        assert!(matches!(
            check_ring(&ring(&[[0., 0.], [1e-5, 0.], [1e-5, 1e-5], [0., 1e-5]])),
            Err(RingDefect::TooSmall { area }) if (area - 1e-10).abs() < 1e-20
        ));
    }

    #[test]
    fn containment_and_distance() {
        let square = ring(&[[0., 0.], [4., 0.], [4., 4.], [0., 4.]]);
        assert!(ring_contains(&square, Point::new(2., 2.)));
        assert!(!ring_contains(&square, Point::new(4., 2.)));
        assert!((ring_boundary_distance(&square, Point::new(7., 8.)) - 5.0).abs() < 1e-12);
        // 1.0 from the right edge: a disc of radius 1 touches, 1.5 overlaps.
        assert!(!disc_hits_ring(&square, Point::new(5., 2.), 1.0));
        assert!(disc_hits_ring(&square, Point::new(5., 2.), 1.5));
        assert!((signed_area(&square) - 16.0).abs() < 1e-12);
    }
}
