//! The scheduler on cases worked out by hand, and against the optimum over
//! every task order on many random small instances.

use crate::common;

use itags::domain::random::{RandomProblem, random_allocation};
use itags::motion::{Motion, PlannerKind};
use itags::problem::Allocation;
use itags::problem::{Problem, TaskId};
use itags::schedule::{Schedule, Scheduler, TabuParams, optimal_makespan};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

/// An open-map problem from compact lists: robots (name, speed, at), tasks
/// (name, duration, from, to), precedence and mutex by name. Every robot is
/// of its own species with trait `t` = 1; every task requires nothing, so
/// any coalition is allowed.
fn problem(
    robots: &[(&str, f64, [f64; 2])],
    tasks: &[(&str, f64, [f64; 2], [f64; 2])],
    prec: &[(&str, &str)],
    mutex: &[(&str, &str)],
) -> Problem {
    let species: Vec<_> = robots
        .iter()
        .map(|(n, speed, _)| serde_json::json!({"name": format!("s-{n}"), "traits": {"t": 1}, "speed": speed, "space": "ground"}))
        .collect();
    let robots: Vec<_> = robots
        .iter()
        .map(|(n, _, at)| serde_json::json!({"name": n, "species": format!("s-{n}"), "at": at}))
        .collect();
    let tasks: Vec<_> = tasks
        .iter()
        .map(|(n, d, from, to)| serde_json::json!({"name": n, "duration": d, "from": from, "to": to}))
        .collect();
    let v = serde_json::json!({
        "format": "itags-problem/1", "name": "hand", "traits": ["t"], "map": "open",
        "species": species, "robots": robots, "tasks": tasks, "precedence": prec, "mutex": mutex,
    });
    Problem::parse(&v.to_string(), None)
        .unwrap_or_else(|r| panic!("{}", r.render(None)))
        .0
}

fn alloc(p: &Problem, pairs: &[(&str, &str)]) -> Allocation {
    let mut a = Allocation::for_problem(p);
    for (t, r) in pairs {
        a.assign(p.task_by_name(t).unwrap(), p.robot_by_name(r).unwrap());
    }
    a
}

fn run(p: &Problem, pairs: &[(&str, &str)]) -> Schedule {
    let motion = Motion::new(p, PlannerKind::Straight, 0);
    let s = Scheduler::new(p, &motion, TabuParams::default());
    let a = alloc(p, pairs);
    let schedule = s.schedule(&a).unwrap();
    // The enumeration of every order agrees.
    assert!((optimal_makespan(&s, &a).unwrap() - schedule.makespan).abs() < 1e-9);
    schedule
}

fn times(p: &Problem, s: &Schedule, task: &str) -> (f64, f64) {
    let t = p.task_by_name(task).unwrap().index();
    (s.start[t], s.end[t])
}

#[test]
fn precedence_chain() {
    // A (r1, 10 s) -> B (r2, 5 s) -> C (r1, 2 s), all at the origin where the
    // robots start: A [0, 10], B [10, 15], C [15, 17]; r1 waits for B.
    let o = [0.0, 0.0];
    let p = problem(
        &[("r1", 1.0, o), ("r2", 1.0, o)],
        &[("A", 10.0, o, o), ("B", 5.0, o, o), ("C", 2.0, o, o)],
        &[("A", "B"), ("B", "C")],
        &[],
    );
    let s = run(&p, &[("A", "r1"), ("B", "r2"), ("C", "r1")]);
    assert_eq!(
        (times(&p, &s, "A"), times(&p, &s, "B"), times(&p, &s, "C")),
        ((0.0, 10.0), (10.0, 15.0), (15.0, 17.0))
    );
    assert_eq!(s.makespan, 17.0);
}

#[test]
fn two_robots_share_a_task() {
    // T at (3, 4), 5 s. r1 (speed 1) arrives at 5, r2 (speed 5) at 1: the
    // task starts when the last member arrives, 5, and ends at 10.
    let p = problem(
        &[("r1", 1.0, [0.0, 0.0]), ("r2", 5.0, [0.0, 0.0])],
        &[("T", 5.0, [3.0, 4.0], [3.0, 4.0])],
        &[],
        &[],
    );
    let s = run(&p, &[("T", "r1"), ("T", "r2")]);
    assert_eq!(times(&p, &s, "T"), (5.0, 10.0));
}

