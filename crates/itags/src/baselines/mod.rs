//! The baselines the paper compares ITAGS with (Section V-C): CFLA
//! (Ramchurn et al., "Coalition formation with spatial and temporal
//! constraints", AAMAS 2010), and CFLA2 and CCF (Capezzuto, Tarapore and
//! Ramchurn, "Anytime and Efficient Coalition Formation with Spatial and
//! Temporal Constraints", EUMAS 2020; CCF was later renamed CTS).
//!
//! All three solve the CFSTP: tasks with a workload, a utility u(t, c) that
//! says how much of it coalition c does per unit of time, travel between
//! locations, time in steps. `preprocess.rs` recasts a problem as the paper
//! does: a complete graph over the problem's locations with every robot's
//! travel times from the same [`Motion`] layer as ITAGS, a constant workload
//! w_t, and u(t, c) = w_t / exec(t, c) when c meets t's traits, else 0, with
//! exec(t, c) = duration + the slowest member's path from `from` to `to`
//! (FORMAT.md). No deadlines. Each algorithm then steps through time
//! ([`BaselineOptions::step`] seconds per step); travel and work take whole
//! steps, rounded up, work at least one. A task is available only when all its predecessors
//! are complete, and never overlaps a mutex partner; milestones need no
//! robot and run as soon as they may.
//!
//! - **CFLA** (`cfla.rs`): at each step, for every available unallocated
//!   task, its ECF coalition among the free robots; a one-step look-ahead
//!   scores each task by the number of other tasks still completable once
//!   it is done; the best task gets its coalition, one allocation per step.
//! - **CFLA2**: the same with the improved look-ahead: only tasks with a
//!   later deadline count, each weighted 2 - z(w_t) (z the workload
//!   normalised over the tasks), so lighter tasks count more.
//! - **CCF** (`ccf.rs`): at each step each free robot heads for the nearest
//!   task it can reach, preferring tasks nobody is on yet (a task gains at
//!   most one robot per step); robots at a task work on it, it progresses
//!   by u(t, c) step per step, and it is complete when its workload is
//!   done.
//!
//! # Where this departs from the publications, and why
//!
//! Facts about the published algorithms come from the papers and the
//! authors' reference implementation (github.com/lcpz/cfstp).
//!
//! - *No deadlines* (the paper's preprocessing): every feasibility test
//!   "can c finish t by its deadline" becomes "does u(t, c) > 0". For
//!   CFLA2 this makes both of its changes void: every deadline is "later",
//!   and one workload for all gives every task the same weight. CFLA2 then
//!   ranks tasks exactly as CFLA (its degrees are twice CFLA's); the paper
//!   observes the same ("effectively results in a random choice"). The
//!   weighting is kept, and used when workloads differ.
//! - *ECF*: as in the reference code, the smallest coalition size at which
//!   some coalition can complete the task, and of that size the coalition
//!   that completes first (the papers' "earliest completion first" within
//!   the tractable bound the code uses). With this utility a subset of an
//!   ECF coalition never meets the traits, so the code's partial work of
//!   early arrivals is always 0 and is left out. Of equal coalitions the
//!   lexicographically first by robot index wins.
//! - *Look-ahead*: a task counts when the robots free at the ECF
//!   completion time (the coalition, at the task's `to`, and every robot
//!   free by then, where it will be) can reach it and together meet its
//!   traits, and its predecessors will be complete by then. With no
//!   deadlines this is exactly "some coalition of them can complete it", so
//!   it is tested on their union instead of by enumeration. The reference
//!   code passes only the robots freed at exactly that step; we read the
//!   papers' "available at that time".
//! - *Choosing*: the task of highest degree, ties to the lowest index. The
//!   reference code only takes a degree above 0, so it never allocates a
//!   last remaining task (nothing is left to count); we take the maximum,
//!   0 included.
//! - *Freeing*: a coalition is free at the step its task ends (the code
//!   frees it a step later, an artefact of counting the end step as busy).
//! - *CCF nearest task*: the reference code compares deadline and arrival
//!   with one strict conjunction, which with equal deadlines picks the
//!   first task by index; we take the intended order, earliest deadline
//!   (all equal) and then earliest arrival. As in the code, robots choose
//!   in index order and a task chosen in a step is not offered to later
//!   robots in that step, so a task gains at most one robot per step, and
//!   the code's prefix rule (the fewest chosen robots that finish the task)
//!   always takes that robot.
//! - *CCF coalitions*: work starts when the robots at a task meet its
//!   traits; the coalition and its rate are then fixed, so that the written
//!   schedule is true (every member there at the start). A robot that comes
//!   to a task under way is held there until it ends, as in the code (where
//!   it works on it until completion), but outside the coalition; with this
//!   utility it could not have helped (another member never raises u(t, c),
//!   it can only lengthen exec). A robot reaching a task that has ended
//!   made a wasted trip and is free where it stands. It cannot turn back
//!   halfway (there is no motion answer from mid-path), so it is busy until
//!   it arrives; the code frees it at once, where it set out. Every trip is
//!   written: a robot's leg to its next task joins the paths of all its
//!   hops since its last coalition.
//! - *Precedence and mutex* are not in the CFSTP: unavailable tasks are not
//!   offered; CFLA starts a coalition's work at the first step from its
//!   arrival at which it overlaps no committed mutex partner, CCF starts a
//!   task only when it overlaps none.
//! - *Stopping*: a run ends when every task is complete; when nothing can
//!   change any more (Incomplete, with reasons per task); at a horizon no
//!   run can reach; or at the time limit. Steps in which nothing can happen
//!   (no robot free or arriving, no task ending) are skipped, which changes
//!   no decision.
//!
//! ```
//! use itags::baselines::{run, Baseline, BaselineOptions};
//! use itags::problem::Problem;
//! use itags::solution::Status;
//! let (problem, _) = Problem::load(std::path::Path::new("../../examples/tiny.json")).unwrap();
//! let result = run(&problem, &BaselineOptions::new(Baseline::Cfla2));
//! if result.status == Status::Solved {
//!     assert!(itags::solution::verify(&problem, &result.solution).is_empty());
//! }
//! ```

