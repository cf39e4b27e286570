//! The scheduling layer (the paper's Section IV-B): for an allocation, a
//! temporally consistent schedule of small makespan that includes travel and
//! execution times from the motion layer, or why there is none.
//!
//! The simple temporal network has a start and an end time point per task;
//! its edges are precedence, each task's execution (static duration plus the
//! slowest member's path from `from` to `to`), and for each robot the travel
//! between consecutive tasks. The disjunctive constraints (tasks sharing a
//! robot, mutex pairs) are settled by one *task order*, a linear extension of
//! the precedence: every robot does its tasks in that order, and of two
//! mutually exclusive tasks the earlier in the order goes first. Any such
//! order is consistent (its constraint graph is acyclic by construction), and
//! every consistent choice of disjunctions is given by some order, so the
//! search is over orders. A forward pass in order is the longest-path pass
//! over the resulting DAG: earliest times and the makespan in
//! O(tasks + members + precedence + mutex).
//!
//! Orders are chosen by list scheduling (earliest start first), improved by
//! tabu search whose moves reverse a disjunction on the critical path.
//! Children of an allocation are scheduled incrementally: the parent's
//! order, with the new member's task placed at the best position in its
//! sequence ([`Prepared::child`]). The allocation search prepares each node
//! it expands once ([`Scheduler::prepare`]), improves the parent's order
//! by tabu search, then schedules every child with no tabu pass of its own:
//! the children are many, the nodes expanded few. [`Scheduler::schedule_child`]
//! is the same step with its own short tabu pass, for one child at a time.
//!
//! Files: `instance.rs` (an allocation's `Instance`: execution times and
//! travel tables), `pass.rs` (the forward pass and critical path), `tabu.rs`
//! (list scheduling, moves, tabu search, the exhaustive reference).

mod bound;
mod estimate;
mod instance;
mod pass;
pub mod solution;
mod tabu;
mod workload;

// Public only for the integration tests (tests/it/schedule.rs), not API.
#[doc(hidden)]
pub use tabu::optimal_makespan;

pub use bound::lower_bound;
pub use estimate::Estimator;
use instance::Instance;
use std::sync::OnceLock;
use std::time::Instant;

use crate::motion::{Motion, MotionError};
use crate::problem::{Allocation, Problem, RobotId, TaskId};
use crate::stop::Deadline;
use crate::world::Map;

/// Parameters of the tabu search.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TabuParams {
    /// Iterations a reversed pair stays forbidden.
    pub tenure: usize,
    /// Iterations of a search from scratch.
    pub iterations: usize,
    /// Iterations after inserting a task for a child allocation, in
    /// [`Scheduler::schedule_child`] only: the allocation search gives its
    /// children none (see the module documentation).
    pub child_iterations: usize,
    /// Accept a tabu move when it beats the best makespan found.
    pub aspiration: bool,
    /// Stop after this many iterations without a new best.
    pub patience: usize,
}

impl Default for TabuParams {
    fn default() -> Self {
        TabuParams {
            tenure: 5,
            iterations: 60,
            child_iterations: 2,
            aspiration: true,
            patience: 12,
        }
    }
}

/// Why an allocation has no schedule.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ScheduleError {
    /// A robot cannot make a move its tasks need.
    #[error("robot \"{robot}\" cannot go from {from} to {to}: {error}")]
    Motion {
        /// The robot's name.
        robot: String,
        /// Where the move starts, in words (`its start`, `the end of task "x"`).
        from: String,
        /// Where it should end, in words.
        to: String,
        /// Why the motion layer has no path.
        error: MotionError,
    },
    /// Times grew past what a float holds (validation's number ranges
    /// keep this from happening to a validated problem).
    #[error("the schedule's times are not finite: some duration or travel time is too large")]
    NotFinite,
}

/// A schedule: the task order that settles the disjunctions, and the
/// earliest start and end of every task under it.
#[derive(Clone, Debug, PartialEq)]
pub struct Schedule {
    /// Every task once, a linear extension of the precedence.
    pub order: Vec<TaskId>,
    /// Earliest start of each task, by task index.
    pub start: Vec<f64>,
    /// Earliest end of each task, by task index.
    pub end: Vec<f64>,
    /// The latest end (0 with no tasks).
    pub makespan: f64,
}

/// The scheduler of one problem: shares the motion layer, keeps no state
/// between calls (but the problem's lower bound, computed once on first
/// use), so one scheduler serves many threads.
pub struct Scheduler<'a> {
    problem: &'a Problem,
    motion: &'a Motion,
    params: TabuParams,
    /// [`lower_bound`] of the problem, for [`Prepared::lower_bound`].
    bound: OnceLock<f64>,
    /// Mutex partners of each task.
    mutex: Vec<Vec<usize>>,
    /// When tabu searches stop improving (see [`Scheduler::with_deadline`]).
    deadline: Deadline,
}

