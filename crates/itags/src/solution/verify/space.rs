//! Free space of one species, by brute force: whether a disc of its radius
//! may follow a path, checked against the obstacles and regions near each
//! segment (see the parent module's "Free space" for the rules).

use super::{VERIFIER_CLEARANCE_SLACK, num, pt};
use crate::geometry::{
    LENGTH_EPS, Point, Rect, lerp, orient, point_segment_distance, project_onto_segment,
    ring_contains, ring_contains_or_touches, ring_edges, seam_probe, segment_meets_rect,
    segment_segment_distance, segments_cross,
};
use crate::problem::Problem;
use crate::world::{Map, Obstacle, PolygonMap, Region, SpaceId};

/// Pieces of the centre line no longer than this (map units) are skipped as
/// too short to matter.
const MIN_PIECE_LENGTH: f64 = 1e-12;

/// Region sampling: the step along a segment is the radius divided by this,
/// clamped to [`SAMPLE_STEP_MIN`], [`SAMPLE_STEP_MAX`].
const SAMPLES_PER_RADIUS: f64 = 4.0;

/// The finest region-sampling step (map units), however small the radius.
const SAMPLE_STEP_MIN: f64 = 1e-3;

/// The coarsest region-sampling step (map units): a notch narrower than the
/// step can slip through.
const SAMPLE_STEP_MAX: f64 = 0.05;

/// Slack (map units) of the bounding-box prefilter, so that points on a
/// ring's edge are never filtered out by rounding.
const BOX_SLACK: f64 = LENGTH_EPS * 10.0;

/// Where a disc of one radius may be in one space.
pub(super) struct SpaceCheck<'a> {
    space: &'a str,
    radius: f64,
    /// None: the map is open and every path is free.
    map: Option<&'a PolygonMap>,
    /// The obstacles that block the space: index, obstacle, bounding box.
    obstacles: Vec<(usize, &'a Obstacle, Rect)>,
    /// The space's regions, with their bounding boxes.
    regions: Vec<(&'a Region, Rect)>,
}

/// What the segment checks look at near one segment.
struct Near<'s, 'a> {
    obstacles: Vec<&'s (usize, &'a Obstacle, Rect)>,
    regions: Vec<&'s (&'a Region, Rect)>,
}

fn obstacle_name(i: usize, o: &Obstacle) -> String {
    match &o.name {
        Some(n) => format!("obstacle \"{n}\""),
        None => format!("obstacle {i}"),
    }
}

/// What keeps the centre of a robot from a point.
enum Blocker {
    /// Strictly inside this obstacle (named for messages).
    Obstacle(String),
    /// Inside or on no region of a space that has regions.
    NoRegion,
    /// Outside the map bounds.
    Bounds,
}

/// Bounding box of a validated (non-empty) ring.
fn ring_box(ring: &[Point]) -> Rect {
    Rect::around(ring.iter().copied()).unwrap_or(Rect {
        min: Point::new(f64::INFINITY, f64::INFINITY),
        max: Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
    })
}

