//! The free configuration space of one species: where a disc of its radius
//! may be, and which straight segments it may follow.
//!
//! Everything that bounds the free space is a *wall*: the edges of the map
//! bounds, of every obstacle that blocks the space, and of the boundary of
//! the union of the space's regions. A disc of radius r > 0 is free where its
//! centre is free and no wall is closer than r (the exact Minkowski model: a
//! gap narrower than 2r is closed). A point robot (r = 0) may touch walls but
//! not cross into blocked space.
//!
//! Walls live in an R-tree, so a segment check costs O(log n + k) for the k
//! walls near the segment, not O(n).

use std::collections::BTreeMap;

use rstar::{AABB, PointDistance, RTree, RTreeObject, SelectionFunction};

use crate::geometry::{
    LENGTH_EPS, Point, Rect, lerp, orient, point_segment_distance, project_onto_segment,
    ring_contains, ring_contains_or_touches, ring_edges, seam_probe, segment_meets_rect,
    segment_segment_distance, segments_cross,
};

/// How far (map units) a clearance may fall short of the radius and still
/// count as enough: the planner's slack. Much tighter than the verifier's
/// `VERIFIER_CLEARANCE_SLACK` (1e-7), so that the paths planned here pass
/// the independent check there.
pub const PLANNER_CLEARANCE_SLACK: f64 = 1e-9;

/// Angles (radians) within this of each other count as equal: wall
/// directions at a vertex, and a direction on the edge of a free sector.
const ANGLE_TOLERANCE: f64 = 1e-9;

/// A path going on from a corner counts as straight on when the sine of its
/// turn there is at most this (relative to both legs' lengths).
const STRAIGHT_ON_TOLERANCE: f64 = 1e-12;

/// How far (map units) a corner node may lie from where exact arithmetic
/// would put it: its offset slack ([`CORNER_OFFSET_SLACK`] on a mitre
/// offset) and rounding. A line through the node toward a point at distance
/// d may miss the free sector by this over d radians and still count as
/// tangent: otherwise a point exactly in line with a wall, at the radius
/// from it (as on a grid map, where walls line up), could not be reached
/// along that line.
const NODE_SLACK: f64 = 1e-6;

/// Pieces of a segment no longer than this fraction of it (a parameter in
/// [0, 1], not a length) are skipped as too short to matter.
const MIN_PIECE_FRACTION: f64 = 1e-12;

/// The probe that tells whether a sector at a wall vertex is free lies this
/// fraction of the shortest wall there from the vertex (then capped at
/// [`CORNER_PROBE_MAX`]).
const CORNER_PROBE_FRACTION: f64 = 1e-3;

/// The farthest (map units) the corner probe goes from the vertex.
const CORNER_PROBE_MAX: f64 = 1e-4;

/// Corner nodes of a disc sit this much beyond the mitre offset, both
/// relatively and in map units, so that rounding cannot put them within the
/// radius of the walls they turn around.
const CORNER_OFFSET_SLACK: f64 = 1e-9;

/// The probes beside a region edge, which tell whether the union of the
/// regions lies on one side of it only, lie this fraction of the edge's
/// length from it (then capped at [`EDGE_PROBE_MAX`]).
const EDGE_PROBE_FRACTION: f64 = 1e-6;

/// The farthest (map units) an edge probe goes from its edge.
const EDGE_PROBE_MAX: f64 = 1e-6;

/// A segment with an index, as stored in the R-tree.
#[derive(Clone, Copy, Debug)]
struct Indexed {
    a: Point,
    b: Point,
    id: u32,
}

impl RTreeObject for Indexed {
    type Envelope = AABB<[f64; 2]>;
    fn envelope(&self) -> Self::Envelope {
        AABB::from_corners([self.a.x, self.a.y], [self.b.x, self.b.y])
    }
}

impl PointDistance for Indexed {
    fn distance_2(&self, p: &[f64; 2]) -> f64 {
        point_segment_distance(Point::new(p[0], p[1]), self.a, self.b).powi(2)
    }
}

