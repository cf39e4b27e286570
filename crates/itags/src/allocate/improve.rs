//! Anytime improvement of a solution (`--improve`): a local search over
//! allocations around the incumbent. Its moves keep every task's traits met:
//! drop a robot a task does not need, replace a task's member by another
//! robot, swap two robots between two tasks. Each neighbour is scheduled
//! from the incumbent's task order by tabu search; the best neighbour of
//! the first batch that beats the incumbent becomes the incumbent. When no
//! neighbour does, the incumbent's order is kicked (random swaps of
//! adjacent tasks that precedence leaves free) and searched again by tabu
//! search, a batch of kicks at a time; the local search ends after a few
//! batches that find nothing better (a local optimum), or when the time
//! is up.

use std::time::Instant;

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;
use rayon::prelude::*;

use crate::problem::traits::task_mismatch;
use crate::problem::{Allocation, Problem, RobotId, TaskId};
use crate::schedule::{Schedule, Scheduler};
use crate::stop::Deadline;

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

/// Neighbours scheduled at once, between two looks at the clock; also the
/// kicked orders tried at once.
const BATCH: usize = 16;
/// Batches of kicks that find nothing better before the search ends.
const IDLE_KICKS: usize = 3;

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

/// Improves `(alloc, schedule)` until a local optimum or `deadline` (its
/// instant or its cancel flag), with
/// `iterations` of tabu search per neighbour, kicks drawn from `seed`;
/// `found(makespan)` hears of each new incumbent.
pub(super) fn improve(
    scheduler: &Scheduler,
    (iterations, seed): (usize, u64),
    (alloc, schedule): (Allocation, Schedule),
    clock: Instant,
    deadline: &Deadline,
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
            if deadline.passed() {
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
            let best = best_below(tried.into_iter().flatten(), incumbent.makespan, |t| &t.1);
            if let Some((a, s)) = best {
                out.alloc = a;
                out.accept(s, clock, &mut found);
                continue 'outer;
            }
        }
        for round in 0..IDLE_KICKS {
            if deadline.passed() {
                return out;
            }
            let kicks = seed ^ (out.improvements << 8 | round as u64);
            let better = kick(scheduler, iterations, &out, kicks);
            out.evaluated += BATCH as u64;
            if let Some(better) = better {
                out.accept(better, clock, &mut found);
                continue 'outer;
            }
        }
        out.converged = true;
        return out;
    }
}

impl Improved {
    /// `schedule` (of `self.alloc`) is the new incumbent.
    fn accept(&mut self, schedule: Schedule, clock: Instant, found: &mut impl FnMut(f64)) {
        found(schedule.makespan);
        self.schedule = schedule;
        self.improvements += 1;
        self.last = Some(clock.elapsed().as_secs_f64());
    }
}

/// The item of least makespan that beats `incumbent` (by more than
/// rounding), the first of equals.
fn best_below<T>(
    items: impl Iterator<Item = T>,
    incumbent: f64,
    schedule: impl Fn(&T) -> &Schedule,
) -> Option<T> {
    let bar = incumbent * (1.0 - 1e-9);
    items.filter(|t| schedule(t).makespan < bar).reduce(|a, b| {
        if schedule(&b).makespan < schedule(&a).makespan {
            b
        } else {
            a
        }
    })
}

/// The best of a batch of kicked orders of the incumbent, each searched by
/// tabu search, if it beats the incumbent.
fn kick(scheduler: &Scheduler, iterations: usize, out: &Improved, seed: u64) -> Option<Schedule> {
    let prepared = scheduler.prepare(&out.alloc).ok()?;
    let net = scheduler.problem().network();
    let n = out.schedule.order.len();
    if n < 2 {
        return None;
    }
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let orders: Vec<Vec<TaskId>> = (0..BATCH)
        .map(|_| {
            let mut order = out.schedule.order.clone();
            for _ in 0..rng.gen_range(1..=n) {
                let i = rng.gen_range(0..n - 1);
                if !net.precedes(order[i].index(), order[i + 1].index()) {
                    order.swap(i, i + 1);
                }
            }
            order
        })
        .collect();
    let tried: Vec<Schedule> = orders
        .par_iter()
        .filter_map(|o| prepared.from_order(o, iterations).ok())
        .collect();
    best_below(tried.into_iter(), out.schedule.makespan, |s| s)
}
