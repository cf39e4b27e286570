//! The allocation layer (the paper's Section IV-A, Algorithm 1): greedy
//! best-first search over the incremental task allocation graph, guided by
//! TETAQ and interleaved with scheduling and motion planning. ITAGS and its
//! sequential variant ITAGS_S only; the baselines sit beside this layer and
//! [`crate::solve`](mod@crate::solve) chooses between them.
//!
//! ```
//! use itags::allocate::{search, SearchOptions};
//! use itags::problem::Problem;
//! use itags::solution::Status;
//! let (problem, _) = Problem::load(std::path::Path::new("../../examples/tiny.json")).unwrap();
//! let outcome = search(&problem, &SearchOptions::default(), |_| {});
//! assert_eq!(outcome.status, Status::Solved);
//! assert!(itags::solution::verify(&problem, &outcome.solution).is_empty());
//! ```

mod children;
mod exact;
pub mod heuristics;
mod insert;
mod lns;
mod load;
mod nodes;
mod search;

use std::time::{Duration, Instant};

use serde::{Serialize, Serializer};

use crate::motion::Motion;
use crate::problem::{Allocation, PlannerKind, Problem};
use crate::schedule::{Schedule, TabuParams};
use crate::solution::{SolutionFile, Status};
use crate::stop::Cancel;

/// Everything a search depends on. Same options and problem: same result.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchOptions {
    /// ITAGS_S instead of ITAGS: APR alone guides the search and only
    /// allocations that meet every task are scheduled.
    pub sequential: bool,
    /// TETAQ = (1 - alpha) APR + alpha NSQ.
    pub alpha: f64,
    /// The motion planner behind every travel and execution time.
    pub planner: PlannerKind,
    /// Seeds every random choice (sampling planners).
    pub seed: u64,
    /// Wall-time limit.
    pub time_limit: Option<Duration>,
    /// Limit on expanded nodes.
    pub node_limit: Option<u64>,
    /// Limit on nodes waiting in the open list. Default none: the memory
    /// limit bounds the open list (a node is 40 bytes); experiments set
    /// one to follow a protocol.
    pub open_limit: Option<u64>,
    /// Limit on the bytes the search holds: open nodes, the allocations
    /// seen and the nodes expanded, counted as it stores them (heap plus
    /// inline size), not by asking the allocator, so that the limit is
    /// deterministic. Default 2 GiB.
    pub memory_limit: Option<u64>,
    /// Limit on the whole process's resident memory, read after each
    /// expansion: for a process that runs one search (the command line's
    /// `solve` sets it to `--memory-limit`), so that it stays within about
    /// this much whatever else it holds. Not deterministic. Default none: a
    /// library cannot assume the process is its own.
    pub resident_limit: Option<u64>,
    /// The tabu search that orders each schedule.
    pub tabu: TabuParams,
    /// Tabu iterations spent on each node the search expands, so that its
    /// children start from a good order.
    pub expand_iterations: usize,
    /// Which children are scheduled as they are generated (ITAGS).
    pub evaluate: Evaluate,
    /// After the first solution, keep improving it for this long (within
    /// the time limit) by a local search over allocations; None: stop at
    /// the first, as the paper's algorithm does.
    pub improve: Option<Duration>,
    /// Ends the improvement phase's large neighbourhood search after this
    /// many iterations in all (at the end of a round, see
    /// docs/solving.md), and the improvement with it: a run then depends
    /// on no clock, only on the seed and the number of threads. None: the
    /// `improve` budget alone ends it.
    pub improve_iterations: Option<u64>,
    /// Raised from another thread, ends the search soon after, as a limit
    /// does (see [`Cancel`]). Never written to any output.
    pub cancel: Option<Cancel>,
    /// Whether ITAGS may start the greedy dive when it goes long without an
    /// answer (see docs/solving.md, "Always an answer"). Default true;
    /// false runs the paper's search alone.
    pub dive: bool,
}

