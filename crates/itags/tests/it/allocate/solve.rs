//! The allocation search end to end: every solution verifies, known
//! coalitions are found, limits and infeasibility end runs cleanly, and the
//! result does not depend on the number of threads.

use crate::common;

use std::time::Duration;

use itags::domain::random::RandomProblem;
use itags::motion::PlannerKind;
use itags::problem::Problem;
use itags::solution::verify;
use itags::solve::{Algorithm, Evaluate, SolveOptions, Solver, Status};

fn parse(v: serde_json::Value) -> Problem {
    Problem::parse(&v.to_string(), None)
        .unwrap_or_else(|r| panic!("{}", r.render(None)))
        .0
}

#[test]
fn every_solution_verifies_on_random_problems() {
    let (mut solved, mut limited, mut above_best) = (0, 0, 0);
    let n = common::sweep(200);
    for seed in 0..n {
        let problem = common::random_problem(seed, 2..7, 1..8);
        for algorithm in [Algorithm::Itags, Algorithm::Sequential] {
            for alpha in [0.0, 0.25, 0.5, 0.75, 1.0] {
                if algorithm == Algorithm::Sequential && alpha != 0.5 {
                    continue; // ITAGS_S ignores alpha
                }
                let options = SolveOptions {
                    algorithm,
                    alpha,
                    planner: if seed % 4 == 1 {
                        PlannerKind::LazyPrm
                    } else {
                        PlannerKind::Visibility
                    },
                    seed,
                    node_limit: Some(400),
                    ..SolveOptions::default()
                };
                let outcome = Solver::new(&problem, options).solve();
                match outcome.status {
                    Status::Solved => {
                        let v = verify(&problem, &outcome.solution);
                        assert!(
                            v.is_empty(),
                            "seed {seed} {algorithm:?} alpha {alpha}: {v:#?}"
                        );
                        assert_eq!(
                            outcome.solution.stats["nodes_expanded"],
                            outcome.stats.expanded
                        );
                        let (bound, makespan) = (
                            outcome.stats.lower_bound,
                            outcome.solution.makespan.unwrap(),
                        );
                        assert!(
                            bound <= makespan + 1e-9 * makespan,
                            "seed {seed}: {bound} > {makespan}"
                        );
                        assert!(bound >= outcome.stats.makespan_best);
                        above_best += usize::from(bound > outcome.stats.makespan_best);
                        solved += 1;
                    }
                    Status::Limit => {
                        assert!(outcome.solution.tasks.is_none());
                        assert_eq!(outcome.solution.status, Status::Limit);
                        limited += 1;
                    }
                    Status::Infeasible | Status::Incomplete => panic!(
                        "seed {seed}: random problems are feasible and the search is complete: {:?}",
                        outcome.reason
                    ),
                }
            }
        }
    }
    eprintln!("solved {solved}, limit {limited}; lower bound above sigma_best in {above_best}");
    // Of the full 1200 runs, at least 900.
    assert!(
        solved * 4 >= 3 * 6 * n as usize,
        "only {solved} runs solved"
    );
    assert!(
        above_best * 2 >= solved,
        "travel raised the bound in only {above_best}"
    );
}

/// Two fires: fire-1 needs water 15 (trucks carry 10: two trucks), fire-2
/// needs water 5 (one truck). A drone (camera) must photograph. The only
/// minimal coalitions: fire-1 = both trucks, photo = the drone.
#[test]
fn hand_worked_coalitions() {
    let p = parse(serde_json::json!({
        "format": "itags-problem/1", "name": "fires", "traits": ["water", "camera"], "map": "open",
        "species": [
            {"name": "truck", "traits": {"water": 10}, "speed": 1, "space": "ground"},
            {"name": "drone", "traits": {"camera": 1}, "speed": 5, "space": "air"}
        ],
        "robots": [
            {"name": "t1", "species": "truck", "at": [0, 0]},
            {"name": "t2", "species": "truck", "at": [10, 0]},
            {"name": "d1", "species": "drone", "at": [0, 10]}
        ],
        "tasks": [
            {"name": "fire-1", "requires": {"water": 15}, "duration": 10, "from": [5, 0]},
            {"name": "photo", "requires": {"camera": 1}, "duration": 2, "from": [5, 5]}
        ]
    }));
    for algorithm in [Algorithm::Itags, Algorithm::Sequential] {
        for alpha in [0.0, 0.5, 1.0] {
            let outcome = Solver::new(
                &p,
                SolveOptions {
                    algorithm,
                    alpha,
                    planner: PlannerKind::Straight,
                    ..SolveOptions::default()
                },
            )
            .solve();
            assert_eq!(outcome.status, Status::Solved);
            let a = outcome.solution.allocation.clone().unwrap();
            assert_eq!(a["fire-1"], ["t1", "t2"]);
            assert_eq!(a["photo"], ["d1"]);
            // Both trucks need 5 s to reach (5, 0): fire [5, 15]. The drone
            // flies sqrt(50) / 5 s to (5, 5): photo [1.414.., 3.414..].
            assert!((outcome.solution.makespan.unwrap() - 15.0).abs() < 1e-9);
            assert!(verify(&p, &outcome.solution).is_empty());
        }
    }
}

