//! The motion layer: can a robot of this species get from a to b, along
//! which path, and how long is it.
//!
//! Each species moves in the free space of its (space, radius) pair; species
//! that share both share one [`FreeSpace`] and one planner. Answers between
//! the problem's points (failures too) are memoised per free space, in a
//! symmetric table safe to share between threads (dense while small,
//! hashed by pair beyond: see `memo.rs`).
//!
//! ```
//! use itags::motion::{Motion, PlannerKind};
//! use itags::problem::{Problem, SpeciesId, PointId};
//! let (problem, _) = Problem::load(std::path::Path::new("../../examples/small.json")).unwrap();
//! let motion = Motion::new(&problem, PlannerKind::Visibility, 0);
//! let truck = SpeciesId(0);
//! let (a, b) = (problem.robots()[0].at.point, problem.tasks()[0].from.point);
//! let length = motion.length(truck, a, b).unwrap();
//! assert!(length >= problem.point(a).distance(problem.point(b)));
//! assert_eq!(motion.length(truck, b, a).unwrap(), length, "symmetric");
//! assert_eq!(motion.stats().hits, 1);
//! ```

mod astar;
mod freespace;
pub mod lazy_prm;
mod memo;
pub(crate) mod reach;
mod roadmap;
pub mod straight;
pub mod visibility;

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use memo::Memo;
use std::time::Instant;

pub use freespace::{Corner, FreeSpace, NotFree, PLANNER_CLEARANCE_SLACK};
pub use reach::unreachable;

use crate::geometry::{Point, Rect, polyline_length};
pub use crate::problem::PlannerKind;
use crate::problem::{PointId, Problem, SpeciesId};
use crate::world::Map;

/// Why there is no path.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MotionError {
    /// The start point (given) is not in the species' free space, for the
    /// reason given; no planner is tried.
    #[error("the start {0} is not free: {1}")]
    StartNotFree(Point, NotFree),
    /// The goal point (given) is not in the species' free space, for the
    /// reason given; no planner is tried.
    #[error("the goal {0} is not free: {1}")]
    GoalNotFree(Point, NotFree),
    /// An exact planner (visibility) proved that no path joins the two
    /// points: they lie in different parts of the free space.
    #[error("the goal cannot be reached from the start")]
    Unreachable,
    /// The straight planner's only candidate, the segment, leaves the free
    /// space; another path may exist.
    #[error("the straight line is blocked")]
    Blocked,
    /// A sampling planner's deadline passed before it found a path.
    #[error("timed out after {seconds} s with a roadmap of {nodes} nodes")]
    Timeout {
        /// The deadline that passed, in seconds.
        seconds: f64,
        /// Roadmap samples searched before giving up.
        nodes: usize,
    },
    /// A sampling planner gave up: the goal may be unreachable, or the way
    /// too narrow for the samples.
    #[error(
        "no path found in a roadmap of {nodes} nodes (the goal may be unreachable, or the way too narrow for sampling; the visibility planner is exact)"
    )]
    NotFound {
        /// Samples in the largest roadmap searched.
        nodes: usize,
    },
}

impl MotionError {
    /// A short stable name, for machine-readable output.
    pub fn kind(&self) -> &'static str {
        match self {
            MotionError::StartNotFree(..) => "start-not-free",
            MotionError::GoalNotFree(..) => "goal-not-free",
            MotionError::Unreachable => "unreachable",
            MotionError::Blocked => "blocked",
            MotionError::NotFound { .. } => "not-found",
            MotionError::Timeout { .. } => "timeout",
        }
    }
}

/// A motion planner for one free space. Implementations must be
/// deterministic: the same query gives the same path whatever was asked
/// before and on whichever thread.
pub trait SpacePlanner: Send + Sync {
    /// A collision-free polyline from `from` to `to` (a single point when
    /// they are equal).
    fn plan(&self, from: Point, to: Point) -> Result<Vec<Point>, MotionError>;

    /// Builds now what the planner would build on its first query (a
    /// visibility graph grows with the square of the map's corners), giving
    /// up with false as soon as `stop` says so; a later query then builds
    /// it. The default builds nothing.
    fn prepare(&self, stop: &dyn Fn() -> bool) -> bool {
        let _ = stop;
        true
    }
}