impl Default for SearchOptions {
    fn default() -> Self {
        SearchOptions {
            sequential: false,
            alpha: 0.5,
            planner: PlannerKind::Visibility,
            seed: 0,
            time_limit: None,
            node_limit: None,
            open_limit: None,
            memory_limit: Some(2 << 30),
            resident_limit: None,
            tabu: TabuParams::default(),
            expand_iterations: 10,
            evaluate: Evaluate::DEFAULT,
            improve: None,
            improve_iterations: None,
            cancel: None,
            dive: true,
        }
    }
}

/// Which children of an expanded node ITAGS schedules as it generates them.
///
/// Every child gets a cheap upper bound on its makespan from its parent's
/// schedule (see [`Estimator`](crate::schedule::Estimator)); with
/// `Best(k)` the `k` best children by that estimate (and any the estimate
/// cannot bound) are scheduled at once, the others wait in the open list on
/// their estimate and are scheduled when popped, before anything is done
/// with them. No answer is ever given on an estimate. Since the estimate is
/// an upper bound, a child popped on it keys no worse once scheduled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Evaluate {
    /// Every child, as it is generated: the paper's algorithm.
    All,
    /// The best `k` by estimate; `Best(0)` schedules only what is popped.
    Best(usize),
}

impl Evaluate {
    /// The default: chosen by measurement, see docs/performance.md.
    pub const DEFAULT: Evaluate = Evaluate::Best(256);
}

impl Default for Evaluate {
    fn default() -> Self {
        Evaluate::DEFAULT
    }
}

impl std::fmt::Display for Evaluate {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Evaluate::All => f.write_str("all"),
            Evaluate::Best(k) => write!(f, "{k}"),
        }
    }
}

/// An `--evaluate` value that is neither `all` nor a number.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown child evaluation {0:?}: say \"all\" or how many children to schedule at once, e.g. 256"
)]
pub struct EvaluateError(String);

impl std::str::FromStr for Evaluate {
    type Err = EvaluateError;
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        match text.trim() {
            "all" => Ok(Evaluate::All),
            t => t
                .parse()
                .map(Evaluate::Best)
                .map_err(|_| EvaluateError(text.to_string())),
        }
    }
}

/// `"all"`, or the number of children.
impl Serialize for Evaluate {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Evaluate::All => s.serialize_str("all"),
            Evaluate::Best(k) => s.serialize_u64(*k as u64),
        }
    }
}

/// What a run measured. Written, in this order and under these names, as
/// the `stats` of its solution file (after the options; see FORMAT.md).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct SearchStats {
    /// Wall time of the whole run.
    pub seconds: f64,
    /// Wall time in the search itself: `seconds - scheduling_seconds`.
    pub allocation_seconds: f64,
    /// Wall time in scheduling (including motion planning done on demand).
    pub scheduling_seconds: f64,
    /// Time inside motion planners (cache misses, summed over threads).
    pub motion_seconds: f64,
    /// Nodes taken from the open list and expanded.
    #[serde(rename = "nodes_expanded")]
    pub expanded: u64,
    /// Children generated (new allocations, duplicates excluded).
    #[serde(rename = "nodes_generated")]
    pub generated: u64,
    /// Children scheduled (ITAGS: when generated, or when popped after
    /// waiting on an estimate) or allocations scheduled (ITAGS_S).
    #[serde(rename = "nodes_evaluated")]
    pub evaluated: u64,
    /// Children that went into the open list on an estimate of their
    /// makespan (see [`Evaluate`]).
    #[serde(rename = "nodes_estimated")]
    pub estimated: u64,
    /// Children already seen.
    #[serde(rename = "nodes_duplicate")]
    pub duplicates: u64,
    /// Children whose schedule was infeasible (a move a robot cannot make).
    #[serde(rename = "nodes_pruned", serialize_with = "pruned_by_cause")]
    pub pruned_motion: u64,
    /// Nodes pruned while improving (`--improve`): their lower bound could
    /// not beat the incumbent.
    #[serde(rename = "nodes_pruned_bound", skip_serializing_if = "is_zero")]
    pub pruned_bound: u64,
    /// Most nodes in the open list at once.
    pub open_peak: u64,
    /// Most bytes the open list and the seen set held at once (estimated,
    /// see [`SearchOptions::memory_limit`]).
    #[serde(rename = "memory_peak_bytes")]
    pub memory_peak: u64,
    /// Motion queries asked, and how many the memo answered.
    pub motion_queries: u64,
    /// Motion queries the memo answered.
    pub motion_cache_hits: u64,
    /// sigma_best of NSQ: precedence and durations only.
    pub makespan_best: f64,
    /// A sound lower bound on the optimal makespan (see
    /// [`lower_bound`](crate::schedule::lower_bound)): a solution's
    /// makespan over it bounds its gap to the optimum.
    pub lower_bound: f64,
    /// sigma_worst of NSQ: the makespan of doing everything one by one.
    pub makespan_worst: f64,
    /// Lowest APR of any node generated.
    pub best_apr: f64,
    /// What `--improve` did, when asked.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub improvement: Option<ImproveStats>,
    /// What `--algorithm exact` did.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub exact: Option<ExactStats>,
    /// Which method found the answer (None: there is none).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub found_by: Option<FoundBy>,
    /// The limit that ended a run which has a solution (the best found by
    /// then, returned as solved).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stopped_by: Option<String>,
    /// Tasks given a coalition: every task when solved, none otherwise (a
    /// partial allocation is no schedule). Baselines may stop part way.
    #[serde(skip)]
    pub tasks_allocated: u64,
    /// Tasks completed, counted as `tasks_allocated` is.
    #[serde(skip)]
    pub tasks_completed: u64,
}

