//! Solving a problem, whichever the algorithm: the one entry point above
//! the allocation search and the baselines, which sit side by side below it
//! and never see each other.
//!
//! ```
//! use itags::solve::{SolveOptions, Solver};
//! use itags::problem::Problem;
//! use itags::solution::Status;
//! let (problem, _) = Problem::load(std::path::Path::new("../../examples/tiny.json")).unwrap();
//! let outcome = Solver::new(&problem, SolveOptions::from_problem(&problem)).solve();
//! assert_eq!(outcome.status, Status::Solved);
//! assert!(itags::solution::verify(&problem, &outcome.solution).is_empty());
//! println!("makespan {}", outcome.solution.makespan.unwrap());
//! ```

use std::time::Duration;

use crate::allocate::{self, SearchOptions, exact_with, search, search_with};
pub use crate::allocate::{Evaluate, EvaluateError, Progress, SearchStats};
use crate::baselines::{self, Baseline, BaselineOptions};
pub use crate::bytes::{ByteSizeError, bytes_text, parse_bytes};
use crate::motion::Motion;
pub use crate::problem::{Algorithm, PlannerKind};
use crate::problem::{Allocation, Problem};
use crate::schedule::{Schedule, TabuParams, lower_bound};
use crate::solution::SolutionFile;
pub use crate::solution::Status;
use crate::stop::Cancel;

/// Everything a run depends on. Same options and problem: same result.
#[derive(Clone, Debug, PartialEq)]
pub struct SolveOptions {
    /// ITAGS, ITAGS_S or a baseline.
    pub algorithm: Algorithm,
    /// TETAQ = (1 - alpha) APR + alpha NSQ (ITAGS only).
    pub alpha: f64,
    /// The motion planner behind every travel and execution time.
    pub planner: PlannerKind,
    /// Seeds every random choice (sampling planners).
    pub seed: u64,
    /// Wall-time limit.
    pub time_limit: Option<Duration>,
    /// Limit on expanded nodes (the searches).
    pub node_limit: Option<u64>,
    /// Limit on nodes waiting in the open list (the searches).
    pub open_limit: Option<u64>,
    /// Limit on the bytes the search holds (deterministic); see
    /// [`SearchOptions::memory_limit`](crate::allocate::SearchOptions::memory_limit).
    pub memory_limit: Option<u64>,
    /// Limit on the process's resident memory; see
    /// [`SearchOptions::resident_limit`](crate::allocate::SearchOptions::resident_limit).
    pub resident_limit: Option<u64>,
    /// The tabu search that orders each schedule (the searches).
    pub tabu: TabuParams,
    /// Tabu iterations spent on each node the search expands, so that its
    /// children start from a good order.
    pub expand_iterations: usize,
    /// Which children ITAGS schedules as it generates them (see
    /// [`Evaluate`]).
    pub evaluate: Evaluate,
    /// After the first solution, keep improving it for this long, within
    /// the time limit (ITAGS and ITAGS_S; see
    /// [`SearchOptions::improve`](crate::allocate::SearchOptions::improve)).
    pub improve: Option<Duration>,
    /// Ends the improvement after this many iterations of its large
    /// neighbourhood search (see
    /// [`SearchOptions::improve_iterations`](crate::allocate::SearchOptions::improve_iterations)).
    pub improve_iterations: Option<u64>,
    /// Seconds per time step of the baselines (CFLA, CFLA2, CCF); travel
    /// and work are rounded up to whole steps.
    pub baseline_step: f64,
    /// Stops the run from another thread (see [`Cancel`]): it then returns
    /// soon after as if a limit had ended it, its reason or `stopped_by`
    /// starting with "cancelled". Changes nothing else and is never
    /// written to any output; None by default and from the problem.
    pub cancel: Option<Cancel>,
    /// Whether ITAGS may start the greedy dive when it goes long without
    /// an answer; see
    /// [`SearchOptions::dive`](crate::allocate::SearchOptions::dive).
    pub dive: bool,
}

impl Default for SolveOptions {
    fn default() -> Self {
        let s = SearchOptions::default();
        SolveOptions {
            algorithm: Algorithm::Itags,
            alpha: s.alpha,
            planner: s.planner,
            seed: s.seed,
            time_limit: s.time_limit,
            node_limit: s.node_limit,
            open_limit: s.open_limit,
            memory_limit: s.memory_limit,
            resident_limit: s.resident_limit,
            tabu: s.tabu,
            expand_iterations: s.expand_iterations,
            evaluate: s.evaluate,
            improve: s.improve,
            improve_iterations: s.improve_iterations,
            baseline_step: 1.0,
            cancel: None,
            dive: s.dive,
        }
    }
}

