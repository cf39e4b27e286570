//! The search heuristics of the paper: APR (Eq. 2), NSQ (Eq. 3) and TETAQ.
//!
//! TETAQ = (1 - alpha) * APR + alpha * NSQ. The paper's Eq. 4 prints the
//! weights the other way round; its prose, its experiments (alpha = 1
//! "mimics breadth-first search") and the authors' code use this one, so
//! alpha = 0 is pure APR and alpha = 1 pure NSQ.

use crate::problem::traits::{total_required, trait_mismatch};
use crate::problem::{Allocation, Problem};

/// Allocation Percentage Remaining: the unmet share of the required traits,
/// ||max(Y* - A Q, 0)||_1,1 / ||Y*||_1,1 (0 when nothing is required).
///
/// ```
/// use itags::allocate::heuristics::apr;
/// use itags::problem::{Allocation, Problem, RobotId, TaskId};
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
    apr_of(trait_mismatch(problem, alloc), total_required(problem))
}

/// APR from a trait mismatch and ||Y*||_1,1 (0 when nothing is required).
pub fn apr_of(mismatch: f64, total: f64) -> f64 {
    if total > 0.0 { mismatch / total } else { 0.0 }
}

/// Normalised Schedule Quality: (C - C_best) / (C_worst - C_best), clamped
/// to [0, 1] (0 when the two references coincide).
///
/// ```
/// use itags::allocate::heuristics::nsq;
/// assert_eq!(nsq(150.0, 100.0, 200.0), 0.5);
/// assert_eq!(nsq(250.0, 100.0, 200.0), 1.0);
/// ```
pub fn nsq(makespan: f64, best: f64, worst: f64) -> f64 {
    if worst <= best {
        return 0.0;
    }
    ((makespan - best) / (worst - best)).clamp(0.0, 1.0)
}

/// TETAQ = (1 - alpha) * APR + alpha * NSQ.
///
/// ```
/// use itags::allocate::heuristics::tetaq;
/// assert_eq!(tetaq(0.0, 0.4, 0.9), 0.4); // pure APR
/// assert_eq!(tetaq(1.0, 0.4, 0.9), 0.9); // pure NSQ
/// ```
pub fn tetaq(alpha: f64, apr: f64, nsq: f64) -> f64 {
    (1.0 - alpha) * apr + alpha * nsq
}