/// With alpha = 1 the search looks at makespans only. A task that either a
/// far fast robot or a near slow one can do alone: ITAGS with NSQ picks the
/// coalition that finishes first, and so does APR alone, whose tie (both
/// children meet the task) goes to the least makespan.
#[test]
fn nsq_prefers_the_shorter_schedule() {
    let p = parse(serde_json::json!({
        "format": "itags-problem/1", "name": "pick", "traits": ["lift"], "map": "open",
        "species": [
            {"name": "slow", "traits": {"lift": 1}, "speed": 1, "space": "ground"},
            {"name": "fast", "traits": {"lift": 1}, "speed": 10, "space": "ground"}
        ],
        "robots": [
            {"name": "a-slow", "species": "slow", "at": [0, 0]},
            {"name": "b-fast", "species": "fast", "at": [0, 0]}
        ],
        "tasks": [{"name": "lift", "requires": {"lift": 1}, "duration": 1, "from": [100, 0]}]
    }));
    let run = |alpha: f64| {
        Solver::new(
            &p,
            SolveOptions {
                alpha,
                planner: PlannerKind::Straight,
                ..SolveOptions::default()
            },
        )
        .solve()
    };
    let nsq = run(1.0);
    // b-fast: 100 / 10 = 10 s of travel, lift [10, 11].
    assert_eq!(nsq.solution.allocation.unwrap()["lift"], ["b-fast"]);
    assert_eq!(nsq.solution.makespan, Some(11.0));
    // APR alone ties both children at 0; the first generated (a-slow)
    // would end at 101 s.
    let apr = run(0.0);
    assert_eq!(apr.solution.allocation.unwrap()["lift"], ["b-fast"]);
    assert_eq!(apr.solution.makespan, Some(11.0));
}

#[test]
fn unreachable_tasks_are_infeasible_before_any_search() {
    for (need, words) in [
        (5.0, "needs water 5, but"),
        // Not 324 digits.
        (5e-324, "needs water 5e-324, but"),
    ] {
        let outcome = Solver::new(&walled(need), SolveOptions::default()).solve();
        assert_eq!(outcome.status, Status::Infeasible);
        let reason = outcome.reason.clone().unwrap();
        let whole = format!("task \"fire\" {words} the robots that can reach it have only 0");
        assert!(reason.contains(&whole), "{reason}");
        assert_eq!(outcome.stats.expanded, 0);
        assert_eq!(outcome.solution.status, Status::Infeasible);
    }
}

/// The only robot with water starts outside a walled yard holding a fire
/// that needs `need` water.
fn walled(need: f64) -> Problem {
    parse(serde_json::json!({
        "format": "itags-problem/1", "name": "walled", "traits": ["water"],
        "map": {"bounds": {"min": [0, 0], "max": [20, 20]}, "obstacles": [
            {"name": "south", "polygon": [[5, 5], [15, 5], [15, 6], [5, 6]], "blocks": ["ground"]},
            {"name": "north", "polygon": [[5, 14], [15, 14], [15, 15], [5, 15]], "blocks": ["ground"]},
            {"name": "west", "polygon": [[5, 6], [6, 6], [6, 14], [5, 14]], "blocks": ["ground"]},
            {"name": "east", "polygon": [[14, 6], [15, 6], [15, 14], [14, 14]], "blocks": ["ground"]}
        ]},
        "species": [{"name": "truck", "traits": {"water": 10}, "speed": 1, "radius": 0.5, "space": "ground"}],
        "robots": [{"name": "t1", "species": "truck", "at": [1, 1]}],
        "tasks": [{"name": "fire", "requires": {"water": need}, "duration": 10, "from": [10, 10]}]
    }))
}

