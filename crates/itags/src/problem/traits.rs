//! Trait arithmetic over coalitions: what a coalition brings, what a task
//! still lacks, and the trait mismatch error of the paper's Eq. 1,
//! ||max(Y* - A Q, 0)||_1,1. Every layer that asks "does this coalition
//! meet this task" asks here, so the tolerance is applied one way.
//!
//! ```
//! use itags::problem::{traits, Allocation, Problem, RobotId, TaskId};
//! let text = r#"{"format": "itags-problem/1", "name": "p", "traits": ["w"], "map": "open",
//!   "species": [{"name": "s", "traits": {"w": 2}, "speed": 1, "space": "ground"}],
//!   "robots": [{"name": "a", "species": "s", "at": [0, 0]}, {"name": "b", "species": "s", "at": [0, 0]}],
//!   "tasks": [{"name": "t", "requires": {"w": 4}, "duration": 1, "from": [1, 1]}]}"#;
//! let (p, _) = Problem::parse(text, None).unwrap();
//! let mut a = Allocation::for_problem(&p);
//! a.assign(TaskId(0), RobotId(0));
//! assert_eq!(traits::trait_mismatch(&p, &a), 2.0);
//! assert_eq!(traits::total_required(&p), 4.0);
//! a.assign(TaskId(0), RobotId(1));
//! assert_eq!(traits::trait_mismatch(&p, &a), 0.0);
//! ```

use super::{Allocation, Problem, RobotId, TaskId};

/// Relative tolerance when comparing trait sums with requirements: a
/// shortfall within `need * TRAIT_TOLERANCE` counts as met (sums of
/// decimal trait values are rarely exact).
pub const TRAIT_TOLERANCE: f64 = 1e-9;

/// How much of `need` is still missing when `have` is given; shortfalls
/// within the trait tolerance count as met.
#[inline]
pub fn unmet(need: f64, have: f64) -> f64 {
    if have >= need * (1.0 - TRAIT_TOLERANCE) {
        0.0
    } else {
        need - have
    }
}

/// What `robots` bring of trait `u` together, summed in the order given.
#[inline]
pub fn brought(problem: &Problem, robots: impl IntoIterator<Item = RobotId>, u: usize) -> f64 {
    let q = problem.robot_traits();
    robots.into_iter().map(|r| q.get(r.index(), u)).sum()
}

/// The shortfall of trait `u` for `task` when `robots` are its coalition.
#[inline]
pub fn trait_unmet(
    problem: &Problem,
    task: TaskId,
    robots: impl IntoIterator<Item = RobotId>,
    u: usize,
) -> f64 {
    let need = problem.desired_traits().get(task.index(), u);
    unmet(need, brought(problem, robots, u))
}

/// One task's row of the mismatch under `alloc`, summed over traits.
///
/// Equal, bit for bit, to summing [`trait_unmet`] over the traits: each
/// trait's sum runs over the coalition in id order, as there; the
/// coalition is only decoded once.
pub fn task_mismatch(problem: &Problem, alloc: &Allocation, task: TaskId) -> f64 {
    row_mismatch(problem, task, alloc.coalition(task))
}

/// [`task_mismatch`] of `alloc` with `extra` added to `task`'s coalition,
/// without building that allocation (bit for bit the same number).
pub fn task_mismatch_with(
    problem: &Problem,
    alloc: &Allocation,
    task: TaskId,
    extra: RobotId,
) -> f64 {
    let mut rest = alloc.coalition(task).filter(|&r| r != extra).peekable();
    let mut extra = Some(extra);
    // The coalition in id order, `extra` in its place.
    let merged = std::iter::from_fn(move || match (extra, rest.peek()) {
        (Some(e), Some(&r)) if r < e => rest.next(),
        (Some(e), _) => extra.take().map(|_| e),
        (None, _) => rest.next(),
    });
    row_mismatch(problem, task, merged)
}