mod ccf;
mod cfla;
mod preprocess;
mod timeline;

use std::time::{Duration, Instant};

use crate::motion::Motion;
use crate::problem::{Algorithm, Allocation, PlannerKind, PointId, Problem, RobotId, TaskId};
use crate::schedule::Schedule;
use crate::schedule::solution::unsolved_file;
use crate::solution::{SolutionFile, Status};
use crate::stop::{CANCELLED, Cancel, Deadline};

use serde::Serialize;

use preprocess::Graph;
use timeline::Timeline;

/// Which baseline to run.
/// Which baseline to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Baseline {
    /// CFLA: ECF coalitions, one-step look-ahead.
    Cfla,
    /// CFLA2: CFLA with the improved look-ahead.
    Cfla2,
    /// CCF: robots head for the nearest task they can reach.
    Ccf,
}

impl Baseline {
    /// Every baseline, in the order of [`Algorithm`].
    pub const ALL: [Baseline; 3] = [Baseline::Cfla, Baseline::Cfla2, Baseline::Ccf];

    /// The name in files and on the command line (that of its [`Algorithm`]).
    pub fn name(self) -> &'static str {
        Algorithm::from(self).name()
    }
}

impl From<Baseline> for Algorithm {
    fn from(b: Baseline) -> Algorithm {
        match b {
            Baseline::Cfla => Algorithm::Cfla,
            Baseline::Cfla2 => Algorithm::Cfla2,
            Baseline::Ccf => Algorithm::Ccf,
        }
    }
}

impl TryFrom<Algorithm> for Baseline {
    /// The algorithm, which is a search, not a baseline.
    type Error = Algorithm;
    fn try_from(a: Algorithm) -> Result<Baseline, Algorithm> {
        Baseline::ALL
            .into_iter()
            .find(|&b| Algorithm::from(b) == a)
            .ok_or(a)
    }
}

/// What a baseline run depends on.
#[derive(Clone, Debug, PartialEq)]
pub struct BaselineOptions {
    /// Which baseline.
    pub baseline: Baseline,
    /// The motion planner behind the complete graph's travel times.
    pub planner: PlannerKind,
    /// Seeds sampling planners.
    pub seed: u64,
    /// Seconds per time step (positive).
    pub step: f64,
    /// Wall-time limit; the run then ends with status `limit`.
    pub time_limit: Option<Duration>,
    /// Raised from another thread, ends the run soon after with status
    /// `limit` (see [`Cancel`]). Never written to any output.
    pub cancel: Option<Cancel>,
}