/// With straight lines a robot may reach a task only by way of another: the
/// check before the search must see that detour, not call it infeasible.
#[test]
fn straight_lines_reach_a_task_by_way_of_another() {
    // A wall at x 4..6, y -1..1 stands between the truck at (0, 0) and the
    // fire at (10, 0); the survey at (5, 5) is in sight of both.
    let p = parse(serde_json::json!({
        "format": "itags-problem/1", "name": "detour", "traits": ["water"],
        "map": {"bounds": {"min": [-2, -3], "max": [12, 8]}, "obstacles": [
            {"name": "wall", "polygon": [[4, -1], [6, -1], [6, 1], [4, 1]], "blocks": ["ground"]}
        ]},
        "species": [{"name": "truck", "traits": {"water": 10}, "speed": 1, "radius": 0, "space": "ground"}],
        "robots": [{"name": "t1", "species": "truck", "at": [0, 0]}],
        "tasks": [
            {"name": "survey", "requires": {"water": 1}, "duration": 1, "from": [5, 5]},
            {"name": "fire", "requires": {"water": 5}, "duration": 10, "from": [10, 0]}
        ]
    }));
    let straight = SolveOptions {
        planner: PlannerKind::Straight,
        ..SolveOptions::default()
    };
    let outcome = Solver::new(&p, straight).solve();
    assert_eq!(outcome.status, Status::Solved, "{:?}", outcome.reason);
    assert!(verify(&p, &outcome.solution).is_empty());
    // Survey first: sqrt(50) there, 1 s, sqrt(50) on to the fire, 10 s.
    let expected = 2.0 * 50f64.sqrt() + 11.0;
    assert!((outcome.solution.makespan.unwrap() - expected).abs() < 1e-9);
}

#[test]
fn limits_end_the_run_with_a_status() {
    let params = RandomProblem {
        robots: 8,
        tasks: 12,
        cells: 0,
        ..RandomProblem::default()
    };
    let (p, _) = Problem::from_file(&params.generate(3), None).unwrap();
    let outcome = Solver::new(
        &p,
        SolveOptions {
            alpha: 1.0,
            node_limit: Some(5),
            ..SolveOptions::default()
        },
    )
    .solve();
    assert_eq!(outcome.status, Status::Limit);
    assert_eq!(outcome.stats.expanded, 5);
    assert!(outcome.reason.unwrap().contains("node limit"));
    let outcome = Solver::new(
        &p,
        SolveOptions {
            alpha: 1.0,
            time_limit: Some(Duration::from_millis(1)),
            ..SolveOptions::default()
        },
    )
    .solve();
    assert!(matches!(outcome.status, Status::Limit | Status::Solved));
    let outcome = Solver::new(
        &p,
        SolveOptions {
            alpha: 1.0,
            open_limit: Some(10),
            ..SolveOptions::default()
        },
    )
    .solve();
    assert_eq!(outcome.status, Status::Limit);
    assert!(outcome.reason.unwrap().contains("open list"));

    // The memory limit: a run of 20 expansions peaks at `full` bytes; half
    // of that ends the run early, just after the estimate crosses it.
    // Without the greedy dive, whose nodes are not the search's memory.
    let with = |node_limit, memory_limit| SolveOptions {
        alpha: 1.0,
        node_limit,
        memory_limit,
        dive: false,
        ..SolveOptions::default()
    };
    let full = Solver::new(&p, with(Some(20), None)).solve().stats;
    // A waiting node is 40 bytes (key, number, mismatch, parent, task,
    // robot) and a seen allocation 29 (its hash and origin in the table);
    // each of the 20 expanded nodes keeps its allocation (12 tasks x 1
    // word) and schedule (12 starts, ends and order entries), about 420
    // bytes. So about 35 bytes per node, far below the 11 KB a node took
    // when each held its allocation and schedule.
    let expanded_bytes = 20.0 * 420.0;
    let per_node =
        (full.memory_peak as f64 - expanded_bytes) / (full.open_peak + full.generated) as f64;
    assert!(
        (30.0..45.0).contains(&per_node),
        "{per_node} bytes per node"
    );
    let half = Solver::new(&p, with(Some(20), Some(full.memory_peak / 2))).solve();
    assert_eq!(half.status, Status::Limit);
    let why = half.reason.unwrap();
    assert!(why.contains("memory limit of"), "{why}");
    assert!(half.stats.expanded < 20);
    assert!(half.stats.memory_peak > full.memory_peak / 2);
    assert!(half.stats.memory_peak <= full.memory_peak);
    assert!(why.contains("the search holds"), "{why}");

    // The resident limit: this test process holds far more than 1 MiB, so
    // the run ends before its first expansion, naming the process's memory
    // and what the expansion could take.
    if cfg!(target_os = "linux") {
        let tight = SolveOptions {
            resident_limit: Some(1 << 20),
            ..with(Some(20), None)
        };
        let r = Solver::new(&p, tight).solve();
        assert_eq!(r.status, Status::Limit);
        assert_eq!(r.stats.expanded, 0);
        let why = r.reason.unwrap();
        assert!(
            why.contains("memory limit of 1.0 MiB reached: the process holds"),
            "{why}"
        );
        assert!(why.contains("the next expansion may take"), "{why}");
        // And a roomy one changes nothing.
        let roomy = SolveOptions {
            resident_limit: Some(1 << 40),
            ..with(Some(20), None)
        };
        assert_eq!(Solver::new(&p, roomy).solve().stats.expanded, full.expanded);
    }
}

