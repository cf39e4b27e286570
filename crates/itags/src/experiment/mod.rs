//! Experiment suites: named sets of solver configurations run over a set of
//! problems, one JSON record per (problem, configuration), as the paper's
//! experiments do (Section V).
//!
//! ```
//! use itags::experiment::{Suite, Record};
//! let configs = Suite::Alpha.configs();
//! assert_eq!(configs.iter().map(|c| c.name.as_str()).collect::<Vec<_>>(),
//!            ["itags-a0", "itags-a0.25", "itags-a0.5", "itags-a0.75", "itags-a1"]);
//! ```

use std::time::Duration;

use strum::{Display, EnumIter, EnumString, IntoStaticStr};

use crate::names::{UnknownName, unknown};
use crate::problem::Problem;
use crate::solve::{Algorithm, SolveOptions, Solver};

mod plan;
mod record;
mod report;
mod shard;
mod slurm;

pub use plan::{Cluster, Differs, Plan, PlanError, SharedWarning, Todo};
pub use record::{
    Conflicts, Damaged, Prior, Record, Results, RunOptions, merge, prior, read_results,
};
pub use report::{Figure, figures, report};
pub use shard::{ShardError, parse_shard, shards};
pub use slurm::SlurmPlan;

/// A named solver configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    /// Its name in results files and reports (`itags-a0.5`, `cfla2`).
    pub name: String,
    /// The algorithm it runs.
    pub algorithm: Algorithm,
    /// TETAQ's alpha (ITAGS; the others ignore it).
    pub alpha: f64,
}

impl Config {
    /// The configuration of `algorithm` with `alpha`, named after both.
    pub fn new(algorithm: Algorithm, alpha: f64) -> Config {
        let name = match algorithm {
            Algorithm::Itags => format!("itags-a{alpha}"),
            other => other.name().to_string(),
        };
        Config {
            name,
            algorithm,
            alpha,
        }
    }

    /// The text [`Config::parse`] reads back as this configuration:
    /// `itags:0.25`, `cfla2` (with its alpha when not the default 0.5).
    ///
    /// ```
    /// use itags::experiment::Config;
    /// for text in ["itags:0.25", "itags:1", "cfla2", "sequential:0.3"] {
    ///     let c = Config::parse(text).unwrap();
    ///     assert_eq!(c.text(), text);
    ///     assert_eq!(Config::parse(&c.text()).unwrap(), c);
    /// }
    /// ```
    pub fn text(&self) -> String {
        match self.algorithm {
            Algorithm::Itags => format!("itags:{}", self.alpha),
            a if self.alpha == 0.5 => a.name().to_string(),
            a => format!("{}:{}", a.name(), self.alpha),
        }
    }

    /// Parses `itags:0.5`, `sequential`, `cfla`, `cfla2` or `ccf`.
    ///
    /// ```
    /// use itags::experiment::{Config, ConfigError};
    /// assert_eq!(Config::parse("itags:0.25").unwrap().name, "itags-a0.25");
    /// assert!(matches!(Config::parse("itags:2"), Err(ConfigError::Alpha(_))));
    /// assert!(matches!(Config::parse("rrt"), Err(ConfigError::Algorithm(_))));
    /// ```
    pub fn parse(text: &str) -> Result<Config, ConfigError> {
        let (algo, alpha) = match text.split_once(':') {
            Some((a, x)) => (a, Some(x)),
            None => (text, None),
        };
        let algorithm: Algorithm = algo.parse()?;
        let alpha = match alpha {
            Some(x) => x
                .parse::<f64>()
                .ok()
                .filter(|a| (0.0..=1.0).contains(a))
                .ok_or_else(|| ConfigError::Alpha(text.to_string()))?,
            None => 0.5,
        };
        Ok(Config::new(algorithm, alpha))
    }
}

/// Why a configuration does not parse.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// The algorithm before the `:` is unknown.
    #[error(transparent)]
    Algorithm(#[from] UnknownName),
    /// The alpha after the `:` is not a number in [0, 1].
    #[error("configuration {0:?}: alpha must be a number in [0, 1]")]
    Alpha(String),
}

