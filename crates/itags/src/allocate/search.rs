//! Greedy best-first search over allocations (Algorithm 1), and its
//! sequential variant.

use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::time::{Duration, Instant};

use serde::Serialize;

use super::children::{children, schedule_children, timed, Expansion, Makespan};
use super::heuristics::{apr_of, nsq, tetaq};
use super::lns::{lns, LnsParams};
use super::nodes::{member_hash, Expanded, Node, Origin, Seen, NODE_BYTES, SEEN_BYTES};
use super::reach::reachability;
use super::{
    time_limit_reached, Evaluate, ImproveStats, Progress, SearchOptions, SearchOutcome, SearchStats,
};
use crate::bytes::{bytes_text, resident_bytes};
use crate::motion::Motion;
use crate::problem::ranges;
use crate::problem::traits::{task_mismatch, task_mismatch_with, total_required, trait_mismatch};
use crate::problem::{Algorithm, Allocation, PlannerKind, Problem, RobotId, TaskId};
use crate::schedule::solution::{solution_file, unsolved_file};
use crate::schedule::{lower_bound, Schedule, Scheduler};
use crate::solution::Status;
use crate::stop::{Deadline, CANCELLED};

pub(super) fn run(
    problem: &Problem,
    motion: &Motion,
    options: &SearchOptions,
    clock: Instant,
    progress: impl FnMut(&Progress),
) -> SearchOutcome {
    let deadline = Deadline::after(clock, options.time_limit, options.cancel.as_ref());
    let scheduler = Scheduler::new(problem, motion, options.tabu).until(deadline.clone());
    let search = Search {
        problem,
        options,
        motion,
        stats: SearchStats {
            makespan_best: scheduler.best_makespan(),
            lower_bound: lower_bound(problem),
            makespan_worst: scheduler.worst_makespan(),
            best_apr: 1.0,
            ..SearchStats::default()
        },
        scheduler,
        clock,
        total_required: total_required(problem),
        scheduling: 0.0,
        open: BinaryHeap::new(),
        seen: Seen::default(),
        expanded: Vec::new(),
        root_schedule: None,
        memory: 0,
        seq: 0,
        last_generated: 0,
        progress,
        last_report: Instant::now(),
        deadline,
        incumbent: None,
    };
    search.run()
}

/// One search in progress: the open list, the seen set, the nodes expanded
/// and the counters.
struct Search<'a, F> {
    problem: &'a Problem,
    options: &'a SearchOptions,
    motion: &'a Motion,
    scheduler: Scheduler<'a>,
    clock: Instant,
    /// ||Y*||_1,1, the denominator of APR.
    total_required: f64,
    stats: SearchStats,
    /// Seconds spent scheduling so far.
    scheduling: f64,
    open: BinaryHeap<Node>,
    seen: Seen,
    expanded: Vec<Expanded>,
    /// The root's schedule (ITAGS), from which its children are rebuilt.
    root_schedule: Option<Schedule>,
    /// Bytes the open list, the seen set and the expanded nodes hold.
    memory: u64,
    /// The number of the last node generated (ties break to the earliest).
    seq: u64,
    /// Children the last expansion generated.
    last_generated: usize,
    progress: F,
    last_report: Instant,
    /// When expansions stop scheduling children: the time limit, or the
    /// end of an improvement budget; and the cancel flag.
    deadline: Deadline,
    /// The best makespan found so far, while improving.
    incumbent: Option<f64>,
}

/// What the next node of the open list turned out to be.
enum Next {
    /// The open list is empty.
    Empty,
    /// A limit came first.
    Limit(String),
    /// Pruned or requeued: go on with the next.
    Skip,
    /// A node to test and expand, with its allocation, schedule and hash.
    Node(Node, Allocation, Option<Schedule>, u64),
}

/// How an iteration of the search ended the run.
pub(super) type Ending = (Status, Option<String>, Option<(Allocation, Schedule)>);