#[test]
fn same_result_whatever_the_number_of_threads() {
    let params = RandomProblem {
        robots: 6,
        tasks: 10,
        cells: 6,
        building_density: 0.3,
        ..RandomProblem::default()
    };
    let (p, _) = Problem::from_file(&params.generate(9), None).unwrap();
    for evaluate in [Evaluate::All, Evaluate::Best(3)] {
        let one = same_result_run(&p, evaluate, 1);
        assert_eq!(one, same_result_run(&p, evaluate, 2));
        assert_eq!(one, same_result_run(&p, evaluate, 3));
        assert!(one.contains("\"status\": \"solved\""));
    }
}

/// The solution file of one run on `threads` threads, without its timings.
fn same_result_run(p: &Problem, evaluate: Evaluate, threads: usize) -> String {
    {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut o = Solver::new(
                p,
                SolveOptions {
                    alpha: 0.5,
                    evaluate,
                    ..SolveOptions::default()
                },
            )
            .solve();
            for key in [
                "seconds",
                "allocation_seconds",
                "scheduling_seconds",
                "motion_seconds",
            ] {
                o.solution.stats.remove(key);
            }
            itags::problem::to_pretty_json(&o.solution)
        })
    }
}

/// Deferred evaluation (children keyed on an estimate, scheduled when
/// popped) on many random problems: every solution verifies, the search
/// stays complete, it schedules fewer children than the paper's algorithm,
/// and when every child fits in the batch it is the paper's algorithm.
#[test]
fn deferred_evaluation_on_random_problems() {
    let (mut runs, mut solved, mut solved_all) = (0, 0, 0);
    let (mut estimated, mut fewer, mut compared) = (0, 0, 0);
    let n = common::sweep(120);
    for seed in 0..n {
        let problem = common::random_problem(7000 + seed, 3..8, 2..9);
        let alpha = [0.5, 0.75][seed as usize % 2];
        let run = |evaluate| {
            let options = SolveOptions {
                alpha,
                evaluate,
                seed,
                node_limit: Some(3000),
                ..SolveOptions::default()
            };
            Solver::new(&problem, options).solve()
        };
        let all = run(Evaluate::All);
        assert_eq!(all.stats.estimated, 0);
        if all.status != Status::Solved {
            assert_eq!(all.status, Status::Limit, "seed {seed}: {:?}", all.reason);
            continue;
        }
        solved_all += 1;
        // A batch larger than any expansion: exactly the paper's algorithm.
        let big = run(Evaluate::Best(1 << 20));
        assert_eq!(big.allocation, all.allocation, "seed {seed}");
        assert_eq!(big.schedule, all.schedule, "seed {seed}");
        assert_eq!(big.stats.evaluated, all.stats.evaluated);
        for k in [0, 2] {
            let o = run(Evaluate::Best(k));
            runs += 1;
            if o.status == Status::Limit {
                continue;
            }
            assert_eq!(
                o.status,
                Status::Solved,
                "seed {seed}, best {k}: {:?}",
                o.reason
            );
            let v = verify(&problem, &o.solution);
            assert!(v.is_empty(), "seed {seed}, best {k}: {v:#?}");
            assert_eq!(o.solution.stats["evaluate"], k as u64);
            assert_eq!(o.solution.stats["nodes_estimated"], o.stats.estimated);
            solved += 1;
            estimated += u64::from(o.stats.estimated > 0);
            if all.stats.generated > all.stats.expanded * 2 {
                compared += 1;
                fewer += u64::from(o.stats.evaluated < all.stats.evaluated);
            }
        }
    }
    eprintln!(
        "paper's algorithm solved {solved_all}; deferred {solved} of {runs}, {estimated} with estimates; fewer evaluations in {fewer} of {compared}"
    );
    // Of the full 120, at least 100.
    assert!(solved_all * 6 >= n * 5, "only {solved_all} solved");
    assert!(
        solved * 100 >= runs * 95,
        "deferred solved only {solved} of {runs}"
    );
    assert!(estimated * 10 >= solved * 8, "{estimated} of {solved}");
    assert!(
        fewer * 10 >= compared * 8,
        "fewer evaluations in only {fewer} of {compared}"
    );
}

