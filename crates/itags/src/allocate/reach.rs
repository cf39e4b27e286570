//! Before searching: whether the robots that can reach each task could meet
//! it at all, so that a hopeless problem ends at once with the task named.

use std::collections::{HashMap, VecDeque};

use crate::geometry::num;
use crate::motion::Motion;
use crate::problem::traits::{brought, unmet};
use crate::problem::{PointId, Problem, RobotId, SpeciesId};

/// The first task that no allocation can satisfy, in words.
///
/// A robot can do a task when it can get to the task's `from` and go on to
/// its `to`. Directly, from its start, for a planner that finds a path
/// whenever there is one (a detour by way of other tasks is then no help).
/// With `detours`, for a planner that may not (straight lines), also by way
/// of other tasks done on the way, as the scheduler would send it.
pub(super) fn reachability(problem: &Problem, motion: &Motion, detours: bool) -> Option<String> {
    let y = problem.desired_traits();
    let mut reach = Detours::default();
    for (t, task) in problem.tasks().iter().enumerate() {
        if task.is_milestone() {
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
                return Some(format!(
                    "task \"{}\" needs {name} {}, but the robots that can reach it have only {}",
                    task.name,
                    num(y.get(t, u)),
                    num(have)
                ));
            }
        }
    }
    None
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