impl<F: FnMut(&Progress)> Search<'_, F> {
    fn run(mut self) -> SearchOutcome {
        let ending = self.search();
        self.finish(ending)
    }

    fn search(&mut self) -> Ending {
        let (problem, motion) = (self.problem, self.motion);
        let detours = self.options.planner == PlannerKind::Straight;
        if self.deadline.cancelled() {
            return (Status::Limit, Some(CANCELLED.to_string()), None);
        }
        if let Some(reason) = timed(&mut self.scheduling, || {
            reachability(problem, motion, detours)
        }) {
            return (Status::Infeasible, Some(reason), None);
        }
        if let Err(e) = self.push_root() {
            return (Status::Infeasible, Some(e), None);
        }
        loop {
            let (node, alloc, schedule, hash) = match self.next() {
                Next::Empty => break,
                Next::Limit(why) => return (Status::Limit, Some(why), None),
                Next::Skip => continue,
                Next::Node(node, alloc, schedule, hash) => (node, alloc, schedule, hash),
            };
            if node.mismatch <= 0.0 {
                match self.complete(alloc, schedule) {
                    Some(found) => {
                        // Past the limit, its tabu search was cut short.
                        if self.deadline.cancelled() {
                            self.stats.stopped_by = Some(CANCELLED.to_string());
                        } else if let Some(l) = self.options.time_limit {
                            if self.clock.elapsed() >= l {
                                self.stats.stopped_by = Some(time_limit_reached(l));
                            }
                        }
                        return (Status::Solved, None, Some(self.improve(found)));
                    }
                    None => continue,
                }
            }
            if let Err(why) = self.grow(alloc, schedule, hash) {
                return (Status::Limit, why, None);
            }
        }
        let why =
            "every allocation that meets the traits was pruned: some move a robot needs is impossible";
        (Status::Infeasible, Some(why.to_string()), None)
    }

    /// The empty allocation (scheduled for ITAGS), into the open list.
    fn push_root(&mut self) -> Result<(), String> {
        let alloc = Allocation::for_problem(self.problem);
        if !self.options.sequential {
            let scheduler = &self.scheduler;
            let s = timed(&mut self.scheduling, || scheduler.schedule(&alloc));
            self.root_schedule = Some(s.map_err(|e| e.to_string())?);
        }
        let mismatch = trait_mismatch(self.problem, &alloc);
        self.seen.insert(0, Origin::ROOT, |_| false);
        self.memory = SEEN_BYTES + NODE_BYTES;
        self.open.push(Node {
            key: 0.0,
            seq: self.seq,
            mismatch,
            origin: Origin::ROOT,
            estimated: false,
        });
        self.stats.best_apr = apr_of(mismatch, self.total_required);
        Ok(())
    }

    /// A popped node's allocation, schedule (ITAGS: scheduled again from its
    /// parent's, exactly as when it was generated) and hash; None if that
    /// schedule cannot be made (it could when the node was generated, so
    /// this does not happen).
    fn rebuild(&mut self, node: &Node) -> Option<(Allocation, Option<Schedule>, u64)> {
        let alloc = node.origin.allocation(&self.expanded, self.problem);
        let Some(parent) = self.expanded.get(node.origin.parent as usize) else {
            return Some((alloc, self.root_schedule.clone(), 0));
        };
        let (task, robot) = node.origin.member();
        let hash = parent.hash ^ member_hash(task, robot);
        let Some(from) = &parent.schedule else {
            return Some((alloc, None, hash));
        };
        let scheduler = &self.scheduler;
        let schedule = timed(&mut self.scheduling, || {
            scheduler
                .prepare(&parent.alloc)
                .and_then(|p| p.child(from, robot, task, 0))
        });
        Some((alloc, Some(schedule.ok()?), hash))
    }

    /// The next node of the open list, rebuilt, unless a limit comes first
    /// or it is pruned (no schedule) or requeued (its real key no longer
    /// comes first).
    fn next(&mut self) -> Next {
        let Some(node) = self.open.pop() else {
            return Next::Empty;
        };
        self.memory -= NODE_BYTES;
        self.report_progress();
        if let Some(why) = self.limit_before_expanding() {
            return Next::Limit(why);
        }
        self.stats.evaluated += u64::from(node.estimated);
        let Some((alloc, schedule, hash)) = self.rebuild(&node) else {
            self.stats.pruned_motion += 1;
            return Next::Skip;
        };
        if node.estimated && self.requeue(&node, schedule.as_ref()) {
            return Next::Skip;
        }
        Next::Node(node, alloc, schedule, hash)
    }

    /// Expands a node, then checks the limits: Err with the limit that
    /// ended the run (None: the expansion was cut short at `deadline`
    /// before any limit, by an improvement budget).
    fn grow(
        &mut self,
        alloc: Allocation,
        schedule: Option<Schedule>,
        hash: u64,
    ) -> Result<(), Option<String>> {
        if !self.expand(alloc, schedule, hash) {
            return Err(self.limit_before_expanding());
        }
        match self.limit_after_expanding() {
            Some(why) => Err(Some(why)),
            None => Ok(()),
        }
    }

    /// A node popped on its estimate, now scheduled: back into the open list
    /// on its real key if that no longer comes first (the estimate is an
    /// upper bound, so this only happens by rounding). True if requeued.
    fn requeue(&mut self, node: &Node, schedule: Option<&Schedule>) -> bool {
        let Some(makespan) = schedule.map(|s| s.makespan) else {
            return false;
        };
        let key = self.key(node.mismatch, makespan);
        let first = Node {
            key,
            estimated: false,
            ..*node
        };
        if self
            .open
            .peek()
            .is_none_or(|top| first.cmp(top) != Ordering::Less)
        {
            return false;
        }
        self.memory += NODE_BYTES;
        self.open.push(first);
        true
    }

    /// TETAQ of an allocation of this trait mismatch and makespan.
    fn key(&self, mismatch: f64, makespan: f64) -> f64 {
        let a = apr_of(mismatch, self.total_required);
        let (best, worst) = (self.stats.makespan_best, self.stats.makespan_worst);
        tetaq(self.options.alpha, a, nsq(makespan, best, worst))
    }

    fn report_progress(&mut self) {
        if self.last_report.elapsed().as_secs_f64() < 0.25 {
            return;
        }
        self.last_report = Instant::now();
        (self.progress)(&Progress {
            seconds: self.clock.elapsed().as_secs_f64(),
            expanded: self.stats.expanded,
            generated: self.stats.generated,
            open: self.open.len() as u64,
            best_apr: self.stats.best_apr,
            incumbent: self.incumbent,
        });
    }

    /// The first solution, improved for `options.improve` within the time
    /// limit (unchanged without it): by the local search, then by the
    /// search itself, going on with every node pruned whose lower bound
    /// cannot beat the incumbent, each better solution it finds improved
    /// locally in turn. Stopped by a limit, the answer is the best found by
    /// then, and `stopped_by` names the limit.
    fn improve(&mut self, first: (Allocation, Schedule)) -> (Allocation, Schedule) {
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
            let (node, alloc, schedule, hash) = match self.next() {
                Next::Empty => {
                    report.improve_converged = true;
                    break None;
                }
                Next::Limit(why) => break Some(why),
                Next::Skip => continue,
                Next::Node(node, alloc, schedule, hash) => (node, alloc, schedule, hash),
            };
            let scheduler = &self.scheduler;
            let bound = timed(&mut self.scheduling, || {
                scheduler.prepare(&alloc).map(|p| p.lower_bound())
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
            if node.mismatch <= 0.0 {
                let found = self.complete(alloc, schedule);
                if let Some(found) = found.filter(|f| f.1.makespan < best.1.makespan * (1.0 - 1e-9))
                {
                    report.improvements += 1;
                    report.last_improvement_seconds = Some(self.clock.elapsed().as_secs_f64());
                    best = self.local(found, &deadline, &mut report);
                }
                continue;
            }
            if let Err(why) = self.grow(alloc, schedule, hash) {
                break why;
            }
        };
        self.stats.stopped_by = stop;
        self.stats.improvement = Some(report);
        best
    }

    /// `found` improved by the large neighbourhood search until `deadline`
    /// (or its iteration limit); what it did goes into `report`.
    fn local(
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
        let params = LnsParams {
            seed,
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
        if out.last.is_some() {
            report.last_improvement_seconds = out.last;
        }
        (out.alloc, out.schedule)
    }

    /// The cancel flag, the time and node limits, checked as each node is
    /// popped.
    fn limit_before_expanding(&self) -> Option<String> {
        if self.deadline.cancelled() {
            return Some(CANCELLED.to_string());
        }
        if let Some(limit) = self.options.time_limit {
            if self.clock.elapsed() >= limit {
                return Some(time_limit_reached(limit));
            }
        }
        if self
            .options
            .node_limit
            .is_some_and(|n| self.stats.expanded >= n)
        {
            let n = self.stats.expanded;
            return Some(format!("node limit of {n} expansions reached"));
        }
        None
    }

    /// The memory and open-list limits, checked after each expansion.
    fn limit_after_expanding(&self) -> Option<String> {
        let (open, seen) = (self.open.len(), self.seen.len());
        if let Some(limit) = self.options.memory_limit.filter(|&n| self.memory > n) {
            return Some(format!(
                "memory limit of {} reached: the search holds {} ({open} open nodes, {seen} allocations seen)",
                bytes_text(limit),
                bytes_text(self.memory),
            ));
        }
        if let Some(limit) = self.options.resident_limit {
            // What the next expansion may add at once when the open list or
            // the seen table grows (both double), so the process does not
            // overshoot the limit in between two checks.
            let ahead = self.growth_ahead(self.last_generated);
            if let Some(r) = resident_bytes().filter(|&r| r.saturating_add(ahead) > limit) {
                let growth = if r > limit {
                    String::new()
                } else {
                    format!(
                        ", and growing its tables would take {} more",
                        bytes_text(ahead)
                    )
                };
                return Some(format!(
                    "memory limit of {} reached: the process holds {}{growth} ({open} open nodes, {seen} allocations seen)",
                    bytes_text(limit),
                    bytes_text(r),
                ));
            }
        }
        if self
            .options
            .open_limit
            .is_some_and(|n| self.open.len() as u64 > n)
        {
            let n = self.open.len();
            return Some(format!("open list limit of {n} nodes reached"));
        }
        None
    }

    /// Bytes the open list's and the seen table's next growth would
    /// allocate if `next` more nodes came (a growing table or heap briefly
    /// holds its old and new storage both).
    fn growth_ahead(&self, next: usize) -> u64 {
        let mut extra = 0;
        if self.open.len() + next > self.open.capacity() {
            extra += 2 * self.open.capacity().max(next) as u64 * NODE_BYTES;
        }
        let table = &self.seen.first;
        if table.len() + next > table.capacity() {
            extra += 2 * table.capacity().max(next) as u64 * SEEN_BYTES;
        }
        extra
    }

    /// An allocation whose traits are met: a solution once it has a (final,
    /// improved) schedule; None (pruned) when it has none.
    fn complete(
        &mut self,
        alloc: Allocation,
        schedule: Option<Schedule>,
    ) -> Option<(Allocation, Schedule)> {
        let (scheduler, iterations) = (&self.scheduler, self.options.tabu.iterations);
        let result = timed(&mut self.scheduling, || match &schedule {
            Some(s) => scheduler
                .prepare(&alloc)
                .and_then(|p| p.improve(s, iterations)),
            None => scheduler.schedule(&alloc),
        });
        self.stats.evaluated += u64::from(schedule.is_none());
        match result {
            Ok(s) => Some((alloc, s)),
            Err(_) => {
                self.stats.pruned_motion += 1;
                None
            }
        }
    }

    /// Generates the node's new children, schedules them (ITAGS) and puts
    /// the feasible ones in the open list.
    /// False when the time limit came before its children were scheduled
    /// (the run then ends at the limit).
    fn expand(&mut self, alloc: Allocation, schedule: Option<Schedule>, hash: u64) -> bool {
        self.stats.expanded += 1;
        let index = self.expanded.len() as u32;
        // In the arena first, so that its children's origins resolve; the
        // schedule its children start from is set once it is improved.
        self.expanded.push(Expanded {
            alloc,
            schedule: None,
            hash,
        });
        let (expanded, problem) = (&self.expanded, self.problem);
        let alloc = &expanded[index as usize].alloc;
        let mut candidates = Vec::new();
        for (t, r) in children(problem, alloc) {
            let origin = Origin {
                parent: index,
                task: t.0,
                robot: r.0,
            };
            let same = |o: Origin| o.allocation(expanded, problem) == alloc.with(t, r);
            if !self.seen.insert(hash ^ member_hash(t, r), origin, same) {
                self.stats.duplicates += 1;
                continue;
            }
            self.memory += SEEN_BYTES;
            candidates.push((t, r));
        }
        self.stats.generated += candidates.len() as u64;
        self.last_generated = candidates.len();
        let alloc = &self.expanded[index as usize].alloc;
        let rows: Vec<f64> = (0..problem.tasks().len())
            .map(|t| task_mismatch(problem, alloc, TaskId::from(t)))
            .collect();
        // Summed afresh over the rows (not updated) so that a met allocation
        // is exactly 0; only row t differs from the parent's.
        let mismatches: Vec<f64> = candidates
            .iter()
            .map(|&(t, r)| {
                let row = task_mismatch_with(problem, alloc, t, r);
                let rows = rows.iter().enumerate();
                rows.map(|(i, &v)| if i == t.index() { row } else { v })
                    .sum()
            })
            .collect();
        let key = |i: usize, makespan: f64| self.key(mismatches[i], makespan);
        let mut scheduling = 0.0;
        let deadline = self.deadline.clone();
        let scheduled = schedule_children(
            &Expansion {
                scheduler: &self.scheduler,
                iterations: self.options.expand_iterations,
                evaluate: self.options.evaluate,
                alloc,
                schedule: schedule.as_ref(),
                candidates: &candidates,
                deadline,
            },
            &mut scheduling,
            key,
        );
        self.scheduling += scheduling;
        let Some((improved, makespans)) = scheduled else {
            return false;
        };
        for ((&(t, r), makespan), mismatch) in candidates.iter().zip(makespans).zip(mismatches) {
            self.push_child(index, t, r, mismatch, makespan);
        }
        let entry = &mut self.expanded[index as usize];
        entry.schedule = improved;
        self.memory += entry.bytes();
        self.stats.open_peak = self.stats.open_peak.max(self.open.len() as u64);
        self.stats.memory_peak = self.stats.memory_peak.max(self.memory);
        true
    }

    /// A child into the open list, keyed by TETAQ (ITAGS) or APR (ITAGS_S);
    /// an ITAGS child without a schedule is pruned.
    fn push_child(
        &mut self,
        parent: u32,
        t: TaskId,
        r: RobotId,
        mismatch: f64,
        makespan: Makespan,
    ) {
        let a = apr_of(mismatch, self.total_required);
        let (key, estimated) = match (self.options.sequential, makespan) {
            (false, Makespan::Scheduled(Some(m))) => {
                self.stats.evaluated += 1;
                (self.key(mismatch, m), false)
            }
            (false, Makespan::Scheduled(None)) => {
                self.stats.evaluated += 1;
                self.stats.pruned_motion += 1;
                return;
            }
            (false, Makespan::Estimated(m)) => {
                self.stats.estimated += 1;
                (self.key(mismatch, m), true)
            }
            // ITAGS_S: APR alone, no schedule until the traits are met.
            (true, _) => (a, false),
        };
        self.stats.best_apr = self.stats.best_apr.min(a);
        self.seq += 1;
        self.memory += NODE_BYTES;
        self.open.push(Node {
            key,
            seq: self.seq,
            mismatch,
            origin: Origin {
                parent,
                task: t.0,
                robot: r.0,
            },
            estimated,
        });
    }

    /// The outcome: stats completed, the solution file written.
    fn finish(mut self, ending: Ending) -> SearchOutcome {
        self.stats.scheduling_seconds = self.scheduling;
        let algorithm = if self.options.sequential {
            Algorithm::Sequential
        } else {
            Algorithm::Itags
        };
        let run = Run {
            problem: self.problem,
            motion: self.motion,
            options: self.options,
            algorithm,
            clock: self.clock,
        };
        run.outcome(self.stats, ending)
    }
}

/// What an outcome is written for: the run's problem, motion layer,
/// options and algorithm, and when it began.
pub(super) struct Run<'a> {
    pub(super) problem: &'a Problem,
    pub(super) motion: &'a Motion,
    pub(super) options: &'a SearchOptions,
    pub(super) algorithm: Algorithm,
    pub(super) clock: Instant,
}