impl<'a> Scheduler<'a> {
    /// The scheduler of `problem` over `motion`, searching with `params`.
    pub fn new(problem: &'a Problem, motion: &'a Motion, params: TabuParams) -> Scheduler<'a> {
        let mut mutex = vec![Vec::new(); problem.tasks().len()];
        for &(a, b) in problem.mutex() {
            mutex[a.index()].push(b.index());
            mutex[b.index()].push(a.index());
        }
        Scheduler {
            problem,
            motion,
            params,
            bound: OnceLock::new(),
            mutex,
            deadline: Deadline::default(),
        }
    }

    /// The same scheduler, whose tabu searches stop at `deadline` with the
    /// best order found by then: a schedule as valid as any, only less
    /// improved. A run's time limit then holds even while one large
    /// allocation is scheduled (ITAGS_S's, of a thousand tasks, took 0.4 s).
    pub fn with_deadline(self, deadline: Option<Instant>) -> Scheduler<'a> {
        let cancel = self.deadline.cancel();
        self.until(Deadline::new(deadline, cancel))
    }

    /// The same scheduler, whose tabu searches stop as
    /// [`with_deadline`](Scheduler::with_deadline) says at `deadline`'s
    /// instant or as soon as its cancel flag is raised.
    pub(crate) fn until(mut self, deadline: Deadline) -> Scheduler<'a> {
        self.deadline = deadline;
        self
    }

    /// Whether the deadline has passed (or the run was cancelled).
    fn past_deadline(&self) -> bool {
        self.deadline.passed()
    }

    /// The problem this scheduler serves.
    pub fn problem(&self) -> &Problem {
        self.problem
    }

    /// [`lower_bound`] of the problem, computed on first use (once for the
    /// search's statistics and every node's bound).
    pub(crate) fn problem_bound(&self) -> f64 {
        *self.bound.get_or_init(|| lower_bound(self.problem))
    }

    /// An allocation made ready for many evaluations: children derived from
    /// it only recompute what the added robot changes.
    pub fn prepare(&self, alloc: &Allocation) -> Result<Prepared<'_, 'a>, ScheduleError> {
        Ok(Prepared(self.instance(alloc)?))
    }

    /// A schedule from scratch: list scheduling, then tabu search.
    pub fn schedule(&self, alloc: &Allocation) -> Result<Schedule, ScheduleError> {
        let inst = self.instance(alloc)?;
        let order = inst.list_order()?;
        tabu::tabu(&inst, &order, self.params.iterations)
    }

    /// The schedule of `parent_alloc` plus `robot` on `task`, from the
    /// parent's schedule: the task is placed at the best position of the
    /// robot's sequence, then a short tabu pass.
    pub fn schedule_child(
        &self,
        parent_alloc: &Allocation,
        parent: &Schedule,
        robot: RobotId,
        task: TaskId,
    ) -> Result<Schedule, ScheduleError> {
        self.prepare(parent_alloc)?
            .child(parent, robot, task, self.params.child_iterations)
    }

    /// sigma_best of NSQ (Eq. 3): precedence only, static durations, no
    /// allocation, no travel.
    pub fn best_makespan(&self) -> f64 {
        let net = self.problem.network();
        let mut end = vec![0.0f64; self.problem.tasks().len()];
        for &t in net.topological_order() {
            let s = net
                .predecessors(t)
                .iter()
                .map(|&a| end[a])
                .fold(0.0, f64::max);
            end[t] = s + self.problem.tasks()[t].duration;
        }
        end.into_iter().fold(0.0, f64::max)
    }

    /// sigma_worst of NSQ: the paper's over-estimate 2 M z / w + sum of
    /// durations, with w the slowest speed and z = [`longest_path_bound`].
    pub fn worst_makespan(&self) -> f64 {
        let p = self.problem;
        let w = p
            .species()
            .iter()
            .map(|s| s.speed)
            .fold(f64::INFINITY, f64::min);
        let w = if w.is_finite() { w } else { 1.0 };
        let m = p.tasks().len() as f64;
        2.0 * m * longest_path_bound(p) / w + p.tasks().iter().map(|t| t.duration).sum::<f64>()
    }
}

