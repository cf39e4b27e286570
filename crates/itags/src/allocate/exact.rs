//! `--algorithm exact`: a proven optimum for small problems, by branch and
//! bound over task orders and coalitions together.
//!
//! A schedule is a task order with a coalition for each task, timed by the
//! forward pass every other algorithm uses (see the scheduling layer). The
//! branch and bound appends one ready task with one coalition at a time and
//! times it at once, so each node is a schedule prefix; it starts from the
//! incumbent of ITAGS (its first solution) and prunes a prefix
//! when a lower bound on every completion cannot beat the incumbent.
//!
//! What keeps it small, each sound when a robot's travel times obey the
//! triangle inequality (true of shortest paths: the visibility planner,
//! and straight lines on an open map; lazy PRM's roadmap paths need not,
//! nor straight lines among obstacles, so with them the answer is not
//! claimed optimal):
//! - only minimal coalitions (no member can leave with the task still met):
//!   under a fixed order, one more member only adds constraints;
//! - of two tasks appended one after the other that share no robot,
//!   precedence or mutex, only the lower-numbered first: swapping them
//!   gives the same schedule;
//! - the bound: each task not yet appended ends no earlier than its
//!   predecessors allow and its fastest coalition can arrive from where its
//!   robots are now (a robot that does other tasks first arrives later).

use std::time::Instant;

use super::search::{self, Run};
use super::{
    ExactStats, FoundBy, Progress, SearchOptions, SearchOutcome, SearchStats, time_limit_reached,
};
use crate::motion::Motion;
use crate::problem::traits::unmet;
use crate::problem::{Algorithm, Allocation, PlannerKind, Problem, RobotId, TaskId};
use crate::schedule::{Schedule, Scheduler};
use crate::solution::Status;
use crate::stop::{CANCELLED, Deadline};

/// Coalitions are robot bit masks, enumerated exhaustively per task.
const MAX_ROBOTS: usize = 20;
/// Task sets are bit masks.
const MAX_TASKS: usize = 64;

/// Travel and execution times of every robot, from the motion layer (NaN:
/// no path).
struct Times {
    n: usize,
    /// Per robot and task: from its start to the task's `from`.
    start: Vec<f64>,
    /// Per robot, task a and task b: from a's `to` to b's `from`.
    leg: Vec<f64>,
    /// Per robot and task: the task's duration plus the robot's path from
    /// its `from` to its `to`.
    exec: Vec<f64>,
}

impl Times {
    fn new(problem: &Problem, motion: &Motion) -> Times {
        let (tasks, n) = (problem.tasks(), problem.tasks().len());
        let robots = problem.robots();
        let mut t = Times {
            n,
            start: Vec::with_capacity(robots.len() * n),
            leg: Vec::with_capacity(robots.len() * n * n),
            exec: Vec::with_capacity(robots.len() * n),
        };
        for robot in robots {
            let speed = problem.species()[robot.species.index()].speed;
            let time = |a, b| {
                motion
                    .length(robot.species, a, b)
                    .map_or(f64::NAN, |l| l / speed)
            };
            for task in tasks {
                t.start.push(time(robot.at.point, task.from.point));
                t.exec
                    .push(task.duration + time(task.from.point, task.to.point));
            }
            for a in tasks {
                for b in tasks {
                    t.leg.push(time(a.to.point, b.from.point));
                }
            }
        }
        t
    }

    /// Robot `r`'s travel to task `t` from after task `last` (`n`: its start).
    fn arrive(&self, r: usize, last: usize, t: usize) -> f64 {
        if last == self.n {
            self.start[r * self.n + t]
        } else {
            self.leg[(r * self.n + last) * self.n + t]
        }
    }
}

/// Masks tried between two looks at the deadline.
const MASK_BATCH: u32 = 1 << 16;

/// The minimal coalitions of each task that can execute it (a milestone's
/// is the empty one), as robot masks, fewest members first; None when
/// `deadline` passes first (with 20 robots, a million masks per task take
/// seconds).
fn minimal_coalitions(
    problem: &Problem,
    times: &Times,
    deadline: &Deadline,
) -> Option<Vec<Vec<(u32, f64)>>> {
    let (y, q) = (problem.desired_traits(), problem.robot_traits());
    let robots = problem.robots().len();
    let traits = problem.traits().len();
    let meets = |t: usize, mask: u32| {
        (0..traits).all(|u| {
            let have: f64 = (0..robots)
                .filter(|&r| mask >> r & 1 == 1)
                .map(|r| q.get(r, u))
                .sum();
            unmet(y.get(t, u), have) == 0.0
        })
    };
    let mut out = Vec::with_capacity(problem.tasks().len());
    for (t, task) in problem.tasks().iter().enumerate() {
        if task.is_milestone() {
            out.push(vec![(0, task.duration)]);
            continue;
        }
        let mut list: Vec<(u32, f64)> = Vec::new();
        for m in 1..1u32 << robots {
            if m % MASK_BATCH == 0 && deadline.passed() {
                return None;
            }
            let minimal =
                meets(t, m) && (0..robots).all(|r| m >> r & 1 == 0 || !meets(t, m & !(1 << r)));
            if !minimal {
                continue;
            }
            let exec = (0..robots)
                .filter(|&r| m >> r & 1 == 1)
                .map(|r| times.exec[r * times.n + t])
                .fold(task.duration, f64::max);
            if !exec.is_nan() {
                list.push((m, exec));
            }
        }
        list.sort_by_key(|&(m, _)| (m.count_ones(), m));
        out.push(list);
    }
    Some(out)
}

