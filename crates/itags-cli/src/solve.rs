//! `itags solve`: the main job.

use std::process::ExitCode;

use itags::problem::to_pretty_json;

use crate::SolveArgs;

use crate::common::*;

pub fn solve(args: &SolveArgs) -> ExitCode {
    use itags::solve::{Choices, Solver, Status};
    let Some(problem) = load(&args.problem) else {
        return ExitCode::from(EXIT_INVALID);
    };
    let choices = Choices {
        algorithm: args.algorithm,
        alpha: args.alpha,
        planner: args.planner,
        time_limit: args.time_limit,
        node_limit: args.node_limit,
        memory_limit: args.memory_limit,
        evaluate: Some(args.evaluate),
        improve: args.improve,
        step: Some(args.step),
        seed: args.seed,
        dive: args.no_dive.then_some(false),
    };
    let mut options = match choices.options(&problem) {
        Ok(o) => o,
        Err(e) => return usage(&e.spelled(flag)),
    };
    // SIGINT or SIGTERM stops the run, which then writes what it has.
    let cancel = itags::Cancel::new();
    crate::signal::cancel_on_interrupt(cancel.clone());
    options.cancel = Some(cancel.clone());
    let algorithm = options.algorithm;
    // Drawn only when stderr is a terminal.
    let spinner = indicatif::ProgressBar::new_spinner();
    let outcome = Solver::new(&problem, options).solve_with(|p| {
        spinner.set_message(match p.incumbent {
            Some(m) => format!("{:.1} s: improving, best makespan {m:.3} s", p.seconds),
            None => format!(
                "{:.1} s: {} expanded ({:.0}/s), {} open, best APR {:.3}",
                p.seconds,
                p.expanded,
                p.expanded as f64 / p.seconds.max(1e-9),
                p.open,
                p.best_apr
            ),
        });
        spinner.tick();
    });
    spinner.finish_and_clear();
    summarise(&outcome, &problem, algorithm);
    if cancel.is_cancelled() {
        return interrupted(&outcome, args.output.as_deref());
    }
    if let Err(e) = write_output(&to_pretty_json(&outcome.solution), args.output.as_deref()) {
        return e.exit();
    }
    ExitCode::from(match outcome.status {
        Status::Solved => EXIT_OK,
        Status::Infeasible => EXIT_INVALID,
        Status::Limit => EXIT_LIMIT,
        Status::Incomplete => EXIT_INCOMPLETE,
    })
}

/// Says on standard error how the run ended: the makespan, the bound and
/// the gap, the allocation, or why there is none; then the time and the
/// search's counts.
fn summarise(outcome: &itags::Outcome, problem: &itags::Problem, algorithm: itags::Algorithm) {
    use itags::solve::Status;
    let s = &outcome.stats;
    match outcome.status {
        Status::Solved => {
            let makespan = outcome.solution.makespan.unwrap_or(0.0);
            let bound = s.lower_bound;
            // The optimum is in [bound, makespan]: the gap is at most this.
            let proven = s.exact.as_ref().is_some_and(|e| e.proven_optimal);
            let gap = if proven {
                ", proven optimal".to_string()
            } else if bound > 0.0 {
                format!(
                    ", at most {:.1} % above the optimum",
                    100.0 * (makespan / bound - 1.0)
                )
            } else {
                String::new()
            };
            say!("solved: makespan {makespan:.3} s (lower bound {bound:.3} s{gap})");
            if let Some(i) = &s.improvement {
                say!(
                    "  improved {} times from {:.3} s{}",
                    i.improvements,
                    i.first_makespan,
                    if i.improve_converged {
                        " (a local optimum)"
                    } else {
                        ""
                    }
                );
            }
            if let Some(why) = &s.stopped_by {
                say!("  stopped: {why}; this is the best found");
            }
            if let Some(allocation) = &outcome.solution.allocation {
                for (task, robots) in allocation {
                    say!(
                        "  {task}: {}",
                        if robots.is_empty() {
                            "(no robot)".to_string()
                        } else {
                            robots.join(", ")
                        }
                    );
                }
            }
        }
        status => say!(
            "{}: {}",
            status.name(),
            outcome.reason.clone().unwrap_or_default()
        ),
    }
    if algorithm.is_baseline() {
        say!(
            "{:.3} s ({:.3} s motion), {} of {} tasks allocated, {} completed",
            s.seconds,
            s.motion_seconds,
            s.tasks_allocated,
            problem.tasks().len(),
            s.tasks_completed
        );
    } else {
        say!(
            "{:.3} s ({:.3} s scheduling, {:.3} s motion), {} nodes expanded, {} generated, {} pruned",
            s.seconds,
            s.scheduling_seconds,
            s.motion_seconds,
            s.expanded,
            s.generated,
            s.pruned_motion
        );
    }
}

/// A run a signal stopped: its best solution written (status `solved`,
/// `stats.stopped_by` "interrupted") or, without one, nothing; said on
/// stderr; exit status 130.
fn interrupted(outcome: &itags::Outcome, output: Option<&std::path::Path>) -> ExitCode {
    let to = match output.filter(|p| !is_stdout(p)) {
        Some(p) => p.display().to_string(),
        None => "standard output".to_string(),
    };
    if outcome.status != itags::Status::Solved {
        say!("interrupted before a solution was found: nothing written to {to}");
        return ExitCode::from(EXIT_INTERRUPTED);
    }
    let mut solution = outcome.solution.clone();
    solution
        .stats
        .insert("stopped_by".into(), "interrupted".into());
    if let Err(e) = write_output(&to_pretty_json(&solution), output) {
        return e.exit();
    }
    say!(
        "interrupted: wrote the best solution found (makespan {:.3} s) to {to}",
        outcome.solution.makespan.unwrap_or(0.0)
    );
    ExitCode::from(EXIT_INTERRUPTED)
}