#[test]
fn one_robot_two_tasks_either_order() {
    // r at the origin, speed 1; A at (10, 0), B at (20, 0), 1 s each.
    // A then B: A [10, 11], B [21, 22]. B then A: B [20, 21], A [31, 32].
    let tasks = [
        ("A", 1.0, [10.0, 0.0], [10.0, 0.0]),
        ("B", 1.0, [20.0, 0.0], [20.0, 0.0]),
    ];
    let p = problem(&[("r", 1.0, [0.0, 0.0])], &tasks, &[], &[]);
    let s = run(&p, &[("A", "r"), ("B", "r")]);
    assert_eq!(
        (times(&p, &s, "A"), times(&p, &s, "B")),
        ((10.0, 11.0), (21.0, 22.0))
    );
    // Precedence B -> A forces the other order.
    let p = problem(&[("r", 1.0, [0.0, 0.0])], &tasks, &[("B", "A")], &[]);
    let s = run(&p, &[("A", "r"), ("B", "r")]);
    assert_eq!(
        (times(&p, &s, "B"), times(&p, &s, "A")),
        ((20.0, 21.0), (31.0, 32.0))
    );
}

#[test]
fn mutex_pair() {
    // A at the origin (r1 there, 10 s); B at (6, 0) (r2 from the origin at
    // speed 1 arrives at 6, 4 s). A first: A [0, 10], B [10, 14] -> 14.
    // B first: B [6, 10], A [10, 20] -> 20. Without the mutex: 10.
    let robots = [("r1", 1.0, [0.0, 0.0]), ("r2", 1.0, [0.0, 0.0])];
    let tasks = [
        ("A", 10.0, [0.0, 0.0], [0.0, 0.0]),
        ("B", 4.0, [6.0, 0.0], [6.0, 0.0]),
    ];
    let p = problem(&robots, &tasks, &[], &[("A", "B")]);
    let s = run(&p, &[("A", "r1"), ("B", "r2")]);
    assert_eq!(
        (times(&p, &s, "A"), times(&p, &s, "B")),
        ((0.0, 10.0), (10.0, 14.0))
    );
    let p = problem(&robots, &tasks, &[], &[]);
    assert_eq!(run(&p, &[("A", "r1"), ("B", "r2")]).makespan, 10.0);
}

#[test]
fn travel_on_an_open_map() {
    // r at the origin, speed 2. A at (6, 8), 3 s; B at (6, 0), 0 s.
    // A first: 10 m = 5 s, A [5, 8], 8 m = 4 s, B [12, 12] -> 12.
    // B first: 6 m = 3 s, B [3, 3], 8 m = 4 s, A [7, 10] -> 10 (optimal).
    let p = problem(
        &[("r", 2.0, [0.0, 0.0])],
        &[
            ("A", 3.0, [6.0, 8.0], [6.0, 8.0]),
            ("B", 0.0, [6.0, 0.0], [6.0, 0.0]),
        ],
        &[],
        &[],
    );
    let s = run(&p, &[("A", "r"), ("B", "r")]);
    assert_eq!(
        (times(&p, &s, "B"), times(&p, &s, "A")),
        ((3.0, 3.0), (7.0, 10.0))
    );
}

#[test]
fn the_slowest_member_sets_the_execution_time() {
    // T carries something from (0, 0) to (0, 12), 2 s of work; r1 (speed 4)
    // needs 3 s, r2 (speed 2) 6 s: T [0, 2 + 6 = 8]. The milestone M (5 s,
    // no robot) follows T: [8, 13]. Then r1 does U at (0, 12), right there.
    let o = [0.0, 0.0];
    let p = problem(
        &[("r1", 4.0, o), ("r2", 2.0, o)],
        &[
            ("T", 2.0, o, [0.0, 12.0]),
            ("M", 5.0, o, o),
            ("U", 1.0, [0.0, 12.0], [0.0, 12.0]),
        ],
        &[("T", "M"), ("T", "U")],
        &[],
    );
    let s = run(&p, &[("T", "r1"), ("T", "r2"), ("U", "r1")]);
    assert_eq!(
        (times(&p, &s, "T"), times(&p, &s, "M"), times(&p, &s, "U")),
        ((0.0, 8.0), (8.0, 13.0), (8.0, 9.0))
    );
    assert_eq!(s.makespan, 13.0);
}