/// The planner `kind` names, for one free space; `seed` seeds sampling
/// planners, `area` bounds their sampling where the space is unbounded.
pub fn planner_for(
    kind: PlannerKind,
    space: Arc<FreeSpace>,
    seed: u64,
    area: Rect,
) -> Box<dyn SpacePlanner> {
    match kind {
        PlannerKind::Straight => Box::new(straight::Straight::new(space)),
        PlannerKind::Visibility => Box::new(visibility::Visibility::new(space)),
        PlannerKind::LazyPrm => Box::new(lazy_prm::LazyPrm::new(
            space,
            lazy_prm::LazyPrmOptions::default(),
            seed,
            area,
        )),
    }
}

/// Checks both ends; `Some(path)` when no search is needed (equal points or
/// a free straight segment).
pub(crate) fn endpoints(
    space: &FreeSpace,
    from: Point,
    to: Point,
) -> Result<Option<Vec<Point>>, MotionError> {
    space
        .check_point(from)
        .map_err(|e| MotionError::StartNotFree(from, e))?;
    space
        .check_point(to)
        .map_err(|e| MotionError::GoalNotFree(to, e))?;
    if from == to {
        return Ok(Some(vec![from]));
    }
    Ok(space.segment_free(from, to).then(|| vec![from, to]))
}

/// A memoised answer: the path from the lower point id to the higher.
#[derive(Clone, Debug, PartialEq)]
pub struct Route {
    /// Length of `path` in map units; divided by a species' speed it gives
    /// the travel time in seconds.
    pub length: f64,
    /// The collision-free polyline from the lower point id to the higher,
    /// shared by every query between the same two points (a single point
    /// when they are equal).
    pub path: Arc<[Point]>,
}

type Answer = Result<Route, MotionError>;

struct SpaceEntry {
    space: Arc<FreeSpace>,
    planner: Box<dyn SpacePlanner>,
    /// Answers by point pair (i <= j).
    memo: Memo<Answer>,
}

/// Counters of the motion layer, for a solution's stats.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MotionStats {
    /// Length and path queries between the problem's points, memoised or
    /// not (written as `motion_queries` in a solution's stats).
    pub queries: u64,
    /// Those of `queries` answered from the memo without planning
    /// (`motion_cache_hits`).
    pub hits: u64,
    /// Seconds spent planning (cache misses only).
    pub planning_seconds: f64,
    /// Distinct free spaces, one per (space, radius) pair among the species;
    /// each has its own planner and memo.
    pub free_spaces: usize,
}

/// The motion layer of one problem. `Sync`: share it between threads.
pub struct Motion {
    points: Vec<Point>,
    species_space: Vec<usize>,
    spaces: Vec<SpaceEntry>,
    queries: AtomicU64,
    hits: AtomicU64,
    planning_nanos: AtomicU64,
}

/// The free space of every distinct (space, radius) pair of the problem's
/// species, and which pair each species uses.
pub fn free_spaces(problem: &Problem) -> (Vec<Arc<FreeSpace>>, Vec<usize>) {
    let mut keys: Vec<(usize, u64)> = Vec::new();
    let mut spaces = Vec::new();
    let mut species_space = Vec::new();
    for s in problem.species() {
        let key = (s.space.index(), s.radius.to_bits());
        let i = keys.iter().position(|k| *k == key).unwrap_or_else(|| {
            keys.push(key);
            spaces.push(Arc::new(build_space(problem, s.space.index(), s.radius)));
            keys.len() - 1
        });
        species_space.push(i);
    }
    (spaces, species_space)
}

fn build_space(problem: &Problem, space: usize, radius: f64) -> FreeSpace {
    let m = match problem.map() {
        Map::Open => return FreeSpace::open(radius),
        Map::Polygons(m) => m,
        Map::File { geometry, .. } => geometry,
    };
    let of_space = |spaces: &[crate::world::SpaceId]| spaces.iter().any(|s| s.index() == space);
    let blocking: Vec<(usize, &crate::world::Obstacle)> = m
        .obstacles
        .iter()
        .enumerate()
        .filter(|(_, o)| of_space(&o.blocks))
        .collect();
    FreeSpace::new(
        Some(m.bounds),
        blocking.iter().map(|(_, o)| o.polygon.clone()).collect(),
        m.regions
            .iter()
            .filter(|r| of_space(&r.spaces))
            .map(|r| r.polygon.clone())
            .collect(),
        radius,
    )
    .with_obstacle_names(
        blocking
            .iter()
            .map(|(i, o)| o.name.clone().unwrap_or_else(|| format!("obstacle {i}")))
            .collect(),
    )
}

