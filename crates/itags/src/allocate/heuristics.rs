//! The search heuristics of the paper: APR (Eq. 2), NSQ (Eq. 3) and TETAQ.
//!
//! TETAQ = (1 - alpha) * APR + alpha * NSQ. The paper's Eq. 4 prints the
//! weights the other way round; its prose, its experiments (alpha = 1
//! "mimics breadth-first search") and the authors' code use this one, so
//! alpha = 0 is pure APR and alpha = 1 pure NSQ.

use crate::problem::{Problem, TaskId};
use crate::schedule::Allocation;

/// Allocation Percentage Remaining: the unmet share of the required traits,
/// ||max(Y* - A Q, 0)||_1,1 / ||Y*||_1,1 (0 when nothing is required).
///
/// ```
/// use itags::allocate::heuristics::apr;
/// use itags::problem::{Problem, RobotId, TaskId};
/// use itags::schedule::Allocation;
/// let text = r#"{"format": "itags-problem/1", "name": "p", "traits": ["w"], "map": "open",
///   "species": [{"name": "s", "traits": {"w": 2}, "speed": 1, "space": "ground"}],
///   "robots": [{"name": "a", "species": "s", "at": [0, 0]}, {"name": "b", "species": "s", "at": [0, 0]}],
///   "tasks": [{"name": "t", "requires": {"w": 4}, "duration": 1, "from": [1, 1]}]}"#;
/// let (p, _) = Problem::parse(text, None).unwrap();
/// let mut a = Allocation::for_problem(&p);
/// assert_eq!(apr(&p, &a), 1.0);
/// a.assign(TaskId(0), RobotId(0));
/// assert_eq!(apr(&p, &a), 0.5);
/// ```
pub fn apr(problem: &Problem, alloc: &Allocation) -> f64 {
    let total: f64 = (0..problem.tasks().len())
        .flat_map(|t| problem.desired_traits().row(t).iter().copied())
        .sum();
    if total <= 0.0 {
        return 0.0;
    }
    trait_mismatch(problem, alloc) / total
}

/// The trait mismatch error ||max(Y* - A Q, 0)||_1,1.
pub fn trait_mismatch(problem: &Problem, alloc: &Allocation) -> f64 {
    (0..problem.tasks().len())
        .map(|t| task_mismatch(problem, alloc, TaskId::from(t)))
        .sum()
}

/// One task's row of the mismatch, summed over traits.
pub fn task_mismatch(problem: &Problem, alloc: &Allocation, task: TaskId) -> f64 {
    let (q, y) = (problem.robot_traits(), problem.desired_traits());
    (0..problem.traits().len())
        .map(|u| {
            let have: f64 = alloc.coalition(task).map(|r| q.get(r.index(), u)).sum();
            unmet(y.get(task.index(), u), have)
        })
        .sum()
}

/// How much of `need` is still missing when `have` is given; shortfalls
/// within the trait tolerance count as met.
pub fn unmet(need: f64, have: f64) -> f64 {
    if have >= need * (1.0 - crate::problem::TRAIT_TOLERANCE) {
        0.0
    } else {
        need - have
    }
}

/// Normalised Schedule Quality: (C - C_best) / (C_worst - C_best), clamped
/// to [0, 1] (0 when the two references coincide).
pub fn nsq(makespan: f64, best: f64, worst: f64) -> f64 {
    if worst <= best {
        return 0.0;
    }
    ((makespan - best) / (worst - best)).clamp(0.0, 1.0)
}

/// TETAQ = (1 - alpha) * APR + alpha * NSQ.
pub fn tetaq(alpha: f64, apr: f64, nsq: f64) -> f64 {
    (1.0 - alpha) * apr + alpha * nsq
}