#[test]
fn reference_makespans_of_nsq() {
    // sigma_best: precedence only, durations only: A (10) -> B (5), C (2)
    // alone: 15. sigma_worst = 2 M z / w + sum of durations, with z the
    // points' box diagonal on an open map: box (0,0)-(3,4) -> 5; w = 1.
    let p = problem(
        &[("r1", 1.0, [0.0, 0.0]), ("r2", 2.0, [3.0, 4.0])],
        &[
            ("A", 10.0, [0.0, 0.0], [0.0, 0.0]),
            ("B", 5.0, [0.0, 0.0], [0.0, 0.0]),
            ("C", 2.0, [3.0, 4.0], [3.0, 4.0]),
        ],
        &[("A", "B")],
        &[],
    );
    let motion = Motion::new(&p, PlannerKind::Straight, 0);
    let s = Scheduler::new(&p, &motion, TabuParams::default());
    assert_eq!(s.best_makespan(), 15.0);
    assert_eq!(s.worst_makespan(), 2.0 * 3.0 * 5.0 / 1.0 + 17.0);
}

#[test]
fn tabu_against_every_order_on_random_instances() {
    let (mut matches, mut total, mut worst) = (0, 0, 1.0f64);
    let (mut child_matches, mut child_worst) = (0, 1.0f64);
    for seed in 0..150u64 {
        let mut rng = Pcg64Mcg::seed_from_u64(seed);
        let params = RandomProblem {
            robots: rng.gen_range(2..5),
            tasks: rng.gen_range(2..7),
            cells: 5,
            building_density: 0.3,
            precedence_density: 0.2,
            mutex_pairs: rng.gen_range(0..3),
            ..RandomProblem::default()
        };
        let (p, _) = Problem::from_file(&params.generate(seed), None).unwrap();
        let motion = Motion::new(&p, PlannerKind::Visibility, 0);
        let s = Scheduler::new(&p, &motion, TabuParams::default());
        let a = random_allocation(&p, seed);
        let (Ok(schedule), Ok(best)) = (s.schedule(&a), optimal_makespan(&s, &a)) else {
            continue; // unreachable points: nothing to compare
        };
        total += 1;
        assert!(
            schedule.makespan >= best - 1e-9,
            "tabu {} beats the optimum {best}",
            schedule.makespan
        );
        let ratio = if best > 0.0 {
            schedule.makespan / best
        } else {
            1.0
        };
        worst = worst.max(ratio);
        matches += usize::from(ratio < 1.0 + 1e-9);

        // Incremental: remove one member of some task, schedule that parent,
        // then add the member back through schedule_child.
        let with_members: Vec<usize> = (0..p.tasks().len())
            .filter(|&t| a.coalition(TaskId::from(t)).next().is_some())
            .collect();
        let Some(&t) = with_members.choose(&mut rng) else {
            continue;
        };
        let t = TaskId::from(t);
        let r = a.coalition(t).last().unwrap();
        let mut parent = Allocation::for_problem(&p);
        for x in 0..p.tasks().len() {
            for y in a.coalition(TaskId::from(x)) {
                if (TaskId::from(x), y) != (t, r) {
                    parent.assign(TaskId::from(x), y);
                }
            }
        }
        let parent_schedule = s.schedule(&parent).unwrap();
        let child = s.schedule_child(&parent, &parent_schedule, r, t).unwrap();
        let ratio = if best > 0.0 {
            child.makespan / best
        } else {
            1.0
        };
        assert!(child.makespan >= best - 1e-9);
        child_worst = child_worst.max(ratio);
        child_matches += usize::from(ratio < 1.0 + 1e-9);
    }
    eprintln!(
        "tabu = optimum on {matches}/{total} instances, worst ratio {worst:.4}; incremental = optimum on {child_matches}/{total}, worst {child_worst:.4}"
    );
    assert!(total >= 100, "only {total} instances compared");
    assert!(
        matches * 10 >= total * 9,
        "tabu matched the optimum on only {matches}/{total}"
    );
    assert!(
        worst <= 1.25 && child_worst <= 1.5,
        "worst ratios {worst}, {child_worst}"
    );
}