/// The bounding box of a ring, with the ring's index.
#[derive(Clone, Copy, Debug)]
struct Boxed {
    envelope: AABB<[f64; 2]>,
    id: u32,
}

impl RTreeObject for Boxed {
    type Envelope = AABB<[f64; 2]>;
    fn envelope(&self) -> Self::Envelope {
        self.envelope
    }
}

impl PointDistance for Boxed {
    fn distance_2(&self, p: &[f64; 2]) -> f64 {
        self.envelope.distance_2(p)
    }
}

/// Selects the objects whose envelope comes within `reach` of segment a-b.
struct NearSegment {
    a: Point,
    b: Point,
    reach: f64,
}

impl NearSegment {
    fn meets(&self, e: &AABB<[f64; 2]>) -> bool {
        let (lo, hi) = (e.lower(), e.upper());
        let r = Rect {
            min: Point::new(lo[0], lo[1]),
            max: Point::new(hi[0], hi[1]),
        };
        segment_meets_rect(self.a, self.b, &r.expanded(self.reach))
    }
}

impl SelectionFunction<Indexed> for NearSegment {
    fn should_unpack_parent(&self, envelope: &AABB<[f64; 2]>) -> bool {
        self.meets(envelope)
    }
    fn should_unpack_leaf(&self, leaf: &Indexed) -> bool {
        self.meets(&leaf.envelope())
    }
}

/// A convex corner of the free space's boundary, where shortest paths bend:
/// a visibility-graph node. Lines through `at` are tangent to the blocked
/// space there when both their directions lie in the free sector
/// `[sector_start, sector_start + sector_width]` (angles in radians, the
/// width above pi).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Corner {
    /// Where a path of the disc's centre bends: the wall vertex itself for a
    /// point robot, else a mitre offset at least the radius out from it
    /// (one of several for a sharp vertex).
    pub at: Point,
    /// Start of the free sector, in radians counter-clockwise from the +x
    /// axis (any real value; read modulo 2 pi).
    pub sector_start: f64,
    /// Angular width of the free sector, in radians, in (pi, 2 pi].
    pub sector_width: f64,
}

impl Corner {
    /// Whether the line through the corner with direction `theta` is tangent
    /// to the blocked space (does not cut into it) at the corner.
    pub fn tangent(&self, theta: f64) -> bool {
        self.tangent_within(theta, ANGLE_TOLERANCE)
    }

    /// The distance to `q` when the line through the corner and `q` is
    /// tangent at the corner, allowing for the node's own slack (1e-6 m over
    /// the distance); None when it cuts into the blocked space.
    pub fn tangent_to(&self, q: Point) -> Option<f64> {
        let theta = (q.y - self.at.y).atan2(q.x - self.at.x);
        let d = self.at.distance(q);
        self.tangent_within(theta, Corner::tolerance(d))
            .then_some(d)
    }

    /// The angle (radians) by which a line through a node toward a point
    /// `distance` away may miss its free sector: [`ANGLE_TOLERANCE`] and the
    /// node's slack seen from there.
    pub(super) fn tolerance(distance: f64) -> f64 {
        ANGLE_TOLERANCE + NODE_SLACK / distance
    }

    /// [`Corner::tangent`] with a tolerance of `tolerance` radians.
    pub(super) fn tangent_within(&self, theta: f64, tolerance: f64) -> bool {
        let inside = |a: f64| {
            let off = (a - self.sector_start).rem_euclid(std::f64::consts::TAU);
            off <= self.sector_width + tolerance || off >= std::f64::consts::TAU - tolerance
        };
        inside(theta) && inside(theta + std::f64::consts::PI)
    }
}

