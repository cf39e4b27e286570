//! Recreate by best insertion: tasks that lack coalitions get one, a task
//! at a time, each coalition built robot by robot into the schedule of the
//! rest. Used by the large neighbourhood search (`lns.rs`) to repair a
//! ruined allocation; from the empty allocation it gives a first answer
//! (`insertion_from_empty`), which only the tests and the `improve` bench
//! use so far: `solve` starts from ITAGS's answer.
//!
//! A robot is added to a task as [`Prepared::child`] adds it: at the best
//! place of its sequence in the current task order. The robots worth trying
//! are those that bring a trait the task still lacks; each is first ranked
//! by [`Estimator`](crate::schedule::Estimator)'s bound (the makespan under
//! the current order, then how much later the task ends and the robot's
//! next task can start, per share of the shortfall it covers), and only the
//! best few are scheduled. The one whose schedule has the least makespan
//! (then the least sum of task ends, again per share covered) joins. Since
//! a task starts when its last member arrives, each later member is chosen
//! knowing when the others come: the estimate's start is the latest of
//! theirs and its own. Once the task is met, members it no longer needs
//! leave if that makes nothing later.
//!
//! Which task goes next: with few tasks waiting, each is tried and the one
//! that leaves the least makespan (then sum of ends) is kept; with many, the
//! first in the current order, so that a task's predecessors have their
//! coalitions, and times, before it does (as list scheduling goes).
//! Every answer is re-timed by the scheduler from scratch, so it has the
//! semantics of every other.

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

use crate::problem::traits::{task_mismatch, task_mismatch_with};
use crate::problem::{Allocation, RobotId, TaskId};
use crate::schedule::{Prepared, Schedule, Scheduler};
use crate::stop::Deadline;

/// Robots scheduled at each step of a coalition: the best by estimate.
const EXACT: usize = 4;
/// Up to this many tasks waiting, every one is tried before one is kept.
pub(super) const CHEAPEST: usize = 8;
/// The chance of passing over a robot, when insertion is randomised (an
/// LNS walker's recreate): small, so that choices stay good but vary.
pub(super) const BLINK: f64 = 0.05;

/// How the next task to insert is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Pick {
    /// Every waiting task tried; the one that leaves the least makespan.
    Cheapest,
    /// The first waiting task in the current task order.
    InOrder,
    /// The waiting tasks in the order they were given.
    Given,
}

/// `alloc` with every task's traits met, by best insertion into the
/// schedule of `order` (a linear extension of precedence; None: list
/// scheduling and tabu search of `alloc`), and its schedule from the
/// scheduler. With a `seed`, robots are sometimes passed over at random
/// (a varied answer); without, the greedy answer. None when some task
/// cannot be met (no robot that could join can make its moves) or the
/// deadline passed first.
pub(crate) fn complete(
    scheduler: &Scheduler,
    alloc: Allocation,
    order: Option<&[TaskId]>,
    deadline: &Deadline,
    seed: Option<u64>,
) -> Option<(Allocation, Schedule)> {
    let mut b = Builder::new(scheduler, alloc, order)?;
    let mut rng = Pcg64Mcg::seed_from_u64(seed.unwrap_or(0));
    b.blink = if seed.is_some() { BLINK } else { 0.0 };
    let pending = b.pending();
    let pick = if pending.len() <= CHEAPEST {
        Pick::Cheapest
    } else {
        Pick::InOrder
    };
    b.recreate(pending, pick, deadline, &mut rng)?;
    b.finish(0)
}

/// An allocation being completed, prepared, with its schedule.
pub(super) struct Builder<'s, 'a> {
    scheduler: &'s Scheduler<'a>,
    prepared: Prepared<'s, 'a>,
    pub(super) alloc: Allocation,
    pub(super) schedule: Schedule,
    /// The chance of passing over a candidate robot.
    pub(super) blink: f64,
}

/// What inserting one task gave: the robots it added and the schedule.
struct Inserted {
    robots: Vec<RobotId>,
    schedule: Schedule,
}