/// Every solution the scheduler writes passes the independent verifier: on
/// many random problems with obstacles, both exact and sampling planners,
/// from scratch and incrementally.
#[test]
fn every_schedule_passes_the_verifier() {
    use itags::schedule::solution::solution_file;
    use itags::solution::verify;
    let mut checked = 0;
    for seed in 0..200u64 {
        let mut rng = Pcg64Mcg::seed_from_u64(1000 + seed);
        let params = RandomProblem {
            robots: rng.gen_range(1..7),
            tasks: rng.gen_range(1..10),
            traits: rng.gen_range(1..4),
            cells: [0, 4, 6][seed as usize % 3],
            building_density: 0.3,
            precedence_density: 0.2,
            mutex_pairs: rng.gen_range(0..3),
            ..RandomProblem::default()
        };
        let (p, _) = Problem::from_file(&params.generate(seed), None).unwrap();
        let planner = if seed % 2 == 0 {
            PlannerKind::Visibility
        } else {
            PlannerKind::LazyPrm
        };
        let motion = Motion::new(&p, planner, seed);
        let s = Scheduler::new(&p, &motion, TabuParams::default());
        let a = random_allocation(&p, seed);
        let Ok(schedule) = s.schedule(&a) else {
            continue;
        };
        let file = solution_file(&p, &motion, &a, &schedule).unwrap();
        let violations = verify(&p, &file);
        assert!(violations.is_empty(), "seed {seed}: {violations:#?}");
        // The file round-trips through JSON unchanged.
        let text = itags::problem::to_pretty_json(&file);
        assert_eq!(
            serde_json::from_str::<itags::solution::SolutionFile>(&text).unwrap(),
            file
        );
        checked += 1;
        // A child schedule too: one more robot on the first task it is not on.
        let extra = (0..p.tasks().len()).map(TaskId::from).find_map(|t| {
            (0..p.robots().len())
                .map(itags::problem::RobotId::from)
                .find(|&r| !a.has(t, r))
                .map(|r| (t, r))
        });
        if let Some((t, r)) = extra {
            let child = s.schedule_child(&a, &schedule, r, t).unwrap();
            let file = solution_file(&p, &motion, &a.with(t, r), &child).unwrap();
            let violations = verify(&p, &file);
            assert!(violations.is_empty(), "seed {seed} child: {violations:#?}");
        }
    }
    assert!(checked >= 150, "only {checked} schedules checked");
}

#[test]
fn estimates_by_hand() {
    // r1 at the origin, r2 at (20, 0), speed 1; A at (10, 0), B at (20, 0),
    // 1 s each. The parent (A: r1, B: r2) has order [B, A]: B [0, 1],
    // A [10, 11], makespan 11.
    let tasks = [
        ("A", 1.0, [10.0, 0.0], [10.0, 0.0]),
        ("B", 1.0, [20.0, 0.0], [20.0, 0.0]),
    ];
    let robots = [("r1", 1.0, [0.0, 0.0]), ("r2", 1.0, [20.0, 0.0])];
    let p = problem(&robots, &tasks, &[], &[]);
    let motion = Motion::new(&p, PlannerKind::Straight, 0);
    let s = Scheduler::new(&p, &motion, TabuParams::default());
    let parent = alloc(&p, &[("A", "r1"), ("B", "r2")]);
    let schedule = s.schedule(&parent).unwrap();
    assert_eq!(schedule.makespan, 11.0);
    let prepared = s.prepare(&parent).unwrap();
    let estimates = prepared.estimator(&schedule).unwrap();
    let (a, b) = (p.task_by_name("A").unwrap(), p.task_by_name("B").unwrap());
    let (r1, r2) = (
        p.robot_by_name("r1").unwrap(),
        p.robot_by_name("r2").unwrap(),
    );
    // r2 onto A after B: it arrives at 1 + 10, so A [11, 12]; exact, and as
    // good as the child's own schedule.
    assert_eq!(estimates.makespan(r2, a).unwrap(), 12.0);
    assert_eq!(prepared.child(&schedule, r2, a, 0).unwrap().makespan, 12.0);
    // r1 onto B before A (the parent's order): B [20, 21], then back to A,
    // 10 s away: A [31, 32]. The child's own schedule does A first:
    // A [10, 11], B [21, 22]; the estimate is only an upper bound.
    assert_eq!(estimates.makespan(r1, b).unwrap(), 32.0);
    assert_eq!(prepared.child(&schedule, r1, b, 0).unwrap().makespan, 22.0);
    // A member already: the parent's makespan.
    assert_eq!(estimates.makespan(r1, a).unwrap(), 11.0);
}

