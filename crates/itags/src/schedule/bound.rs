//! A lower bound on the makespan of every solution of a problem, whatever
//! the allocation, the order and the planner: the gap every answer reports.

use crate::problem::{PointId, Problem};

/// A sound lower bound on the optimal makespan of `problem`.
///
/// The precedence critical path where each task takes its duration plus
/// the least time any coalition that can meet it needs to go from its
/// `from` to its `to`, and starts no earlier than the first moment such a
/// coalition can be there. A coalition has, for each trait the task
/// requires, a robot with that trait, so it can neither arrive nor move
/// faster than the fastest such robot; and no path is shorter than the
/// straight line (a robot that does other tasks first arrives later still,
/// by the triangle inequality). Straight lines keep the bound free of
/// motion queries, so it costs O(tasks x robots x traits) on any map.
///
/// ```
/// use itags::schedule::lower_bound;
/// let (problem, _) = itags::Problem::load(std::path::Path::new("../../examples/tiny.json")).unwrap();
/// let bound = lower_bound(&problem);
/// let outcome = itags::solve(&problem, itags::SolveOptions::default());
/// assert!(bound > 0.0 && bound <= outcome.solution.makespan.unwrap());
/// ```
pub fn lower_bound(problem: &Problem) -> f64 {
    let (tasks, robots) = (problem.tasks(), problem.robots());
    let (y, q) = (problem.desired_traits(), problem.robot_traits());
    let speed = |r: usize| problem.species()[robots[r].species.index()].speed;
    let time =
        |r: usize, a: PointId, b: PointId| problem.point(a).distance(problem.point(b)) / speed(r);
    let net = problem.network();
    let mut end = vec![0.0f64; tasks.len()];
    for &t in net.topological_order() {
        let task = &tasks[t];
        let (mut release, mut moving) = (0.0f64, 0.0f64);
        for u in (0..problem.traits().len()).filter(|&u| y.get(t, u) > 0.0) {
            let able = (0..robots.len()).filter(|&r| q.get(r, u) > 0.0);
            let (arrive, go) = able.fold((f64::INFINITY, f64::INFINITY), |(a, g), r| {
                (
                    a.min(time(r, robots[r].at.point, task.from.point)),
                    g.min(time(r, task.from.point, task.to.point)),
                )
            });
            // No robot has the trait: the problem has no solution, and any
            // bound holds; keep it finite.
            if arrive.is_finite() {
                release = release.max(arrive);
                moving = moving.max(go);
            }
        }
        let ready = net
            .predecessors(t)
            .iter()
            .map(|&a| end[a])
            .fold(release, f64::max);
        end[t] = ready + task.duration + moving;
    }
    end.into_iter().fold(0.0, f64::max)
}