impl BaselineOptions {
    /// The defaults for one baseline.
    pub fn new(baseline: Baseline) -> BaselineOptions {
        BaselineOptions {
            baseline,
            ..BaselineOptions::default()
        }
    }
}

impl Default for BaselineOptions {
    fn default() -> Self {
        BaselineOptions {
            baseline: Baseline::Cfla2,
            planner: PlannerKind::Visibility,
            seed: 0,
            step: 1.0,
            time_limit: None,
            cancel: None,
        }
    }
}

/// What a baseline run measured: the `stats` of its solution file.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct BaselineStats {
    /// Tasks in the problem.
    pub tasks: u64,
    /// Tasks any robot was ever sent to (milestones: that started), as
    /// CCF counts "allocated".
    pub tasks_allocated: u64,
    /// Tasks whose workload was done.
    pub tasks_completed: u64,
    /// `tasks_allocated / tasks` (1 when there is no task).
    pub share_allocated: f64,
    /// `tasks_completed / tasks` (1 when there is no task).
    pub share_completed: f64,
    /// Time steps simulated: the run ended at `steps * step` seconds.
    pub steps: u64,
    /// Wall time of the whole run.
    pub seconds: f64,
    /// The complete graph, motion planning included.
    pub preprocessing_seconds: f64,
    /// The algorithm proper (it never calls the motion layer).
    pub allocation_seconds: f64,
    /// Time inside motion planners.
    pub motion_seconds: f64,
    /// Motion queries asked.
    pub motion_queries: u64,
    /// Motion queries the memo answered.
    pub motion_cache_hits: u64,
}

/// One task in a run: its interval once work started, its coalition, and
/// whether it was complete when the run ended.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskTrace {
    /// When work on it started (None: never).
    pub start: Option<f64>,
    /// When its workload is (or would be) done.
    pub end: Option<f64>,
    /// Whether its workload was done when the run ended.
    pub completed: bool,
    /// The robots that worked on it.
    pub coalition: Vec<RobotId>,
}

/// One move of a robot between two of the problem's points.
#[derive(Clone, Debug, PartialEq)]
pub struct Trip {
    /// Where the robot set out from.
    pub from: PointId,
    /// Where it went.
    pub to: PointId,
    /// When it set out, seconds.
    pub depart: f64,
    /// When it arrived, seconds.
    pub arrive: f64,
    /// The task it was sent to.
    pub task: TaskId,
    /// Whether it joined the task's coalition there (if not, it waited in
    /// vain for more robots, was held by a task under way, or came too
    /// late).
    pub joined: bool,
}

/// What happened in a run, complete or not: per task and per robot.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace {
    /// Per task, in problem order.
    pub tasks: Vec<TaskTrace>,
    /// Per robot, its trips in order.
    pub trips: Vec<Vec<Trip>>,
}

/// What a baseline run found.
#[derive(Clone, Debug, PartialEq)]
pub struct BaselineRun {
    /// Solved (every task complete), incomplete, or stopped by the time limit.
    pub status: Status,
    /// Why the run is not complete, in words, task by task.
    pub reason: Option<String>,
    /// The robots that worked on each task: its coalition, and (CCF) the
    /// robots that waited at it or were held by it.
    pub allocation: Allocation,
    /// When complete.
    pub schedule: Option<Schedule>,
    /// `solved` when complete, else `incomplete` or `limit` without plans;
    /// the stats in both cases.
    pub solution: SolutionFile,
    /// What the run measured.
    pub stats: BaselineStats,
    /// What happened, task by task and robot by robot.
    pub trace: Trace,
}

/// Why a simulation stopped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Stop {
    Done,
    /// Nothing can change any more.
    Stuck,
    Horizon,
    Limit,
    /// The caller raised the [`Cancel`] flag.
    Cancelled,
}

/// The end of a simulation: what was committed, why it stopped, at which
/// step, and why each unfinished task is unfinished.
pub(crate) struct Sim<'g, 'p> {
    pub timeline: Timeline<'g, 'p>,
    pub stop: Stop,
    pub step: u64,
    pub why: Vec<String>,
}