/// A schedule prefix: what is appended so far, and when each robot is free.
struct Prefix {
    done: u64,
    end: Vec<f64>,
    free: Vec<f64>,
    /// Each robot's last task (`n`: none yet).
    last: Vec<usize>,
    /// The tasks in order, each with its coalition.
    order: Vec<(usize, u32)>,
    makespan: f64,
}

/// The branch and bound of one problem.
struct Bb<'a> {
    problem: &'a Problem,
    times: Times,
    coalitions: Vec<Vec<(u32, f64)>>,
    /// Mutex partners of each task, as a task mask.
    mutex: Vec<u64>,
    /// The best makespan known, and its order when the search found it.
    incumbent: f64,
    best: Option<Vec<(usize, u32)>>,
    nodes: u64,
    deadline: Deadline,
    /// The nodes it may search (what the node limit leaves after ITAGS).
    budget: Option<u64>,
    stopped: bool,
    /// The least bound of the prefixes left unsearched when stopped: with
    /// the incumbent, a bound on the optimum.
    frontier: f64,
}

impl Bb<'_> {
    /// When task `t` with coalition `mask` (of execution time `exec`) would
    /// start and end if appended to `p`; None if a member cannot get there.
    fn timing(&self, p: &Prefix, t: usize, mask: u32, exec: f64) -> Option<(f64, f64)> {
        let net = self.problem.network();
        let mut start = net
            .predecessors(t)
            .iter()
            .map(|&a| p.end[a])
            .fold(0.0f64, f64::max);
        let mut partners = self.mutex[t] & p.done;
        while partners != 0 {
            let m = partners.trailing_zeros() as usize;
            start = start.max(p.end[m]);
            partners &= partners - 1;
        }
        for r in (0..p.free.len()).filter(|&r| mask >> r & 1 == 1) {
            let arrive = p.free[r] + self.times.arrive(r, p.last[r], t);
            if arrive.is_nan() {
                return None;
            }
            start = start.max(arrive);
        }
        Some((start, start + exec))
    }

    /// A lower bound on the makespan of every completion of `p`.
    fn bound(&self, p: &Prefix) -> f64 {
        let net = self.problem.network();
        let mut est = p.end.clone();
        let mut lb = p.makespan;
        for &t in net.topological_order() {
            if p.done >> t & 1 == 1 {
                continue;
            }
            let release = net
                .predecessors(t)
                .iter()
                .map(|&a| est[a])
                .fold(0.0f64, f64::max);
            let mut best = f64::INFINITY;
            for &(mask, exec) in &self.coalitions[t] {
                let arrive = (0..p.free.len())
                    .filter(|&r| mask >> r & 1 == 1)
                    .map(|r| p.free[r] + self.times.arrive(r, p.last[r], t))
                    .fold(release, f64::max);
                if !arrive.is_nan() {
                    best = best.min(arrive + exec);
                }
            }
            est[t] = best;
            lb = lb.max(best);
        }
        lb
    }

    /// Whether `t` with `mask` right after `prev` with `prev_mask` could be
    /// swapped with it without changing the schedule.
    fn independent(&self, t: usize, mask: u32, prev: usize, prev_mask: u32) -> bool {
        mask & prev_mask == 0
            && self.mutex[t] >> prev & 1 == 0
            && !self.problem.network().predecessors(t).contains(&prev)
    }

    fn search(&mut self, p: &mut Prefix) {
        if self.budget.is_some_and(|b| self.nodes >= b)
            || (self.nodes % 1024 == 0 && self.deadline.passed())
        {
            self.stopped = true;
        }
        if self.stopped {
            // Not searched: its bound stays open.
            self.frontier = self.frontier.min(self.bound(p));
            return;
        }
        self.nodes += 1;
        let n = p.end.len();
        if p.order.len() == n {
            if p.makespan < self.incumbent * (1.0 - 1e-9) {
                self.incumbent = p.makespan;
                self.best = Some(p.order.clone());
            }
            return;
        }
        let net = self.problem.network();
        let prev = p.order.last().copied();
        let mut next: Vec<(f64, usize, u32)> = Vec::new();
        for t in (0..n).filter(|&t| p.done >> t & 1 == 0) {
            if net.predecessors(t).iter().any(|&a| p.done >> a & 1 == 0) {
                continue;
            }
            for &(mask, exec) in &self.coalitions[t] {
                if prev.is_some_and(|(pt, pm)| t < pt && self.independent(t, mask, pt, pm)) {
                    continue;
                }
                if let Some((_, end)) = self.timing(p, t, mask, exec) {
                    next.push((end, t, mask));
                }
            }
        }
        next.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        for (i, &(end, t, mask)) in next.iter().enumerate() {
            if self.stopped {
                // The siblings not searched keep their bounds open.
                for &(end, t, mask) in &next[i..] {
                    let saved = p.push(t, mask, end);
                    self.frontier = self.frontier.min(self.bound(p));
                    p.pop(saved);
                }
                return;
            }
            if p.makespan.max(end) >= self.incumbent * (1.0 - 1e-9) {
                continue;
            }
            let saved = p.push(t, mask, end);
            if self.bound(p) < self.incumbent * (1.0 - 1e-9) {
                self.search(p);
            }
            p.pop(saved);
        }
    }
}