/// A planner of the user's own: on an open map, every move goes by a
/// waypoint 3 m to the left of the segment's midpoint (a "detour"), so each
/// leg of length d takes 2 * sqrt((d/2)^2 + 9) instead of d.
struct Detour {
    calls: std::sync::Arc<std::sync::atomic::AtomicUsize>,
}

impl itags::SpacePlanner for Detour {
    fn plan(
        &self,
        from: itags::geometry::Point,
        to: itags::geometry::Point,
    ) -> Result<Vec<itags::geometry::Point>, itags::MotionError> {
        self.calls
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        if from == to {
            return Ok(vec![from]);
        }
        let (dx, dy) = (to.x - from.x, to.y - from.y);
        let d = (dx * dx + dy * dy).sqrt();
        let mid = itags::geometry::Point::new(
            (from.x + to.x) / 2.0 - 3.0 * dy / d,
            (from.y + to.y) / 2.0 + 3.0 * dx / d,
        );
        Ok(vec![from, mid, to])
    }
}

#[test]
fn a_planner_of_the_users_own_plugs_into_motion_and_the_solver() {
    use itags::motion::Motion;
    // One robot at the origin, one task 8 m east taking 10 s, speed 1.
    let p = parse(serde_json::json!({
        "format": "itags-problem/1", "name": "detour", "traits": ["t"], "map": "open",
        "species": [{"name": "s", "traits": {"t": 1}, "speed": 1, "space": "ground"}],
        "robots": [{"name": "r", "species": "s", "at": [0, 0]}],
        "tasks": [{"name": "a", "requires": {"t": 1}, "duration": 10, "from": [8, 0]}],
    }));
    let calls = std::sync::Arc::new(std::sync::atomic::AtomicUsize::new(0));
    let motion = Motion::with_planner(&p, 0, |_space, _seed, _area| {
        Box::new(Detour {
            calls: calls.clone(),
        })
    });
    let (start, site) = (p.robots()[0].at.point, p.tasks()[0].from.point);
    // By hand: 2 * sqrt(4^2 + 3^2) = 10 instead of the straight 8.
    let length = motion
        .length(itags::problem::SpeciesId(0), start, site)
        .unwrap();
    assert!((length - 10.0).abs() < 1e-12, "{length}");
    let before = calls.load(std::sync::atomic::Ordering::Relaxed);
    motion
        .length(itags::problem::SpeciesId(0), site, start)
        .unwrap();
    assert_eq!(
        calls.load(std::sync::atomic::Ordering::Relaxed),
        before,
        "memoised"
    );

    for algorithm in [Algorithm::Itags, Algorithm::Sequential, Algorithm::Cfla2] {
        let options = SolveOptions {
            algorithm,
            ..SolveOptions::default()
        };
        let outcome = Solver::new(&p, options).with_motion(&motion).solve();
        assert_eq!(outcome.status, Status::Solved, "{algorithm}");
        // 10 s of detour, then 10 s of work (baselines in whole 1 s steps).
        assert_eq!(outcome.solution.makespan, Some(20.0), "{algorithm}");
        let plan = &outcome.solution.robots.as_ref().unwrap()[0].legs[0];
        assert_eq!(plan.path.len(), 3, "{algorithm}: the detour's waypoint");
        assert!(verify(&p, &outcome.solution).is_empty(), "{algorithm}");
    }
    // The built-in straight planner takes the straight 8 m.
    let straight = SolveOptions {
        planner: PlannerKind::Straight,
        ..SolveOptions::default()
    };
    let outcome = Solver::new(&p, straight).solve();
    assert_eq!(outcome.solution.makespan, Some(18.0));
}

