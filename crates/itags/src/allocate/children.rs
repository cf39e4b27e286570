//! An expansion's children: which to generate, and scheduling them (all,
//! or the best by an estimate, see [`Evaluate`]).

use std::time::Instant;

use rayon::prelude::*;

use super::Evaluate;
use crate::problem::traits::trait_unmet;
use crate::problem::{Allocation, Problem, RobotId, TaskId};
use crate::schedule::{Schedule, Scheduler};
use crate::stop::Deadline;

/// The children worth generating: a robot on a task that still lacks a
/// trait the robot has, if it `can` do the task.
pub(super) fn children(
    problem: &Problem,
    alloc: &Allocation,
    can: impl Fn(TaskId, RobotId) -> bool,
) -> Vec<(TaskId, RobotId)> {
    let q = problem.robot_traits();
    let traits = problem.traits().len();
    let mut out = Vec::new();
    for t in (0..problem.tasks().len()).map(TaskId::from) {
        let lacking: Vec<usize> = (0..traits)
            .filter(|&u| trait_unmet(problem, t, alloc.coalition(t), u) > 0.0)
            .collect();
        if lacking.is_empty() {
            continue;
        }
        for r in (0..problem.robots().len()).map(RobotId::from) {
            if !alloc.has(t, r) && lacking.iter().any(|&u| q.get(r.index(), u) > 0.0) && can(t, r) {
                out.push((t, r));
            }
        }
    }
    out
}

/// Runs `f`, adding the seconds it takes to `total`.
pub(super) fn timed<T>(total: &mut f64, f: impl FnOnce() -> T) -> T {
    let t = Instant::now();
    let out = f();
    *total += t.elapsed().as_secs_f64();
    out
}

/// A child's makespan as the search knows it when generating it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Makespan {
    /// Scheduled: its makespan, or None when it has no schedule.
    Scheduled(Option<f64>),
    /// An upper bound from the parent's schedule; scheduled when popped.
    Estimated(f64),
}

/// What scheduling one expansion's children needs.
pub(super) struct Expansion<'e, 'a> {
    pub(super) scheduler: &'e Scheduler<'a>,
    pub(super) iterations: usize,
    pub(super) evaluate: Evaluate,
    pub(super) alloc: &'e Allocation,
    pub(super) schedule: Option<&'e Schedule>,
    pub(super) candidates: &'e [(TaskId, RobotId)],
    /// When the run's time is up (or it is cancelled): scheduling stops
    /// there (an expansion of 400 x 400 children must not run far past the
    /// limit).
    pub(super) deadline: Deadline,
}

/// Children scheduled at once, between two looks at the clock.
pub(super) const CLOCK_BATCH: usize = 2048;

/// `f` of every index in `items`, in parallel and in order; None when
/// `deadline` passes first.
pub(super) fn batched<T: Send>(
    items: &[usize],
    deadline: &Deadline,
    f: impl Fn(usize) -> T + Sync,
) -> Option<Vec<T>> {
    let mut out = Vec::with_capacity(items.len());
    for batch in items.chunks(CLOCK_BATCH) {
        if deadline.passed() {
            return None;
        }
        out.par_extend(batch.par_iter().map(|&i| f(i)));
    }
    Some(out)
}

/// The parent's improved schedule and each child's makespan (ITAGS), in
/// parallel; the results come back in candidate order whatever the number
/// of threads, and the seconds go to `scheduling`. With [`Evaluate::Best`]
/// only the best children by `key(i, estimate)` (ties: the first) and those
/// the estimate cannot bound are scheduled. No schedule and all unscheduled
/// for ITAGS_S, or when the parent cannot be prepared. None when the
/// deadline passed before every child was scheduled.
pub(super) fn schedule_children(
    e: &Expansion,
    scheduling: &mut f64,
    key: impl Fn(usize, f64) -> f64,
) -> Option<(Option<Schedule>, Vec<Makespan>)> {
    let none = || vec![Makespan::Scheduled(None); e.candidates.len()];
    let Some(parent) = e.schedule else {
        return Some((None, none()));
    };
    timed(scheduling, || {
        let Ok(prepared) = e.scheduler.prepare(e.alloc) else {
            return Some((Some(parent.clone()), none()));
        };
        let parent = prepared
            .improve(parent, e.iterations)
            .unwrap_or_else(|_| parent.clone());
        let schedule = |i: usize| {
            let (t, r) = e.candidates[i];
            Makespan::Scheduled(prepared.child(&parent, r, t, 0).ok().map(|s| s.makespan))
        };
        // Every child when the batch holds them all (or no estimate can
        // be made): the paper's algorithm.
        let deferred = match e.evaluate {
            Evaluate::Best(k) if k < e.candidates.len() => {
                prepared.estimator(&parent).ok().map(|est| (k, est))
            }
            _ => None,
        };
        let Some((k, estimator)) = deferred else {
            let every: Vec<usize> = (0..e.candidates.len()).collect();
            let all = batched(&every, &e.deadline, schedule)?;
            return Some((Some(parent.clone()), all));
        };
        // Estimates plan paths too (a robot's first move, at the root):
        // batched, so that the deadline cuts them short as well.
        let every: Vec<usize> = (0..e.candidates.len()).collect();
        let mut out = batched(&every, &e.deadline, |i| {
            let (t, r) = e.candidates[i];
            match estimator.makespan(r, t) {
                Ok(m) => Makespan::Estimated(m),
                Err(_) => Makespan::Scheduled(None),
            }
        })?;
        let mut ranked: Vec<(f64, usize)> = out
            .iter()
            .enumerate()
            .filter_map(|(i, m)| match m {
                Makespan::Estimated(m) => Some((key(i, *m), i)),
                Makespan::Scheduled(_) => None,
            })
            .collect();
        ranked.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut now: Vec<usize> = ranked.iter().take(k).map(|&(_, i)| i).collect();
        // Those the estimate could not bound may still have a schedule.
        now.extend((0..out.len()).filter(|&i| out[i] == Makespan::Scheduled(None)));
        now.sort_unstable();
        let scheduled = batched(&now, &e.deadline, schedule)?;
        for (i, m) in now.into_iter().zip(scheduled) {
            out[i] = m;
        }
        drop(estimator);
        Some((Some(parent), out))
    })
}
