//! The verifier: checks an `itags-solution/1` document against its problem,
//! rule by rule, as FORMAT.md's "Meaning of a schedule" states them.
//!
//! It is independent of the solver on purpose: it uses only the problem
//! model and the plane primitives of [`crate::geometry`], never the motion
//! layer or the scheduler, so that a bug there cannot hide itself here.
//! Clarity comes before speed: free space is checked by brute force over
//! the obstacles and regions near each segment.
//!
//! # Free space
//!
//! A segment of a robot's path, for a disc of its species' radius r, is
//! free when
//!
//! - both ends lie inside the bounds shrunk by r (the bounds are convex, so
//!   the whole segment does); open maps have no bounds;
//! - no point of it lies strictly inside an obstacle that blocks the
//!   robot's space, and it does not run along a seam where blocked space
//!   lies on both sides (two touching obstacles, an obstacle touching the
//!   bounds): the segment is cut where it meets an edge, and the middle of
//!   each piece, and two points just beside it, are tested; this is exact;
//! - for r > 0, no edge of such an obstacle comes closer than r;
//! - when the space has regions, the middle of every piece lies inside or on
//!   a region (exact), and for r > 0 the disc stays on the regions. The
//!   latter is checked **by sampling**: points every `min(0.05, r / 4)`
//!   (no finer than 0.001) along the segment, each with eight probes at
//!   distance r around it, must each lie inside or on some region of the
//!   space. A notch narrower than the sampling step can slip through.
//!
//! Clearances may fall short of the radius by [`CLEARANCE_TOLERANCE`].
//!
//! # Times
//!
//! Times and lengths are compared with [`TIME_TOLERANCE`], relative to
//! max(1, |value|) of the values compared; trait totals with
//! [`TRAIT_TOLERANCE`].

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

use super::file::{RobotPlan, SolutionFile, TaskPlan, SOLUTION_FORMAT};
use crate::geometry::{
    lerp, orient, point_segment_distance, polyline_length, project_onto_segment, ring_contains,
    ring_contains_or_touches, ring_edges, segment_meets_rect, segment_segment_distance,
    segments_cross, Point, Rect, LENGTH_EPS,
};
use crate::problem::{
    Map, Obstacle, PolygonMap, Problem, Region, RobotId, SpaceId, SpeciesId, TaskId,
    TRAIT_TOLERANCE,
};

/// Relative tolerance for times and lengths: `a` and `b` are equal when
/// they differ by at most `TIME_TOLERANCE * max(1, |a|, |b|)`.
pub const TIME_TOLERANCE: f64 = 1e-6;

/// How far (map units) a clearance may fall short of the robot's radius.
pub const CLEARANCE_TOLERANCE: f64 = 1e-7;

/// The rules a solution must keep; each violation names one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Rule {
    /// The document itself: format tag, problem name, status, missing keys,
    /// numbers that are not finite.
    Format,
    /// Tasks and robots named in `allocation`, `tasks` and `robots`.
    Allocation,
    /// Every coalition reaches its task's trait requirements.
    Traits,
    /// Every member has arrived at the task's `from` by its start.
    Arrival,
    /// Execution paths: one per member, from the task's `from` to its `to`.
    Execution,
    /// A task ends no earlier than start + execution + duration.
    TaskEnd,
    /// A milestone without robots takes exactly its duration.
    Milestone,
    /// A robot's tasks do not overlap in time.
    OneTaskAtATime,
    /// A robot's legs: one before each of its tasks, in order, each from
    /// where the robot was to the task's `from`, departing after the
    /// previous task ends.
    Legs,
    /// No leg is faster than the robot's speed allows.
    Travel,
    /// Precedence pairs: b starts after a ends.
    Precedence,
    /// Mutex pairs: the two intervals do not overlap.
    Mutex,
    /// Every path lies in its robot's free space.
    Path,
    /// The makespan is the last end.
    Makespan,
}

impl Rule {
    /// Every rule, in the order the verifier checks them.
    pub const ALL: [Rule; 14] = [
        Rule::Format,
        Rule::Allocation,
        Rule::Traits,
        Rule::Arrival,
        Rule::Execution,
        Rule::TaskEnd,
        Rule::Milestone,
        Rule::OneTaskAtATime,
        Rule::Legs,
        Rule::Travel,
        Rule::Precedence,
        Rule::Mutex,
        Rule::Path,
        Rule::Makespan,
    ];

