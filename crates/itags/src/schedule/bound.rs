//! A lower bound on the makespan of every solution of a problem, whatever
//! the allocation, the order and the planner: the gap every answer reports.

use super::Prepared;
use super::instance::View;
use super::workload::{Effort, workload_bound};
use crate::problem::traits::{trait_unmet, unmet};
use crate::problem::{PointId, Problem, RobotId, TaskId};

/// A sound lower bound on the optimal makespan of `problem`: the largest
/// of three.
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
/// The busiest robot's work: the tasks that need a trait keep robots
/// with it busy (at least as many as it takes to bring the amount needed)
/// for their durations, and some robot does at least its share.
///
/// And the workload bound (`workload.rs`): every robot's route, its tasks'
/// execution times plus the straight-line travel into each from its start
/// or another task it attends, ends by the makespan; a Lagrangian
/// relaxation over robot weights and the routes' ways out, with each
/// task's cheapest coalition that meets its traits, bounds the least
/// busiest route of any allocation. It holds for every planner (paths are
/// never shorter than straight lines) and costs O(tasks^2 x species +
/// tasks x robots) plus a search of bounded effort (20 million robot-task
/// terms; the routes' ways out only when robots x tasks^2 is at most
/// 200,000).
///
/// ```
/// use itags::schedule::lower_bound;
/// let (problem, _) = itags::Problem::load(std::path::Path::new("../../examples/tiny.json")).unwrap();
/// let bound = lower_bound(&problem);
/// let outcome = itags::solve(&problem, itags::SolveOptions::default());
/// assert!(bound > 0.0 && bound <= outcome.solution.makespan.unwrap());
/// ```
pub fn lower_bound(problem: &Problem) -> f64 {
    let y = problem.desired_traits();
    let times: Vec<(f64, f64)> = (0..problem.tasks().len())
        .map(|t| {
            let (mut release, mut moving) = (0.0f64, 0.0f64);
            for u in (0..problem.traits().len()).filter(|&u| y.get(t, u) > 0.0) {
                let (arrive, go) = fastest(problem, t, u, |_| true);
                release = release.max(arrive);
                moving = moving.max(go);
            }
            (release, problem.tasks()[t].duration + moving)
        })
        .collect();
    let path = critical_path(problem, |t| times[t]);
    let exec: Vec<f64> = times.iter().map(|&(_, e)| e).collect();
    let floor = path.max(load_bound(problem));
    let work = workload_bound(
        problem,
        |_| &[],
        &exec,
        (Effort::Problem, floor, f64::INFINITY),
    );
    floor.max(work)
}

/// The busiest robot's work: for each trait, the tasks that need it keep
/// at least as many robots that have it busy for their durations as it
/// takes to bring the amount they need, and those robots share that work.
/// Some robot works at least the average, and nobody works past the
/// makespan.
fn load_bound(problem: &Problem) -> f64 {
    let (y, q) = (problem.desired_traits(), problem.robot_traits());
    let robots = problem.robots().len();
    let mut bound = 0.0f64;
    for u in 0..problem.traits().len() {
        let mut have: Vec<f64> = (0..robots)
            .map(|r| q.get(r, u))
            .filter(|&v| v > 0.0)
            .collect();
        if have.is_empty() {
            continue;
        }
        have.sort_by(|a, b| b.total_cmp(a));
        let mut work = 0.0;
        for (t, task) in problem.tasks().iter().enumerate() {
            let need = y.get(t, u);
            if need <= 0.0 {
                continue;
            }
            // The fewest robots that bring `need`, the strongest first.
            let mut sum = 0.0;
            let fewest = have
                .iter()
                .take_while(|&&v| {
                    let short = unmet(need, sum) > 0.0;
                    sum += v;
                    short
                })
                .count();
            work += task.duration * fewest as f64;
        }
        bound = bound.max(work / have.len() as f64);
    }
    bound
}

