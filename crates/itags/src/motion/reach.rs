//! Before searching: which robots can do each task, and whether those could
//! meet it at all, so that a hopeless problem ends at once with the task
//! named; and, from the same sets, the robots no coalition of a task can
//! do without.
//!
//! On the visibility planner the sets come from the parts of the free space
//! the problem's points fall in (a few path queries per point), not from a
//! query per robot and task: at 400 robots and 800 tasks on a city map
//! those 320,000 plannings took 15 s. Every phase here watches the run's
//! deadline.

use std::collections::{HashMap, VecDeque};

use super::Motion;
use crate::geometry::num;
use crate::problem::traits::{TRAIT_TOLERANCE, brought, unmet};
use crate::problem::{PlannerKind, PointId, Problem, RobotId, SpeciesId};
use crate::stop::Deadline;

/// What the run was doing when the deadline ended it, for its reason.
pub(crate) const PHASE: &str = "while checking which robots can reach each task";

/// Why the check gives no sets.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Unreached {
    /// A task that no allocation can satisfy, in words.
    Infeasible(String),
    /// The deadline passed (time limit or cancel) before the check ended.
    Stopped,
}

/// The robots that can do each task, when the planner makes that exact.
pub(crate) struct Reach {
    /// By task: the robots that can do it, in id order; None for every
    /// task when the planner may miss a path that exists (lazy PRM), so
    /// that a robot it could not reach directly may still get there by
    /// way of other tasks.
    pub(crate) able: Option<Vec<Vec<RobotId>>>,
}

impl Reach {
    /// Whether `robot` can do `task` in some schedule.
    pub(crate) fn can(&self, task: usize, robot: RobotId) -> bool {
        self.able
            .as_ref()
            .is_none_or(|able| able[task].binary_search(&robot).is_ok())
    }

    /// By task, the robots every coalition that meets it contains: those
    /// without which the other robots that can do it lack some trait; None
    /// when `deadline` passes first.
    ///
    /// The others' sum is taken afresh, in id order, only for a robot whose
    /// share comes within rounding of deciding it; for the rest the total
    /// less its share decides (the slack is far above the rounding of
    /// either sum), so the sets are those of the plain definition.
    pub(crate) fn essential(
        &self,
        problem: &Problem,
        deadline: &Deadline,
    ) -> Option<Vec<Vec<RobotId>>> {
        let everyone: Vec<RobotId> = (0..problem.robots().len()).map(RobotId::from).collect();
        let (y, q) = (problem.desired_traits(), problem.robot_traits());
        let mut sets = Vec::with_capacity(problem.tasks().len());
        for t in 0..problem.tasks().len() {
            if deadline.passed() {
                return None;
            }
            let able = self.able.as_ref().map_or(&everyone, |a| &a[t]);
            // By needed trait: the need, the able robots' total and the
            // total of their shares' sizes (for the rounding slack).
            let needs: Vec<(usize, f64, f64, f64)> = (0..problem.traits().len())
                .filter(|&u| y.get(t, u) > 0.0)
                .map(|u| {
                    let total = brought(problem, able.iter().copied(), u);
                    let size: f64 = able.iter().map(|r| q.get(r.index(), u).abs()).sum();
                    (u, y.get(t, u), total, size)
                })
                .collect();
            let short = |r: RobotId, (u, need, total, size): (usize, f64, f64, f64)| {
                let met = need * (1.0 - TRAIT_TOLERANCE);
                let slack = 1e-9 * (size + need);
                let others = total - q.get(r.index(), u);
                if others >= met + slack {
                    false
                } else if others < met - slack {
                    true
                } else {
                    let others = able.iter().copied().filter(|&o| o != r);
                    unmet(need, brought(problem, others, u)) > 0.0
                }
            };
            sets.push(
                able.iter()
                    .copied()
                    .filter(|&r| needs.iter().any(|&n| short(r, n)))
                    .collect(),
            );
        }
        Some(sets)
    }
}