/// Least makespan first, then least `second`; ties to the first.
fn better(a: (f64, f64), b: (f64, f64)) -> bool {
    a.0 < b.0 || (a.0 == b.0 && a.1 < b.1)
}

/// The sum of the schedule's task ends.
fn flow(s: &Schedule) -> f64 {
    s.end.iter().sum()
}

impl<'s, 'a> Builder<'s, 'a> {
    /// `alloc` prepared, scheduled under `order` (None: from scratch).
    pub(super) fn new(
        scheduler: &'s Scheduler<'a>,
        alloc: Allocation,
        order: Option<&[TaskId]>,
    ) -> Option<Builder<'s, 'a>> {
        let prepared = scheduler.prepare(&alloc).ok()?;
        let schedule = match order {
            Some(o) => prepared.from_order(o, 0).ok()?,
            None => scheduler.schedule(&alloc).ok()?,
        };
        Some(Builder {
            scheduler,
            prepared,
            alloc,
            schedule,
            blink: 0.0,
        })
    }

    /// The tasks whose traits are not met, in the schedule's order.
    pub(super) fn pending(&self) -> Vec<TaskId> {
        let p = self.scheduler.problem();
        let order = &self.schedule.order;
        let unmet = |t: &&TaskId| task_mismatch(p, &self.alloc, **t) > 0.0;
        order.iter().filter(unmet).copied().collect()
    }

    /// Inserts every task of `pending` (chosen by `pick`); None when one
    /// cannot be met or the deadline passed (the builder is then spoilt).
    pub(super) fn recreate(
        &mut self,
        mut pending: Vec<TaskId>,
        pick: Pick,
        deadline: &Deadline,
        rng: &mut Pcg64Mcg,
    ) -> Option<()> {
        while !pending.is_empty() {
            if deadline.passed() {
                return None;
            }
            let i = match pick {
                Pick::Cheapest if pending.len() > 1 => self.cheapest(&pending, rng)?,
                Pick::InOrder => {
                    let pos = positions(&self.schedule.order);
                    (0..pending.len()).min_by_key(|&i| pos[pending[i].index()])?
                }
                _ => 0,
            };
            let t = pending.remove(i);
            self.insert(t, rng)?;
        }
        Some(())
    }

    /// The index in `pending` of the task whose insertion leaves the least
    /// makespan (then sum of ends); each is tried and undone.
    fn cheapest(&mut self, pending: &[TaskId], rng: &mut Pcg64Mcg) -> Option<usize> {
        let mut best: Option<((f64, f64), usize)> = None;
        for (i, &t) in pending.iter().enumerate() {
            let (alloc, schedule) = (self.alloc.clone(), self.schedule.clone());
            let tried = self.coalition(t, rng);
            if let Some(done) = &tried {
                let key = (done.schedule.makespan, flow(&done.schedule));
                if best.is_none_or(|(b, _)| better(key, b)) {
                    best = Some((key, i));
                }
            }
            for &r in tried.as_ref().map_or(&[][..], |d| &d.robots) {
                self.prepared.unassign(r, t).ok()?;
            }
            if tried.is_none() {
                // A failed coalition may have left members on the task.
                self.prepared = self.scheduler.prepare(&alloc).ok()?;
            }
            (self.alloc, self.schedule) = (alloc, schedule);
        }
        best.map(|(_, i)| i)
    }

    /// Completes task `t`'s coalition; None when it cannot be met.
    pub(super) fn insert(&mut self, t: TaskId, rng: &mut Pcg64Mcg) -> Option<()> {
        self.coalition(t, rng).map(|_| ())
    }