/// What [`Prefix::push`] changed, for [`Prefix::pop`].
struct Saved {
    task: usize,
    makespan: f64,
    robots: Vec<(usize, f64, usize)>,
}

impl Prefix {
    /// Appends task `t` with coalition `mask`, ending at `end`.
    fn push(&mut self, t: usize, mask: u32, end: f64) -> Saved {
        let robots: Vec<(usize, f64, usize)> = (0..self.free.len())
            .filter(|&r| mask >> r & 1 == 1)
            .map(|r| (r, self.free[r], self.last[r]))
            .collect();
        for &(r, _, _) in &robots {
            self.free[r] = end;
            self.last[r] = t;
        }
        let saved = Saved {
            task: t,
            makespan: self.makespan,
            robots,
        };
        self.end[t] = end;
        self.done |= 1 << t;
        self.order.push((t, mask));
        self.makespan = self.makespan.max(end);
        saved
    }

    /// Undoes the last [`Prefix::push`].
    fn pop(&mut self, saved: Saved) {
        self.order.pop();
        self.done &= !(1 << saved.task);
        self.end[saved.task] = 0.0;
        self.makespan = saved.makespan;
        for (r, free, last) in saved.robots {
            self.free[r] = free;
            self.last[r] = last;
        }
    }
}

/// Solves `problem` exactly (see the module documentation).
pub(super) fn run(
    problem: &Problem,
    motion: &Motion,
    options: &SearchOptions,
    clock: Instant,
    progress: impl FnMut(&Progress),
) -> SearchOutcome {
    let out = Run {
        problem,
        motion,
        options,
        algorithm: Algorithm::Exact,
        clock,
    };
    let (n, robots) = (problem.tasks().len(), problem.robots().len());
    if robots > MAX_ROBOTS || n > MAX_TASKS {
        let stats = SearchStats {
            lower_bound: crate::schedule::lower_bound(problem),
            ..SearchStats::default()
        };
        let why = format!(
            "the exact solver takes at most {MAX_ROBOTS} robots and {MAX_TASKS} tasks; this problem has {robots} robots and {n} tasks: use itags (with --improve)"
        );
        return out.outcome(stats, (Status::Limit, Some(why), None));
    }
    let deadline = Deadline::after(clock, options.time_limit, options.cancel.as_ref());
    let itags = SearchOptions {
        sequential: false,
        improve: None,
        ..options.clone()
    };
    let first = search::run(problem, motion, &itags, clock, progress);
    let mut stats = first.stats.clone();
    stats.improvement = None;
    if first.status == Status::Infeasible {
        return out.outcome(stats, (first.status, first.reason, None));
    }
    let itags_makespan = first.found.as_ref().map(|(_, s)| s.makespan);
    let t = Instant::now();
    // The node limit bounds ITAGS's expansions and the branch and bound's
    // nodes together.
    let budget = options
        .node_limit
        .map(|n| n.saturating_sub(first.stats.expanded));
    let bb = branch_and_bound(problem, motion, itags_makespan, (&deadline, budget));
    stats.scheduling_seconds += t.elapsed().as_secs_f64();
    let found = match bb
        .best
        .as_deref()
        .and_then(|o| timed_order(problem, motion, options, o))
    {
        Some(better) if better.1.makespan < bb.incumbent * (1.0 + 1e-9) => {
            stats.found_by = Some(FoundBy::Exact);
            Some(better)
        }
        _ => first.found,
    };
    let finished = !bb.stopped;
    let sound = shortest_paths(problem, options.planner);
    stats.exact = Some(ExactStats {
        proven_optimal: finished && sound,
        itags_makespan,
        exact_nodes: bb.nodes,
    });
    // The search's bounds hold only where its pruning is sound.
    if let Some((_, s)) = found.as_ref().filter(|_| sound) {
        // Finished, the answer is optimal and the bound meets it; stopped,
        // no schedule left unsearched can beat the least open bound.
        let proven = if finished {
            s.makespan
        } else {
            bb.frontier.min(s.makespan)
        };
        stats.lower_bound = stats.lower_bound.max(proven);
    }
    let limit = || match options.node_limit {
        _ if deadline.cancelled() => CANCELLED.to_string(),
        Some(n) if budget.is_some_and(|b| bb.nodes >= b) => format!(
            "node limit of {n} nodes reached ({} expanded by ITAGS, {} searched by the branch and bound)",
            first.stats.expanded, bb.nodes
        ),
        _ => time_limit_reached(options.time_limit.unwrap_or_default()),
    };
    let ending = match (found, finished) {
        (Some(f), true) => (Status::Solved, None, Some(f)),
        (Some(f), false) => {
            stats.stopped_by = Some(limit());
            (Status::Solved, None, Some(f))
        }
        (None, true) => {
            let why = "no allocation has a schedule: some move a robot needs is impossible";
            (Status::Infeasible, Some(why.to_string()), None)
        }
        (None, false) => (Status::Limit, Some(limit()), None),
    };
    out.outcome(stats, ending)
}