/// The first task that no allocation can satisfy, in words, or None: the
/// check every search makes before it starts (the robots that can reach a
/// task, on a planner that finds a path whenever there is one, must bring
/// what it requires). Generators use it to leave out hopeless problems.
pub fn unreachable(problem: &Problem, motion: &Motion) -> Option<String> {
    let never = crate::stop::Deadline::default();
    match reachability(problem, motion, PlannerKind::Visibility, &never) {
        Err(Unreached::Infeasible(reason)) => Some(reason),
        Ok(_) | Err(Unreached::Stopped) => None,
    }
}

/// The robots that can do each task, or the first task that no allocation
/// can satisfy, in words; [`Unreached::Stopped`] when `deadline` passes
/// first.
///
/// A robot can do a task when it can get to the task's `from` and go on to
/// its `to`. Directly, from its start, for a planner that finds a path
/// whenever there is one (a detour by way of other tasks is then no help).
/// With `detours`, for a planner that may not (straight lines), also by way
/// of other tasks done on the way, as the scheduler would send it. The sets
/// are exact (a robot outside them is on no feasible schedule of the task)
/// for the visibility planner and for straight lines; for lazy PRM, whose
/// direct query may fail where a detour succeeds, they only decide
/// infeasibility and [`Reach::able`] is None, so a task's robots are asked
/// only until they meet it.
///
/// The visibility planner finds a path exactly when the two points lie in
/// one connected part of the free space, which makes its answers symmetric
/// and transitive: the points are sorted into [`Parts`] and a robot can do
/// a task when its start, the `from` and the `to` share one. The sets are
/// the same as from a query per robot and task.
pub(crate) fn reachability(
    problem: &Problem,
    motion: &Motion,
    planner: PlannerKind,
    deadline: &Deadline,
) -> Result<Reach, Unreached> {
    let exact = planner != PlannerKind::LazyPrm;
    let y = problem.desired_traits();
    let mut parts = (planner == PlannerKind::Visibility).then(|| Parts::new(problem, motion));
    let mut reach = Detours::default();
    let mut sets = Vec::with_capacity(problem.tasks().len());
    for (t, task) in problem.tasks().iter().enumerate() {
        if deadline.passed() {
            return Err(Unreached::Stopped);
        }
        if task.is_milestone() {
            sets.push(Vec::new());
            continue;
        }
        let (from, to) = (task.from.point, task.to.point);
        let needs: Vec<usize> = (0..problem.traits().len())
            .filter(|&u| y.get(t, u) > 0.0)
            .collect();
        // What the robots found so far bring, summed in id order as
        // `brought` sums them (lazy PRM stops asking once they suffice).
        let mut have = vec![0.0; problem.traits().len()];
        let mut able = Vec::new();
        for (r, robot) in problem.robots().iter().enumerate() {
            let (s, at) = (robot.species, robot.at.point);
            let can = match parts.as_mut() {
                Some(parts) => parts.joined(s, &[at, from, to], deadline)?,
                None => {
                    if deadline.passed() {
                        return Err(Unreached::Stopped);
                    }
                    let direct =
                        motion.length(s, at, from).is_ok() && motion.length(s, from, to).is_ok();
                    direct
                        || (planner == PlannerKind::Straight
                            && reach.doable(problem, motion, s, at, deadline)?[t])
                }
            };
            if !can {
                continue;
            }
            able.push(RobotId::from(r));
            if !exact {
                for &u in &needs {
                    have[u] += problem.robot_traits().get(r, u);
                }
                if needs.iter().all(|&u| unmet(y.get(t, u), have[u]) <= 0.0) {
                    break;
                }
            }
        }
        for (u, name) in problem.traits().iter().enumerate() {
            // + 0.0: an empty f64 sum is -0, which prints as "-0".
            let have = brought(problem, able.iter().copied(), u) + 0.0;
            if unmet(y.get(t, u), have) > 0.0 {
                return Err(Unreached::Infeasible(format!(
                    "task \"{}\" needs {name} {}, but the robots that can reach it have only {}",
                    task.name,
                    num(y.get(t, u)),
                    num(have)
                )));
            }
        }
        sets.push(able);
    }
    Ok(Reach {
        able: exact.then_some(sets),
    })
}