/// A cheap over-estimate of the longest path a robot may need: the diagonal
/// of the map (its bounds, or the box around the problem's points on an open
/// map) plus the perimeters of all obstacles and regions, since a shortest
/// path never needs more than the straight line plus walks around what it
/// meets. Used only to normalise NSQ.
pub fn longest_path_bound(p: &Problem) -> f64 {
    use crate::geometry::{Rect, ring_edges};
    let perimeter =
        |ring: &[crate::geometry::Point]| ring_edges(ring).map(|(a, b)| a.distance(b)).sum::<f64>();
    let points_box = Rect::around(p.points().iter().copied());
    let (bounds, walls) = match p.map() {
        Map::Open => (points_box, 0.0),
        Map::Polygons(m) | Map::File { geometry: m, .. } => (
            Some(m.bounds),
            m.obstacles
                .iter()
                .map(|o| perimeter(&o.polygon))
                .sum::<f64>()
                + m.regions.iter().map(|r| perimeter(&r.polygon)).sum::<f64>(),
        ),
    };
    let diagonal = bounds.map_or(0.0, |b| b.width().hypot(b.height()));
    (diagonal + walls).max(1.0)
}

/// An allocation ready for repeated scheduling (see [`Scheduler::prepare`]).
pub struct Prepared<'s, 'a>(Instance<'s, 'a>);

impl<'s, 'a> Prepared<'s, 'a> {
    /// Improves `schedule` (of this allocation) by tabu search from its order.
    pub fn improve(
        &self,
        schedule: &Schedule,
        iterations: usize,
    ) -> Result<Schedule, ScheduleError> {
        self.from_order(&schedule.order, iterations)
    }

    /// The schedule of `order` (a linear extension of precedence), then at
    /// most `iterations` of tabu search from it (0: that order's times).
    pub fn from_order(
        &self,
        order: &[TaskId],
        iterations: usize,
    ) -> Result<Schedule, ScheduleError> {
        let order: Vec<usize> = order.iter().map(|t| t.index()).collect();
        tabu::tabu(&self.0, &order, iterations)
    }

    /// Adds `robot` to `task` in place: this is then the larger
    /// allocation, prepared, at the cost of the robot's travel table (an
    /// insertion builds a coalition robot by robot this way).
    pub(crate) fn assign(&mut self, robot: RobotId, task: TaskId) -> Result<(), ScheduleError> {
        self.0.assign(task.index(), robot.index())
    }

    /// Takes `robot` off `task` in place (undoes [`Prepared::assign`]).
    pub(crate) fn unassign(&mut self, robot: RobotId, task: TaskId) -> Result<(), ScheduleError> {
        self.0.unassign(task.index(), robot.index())
    }

    /// The tasks on the critical path of `order`'s schedule (no tabu
    /// search), from the one that ends last back to the first.
    pub(crate) fn critical_path(&self, order: &[TaskId]) -> Result<Vec<TaskId>, ScheduleError> {
        let order: Vec<usize> = order.iter().map(|t| t.index()).collect();
        let pass = pass::forward(&self.0, &order)?;
        let mut tasks = Vec::new();
        pass::critical_tasks(&pass, &mut tasks);
        Ok(tasks.into_iter().map(TaskId::from).collect())
    }

    /// Upper bounds on the makespans of this allocation's children, read
    /// off `schedule` (of this allocation) without scheduling them.
    pub fn estimator<'p>(
        &'p self,
        schedule: &'p Schedule,
    ) -> Result<Estimator<'p, 's, 'a>, ScheduleError> {
        Estimator::new(&self.0, schedule)
    }

    /// The schedule of this allocation plus `robot` on `task`, from this
    /// allocation's `parent` schedule: the task at the best position of the
    /// robot's sequence, then at most `iterations` of tabu search.
    pub fn child(
        &self,
        parent: &Schedule,
        robot: RobotId,
        task: TaskId,
        iterations: usize,
    ) -> Result<Schedule, ScheduleError> {
        self.child_at(parent, (robot, task), iterations, false)
    }

    /// [`child`](Prepared::child) with no tabu search, the task also tried
    /// just before each of the robot's tasks that come after it in the
    /// order: any place in the robot's sequence (for best insertion, whose
    /// tasks keep places in the order that may suit other robots).
    pub(crate) fn insertion(
        &self,
        parent: &Schedule,
        robot: RobotId,
        task: TaskId,
    ) -> Result<Schedule, ScheduleError> {
        self.child_at(parent, (robot, task), 0, true)
    }

    fn child_at(
        &self,
        parent: &Schedule,
        (robot, task): (RobotId, TaskId),
        iterations: usize,
        later: bool,
    ) -> Result<Schedule, ScheduleError> {
        let (t, r) = (task.index(), robot.index());
        match self.0.child(t, r)? {
            Some(inst) => tabu::child(&inst, parent, (r, t), iterations, later),
            None => tabu::child(&self.0, parent, (r, t), iterations, later),
        }
    }
}
