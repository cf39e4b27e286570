//! `itags schedule`: a given allocation scheduled.

use std::process::ExitCode;

use itags::motion::Motion;
use itags::problem::PlannerKind;
use itags::problem::to_pretty_json;

use crate::common::*;

pub fn schedule(
    file: &std::path::Path,
    allocation: &std::path::Path,
    planner: Option<PlannerKind>,
    seed: Option<u64>,
    output: Option<&std::path::Path>,
) -> ExitCode {
    use itags::problem::{AllocationError, read_allocation};
    use itags::schedule::solution::allocation_solution;
    use itags::solution::Status;
    let Some(problem) = load(file) else {
        return ExitCode::from(EXIT_INVALID);
    };
    let text = match itags::files::read_text(allocation) {
        Ok(t) => t,
        Err(e) => return fail(format!("cannot read {}: {e}", allocation.display())),
    };
    let alloc = match read_allocation(&problem, &text) {
        Ok(a) => a,
        Err(AllocationError::Names(errors)) => return fail(errors.join("\n       ")),
        Err(e) => return fail(e.to_string()),
    };
    let (kind, seed) = problem.solver_options().motion(planner, seed);
    let motion = Motion::new(&problem, kind, seed);
    let solution = allocation_solution(&problem, &motion, &alloc, kind, seed);
    let solved = solution.status == Status::Solved;
    match &solution.reason {
        Some(reason) => say!("{}: {reason}", solution.status),
        None => say!("solved: makespan {:.3} s", solution.makespan.unwrap_or(0.0)),
    }
    if let Err(e) = write_output(&to_pretty_json(&solution), output) {
        return e.exit();
    }
    ExitCode::from(if solved { EXIT_OK } else { EXIT_INVALID })
}
