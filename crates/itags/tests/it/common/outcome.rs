//! Solving an accepted problem with every algorithm under limits, and
//! checking what comes out: no panic, a status that fits the algorithm, a
//! reason when unsolved, and a printed solution that verifies.
#![allow(dead_code)] // each test file uses what it needs

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::time::Duration;

use itags::motion::Motion;
use itags::solution::{SolutionFile, verify};
use itags::{Algorithm, Problem, SolveOptions, Solver, Status};

/// One way to solve: a name for messages, the algorithm, alpha and the
/// node limit.
#[derive(Clone, Copy, Debug)]
pub struct Run {
    pub name: &'static str,
    pub algorithm: Algorithm,
    pub alpha: f64,
    pub node_limit: u64,
}

/// ITAGS at alpha 0, 0.5 and 1, ITAGS_S, the baselines CFLA and CCF, and
/// the exact solver with a small node limit.
pub const RUNS: [Run; 7] = [
    Run::new("itags a=0", Algorithm::Itags, 0.0, 60),
    Run::new("itags a=0.5", Algorithm::Itags, 0.5, 60),
    Run::new("itags a=1", Algorithm::Itags, 1.0, 60),
    Run::new("sequential", Algorithm::Sequential, 0.5, 60),
    Run::new("cfla", Algorithm::Cfla, 0.5, 60),
    Run::new("ccf", Algorithm::Ccf, 0.5, 60),
    Run::new("exact", Algorithm::Exact, 0.5, 20),
];

impl Run {
    const fn new(name: &'static str, algorithm: Algorithm, alpha: f64, node_limit: u64) -> Run {
        Run {
            name,
            algorithm,
            alpha,
            node_limit,
        }
    }

    /// The problem's own options with this run's algorithm, alpha and
    /// node limit, and `time_limit` (the problem's own if shorter).
    pub fn options(&self, problem: &Problem, time_limit: Duration) -> SolveOptions {
        let o = SolveOptions::from_problem(problem);
        SolveOptions {
            algorithm: self.algorithm,
            alpha: self.alpha,
            node_limit: Some(
                o.node_limit
                    .map_or(self.node_limit, |n| n.min(self.node_limit)),
            ),
            time_limit: Some(o.time_limit.map_or(time_limit, |t| t.min(time_limit))),
            ..o
        }
    }
}

/// What the runs of a batch ended with.
#[derive(Debug, Default)]
pub struct Tally {
    pub solved: usize,
    pub infeasible: usize,
    pub limit: usize,
    pub incomplete: usize,
}

impl Tally {
    pub fn add(&mut self, status: Status) {
        match status {
            Status::Solved => self.solved += 1,
            Status::Infeasible => self.infeasible += 1,
            Status::Limit => self.limit += 1,
            Status::Incomplete => self.incomplete += 1,
        }
    }

    pub fn merge(&mut self, other: &Tally) {
        self.solved += other.solved;
        self.infeasible += other.infeasible;
        self.limit += other.limit;
        self.incomplete += other.incomplete;
    }
}

fn panic_text(e: &(dyn std::any::Any + Send)) -> String {
    e.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| e.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic".to_string())
}

/// Solves `problem` with `options` (and `motion`, when given, instead of
/// its own); Err says what went wrong: a panic, a status the algorithm
/// cannot end with, a missing reason, or a printed solution the verifier
/// rejects.
pub fn solve_checked(
    problem: &Problem,
    options: SolveOptions,
    motion: Option<&Motion>,
) -> Result<Status, String> {
    let baseline = matches!(
        options.algorithm,
        Algorithm::Cfla | Algorithm::Cfla2 | Algorithm::Ccf
    );
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        let solver = Solver::new(problem, options);
        match motion {
            Some(m) => solver.with_motion(m).solve(),
            None => solver.solve(),
        }
    }))
    .map_err(|e| format!("panic: {}", panic_text(&*e)))?;
    if outcome.solution.status != outcome.status {
        return Err(format!(
            "outcome {} but solution {}",
            outcome.status, outcome.solution.status
        ));
    }
    if outcome.status != Status::Solved {
        let reason = outcome.reason.as_deref().unwrap_or("");
        if reason.trim().is_empty() {
            return Err(format!("{} without a reason", outcome.status));
        }
        if outcome.status == Status::Incomplete && !baseline {
            return Err(format!("a search ended incomplete: {reason}"));
        }
        if outcome.solution.tasks.is_some() || outcome.solution.makespan.is_some() {
            return Err(format!(
                "{} with a schedule in the solution",
                outcome.status
            ));
        }
        return Ok(outcome.status);
    }
    // What a user gets: the solution as printed, read back.
    let printed = serde_json::to_string(&outcome.solution).map_err(|e| e.to_string())?;
    let read: SolutionFile = serde_json::from_str(&printed).map_err(|e| e.to_string())?;
    let violations = verify(problem, &read);
    if !violations.is_empty() {
        let list: Vec<String> = violations.iter().map(|v| v.to_string()).collect();
        return Err(format!(
            "the solution does not verify:\n  {}",
            list.join("\n  ")
        ));
    }
    let makespan = read.makespan.unwrap_or(f64::NAN);
    let bound = outcome.stats.lower_bound;
    if !(makespan.is_finite() && makespan >= 0.0) {
        return Err(format!("makespan {makespan}"));
    }
    // A NaN bound fails too.
    if bound.is_nan() || bound > makespan + 1e-9 * makespan.max(1.0) {
        return Err(format!("lower bound {bound} above the makespan {makespan}"));
    }
    Ok(Status::Solved)
}

/// Solves `problem` with every run of [`RUNS`] under `time_limit`, adding
/// to `tally`; Err names the run and the failure. The first run plans its
/// own motion; the others share one motion layer (the same planner and
/// seed: the same paths, planned once).
pub fn solve_all(problem: &Problem, time_limit: Duration, tally: &mut Tally) -> Result<(), String> {
    let o = SolveOptions::from_problem(problem);
    let motion = catch_unwind(AssertUnwindSafe(|| Motion::new(problem, o.planner, o.seed)))
        .map_err(|e| format!("motion: panic: {}", panic_text(&*e)))?;
    for (i, run) in RUNS.iter().enumerate() {
        let shared = (i > 0).then_some(&motion);
        let status = solve_checked(problem, run.options(problem, time_limit), shared)
            .map_err(|e| format!("{}: {e}", run.name))?;
        tally.add(status);
    }
    Ok(())
}