    /// The rule's name in messages (`one-task-at-a-time`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Rule::Format => "format",
            Rule::Allocation => "allocation",
            Rule::Traits => "traits",
            Rule::Arrival => "arrival",
            Rule::Execution => "execution",
            Rule::TaskEnd => "task-end",
            Rule::Milestone => "milestone",
            Rule::OneTaskAtATime => "one-task-at-a-time",
            Rule::Legs => "legs",
            Rule::Travel => "travel",
            Rule::Precedence => "precedence",
            Rule::Mutex => "mutex",
            Rule::Path => "path",
            Rule::Makespan => "makespan",
        }
    }
}

impl fmt::Display for Rule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One broken rule, with the items and numbers that show it.
#[derive(Clone, Debug, PartialEq)]
pub struct Violation {
    pub rule: Rule,
    pub message: String,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.rule, self.message)
    }
}

/// Checks `solution` against `problem`; returns every violation (empty:
/// valid).
///
/// A status other than `solved` means there is no schedule to check: the
/// result is then one [`Rule::Format`] violation saying so (besides a wrong
/// format tag or problem name).
///
/// ```
/// use itags::problem::Problem;
/// use itags::solution::{verify::verify, SolutionFile};
/// let (problem, _) = Problem::parse(r#"{
///   "format": "itags-problem/1", "name": "one", "traits": ["t"], "map": "open",
///   "species": [{"name": "s", "traits": {"t": 1}, "speed": 2, "radius": 0, "space": "ground"}],
///   "robots": [{"name": "r", "species": "s", "at": [0, 0]}],
///   "tasks": [{"name": "go", "requires": {"t": 1}, "duration": 1, "from": [4, 0]}]
/// }"#, None).unwrap();
/// let solution: SolutionFile = serde_json::from_str(r#"{
///   "format": "itags-solution/1", "problem": "one", "status": "solved", "makespan": 3,
///   "allocation": {"go": ["r"]},
///   "tasks": [{"name": "go", "coalition": ["r"], "start": 2, "end": 3, "paths": {"r": [[4, 0]]}}],
///   "robots": [{"name": "r", "legs": [{"to_task": "go", "depart": 0, "arrive": 2, "path": [[0, 0], [4, 0]]}]}]
/// }"#).unwrap();
/// assert!(verify(&problem, &solution).is_empty());
/// ```
pub fn verify(problem: &Problem, solution: &SolutionFile) -> Vec<Violation> {
    let mut v = Verifier {
        problem,
        out: Vec::new(),
        spaces: Vec::new(),
    };
    v.spaces = problem
        .species()
        .iter()
        .map(|s| SpaceCheck::new(problem, s.space, s.radius))
        .collect();
    v.run(solution);
    v.out
}

/// The [`Rule::Path`] check alone: whether a robot of `species` may follow
/// `path` (a single point: may stand there). `Err` says which segment and
/// why, with the obstacle, region or bounds and the point.
pub fn check_path(problem: &Problem, species: SpeciesId, path: &[Point]) -> Result<(), String> {
    if path.is_empty() {
        return Err("the path is empty".to_string());
    }
    if let Some(p) = path.iter().find(|p| !p.is_finite()) {
        return Err(format!("point {} is not finite", pt(*p)));
    }
    let s = &problem.species()[species.index()];
    match SpaceCheck::new(problem, s.space, s.radius).check_path(path) {
        None => Ok(()),
        Some((why, more)) => Err(format!("{why}{}", more_segments(more))),
    }
}

// ---------------------------------------------------------------------------
// Numbers and comparisons.

fn scale(values: &[f64]) -> f64 {
    values.iter().fold(1.0f64, |m, v| m.max(v.abs()))
}

/// `a >= b` within the time tolerance.
fn geq(a: f64, b: f64) -> bool {
    a >= b - TIME_TOLERANCE * scale(&[a, b])
}

/// `a == b` within the time tolerance.
fn eq(a: f64, b: f64) -> bool {
    (a - b).abs() <= TIME_TOLERANCE * scale(&[a, b])
}

