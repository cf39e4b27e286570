//! The exact solver against brute force (every allocation x every task
//! order) on many tiny random problems, and its answers verified.

use crate::common;

use itags::motion::{Motion, PlannerKind};
use itags::problem::traits::task_mismatch;
use itags::problem::{Allocation, Problem, RobotId, TaskId};
use itags::schedule::{Scheduler, TabuParams, optimal_makespan};
use itags::solution::verify;
use itags::solve::{Algorithm, SolveOptions, Solver, Status};

/// The least makespan over every allocation that meets the traits
/// (coalitions of any size, not only minimal ones) and every task order.
fn brute_force(p: &Problem, planner: PlannerKind) -> Option<f64> {
    let motion = Motion::new(p, planner, 0);
    let s = Scheduler::new(p, &motion, TabuParams::default());
    let (n, robots) = (p.tasks().len(), p.robots().len());
    // Per task, every coalition that meets it.
    let options: Vec<Vec<u32>> = (0..n)
        .map(|t| {
            (0..1u32 << robots)
                .filter(|&m| {
                    let mut a = Allocation::for_problem(p);
                    for r in (0..robots).filter(|&r| m >> r & 1 == 1) {
                        a.assign(TaskId::from(t), RobotId::from(r));
                    }
                    task_mismatch(p, &a, TaskId::from(t)) <= 0.0
                })
                .collect()
        })
        .collect();
    let mut best: Option<f64> = None;
    let mut pick = vec![0usize; n];
    loop {
        let mut a = Allocation::for_problem(p);
        for t in 0..n {
            let m = options[t][pick[t]];
            for r in (0..robots).filter(|&r| m >> r & 1 == 1) {
                a.assign(TaskId::from(t), RobotId::from(r));
            }
        }
        if let Ok(m) = optimal_makespan(&s, &a) {
            best = Some(best.map_or(m, |b: f64| b.min(m)));
        }
        // The next combination, like an odometer.
        let mut t = 0;
        while t < n {
            pick[t] += 1;
            if pick[t] < options[t].len() {
                break;
            }
            pick[t] = 0;
            t += 1;
        }
        if t == n {
            return best;
        }
    }
}

#[test]
fn exact_matches_brute_force_on_tiny_random_problems() {
    let (mut compared, mut itags_worse) = (0, 0);
    for seed in 0..90u64 {
        let p = common::random_problem(300 + seed, 2..4, 3..6);
        // Straight lines on open maps only: with buildings they make
        // some moves impossible that a detour by another task would allow,
        // which ITAGS's reachability check does not see.
        let open = (300 + seed) % 3 == 0;
        let planner = if open && seed % 2 == 0 {
            PlannerKind::Straight
        } else {
            PlannerKind::Visibility
        };
        let Some(optimum) = brute_force(&p, planner) else {
            continue;
        };
        let options = SolveOptions {
            algorithm: Algorithm::Exact,
            planner,
            ..SolveOptions::default()
        };
        let o = Solver::new(&p, options).solve();
        assert_eq!(o.status, Status::Solved, "seed {seed}: {:?}", o.reason);
        let v = verify(&p, &o.solution);
        assert!(v.is_empty(), "seed {seed}: {v:#?}");
        let makespan = o.solution.makespan.unwrap();
        assert!(
            (makespan - optimum).abs() <= 1e-9 * optimum.max(1.0),
            "seed {seed}: exact {makespan}, brute force {optimum}"
        );
        let e = o.stats.exact.clone().unwrap();
        assert!(e.proven_optimal, "seed {seed}");
        assert_eq!(o.stats.lower_bound, makespan);
        assert_eq!(o.solution.stats["proven_optimal"], true);
        assert_eq!(o.solution.stats["algorithm"], "exact");
        let first = e.itags_makespan.unwrap();
        assert!(first >= optimum * (1.0 - 1e-9));
        itags_worse += usize::from(first > optimum * (1.0 + 1e-9));
        compared += 1;
    }
    eprintln!("{compared} compared; ITAGS above the optimum on {itags_worse}");
    assert!(compared >= 80, "only {compared} compared");
    assert!(
        itags_worse >= 3,
        "the branch and bound improved on ITAGS only {itags_worse} times"
    );
}