/// The paper's experiments.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Display, EnumIter, EnumString, IntoStaticStr)]
#[strum(parse_err_ty = UnknownName, parse_err_fn = unknown_suite)]
pub enum Suite {
    /// First experiment: ITAGS with alpha in {0, 0.25, 0.5, 0.75, 1}.
    #[strum(serialize = "alpha")]
    Alpha,
    /// Second experiment: ITAGS alpha = 0.5 against ITAGS_S.
    #[strum(serialize = "sequential")]
    Sequential,
    /// Third experiment: ITAGS alpha = 0.5 against CFLA2 and CCF.
    #[strum(serialize = "baselines")]
    Baselines,
    /// No configuration of its own: only those given explicitly.
    #[strum(serialize = "custom")]
    Custom,
}

fn unknown_suite(s: &str) -> UnknownName {
    unknown::<Suite>("suite", s)
}

impl Suite {
    /// The configurations the suite runs, in report order.
    pub fn configs(self) -> Vec<Config> {
        match self {
            Suite::Alpha => [0.0, 0.25, 0.5, 0.75, 1.0]
                .iter()
                .map(|&a| Config::new(Algorithm::Itags, a))
                .collect(),
            Suite::Sequential => vec![
                Config::new(Algorithm::Itags, 0.5),
                Config::new(Algorithm::Sequential, 0.5),
            ],
            Suite::Baselines => vec![
                Config::new(Algorithm::Itags, 0.5),
                Config::new(Algorithm::Cfla2, 0.5),
                Config::new(Algorithm::Ccf, 0.5),
            ],
            Suite::Custom => Vec::new(),
        }
    }
}

/// Limits every run of an experiment gets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunLimits {
    /// Wall time of each run.
    pub time: Duration,
    /// Open-list nodes.
    pub open: u64,
    /// Bytes the search may hold (see [`SolveOptions::memory_limit`]).
    pub memory: Option<u64>,
    /// Time to keep improving each first solution (see
    /// [`SolveOptions::improve`]); None: the problem's `solver.improve`.
    pub improve: Option<Duration>,
}

impl Default for RunLimits {
    /// The limits of `itags experiment` when none are given: 60 s, 2 million
    /// open nodes, 2 GiB, no improvement beyond the problem's own.
    fn default() -> RunLimits {
        RunLimits {
            time: Duration::from_secs(60),
            open: 2_000_000,
            memory: Some(crate::solve::DEFAULT_MEMORY_LIMIT),
            improve: None,
        }
    }
}

/// The solver options of a run of `config` on `problem` under `limits`:
/// the problem's own, overridden by the configuration and the limits.
pub fn solve_options(
    problem: &Problem,
    config: &Config,
    limits: RunLimits,
    seed: u64,
) -> SolveOptions {
    let options = SolveOptions {
        algorithm: config.algorithm,
        alpha: config.alpha,
        seed,
        time_limit: Some(limits.time),
        open_limit: Some(limits.open),
        memory_limit: limits.memory,
        ..SolveOptions::from_problem(problem)
    };
    SolveOptions {
        improve: limits.improve.or(options.improve),
        ..options
    }
}

/// Solves `problem` (named `name`) with `config` under `limits` and
/// `seed`; ended early when `cancel` is raised (the record then says
/// `limit`, cancelled by the caller).
pub fn run(
    name: &str,
    problem: &Problem,
    config: &Config,
    (limits, seed): (RunLimits, u64),
    cancel: Option<crate::stop::Cancel>,
) -> Record {
    let options = SolveOptions {
        cancel,
        ..solve_options(problem, config, limits, seed)
    };
    let recorded = RunOptions::of(&options);
    let outcome = Solver::new(problem, options).solve();
    let s = &outcome.stats;
    Record {
        problem: name.to_string(),
        config: config.name.clone(),
        algorithm: config.algorithm,
        alpha: config.alpha,
        options: Some(recorded),
        status: outcome.status,
        makespan: outcome.solution.makespan,
        lower_bound: Some(s.lower_bound),
        reason: outcome.reason.clone(),
        robots: problem.robots().len(),
        tasks: problem.tasks().len(),
        seconds: s.seconds,
        allocation_seconds: s.allocation_seconds,
        scheduling_seconds: s.scheduling_seconds,
        motion_seconds: s.motion_seconds,
        nodes_expanded: s.expanded,
        nodes_generated: s.generated,
        nodes_evaluated: s.evaluated,
        nodes_pruned: s.pruned_motion,
        tasks_allocated: s.tasks_allocated,
        tasks_completed: s.tasks_completed,
    }
}