/// The branch and bound from an incumbent of makespan `incumbent`, until
/// done, the deadline or the node budget.
fn branch_and_bound<'a>(
    problem: &'a Problem,
    motion: &Motion,
    incumbent: Option<f64>,
    (deadline, budget): (&Deadline, Option<u64>),
) -> Bb<'a> {
    let (n, robots) = (problem.tasks().len(), problem.robots().len());
    let times = Times::new(problem, motion);
    let coalitions = minimal_coalitions(problem, &times, deadline);
    // Stopped before the search began, nothing is bounded beyond what was
    // known: a frontier of 0 leaves the lower bound as it was.
    let stopped = coalitions.is_none();
    let mut mutex = vec![0u64; n];
    for &(a, b) in problem.mutex() {
        mutex[a.index()] |= 1 << b.index();
        mutex[b.index()] |= 1 << a.index();
    }
    let mut bb = Bb {
        problem,
        times,
        coalitions: coalitions.unwrap_or_default(),
        mutex,
        incumbent: incumbent.unwrap_or(f64::INFINITY),
        best: None,
        nodes: 0,
        deadline: deadline.clone(),
        budget,
        stopped,
        frontier: if stopped { 0.0 } else { f64::INFINITY },
    };
    let mut prefix = Prefix {
        done: 0,
        end: vec![0.0; n],
        free: vec![0.0; robots],
        last: vec![n; robots],
        order: Vec::with_capacity(n),
        makespan: 0.0,
    };
    if !stopped {
        bb.search(&mut prefix);
    }
    bb
}

/// Whether the planner's travel times are shortest paths, which obey the
/// triangle inequality the pruning relies on: the visibility graph's, and
/// straight lines on an open map. Not lazy PRM's roadmap paths, nor
/// straight lines among obstacles, where a robot may reach a place only by
/// way of another task.
fn shortest_paths(problem: &Problem, planner: PlannerKind) -> bool {
    match planner {
        PlannerKind::Visibility => true,
        PlannerKind::Straight => matches!(problem.map(), crate::world::Map::Open),
        PlannerKind::LazyPrm => false,
    }
}

/// The allocation of `order` (tasks with coalitions) and its schedule,
/// timed by the scheduler itself, so the answer has exactly the semantics
/// of every other algorithm's.
fn timed_order(
    problem: &Problem,
    motion: &Motion,
    options: &SearchOptions,
    order: &[(usize, u32)],
) -> Option<(Allocation, Schedule)> {
    let mut alloc = Allocation::for_problem(problem);
    for &(t, mask) in order {
        for r in (0..problem.robots().len()).filter(|&r| mask >> r & 1 == 1) {
            alloc.assign(TaskId::from(t), RobotId::from(r));
        }
    }
    let tasks: Vec<TaskId> = order.iter().map(|&(t, _)| TaskId::from(t)).collect();
    let scheduler = Scheduler::new(problem, motion, options.tabu);
    let schedule = scheduler.prepare(&alloc).ok()?.from_order(&tasks, 0).ok()?;
    Some((alloc, schedule))
}