/// Whether two points coincide within the tolerance.
fn near(p: Point, q: Point) -> bool {
    p.distance(q) <= TIME_TOLERANCE * scale(&[p.x, p.y, q.x, q.y])
}

/// A number for a message: as Rust prints it when short, else rounded to 9
/// decimals.
fn num(x: f64) -> String {
    let s = format!("{x}");
    if s.len() <= 12 {
        return s;
    }
    let t = format!("{x:.9}");
    if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    }
}

/// " (and n more segments)", or nothing for none.
fn more_segments(n: usize) -> String {
    match n {
        0 => String::new(),
        1 => " (and 1 more segment)".to_string(),
        n => format!(" (and {n} more segments)"),
    }
}

fn pt(p: Point) -> String {
    format!("({}, {})", num(p.x), num(p.y))
}

fn names(list: &[&str]) -> String {
    let quoted: Vec<String> = list.iter().map(|n| format!("\"{n}\"")).collect();
    format!("[{}]", quoted.join(", "))
}

// ---------------------------------------------------------------------------
// Free space of one species.

/// Where a disc of one radius may be in one space.
struct SpaceCheck<'a> {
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
    fn new(problem: &'a Problem, space: SpaceId, radius: f64) -> SpaceCheck<'a> {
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
    fn check_path(&self, path: &[Point]) -> Option<(String, usize)> {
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
            let inside = p.x - r >= bounds.min.x - CLEARANCE_TOLERANCE
                && p.x + r <= bounds.max.x + CLEARANCE_TOLERANCE
                && p.y - r >= bounds.min.y - CLEARANCE_TOLERANCE
                && p.y + r <= bounds.max.y + CLEARANCE_TOLERANCE;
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
        let reach = r + CLEARANCE_TOLERANCE;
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
            .filter(|(t0, t1)| (t1 - t0) * len > 1e-12)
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
            let eps = ((t1 - t0) * len * 1e-3).clamp(1e-8, 1e-7);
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
                if dist < r - CLEARANCE_TOLERANCE {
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
        let probe = (r - CLEARANCE_TOLERANCE).max(0.0);
        let step = (r / 4.0).clamp(1e-3, 0.05);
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
        for i in 0..=n {
            let s = lerp(a, b, i as f64 / n as f64);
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
                        ))
                    }
                }
            }
        }
        None
    }
}

/// Whether `p` lies in the box (edges included, with a little slack).
fn in_box(bx: &Rect, p: Point) -> bool {
    bx.expanded(LENGTH_EPS * 10.0).contains_disc(p, 0.0)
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

// ---------------------------------------------------------------------------
// The checks.

struct Verifier<'a> {
    problem: &'a Problem,
    out: Vec<Violation>,
    /// One per species.
    spaces: Vec<SpaceCheck<'a>>,
}

/// What the checks know of one task after reading `tasks`.
struct Planned<'s> {
    plan: &'s TaskPlan,
    /// The coalition's known robots, without repeats, in the given order.
    coalition: Vec<RobotId>,
    /// Start and end, when both are finite.
    times: Option<(f64, f64)>,
}

impl<'a> Verifier<'a> {
    fn push(&mut self, rule: Rule, message: String) {
        self.out.push(Violation { rule, message });
    }

