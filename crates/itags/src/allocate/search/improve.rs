//! `--improve` inside a search: the large neighbourhood search on each
//! better solution, and the search continued under the incumbent.

use std::time::{Duration, Instant};

use super::super::children::timed;
use super::super::lns::{LnsParams, lns};
use super::super::{FoundBy, ImproveStats, Progress};
use super::{Next, Search};
use crate::problem::Allocation;
use crate::problem::ranges;
use crate::schedule::Schedule;
use crate::stop::Deadline;

/// Expansions of the continued search between two epochs of the large
/// neighbourhood search: after one stalls, the search gets these, then the
/// LNS starts again from the best with fresh random streams.
const EPOCH_EXPANSIONS: u64 = 256;

impl<F: FnMut(&Progress)> Search<'_, F> {
    /// The first solution, improved for `options.improve` within the time
    /// limit (unchanged without it): by the large neighbourhood search,
    /// then by the search itself, going on with every node pruned whose
    /// lower bound cannot beat the incumbent, each better solution it finds
    /// improved by the LNS in turn, and a new epoch of the LNS every
    /// [`EPOCH_EXPANSIONS`] expansions. Stopped by a limit, the answer is
    /// the best found by then, and `stopped_by` names the limit.
    pub(super) fn improve(&mut self, first: (Allocation, Schedule)) -> (Allocation, Schedule) {
        let Some(budget) = self.options.improve else {
            return first;
        };
        // At most the longest solver time there is, so that it stays an
        // instant (a library caller may pass Duration::MAX).
        let budget = budget.min(Duration::from_secs_f64(ranges::SECONDS));
        let end = Instant::now() + budget;
        let by_limit = self.deadline.at().is_some_and(|l| l <= end);
        let deadline = self.deadline.until(end);
        // Expansions stop at the budget too.
        self.deadline = deadline.clone();
        let mut report = ImproveStats {
            first_makespan: first.1.makespan,
            ..ImproveStats::default()
        };
        let mut best = self.local(first, &deadline, &mut report);
        let mut since_epoch = 0;
        let stop = loop {
            self.incumbent = Some(best.1.makespan);
            if let Some(n) = self.options.improve_iterations {
                if report.lns_iterations >= n {
                    break Some(format!("iteration limit of {n} LNS iterations reached"));
                }
            }
            if deadline.passed() {
                let limit = by_limit || deadline.cancelled();
                break limit.then(|| self.limit_before_expanding()).flatten();
            }
            let (alloc, schedule, hash, mismatch) = match self.next() {
                Next::Empty => {
                    report.improve_converged = true;
                    break None;
                }
                Next::Limit(why) => break Some(why),
                Next::Skip => continue,
                Next::Node(alloc, schedule, hash, mismatch) => (alloc, schedule, hash, mismatch),
            };
            let scheduler = &self.scheduler;
            let bound = timed(&mut self.scheduling, || {
                scheduler
                    .prepare(&alloc)
                    .map(|p| p.lower_bound_against(best.1.makespan * (1.0 - 1e-9)))
            });
            match bound {
                Err(_) => {
                    self.stats.pruned_motion += 1;
                    continue;
                }
                Ok(b) if b >= best.1.makespan * (1.0 - 1e-9) => {
                    self.stats.pruned_bound += 1;
                    continue;
                }
                Ok(_) => {}
            }
            if mismatch <= 0.0 {
                let found = self.complete(alloc, schedule);
                if let Some(found) = found.filter(|f| f.1.makespan < best.1.makespan * (1.0 - 1e-9))
                {
                    report.improvements += 1;
                    report.last_improvement_seconds = Some(self.clock.elapsed().as_secs_f64());
                    self.stats.found_by = Some(FoundBy::Tetaq);
                    best = self.local(found, &deadline, &mut report);
                    since_epoch = 0;
                }
                continue;
            }
            if let Err(why) = self.grow(alloc, schedule, hash) {
                break why;
            }
            since_epoch += 1;
            if since_epoch >= EPOCH_EXPANSIONS {
                best = self.local(best, &deadline, &mut report);
                since_epoch = 0;
            }
        };
        self.stats.stopped_by = stop;
        self.stats.improvement = Some(report);
        best
    }

    /// `found` improved by the large neighbourhood search until `deadline`
    /// (or its iteration limit); what it did goes into `report`.
    pub(super) fn local(
        &mut self,
        found: (Allocation, Schedule),
        deadline: &Deadline,
        report: &mut ImproveStats,
    ) -> (Allocation, Schedule) {
        let (clock, iterations) = (self.clock, self.options.tabu.iterations);
        let seed = self.options.seed;
        let (progress, mut last_report) = (&mut self.progress, self.last_report);
        let stats = &self.stats;
        let scheduler = &self.scheduler;
        let open = self.open.len() as u64;
        let mut tell = |m: f64| {
            if last_report.elapsed().as_secs_f64() >= 0.25 {
                last_report = Instant::now();
                progress(&Progress {
                    seconds: clock.elapsed().as_secs_f64(),
                    expanded: stats.expanded,
                    generated: stats.generated,
                    open,
                    best_apr: 0.0,
                    incumbent: Some(m),
                });
            }
        };
        tell(found.1.makespan);
        // Each epoch its own streams, a function of the seed alone.
        let epoch = report.lns_epochs;
        report.lns_epochs += 1;
        let params = LnsParams {
            seed: seed ^ epoch.wrapping_mul(0xD1B5_4A32_D192_ED03),
            tabu: iterations,
            iterations: (self.options.improve_iterations)
                .map(|n| n.saturating_sub(report.lns_iterations)),
        };
        let out = timed(&mut self.scheduling, || {
            lns(scheduler, params, found, clock, deadline, tell)
        });
        self.last_report = last_report;
        report.improvements += out.improvements;
        report.lns_iterations += out.iterations;
        report.lns_accepted += out.accepted;
        report.improve_evaluated += out.evaluated;
        report.lns_stalls += u64::from(out.stalled);
        if out.improvements > 0 {
            self.stats.found_by = Some(FoundBy::Improve);
        }
        if out.last.is_some() {
            report.last_improvement_seconds = out.last;
        }
        (out.alloc, out.schedule)
    }
}