impl SolveOptions {
    /// The defaults, overridden by the problem's `solver` options.
    pub fn from_problem(problem: &Problem) -> SolveOptions {
        let spec = problem.solver_options();
        let d = SolveOptions::default();
        SolveOptions {
            algorithm: spec.algorithm.unwrap_or(d.algorithm),
            alpha: spec.alpha.unwrap_or(d.alpha),
            planner: spec.planner.unwrap_or(d.planner),
            seed: spec.seed.unwrap_or(d.seed),
            time_limit: spec.time_limit,
            node_limit: spec.node_limit,
            open_limit: spec.open_limit.or(d.open_limit),
            improve: spec.improve.or(d.improve),
            ..d
        }
    }

    fn search(&self) -> SearchOptions {
        SearchOptions {
            sequential: self.algorithm == Algorithm::Sequential,
            alpha: self.alpha,
            planner: self.planner,
            seed: self.seed,
            time_limit: self.time_limit,
            node_limit: self.node_limit,
            open_limit: self.open_limit,
            memory_limit: self.memory_limit,
            resident_limit: self.resident_limit,
            tabu: self.tabu,
            expand_iterations: self.expand_iterations,
            evaluate: self.evaluate,
            improve: self.improve,
            improve_iterations: self.improve_iterations,
            cancel: self.cancel.clone(),
            dive: self.dive,
        }
    }
}

/// What a run found.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// How the run ended.
    pub status: Status,
    /// Why there is no solution, in words.
    pub reason: Option<String>,
    /// The allocation found (a baseline's: what it allocated, even when
    /// incomplete).
    pub allocation: Option<Allocation>,
    /// The schedule, when solved.
    pub schedule: Option<Schedule>,
    /// What the run measured.
    pub stats: SearchStats,
    /// The `itags-solution/1` document, stats included.
    pub solution: SolutionFile,
}

/// The solver of one problem.
pub struct Solver<'p> {
    problem: &'p Problem,
    options: SolveOptions,
    motion: Option<&'p Motion>,
}