impl Run<'_> {
    /// The outcome: `stats` completed (times, motion counters; its
    /// `scheduling_seconds` already set), the solution file written.
    pub(super) fn outcome(&self, mut stats: SearchStats, ending: Ending) -> SearchOutcome {
        let (status, reason, found) = ending;
        let (problem, motion) = (self.problem, self.motion);
        stats.seconds = self.clock.elapsed().as_secs_f64();
        stats.allocation_seconds = (stats.seconds - stats.scheduling_seconds).max(0.0);
        let m = motion.stats();
        stats.motion_seconds = m.planning_seconds;
        stats.motion_queries = m.queries;
        stats.motion_cache_hits = m.hits;
        if status == Status::Solved {
            stats.tasks_allocated = problem.tasks().len() as u64;
            stats.tasks_completed = stats.tasks_allocated;
        }
        let mut file = match (&found, status) {
            (Some((a, s)), Status::Solved) => match solution_file(problem, motion, a, s) {
                Ok(f) => f,
                Err(e) => unsolved_file(problem, Status::Infeasible, e.to_string()),
            },
            _ => unsolved_file(problem, status, reason.clone().unwrap_or_default()),
        };
        let o = self.options;
        file.set_stats(&StatsDoc {
            algorithm: self.algorithm,
            alpha: o.alpha,
            planner: o.planner,
            seed: o.seed,
            evaluate: o.evaluate,
            stats: &stats,
        });
        SearchOutcome {
            status,
            reason,
            found,
            stats,
            solution: file,
        }
    }
}

/// A solution file's `stats`: the options, then the measurements.
#[derive(Serialize)]
struct StatsDoc<'s> {
    algorithm: Algorithm,
    alpha: f64,
    planner: PlannerKind,
    seed: u64,
    evaluate: Evaluate,
    #[serde(flatten)]
    stats: &'s SearchStats,
}