impl<'a> SpaceCheck<'a> {
    pub(super) fn new(problem: &'a Problem, space: SpaceId, radius: f64) -> SpaceCheck<'a> {
        let map = match problem.map() {
            Map::Open => None,
            Map::Polygons(m) => Some(m),
            Map::File { geometry, .. } => Some(geometry),
        };
        let obstacles = map.map_or_else(Vec::new, |m| {
            m.obstacles
                .iter()
                .enumerate()
                .filter(|(_, o)| o.blocks.contains(&space))
                .map(|(i, o)| (i, o, ring_box(&o.polygon)))
                .collect()
        });
        let regions = map.map_or_else(Vec::new, |m| {
            m.regions
                .iter()
                .filter(|g| g.spaces.contains(&space))
                .map(|g| (g, ring_box(&g.polygon)))
                .collect()
        });
        SpaceCheck {
            space: &problem.spaces()[space.index()],
            radius,
            map,
            obstacles,
            regions,
        }
    }

    /// The first segment of `path` that is not free, as (segment number from
    /// 1, description), and how many further segments are not free either.
    pub(super) fn check_path(&self, path: &[Point]) -> Option<(String, usize)> {
        self.map?;
        if let [p] = path {
            return self
                .check_segment(*p, *p)
                .map(|why| (format!("point {}: {why}", pt(*p)), 0));
        }
        let mut bad = path
            .windows(2)
            .enumerate()
            .filter_map(|(i, w)| Some((i, w[0], w[1], self.check_segment(w[0], w[1])?)));
        let (i, a, b, why) = bad.next()?;
        let first = format!("segment {} from {} to {}: {why}", i + 1, pt(a), pt(b));
        Some((first, bad.count()))
    }

    /// Why the disc may not follow the segment a-b (None: it may).
    fn check_segment(&self, a: Point, b: Point) -> Option<String> {
        let map = self.map?;
        let r = self.radius;
        let bounds = map.bounds;
        for p in [a, b] {
            let inside = p.x - r >= bounds.min.x - VERIFIER_CLEARANCE_SLACK
                && p.x + r <= bounds.max.x + VERIFIER_CLEARANCE_SLACK
                && p.y - r >= bounds.min.y - VERIFIER_CLEARANCE_SLACK
                && p.y + r <= bounds.max.y + VERIFIER_CLEARANCE_SLACK;
            if !inside {
                let shrunk = if r > 0.0 {
                    format!(" (shrunk by the radius {})", num(r))
                } else {
                    String::new()
                };
                return Some(format!(
                    "leaves the map bounds {} to {}{shrunk} at {}",
                    pt(bounds.min),
                    pt(bounds.max),
                    pt(p)
                ));
            }
        }
        let reach = r + VERIFIER_CLEARANCE_SLACK;
        let near = Near {
            obstacles: self
                .obstacles
                .iter()
                .filter(|o| segment_meets_rect(a, b, &o.2.expanded(reach)))
                .collect(),
            regions: self
                .regions
                .iter()
                .filter(|g| segment_meets_rect(a, b, &g.1.expanded(reach)))
                .collect(),
        };
        if let Some(why) = self.centre_line(a, b, &near) {
            return Some(why);
        }
        if r > 0.0 {
            if let Some(why) = self.clearance(a, b, &near) {
                return Some(why);
            }
            if !self.regions.is_empty() {
                if let Some(why) = self.sample_regions(a, b, &near) {
                    return Some(why);
                }
            }
        }
        None
    }

    /// What blocks the centre at `p`: an obstacle it is strictly inside, or
    /// lying on no region.
    fn centre_blocked(&self, p: Point, near: &Near) -> Option<Blocker> {
        if let Some((i, o, _)) = near
            .obstacles
            .iter()
            .find(|(_, o, bx)| in_box(bx, p) && ring_contains(&o.polygon, p))
        {
            return Some(Blocker::Obstacle(obstacle_name(*i, o)));
        }
        if !self.regions.is_empty()
            && !near
                .regions
                .iter()
                .any(|(g, bx)| in_box(bx, p) && ring_contains_or_touches(&g.polygon, p))
        {
            return Some(Blocker::NoRegion);
        }
        None
    }

    /// A blocker in words.
    fn describe(&self, b: &Blocker) -> String {
        match b {
            Blocker::Obstacle(name) => name.clone(),
            Blocker::NoRegion => format!("off the regions of space \"{}\"", self.space),
            Blocker::Bounds => "outside the map bounds".to_string(),
        }
    }

    /// What being at `p` while blocked by `b` means for a path.
    fn blocked_at(&self, b: &Blocker, p: Point) -> String {
        match b {
            Blocker::Obstacle(name) => format!("enters {name} at {}", pt(p)),
            Blocker::NoRegion => format!(
                "leaves the regions of space \"{}\": {} is on no region",
                self.space,
                pt(p)
            ),
            Blocker::Bounds => format!("leaves the map bounds at {}", pt(p)),
        }
    }

    /// The exact test of the centre line: cut the segment where it meets
    /// obstacle and region edges; between cuts nothing changes, so the
    /// middle of each piece decides, and two points just beside it catch a
    /// piece running along a seam.
    fn centre_line(&self, a: Point, b: Point, near: &Near) -> Option<String> {
        let len = a.distance(b);
        let mut cuts = vec![0.0, 1.0];
        if len > 0.0 {
            let rings = near
                .obstacles
                .iter()
                .map(|(_, o, _)| &o.polygon)
                .chain(near.regions.iter().map(|(g, _)| &g.polygon));
            for ring in rings {
                for (c, d) in ring_edges(ring) {
                    for q in [c, d] {
                        if point_segment_distance(q, a, b) <= LENGTH_EPS {
                            cuts.push(project_onto_segment(q, a, b));
                        }
                    }
                    if segments_cross(a, b, c, d) {
                        let (oa, ob) = (orient(c, d, a), orient(c, d, b));
                        let t = oa / (oa - ob);
                        if t.is_finite() {
                            cuts.push(t.clamp(0.0, 1.0));
                        }
                    }
                }
            }
        }
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        let pieces: Vec<(f64, f64)> = cuts
            .windows(2)
            .map(|w| (w[0], w[1]))
            .filter(|(t0, t1)| (t1 - t0) * len > MIN_PIECE_LENGTH)
            .collect();
        if pieces.is_empty() {
            // A point, or a segment too short to matter.
            return self.centre_blocked(a, near).map(|b| self.blocked_at(&b, a));
        }
        let normal = Point::new(-(b.y - a.y) / len, (b.x - a.x) / len);
        for (t0, t1) in pieces {
            let m = lerp(a, b, (t0 + t1) / 2.0);
            if let Some(b) = self.centre_blocked(m, near) {
                return Some(self.blocked_at(&b, m));
            }
            let eps = seam_probe((t1 - t0) * len);
            let side = |s: f64| Point::new(m.x + s * eps * normal.x, m.y + s * eps * normal.y);
            let (left, right) = (side(1.0), side(-1.0));
            if let (Some(l), Some(r)) = (
                self.side_blocked(left, near),
                self.side_blocked(right, near),
            ) {
                return Some(format!(
                    "runs along a seam at {} ({} on one side, {} on the other)",
                    pt(m),
                    self.describe(&l),
                    self.describe(&r)
                ));
            }
        }
        None
    }

    /// What blocks a point just beside the centre line.
    fn side_blocked(&self, p: Point, near: &Near) -> Option<Blocker> {
        let bounds = self.map?.bounds;
        if !bounds.contains_disc(p, 0.0) {
            return Some(Blocker::Bounds);
        }
        self.centre_blocked(p, near)
    }

    /// For r > 0: no edge of a blocking obstacle comes closer than r.
    fn clearance(&self, a: Point, b: Point, near: &Near) -> Option<String> {
        let r = self.radius;
        for (i, o, _) in &near.obstacles {
            for (c, d) in ring_edges(&o.polygon) {
                let dist = segment_segment_distance(a, b, c, d);
                if dist < r - VERIFIER_CLEARANCE_SLACK {
                    let at = closest_on_segment(a, b, c, d);
                    return Some(format!(
                        "comes within {} of {} at {} (radius {})",
                        num(dist),
                        obstacle_name(*i, o),
                        pt(at),
                        num(r)
                    ));
                }
            }
        }
        None
    }

    /// For r > 0 in a space with regions: samples along the segment, each
    /// with eight probes at distance r, must each lie on a region.
    fn sample_regions(&self, a: Point, b: Point, near: &Near) -> Option<String> {
        let r = self.radius;
        let probe = (r - VERIFIER_CLEARANCE_SLACK).max(0.0);
        let step = (r / SAMPLES_PER_RADIUS).clamp(SAMPLE_STEP_MIN, SAMPLE_STEP_MAX);
        let len = a.distance(b);
        let n = ((len / step).ceil() as usize).max(1);
        let offsets: Vec<Point> = (0..9)
            .map(|k| {
                if k == 0 {
                    Point::new(0.0, 0.0)
                } else {
                    let angle = (k - 1) as f64 * std::f64::consts::FRAC_PI_4;
                    Point::new(probe * angle.cos(), probe * angle.sin())
                }
            })
            .collect();
        // The region that held each probe last time: usually it still does.
        let mut last: Vec<Option<usize>> = vec![None; offsets.len()];
        let on = |j: usize, q: Point| {
            let (g, bx) = near.regions[j];
            in_box(bx, q) && ring_contains_or_touches(&g.polygon, q)
        };
        // Samples `step` apart, except where the path is deep inside one
        // region: a point at distance d from its region's boundary has every
        // probe of every point within d - probe of it inside that region, so
        // the samples jump there (on a large map most of a path is so).
        let mut at = 0.0;
        loop {
            let s = if len > 0.0 { lerp(a, b, at / len) } else { a };
            let depth = (0..near.regions.len())
                .find(|&j| on(j, s))
                .map(|j| boundary_distance(&near.regions[j].0.polygon, s));
            if let Some(d) = depth.filter(|&d| d - probe > step) {
                if at >= len {
                    break;
                }
                at = (at + d - probe).min(len);
                continue;
            }
            for (k, off) in offsets.iter().enumerate() {
                let q = Point::new(s.x + off.x, s.y + off.y);
                if let Some(j) = last[k] {
                    if on(j, q) {
                        continue;
                    }
                }
                match (0..near.regions.len()).find(|&j| on(j, q)) {
                    Some(j) => last[k] = Some(j),
                    None => {
                        return Some(format!(
                            "leaves the regions of space \"{}\": {} (within the radius {} of {} on the path) is on no region",
                            self.space,
                            pt(q),
                            num(r),
                            pt(s)
                        ));
                    }
                }
            }
            if at >= len {
                break;
            }
            at = (at + len / n as f64).min(len);
        }
        None
    }
}

/// The distance from `p` to the nearest edge of `ring`.
fn boundary_distance(ring: &[Point], p: Point) -> f64 {
    crate::geometry::ring_edges(ring)
        .map(|(a, b)| crate::geometry::point_segment_distance(p, a, b))
        .fold(f64::INFINITY, f64::min)
}

/// Whether `p` lies in the box (edges included, with a little slack).
fn in_box(bx: &Rect, p: Point) -> bool {
    bx.expanded(BOX_SLACK).contains_disc(p, 0.0)
}

/// The point of a-b closest to the segment c-d.
fn closest_on_segment(a: Point, b: Point, c: Point, d: Point) -> Point {
    if segments_cross(a, b, c, d) {
        let (oa, ob) = (orient(c, d, a), orient(c, d, b));
        return lerp(a, b, oa / (oa - ob));
    }
    let candidates = [
        (point_segment_distance(a, c, d), a),
        (point_segment_distance(b, c, d), b),
        (
            point_segment_distance(c, a, b),
            lerp(a, b, project_onto_segment(c, a, b)),
        ),
        (
            point_segment_distance(d, a, b),
            lerp(a, b, project_onto_segment(d, a, b)),
        ),
    ];
    candidates
        .iter()
        .min_by(|x, y| x.0.total_cmp(&y.0))
        .map_or(a, |c| c.1)
}
