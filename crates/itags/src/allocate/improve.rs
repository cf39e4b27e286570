//! Anytime improvement of a solution (`--improve`): a local search over
//! allocations around the incumbent. Its moves keep every task's traits met:
//! drop a robot a task does not need, replace a task's member by another
//! robot, swap two robots between two tasks. Each neighbour is scheduled
//! from the incumbent's task order by tabu search; the best neighbour of
//! the first batch that beats the incumbent becomes the incumbent, until no
//! neighbour does (a local optimum) or the time is up.

use std::time::Instant;

use rayon::prelude::*;

use crate::problem::traits::task_mismatch;
use crate::problem::{Allocation, Problem, RobotId, TaskId};
use crate::schedule::{Schedule, Scheduler};

/// One step of the local search.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Move {
    /// Take the robot off the task.
    Drop(TaskId, RobotId),
    /// Put the second robot on the task in the first one's place.
    Replace(TaskId, RobotId, RobotId),
    /// The first robot leaves the first task for the second, the second
    /// robot the second task for the first.
    Swap(TaskId, RobotId, TaskId, RobotId),
}

impl Move {
    fn apply(self, alloc: &Allocation) -> Allocation {
        let mut a = alloc.clone();
        match self {
            Move::Drop(t, r) => {
                a.unassign(t, r);
            }
            Move::Replace(t, r, by) => {
                a.unassign(t, r);
                a.assign(t, by);
            }
            Move::Swap(t1, r1, t2, r2) => {
                a.unassign(t1, r1);
                a.unassign(t2, r2);
                a.assign(t1, r2);
                a.assign(t2, r1);
            }
        }
        a
    }
}

/// Every move from `alloc` whose result still meets the tasks it changes:
/// drops first, then replacements, then swaps (the cheapest to schedule
/// and the likeliest to help first).
fn moves(problem: &Problem, alloc: &Allocation) -> Vec<Move> {
    let tasks = (0..problem.tasks().len()).map(TaskId::from);
    let robots = || (0..problem.robots().len()).map(RobotId::from);
    let met = |a: &Allocation, t: TaskId| task_mismatch(problem, a, t) <= 0.0;
    let members: Vec<(TaskId, RobotId)> = tasks
        .flat_map(|t| alloc.coalition(t).map(move |r| (t, r)))
        .collect();
    let mut drops = Vec::new();
    let mut replaces = Vec::new();
    for &(t, r) in &members {
        let mut without = alloc.clone();
        without.unassign(t, r);
        if met(&without, t) {
            drops.push(Move::Drop(t, r));
        }
        for by in robots().filter(|&b| !alloc.has(t, b)) {
            if met(&Move::Replace(t, r, by).apply(alloc), t) {
                replaces.push(Move::Replace(t, r, by));
            }
        }
    }
    let mut swaps = Vec::new();
    for (i, &(t1, r1)) in members.iter().enumerate() {
        for &(t2, r2) in &members[i + 1..] {
            if t1 == t2 || r1 == r2 || alloc.has(t2, r1) || alloc.has(t1, r2) {
                continue;
            }
            let m = Move::Swap(t1, r1, t2, r2);
            let a = m.apply(alloc);
            if met(&a, t1) && met(&a, t2) {
                swaps.push(m);
            }
        }
    }
    drops.into_iter().chain(replaces).chain(swaps).collect()
}

/// Neighbours scheduled at once, between two looks at the clock.
const BATCH: usize = 16;

/// How an improvement phase went.
pub(super) struct Improved {
    pub(super) alloc: Allocation,
    pub(super) schedule: Schedule,
    /// Incumbents after the first.
    pub(super) improvements: u64,
    /// Seconds since the run began when the last incumbent was found
    /// (None: none was).
    pub(super) last: Option<f64>,
    /// The local search ended at a local optimum (not at the deadline).
    pub(super) converged: bool,
    /// Neighbours scheduled.
    pub(super) evaluated: u64,
}

/// Improves `(alloc, schedule)` until a local optimum or `deadline`, with
/// `iterations` of tabu search per neighbour; `found(makespan)` hears of
/// each new incumbent.
pub(super) fn improve(
    scheduler: &Scheduler,
    iterations: usize,
    (alloc, schedule): (Allocation, Schedule),
    clock: Instant,
    deadline: Instant,
    mut found: impl FnMut(f64),
) -> Improved {
    let problem = scheduler.problem();
    let mut out = Improved {
        alloc,
        schedule,
        improvements: 0,
        last: None,
        converged: false,
        evaluated: 0,
    };
    'outer: loop {
        let moves = moves(problem, &out.alloc);
        for batch in moves.chunks(BATCH) {
            if Instant::now() >= deadline {
                return out;
            }
            let (alloc, incumbent) = (&out.alloc, &out.schedule);
            let tried: Vec<Option<(Allocation, Schedule)>> = batch
                .par_iter()
                .map(|m| {
                    let a = m.apply(alloc);
                    let s = scheduler
                        .prepare(&a)
                        .and_then(|p| p.improve(incumbent, iterations))
                        .ok()?;
                    Some((a, s))
                })
                .collect();
            out.evaluated += batch.len() as u64;
            let bar = incumbent.makespan * (1.0 - 1e-9);
            let best = tried
                .into_iter()
                .flatten()
                .filter(|(_, s)| s.makespan < bar)
                .reduce(|a, b| if b.1.makespan < a.1.makespan { b } else { a });
            if let Some((a, s)) = best {
                found(s.makespan);
                out.alloc = a;
                out.schedule = s;
                out.improvements += 1;
                out.last = Some(clock.elapsed().as_secs_f64());
                continue 'outer;
            }
        }
        out.converged = true;
        return out;
    }
}
