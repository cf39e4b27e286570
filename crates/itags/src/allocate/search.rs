//! Greedy best-first search over allocations (Algorithm 1), and its
//! sequential variant.

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashSet};
use std::time::Instant;

use rayon::prelude::*;
use serde::Serialize;

use super::heuristics::{apr_of, nsq, tetaq};
use super::{Progress, SearchOptions, SearchOutcome, SearchStats};
use crate::bytes::bytes_text;
use crate::motion::Motion;
use crate::problem::traits::{brought, total_required, trait_mismatch, trait_unmet, unmet};
use crate::problem::{Algorithm, Allocation, PlannerKind, Problem, RobotId, TaskId};
use crate::schedule::solution::{solution_file, unsolved_file};
use crate::schedule::{Schedule, Scheduler};
use crate::solution::Status;

struct Node {
    alloc: Allocation,
    /// The schedule (ITAGS only: ITAGS_S schedules only complete allocations).
    schedule: Option<Schedule>,
    mismatch: f64,
    key: f64,
    seq: u64,
}

impl PartialEq for Node {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Node {}
impl Ord for Node {
    /// Lowest key first, then the earliest generated: deterministic.
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .key
            .total_cmp(&self.key)
            .then_with(|| other.seq.cmp(&self.seq))
    }
}
impl PartialOrd for Node {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Node {
    /// Bytes this node holds while it waits in the open list.
    fn bytes(&self) -> u64 {
        let schedule = self.schedule.as_ref().map_or(0, |s| {
            s.order.capacity() * std::mem::size_of::<TaskId>()
                + (s.start.capacity() + s.end.capacity()) * std::mem::size_of::<f64>()
        });
        (std::mem::size_of::<Node>() + self.alloc.heap_bytes() + schedule) as u64
    }
}

/// Bytes an allocation holds in the seen set: the entry, its heap words, and
/// the table's control byte, over the table's 7/8 load factor.
fn seen_bytes(alloc: &Allocation) -> u64 {
    ((std::mem::size_of::<Allocation>() + alloc.heap_bytes() + 1) as u64 * 8).div_ceil(7)
}

/// The children worth generating: a robot on a task that still lacks a
/// trait the robot has.
fn children(problem: &Problem, alloc: &Allocation) -> Vec<(TaskId, RobotId)> {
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
            if !alloc.has(t, r) && lacking.iter().any(|&u| q.get(r.index(), u) > 0.0) {
                out.push((t, r));
            }
        }
    }
    out
}

/// Whether the robots that can reach each task could meet it at all; the
/// first task that no allocation can satisfy, in words.
fn reachability(problem: &Problem, motion: &Motion) -> Option<String> {
    let y = problem.desired_traits();
    for (t, task) in problem.tasks().iter().enumerate() {
        if task.is_milestone() {
            continue;
        }
        let able: Vec<RobotId> = (0..problem.robots().len())
            .filter(|&r| {
                let robot = &problem.robots()[r];
                motion
                    .length(robot.species, robot.at.point, task.from.point)
                    .is_ok()
                    && motion
                        .length(robot.species, task.from.point, task.to.point)
                        .is_ok()
            })
            .map(RobotId::from)
            .collect();
        for (u, name) in problem.traits().iter().enumerate() {
            // + 0.0: an empty f64 sum is -0, which prints as "-0".
            let have = brought(problem, able.iter().copied(), u) + 0.0;
            if unmet(y.get(t, u), have) > 0.0 {
                return Some(format!(
                    "task \"{}\" needs {name} {}, but the robots that can reach it have only {have}",
                    task.name,
                    y.get(t, u)
                ));
            }
        }
    }
    None
}

/// Runs `f`, adding the seconds it takes to `total`.
fn timed<T>(total: &mut f64, f: impl FnOnce() -> T) -> T {
    let t = Instant::now();
    let out = f();
    *total += t.elapsed().as_secs_f64();
    out
}