impl Corner {
    /// For a path arriving from `before`: whether going on to an `after`
    /// point turns around the blocked space at the corner (or goes straight
    /// on), the only way a shortest path bends there. Assumes both legs are
    /// tangent.
    pub fn wraps_from(&self, before: Point) -> impl Fn(Point) -> bool + use<> {
        let blocked = self.sector_start
            + self.sector_width
            + (std::f64::consts::TAU - self.sector_width) / 2.0;
        let d1 = self.at.minus(before);
        let left = d1.x * blocked.sin() - d1.y * blocked.cos() > 0.0;
        let (at, len1) = (self.at, d1.dot(d1).sqrt());
        move |after: Point| {
            let d2 = after.minus(at);
            let turn = d1.x * d2.y - d1.y * d2.x;
            let len2 = d2.dot(d2).sqrt();
            // The node's slack turns a line through it by up to NODE_SLACK
            // over each leg's length.
            let straight = STRAIGHT_ON_TOLERANCE * len1 * len2 + NODE_SLACK * (len1 + len2);
            turn.abs() <= straight || (turn > 0.0) == left
        }
    }
}

/// Why a point is not free.
#[derive(Clone, Debug, PartialEq)]
pub enum NotFree {
    /// The centre is outside the map bounds (or a coordinate is not finite).
    OutsideBounds,
    /// The centre is strictly inside this obstacle: an index into the
    /// obstacles given to [`FreeSpace::new`] (only those that block the
    /// space); [`FreeSpace::explain`] turns it into the obstacle's name.
    InObstacle(usize),
    /// The space has regions and the centre is in none of them (nor on a
    /// region's boundary).
    OutsideRegions,
    /// The centre is free but a wall is closer than the radius.
    TooClose {
        /// Distance from the centre to the nearest wall, in map units.
        clearance: f64,
    },
}

impl std::fmt::Display for NotFree {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NotFree::OutsideBounds => write!(f, "outside the map bounds"),
            NotFree::InObstacle(i) => write!(f, "inside obstacle {i}"),
            NotFree::OutsideRegions => write!(f, "outside every region of its space"),
            NotFree::TooClose { clearance } => {
                write!(
                    f,
                    "only {clearance:.3} from an obstacle or edge, less than the radius"
                )
            }
        }
    }
}

/// The free space of one (space, radius) pair.
#[derive(Debug)]
pub struct FreeSpace {
    radius: f64,
    bounds: Option<Rect>,
    obstacles: Vec<Vec<Point>>,
    regions: Vec<Vec<Point>>,
    walls: RTree<Indexed>,
    obstacle_boxes: RTree<Boxed>,
    region_boxes: RTree<Boxed>,
    corners: Vec<Corner>,
    obstacle_names: Vec<String>,
}

fn boxes(rings: &[Vec<Point>]) -> RTree<Boxed> {
    RTree::bulk_load(
        rings
            .iter()
            .enumerate()
            .filter_map(|(i, ring)| {
                let r = Rect::around(ring.iter().copied())?;
                Some(Boxed {
                    envelope: AABB::from_corners([r.min.x, r.min.y], [r.max.x, r.max.y]),
                    id: i as u32,
                })
            })
            .collect(),
    )
}

impl FreeSpace {
    /// The free space inside `bounds` (None: unbounded), minus `obstacles`,
    /// restricted to the union of `regions` when there are any, for a disc of
    /// `radius`. Rings must be simple (validation guarantees it).
    pub fn new(
        bounds: Option<Rect>,
        obstacles: Vec<Vec<Point>>,
        regions: Vec<Vec<Point>>,
        radius: f64,
    ) -> FreeSpace {
        let mut walls: Vec<(Point, Point)> = Vec::new();
        if let Some(b) = bounds {
            let c = [
                b.min,
                Point::new(b.max.x, b.min.y),
                b.max,
                Point::new(b.min.x, b.max.y),
            ];
            walls.extend(ring_edges(&c));
        }
        for ring in &obstacles {
            walls.extend(ring_edges(ring));
        }
        walls.extend(union_boundary(&regions));
        let tree = RTree::bulk_load(
            walls
                .iter()
                .enumerate()
                .map(|(i, &(a, b))| Indexed { a, b, id: i as u32 })
                .collect(),
        );
        let mut space = FreeSpace {
            radius,
            bounds,
            obstacle_boxes: boxes(&obstacles),
            region_boxes: boxes(&regions),
            obstacles,
            regions,
            walls: tree,
            corners: Vec::new(),
            obstacle_names: Vec::new(),
        };
        space.corners = space.find_corners(&walls);
        space
    }

