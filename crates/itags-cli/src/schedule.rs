//! `itags schedule`: a given allocation scheduled.

use std::process::ExitCode;

use itags::motion::Motion;
use itags::problem::to_pretty_json;
use itags::problem::PlannerKind;

use crate::common::*;

pub fn schedule(
    file: &std::path::Path,
    allocation: &std::path::Path,
    planner: Option<PlannerKind>,
    seed: Option<u64>,
    output: Option<&std::path::Path>,
) -> ExitCode {
    use itags::problem::{read_allocation, traits::shortfalls};
    use itags::schedule::solution::{solution_file, unsolved_file};
    use itags::schedule::{Scheduler, TabuParams};
    use itags::solution::Status;
    let Some(problem) = load(file) else {
        return ExitCode::from(EXIT_INVALID);
    };
    let text = match std::fs::read_to_string(allocation) {
        Ok(t) => t,
        Err(e) => return fail(format!("cannot read {}: {e}", allocation.display())),
    };
    let alloc = match read_allocation(&problem, &text) {
        Ok(a) => a,
        Err(errors) => return fail(errors.join("\n       ")),
    };
    let (kind, seed) = motion_choice(&problem, planner, seed);
    let clock = std::time::Instant::now();
    let motion = Motion::new(&problem, kind, seed);
    let scheduler = Scheduler::new(&problem, &motion, TabuParams::default());
    let unmet = shortfalls(&problem, &alloc);
    let mut solution = if !unmet.is_empty() {
        let list: Vec<String> = unmet
            .iter()
            .map(|s| {
                format!(
                    "task \"{}\" needs {} {}, its coalition has {}",
                    s.task, s.name, s.need, s.given
                )
            })
            .collect();
        unsolved_file(
            &problem,
            Status::Infeasible,
            format!(
                "the allocation leaves requirements unmet: {}",
                list.join("; ")
            ),
        )
    } else {
        match scheduler
            .schedule(&alloc)
            .and_then(|s| solution_file(&problem, &motion, &alloc, &s))
        {
            Ok(solution) => solution,
            Err(e) => unsolved_file(&problem, Status::Infeasible, e.to_string()),
        }
    };
    let m = motion.stats();
    let stats = serde_json::json!({
        "algorithm": "schedule", "planner": kind.name(), "seed": seed,
        "seconds": clock.elapsed().as_secs_f64(),
        "motion_queries": m.queries, "motion_cache_hits": m.hits, "motion_seconds": m.planning_seconds,
    });
    solution.stats = stats.as_object().cloned().unwrap_or_default();
    let solved = solution.status == Status::Solved;
    match &solution.reason {
        Some(reason) => eprintln!("{}: {reason}", solution.status),
        None => eprintln!("solved: makespan {:.3} s", solution.makespan.unwrap_or(0.0)),
    }
    if let Err(e) = write_output(&to_pretty_json(&solution), output) {
        return fail(e);
    }
    ExitCode::from(if solved { EXIT_OK } else { EXIT_INVALID })
}