/// An independent seed per free space, from the run's seed.
fn seed_for(seed: u64, space: usize) -> u64 {
    seed ^ (space as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15)
}

impl Motion {
    /// Builds the free spaces of the problem's species (planner structures
    /// such as visibility graphs and roadmaps are built on first use).
    /// `seed` seeds sampling planners; each free space gets its own stream.
    pub fn new(problem: &Problem, planner: PlannerKind, seed: u64) -> Motion {
        Motion::with_planner(problem, seed, |space, seed, area| {
            planner_for(planner, space, seed, area)
        })
    }

    /// The motion layer with a planner of the caller's own: `make` is called
    /// once per distinct free space, with the space, that space's seed
    /// (derived from `seed`) and a box around every point of the problem
    /// (for sampling where the space is unbounded). Answers are memoised
    /// like those of the built-in planners, so the planner must be
    /// deterministic (see [`SpacePlanner`]).
    ///
    /// ```
    /// use std::sync::Arc;
    /// use itags::geometry::Point;
    /// use itags::motion::{FreeSpace, Motion, MotionError, SpacePlanner};
    /// use itags::problem::{PointId, Problem, SpeciesId};
    ///
    /// /// Straight lines only, refusing any that leave the free space.
    /// struct Beeline(Arc<FreeSpace>);
    /// impl SpacePlanner for Beeline {
    ///     fn plan(&self, from: Point, to: Point) -> Result<Vec<Point>, MotionError> {
    ///         match self.0.segment_free(from, to) {
    ///             true => Ok(vec![from, to]),
    ///             false => Err(MotionError::Blocked),
    ///         }
    ///     }
    /// }
    ///
    /// let (problem, _) = Problem::load(std::path::Path::new("../../examples/tiny.json")).unwrap();
    /// let motion = Motion::with_planner(&problem, 0, |space, _seed, _area| Box::new(Beeline(space)));
    /// let (a, b) = (problem.robots()[0].at.point, problem.tasks()[0].from.point);
    /// let length = motion.length(SpeciesId(0), a, b).unwrap();
    /// let (p, q) = (problem.points()[a.index()], problem.points()[b.index()]);
    /// assert!((length - p.distance(q)).abs() < 1e-9);
    /// ```
    pub fn with_planner(
        problem: &Problem,
        seed: u64,
        mut make: impl FnMut(Arc<FreeSpace>, u64, Rect) -> Box<dyn SpacePlanner>,
    ) -> Motion {
        let (spaces, species_space) = free_spaces(problem);
        let n = problem.points().len();
        let area = Rect::around(problem.points().iter().copied())
            .unwrap_or(Rect {
                min: Point::new(0.0, 0.0),
                max: Point::new(1.0, 1.0),
            })
            .expanded(1.0);
        Motion {
            points: problem.points().to_vec(),
            species_space,
            spaces: spaces
                .into_iter()
                .enumerate()
                .map(|(i, space)| SpaceEntry {
                    planner: make(space.clone(), seed_for(seed, i), area),
                    space,
                    memo: Memo::new(n),
                })
                .collect(),
            queries: AtomicU64::new(0),
            hits: AtomicU64::new(0),
            planning_nanos: AtomicU64::new(0),
        }
    }

    /// Builds every free space's planner structures (see
    /// [`SpacePlanner::prepare`]), counted as planning time; false when
    /// `stop` ended it first.
    pub fn prepare(&self, stop: &dyn Fn() -> bool) -> bool {
        let t = Instant::now();
        let done = self.spaces.iter().all(|entry| entry.planner.prepare(stop));
        self.planning_nanos
            .fetch_add(t.elapsed().as_nanos() as u64, Ordering::Relaxed);
        done
    }

    /// The free space a species moves in.
    pub fn free_space(&self, species: SpeciesId) -> &FreeSpace {
        &self.spaces[self.species_space[species.index()]].space
    }

