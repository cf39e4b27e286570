//! Stopping a solve from another thread: every algorithm, cancelled while
//! it runs on a problem it would work on for far longer, returns with a
//! reason (or `stopped_by`) that says so, and any solution it gives
//! verifies; a cancel raised before the solve starts ends it at once.
//! No wall times are asserted: a time limit of an hour shows that only the
//! cancel can have ended the run.

use std::time::Duration;

use itags::domain::icra2021::Icra2021;
use itags::{Algorithm, Cancel, Outcome, Problem, SolveOptions, Status, solve, verify};
use strum::IntoEnumIterator;

/// An ICRA 2021 problem of `robots` robots and `tasks` tasks.
fn icra(robots: usize, tasks: usize) -> Problem {
    let params = Icra2021 {
        robots: robots..=robots,
        tasks: tasks..=tasks,
        ..Icra2021::large()
    };
    Problem::from_file(&params.generate(1), None).unwrap().0
}

/// A limit of an hour: anything that ends a run sooner is the cancel.
fn options(problem: &Problem, algorithm: Algorithm, cancel: &Cancel) -> SolveOptions {
    SolveOptions {
        algorithm,
        time_limit: Some(Duration::from_secs(3600)),
        cancel: Some(cancel.clone()),
        ..SolveOptions::from_problem(problem)
    }
}

/// `options` solved on another thread, cancelled after `after`.
fn cancelled_after(problem: &Problem, options: SolveOptions, after: Duration) -> Outcome {
    let cancel = options.cancel.clone().unwrap();
    std::thread::scope(|s| {
        let run = s.spawn(|| solve(problem, options));
        std::thread::sleep(after);
        cancel.cancel();
        run.join().unwrap()
    })
}

/// The outcome of a cancelled run: status limit with a reason that starts
/// with "cancelled", or a verified solution that says it was cancelled.
fn assert_cancelled(problem: &Problem, outcome: &Outcome, what: &str) {
    match outcome.status {
        Status::Limit => {
            let reason = outcome.reason.as_deref().unwrap_or_default();
            assert!(reason.starts_with("cancelled"), "{what}: {reason}");
            assert_eq!(outcome.solution.status, Status::Limit, "{what}");
        }
        Status::Solved => {
            let by = outcome.stats.stopped_by.as_deref().unwrap_or_default();
            assert!(by.starts_with("cancelled"), "{what}: stopped by {by:?}");
            let violations = verify(problem, &outcome.solution);
            assert!(violations.is_empty(), "{what}: {violations:?}");
        }
        other => panic!("{what}: {other:?}, {:?}", outcome.reason),
    }
    let text = serde_json::to_string(&outcome.solution).unwrap();
    assert!(
        !text.contains("cancel\""),
        "{what}: the flag is written out"
    );
}

#[test]
fn every_algorithm_stops_when_cancelled_while_running() {
    // Large enough that none of them ends within the sleep; the exact
    // solver takes at most 20 robots.
    let large = icra(80, 300);
    let exact = icra(20, 40);
    for algorithm in Algorithm::iter() {
        let problem = if algorithm == Algorithm::Exact {
            &exact
        } else {
            &large
        };
        let o = options(problem, algorithm, &Cancel::new());
        let outcome = cancelled_after(problem, o, Duration::from_millis(200));
        assert_cancelled(problem, &outcome, algorithm.name());
    }
}

#[test]
fn an_improving_search_keeps_its_solution_when_cancelled() {
    let problem = icra(20, 40);
    for algorithm in [Algorithm::Itags, Algorithm::Sequential] {
        let o = SolveOptions {
            improve: Some(Duration::from_secs(3600)),
            ..options(&problem, algorithm, &Cancel::new())
        };
        // Long enough for the first solution even in a slow test build.
        let outcome = cancelled_after(&problem, o, Duration::from_secs(3));
        assert_cancelled(&problem, &outcome, algorithm.name());
        assert_eq!(outcome.status, Status::Solved, "{algorithm}");
    }
}

#[test]
fn a_cancel_raised_before_the_solve_ends_it_at_once() {
    let (problem, _) = Problem::load(std::path::Path::new("../../examples/tiny.json")).unwrap();
    let cancel = Cancel::new();
    cancel.cancel();
    for algorithm in Algorithm::iter() {
        for improve in [None, Some(Duration::from_secs(3600))] {
            let outcome = solve(
                &problem,
                SolveOptions {
                    improve,
                    ..options(&problem, algorithm, &cancel)
                },
            );
            assert_eq!(outcome.status, Status::Limit, "{algorithm}");
            assert_cancelled(&problem, &outcome, algorithm.name());
        }
    }
}

#[test]
fn an_uncancelled_flag_changes_nothing() {
    let (problem, _) = Problem::load(std::path::Path::new("../../examples/tiny.json")).unwrap();
    for algorithm in Algorithm::iter() {
        let plain = SolveOptions {
            algorithm,
            ..SolveOptions::from_problem(&problem)
        };
        let flagged = SolveOptions {
            cancel: Some(Cancel::new()),
            ..plain.clone()
        };
        let strip = |o: Outcome| {
            let mut v = serde_json::to_value(&o.solution).unwrap();
            // Measured times differ from run to run.
            for key in ["seconds", "allocation_seconds", "scheduling_seconds"] {
                v["stats"].as_object_mut().map(|s| s.remove(key));
            }
            for key in ["motion_seconds", "preprocessing_seconds"] {
                v["stats"].as_object_mut().map(|s| s.remove(key));
            }
            (o.status, v)
        };
        assert_eq!(
            strip(solve(&problem, plain)),
            strip(solve(&problem, flagged)),
            "{algorithm}"
        );
    }
}

#[test]
fn a_cancel_starts_lowered_and_its_clones_share_it() {
    let a = Cancel::default();
    assert!(!a.is_cancelled() && !Cancel::new().is_cancelled());
    let b = a.clone();
    assert_eq!(a, b);
    assert_ne!(a, Cancel::new());
    b.cancel();
    assert!(a.is_cancelled() && b.is_cancelled());
}
