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

use serde::{Deserialize, Serialize};

use crate::allocate::{Algorithm, SolveOptions, Solver};
use crate::problem::Problem;

/// A named solver configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    pub name: String,
    pub algorithm: Algorithm,
    pub alpha: f64,
}

impl Config {
    pub fn new(algorithm: Algorithm, alpha: f64) -> Config {
        let name = match algorithm {
            Algorithm::Itags => format!("itags-a{alpha}"),
            Algorithm::Sequential => "sequential".to_string(),
        };
        Config {
            name,
            algorithm,
            alpha,
        }
    }

    /// Parses `itags:0.5` or `sequential`.
    pub fn parse(text: &str) -> Result<Config, String> {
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
                .ok_or_else(|| {
                    format!("configuration {text:?}: alpha must be a number in [0, 1]")
                })?,
            None => 0.5,
        };
        Ok(Config::new(algorithm, alpha))
    }
}

/// The paper's experiments.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Suite {
    /// First experiment: ITAGS with alpha in {0, 0.25, 0.5, 0.75, 1}.
    Alpha,
    /// Second experiment: ITAGS alpha = 0.5 against ITAGS_S.
    Sequential,
}

impl Suite {
    pub const NAMES: &'static [&'static str] = &["alpha", "sequential"];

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
        }
    }
}

impl std::str::FromStr for Suite {
    type Err = String;
    fn from_str(s: &str) -> Result<Suite, String> {
        match s {
            "alpha" => Ok(Suite::Alpha),
            "sequential" => Ok(Suite::Sequential),
            _ => Err(format!(
                "unknown suite \"{s}\"; known: {}",
                Suite::NAMES.join(", ")
            )),
        }
    }
}

/// One run's result: a line of the results file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Record {
    pub problem: String,
    pub config: String,
    pub algorithm: String,
    pub alpha: f64,
    pub status: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub makespan: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    pub robots: usize,
    pub tasks: usize,
    pub seconds: f64,
    pub allocation_seconds: f64,
    pub scheduling_seconds: f64,
    pub motion_seconds: f64,
    pub nodes_expanded: u64,
    pub nodes_generated: u64,
    pub nodes_evaluated: u64,
    pub nodes_pruned: u64,
}

/// Limits every run of an experiment gets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunLimits {
    pub time: Duration,
    /// Open-list nodes: the memory bound.
    pub open: u64,
}

/// Solves `problem` (named `name`) with `config` under `limits`.
pub fn run(name: &str, problem: &Problem, config: &Config, limits: RunLimits, seed: u64) -> Record {
    let options = SolveOptions {
        algorithm: config.algorithm,
        alpha: config.alpha,
        seed,
        time_limit: Some(limits.time),
        open_limit: Some(limits.open),
        ..SolveOptions::from_problem(problem)
    };
    let outcome = Solver::new(problem, options).solve();
    let s = &outcome.stats;
    Record {
        problem: name.to_string(),
        config: config.name.clone(),
        algorithm: config.algorithm.name().to_string(),
        alpha: config.alpha,
        status: outcome.status.name().to_string(),
        makespan: outcome.solution.makespan,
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
    }
}