pub(super) fn run(
    problem: &Problem,
    motion: &Motion,
    options: &SearchOptions,
    clock: Instant,
    progress: impl FnMut(&Progress),
) -> SearchOutcome {
    let scheduler = Scheduler::new(problem, motion, options.tabu);
    let search = Search {
        problem,
        options,
        motion,
        stats: SearchStats {
            makespan_best: scheduler.best_makespan(),
            makespan_worst: scheduler.worst_makespan(),
            best_apr: 1.0,
            ..SearchStats::default()
        },
        scheduler,
        clock,
        total_required: total_required(problem),
        scheduling: 0.0,
        open: BinaryHeap::new(),
        seen: HashSet::new(),
        memory: 0,
        seq: 0,
        progress,
        last_report: Instant::now(),
    };
    search.run()
}

/// One search in progress: the open list, the seen set and the counters.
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
    seen: HashSet<Allocation>,
    /// Bytes the open list and the seen set hold (see `Node::bytes`).
    memory: u64,
    /// The number of the last node generated (ties break to the earliest).
    seq: u64,
    progress: F,
    last_report: Instant,
}

/// How an iteration of the search ended the run.
type Ending = (Status, Option<String>, Option<(Allocation, Schedule)>);

impl<F: FnMut(&Progress)> Search<'_, F> {
    fn run(mut self) -> SearchOutcome {
        let ending = self.search();
        self.finish(ending)
    }

    fn search(&mut self) -> Ending {
        let (problem, motion) = (self.problem, self.motion);
        if let Some(reason) = timed(&mut self.scheduling, || reachability(problem, motion)) {
            return (Status::Infeasible, Some(reason), None);
        }
        if let Err(e) = self.push_root() {
            return (Status::Infeasible, Some(e), None);
        }
        while let Some(node) = self.open.pop() {
            self.memory -= node.bytes();
            self.report_progress();
            if let Some(why) = self.limit_before_expanding() {
                return (Status::Limit, Some(why), None);
            }
            if node.mismatch <= 0.0 {
                match self.complete(node) {
                    Some(found) => return (Status::Solved, None, Some(found)),
                    None => continue,
                }
            }
            self.expand(node);
            if let Some(why) = self.limit_after_expanding() {
                return (Status::Limit, Some(why), None);
            }
        }
        let why =
            "every allocation that meets the traits was pruned: some move a robot needs is impossible";
        (Status::Infeasible, Some(why.to_string()), None)
    }

    /// The empty allocation (scheduled for ITAGS), into the open list.
    fn push_root(&mut self) -> Result<(), String> {
        let alloc = Allocation::for_problem(self.problem);
        let mut schedule = None;
        if !self.options.sequential {
            let scheduler = &self.scheduler;
            let s = timed(&mut self.scheduling, || scheduler.schedule(&alloc));
            schedule = Some(s.map_err(|e| e.to_string())?);
        }
        let mismatch = trait_mismatch(self.problem, &alloc);
        self.memory = seen_bytes(&alloc);
        self.seen.insert(alloc.clone());
        let root = Node {
            alloc,
            schedule,
            mismatch,
            key: 0.0,
            seq: self.seq,
        };
        self.memory += root.bytes();
        self.open.push(root);
        self.stats.best_apr = apr_of(mismatch, self.total_required);
        Ok(())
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
        });
    }

    /// The time and node limits, checked as each node is popped.
    fn limit_before_expanding(&self) -> Option<String> {
        if let Some(limit) = self.options.time_limit {
            if self.clock.elapsed() >= limit {
                return Some(format!(
                    "time limit of {:.3} s reached",
                    limit.as_secs_f64()
                ));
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
        if let Some(limit) = self.options.memory_limit.filter(|&n| self.memory > n) {
            return Some(format!(
                "memory limit of {} reached ({} open nodes, {} allocations seen)",
                bytes_text(limit),
                self.open.len(),
                self.seen.len()
            ));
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

    /// A node whose traits are met: a solution once it has a (final,
    /// improved) schedule; None (pruned) when it has none.
    fn complete(&mut self, node: Node) -> Option<(Allocation, Schedule)> {
        let (scheduler, iterations) = (&self.scheduler, self.options.tabu.iterations);
        let result = timed(&mut self.scheduling, || match &node.schedule {
            Some(s) => scheduler
                .prepare(&node.alloc)
                .and_then(|p| p.improve(s, iterations)),
            None => scheduler.schedule(&node.alloc),
        });
        self.stats.evaluated += u64::from(node.schedule.is_none());
        match result {
            Ok(s) => Some((node.alloc, s)),
            Err(_) => {
                self.stats.pruned_motion += 1;
                None
            }
        }
    }

    /// Generates the node's new children, schedules them (ITAGS) and puts
    /// the feasible ones in the open list.
    fn expand(&mut self, node: Node) {
        self.stats.expanded += 1;
        let mut allocs = Vec::new();
        let mut candidates = Vec::new();
        for (t, r) in children(self.problem, &node.alloc) {
            let child = node.alloc.with(t, r);
            if self.seen.contains(&child) {
                self.stats.duplicates += 1;
                continue;
            }
            self.memory += seen_bytes(&child);
            self.seen.insert(child.clone());
            allocs.push(child);
            candidates.push((t, r));
        }
        self.stats.generated += candidates.len() as u64;
        let results = self.schedule_children(&node, &candidates);
        for (result, alloc) in results.into_iter().zip(allocs) {
            self.push_child(alloc, result);
        }
        self.stats.open_peak = self.stats.open_peak.max(self.open.len() as u64);
        self.stats.memory_peak = self.stats.memory_peak.max(self.memory);
    }

    /// The schedule of each child (ITAGS), in parallel; the results come
    /// back in candidate order whatever the number of threads. All None for
    /// ITAGS_S, or when the parent cannot be prepared.
    fn schedule_children(
        &mut self,
        node: &Node,
        candidates: &[(TaskId, RobotId)],
    ) -> Vec<Option<Result<Schedule, ()>>> {
        let none = || vec![None; candidates.len()];
        let Some(parent) = &node.schedule else {
            return none();
        };
        let (scheduler, iterations) = (&self.scheduler, self.options.expand_iterations);
        timed(&mut self.scheduling, || {
            let Ok(prepared) = scheduler.prepare(&node.alloc) else {
                return none();
            };
            let parent = prepared
                .improve(parent, iterations)
                .unwrap_or_else(|_| parent.clone());
            candidates
                .par_iter()
                .map(|&(t, r)| Some(prepared.child(&parent, r, t, 0).map_err(|_| ())))
                .collect()
        })
    }

    /// A child into the open list, keyed by TETAQ (ITAGS) or APR (ITAGS_S);
    /// an ITAGS child without a schedule is pruned.
    fn push_child(&mut self, alloc: Allocation, result: Option<Result<Schedule, ()>>) {
        // Summed afresh (not updated) so that a met allocation is exactly 0.
        let mismatch = trait_mismatch(self.problem, &alloc);
        let a = apr_of(mismatch, self.total_required);
        let (schedule, key) = match (self.options.sequential, result) {
            (false, Some(Ok(s))) => {
                self.stats.evaluated += 1;
                let (best, worst) = (self.stats.makespan_best, self.stats.makespan_worst);
                let k = tetaq(self.options.alpha, a, nsq(s.makespan, best, worst));
                (Some(s), k)
            }
            (false, _) => {
                self.stats.evaluated += 1;
                self.stats.pruned_motion += 1;
                return;
            }
            // ITAGS_S: APR alone, no schedule until the traits are met.
            (true, _) => (None, a),
        };
        self.stats.best_apr = self.stats.best_apr.min(a);
        self.seq += 1;
        let child = Node {
            alloc,
            schedule,
            mismatch,
            key,
            seq: self.seq,
        };
        self.memory += child.bytes();
        self.open.push(child);
    }

    /// The outcome: stats completed, the solution file written.
    fn finish(mut self, (status, reason, found): Ending) -> SearchOutcome {
        let (problem, motion) = (self.problem, self.motion);
        let stats = &mut self.stats;
        stats.seconds = self.clock.elapsed().as_secs_f64();
        stats.scheduling_seconds = self.scheduling;
        stats.allocation_seconds = (stats.seconds - self.scheduling).max(0.0);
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
            algorithm: if o.sequential {
                Algorithm::Sequential
            } else {
                Algorithm::Itags
            },
            alpha: o.alpha,
            planner: o.planner,
            seed: o.seed,
            stats: &*stats,
        });
        SearchOutcome {
            status,
            reason,
            found,
            stats: self.stats,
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
    #[serde(flatten)]
    stats: &'s SearchStats,
}