/// The time limit and the cancel flag, checked between steps.
pub(crate) struct Clock {
    pub deadline: Deadline,
}

impl Clock {
    pub fn expired(&self) -> bool {
        self.deadline.passed()
    }

    /// Which limit an expired clock stopped at.
    pub fn limit(&self) -> Stop {
        if self.deadline.cancelled() {
            Stop::Cancelled
        } else {
            Stop::Limit
        }
    }

    /// Why a simulation stops at step `k`, if it does: every task complete,
    /// the time limit, or past the horizon.
    pub fn stop_at(&self, tl: &Timeline, k: u64) -> Option<Stop> {
        if tl.all_complete(k) {
            Some(Stop::Done)
        } else if self.expired() {
            Some(self.limit())
        } else if k > tl.g.horizon {
            Some(Stop::Horizon)
        } else {
            None
        }
    }
}

/// "waits for task ..." when some predecessor of `t` is not complete.
pub(crate) fn waits_for(tl: &Timeline, t: usize, k: u64) -> Option<String> {
    let p = tl.g.problem;
    let open: Vec<String> = p
        .network()
        .predecessors(t)
        .iter()
        .filter(|&&a| !tl.complete(a, k))
        .map(|&a| format!("\"{}\"", p.tasks()[a].name))
        .collect();
    let noun = if open.len() == 1 { "task" } else { "tasks" };
    (!open.is_empty()).then(|| format!("waits for {noun} {}", open.join(", ")))
}

/// Runs one baseline on a problem.
pub fn run(problem: &Problem, options: &BaselineOptions) -> BaselineRun {
    let clock = Instant::now();
    let motion = Motion::new(problem, options.planner, options.seed);
    run_from(problem, &motion, options, clock)
}

/// [`run`] with a motion layer of the caller's (a planner of their own, or
/// one shared between runs); `options.planner` and `options.seed` are then
/// only recorded in the stats. The public way in is `Solver::with_motion`.
pub(crate) fn run_with(
    problem: &Problem,
    motion: &Motion,
    options: &BaselineOptions,
) -> BaselineRun {
    run_from(problem, motion, options, Instant::now())
}

fn run_from(
    problem: &Problem,
    motion: &Motion,
    options: &BaselineOptions,
    clock: Instant,
) -> BaselineRun {
    let limit = Clock {
        deadline: Deadline::after(clock, options.time_limit, options.cancel.as_ref()),
    };
    let mut stats = BaselineStats {
        tasks: problem.tasks().len() as u64,
        ..BaselineStats::default()
    };
    if !(options.step.is_finite() && options.step > 0.0) {
        let why = format!(
            "the step must be a positive number of seconds, not {}",
            options.step
        );
        let run = unstarted(problem, Status::Incomplete, why, stats);
        return with_motion(run, motion, clock, options);
    }
    let graph = Graph::build(problem, motion, options.step, &limit.deadline);
    stats.preprocessing_seconds = clock.elapsed().as_secs_f64();
    let Some(graph) = graph else {
        let why = if limit.deadline.cancelled() {
            format!("{CANCELLED} while building the complete graph")
        } else {
            "the time limit passed while building the complete graph".to_string()
        };
        let run = unstarted(problem, Status::Limit, why, stats);
        return with_motion(run, motion, clock, options);
    };
    let algorithm = Instant::now();
    let sim = match options.baseline {
        Baseline::Cfla => cfla::run(&graph, false, &limit),
        Baseline::Cfla2 => cfla::run(&graph, true, &limit),
        Baseline::Ccf => ccf::run(&graph, &limit),
    };
    stats.allocation_seconds = algorithm.elapsed().as_secs_f64();
    let run = conclude(problem, motion, sim, stats);
    with_motion(run, motion, clock, options)
}