/// The mismatch of `task` under a coalition given in id order.
fn row_mismatch(problem: &Problem, task: TaskId, coalition: impl Iterator<Item = RobotId>) -> f64 {
    const ON_STACK: usize = 32;
    let traits = problem.traits().len();
    let need = problem.desired_traits().row(task.index());
    let q = problem.robot_traits();
    let mut stack = [-0.0f64; ON_STACK];
    let mut heap = Vec::new();
    let have: &mut [f64] = if traits <= ON_STACK {
        &mut stack[..traits]
    } else {
        heap.resize(traits, -0.0);
        &mut heap
    };
    // -0.0 is where an f64 sum starts, so these are the same sums.
    for r in coalition {
        for (h, v) in have.iter_mut().zip(q.row(r.index())) {
            *h += v;
        }
    }
    need.iter()
        .zip(have.iter())
        .map(|(&n, &h)| unmet(n, h))
        .sum()
}

/// The trait mismatch error ||max(Y* - A Q, 0)||_1,1: 0 exactly when every
/// task's coalition meets its requirements.
pub fn trait_mismatch(problem: &Problem, alloc: &Allocation) -> f64 {
    (0..problem.tasks().len())
        .map(|t| task_mismatch(problem, alloc, TaskId::from(t)))
        .sum()
}

/// ||Y*||_1,1: everything every task requires, the denominator of APR.
pub fn total_required(problem: &Problem) -> f64 {
    (0..problem.tasks().len())
        .flat_map(|t| problem.desired_traits().row(t).iter().copied())
        .sum()
}

/// A requirement an allocation leaves unmet.
#[derive(Clone, Debug, PartialEq)]
pub struct Shortfall {
    /// The task's name.
    pub task: String,
    /// The trait's name.
    pub name: String,
    /// What the task requires of it.
    pub need: f64,
    /// What its coalition brings.
    pub given: f64,
}

/// Every requirement `alloc` leaves unmet, by task and then trait.
pub fn shortfalls(problem: &Problem, alloc: &Allocation) -> Vec<Shortfall> {
    let mut out = Vec::new();
    for (t, task) in problem.tasks().iter().enumerate() {
        let t_id = TaskId::from(t);
        for (u, name) in problem.traits().iter().enumerate() {
            let need = problem.desired_traits().get(t, u);
            let given = brought(problem, alloc.coalition(t_id), u);
            if unmet(need, given) > 0.0 {
                out.push(Shortfall {
                    task: task.name.clone(),
                    name: name.clone(),
                    need,
                    given,
                });
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::random::{RandomProblem, random_allocation};

    #[test]
    fn task_mismatch_is_the_sum_of_each_traits_shortfall_bit_for_bit() {
        for seed in 0..60u64 {
            let params = RandomProblem {
                traits: 1 + seed as usize % 4,
                ..RandomProblem::default()
            };
            let (p, _) = Problem::from_file(&params.generate(seed), None).unwrap();
            let full = random_allocation(&p, seed);
            // Partial allocations too: every other task emptied.
            let mut partial = Allocation::for_problem(&p);
            for t in (0..p.tasks().len()).step_by(2).map(TaskId::from) {
                for r in full.coalition(t) {
                    partial.assign(t, r);
                }
            }
            for a in [&full, &partial, &Allocation::for_problem(&p)] {
                for t in (0..p.tasks().len()).map(TaskId::from) {
                    let by_trait: f64 = (0..p.traits().len())
                        .map(|u| trait_unmet(&p, t, a.coalition(t), u))
                        .sum();
                    let fast = task_mismatch(&p, a, t);
                    assert_eq!(
                        fast.to_bits(),
                        by_trait.to_bits(),
                        "seed {seed}, task {t:?}"
                    );
                }
            }
            assert_eq!(
                trait_mismatch(&p, &full),
                0.0,
                "a random allocation meets every task"
            );
        }
    }
}