    /// `f` of the memoised answer between `a` and `b`, planned if new.
    fn answer<T>(
        &self,
        species: SpeciesId,
        a: PointId,
        b: PointId,
        f: impl FnOnce(&Answer) -> T,
    ) -> T {
        self.queries.fetch_add(1, Ordering::Relaxed);
        let entry = &self.spaces[self.species_space[species.index()]];
        let (i, j) = (a.index().min(b.index()), a.index().max(b.index()));
        entry.memo.with(i, j, |slot| {
            if let Some(answer) = slot.get() {
                self.hits.fetch_add(1, Ordering::Relaxed);
                return f(answer);
            }
            // Exactly one caller plans each slot; one that waited for
            // another thread's answer counts as a hit, so the counts never
            // depend on timing.
            let mut planned = false;
            let answer = slot.get_or_init(|| {
                planned = true;
                let t = Instant::now();
                let answer = entry
                    .planner
                    .plan(self.points[i], self.points[j])
                    .map(|path| Route {
                        length: polyline_length(&path),
                        path: path.into(),
                    });
                self.planning_nanos
                    .fetch_add(t.elapsed().as_nanos() as u64, Ordering::Relaxed);
                answer
            });
            if !planned {
                self.hits.fetch_add(1, Ordering::Relaxed);
            }
            f(answer)
        })
    }

    /// Length of the path between two of the problem's points.
    pub fn length(
        &self,
        species: SpeciesId,
        from: PointId,
        to: PointId,
    ) -> Result<f64, MotionError> {
        self.answer(species, from, to, |a| {
            a.as_ref().map(|r| r.length).map_err(Clone::clone)
        })
    }

    /// The path between two of the problem's points, from `from` to `to`.
    pub fn path(
        &self,
        species: SpeciesId,
        from: PointId,
        to: PointId,
    ) -> Result<Vec<Point>, MotionError> {
        let mut path = self.answer(species, from, to, |a| {
            a.as_ref().map(|r| r.path.to_vec()).map_err(Clone::clone)
        })?;
        if from.index() > to.index() {
            path.reverse();
        }
        Ok(path)
    }

    /// A path between arbitrary points (not memoised).
    pub fn plan(
        &self,
        species: SpeciesId,
        from: Point,
        to: Point,
    ) -> Result<Vec<Point>, MotionError> {
        self.spaces[self.species_space[species.index()]]
            .planner
            .plan(from, to)
    }

    /// The error in words, naming obstacles.
    pub fn explain(&self, species: SpeciesId, error: &MotionError) -> String {
        let space = self.free_space(species);
        match error {
            MotionError::StartNotFree(p, why) => {
                format!("the start {p} is not free: {}", space.explain(why))
            }
            MotionError::GoalNotFree(p, why) => {
                format!("the goal {p} is not free: {}", space.explain(why))
            }
            other => other.to_string(),
        }
    }

    /// The counters so far. The counts depend only on which queries were
    /// asked, not on their threads or timing; the seconds are wall time.
    pub fn stats(&self) -> MotionStats {
        MotionStats {
            queries: self.queries.load(Ordering::Relaxed),
            hits: self.hits.load(Ordering::Relaxed),
            planning_seconds: self.planning_nanos.load(Ordering::Relaxed) as f64 * 1e-9,
            free_spaces: self.spaces.len(),
        }
    }
}

/// One path query answered as a document, as `itags path` prints it and
/// `itags.path` returns it: the species, planner and end points, then
/// `"status": "ok"` with the `length` and the `path`, or the kind of failure
/// and a `message` that explains it. The flag says whether there is a path.
pub fn path_document(
    problem: &Problem,
    species: SpeciesId,
    (from, to): (Point, Point),
    (planner, seed): (PlannerKind, u64),
) -> (bool, serde_json::Value) {
    let motion = Motion::new(problem, planner, seed);
    let mut out = serde_json::json!({
        "species": problem.species()[species.index()].name,
        "planner": planner.name(), "from": from, "to": to,
    });
    match motion.plan(species, from, to) {
        Ok(path) => {
            out["status"] = "ok".into();
            out["length"] = polyline_length(&path).into();
            out["path"] = serde_json::to_value(&path).unwrap_or_default();
            (true, out)
        }
        Err(e) => {
            out["status"] = e.kind().into();
            out["message"] = motion.explain(species, &e).into();
            (false, out)
        }
    }
}
