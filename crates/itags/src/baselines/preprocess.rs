//! The paper's preprocessing (Section V-C): the problem recast as a CFSTP
//! instance. A complete graph over the problem's locations with each
//! species' path lengths from the motion layer (so each robot's travel
//! times), a constant workload w_t per task, and the utility u(t, c) that
//! makes w_t / u(t, c) the task's execution time when c meets its traits
//! and is 0 otherwise.

use crate::geometry::num;
use crate::motion::Motion;
use crate::problem::traits::{brought, trait_unmet, unmet};
use crate::problem::{PointId, Problem, RobotId, TaskId};
use crate::stop::Deadline;

/// The workload w_t of every task. Any constant gives the same durations;
/// 1 makes u(t, c) the share of the task done per second.
pub const WORKLOAD: f64 = 1.0;

/// Relative slack when turning seconds into whole steps, so that a length
/// like 4.0000000000001 s (rounding in the planner) does not cost a fifth
/// step; far above rounding errors, far below the verifier's tolerance.
const STEP_SLACK: f64 = 1e-12;

/// Step counts stay below this, so that sums of a few never overflow
/// (absurdly small steps only hit it).
const MAX_STEPS: u64 = 1 << 60;

/// The fewest whole steps of `step` seconds that cover `seconds`.
pub(crate) fn steps_for(seconds: f64, step: f64) -> u64 {
    let x = seconds / step;
    ((x - STEP_SLACK * x.max(1.0)).ceil().max(0.0) as u64).min(MAX_STEPS)
}

/// `x` is before `y` by more than rounding.
pub(crate) fn before(x: f64, y: f64) -> bool {
    x < y - STEP_SLACK * x.abs().max(y.abs()).max(1.0)
}

/// The CFSTP instance of one problem: travel and execution times per robot,
/// workloads and utilities. Built once; the algorithms never call the
/// motion layer.
pub(crate) struct Graph<'p> {
    pub problem: &'p Problem,
    /// Seconds per time step.
    pub step: f64,
    /// Location index of each point (`usize::MAX`: not a location).
    index: Vec<usize>,
    n: usize,
    /// Per species, the n x n path lengths between locations; NaN where the
    /// species has no path (or no robot, so nothing was planned).
    lengths: Vec<Vec<f64>>,
    /// Per robot and task: seconds from the task's `from` to its `to`, or
    /// None when the robot cannot make that move (so cannot serve it).
    exec_path: Vec<Vec<Option<f64>>>,
    /// w_t per task.
    pub workload: Vec<f64>,
    /// Mutex partners of each task.
    pub mutex: Vec<Vec<usize>>,
    /// A step by which any run of the baselines has long ended; a safety net.
    pub horizon: u64,
}