/// The connected parts of each free space that the problem's points fall
/// in, found as they are asked for. A point the planner cannot reach from
/// itself (not free) is in none; another is in the part of the first
/// member it has a path to, asking one member per part, the nearest first
/// (a short query is a cheap one), or starts a part of its own. Only for a
/// planner whose answers are symmetric and transitive (the visibility
/// planner): a point then needs a query or so, instead of one per robot
/// and task.
struct Parts<'a> {
    motion: &'a Motion,
    problem: &'a Problem,
    /// By species: the first species with the same free space, whose
    /// queries (and memo) it shares.
    alias: Vec<SpeciesId>,
    /// By species (the aliases only; empty until asked) and point: the
    /// part, or unknown yet.
    of: Vec<Vec<Part>>,
    /// By species (the aliases only): the points placed in a part, in the
    /// order they were placed.
    placed: Vec<Vec<(PointId, usize)>>,
    /// By species (the aliases only): how many parts there are.
    parts: Vec<usize>,
}

#[derive(Clone, Copy, PartialEq)]
enum Part {
    Unknown,
    /// Not in the free space: no path starts or ends there.
    Outside,
    In(usize),
}

impl<'a> Parts<'a> {
    fn new(problem: &'a Problem, motion: &'a Motion) -> Parts<'a> {
        let species: Vec<SpeciesId> = (0..problem.species().len()).map(SpeciesId::from).collect();
        let alias = species
            .iter()
            .map(|&s| {
                *species
                    .iter()
                    .find(|&&a| std::ptr::eq(motion.free_space(a), motion.free_space(s)))
                    .unwrap_or(&s)
            })
            .collect();
        Parts {
            motion,
            problem,
            alias,
            of: vec![Vec::new(); species.len()],
            placed: vec![Vec::new(); species.len()],
            parts: vec![0; species.len()],
        }
    }

    /// Whether a robot of `species` has a path between any two of
    /// `points` (all of them in one part); Stopped when `deadline` passes
    /// while a new point is being placed.
    fn joined(
        &mut self,
        species: SpeciesId,
        points: &[PointId],
        deadline: &Deadline,
    ) -> Result<bool, Unreached> {
        let mut first = None;
        for &p in points {
            match self.part(species, p, deadline)? {
                Part::In(k) if first.is_none_or(|f| f == k) => first = Some(k),
                _ => return Ok(false),
            }
        }
        Ok(true)
    }

    fn part(
        &mut self,
        species: SpeciesId,
        p: PointId,
        deadline: &Deadline,
    ) -> Result<Part, Unreached> {
        let s = self.alias[species.index()].index();
        if self.of[s].is_empty() {
            self.of[s] = vec![Part::Unknown; self.problem.points().len()];
        }
        if self.of[s][p.index()] != Part::Unknown {
            return Ok(self.of[s][p.index()]);
        }
        let species = SpeciesId::from(s);
        let mut part = Part::Outside;
        if self.motion.length(species, p, p).is_ok() {
            // Each part's member nearest to p (the first placed of equals),
            // nearest first.
            let at = self.problem.point(p);
            let mut nearest: Vec<Option<(f64, PointId)>> = vec![None; self.parts[s]];
            for &(q, k) in &self.placed[s] {
                let d = at.distance(self.problem.point(q));
                if nearest[k].is_none_or(|(e, _)| d < e) {
                    nearest[k] = Some((d, q));
                }
            }
            let mut order: Vec<(f64, usize, PointId)> = nearest
                .iter()
                .enumerate()
                .filter_map(|(k, n)| n.map(|(d, q)| (d, k, q)))
                .collect();
            order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            part = Part::In(self.parts[s]);
            for (_, k, q) in order {
                if deadline.passed() {
                    return Err(Unreached::Stopped);
                }
                if self.motion.length(species, q, p).is_ok() {
                    part = Part::In(k);
                    break;
                }
            }
            if part == Part::In(self.parts[s]) {
                self.parts[s] += 1;
            }
            if let Part::In(k) = part {
                self.placed[s].push((p, k));
            }
        }
        self.of[s][p.index()] = part;
        Ok(part)
    }
}