/// A time limit ends the branch and bound with the best found, not
/// claimed optimal, and the solution still verifies. (6 robots x 15 tasks
/// of the mrta form: none of 10 is proven within 30 s.)
#[test]
fn exact_at_a_time_limit_returns_the_best_found() {
    let p = six_by_fifteen();
    let options = SolveOptions {
        algorithm: Algorithm::Exact,
        time_limit: Some(std::time::Duration::from_millis(300)),
        ..SolveOptions::default()
    };
    let o = Solver::new(&p, options).solve();
    let e = o.stats.exact.clone().unwrap();
    assert!(!e.proven_optimal);
    assert_eq!(o.status, Status::Solved, "{:?}", o.reason);
    assert!(
        o.stats
            .stopped_by
            .as_deref()
            .unwrap()
            .contains("time limit")
    );
    assert!(verify(&p, &o.solution).is_empty());
    let makespan = o.solution.makespan.unwrap();
    assert!(o.stats.lower_bound <= makespan);
    assert!(makespan <= e.itags_makespan.unwrap());
}

/// The node limit bounds ITAGS's expansions and the branch and bound's
/// nodes together (it once bounded ITAGS alone: `--node-limit 1` on
/// examples/medium.json searched for the file's whole 120 s).
#[test]
fn exact_at_a_node_limit_stops_the_branch_and_bound() {
    let p = six_by_fifteen();
    for limit in [1, 50, 5000] {
        let options = SolveOptions {
            algorithm: Algorithm::Exact,
            node_limit: Some(limit),
            time_limit: Some(std::time::Duration::from_secs(60)),
            ..SolveOptions::default()
        };
        let started = std::time::Instant::now();
        let o = Solver::new(&p, options).solve();
        assert!(
            started.elapsed().as_secs_f64() < 10.0,
            "{limit}: {:?}",
            started.elapsed()
        );
        let e = o.stats.exact.clone().unwrap();
        assert!(!e.proven_optimal, "{limit}");
        assert!(o.stats.expanded + e.exact_nodes <= limit, "{limit}: {o:?}");
        let why = match o.status {
            Status::Solved => {
                assert!(verify(&p, &o.solution).is_empty(), "{limit}");
                o.stats.stopped_by.clone().unwrap()
            }
            Status::Limit => o.reason.clone().unwrap(),
            other => panic!("{limit}: {other}"),
        };
        assert!(
            why.contains(&format!("node limit of {limit}")),
            "{limit}: {why}"
        );
    }
}

#[test]
fn exact_refuses_problems_too_large_for_it() {
    let p = common::random_problem(5, 21..22, 2..3);
    let options = SolveOptions {
        algorithm: Algorithm::Exact,
        ..SolveOptions::default()
    };
    let o = Solver::new(&p, options).solve();
    assert_eq!(o.status, Status::Limit);
    assert!(o.reason.unwrap().contains("at most 20 robots"));
}

/// With lazy PRM the pruning is not sound, so a finished search claims
/// neither optimality nor a bound beyond the problem's own.
#[test]
fn exact_claims_nothing_with_a_sampling_planner() {
    let p = common::random_problem(42, 2..4, 3..5);
    let options = SolveOptions {
        algorithm: Algorithm::Exact,
        planner: PlannerKind::LazyPrm,
        ..SolveOptions::default()
    };
    let o = Solver::new(&p, options).solve();
    assert_eq!(o.status, Status::Solved, "{:?}", o.reason);
    assert!(!o.stats.exact.unwrap().proven_optimal);
    assert_eq!(o.stats.lower_bound, itags::schedule::lower_bound(&p));
    assert!(verify(&p, &o.solution).is_empty());
}

/// 6 robots x 15 tasks of the mrta form with an end depot (seed 0): too
/// large for the branch and bound to finish quickly.
fn six_by_fifteen() -> Problem {
    let generator = itags::domain::mrta::Mrta {
        robots: 6..=6,
        tasks: 15..=15,
        return_depot: true,
        ..Default::default()
    };
    Problem::from_file(&generator.generate(0), None).unwrap().0
}