/// The run's result from the end of its simulation.
fn conclude(problem: &Problem, motion: &Motion, sim: Sim, mut stats: BaselineStats) -> BaselineRun {
    let tl = &sim.timeline;
    let k = sim.step;
    let n = problem.tasks().len();
    stats.steps = k;
    stats.tasks_completed = (0..n).filter(|&t| tl.complete(t, k)).count() as u64;
    stats.tasks_allocated = (0..n)
        .filter(|&t| tl.tasks[t].is_some() || tl.sent(t))
        .count() as u64;
    let trace = tl.trace(k);
    let allocation = tl.worked.clone();
    let at = format!("step {k} ({} s)", tl.time(k));
    let (status, headline) = match sim.stop {
        Stop::Done => match tl.solution(motion) {
            Ok((solution, schedule)) => {
                return BaselineRun {
                    status: Status::Solved,
                    reason: None,
                    allocation,
                    schedule: Some(schedule),
                    solution,
                    stats,
                    trace,
                };
            }
            Err(e) => (Status::Incomplete, e),
        },
        Stop::Stuck => (
            Status::Incomplete,
            format!("nothing can change any more after {at}"),
        ),
        Stop::Horizon => (
            Status::Incomplete,
            format!("the horizon of {} steps was reached", tl.g.horizon),
        ),
        Stop::Limit => (Status::Limit, format!("the time limit was reached at {at}")),
        Stop::Cancelled => (Status::Limit, format!("{CANCELLED} at {at}")),
    };
    let why = unfinished(&sim.why);
    let done = stats.tasks_completed;
    // A cancelled run's reason starts with "cancelled", whatever ended it.
    let reason = if sim.stop == Stop::Cancelled {
        format!("{headline}; {done} of {n} tasks completed{why}")
    } else {
        format!("{done} of {n} tasks completed; {headline}{why}")
    };
    BaselineRun {
        status,
        reason: Some(reason.clone()),
        allocation,
        schedule: None,
        solution: unsolved_file(problem, status, reason),
        stats,
        trace,
    }
}

/// The unfinished tasks and why, for a reason: the first
/// [`UNFINISHED_LISTED`], then how many more (a thousand on one line read as
/// noise).
fn unfinished(why: &[String]) -> String {
    if why.is_empty() {
        return String::new();
    }
    let listed = &why[..why.len().min(UNFINISHED_LISTED)];
    let more = why.len() - listed.len();
    let tail = if more > 0 {
        format!("; and {more} more unfinished tasks")
    } else {
        String::new()
    };
    format!(": {}{tail}", listed.join("; "))
}

/// How many unfinished tasks a baseline's reason names.
pub const UNFINISHED_LISTED: usize = 10;

/// A run that ended before its algorithm began.
fn unstarted(
    problem: &Problem,
    status: Status,
    reason: String,
    stats: BaselineStats,
) -> BaselineRun {
    let n = problem.tasks().len();
    BaselineRun {
        status,
        reason: Some(reason.clone()),
        allocation: Allocation::for_problem(problem),
        schedule: None,
        solution: unsolved_file(problem, status, reason),
        stats,
        trace: Trace {
            tasks: vec![
                TaskTrace {
                    start: None,
                    end: None,
                    completed: false,
                    coalition: Vec::new(),
                };
                n
            ],
            trips: vec![Vec::new(); problem.robots().len()],
        },
    }
}

/// The motion counters and total time, then every stat into the file.
/// A solution file's `stats`: the options, then the measurements.
#[derive(Serialize)]
struct StatsDoc<'s> {
    algorithm: Algorithm,
    planner: PlannerKind,
    seed: u64,
    step: f64,
    #[serde(flatten)]
    stats: &'s BaselineStats,
}

fn with_motion(
    mut run: BaselineRun,
    motion: &Motion,
    clock: Instant,
    options: &BaselineOptions,
) -> BaselineRun {
    let m = motion.stats();
    run.stats.motion_seconds = m.planning_seconds;
    run.stats.motion_queries = m.queries;
    run.stats.motion_cache_hits = m.hits;
    run.stats.seconds = clock.elapsed().as_secs_f64();
    let s = &mut run.stats;
    let tasks = s.tasks;
    let share = |x: u64| {
        if tasks == 0 {
            1.0
        } else {
            x as f64 / tasks as f64
        }
    };
    (s.share_allocated, s.share_completed) = (share(s.tasks_allocated), share(s.tasks_completed));
    run.solution.set_stats(&StatsDoc {
        algorithm: options.baseline.into(),
        planner: options.planner,
        seed: options.seed,
        step: options.step,
        stats: &run.stats,
    });
    run
}
