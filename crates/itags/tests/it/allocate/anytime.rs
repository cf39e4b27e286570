//! Always an answer: ties of the key broken by makespan or load, the best
//! allocation generated kept as the incumbent, the greedy dive when the
//! TETAQ search goes long without an answer, and `found_by`.

use crate::common;

use itags::domain::MapKind;
use itags::domain::emergency::Emergency;
use itags::problem::Problem;
use itags::solution::verify;
use itags::solve::{Algorithm, SolveOptions, Solver, Status};

fn parse(v: serde_json::Value) -> Problem {
    Problem::parse(&v.to_string(), None)
        .unwrap_or_else(|r| panic!("{}", r.render(None)))
        .0
}

/// Two identical robots at the origin and two tasks 10 m away on either
/// side, 5 s each: one robot each ends at 15 s; one robot doing both, at
/// 10 + 5 + 20 + 5 = 40 s. Every child of the root ties on APR.
fn two_ways() -> Problem {
    parse(serde_json::json!({
        "format": "itags-problem/1", "name": "two-ways", "traits": ["w"], "map": "open",
        "species": [{"name": "s", "traits": {"w": 1}, "speed": 1, "space": "ground"}],
        "robots": [{"name": "a", "species": "s", "at": [0, 0]},
                   {"name": "b", "species": "s", "at": [0, 0]}],
        "tasks": [{"name": "east", "requires": {"w": 1}, "duration": 5, "from": [10, 0]},
                  {"name": "west", "requires": {"w": 1}, "duration": 5, "from": [-10, 0]}]
    }))
}

#[test]
fn ties_of_apr_go_to_the_idle_robot() {
    let problem = two_ways();
    for (algorithm, alpha) in [(Algorithm::Sequential, 0.5), (Algorithm::Itags, 0.0)] {
        let options = SolveOptions {
            algorithm,
            alpha,
            ..SolveOptions::default()
        };
        let outcome = Solver::new(&problem, options).solve();
        assert_eq!(outcome.status, Status::Solved, "{algorithm:?}");
        assert!(verify(&problem, &outcome.solution).is_empty());
        let makespan = outcome.solution.makespan.unwrap();
        assert!((makespan - 15.0).abs() < 1e-9, "{algorithm:?}: {makespan}");
    }
}

/// The emergency problem drawn from `seed` on the RoboCup test map.
fn emergency_on_robocup(seed: u64) -> Problem {
    let map = common::robocup_test_map();
    let params = Emergency {
        map: MapKind::named(map.to_str().unwrap(), None).unwrap(),
        ..Emergency::default()
    };
    Problem::from_file(&params.generate(seed), None).unwrap().0
}

#[test]
fn a_limit_returns_the_best_answer_found_by_then() {
    // Seed 8 keeps alpha 0.5 among allocations a few traits short (docs/
    // solving.md); before, a limit ended it with no answer at all.
    let problem = emergency_on_robocup(8);
    let options = SolveOptions {
        node_limit: Some(400),
        ..SolveOptions::default()
    };
    let outcome = Solver::new(&problem, options.clone()).solve();
    assert_eq!(outcome.status, Status::Solved, "{:?}", outcome.reason);
    assert!(verify(&problem, &outcome.solution).is_empty());
    let stats = &outcome.solution.stats;
    assert_eq!(stats["stopped_by"], "node limit of 400 expansions reached");
    eprintln!("found by {}", stats["found_by"]);
    assert!(["tetaq", "greedy"].contains(&stats["found_by"].as_str().unwrap()));
    // Deterministic: the node limit does not depend on the clock.
    let again = Solver::new(&problem, options).solve();
    assert_eq!(again.solution.makespan, outcome.solution.makespan);
    assert_eq!(again.allocation, outcome.allocation);
}

#[test]
fn the_stalls_of_alpha_half_on_the_robocup_test_map_are_answered() {
    // Seeds 0-3 ended at a 30 s limit with no answer; the work no
    // completion can spare the one crane now stands under a partial
    // allocation's makespan.
    for seed in [0, 1, 2, 3] {
        let problem = emergency_on_robocup(seed);
        let options = SolveOptions {
            node_limit: Some(2000),
            ..SolveOptions::default()
        };
        let outcome = Solver::new(&problem, options).solve();
        assert_eq!(outcome.status, Status::Solved, "seed {seed}");
        assert!(
            verify(&problem, &outcome.solution).is_empty(),
            "seed {seed}"
        );
        let stats = &outcome.solution.stats;
        assert_eq!(stats["found_by"], "tetaq", "seed {seed}");
        assert!(stats.get("stopped_by").is_none(), "seed {seed}");
    }
}

#[test]
fn every_answer_at_a_limit_verifies() {
    // Node limits small enough that many runs end before the TETAQ search
    // takes a goal: their answers are the incumbents, the greedy dive's
    // (which starts half way to the node limit) or a generated child's.
    let (mut at_limit, mut greedy, mut runs) = (0, 0, 0);
    for seed in 0..40u64 {
        let problem = common::random_problem(seed, 3..8, 8..20);
        for limit in [10, 40, 80] {
            let options = SolveOptions {
                node_limit: Some(limit),
                seed,
                ..SolveOptions::default()
            };
            let outcome = Solver::new(&problem, options).solve();
            runs += 1;
            if outcome.status != Status::Solved {
                assert_eq!(outcome.status, Status::Limit, "seed {seed}");
                continue;
            }
            let v = verify(&problem, &outcome.solution);
            assert!(v.is_empty(), "seed {seed} limit {limit}: {v:#?}");
            at_limit += usize::from(outcome.stats.stopped_by.is_some());
            greedy += usize::from(outcome.solution.stats["found_by"] == "greedy");
        }
    }
    eprintln!("of {runs} runs, {at_limit} answered at the limit, {greedy} by the dive");
    assert!(
        at_limit >= 15 && greedy >= 10,
        "{at_limit} at the limit, {greedy} by the dive"
    );
}