    fn task_name(&self, t: TaskId) -> &'a str {
        &self.problem.tasks()[t.index()].name
    }

    fn robot_name(&self, r: RobotId) -> &'a str {
        &self.problem.robots()[r.index()].name
    }

    fn run(&mut self, solution: &SolutionFile) {
        let problem = self.problem;
        if solution.format != SOLUTION_FORMAT {
            self.push(
                Rule::Format,
                format!(
                    "format is \"{}\", expected \"{SOLUTION_FORMAT}\"",
                    solution.format
                ),
            );
        }
        if solution.problem != problem.name() {
            self.push(
                Rule::Format,
                format!(
                    "the solution is for problem \"{}\", not \"{}\"",
                    solution.problem,
                    problem.name()
                ),
            );
        }
        if solution.status != crate::solution::Status::Solved {
            let reason = solution
                .reason
                .as_ref()
                .map_or_else(String::new, |r| format!(" ({r})"));
            self.push(
                Rule::Format,
                format!(
                    "status \"{}\"{reason}: there is no schedule to verify",
                    solution.status
                ),
            );
            return;
        }
        let missing: Vec<&str> = [
            ("makespan", solution.makespan.is_none()),
            ("allocation", solution.allocation.is_none()),
            ("tasks", solution.tasks.is_none()),
            ("robots", solution.robots.is_none()),
        ]
        .iter()
        .filter(|(_, m)| *m)
        .map(|(k, _)| *k)
        .collect();
        if !missing.is_empty() {
            self.push(
                Rule::Format,
                format!(
                    "status \"solved\" but no {}",
                    missing
                        .iter()
                        .map(|k| format!("\"{k}\""))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            );
            return;
        }
        let (Some(makespan), Some(allocation), Some(tasks), Some(robots)) = (
            solution.makespan,
            &solution.allocation,
            &solution.tasks,
            &solution.robots,
        ) else {
            return;
        };

        self.check_allocation(allocation);
        let planned = self.read_tasks(tasks, allocation);
        self.check_robot_names(robots);
        for (t, p) in planned.iter().enumerate() {
            if let Some(p) = p {
                self.check_traits(TaskId::from(t), p);
                self.check_execution(TaskId::from(t), p);
            }
        }
        for r in 0..problem.robots().len() {
            self.check_robot(RobotId::from(r), &planned, robots);
        }
        self.check_pairs(&planned);
        self.check_makespan(makespan, &planned);
    }

    /// Unknown or repeated robot names in a coalition (`what` says whose).
    fn check_coalition_names(&mut self, what: &str, coalition: &[String]) {
        let mut seen = BTreeSet::new();
        for name in coalition {
            if self.problem.robot_by_name(name).is_none() {
                self.push(
                    Rule::Allocation,
                    format!("{what} names unknown robot \"{name}\""),
                );
            }
            if !seen.insert(name.as_str()) {
                self.push(
                    Rule::Allocation,
                    format!("{what} names robot \"{name}\" more than once"),
                );
            }
        }
    }

    fn check_allocation(&mut self, allocation: &BTreeMap<String, Vec<String>>) {
        for (task, coalition) in allocation {
            if self.problem.task_by_name(task).is_none() {
                self.push(
                    Rule::Allocation,
                    format!("allocation names unknown task \"{task}\""),
                );
            }
            self.check_coalition_names(&format!("the allocation of task \"{task}\""), coalition);
        }
        for t in self.problem.tasks() {
            if !allocation.contains_key(&t.name) {
                self.push(
                    Rule::Allocation,
                    format!("task \"{}\" is missing from allocation", t.name),
                );
            }
        }
    }

    /// Checks the names in `tasks` and returns, per problem task, its first
    /// plan.
    fn read_tasks<'s>(
        &mut self,
        tasks: &'s [TaskPlan],
        allocation: &BTreeMap<String, Vec<String>>,
    ) -> Vec<Option<Planned<'s>>> {
        let problem = self.problem;
        let mut planned: Vec<Option<Planned<'s>>> =
            (0..problem.tasks().len()).map(|_| None).collect();
        let mut count = vec![0usize; problem.tasks().len()];
        for plan in tasks {
            let Some(t) = problem.task_by_name(&plan.name) else {
                self.push(
                    Rule::Allocation,
                    format!("tasks lists unknown task \"{}\"", plan.name),
                );
                continue;
            };
            count[t.index()] += 1;
            if count[t.index()] == 2 {
                let n = tasks.iter().filter(|p| p.name == plan.name).count();
                self.push(
                    Rule::Allocation,
                    format!("task \"{}\" appears {n} times in tasks", plan.name),
                );
            }
            if planned[t.index()].is_some() {
                continue;
            }
            self.check_coalition_names(
                &format!("the coalition of task \"{}\"", plan.name),
                &plan.coalition,
            );
            if let Some(allocated) = allocation.get(&plan.name) {
                let a: BTreeSet<&str> = allocated.iter().map(String::as_str).collect();
                let c: BTreeSet<&str> = plan.coalition.iter().map(String::as_str).collect();
                if a != c {
                    let c: Vec<&str> = plan.coalition.iter().map(String::as_str).collect();
                    let a: Vec<&str> = allocated.iter().map(String::as_str).collect();
                    self.push(
                        Rule::Allocation,
                        format!(
                            "task \"{}\": coalition {} in tasks differs from allocation {}",
                            plan.name,
                            names(&c),
                            names(&a)
                        ),
                    );
                }
            }
            let mut coalition: Vec<RobotId> = Vec::new();
            for name in &plan.coalition {
                if let Some(r) = problem.robot_by_name(name) {
                    if !coalition.contains(&r) {
                        coalition.push(r);
                    }
                }
            }
            let times = if plan.start.is_finite() && plan.end.is_finite() {
                Some((plan.start, plan.end))
            } else {
                self.push(
                    Rule::Format,
                    format!(
                        "task \"{}\": start {} and end {} must be finite",
                        plan.name,
                        num(plan.start),
                        num(plan.end)
                    ),
                );
                None
            };
            planned[t.index()] = Some(Planned {
                plan,
                coalition,
                times,
            });
        }
        for (t, task) in problem.tasks().iter().enumerate() {
            if count[t] == 0 {
                self.push(
                    Rule::Allocation,
                    format!("task \"{}\" is missing from tasks", task.name),
                );
            }
        }
        planned
    }

    fn check_robot_names(&mut self, robots: &[RobotPlan]) {
        let mut count: BTreeMap<&str, usize> = BTreeMap::new();
        for plan in robots {
            if self.problem.robot_by_name(&plan.name).is_none() {
                self.push(
                    Rule::Allocation,
                    format!("robots lists unknown robot \"{}\"", plan.name),
                );
            }
            *count.entry(plan.name.as_str()).or_default() += 1;
        }
        for (name, n) in count {
            if n > 1 {
                self.push(
                    Rule::Allocation,
                    format!("robot \"{name}\" appears {n} times in robots"),
                );
            }
        }
    }

    fn check_traits(&mut self, t: TaskId, p: &Planned) {
        let problem = self.problem;
        let desired = problem.desired_traits();
        let q = problem.robot_traits();
        for (u, trait_name) in problem.traits().iter().enumerate() {
            let need = desired.get(t.index(), u);
            if need <= 0.0 {
                continue;
            }
            let have: f64 = p.coalition.iter().map(|r| q.get(r.index(), u)).sum();
            if have < need * (1.0 - TRAIT_TOLERANCE) {
                let members: Vec<&str> = p.coalition.iter().map(|&r| self.robot_name(r)).collect();
                self.push(
                    Rule::Traits,
                    format!(
                        "task \"{}\": coalition {} has {trait_name} {}, but the task requires {}",
                        self.task_name(t),
                        names(&members),
                        num(have),
                        num(need)
                    ),
                );
            }
        }
    }

    /// A path with a point that is not finite is reported and not checked
    /// further.
    fn finite_path(&mut self, what: &str, path: &[Point]) -> bool {
        if let Some(p) = path.iter().find(|p| !p.is_finite()) {
            self.push(
                Rule::Format,
                format!("{what}: point {} is not finite", pt(*p)),
            );
            return false;
        }
        true
    }

    fn check_free(&mut self, what: &str, r: RobotId, path: &[Point]) {
        let species = self.problem.robots()[r.index()].species;
        if let Some((why, more)) = self.spaces[species.index()].check_path(path) {
            self.push(Rule::Path, format!("{what}: {why}{}", more_segments(more)));
        }
    }

    fn check_execution(&mut self, t: TaskId, p: &Planned) {
        let problem = self.problem;
        let task = &problem.tasks()[t.index()];
        let name = self.task_name(t);
        let (from, to) = (problem.point(task.from.point), problem.point(task.to.point));
        // The slowest member: (robot, length, speed, time).
        let mut slowest: Option<(RobotId, f64, f64, f64)> = None;
        for &r in &p.coalition {
            let robot = self.robot_name(r);
            let what = format!("task \"{name}\": execution path of robot \"{robot}\"");
            let Some(path) = p.plan.paths.get(robot) else {
                self.push(
                    Rule::Execution,
                    format!("task \"{name}\": no execution path for robot \"{robot}\""),
                );
                continue;
            };
            let (Some(&first), Some(&last)) = (path.first(), path.last()) else {
                self.push(Rule::Execution, format!("{what} is empty"));
                continue;
            };
            if !self.finite_path(&what, path) {
                continue;
            }
            if !near(first, from) {
                self.push(
                    Rule::Execution,
                    format!(
                        "{what} starts at {}, not at the task's from {}",
                        pt(first),
                        pt(from)
                    ),
                );
            }
            if !near(last, to) {
                self.push(
                    Rule::Execution,
                    format!(
                        "{what} ends at {}, not at the task's to {}",
                        pt(last),
                        pt(to)
                    ),
                );
            }
            self.check_free(&what, r, path);
            let length = polyline_length(path);
            let speed = problem.robot_species(r).speed;
            let time = length / speed;
            if slowest.is_none_or(|s| time > s.3) {
                slowest = Some((r, length, speed, time));
            }
        }
        for robot in p.plan.paths.keys() {
            if !p.plan.coalition.contains(robot) {
                self.push(
                    Rule::Execution,
                    format!(
                        "task \"{name}\": execution path for robot \"{robot}\", which is not in its coalition"
                    ),
                );
            }
        }
        let Some((start, end)) = p.times else { return };
        let duration = task.duration;
        if p.coalition.is_empty() && task.is_milestone() {
            if !geq(start, 0.0) {
                self.push(
                    Rule::Milestone,
                    format!(
                        "milestone \"{name}\" starts at {}, before time 0",
                        num(start)
                    ),
                );
            }
            if !eq(end, start + duration) {
                self.push(
                    Rule::Milestone,
                    format!(
                        "milestone \"{name}\" has no robots, so it ends exactly at start {} + duration {} = {}, not at {}",
                        num(start),
                        num(duration),
                        num(start + duration),
                        num(end)
                    ),
                );
            }
            return;
        }
        if !geq(start, 0.0) {
            self.push(
                Rule::Arrival,
                format!("task \"{name}\" starts at {}, before time 0", num(start)),
            );
        }
        let exec = slowest.map_or(0.0, |s| s.3);
        let need = start + exec + duration;
        if !geq(end, need) {
            let why = match slowest {
                Some((r, length, speed, _)) => format!(
                    " (robot \"{}\": length {} at speed {})",
                    self.robot_name(r),
                    num(length),
                    num(speed)
                ),
                None => String::new(),
            };
            self.push(
                Rule::TaskEnd,
                format!(
                    "task \"{name}\" ends at {}, before start {} + execution {}{why} + duration {} = {}",
                    num(end),
                    num(start),
                    num(exec),
                    num(duration),
                    num(need)
                ),
            );
        }
    }

    /// A robot's legs, and that its tasks do not overlap.
    fn check_robot(&mut self, r: RobotId, planned: &[Option<Planned>], robots: &[RobotPlan]) {
        let problem = self.problem;
        let robot = self.robot_name(r);
        let species = problem.robot_species(r);
        let mine: Vec<TaskId> = (0..planned.len())
            .filter(|&t| {
                planned[t]
                    .as_ref()
                    .is_some_and(|p| p.coalition.contains(&r))
            })
            .map(TaskId::from)
            .collect();
        self.check_overlap(r, &mine, planned);
        let plan = robots.iter().find(|p| p.name == robot);
        let Some(plan) = plan else {
            if !mine.is_empty() {
                let tasks: Vec<&str> = mine.iter().map(|&t| self.task_name(t)).collect();
                self.push(
                    Rule::Legs,
                    format!(
                        "robot \"{robot}\" is in the coalition of {} {} but has no entry in robots",
                        if tasks.len() == 1 { "task" } else { "tasks" },
                        names(&tasks)
                    ),
                );
            }
            return;
        };

        // The legs name exactly the robot's tasks, each once.
        let mut leg_of: BTreeMap<TaskId, usize> = BTreeMap::new();
        for (k, leg) in plan.legs.iter().enumerate() {
            let Some(t) = problem.task_by_name(&leg.to_task) else {
                self.push(
                    Rule::Legs,
                    format!(
                        "robot \"{robot}\": leg {} goes to unknown task \"{}\"",
                        k + 1,
                        leg.to_task
                    ),
                );
                continue;
            };
            if planned[t.index()].is_some() && !mine.contains(&t) {
                self.push(
                    Rule::Legs,
                    format!(
                        "robot \"{robot}\": leg {} goes to task \"{}\", but the robot is not in its coalition",
                        k + 1,
                        leg.to_task
                    ),
                );
            }
            if let Some(j) = leg_of.get(&t) {
                self.push(
                    Rule::Legs,
                    format!(
                        "robot \"{robot}\": leg {} goes to task \"{}\" again (leg {} did)",
                        k + 1,
                        leg.to_task,
                        j + 1
                    ),
                );
            } else {
                leg_of.insert(t, k);
            }
        }
        for &t in &mine {
            if !leg_of.contains_key(&t) {
                self.push(
                    Rule::Legs,
                    format!(
                        "robot \"{robot}\" is in the coalition of task \"{}\" but has no leg to it",
                        self.task_name(t)
                    ),
                );
            }
        }

        // Leg by leg: where it starts and ends, when, how fast.
        let start_at = problem.point(problem.robots()[r.index()].at.point);
        // Where the robot is before the leg (None: unknown) and in words.
        let mut pos: Option<(Point, String)> = Some((start_at, "its start".to_string()));
        // The previous leg's task, when known.
        let mut prev: Option<TaskId> = None;
        for (k, leg) in plan.legs.iter().enumerate() {
            let n = k + 1;
            let Some(t) = problem.task_by_name(&leg.to_task) else {
                pos = None;
                prev = None;
                continue;
            };
            let task_name = self.task_name(t);
            let task = &problem.tasks()[t.index()];
            let from = problem.point(task.from.point);
            let what = format!("robot \"{robot}\", leg {n} (to task \"{task_name}\")");
            let mut length = None;
            match (leg.path.first(), leg.path.last()) {
                (Some(&first), Some(&last)) => {
                    if self.finite_path(&what, &leg.path) {
                        if let Some((p, where_)) = &pos {
                            if !near(first, *p) {
                                self.push(
                                    Rule::Legs,
                                    format!(
                                        "{what}: path starts at {}, but the robot is at {} ({where_})",
                                        pt(first),
                                        pt(*p)
                                    ),
                                );
                            }
                        }
                        if !near(last, from) {
                            self.push(
                                Rule::Legs,
                                format!(
                                    "{what}: path ends at {}, not at the task's from {}",
                                    pt(last),
                                    pt(from)
                                ),
                            );
                        }
                        self.check_free(&what, r, &leg.path);
                        length = Some(polyline_length(&leg.path));
                    }
                }
                _ => self.push(Rule::Legs, format!("{what}: path is empty")),
            }
            let times = planned[t.index()].as_ref().and_then(|p| p.times);
            let prev_times = prev.and_then(|u| planned[u.index()].as_ref()?.times);
            if !(leg.depart.is_finite() && leg.arrive.is_finite()) {
                self.push(
                    Rule::Format,
                    format!(
                        "{what}: depart {} and arrive {} must be finite",
                        num(leg.depart),
                        num(leg.arrive)
                    ),
                );
            } else {
                let (depart, arrive) = (leg.depart, leg.arrive);
                if k == 0 && !geq(depart, 0.0) {
                    self.push(
                        Rule::Legs,
                        format!("{what}: departs at {}, before time 0", num(depart)),
                    );
                }
                if let (Some(u), Some((ps, pe))) = (prev, prev_times) {
                    let prev_name = self.task_name(u);
                    match times {
                        Some((s, _)) if !geq(s, ps) => self.push(
                            Rule::Legs,
                            format!(
                                "{what}: task \"{task_name}\" starts at {}, before the previous leg's task \"{prev_name}\" at {}: legs must follow the order of the robot's tasks",
                                num(s),
                                num(ps)
                            ),
                        ),
                        // The two tasks overlap: reported as one task at a time.
                        Some((s, _)) if !geq(s, pe) => {}
                        _ if !geq(depart, pe) => self.push(
                            Rule::Legs,
                            format!(
                                "{what}: departs at {}, before the previous task \"{prev_name}\" ends at {}",
                                num(depart),
                                num(pe)
                            ),
                        ),
                        _ => {}
                    }
                }
                if let Some(length) = length {
                    let need = length / species.speed;
                    let took = arrive - depart;
                    if took < need - TIME_TOLERANCE * scale(&[depart, arrive, need]) {
                        self.push(
                            Rule::Travel,
                            format!(
                                "{what}: departs at {} and arrives at {}, {} s for length {} at speed {}, which needs {} s",
                                num(depart),
                                num(arrive),
                                num(took),
                                num(length),
                                num(species.speed),
                                num(need)
                            ),
                        );
                    }
                }
                if let Some((s, _)) = times {
                    if !geq(s, arrive) {
                        self.push(
                            Rule::Arrival,
                            format!(
                                "robot \"{robot}\" arrives at task \"{task_name}\" at {}, after it starts at {}",
                                num(arrive),
                                num(s)
                            ),
                        );
                    }
                }
            }
            pos = Some((
                problem.point(task.to.point),
                format!("the end of task \"{task_name}\""),
            ));
            prev = Some(t);
        }
    }

    /// A robot's tasks, by start, do not overlap.
    fn check_overlap(&mut self, r: RobotId, mine: &[TaskId], planned: &[Option<Planned>]) {
        let mut timed: Vec<(f64, f64, TaskId)> = mine
            .iter()
            .filter_map(|&t| {
                let (s, e) = planned[t.index()].as_ref()?.times?;
                Some((s, e, t))
            })
            .collect();
        timed.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.total_cmp(&y.1)));
        for w in timed.windows(2) {
            let ((_, pe, a), (s, _, b)) = (w[0], w[1]);
            if !geq(s, pe) {
                self.push(
                    Rule::OneTaskAtATime,
                    format!(
                        "robot \"{}\": task \"{}\" starts at {} before task \"{}\" ends at {}",
                        self.robot_name(r),
                        self.task_name(b),
                        num(s),
                        self.task_name(a),
                        num(pe)
                    ),
                );
            }
        }
    }

    fn check_pairs(&mut self, planned: &[Option<Planned>]) {
        let times = |t: TaskId| planned[t.index()].as_ref().and_then(|p| p.times);
        for &(a, b) in self.problem.precedence() {
            if let (Some((_, ea)), Some((sb, _))) = (times(a), times(b)) {
                if !geq(sb, ea) {
                    self.push(
                        Rule::Precedence,
                        format!(
                            "task \"{}\" starts at {} before task \"{}\" ends at {}",
                            self.task_name(b),
                            num(sb),
                            self.task_name(a),
                            num(ea)
                        ),
                    );
                }
            }
        }
        for &(a, b) in self.problem.mutex() {
            if let (Some((sa, ea)), Some((sb, eb))) = (times(a), times(b)) {
                if !geq(sb, ea) && !geq(sa, eb) {
                    self.push(
                        Rule::Mutex,
                        format!(
                            "tasks \"{}\" [{}, {}] and \"{}\" [{}, {}] overlap",
                            self.task_name(a),
                            num(sa),
                            num(ea),
                            self.task_name(b),
                            num(sb),
                            num(eb)
                        ),
                    );
                }
            }
        }
    }

    fn check_makespan(&mut self, makespan: f64, planned: &[Option<Planned>]) {
        if !makespan.is_finite() {
            self.push(
                Rule::Format,
                format!("makespan {} is not finite", num(makespan)),
            );
            return;
        }
        let last = (0..planned.len())
            .filter_map(|t| Some((planned[t].as_ref()?.times?.1, TaskId::from(t))))
            .max_by(|x, y| x.0.total_cmp(&y.0));
        match last {
            Some((end, t)) if !eq(makespan, end) => self.push(
                Rule::Makespan,
                format!(
                    "makespan is {}, but the last task \"{}\" ends at {}",
                    num(makespan),
                    self.task_name(t),
                    num(end)
                ),
            ),
            None if !eq(makespan, 0.0) => self.push(
                Rule::Makespan,
                format!("makespan is {}, but without tasks it is 0", num(makespan)),
            ),
            _ => {}
        }
    }
}