/// `improve`: on many random problems the improved solution verifies, is
/// never worse than the first, is strictly better whenever it counts an
/// improvement, and (when it finished before its time) is the same run to
/// run.
#[test]
fn improvement_on_random_problems() {
    let (mut runs, mut improved, mut gained, mut converged) = (0, 0, 0.0f64, 0);
    let n = common::sweep(60);
    for seed in 0..n {
        let problem = common::random_problem(9000 + seed, 3..7, 3..9);
        let options = SolveOptions {
            alpha: [0.0, 0.5][seed as usize % 2],
            improve: Some(Duration::from_millis(200)),
            seed,
            ..SolveOptions::default()
        };
        let first = Solver::new(
            &problem,
            SolveOptions {
                improve: None,
                ..options.clone()
            },
        )
        .solve();
        if first.status != Status::Solved {
            continue;
        }
        assert!(first.stats.improvement.is_none());
        assert!(!first.solution.stats.contains_key("first_makespan"));
        let o = Solver::new(&problem, options.clone()).solve();
        assert_eq!(o.status, Status::Solved, "seed {seed}");
        let v = verify(&problem, &o.solution);
        assert!(v.is_empty(), "seed {seed}: {v:#?}");
        let i = o.stats.improvement.clone().expect("improvement stats");
        let (before, after) = (
            first.solution.makespan.unwrap(),
            o.solution.makespan.unwrap(),
        );
        assert_eq!(i.first_makespan, before, "seed {seed}");
        // The budget is no limit: nothing stopped it.
        assert!(o.stats.stopped_by.is_none());
        if i.improvements > 0 {
            assert!(after < before, "seed {seed}: {after} !< {before}");
            assert!(i.last_improvement_seconds.is_some());
            improved += 1;
            gained = gained.max(1.0 - after / before);
        } else {
            assert_eq!(after, before);
            assert_eq!(o.allocation, first.allocation);
        }
        assert!(after >= o.stats.lower_bound * (1.0 - 1e-9));
        assert_eq!(o.solution.stats["improvements"], i.improvements);
        if i.improve_converged {
            // Finished: nothing depended on the clock.
            let again = Solver::new(&problem, options).solve();
            assert_eq!(again.allocation, o.allocation, "seed {seed}");
            assert_eq!(again.solution.makespan, o.solution.makespan);
            converged += 1;
        }
        runs += 1;
    }
    eprintln!(
        "{runs} runs, {improved} improved, best gain {:.1} %, {converged} finished early",
        100.0 * gained
    );
    // Of the full 60, at least 45.
    assert!(runs * 4 >= n * 3, "only {runs} solved");
    assert!(
        improved * 10 >= runs * 3,
        "only {improved} of {runs} improved"
    );
}

/// A budget that is up at once leaves the first solution as it was.
#[test]
fn an_improvement_budget_that_is_up_at_once() {
    let problem = common::random_problem(3, 4..5, 6..7);
    let plain = Solver::new(&problem, SolveOptions::default()).solve();
    let options = SolveOptions {
        improve: Some(Duration::from_nanos(1)),
        ..SolveOptions::default()
    };
    let o = Solver::new(&problem, options).solve();
    assert_eq!(o.status, Status::Solved);
    assert_eq!(o.allocation, plain.allocation);
    assert_eq!(o.solution.makespan, plain.solution.makespan);
    let i = o.stats.improvement.expect("improvement stats");
    assert_eq!((i.improvements, i.improve_converged), (0, false));
    // The budget is not a limit: no stopped_by.
    assert!(o.stats.stopped_by.is_none());
}