impl<'p> Graph<'p> {
    /// The complete graph over the problem's locations (robot starts, task
    /// `from` and `to` points) for every species that has robots; None when
    /// the time limit passes (or the run is cancelled) first.
    pub fn build(
        problem: &'p Problem,
        motion: &Motion,
        step: f64,
        deadline: &Deadline,
    ) -> Option<Graph<'p>> {
        let mut locations: Vec<PointId> = problem
            .robots()
            .iter()
            .map(|r| r.at.point)
            .chain(
                problem
                    .tasks()
                    .iter()
                    .flat_map(|t| [t.from.point, t.to.point]),
            )
            .collect();
        locations.sort();
        locations.dedup();
        let n = locations.len();
        let mut index = vec![usize::MAX; problem.points().len()];
        for (i, p) in locations.iter().enumerate() {
            index[p.index()] = i;
        }
        let mut lengths = vec![Vec::new(); problem.species().len()];
        for (s, table) in lengths.iter_mut().enumerate() {
            if !problem.robots().iter().any(|r| r.species.index() == s) {
                continue;
            }
            *table = vec![f64::NAN; n * n];
            for i in 0..n {
                for j in i..n {
                    // Per query: one can take a while on a large map.
                    if deadline.passed() {
                        return None;
                    }
                    let l = motion
                        .length(s.into(), locations[i], locations[j])
                        .unwrap_or(f64::NAN);
                    table[i * n + j] = l;
                    table[j * n + i] = l;
                }
            }
        }
        let mut mutex = vec![Vec::new(); problem.tasks().len()];
        for &(a, b) in problem.mutex() {
            mutex[a.index()].push(b.index());
            mutex[b.index()].push(a.index());
        }
        let mut g = Graph {
            problem,
            step,
            index,
            n,
            lengths,
            exec_path: Vec::new(),
            workload: vec![WORKLOAD; problem.tasks().len()],
            mutex,
            horizon: 0,
        };
        g.exec_path = (0..problem.robots().len())
            .map(|r| {
                problem
                    .tasks()
                    .iter()
                    .map(|t| g.travel(r, t.from.point, t.to.point))
                    .collect()
            })
            .collect();
        g.horizon = g.horizon_bound();
        Some(g)
    }

    /// Robot `r`'s travel time from `a` to `b`, if it has a path.
    pub fn travel(&self, r: usize, a: PointId, b: PointId) -> Option<f64> {
        let robot = &self.problem.robots()[r];
        let table = &self.lengths[robot.species.index()];
        let (i, j) = (self.index[a.index()], self.index[b.index()]);
        let l = *table.get(i.checked_mul(self.n)?.checked_add(j)?)?;
        (!l.is_nan()).then(|| l / self.problem.species()[robot.species.index()].speed)
    }

    /// [`Graph::travel`] in whole steps.
    pub fn travel_steps(&self, r: usize, a: PointId, b: PointId) -> Option<u64> {
        Some(steps_for(self.travel(r, a, b)?, self.step))
    }

    /// Whether robot `r` can execute task `t` (move from its `from` to its
    /// `to`); a robot that cannot is never part of its coalition.
    pub fn can_serve(&self, r: usize, t: usize) -> bool {
        self.exec_path[r][t].is_some()
    }

    pub fn is_milestone(&self, t: usize) -> bool {
        self.problem.tasks()[t].is_milestone()
    }

    /// Whether coalition `c` meets task `t`'s trait requirements (within
    /// the trait tolerance).
    pub fn meets(&self, t: usize, c: &[usize]) -> bool {
        let robots = || c.iter().map(|&r| RobotId::from(r));
        (0..self.problem.traits().len())
            .all(|u| trait_unmet(self.problem, TaskId::from(t), robots(), u) == 0.0)
    }

    /// The unmet requirements of `t` under `c`, in words ("payload 3 of
    /// 4.9").
    pub fn shortfall(&self, t: usize, c: &[usize]) -> String {
        let y = self.problem.desired_traits();
        let robots = || c.iter().map(|&r| RobotId::from(r));
        let missing: Vec<String> = self
            .problem
            .traits()
            .iter()
            .enumerate()
            .filter_map(|(u, name)| {
                let (need, have) = (y.get(t, u), brought(self.problem, robots(), u));
                // Moderate amounts to 9 decimals (0.3, not 0.30000000000000004).
                let shown = if have.abs() >= 1e-4 {
                    (have * 1e9).round() / 1e9
                } else {
                    have + 0.0
                };
                (unmet(need, have) > 0.0).then(|| format!("{name} {} of {}", num(shown), num(need)))
            })
            .collect();
        missing.join(", ")
    }

    /// exec(t, c): the static duration plus the slowest member's path from
    /// `from` to `to` (FORMAT.md); None when a member cannot make it.
    pub fn exec_time(&self, t: usize, c: &[usize]) -> Option<f64> {
        let mut slowest = 0.0f64;
        for &r in c {
            slowest = slowest.max(self.exec_path[r][t]?);
        }
        Some(self.problem.tasks()[t].duration + slowest)
    }

    /// u(t, c) = w_t / exec(t, c) when c meets the traits of t and every
    /// member can execute it, else 0.
    pub fn utility(&self, t: usize, c: &[usize]) -> f64 {
        match self.exec_time(t, c) {
            Some(e) if self.meets(t, c) => self.workload[t] / e,
            _ => 0.0,
        }
    }

    /// Steps until the workload is done at u(t, c) per second: the least
    /// whole number of steps with steps * step * u >= w_t, at least one (work
    /// happens in steps). None when u(t, c) = 0.
    pub fn work_steps(&self, t: usize, c: &[usize]) -> Option<u64> {
        let u = self.utility(t, c);
        (u > 0.0).then(|| steps_for(self.workload[t] / u, self.step).max(1))
    }

    /// Every task done one after another by its slowest robot after the
    /// longest trip, and every robot making a wasted trip before each task,
    /// with a step of slack per decision: no run gets this far.
    fn horizon_bound(&self) -> u64 {
        let p = self.problem;
        let (robots, tasks) = (p.robots().len(), p.tasks().len());
        let locations = self.locations();
        let mut longest_trip = 0.0f64;
        for r in 0..robots {
            for &a in &locations {
                for &b in &locations {
                    if let Some(x) = self.travel(r, a, b) {
                        longest_trip = longest_trip.max(x);
                    }
                }
            }
        }
        let work: f64 = (0..tasks)
            .map(|t| {
                let slowest = (0..robots)
                    .filter_map(|r| self.exec_path[r][t])
                    .fold(0.0, f64::max);
                p.tasks()[t].duration + slowest
            })
            .sum();
        let trips = (tasks * (robots + 1) + 1) as f64;
        let seconds = work + trips * longest_trip;
        steps_for(seconds, self.step) + ((tasks + 1) * (robots + 2) * 4) as u64
    }

    /// The locations, as points.
    fn locations(&self) -> Vec<PointId> {
        (0..self.index.len())
            .filter(|&p| self.index[p] != usize::MAX)
            .map(PointId::from)
            .collect()
    }
}