    /// Names the obstacles (in the order given to [`FreeSpace::new`]), for
    /// messages.
    pub fn with_obstacle_names(mut self, names: Vec<String>) -> FreeSpace {
        self.obstacle_names = names;
        self
    }

    /// Why a point is not free, in words, with obstacle names when known.
    pub fn explain(&self, why: &NotFree) -> String {
        match why {
            NotFree::InObstacle(i) => match self.obstacle_names.get(*i) {
                Some(name) => format!("inside obstacle \"{name}\""),
                None => why.to_string(),
            },
            _ => why.to_string(),
        }
    }

    /// Unbounded, no obstacles.
    pub fn open(radius: f64) -> FreeSpace {
        FreeSpace::new(None, Vec::new(), Vec::new(), radius)
    }

    /// The radius of the disc this space is for (the species' `radius`),
    /// in map units; 0 for a point robot.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The map bounds, or `None` for an unbounded (open) space.
    pub fn bounds(&self) -> Option<Rect> {
        self.bounds
    }

    /// The convex corners of the boundary (visibility-graph nodes), offset
    /// by the radius.
    pub fn corners(&self) -> &[Corner] {
        &self.corners
    }

    /// Whether there is anything at all to avoid.
    pub fn is_open(&self) -> bool {
        self.walls.size() == 0
    }

    /// Where the centre may be, ignoring the radius: in the bounds (edges
    /// included), in no obstacle (boundaries allowed), in some region or on
    /// its boundary when the space has regions.
    fn centre(&self, p: Point) -> Result<(), NotFree> {
        if let Some(b) = self.bounds {
            if !b.contains_disc(p, 0.0) {
                return Err(NotFree::OutsideBounds);
            }
        }
        let at = [p.x, p.y];
        for o in self.obstacle_boxes.locate_all_at_point(&at) {
            if ring_contains(&self.obstacles[o.id as usize], p) {
                return Err(NotFree::InObstacle(o.id as usize));
            }
        }
        if !self.regions.is_empty()
            && !self
                .region_boxes
                .locate_all_at_point(&at)
                .any(|r| ring_contains_or_touches(&self.regions[r.id as usize], p))
        {
            return Err(NotFree::OutsideRegions);
        }
        Ok(())
    }

    /// Distance from `p` to the nearest wall (infinite when there is none).
    pub fn clearance(&self, p: Point) -> f64 {
        self.walls
            .nearest_neighbor(&[p.x, p.y])
            .map_or(f64::INFINITY, |w| point_segment_distance(p, w.a, w.b))
    }

    /// Whether a disc of this space's radius may stand at `p`, and if not why.
    pub fn check_point(&self, p: Point) -> Result<(), NotFree> {
        if !p.is_finite() {
            return Err(NotFree::OutsideBounds);
        }
        self.centre(p)?;
        if self.radius > 0.0 {
            let clearance = self.clearance(p);
            if clearance < self.radius - PLANNER_CLEARANCE_SLACK {
                return Err(NotFree::TooClose { clearance });
            }
        }
        Ok(())
    }

    /// Whether a disc of this space's radius may stand at `p`:
    /// [`FreeSpace::check_point`] without the reason.
    pub fn point_free(&self, p: Point) -> bool {
        self.check_point(p).is_ok()
    }

    /// Whether the disc may move along the straight segment a-b. Both ends
    /// are checked too.
    pub fn segment_free(&self, a: Point, b: Point) -> bool {
        self.point_free(a) && self.point_free(b) && self.segment_free_between_free(a, b)
    }

