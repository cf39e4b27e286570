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
//!   each piece, and two points just beside it (at
//!   [`geometry::seam_probe`](crate::geometry::seam_probe), the distance
//!   the motion layer probes at too), are tested; this is exact down to
//!   seams of about 1e-8;
//! - for r > 0, no edge of such an obstacle comes closer than r;
//! - when the space has regions, the middle of every piece lies inside or on
//!   a region (exact), and for r > 0 the disc stays on the regions. The
//!   latter is checked **by sampling**: points every `min(0.05, r / 4)`
//!   (no finer than 0.001) along the segment, each with eight probes at
//!   distance r around it, must each lie inside or on some region of the
//!   space. A notch narrower than the sampling step can slip through.
//!
//! Clearances may fall short of the radius by [`VERIFIER_CLEARANCE_SLACK`].
//!
//! # Times
//!
//! Times, lengths and points are compared within [`tolerance`]: an
//! absolute [`ABSOLUTE_TOLERANCE`] plus [`RELATIVE_TOLERANCE`] of the
//! largest magnitude compared, a few thousand times what f64 rounding of
//! the scheduler's sums can reach, and so a millisecond or a millimetre
//! even at the edge of the documented ranges (docs/scheduling.md, "How
//! exact the verifier is"); trait totals with
//! [`TRAIT_TOLERANCE`](crate::problem::TRAIT_TOLERANCE).

mod legs;
mod rules;
mod space;

use std::fmt;

use super::file::SolutionFile;
use crate::geometry::Point;
use crate::problem::{Problem, SpeciesId};
use rules::Verifier;
use space::SpaceCheck;

/// The absolute part of [`tolerance`], in seconds or metres.
pub const ABSOLUTE_TOLERANCE: f64 = 1e-9;

/// The relative part of [`tolerance`]: of the largest magnitude compared.
pub const RELATIVE_TOLERANCE: f64 = 1e-12;

/// How far apart times (or lengths, or coordinates) may be and still count
/// as equal when `values` are compared: [`ABSOLUTE_TOLERANCE`] plus
/// [`RELATIVE_TOLERANCE`] of the largest |value|. At a clock of 1e7 s that
/// is 1e-5 s; f64 rounds such a clock to about 2e-9 s.
///
/// ```
/// use itags::solution::verify::tolerance;
/// assert!((tolerance(&[3.0, -2.0]) - (1e-9 + 3e-12)).abs() < 1e-24);
/// assert!(tolerance(&[1.8e7]) < 1e-4);
/// ```
pub fn tolerance(values: &[f64]) -> f64 {
    let largest = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    ABSOLUTE_TOLERANCE + RELATIVE_TOLERANCE * largest
}

/// How far (map units) a clearance may fall short of the robot's radius and
/// still count as enough. The verifier's slack: looser than the motion
/// layer's own `PLANNER_CLEARANCE_SLACK` (1e-9), so that a path the planner
/// accepts is not rejected here over rounding.
pub const VERIFIER_CLEARANCE_SLACK: f64 = 1e-7;

/// The rules a solution must keep; each violation names one. Declared in
/// the order the verifier's checks begin (violations of one rule may be
/// found among another's checks).
#[derive(
    Clone,
    Copy,
    Debug,
    PartialEq,
    Eq,
    Hash,
    PartialOrd,
    Ord,
    strum::Display,
    strum::EnumIter,
    strum::IntoStaticStr,
)]
pub enum Rule {
    /// The document itself: format tag, problem name, status, missing keys,
    /// numbers that are not finite.
    #[strum(serialize = "format")]
    Format,
    /// Tasks and robots named in `allocation`, `tasks` and `robots`.
    #[strum(serialize = "allocation")]
    Allocation,
    /// Every coalition reaches its task's trait requirements.
    #[strum(serialize = "traits")]
    Traits,
    /// Every member has arrived at the task's `from` by its start.
    #[strum(serialize = "arrival")]
    Arrival,
    /// Execution paths: one per member, from the task's `from` to its `to`.
    #[strum(serialize = "execution")]
    Execution,
    /// A task ends no earlier than start + execution + duration.
    #[strum(serialize = "task-end")]
    TaskEnd,
    /// A milestone without robots takes exactly its duration.
    #[strum(serialize = "milestone")]
    Milestone,
    /// A robot's tasks do not overlap in time.
    #[strum(serialize = "one-task-at-a-time")]
    OneTaskAtATime,
    /// A robot's legs: one before each of its tasks, in order, each from
    /// where the robot was to the task's `from`, departing after the
    /// previous task ends.
    #[strum(serialize = "legs")]
    Legs,
    /// No leg is faster than the robot's speed allows.
    #[strum(serialize = "travel")]
    Travel,
    /// Precedence pairs: b starts after a ends.
    #[strum(serialize = "precedence")]
    Precedence,
    /// Mutex pairs: the two intervals do not overlap.
    #[strum(serialize = "mutex")]
    Mutex,
    /// Every path lies in its robot's free space.
    #[strum(serialize = "path")]
    Path,
    /// The makespan is the last end.
    #[strum(serialize = "makespan")]
    Makespan,
}

impl Rule {
    /// The rule's name in messages (`one-task-at-a-time`, ...).
    pub fn name(self) -> &'static str {
        self.into()
    }
}

/// One broken rule, with the items and numbers that show it.
#[derive(Clone, Debug, PartialEq)]
pub struct Violation {
    /// The rule broken.
    pub rule: Rule,
    /// What breaks it, naming the items and numbers involved.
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
    Verifier::new(problem).violations(solution)
}

/// The [`Rule::Path`] check alone: whether a robot of `species` may follow
/// `path` (a single point: may stand there). The violation says which
/// segment and why, with the obstacle, region or bounds and the point.
pub fn check_path(problem: &Problem, species: SpeciesId, path: &[Point]) -> Result<(), Violation> {
    let violation = |message: String| Violation {
        rule: Rule::Path,
        message,
    };
    if path.is_empty() {
        return Err(violation("the path is empty".to_string()));
    }
    if let Some(p) = path.iter().find(|p| !p.is_finite()) {
        return Err(violation(format!("point {} is not finite", pt(*p))));
    }
    let s = &problem.species()[species.index()];
    match SpaceCheck::new(problem, s.space, s.radius).check_path(path) {
        None => Ok(()),
        Some((why, more)) => Err(violation(format!("{why}{}", more_segments(more)))),
    }
}

// ---------------------------------------------------------------------------
// Numbers and comparisons.

/// `a >= b` within the [`tolerance`].
fn geq(a: f64, b: f64) -> bool {
    a >= b - tolerance(&[a, b])
}

/// `a == b` within the [`tolerance`].
fn eq(a: f64, b: f64) -> bool {
    (a - b).abs() <= tolerance(&[a, b])
}

/// Whether two points coincide within the [`tolerance`].
fn near(p: Point, q: Point) -> bool {
    p.distance(q) <= tolerance(&[p.x, p.y, q.x, q.y])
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