/// The tasks a robot of each species starting at each point can do, by
/// way of other tasks: found once per (species, start).
#[derive(Default)]
struct Detours(HashMap<(SpeciesId, PointId), Vec<bool>>);

impl Detours {
    /// Stopped when `deadline` passes first.
    fn doable(
        &mut self,
        problem: &Problem,
        motion: &Motion,
        species: SpeciesId,
        start: PointId,
        deadline: &Deadline,
    ) -> Result<&[bool], Unreached> {
        if let std::collections::hash_map::Entry::Vacant(slot) = self.0.entry((species, start)) {
            let tasks = problem.tasks();
            let ok = |a, b| motion.length(species, a, b).is_ok();
            // A task is done when the robot gets to its `from` from where
            // it is and can go on to its `to`; then it is at the `to`.
            let can_do = |at: PointId, t: usize| {
                ok(at, tasks[t].from.point) && ok(tasks[t].from.point, tasks[t].to.point)
            };
            let mut done = vec![false; tasks.len()];
            let mut queue = VecDeque::from([start]);
            while let Some(at) = queue.pop_front() {
                if deadline.passed() {
                    return Err(Unreached::Stopped);
                }
                for t in 0..tasks.len() {
                    if !done[t] && can_do(at, t) {
                        done[t] = true;
                        queue.push_back(tasks[t].to.point);
                    }
                }
            }
            slot.insert(done);
        }
        Ok(&self.0[&(species, start)])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::icra2021::Icra2021;
    use crate::domain::random::RandomProblem;
    use crate::domain::{MapKind, RobocupMapFile};
    use crate::geometry::Point;
    use crate::problem::file::{MapSpec, ObstacleSpec};
    use crate::stop::Cancel;

    /// The sets as they were found before [`Parts`]: a path query from
    /// every robot's start to every task's `from`, and on to its `to`.
    fn all_pairs(problem: &Problem, motion: &Motion) -> Result<Vec<Vec<RobotId>>, String> {
        let y = problem.desired_traits();
        let mut sets = Vec::new();
        for (t, task) in problem.tasks().iter().enumerate() {
            if task.is_milestone() {
                sets.push(Vec::new());
                continue;
            }
            let able: Vec<RobotId> = (0..problem.robots().len())
                .filter(|&r| {
                    let robot = &problem.robots()[r];
                    let (s, at) = (robot.species, robot.at.point);
                    motion.length(s, at, task.from.point).is_ok()
                        && motion.length(s, task.from.point, task.to.point).is_ok()
                })
                .map(RobotId::from)
                .collect();
            for (u, name) in problem.traits().iter().enumerate() {
                let have = brought(problem, able.iter().copied(), u) + 0.0;
                if unmet(y.get(t, u), have) > 0.0 {
                    return Err(format!(
                        "task \"{}\" needs {name} {}, but the robots that can reach it have only {}",
                        task.name,
                        num(y.get(t, u)),
                        num(have)
                    ));
                }
            }
            sets.push(able);
        }
        Ok(sets)
    }

    /// A random problem on a map of buildings, with a wall along a street
    /// across the whole map (ground robots on either side cannot meet),
    /// one with a gap (they go round), or two, for ground and for air.
    fn random(seed: u64) -> Problem {
        let n = seed as usize;
        let params = RandomProblem {
            robots: 4 + n % 9,
            tasks: 4 + n % 11,
            species: 2 + n % 3,
            cells: 4 + n % 9,
            building_density: [0.3, 0.45][n % 2],
            ..RandomProblem::default()
        };
        let mut file = params.generate(seed);
        let MapSpec::Object(map) = &mut file.map else {
            panic!("seed {seed}: no buildings");
        };
        let (size, cells) = (params.cell_size, params.cells as f64);
        let at = (cells / 2.0).floor() * size;
        let gap = if n % 3 == 1 { size } else { 0.0 };
        let wall = |x: (f64, f64), y: (f64, f64), space: &str| ObstacleSpec {
            name: None,
            polygon: vec![
                Point::new(x.0, y.0),
                Point::new(x.1, y.0),
                Point::new(x.1, y.1),
                Point::new(x.0, y.1),
            ],
            blocks: vec![space.to_string()],
        };
        let across = (0.0, cells * size - gap);
        map.obstacles
            .push(wall((at - 0.5, at + 0.5), across, "ground"));
        if n % 3 == 2 {
            map.obstacles
                .push(wall(across, (at - 0.5, at + 0.5), "air"));
        }
        Problem::from_file(&file, None).unwrap().0
    }

    /// A problem on the RoboCup test city, whose roads fall apart into
    /// pieces a ground robot cannot leave; with `thin`, only every third
    /// robot is kept (and the first), so that some tasks are hopeless.
    fn robocup_test(seed: u64, thin: bool) -> Problem {
        let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../examples/maps/robocup-test/map.gml");
        let params = Icra2021 {
            map: MapKind::Robocup(RobocupMapFile::load(&path, 1.0).unwrap()),
            ..Icra2021::default()
        };
        let mut file = params.generate(seed);
        if thin {
            let mut i = 0;
            file.robots.retain(|_| {
                i += 1;
                i == 1 || (i + seed as usize) % 3 == 0
            });
        }
        Problem::from_file(&file, None).unwrap().0
    }

    /// On maps with buildings, the parts join exactly the pairs of points
    /// the visibility planner finds a path between, for every species.
    #[test]
    fn parts_join_exactly_the_pairs_with_a_path() {
        let (mut pairs, mut apart, mut split) = (0, 0, 0);
        let cases = (0..30)
            .map(random)
            .chain((0..6).map(|s| robocup_test(s, false)));
        for (seed, problem) in cases.enumerate() {
            let motion = Motion::new(&problem, PlannerKind::Visibility, 0);
            let mut parts = Parts::new(&problem, &motion);
            let never = Deadline::default();
            let points: Vec<PointId> = (0..problem.points().len()).map(PointId::from).collect();
            for s in (0..problem.species().len()).map(SpeciesId::from) {
                for &p in &points {
                    for &q in &points {
                        let path = motion.length(s, p, q).is_ok();
                        assert_eq!(
                            parts.joined(s, &[p, q], &never),
                            Ok(path),
                            "case {seed}, species {s:?}, points {p:?} and {q:?}"
                        );
                        pairs += 1;
                        apart += usize::from(!path);
                    }
                }
                split += usize::from(parts.parts[parts.alias[s.index()].index()] > 1);
            }
        }
        assert!(
            apart > 3000 && split > 30,
            "{pairs} pairs, {apart} without a path, {split} spaces in pieces"
        );
    }

    /// The sets (or the task named as hopeless) are those of a query per
    /// robot and task, on random maps and on a RoboCup city.
    #[test]
    fn the_sets_are_those_of_a_query_per_robot_and_task() {
        let (mut feasible, mut left_out, mut hopeless) = (0, 0, 0);
        let never = Deadline::default();
        let cases = (0..60)
            .map(random)
            .chain((0..12).map(|s| robocup_test(s, false)))
            .chain((0..12).map(|s| robocup_test(s, true)));
        for (i, problem) in cases.enumerate() {
            let motion = Motion::new(&problem, PlannerKind::Visibility, 0);
            let expected = all_pairs(&problem, &Motion::new(&problem, PlannerKind::Visibility, 0));
            let found = match reachability(&problem, &motion, PlannerKind::Visibility, &never) {
                Ok(reach) => Ok(reach.able.unwrap()),
                Err(Unreached::Infeasible(why)) => Err(why),
                Err(Unreached::Stopped) => panic!("case {i}: stopped without a deadline"),
            };
            assert_eq!(found, expected, "case {i}");
            match &found {
                Ok(sets) => {
                    let all = problem.robots().len();
                    let tasks = problem.tasks().iter().zip(sets);
                    let sets = tasks.filter(|(task, _)| !task.is_milestone());
                    left_out += sets.map(|(_, s)| all - s.len()).sum::<usize>();
                    feasible += 1;
                }
                Err(_) => hopeless += 1,
            }
        }
        assert!(
            feasible > 30 && left_out > 80 && hopeless > 20,
            "{feasible} feasible ({left_out} robot-task pairs left out), {hopeless} hopeless"
        );
    }

    /// Lazy PRM asks a task's robots only until they meet it, and still
    /// names the same hopeless task as a query per robot and task.
    #[test]
    fn lazy_prm_names_the_same_hopeless_tasks() {
        let never = Deadline::default();
        let (mut hopeless, n) = (0, crate::sweep::sweep(30));
        for seed in 0..n {
            let problem = random(seed);
            let expected = all_pairs(&problem, &Motion::new(&problem, PlannerKind::LazyPrm, 3));
            let motion = Motion::new(&problem, PlannerKind::LazyPrm, 3);
            match reachability(&problem, &motion, PlannerKind::LazyPrm, &never) {
                Ok(reach) => {
                    assert!(reach.able.is_none());
                    assert!(expected.is_ok(), "seed {seed}: {expected:?}");
                }
                Err(Unreached::Infeasible(why)) => {
                    assert_eq!(Err(why), expected, "seed {seed}");
                    hopeless += 1;
                }
                Err(Unreached::Stopped) => panic!("seed {seed}: stopped without a deadline"),
            }
        }
        // Of the full 30, more than 10.
        assert!(hopeless * 3 > n, "{hopeless} of {n} hopeless");
    }

    /// A raised cancel (or a deadline already past) stops the check and
    /// the essential sets, on every planner; the same check without one
    /// gives its sets.
    #[test]
    fn a_passed_deadline_stops_the_check() {
        let problem = robocup_test(1, false);
        let cancel = Cancel::new();
        cancel.cancel();
        let cancelled = Deadline::new(None, Some(cancel));
        let past = Deadline::new(Some(std::time::Instant::now()), None);
        for planner in [
            PlannerKind::Visibility,
            PlannerKind::Straight,
            PlannerKind::LazyPrm,
        ] {
            let motion = Motion::new(&problem, planner, 0);
            for deadline in [&cancelled, &past] {
                let stopped = reachability(&problem, &motion, planner, deadline).err();
                assert_eq!(stopped, Some(Unreached::Stopped), "{planner:?}");
            }
            let reach = reachability(&problem, &motion, planner, &Deadline::default());
            let reach = reach.unwrap_or_else(|_| panic!("{planner:?}: no sets"));
            assert_eq!(reach.essential(&problem, &cancelled), None, "{planner:?}");
            assert!(reach.essential(&problem, &Deadline::default()).is_some());
        }
    }

    /// A time limit that has passed when the check starts ends the run
    /// there, with status limit and a reason that names the check.
    #[test]
    fn a_time_limit_during_the_check_ends_the_run() {
        let problem = robocup_test(2, false);
        let options = crate::allocate::SearchOptions {
            time_limit: Some(std::time::Duration::ZERO),
            ..crate::allocate::SearchOptions::default()
        };
        let outcome = crate::allocate::search(&problem, &options, |_| {});
        assert_eq!(outcome.status, crate::solution::Status::Limit);
        assert_eq!(
            outcome.reason.as_deref(),
            Some("time limit of 0.000 s reached while checking which robots can reach each task")
        );
        assert_eq!(outcome.stats.expanded, 0);
        let solved = crate::allocate::search(&problem, &Default::default(), |_| {});
        assert_eq!(solved.status, crate::solution::Status::Solved);
    }
}
