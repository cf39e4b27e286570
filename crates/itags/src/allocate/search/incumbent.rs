//! The incumbents of a search: the best complete child generated, the
//! greedy dive, and what a limit or the goal does with them.

use std::time::Instant;

use super::super::children::timed;
use super::super::{FoundBy, Progress, SearchOptions};
use super::{Ending, Search, run};
use crate::problem::traits::unmet;
use crate::problem::{Allocation, Problem, RobotId, TaskId};
use crate::schedule::Schedule;
use crate::solution::Status;

/// Expansions past twice the least number of members a solution has after
/// which the TETAQ search, still without an answer, starts the greedy dive.
pub(super) const GREEDY_AFTER: u64 = 100;

/// Expansions the greedy dive may take (it needs about one per member).
const GREEDY_NODES: u64 = 20_000;

/// The best allocation that meets every task found so far, and by what.
pub(super) struct Incumbent {
    pub(super) alloc: Allocation,
    pub(super) schedule: Schedule,
    pub(super) by: FoundBy,
}

/// A lower bound on the members of any allocation that meets every task:
/// per task, the most over its traits of the fewest robots that bring it,
/// the strongest first.
pub(super) fn least_members(problem: &Problem) -> u64 {
    let (y, q) = (problem.desired_traits(), problem.robot_traits());
    let mut total = 0;
    for t in 0..problem.tasks().len() {
        let mut most = 0;
        for u in (0..problem.traits().len()).filter(|&u| y.get(t, u) > 0.0) {
            let mut have: Vec<f64> = (0..problem.robots().len()).map(|r| q.get(r, u)).collect();
            have.sort_by(|a, b| b.total_cmp(a));
            let mut sum = 0.0;
            let fewest = have
                .iter()
                .take_while(|&&v| {
                    let short = unmet(y.get(t, u), sum) > 0.0;
                    sum += v;
                    short
                })
                .count();
            most = most.max(fewest as u64);
        }
        total += most;
    }
    total
}

impl<F: FnMut(&Progress)> Search<'_, F> {
    /// A limit ended the search (None: an improvement budget, which
    /// cannot happen here): the best allocation that meets every task
    /// found by then is the answer, else there is none.
    pub(super) fn at_limit(&mut self, why: Option<String>) -> Ending {
        match self.best.take() {
            Some(best) => {
                self.stats.stopped_by = why;
                self.stats.found_by = Some(best.by);
                (Status::Solved, None, Some((best.alloc, best.schedule)))
            }
            None => (Status::Limit, why, None),
        }
    }

    /// `found`, or the incumbent if that is better; `stats.found_by` says
    /// which.
    pub(super) fn best_of(
        &mut self,
        found: (Allocation, Schedule),
        by: FoundBy,
    ) -> (Allocation, Schedule) {
        match self.best.take() {
            Some(best) if best.schedule.makespan < found.1.makespan => {
                self.stats.found_by = Some(best.by);
                (best.alloc, best.schedule)
            }
            _ => {
                self.stats.found_by = Some(by);
                found
            }
        }
    }

    /// Whether an incumbent exists that no allocation adding robots to
    /// `alloc` can beat (its lower bound is no less); counted as pruned.
    pub(super) fn beaten(&mut self, alloc: &Allocation) -> bool {
        let Some(best) = self.best.as_ref().map(|b| b.schedule.makespan) else {
            return false;
        };
        let scheduler = &self.scheduler;
        let bound = timed(&mut self.scheduling, || {
            scheduler
                .prepare(alloc)
                .map(|p| p.lower_bound_against(best * (1.0 - 1e-9)))
        });
        let beaten = bound.is_ok_and(|b| b >= best * (1.0 - 1e-9));
        self.stats.pruned_bound += u64::from(beaten);
        beaten
    }

    /// Whether a tenth of the time limit has gone by with no allocation
    /// that meets every task in hand.
    pub(super) fn long_without_answer(&self) -> bool {
        !self.greedy_tried
            && self.best.is_none()
            && self
                .options
                .time_limit
                .is_some_and(|l| self.clock.elapsed() >= l / 10)
    }

    /// The greedy dive, once, when the TETAQ search has gone long without
    /// an answer: a search at alpha 0 (APR first, ties by makespan) that
    /// goes straight down to an allocation meeting every task. Its answer
    /// becomes the incumbent, which then prunes the search.
    pub(super) fn greedy(&mut self) {
        let o = self.options;
        if self.greedy_tried || !o.dive || o.sequential || o.alpha == 0.0 {
            return;
        }
        self.greedy_tried = true;
        let elapsed = self.clock.elapsed();
        let left = self
            .options
            .node_limit
            .map(|n| n.saturating_sub(self.stats.expanded));
        let options = SearchOptions {
            alpha: 0.0,
            improve: None,
            time_limit: self.options.time_limit.map(|l| l.saturating_sub(elapsed)),
            node_limit: Some(left.map_or(GREEDY_NODES, |n| n.min(GREEDY_NODES))),
            ..self.options.clone()
        };
        let started = Instant::now();
        // A function pointer, not a closure: one instance of `run` for the
        // dive whatever the caller's progress type.
        let quiet: fn(&Progress) = |_| {};
        let outcome = run(self.problem, self.motion, &options, started, quiet);
        // Its work counts as the search's, against the node limit too.
        let dive = &outcome.stats;
        self.scheduling += dive.scheduling_seconds;
        self.stats.expanded += dive.expanded;
        self.stats.generated += dive.generated;
        self.stats.evaluated += dive.evaluated;
        self.stats.estimated += dive.estimated;
        self.stats.duplicates += dive.duplicates;
        self.stats.pruned_motion += dive.pruned_motion;
        if let Some((alloc, schedule)) = outcome.found {
            self.offer(alloc, schedule, FoundBy::Greedy);
        }
    }

    /// A scheduled allocation that meets every task: the incumbent if it
    /// beats the one in hand.
    pub(super) fn offer(&mut self, alloc: Allocation, schedule: Schedule, by: FoundBy) {
        if self
            .best
            .as_ref()
            .is_some_and(|b| b.schedule.makespan <= schedule.makespan)
        {
            return;
        }
        self.incumbent = Some(schedule.makespan);
        self.best = Some(Incumbent {
            alloc,
            schedule,
            by,
        });
    }

    /// The child of expanded node `parent` (whose schedule is `from`) with
    /// `robot` on `task`, which meets every task: scheduled as it is when
    /// popped, offered as the incumbent.
    pub(super) fn offer_child(
        &mut self,
        parent: u32,
        from: &Schedule,
        task: TaskId,
        robot: RobotId,
    ) {
        let alloc = &self.expanded[parent as usize].alloc;
        let scheduler = &self.scheduler;
        let child = timed(&mut self.scheduling, || {
            scheduler
                .prepare(alloc)
                .and_then(|p| p.child(from, robot, task, 0))
        });
        if let Ok(schedule) = child {
            let alloc = alloc.with(task, robot);
            self.offer(alloc, schedule, FoundBy::Tetaq);
        }
    }
}