impl Prepared<'_, '_> {
    /// A lower bound on the makespan of this allocation, and of every
    /// allocation that adds robots to it, under any task order: as
    /// [`lower_bound`], with each task's execution time at least its
    /// coalition's, every member's direct travel from its start to it, and
    /// the fastest robot with each trait still unmet; and the workload
    /// bound with the members on their tasks (it reads straight lines
    /// only, so it holds for every planner), searched with less effort than
    /// [`lower_bound`]'s; and never below [`lower_bound`] itself (computed
    /// once per scheduler), which bounds every allocation. The critical
    /// path is sound when travel times obey the triangle inequality
    /// (shortest paths).
    pub fn lower_bound(&self) -> f64 {
        self.lower_bound_against(f64::INFINITY)
    }

    /// [`Prepared::lower_bound`] for pruning against an incumbent of
    /// makespan `target`: it reaches `target` exactly when
    /// [`Prepared::lower_bound`] does (the two are equal below it), and
    /// spares the work that cannot decide that.
    pub fn lower_bound_against(&self, target: f64) -> f64 {
        let inst = &self.0;
        let problem = inst.s.problem;
        let times: Vec<(f64, f64)> = (0..problem.tasks().len())
            .map(|t| {
                let members = inst.members(t);
                let mut release = members
                    .iter()
                    .filter_map(|&r| inst.leg(r, None, t).ok())
                    .fold(0.0f64, f64::max);
                let mut exec = inst.exec(t);
                let coalition = members.iter().map(|&r| RobotId::from(r));
                for u in 0..problem.traits().len() {
                    if trait_unmet(problem, TaskId::from(t), coalition.clone(), u) > 0.0 {
                        let (arrive, go) = fastest(problem, t, u, |r| !members.contains(&r));
                        release = release.max(arrive);
                        exec = exec.max(problem.tasks()[t].duration + go);
                    }
                }
                (release, exec)
            })
            .collect();
        let path = critical_path(problem, |t| times[t]);
        let exec: Vec<f64> = times.iter().map(|&(_, e)| e).collect();
        let floor = path.max(load_bound(problem)).max(inst.s.problem_bound());
        let effort = (Effort::Node, floor, target);
        let work = workload_bound(problem, |t| inst.members(t), &exec, effort);
        floor.max(work)
    }
}

/// The earliest arrival at task `t` from its start, and the quickest move
/// from its `from` to its `to`, of any robot with trait `u` that `may`
/// join, by straight lines; 0 for both when there is none (the problem or
/// the allocation cannot be completed, and any bound holds).
fn fastest(problem: &Problem, t: usize, u: usize, may: impl Fn(usize) -> bool) -> (f64, f64) {
    let (robots, task, q) = (
        problem.robots(),
        &problem.tasks()[t],
        problem.robot_traits(),
    );
    let time = |r: usize, a: PointId, b: PointId| {
        let speed = problem.species()[robots[r].species.index()].speed;
        problem.point(a).distance(problem.point(b)) / speed
    };
    let (arrive, go) = (0..robots.len())
        .filter(|&r| q.get(r, u) > 0.0 && may(r))
        .fold((f64::INFINITY, f64::INFINITY), |(a, g), r| {
            (
                a.min(time(r, robots[r].at.point, task.from.point)),
                g.min(time(r, task.from.point, task.to.point)),
            )
        });
    if arrive.is_finite() {
        (arrive, go)
    } else {
        (0.0, 0.0)
    }
}

/// The precedence critical path when task `t` starts no earlier than
/// `times(t).0` and takes `times(t).1`.
fn critical_path(problem: &Problem, times: impl Fn(usize) -> (f64, f64)) -> f64 {
    let net = problem.network();
    let mut end = vec![0.0f64; problem.tasks().len()];
    for &t in net.topological_order() {
        let (release, exec) = times(t);
        let ready = net
            .predecessors(t)
            .iter()
            .map(|&a| end[a])
            .fold(release, f64::max);
        end[t] = ready + exec;
    }
    end.into_iter().fold(0.0, f64::max)
}