/// The method that found a run's answer: `stats.found_by`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, strum::Display, strum::IntoStaticStr)]
pub enum FoundBy {
    /// The TETAQ search: the first allocation it took that meets every
    /// task, or, when a limit came first, the best such allocation it had
    /// generated.
    #[strum(serialize = "tetaq")]
    Tetaq,
    /// ITAGS_S's search on APR alone.
    #[strum(serialize = "sequential")]
    Sequential,
    /// The greedy dive (APR first, then the makespan) that the TETAQ
    /// search starts when it has gone long without an answer.
    #[strum(serialize = "greedy")]
    Greedy,
    /// The large neighbourhood search of `--improve`.
    #[strum(serialize = "improve")]
    Improve,
    /// The exact solver's branch and bound.
    #[strum(serialize = "exact")]
    Exact,
}

impl Serialize for FoundBy {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(<&'static str>::from(*self))
    }
}

/// What the improvement phase (`--improve`) did.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct ImproveStats {
    /// The makespan of the first solution, before improving.
    pub first_makespan: f64,
    /// Better solutions found after the first.
    pub improvements: u64,
    /// Seconds since the run began when the last better one was found
    /// (None: none was).
    pub last_improvement_seconds: Option<f64>,
    /// The improvement finished before its time was up: the search went
    /// through every node it had not pruned.
    pub improve_converged: bool,
    /// Candidates the large neighbourhood search recreated and scheduled.
    pub improve_evaluated: u64,
    /// Ruin and recreate iterations of the large neighbourhood search,
    /// over all its walkers.
    pub lns_iterations: u64,
    /// Of those, candidates accepted (late acceptance).
    pub lns_accepted: u64,
    /// Epochs of the large neighbourhood search that ended because their
    /// best had stopped improving (the ITAGS search then went on).
    pub lns_stalls: u64,
    /// Epochs of the large neighbourhood search: one on the first answer,
    /// one on each better answer the continued search finds, and one every
    /// 256 of its expansions.
    pub lns_epochs: u64,
}

/// What the exact solver (`--algorithm exact`) did.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct ExactStats {
    /// The answer is optimal: the branch and bound finished.
    pub proven_optimal: bool,
    /// The makespan of ITAGS's solution, the first incumbent (None: ITAGS
    /// found none in its time).
    pub itags_makespan: Option<f64>,
    /// Nodes of the branch and bound (a task appended to an order with
    /// its coalition).
    pub exact_nodes: u64,
}

fn is_zero(n: &u64) -> bool {
    *n == 0
}

/// `nodes_pruned` is an object by cause, so that causes can be added.
fn pruned_by_cause<S: Serializer>(motion: &u64, s: S) -> Result<S::Ok, S::Error> {
    #[derive(Serialize)]
    struct Pruned {
        motion: u64,
    }
    Pruned { motion: *motion }.serialize(s)
}

