//! Before searching: which robots can do each task, and whether those could
//! meet it at all, so that a hopeless problem ends at once with the task
//! named; and, from the same sets, the robots no coalition of a task can
//! do without.

use std::collections::{HashMap, VecDeque};

use crate::geometry::num;
use crate::motion::Motion;
use crate::problem::traits::{brought, unmet};
use crate::problem::{PlannerKind, PointId, Problem, RobotId, SpeciesId};

/// The robots that can do each task, when the planner makes that exact.
pub(super) struct Reach {
    /// By task: the robots that can do it, in id order; None for every
    /// task when the planner may miss a path that exists (lazy PRM), so
    /// that a robot it could not reach directly may still get there by
    /// way of other tasks.
    pub(super) able: Option<Vec<Vec<RobotId>>>,
}

impl Reach {
    /// Whether `robot` can do `task` in some schedule.
    pub(super) fn can(&self, task: usize, robot: RobotId) -> bool {
        self.able
            .as_ref()
            .is_none_or(|able| able[task].binary_search(&robot).is_ok())
    }

    /// By task, the robots every coalition that meets it contains: those
    /// without which the other robots that can do it lack some trait.
    pub(super) fn essential(&self, problem: &Problem) -> Vec<Vec<RobotId>> {
        let everyone: Vec<RobotId> = (0..problem.robots().len()).map(RobotId::from).collect();
        let y = problem.desired_traits();
        (0..problem.tasks().len())
            .map(|t| {
                let able = self.able.as_ref().map_or(&everyone, |a| &a[t]);
                let needs: Vec<usize> = (0..problem.traits().len())
                    .filter(|&u| y.get(t, u) > 0.0)
                    .collect();
                able.iter()
                    .copied()
                    .filter(|&r| {
                        let others = || able.iter().copied().filter(move |&o| o != r);
                        needs
                            .iter()
                            .any(|&u| unmet(y.get(t, u), brought(problem, others(), u)) > 0.0)
                    })
                    .collect()
            })
            .collect()
    }
}

/// The robots that can do each task, or the first task that no allocation
/// can satisfy, in words.
///
/// A robot can do a task when it can get to the task's `from` and go on to
/// its `to`. Directly, from its start, for a planner that finds a path
/// whenever there is one (a detour by way of other tasks is then no help).
/// With `detours`, for a planner that may not (straight lines), also by way
/// of other tasks done on the way, as the scheduler would send it. The sets
/// are exact (a robot outside them is on no feasible schedule of the task)
/// for the visibility planner and for straight lines; for lazy PRM, whose
/// direct query may fail where a detour succeeds, they only decide
/// infeasibility and [`Reach::able`] is None.
pub(super) fn reachability(
    problem: &Problem,
    motion: &Motion,
    planner: PlannerKind,
) -> Result<Reach, String> {
    let detours = planner == PlannerKind::Straight;
    let y = problem.desired_traits();
    let mut reach = Detours::default();
    let mut sets = Vec::with_capacity(problem.tasks().len());
    for (t, task) in problem.tasks().iter().enumerate() {
        if task.is_milestone() {
            sets.push(Vec::new());
            continue;
        }
        let able: Vec<RobotId> = (0..problem.robots().len())
            .filter(|&r| {
                let robot = &problem.robots()[r];
                let (s, at) = (robot.species, robot.at.point);
                let direct = motion.length(s, at, task.from.point).is_ok()
                    && motion.length(s, task.from.point, task.to.point).is_ok();
                direct || (detours && reach.doable(problem, motion, s, at)[t])
            })
            .map(RobotId::from)
            .collect();
        for (u, name) in problem.traits().iter().enumerate() {
            // + 0.0: an empty f64 sum is -0, which prints as "-0".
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
    let exact = planner != PlannerKind::LazyPrm;
    Ok(Reach {
        able: exact.then_some(sets),
    })
}

/// The tasks a robot of each species starting at each point can do, by
/// way of other tasks: found once per (species, start).
#[derive(Default)]
struct Detours(HashMap<(SpeciesId, PointId), Vec<bool>>);

impl Detours {
    fn doable(
        &mut self,
        problem: &Problem,
        motion: &Motion,
        species: SpeciesId,
        start: PointId,
    ) -> &[bool] {
        self.0.entry((species, start)).or_insert_with(|| {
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
                for t in 0..tasks.len() {
                    if !done[t] && can_do(at, t) {
                        done[t] = true;
                        queue.push_back(tasks[t].to.point);
                    }
                }
            }
            done
        })
    }
}
