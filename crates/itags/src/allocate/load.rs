//! The work that no completion of an allocation can spare a robot: the tasks
//! it has so far, and those no coalition can do without it. The busiest
//! robot's such work is a floor under the makespan of every allocation that
//! adds robots to this one, which the search puts under a partial
//! allocation's makespan before NSQ judges it (see docs/solving.md, "Why
//! alpha 0.5 stalled").

use crate::problem::{Allocation, Problem, RobotId, TaskId};

/// Each robot's unavoidable work, ready to be read for any allocation.
pub(super) struct Load {
    /// By task, the robots every coalition that meets it contains (sorted).
    essential: Vec<Vec<RobotId>>,
    /// By robot, its work on the tasks it is essential to.
    base: Vec<f64>,
}

/// The robots' work under one allocation.
pub(super) struct Busy {
    /// By robot: the work of its tasks and of those it is essential to.
    per: Vec<f64>,
    /// The most of any robot: a lower bound on the makespan of every
    /// completion of the allocation.
    pub(super) max: f64,
}

impl Load {
    /// The load of `problem`, with `essential` by task (sorted robot ids).
    pub(super) fn new(problem: &Problem, essential: Vec<Vec<RobotId>>) -> Load {
        let mut base = vec![0.0; problem.robots().len()];
        for (t, robots) in essential.iter().enumerate() {
            for &r in robots {
                base[r.index()] += work(problem, TaskId::from(t), r);
            }
        }
        Load { essential, base }
    }

    fn is_essential(&self, task: TaskId, robot: RobotId) -> bool {
        self.essential[task.index()].binary_search(&robot).is_ok()
    }

    /// Each robot's unavoidable work under `alloc`.
    pub(super) fn busy(&self, problem: &Problem, alloc: &Allocation) -> Busy {
        let mut per = self.base.clone();
        for t in (0..problem.tasks().len()).map(TaskId::from) {
            for r in alloc.coalition(t) {
                if !self.is_essential(t, r) {
                    per[r.index()] += work(problem, t, r);
                }
            }
        }
        let max = per.iter().copied().fold(0.0, f64::max);
        Busy { per, max }
    }

    /// The floor of `alloc` plus `robot` on `task`, from `busy` of `alloc`.
    pub(super) fn with(&self, problem: &Problem, busy: &Busy, task: TaskId, robot: RobotId) -> f64 {
        if self.is_essential(task, robot) {
            busy.max
        } else {
            busy.max
                .max(busy.per[robot.index()] + work(problem, task, robot))
        }
    }

    /// What `robot` has to do once on `task`: its unavoidable work under
    /// `busy`'s allocation plus the task's, and the straight way from its
    /// start to the task (ITAGS_S's tie-break).
    pub(super) fn own(&self, problem: &Problem, busy: &Busy, task: TaskId, robot: RobotId) -> f64 {
        let extra = if self.is_essential(task, robot) {
            0.0
        } else {
            work(problem, task, robot)
        };
        let r = &problem.robots()[robot.index()];
        let speed = problem.species()[r.species.index()].speed;
        let from = problem.tasks()[task.index()].from.point;
        busy.per[robot.index()]
            + extra
            + problem.point(r.at.point).distance(problem.point(from)) / speed
    }
}

/// The least time `robot` is busy with `task` when it takes part: the
/// task's duration and its own move from `from` to `to` (no path is
/// shorter than the straight line; the coalition moves at its slowest).
fn work(problem: &Problem, task: TaskId, robot: RobotId) -> f64 {
    let t = &problem.tasks()[task.index()];
    let speed = problem.species()[problem.robots()[robot.index()].species.index()].speed;
    t.duration
        + problem
            .point(t.from.point)
            .distance(problem.point(t.to.point))
            / speed
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::random::RandomProblem;
    use crate::motion::Motion;
    use crate::motion::reach::reachability;
    use crate::problem::PlannerKind;
    use crate::solve::{SolveOptions, Status, solve};

    /// The floor never passes the makespan of a completion: on random
    /// problems, every allocation one member short of a solution has a
    /// floor at most the solution's makespan, as the solution has.
    #[test]
    fn the_floor_is_below_every_completion() {
        let (mut checked, mut essential) = (0, 0);
        for seed in 0..60u64 {
            let params = RandomProblem {
                robots: 2 + seed as usize % 5,
                tasks: 3 + seed as usize % 7,
                traits: 1 + seed as usize % 3,
                cells: [0, 4][seed as usize % 2],
                ..RandomProblem::default()
            };
            let (problem, _) = Problem::from_file(&params.generate(seed), None).unwrap();
            let outcome = solve(&problem, SolveOptions::default());
            if outcome.status != Status::Solved {
                continue;
            }
            let (alloc, makespan) = (
                outcome.allocation.unwrap(),
                outcome.schedule.unwrap().makespan,
            );
            let motion = Motion::new(&problem, PlannerKind::Visibility, 0);
            let never = crate::stop::Deadline::default();
            let reach = reachability(&problem, &motion, PlannerKind::Visibility, &never).unwrap();
            let essential_sets = reach.essential(&problem, &never).unwrap();
            essential += essential_sets.iter().filter(|e| !e.is_empty()).count();
            let load = Load::new(&problem, essential_sets);
            let slack = 1e-9 * makespan;
            assert!(
                load.busy(&problem, &alloc).max <= makespan + slack,
                "seed {seed}"
            );
            for t in (0..problem.tasks().len()).map(TaskId::from) {
                for r in alloc.coalition(t) {
                    let mut partial = alloc.clone();
                    partial.unassign(t, r);
                    let busy = load.busy(&problem, &partial);
                    assert!(busy.max <= makespan + slack, "seed {seed}");
                    let floor = load.with(&problem, &busy, t, r);
                    assert!(floor <= makespan + slack, "seed {seed}");
                    checked += 1;
                }
            }
        }
        assert!(
            checked > 200 && essential > 20,
            "{checked} checked, {essential} essential"
        );
    }
}