/// The reason a run gives when its time limit ends it.
fn time_limit_reached(limit: Duration) -> String {
    format!("time limit of {:.3} s reached", limit.as_secs_f64())
}

/// What a search found.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchOutcome {
    /// Solved, infeasible, or stopped by a limit.
    pub status: Status,
    /// Why there is no solution, in words.
    pub reason: Option<String>,
    /// The allocation and schedule found, when solved.
    pub found: Option<(Allocation, Schedule)>,
    /// What the run measured.
    pub stats: SearchStats,
    /// The `itags-solution/1` document, stats included.
    pub solution: SolutionFile,
}

/// A snapshot for progress displays.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// Seconds since the run began.
    pub seconds: f64,
    /// Nodes expanded so far.
    pub expanded: u64,
    /// Children generated so far.
    pub generated: u64,
    /// Nodes waiting in the open list.
    pub open: u64,
    /// Lowest APR of any node generated so far.
    pub best_apr: f64,
    /// The best makespan found so far (while improving).
    pub incumbent: Option<f64>,
}

/// A first answer by best insertion from the empty allocation (see
/// `insert.rs`), scheduled by a [`Scheduler`](crate::schedule::Scheduler)
/// with `tabu`: None when some task cannot be met. With a `seed`, varied at
/// random. Public for the integration tests and benches, not API.
#[doc(hidden)]
pub fn insertion_from_empty(
    problem: &Problem,
    motion: &Motion,
    tabu: TabuParams,
    seed: Option<u64>,
) -> Option<(Allocation, Schedule)> {
    let scheduler = crate::schedule::Scheduler::new(problem, motion, tabu);
    let empty = Allocation::for_problem(problem);
    let never = crate::stop::Deadline::default();
    insert::complete(&scheduler, empty, None, &never, seed)
}

/// Runs ITAGS (or ITAGS_S) on `problem`, calling `progress` about four
/// times a second.
pub fn search(
    problem: &Problem,
    options: &SearchOptions,
    progress: impl FnMut(&Progress),
) -> SearchOutcome {
    let clock = Instant::now();
    let motion = Motion::new(problem, options.planner, options.seed);
    search::run(problem, &motion, options, clock, progress)
}

/// The exact solver (`--algorithm exact`) on `problem`: a proven optimum
/// for small problems (at most 20 robots and 64 tasks), starting from
/// ITAGS's solution; at the time limit, the best found. With a motion layer
/// of its own, as [`search`] has (`Solver::with_motion` takes the caller's).
///
/// ```
/// use itags::allocate::{exact, SearchOptions};
/// let (problem, _) = itags::Problem::load(std::path::Path::new("../../examples/tiny.json")).unwrap();
/// let outcome = exact(&problem, &SearchOptions::default(), |_| {});
/// assert!(outcome.stats.exact.unwrap().proven_optimal);
/// assert_eq!(outcome.solution.makespan, Some(outcome.stats.lower_bound));
/// ```
pub fn exact(
    problem: &Problem,
    options: &SearchOptions,
    progress: impl FnMut(&Progress),
) -> SearchOutcome {
    let clock = Instant::now();
    let motion = Motion::new(problem, options.planner, options.seed);
    exact::run(problem, &motion, options, clock, progress)
}

/// [`exact`] with a motion layer of the caller's (through
/// `Solver::with_motion`).
pub(crate) fn exact_with(
    problem: &Problem,
    motion: &Motion,
    options: &SearchOptions,
    progress: impl FnMut(&Progress),
) -> SearchOutcome {
    exact::run(problem, motion, options, Instant::now(), progress)
}

/// [`search`] with a motion layer of the caller's (a planner of their own,
/// see [`Motion::with_planner`], or one shared between runs);
/// `options.planner` and `options.seed` are then only recorded in the stats.
/// The public way in is `Solver::with_motion`.
pub(crate) fn search_with(
    problem: &Problem,
    motion: &Motion,
    options: &SearchOptions,
    progress: impl FnMut(&Progress),
) -> SearchOutcome {
    search::run(problem, motion, options, Instant::now(), progress)
}