/// The estimate of a child is exactly the larger of the parent's makespan
/// and the child's makespan under the parent's order (so it bounds what
/// scheduling the child gives): on many random problems, every child.
#[test]
fn estimates_against_the_parents_order_on_random_instances() {
    let (mut children, mut exact) = (0, 0);
    for seed in 0..200u64 {
        let p = common::random_problem(500 + seed, 2..6, 2..9);
        let motion = Motion::new(&p, PlannerKind::Visibility, 0);
        let s = Scheduler::new(&p, &motion, TabuParams::default());
        let a = random_allocation(&p, seed);
        let Ok(schedule) = s.schedule(&a) else {
            continue;
        };
        let prepared = s.prepare(&a).unwrap();
        let estimates = prepared.estimator(&schedule).unwrap();
        for t in (0..p.tasks().len()).map(TaskId::from) {
            for r in (0..p.robots().len()).map(itags::problem::RobotId::from) {
                if a.has(t, r) {
                    continue;
                }
                let child = a.with(t, r);
                let Ok(in_order) = s.prepare(&child).and_then(|c| c.improve(&schedule, 0)) else {
                    assert!(
                        estimates.makespan(r, t).is_err()
                            || prepared.child(&schedule, r, t, 0).is_err()
                    );
                    continue;
                };
                assert_eq!(in_order.order, schedule.order, "no tabu moves");
                let estimate = estimates.makespan(r, t).unwrap();
                let expected = schedule.makespan.max(in_order.makespan);
                assert!(
                    (estimate - expected).abs() <= 1e-9 * expected.max(1.0),
                    "seed {seed}, robot {r:?} on task {t:?}: estimate {estimate}, expected {expected}"
                );
                let scheduled = prepared.child(&schedule, r, t, 0).unwrap().makespan;
                assert!(scheduled <= estimate + 1e-9 * estimate.max(1.0));
                children += 1;
                exact += usize::from(scheduled >= estimate - 1e-9 * estimate.max(1.0));
            }
        }
    }
    eprintln!("estimate = scheduled makespan on {exact}/{children} children");
    assert!(children >= 1000, "only {children} children compared");
}

#[test]
fn lower_bound_by_hand() {
    // r1 (trait a, speed 1) at the origin, r2 (trait b, speed 2) at (30, 0).
    // A needs a, at (10, 0), 5 s; B needs a and b, from (20, 0) to
    // (20, 10), 1 s; A before B.
    let v = serde_json::json!({
        "format": "itags-problem/1", "name": "bound", "traits": ["a", "b"], "map": "open",
        "species": [
            {"name": "sa", "traits": {"a": 1}, "speed": 1, "space": "ground"},
            {"name": "sb", "traits": {"b": 1}, "speed": 2, "space": "ground"}],
        "robots": [
            {"name": "r1", "species": "sa", "at": [0, 0]},
            {"name": "r2", "species": "sb", "at": [30, 0]}],
        "tasks": [
            {"name": "A", "duration": 5, "from": [10, 0], "to": [10, 0], "requires": {"a": 1}},
            {"name": "B", "duration": 1, "from": [20, 0], "to": [20, 10], "requires": {"a": 1, "b": 1}}],
        "precedence": [["A", "B"]],
    });
    let (p, _) = Problem::parse(&v.to_string(), None).unwrap();
    // The critical path: A: r1 can be there at 10, so A ends at 15 at the
    // earliest. B: r1 reaches (20, 0) from its start at 20 at the earliest
    // (r2 at 5), then moving to (20, 10) takes r1 10 s (r2 5 s):
    // 20 + 1 + 10 = 31. The workload bound: r1 alone has a, so it does A
    // and B, B last (A before B): 10 to A, 5 at A, 10 from A's end to B,
    // B's 1 s and 10 s of moving: 36, the optimum (r1 goes on from A, so B
    // starts at 25 and ends at 36), which the bound's search reaches to
    // within its stopping tolerance.
    let bound = itags::schedule::lower_bound(&p);
    assert!((36.0 * (1.0 - 1e-6)..=36.0).contains(&bound), "{bound}");
    let outcome = itags::solve(&p, itags::SolveOptions::default());
    assert_eq!(outcome.solution.makespan, Some(36.0));
    assert_eq!(outcome.stats.lower_bound, bound);
    assert_eq!(outcome.solution.stats["lower_bound"], bound);
    // A baseline's answer carries it too.
    let options = itags::SolveOptions {
        algorithm: itags::Algorithm::Cfla2,
        ..itags::SolveOptions::default()
    };
    let outcome = itags::solve(&p, options);
    assert_eq!(outcome.solution.stats["lower_bound"], bound);
    assert!(outcome.solution.makespan.unwrap() >= 36.0);
}