    /// [`FreeSpace::segment_free`] for ends already known to be free (roadmap
    /// nodes, corners, checked query points): saves two point checks.
    pub fn segment_free_between_free(&self, a: Point, b: Point) -> bool {
        if self.walls.size() == 0 {
            return true;
        }
        if self.radius > 0.0 {
            // The disc never comes within r of a wall, and its start is free,
            // so it never crosses into blocked space.
            let limit = self.radius - PLANNER_CLEARANCE_SLACK;
            let near = NearSegment {
                a,
                b,
                reach: self.radius,
            };
            return !self
                .walls
                .locate_with_selection_function(near)
                .any(|w| segment_segment_distance(a, b, w.a, w.b) < limit);
        }
        // A point robot: no wall may be crossed; where the segment touches
        // walls, the pieces between touches must be free.
        let near = NearSegment {
            a,
            b,
            reach: LENGTH_EPS,
        };
        let mut cuts = vec![0.0, 1.0];
        for w in self.walls.locate_with_selection_function(near) {
            if segments_cross(a, b, w.a, w.b) {
                return false;
            }
            for q in [w.a, w.b] {
                if point_segment_distance(q, a, b) <= LENGTH_EPS {
                    cuts.push(project_onto_segment(q, a, b));
                }
            }
        }
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        let len = a.distance(b);
        let normal = Point::new(-(b.y - a.y) / len, (b.x - a.x) / len);
        cuts.windows(2)
            .filter(|w| w[1] - w[0] > MIN_PIECE_FRACTION)
            .all(|w| {
                // A piece along walls must have free space on one side at least:
                // the seam between two touching obstacles is blocked.
                let m = lerp(a, b, (w[0] + w[1]) / 2.0);
                let eps = seam_probe((w[1] - w[0]) * len);
                let side = |s: f64| {
                    self.centre(Point::new(
                        m.x + s * eps * normal.x,
                        m.y + s * eps * normal.y,
                    ))
                    .is_ok()
                };
                self.centre(m).is_ok() && (side(1.0) || side(-1.0))
            })
    }

    /// Whether every segment of the polyline is free.
    pub fn path_free(&self, path: &[Point]) -> bool {
        match path {
            [] => false,
            [p] => self.point_free(*p),
            _ => path.windows(2).all(|w| self.segment_free(w[0], w[1])),
        }
    }

    /// Convex corners: at each wall vertex, every free angular sector wider
    /// than a half turn; the arc of normals across it is covered by one node
    /// per quarter turn (or less), at the mitre offset of the radius.
    fn find_corners(&self, walls: &[(Point, Point)]) -> Vec<Corner> {
        // Per vertex (keyed by its bits): the point, and the direction and
        // length of each wall leaving it.
        type Leaving = (Point, Vec<(f64, f64)>);
        let mut at_vertex: BTreeMap<(u64, u64), Leaving> = BTreeMap::new();
        for &(a, b) in walls {
            let len = a.distance(b);
            if len <= LENGTH_EPS {
                continue;
            }
            for (v, w) in [(a, b), (b, a)] {
                let entry = at_vertex
                    .entry((v.x.to_bits(), v.y.to_bits()))
                    .or_insert((v, Vec::new()));
                entry.1.push(((w.y - v.y).atan2(w.x - v.x), len));
            }
        }
        let mut corners = Vec::new();
        for (v, mut dirs) in at_vertex.into_values() {
            dirs.sort_by(|x, y| x.0.total_cmp(&y.0));
            dirs.dedup_by(|x, y| (x.0 - y.0).abs() < ANGLE_TOLERANCE);
            let shortest = dirs.iter().map(|d| d.1).fold(f64::INFINITY, f64::min);
            let probe = (shortest * CORNER_PROBE_FRACTION).min(CORNER_PROBE_MAX);
            let n = dirs.len();
            for i in 0..n {
                let start = dirs[i].0;
                let width = if n == 1 {
                    std::f64::consts::TAU
                } else {
                    (dirs[(i + 1) % n].0 - start).rem_euclid(std::f64::consts::TAU)
                };
                if width <= std::f64::consts::PI + ANGLE_TOLERANCE {
                    continue;
                }
                let mid = start + width / 2.0;
                if self
                    .centre(Point::new(v.x + probe * mid.cos(), v.y + probe * mid.sin()))
                    .is_err()
                {
                    continue;
                }
                corners.extend(self.offset_corners(v, start, width));
            }
        }
        corners.retain(|c| self.point_free(c.at));
        corners
    }

