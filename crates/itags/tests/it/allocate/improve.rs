//! Best insertion from the empty allocation and the improvement phase's
//! large neighbourhood search: every answer verifies, the search never
//! answers worse than the first solution, it finds the exact solver's
//! optima on small problems, and for one seed and thread count it gives the
//! same bytes.

use crate::common;

use std::time::Duration;

use itags::allocate::insertion_from_empty;
use itags::domain::emergency::Emergency;
use itags::domain::icra2021::Icra2021;
use itags::domain::mrta::Mrta;
use itags::motion::{Motion, PlannerKind};
use itags::problem::Problem;
use itags::problem::traits::trait_mismatch;
use itags::schedule::solution::solution_file;
use itags::schedule::{Scheduler, TabuParams};
use itags::solution::verify;
use itags::solve::{Algorithm, SolveOptions, Solver, Status};

fn mrta(robots: usize, tasks: usize, seed: u64) -> Problem {
    let params = Mrta {
        robots: robots..=robots,
        tasks: tasks..=tasks,
        skills: 3,
        precedence: 5,
        return_depot: true,
    };
    Problem::from_file(&params.generate(seed), None).unwrap().0
}

/// Problems of every generator the issue names, with the planner to use.
fn problems() -> Vec<(String, Problem, PlannerKind)> {
    let mut out = Vec::new();
    for seed in 0..12 {
        let p = mrta(3 + seed as usize % 4, 6 + seed as usize, seed);
        out.push((format!("mrta {seed}"), p, PlannerKind::Straight));
    }
    let icra = Icra2021 {
        robots: 4..=8,
        tasks: 8..=16,
        ..Icra2021::default()
    };
    for seed in 0..4 {
        let p = Problem::from_file(&icra.generate(seed), None).unwrap().0;
        out.push((format!("icra2021 {seed}"), p, PlannerKind::Visibility));
    }
    let emergency = Emergency {
        robots: 6..=8,
        tasks: 8..=14,
        ..Emergency::default()
    };
    for seed in 0..4 {
        let p = Problem::from_file(&emergency.generate(seed), None)
            .unwrap()
            .0;
        out.push((format!("emergency {seed}"), p, PlannerKind::Visibility));
    }
    for seed in 0..24 {
        let p = common::random_problem(900 + seed, 2..6, 2..9);
        out.push((format!("random {seed}"), p, PlannerKind::Visibility));
    }
    out
}

#[test]
fn insertion_from_empty_meets_every_task_and_verifies() {
    for (name, p, planner) in problems() {
        let motion = Motion::new(&p, planner, 0);
        for seed in [None, Some(1), Some(2)] {
            let Some((alloc, schedule)) =
                insertion_from_empty(&p, &motion, TabuParams::default(), seed)
            else {
                panic!("{name}, {seed:?}: no answer");
            };
            assert_eq!(trait_mismatch(&p, &alloc), 0.0, "{name}");
            // The scheduler's own times for that allocation and order.
            let scheduler = Scheduler::new(&p, &motion, TabuParams::default());
            let again = scheduler
                .prepare(&alloc)
                .and_then(|prep| prep.from_order(&schedule.order, 0))
                .unwrap();
            assert_eq!(again, schedule, "{name}, {seed:?}");
            let file = solution_file(&p, &motion, &alloc, &schedule).unwrap();
            let v = verify(&p, &file);
            assert!(v.is_empty(), "{name}, {seed:?}: {v:#?}");
        }
    }
}

fn improving(planner: PlannerKind, iterations: u64) -> SolveOptions {
    SolveOptions {
        planner,
        improve: Some(Duration::from_secs(600)),
        improve_iterations: Some(iterations),
        ..SolveOptions::default()
    }
}

#[test]
fn the_search_answers_verify_and_never_beat_the_first_backwards() {
    let mut better = 0;
    let all = problems();
    for (name, p, planner) in &all {
        let o = Solver::new(p, improving(*planner, 96)).solve();
        assert_eq!(o.status, Status::Solved, "{name}: {:?}", o.reason);
        let v = verify(p, &o.solution);
        assert!(v.is_empty(), "{name}: {v:#?}");
        let i = o.stats.improvement.clone().unwrap();
        let makespan = o.solution.makespan.unwrap();
        assert!(makespan <= i.first_makespan, "{name}");
        better += usize::from(makespan < i.first_makespan * (1.0 - 1e-9));
        if i.lns_iterations > 0 {
            let why = o.stats.stopped_by.clone().unwrap();
            assert!(why.contains("iteration limit of 96"), "{name}: {why}");
        }
    }
    eprintln!("better than the first answer on {better} of {}", all.len());
    assert!(better >= all.len() / 3, "better on {better} only");
}

/// On 50 problems of 3 robots x 8 tasks (the gap benchmark's form), the
/// LNS, run until it stalls, finds the exact solver's proven optimum on
/// most (45 of the full 50 when measured; the misses are 0.3 % to 6.7 %
/// above).
#[test]
fn the_search_finds_most_proven_optima_of_small_problems() {
    let (mut optimal, mut proven) = (0, 0);
    let n = common::sweep(50);
    for seed in 0..n {
        let p = mrta(3, 8, 100 + seed);
        let exact = SolveOptions {
            algorithm: Algorithm::Exact,
            planner: PlannerKind::Straight,
            ..SolveOptions::default()
        };
        let e = Solver::new(&p, exact).solve();
        if !e.stats.exact.is_some_and(|x| x.proven_optimal) {
            continue;
        }
        proven += 1;
        let optimum = e.solution.makespan.unwrap();
        // The node limit ends the search continued under the incumbent,
        // which would otherwise go on over the whole graph once the LNS
        // has stalled: the LNS alone is tested.
        let options = SolveOptions {
            node_limit: Some(100),
            ..improving(PlannerKind::Straight, 6400)
        };
        let o = Solver::new(&p, options).solve();
        let makespan = o.solution.makespan.unwrap();
        assert!(makespan >= optimum * (1.0 - 1e-9), "seed {seed}");
        optimal += usize::from(makespan <= optimum * (1.0 + 1e-9));
    }
    eprintln!("{optimal} optimal of {proven} proven");
    assert_eq!(proven, n);
    assert!(
        optimal * 10 >= 9 * n as usize,
        "{optimal} optimal of {proven}"
    );
}

/// The same seed and number of threads give the same bytes when the
/// iteration limit, not the clock, ends the search; another seed may not.
#[test]
fn the_search_is_deterministic_for_a_seed_and_thread_count() {
    let p = mrta(6, 20, 3);
    let text = |threads: usize, seed: u64| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let options = SolveOptions {
            seed,
            ..improving(PlannerKind::Straight, 128)
        };
        let o = pool.install(|| Solver::new(&p, options).solve());
        assert_eq!(o.status, Status::Solved);
        let mut doc = serde_json::to_value(&o.solution).unwrap();
        let stats = doc["stats"].as_object_mut().unwrap();
        stats.retain(|k, _| !k.ends_with("seconds"));
        serde_json::to_string(&doc).unwrap()
    };
    for threads in [1, 2, 3] {
        let first = text(threads, 7);
        assert_eq!(first, text(threads, 7), "{threads} threads");
    }
}