/// An allocation's lower bound is at most the makespan of every order of
/// it and of every allocation with more robots, and at least the
/// problem's bound: on random problems.
#[test]
fn allocation_lower_bounds_on_random_instances() {
    let (mut checked, mut above) = (0, 0);
    for seed in 0..150u64 {
        let p = common::random_problem(800 + seed, 2..5, 2..7);
        let motion = Motion::new(&p, PlannerKind::Visibility, 0);
        let s = Scheduler::new(&p, &motion, TabuParams::default());
        let global = itags::schedule::lower_bound(&p);
        let empty = Allocation::for_problem(&p);
        assert!(s.prepare(&empty).unwrap().lower_bound() >= global);
        let a = random_allocation(&p, seed);
        let Ok(prepared) = s.prepare(&a) else {
            continue;
        };
        let bound = prepared.lower_bound();
        assert!(
            bound >= global * (1.0 - 1e-12),
            "seed {seed}: {bound} < {global}"
        );
        // More robots: every robot on the first task.
        let mut more = a.clone();
        for r in 0..p.robots().len() {
            more.assign(TaskId(0), itags::problem::RobotId::from(r));
        }
        for alloc in [&a, &more] {
            if let Ok(best) = optimal_makespan(&s, alloc) {
                assert!(
                    bound <= best * (1.0 + 1e-9),
                    "seed {seed}: {bound} > {best}"
                );
                checked += 1;
            }
        }
        above += usize::from(bound > global * (1.0 + 1e-9));
    }
    eprintln!("{checked} checked; above the problem's bound on {above}");
    assert!(
        checked >= 200 && above >= 50,
        "{checked} checked, {above} above"
    );
}

/// A deadline stops the tabu search, not the schedule: past it, the
/// scheduler returns the schedule of its first order, valid, and never
/// better than the improved one. (ITAGS_S once scheduled a 1003-task
/// allocation for 0.4 s after a 1 s time limit had passed.)
#[test]
fn a_past_deadline_stops_the_tabu_search_with_a_valid_schedule() {
    let mut improved = 0;
    for seed in 0..20u64 {
        let params = RandomProblem {
            robots: 2,
            tasks: 25,
            cells: 5,
            building_density: 0.3,
            precedence_density: 0.1,
            mutex_pairs: 2,
            ..RandomProblem::default()
        };
        let (p, _) = Problem::from_file(&params.generate(seed), None).unwrap();
        let motion = Motion::new(&p, PlannerKind::Visibility, 0);
        let a = random_allocation(&p, seed);
        let full = Scheduler::new(&p, &motion, TabuParams::default());
        let Ok(best) = full.schedule(&a) else {
            continue; // unreachable points
        };
        let past = Some(std::time::Instant::now());
        let cut = Scheduler::new(&p, &motion, TabuParams::default()).with_deadline(past);
        let first = cut.schedule(&a).unwrap();
        assert!(first.makespan >= best.makespan - 1e-9, "seed {seed}");
        improved += usize::from(first.makespan > best.makespan + 1e-9);
        let file = itags::schedule::solution::solution_file(&p, &motion, &a, &first).unwrap();
        let v = itags::verify(&p, &file);
        assert!(v.is_empty(), "seed {seed}: {v:#?}");
    }
    // The tabu search, when not cut, improved on the first order.
    assert!(improved >= 5, "only {improved} of 20 improved");
}