impl<'p> Solver<'p> {
    /// A solver of `problem` with `options`.
    pub fn new(problem: &'p Problem, options: SolveOptions) -> Solver<'p> {
        Solver {
            problem,
            options,
            motion: None,
        }
    }

    /// Plans every motion with `motion` (built with a planner of the
    /// caller's own, see [`Motion::with_planner`], or shared between runs)
    /// instead of one built from `options.planner`, which is then only
    /// recorded in the stats.
    pub fn with_motion(mut self, motion: &'p Motion) -> Solver<'p> {
        self.motion = Some(motion);
        self
    }

    /// Solves the problem.
    pub fn solve(&self) -> Outcome {
        self.solve_with(|_| {})
    }

    /// Solves, calling `progress` about four times a second (the search
    /// only; baselines report nothing until they end).
    pub fn solve_with(&self, progress: impl FnMut(&Progress)) -> Outcome {
        match Baseline::try_from(self.options.algorithm) {
            Ok(b) => self.baseline(b),
            Err(_) => {
                let options = self.options.search();
                let exact = self.options.algorithm == Algorithm::Exact;
                let run = match (exact, self.motion) {
                    (true, Some(m)) => exact_with(self.problem, m, &options, progress),
                    (true, None) => allocate::exact(self.problem, &options, progress),
                    (false, Some(m)) => search_with(self.problem, m, &options, progress),
                    (false, None) => search(self.problem, &options, progress),
                };
                let (allocation, schedule) =
                    run.found.map_or((None, None), |(a, s)| (Some(a), Some(s)));
                Outcome {
                    status: run.status,
                    reason: run.reason,
                    allocation,
                    schedule,
                    stats: run.stats,
                    solution: run.solution,
                }
            }
        }
    }

    fn baseline(&self, baseline: Baseline) -> Outcome {
        let o = &self.options;
        let options = BaselineOptions {
            baseline,
            planner: o.planner,
            seed: o.seed,
            time_limit: o.time_limit,
            step: o.baseline_step,
            cancel: o.cancel.clone(),
        };
        let run = match self.motion {
            Some(m) => baselines::run_with(self.problem, m, &options),
            None => baselines::run(self.problem, &options),
        };
        let s = &run.stats;
        let stats = SearchStats {
            seconds: s.seconds,
            allocation_seconds: s.allocation_seconds,
            motion_seconds: s.motion_seconds,
            motion_queries: s.motion_queries,
            motion_cache_hits: s.motion_cache_hits,
            tasks_allocated: s.tasks_allocated,
            tasks_completed: s.tasks_completed,
            lower_bound: lower_bound(self.problem),
            ..SearchStats::default()
        };
        let mut solution = run.solution;
        solution
            .stats
            .insert("lower_bound".to_string(), stats.lower_bound.into());
        Outcome {
            status: run.status,
            reason: run.reason,
            allocation: Some(run.allocation),
            schedule: run.schedule,
            stats,
            solution,
        }
    }
}

/// Solves `problem` with `options`: `Solver::new(problem, options).solve()`.
pub fn solve(problem: &Problem, options: SolveOptions) -> Outcome {
    Solver::new(problem, options).solve()
}

/// The memory limit of a run whose caller names none: on what the search
/// holds, and on the process's resident memory (`itags solve
/// --memory-limit`, `itags.solve(memory_limit=...)`).
pub const DEFAULT_MEMORY_LIMIT: u64 = 2 << 30;

/// What a caller chooses over a problem's own `solver` options: the flags
/// of `itags solve`, the keywords of the Python `itags.solve`. `None` keeps
/// the problem's choice, else the default. One place, so that the same
/// words run the same search whichever way they are given.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Choices {
    /// The algorithm.
    pub algorithm: Option<Algorithm>,
    /// The weight of NSQ in TETAQ, in [0, 1].
    pub alpha: Option<f64>,
    /// The motion planner.
    pub planner: Option<PlannerKind>,
    /// Wall-time limit, seconds.
    pub time_limit: Option<f64>,
    /// Limit on expanded nodes, at least 1.
    pub node_limit: Option<u64>,
    /// Limit on memory, bytes (default [`DEFAULT_MEMORY_LIMIT`]).
    pub memory_limit: Option<u64>,
    /// Which children ITAGS schedules as it generates them.
    pub evaluate: Option<Evaluate>,
    /// Seconds to keep improving the first solution.
    pub improve: Option<f64>,
    /// Seconds per time step of the baselines (default 1), within
    /// [`crate::problem::ranges::STEP`].
    pub step: Option<f64>,
    /// Seed of every random choice.
    pub seed: Option<u64>,
    /// Whether ITAGS may start its greedy dive (default true;
    /// [`SolveOptions::dive`]).
    pub dive: Option<bool>,
}

/// A choice out of its range: which one, by its name here (`time_limit`,
/// the Python keyword; the command line spells it `--time-limit`), and why.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{choice}: {why}")]
pub struct ChoiceError {
    /// The [`Choices`] field.
    pub choice: &'static str,
    /// Why its value is refused.
    pub why: ChoiceRange,
}

/// Why a choice's value is refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ChoiceRange {
    /// A time or step outside its range.
    #[error(transparent)]
    Range(#[from] crate::problem::ranges::RangeError),
    /// A share outside [0, 1].
    #[error("{0} is not a share between 0 and 1")]
    Share(f64),
    /// A count below 1.
    #[error("{0} is not a whole number of at least 1")]
    Count(u64),
}

impl ChoiceError {
    /// The error with the choice named in `name`'s words (`--time-limit`).
    pub fn spelled(&self, name: impl Fn(&str) -> String) -> String {
        format!("{}: {}", name(self.choice), self.why)
    }
}

impl Choices {
    /// The options of a run of `problem`; a value out of range is a
    /// [`ChoiceError`], e.g. `time_limit: -5 is not a number of seconds
    /// above 0 and at most 1000000000`.
    pub fn options(&self, problem: &Problem) -> Result<SolveOptions, ChoiceError> {
        let bad = |choice: &'static str, why: ChoiceRange| ChoiceError { choice, why };
        let seconds = |choice: &'static str, value: Option<f64>| {
            value
                .map(|v| {
                    crate::problem::ranges::solver_seconds(v).map_err(|e| bad(choice, e.into()))
                })
                .transpose()
        };
        let mut options = SolveOptions::from_problem(problem);
        if let Some(a) = self.alpha {
            if !(0.0..=1.0).contains(&a) {
                return Err(bad("alpha", ChoiceRange::Share(a)));
            }
            options.alpha = a;
        }
        if self.node_limit == Some(0) {
            return Err(bad("node_limit", ChoiceRange::Count(0)));
        }
        options.algorithm = self.algorithm.unwrap_or(options.algorithm);
        options.planner = self.planner.unwrap_or(options.planner);
        options.time_limit = seconds("time_limit", self.time_limit)?.or(options.time_limit);
        options.improve = seconds("improve", self.improve)?.or(options.improve);
        if let Some(step) = self.step {
            let step = crate::problem::ranges::step(step).map_err(|e| bad("step", e.into()))?;
            // Held to the nanosecond, as every solver time (and as before).
            options.baseline_step = Duration::from_secs_f64(step).as_secs_f64();
        }
        options.node_limit = self.node_limit.or(options.node_limit);
        let memory = self.memory_limit.unwrap_or(DEFAULT_MEMORY_LIMIT);
        options.memory_limit = Some(memory);
        options.resident_limit = Some(memory);
        options.evaluate = self.evaluate.unwrap_or(options.evaluate);
        options.seed = self.seed.unwrap_or(options.seed);
        options.dive = self.dive.unwrap_or(options.dive);
        Ok(options)
    }
}