    /// Task `t`'s coalition completed robot by robot, then pruned of
    /// members it does not need; the robots it kept and the schedule.
    fn coalition(&mut self, t: TaskId, rng: &mut Pcg64Mcg) -> Option<Inserted> {
        let p = self.scheduler.problem();
        let mut added = Vec::new();
        while task_mismatch(p, &self.alloc, t) > 0.0 {
            let r = self.step(t, rng)?;
            added.push(r);
        }
        // The latest to join first: an earlier member may have been needed
        // only for what a later one also brings.
        for i in (0..added.len()).rev() {
            let r = added[i];
            let mut without = self.alloc.clone();
            without.unassign(t, r);
            if task_mismatch(p, &without, t) > 0.0 {
                continue;
            }
            self.prepared.unassign(r, t).ok()?;
            let kept = self.prepared.from_order(&self.schedule.order, 0).ok();
            let old = (self.schedule.makespan, flow(&self.schedule));
            match kept {
                Some(s) if !better(old, (s.makespan, flow(&s))) => {
                    self.alloc = without;
                    self.schedule = s;
                    added.remove(i);
                }
                _ => self.prepared.assign(r, t).ok()?,
            }
        }
        Some(Inserted {
            robots: added,
            schedule: self.schedule.clone(),
        })
    }

    /// One robot added to task `t`: of those that bring a trait it lacks,
    /// the best few by estimate are scheduled and the best schedule kept.
    fn step(&mut self, t: TaskId, rng: &mut Pcg64Mcg) -> Option<RobotId> {
        let p = self.scheduler.problem();
        let before = task_mismatch(p, &self.alloc, t);
        let mut ranked: Vec<(f64, f64, RobotId, f64)> = Vec::new();
        {
            let estimator = self.prepared.estimator(&self.schedule).ok()?;
            for r in (0..p.robots().len()).map(RobotId::from) {
                if self.alloc.has(t, r) {
                    continue;
                }
                let gain = (before - task_mismatch_with(p, &self.alloc, t, r)) / before;
                if gain <= 0.0 {
                    continue;
                }
                if let Ok(e) = estimator.insertion(r, t) {
                    ranked.push((e.makespan, (e.later + e.push) / gain, r, gain));
                }
            }
        }
        // Blinks pass over some robots, never all of them.
        if self.blink > 0.0 && ranked.len() > 1 {
            let kept: Vec<_> = ranked
                .iter()
                .filter(|_| !rng.gen_bool(self.blink))
                .copied()
                .collect();
            if !kept.is_empty() {
                ranked = kept;
            }
        }
        ranked.sort_by(|a, b| {
            (a.0.total_cmp(&b.0))
                .then(a.1.total_cmp(&b.1))
                .then(a.2.cmp(&b.2))
        });
        let base = flow(&self.schedule);
        let mut best: Option<((f64, f64), RobotId, Schedule)> = None;
        for &(_, _, r, gain) in ranked.iter().take(EXACT) {
            let Ok(s) = self.prepared.insertion(&self.schedule, r, t) else {
                continue;
            };
            let key = (s.makespan, (flow(&s) - base) / gain);
            if best.as_ref().is_none_or(|(b, _, _)| better(key, *b)) {
                best = Some((key, r, s));
            }
        }
        let (_, r, s) = best?;
        self.prepared.assign(r, t).ok()?;
        self.alloc.assign(t, r);
        self.schedule = s;
        Some(r)
    }

    /// The allocation and its schedule under the order found, timed again
    /// by a forward pass and then `iterations` of tabu search (0: that
    /// order's times, which the insertions already had); None when some
    /// task is still unmet.
    pub(super) fn finish(self, iterations: usize) -> Option<(Allocation, Schedule)> {
        let p = self.scheduler.problem();
        let tasks = (0..p.tasks().len()).map(TaskId::from);
        if tasks
            .into_iter()
            .any(|t| task_mismatch(p, &self.alloc, t) > 0.0)
        {
            return None;
        }
        let schedule = self.prepared.improve(&self.schedule, iterations).ok()?;
        Some((self.alloc, schedule))
    }
}

/// Each task's position in `order`.
pub(super) fn positions(order: &[TaskId]) -> Vec<usize> {
    let mut pos = vec![0; order.len()];
    for (i, t) in order.iter().enumerate() {
        pos[t.index()] = i;
    }
    pos
}