    fn offset_corners(&self, v: Point, start: f64, width: f64) -> Vec<Corner> {
        let turn = width - std::f64::consts::PI;
        if self.radius == 0.0 {
            return vec![Corner {
                at: v,
                sector_start: start,
                sector_width: width,
            }];
        }
        let m = (turn / std::f64::consts::FRAC_PI_2).ceil().max(1.0) as usize;
        let half = turn / (2.0 * m as f64);
        let d = self.radius / half.cos() * (1.0 + CORNER_OFFSET_SLACK) + CORNER_OFFSET_SLACK;
        (0..m)
            .map(|k| {
                let normal = start + std::f64::consts::FRAC_PI_2 + (2 * k + 1) as f64 * half;
                Corner {
                    at: Point::new(v.x + d * normal.cos(), v.y + d * normal.sin()),
                    sector_start: normal - half - std::f64::consts::FRAC_PI_2,
                    sector_width: std::f64::consts::PI + 2.0 * half,
                }
            })
            .collect()
    }
}

/// The boundary of the union of the rings: every piece of a ring edge that
/// has the union on one side only. Edges are split where they meet other
/// edges, so shared edges of adjacent regions drop out.
fn union_boundary(rings: &[Vec<Point>]) -> Vec<(Point, Point)> {
    if rings.is_empty() {
        return Vec::new();
    }
    let edges: Vec<(Point, Point)> = rings.iter().flat_map(|r| ring_edges(r)).collect();
    let tree = RTree::bulk_load(
        edges
            .iter()
            .enumerate()
            .map(|(i, &(a, b))| Indexed { a, b, id: i as u32 })
            .collect(),
    );
    let boxes = boxes(rings);
    let inside = |p: Point| {
        boxes
            .locate_all_at_point(&[p.x, p.y])
            .any(|r| ring_contains(&rings[r.id as usize], p))
    };
    let mut out = Vec::new();
    for (i, &(a, b)) in edges.iter().enumerate() {
        let len = a.distance(b);
        if len <= LENGTH_EPS {
            continue;
        }
        let mut cuts = vec![0.0, 1.0];
        let near = NearSegment {
            a,
            b,
            reach: LENGTH_EPS,
        };
        for other in tree.locate_with_selection_function(near) {
            if other.id as usize == i {
                continue;
            }
            let (c, d) = (other.a, other.b);
            for q in [c, d] {
                if point_segment_distance(q, a, b) <= LENGTH_EPS {
                    cuts.push(project_onto_segment(q, a, b));
                }
            }
            if segments_cross(a, b, c, d) {
                // Intersection parameter along a-b.
                let t = orient(c, d, a) / (orient(c, d, a) - orient(c, d, b));
                if t.is_finite() {
                    cuts.push(t.clamp(0.0, 1.0));
                }
            }
        }
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        let eps = (len * EDGE_PROBE_FRACTION).min(EDGE_PROBE_MAX);
        let normal = Point::new(-(b.y - a.y) / len, (b.x - a.x) / len);
        for w in cuts.windows(2) {
            if (w[1] - w[0]) * len <= LENGTH_EPS {
                continue;
            }
            let m = lerp(a, b, (w[0] + w[1]) / 2.0);
            let left = inside(Point::new(m.x + eps * normal.x, m.y + eps * normal.y));
            let right = inside(Point::new(m.x - eps * normal.x, m.y - eps * normal.y));
            if left != right {
                out.push((lerp(a, b, w[0]), lerp(a, b, w[1])));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<Point> {
        vec![
            Point::new(x0, y0),
            Point::new(x1, y0),
            Point::new(x1, y1),
            Point::new(x0, y1),
        ]
    }

    fn bounds() -> Option<Rect> {
        Some(Rect {
            min: Point::new(0.0, 0.0),
            max: Point::new(10.0, 10.0),
        })
    }

    #[test]
    fn point_robot_touches_but_does_not_cross() {
        let fs = FreeSpace::new(bounds(), vec![square(4.0, 4.0, 6.0, 6.0)], vec![], 0.0);
        let p = Point::new;
        assert!(
            fs.segment_free(p(1.0, 4.0), p(9.0, 4.0)),
            "along the bottom edge"
        );
        assert!(fs.segment_free(p(4.0, 4.0), p(6.0, 4.0)), "an edge itself");
        assert!(!fs.segment_free(p(4.0, 4.0), p(6.0, 6.0)), "the diagonal");
        assert!(
            !fs.segment_free(p(1.0, 5.0), p(9.0, 5.0)),
            "straight through"
        );
        assert!(
            !fs.segment_free(p(3.0, 3.0), p(7.0, 7.0)),
            "through two corners"
        );
        assert!(
            fs.segment_free(p(2.0, 8.0), p(4.0, 6.0)),
            "ends at a corner"
        );
        assert!(
            !fs.segment_free(p(2.0, 8.0), p(6.0, 4.0)),
            "on through the anti-diagonal"
        );
        assert!(!fs.point_free(p(5.0, 5.0)));
        assert!(fs.point_free(p(4.0, 5.0)), "on the boundary");
        // The four corners of the obstacle are the visibility nodes.
        let mut at: Vec<(f64, f64)> = fs.corners().iter().map(|c| (c.at.x, c.at.y)).collect();
        at.sort_by(|a, b| a.partial_cmp(b).unwrap());
        assert_eq!(at, vec![(4.0, 4.0), (4.0, 6.0), (6.0, 4.0), (6.0, 6.0)]);
    }

    #[test]
    fn disc_keeps_its_radius_from_walls() {
        let fs = FreeSpace::new(bounds(), vec![square(4.0, 4.0, 6.0, 6.0)], vec![], 1.0);
        let p = Point::new;
        assert!(fs.segment_free(p(1.0, 3.0), p(9.0, 3.0)), "exactly 1 below");
        assert!(!fs.segment_free(p(1.0, 3.5), p(9.0, 3.5)));
        assert_eq!(
            fs.check_point(p(0.5, 5.0)),
            Err(NotFree::TooClose { clearance: 0.5 })
        );
        assert_eq!(fs.check_point(p(5.0, 5.0)), Err(NotFree::InObstacle(0)));
        // Mitre nodes at distance r * sqrt(2) from each corner, diagonally out.
        let c = fs
            .corners()
            .iter()
            .find(|c| c.at.x > 6.0 && c.at.y > 6.0)
            .unwrap();
        assert!(
            (c.at.x - 7.0).abs() < 1e-6 && (c.at.y - 7.0).abs() < 1e-6,
            "{c:?}"
        );
        assert_eq!(fs.corners().len(), 4);
    }

    #[test]
    fn adjacent_regions_form_one_free_area() {
        // Two roads sharing the edge x = 5: the shared edge is not a wall.
        let roads = vec![square(0.0, 4.0, 5.0, 6.0), square(5.0, 4.0, 10.0, 6.0)];
        let fs = FreeSpace::new(bounds(), vec![], roads, 0.5);
        let p = Point::new;
        assert!(fs.segment_free(p(1.0, 5.0), p(9.0, 5.0)));
        assert!(!fs.point_free(p(5.0, 8.0)), "off the road");
        assert!(!fs.point_free(p(5.0, 4.2)), "too close to the road's edge");
        assert!(fs.point_free(p(5.0, 4.5)));
    }

    #[test]
    fn tangent_lines() {
        // Corner of a square at the origin, blocked quarter in x<0, y<0...
        // here free sector from 90 degrees (up) to 360 (right), 270 wide.
        let c = Corner {
            at: Point::new(0.0, 0.0),
            sector_start: std::f64::consts::FRAC_PI_2,
            sector_width: 1.5 * std::f64::consts::PI,
        };
        assert!(c.tangent(std::f64::consts::FRAC_PI_2), "along an edge");
        assert!(
            c.tangent(3.0 * std::f64::consts::FRAC_PI_4),
            "diagonal away"
        );
        assert!(!c.tangent(std::f64::consts::FRAC_PI_4), "into the obstacle");
    }
}
