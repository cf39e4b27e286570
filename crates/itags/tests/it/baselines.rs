//! The CFLA, CFLA2 and CCF baselines: hand-worked instances whose every
//! choice is traced step by step in the comments, an independent replay of
//! every run (complete or not) so that no task is reported complete that is
//! not, the verifier on every complete solution, and many generated
//! problems through all three.

use std::collections::BTreeMap;
use std::time::Duration;

use itags::baselines::{Baseline, BaselineOptions, BaselineRun, Trace, run};
use itags::domain::icra2021::Icra2021;
use itags::domain::random::RandomProblem;
use itags::motion::{Motion, PlannerKind};
use itags::problem::{Problem, RobotId, TaskId};
use itags::solution::Status;
use itags::solution::verify;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;
use serde_json::json;

fn parse(v: serde_json::Value) -> Problem {
    Problem::parse(&v.to_string(), None)
        .unwrap_or_else(|r| panic!("{}", r.render(None)))
        .0
}

fn solve(problem: &Problem, baseline: Baseline) -> BaselineRun {
    let result = run(problem, &BaselineOptions::new(baseline));
    replay(problem, &result, &BaselineOptions::new(baseline));
    result
}

/// Start, end and coalition (by name) of a task in the trace.
fn task(problem: &Problem, r: &BaselineRun, name: &str) -> (f64, f64, Vec<String>) {
    let t = problem.task_by_name(name).unwrap();
    let tt = &r.trace.tasks[t.index()];
    let names = tt
        .coalition
        .iter()
        .map(|&x| problem.robots()[x.index()].name.clone())
        .collect();
    (tt.start.unwrap(), tt.end.unwrap(), names)
}

fn names(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| s.to_string()).collect()
}

/// An independent check of a run's trace against the problem alone (and
/// path lengths from a fresh motion layer): every task reported complete
/// really is, every robot's trips chain up and are fast enough, and the
/// counts, status and file agree. Complete runs also go through the
/// verifier.
fn replay(problem: &Problem, r: &BaselineRun, options: &BaselineOptions) {
    let motion = Motion::new(problem, options.planner, options.seed);
    let Trace { tasks, trips } = &r.trace;
    let tol = |x: f64| 1e-6 * x.abs().max(1.0);
    let robot_name = |i: usize| problem.robots()[i].name.clone();
    let speed = |i: usize| problem.robot_species(RobotId::from(i)).speed;
    let species = |i: usize| problem.robots()[i].species;
    assert_eq!(tasks.len(), problem.tasks().len());
    let completed = tasks.iter().filter(|t| t.completed).count() as u64;
    assert_eq!(r.stats.tasks_completed, completed);
    assert_eq!(r.stats.tasks, problem.tasks().len() as u64);
    assert!(r.stats.tasks_allocated >= completed);
    assert_eq!(
        r.status == Status::Solved,
        completed == r.stats.tasks,
        "{:?}",
        r.reason
    );
    for (t, tt) in tasks.iter().enumerate() {
        let task = &problem.tasks()[t];
        if let (Some(s), Some(e)) = (tt.start, tt.end) {
            // Traits.
            for (u, trait_name) in problem.traits().iter().enumerate() {
                let need = problem.desired_traits().get(t, u);
                let have: f64 = tt
                    .coalition
                    .iter()
                    .map(|x| problem.robot_traits().get(x.index(), u))
                    .sum();
                assert!(
                    have >= need * (1.0 - 1e-9),
                    "task {}: {trait_name} {have} < {need}",
                    task.name
                );
            }
            // Execution time.
            if task.is_milestone() {
                assert!(tt.coalition.is_empty());
                assert!(
                    (e - s - task.duration).abs() <= tol(e),
                    "milestone {}",
                    task.name
                );
            } else {
                let mut exec = task.duration;
                for &x in &tt.coalition {
                    let l = motion
                        .length(species(x.index()), task.from.point, task.to.point)
                        .unwrap();
                    exec = exec.max(task.duration + l / speed(x.index()));
                }
                assert!(e >= s + exec - tol(e), "task {} too short", task.name);
            }
            // Precedence: a task starts only after its predecessors end.
            for &a in problem.network().predecessors(t) {
                let pa = &tasks[a];
                assert!(pa.completed || !tt.completed);
                assert!(
                    pa.end.is_some_and(|ea| s >= ea - tol(s)),
                    "task {} starts before {} ends",
                    task.name,
                    problem.tasks()[a].name
                );
            }
            // Every member came here by a trip that joined the task, and
            // counts as working on it.
            for &x in &tt.coalition {
                assert!(r.allocation.has(TaskId::from(t), x));
                let joined = trips[x.index()]
                    .iter()
                    .filter(|tr| tr.joined && tr.task == TaskId::from(t))
                    .count();
                assert_eq!(joined, 1, "{} in {}", robot_name(x.index()), task.name);
            }
        } else {
            assert!(!tt.completed && tt.coalition.is_empty());
        }
    }
    for &(a, b) in problem.mutex() {
        let (ta, tb) = (&tasks[a.index()], &tasks[b.index()]);
        if let (Some(sa), Some(ea), Some(sb), Some(eb)) = (ta.start, ta.end, tb.start, tb.end) {
            assert!(sb >= ea - tol(ea) || sa >= eb - tol(eb), "mutex overlap");
        }
    }
    for (i, robot_trips) in trips.iter().enumerate() {
        let mut at = problem.robots()[i].at.point;
        let mut free = 0.0f64;
        for trip in robot_trips {
            assert_eq!(trip.from, at, "robot {} jumps", robot_name(i));
            assert!(
                trip.depart >= free - tol(free),
                "robot {} leaves early",
                robot_name(i)
            );
            let l = motion.length(species(i), trip.from, trip.to).unwrap();
            assert!(
                trip.arrive - trip.depart >= l / speed(i) - tol(trip.arrive),
                "robot {} too fast",
                robot_name(i)
            );
            let (tt, task) = (
                &tasks[trip.task.index()],
                &problem.tasks()[trip.task.index()],
            );
            assert_eq!(trip.to, task.from.point);
            at = trip.to;
            free = trip.arrive;
            if trip.joined {
                assert!(tt.coalition.contains(&RobotId::from(i)));
                assert!(trip.arrive <= tt.start.unwrap() + tol(trip.arrive));
                at = task.to.point;
                free = tt.end.unwrap();
            }
        }
    }
    // The file.
    let stats = &r.solution.stats;
    assert_eq!(stats["tasks_completed"], json!(completed));
    assert_eq!(stats["algorithm"], json!(options.baseline.name()));
    match r.status {
        Status::Solved => {
            assert_eq!(r.solution.status, Status::Solved);
            assert!(r.reason.is_none());
            let v = verify(problem, &r.solution);
            assert!(v.is_empty(), "{}: {v:#?}", problem.name());
            let schedule = r.schedule.as_ref().unwrap();
            assert_eq!(r.solution.makespan, Some(schedule.makespan));
        }
        status => {
            assert_eq!(r.solution.status, status);
            assert!(r.solution.tasks.is_none() && r.solution.robots.is_none());
            assert!(r.reason.as_ref().is_some_and(|w| !w.is_empty()));
            assert!(r.schedule.is_none());
        }
    }
}

/// Open map, one trait; points on the x axis so distances are differences.
fn line_problem(
    name: &str,
    species: serde_json::Value,
    robots: serde_json::Value,
    tasks: serde_json::Value,
    precedence: serde_json::Value,
    mutex: serde_json::Value,
) -> Problem {
    parse(json!({
        "format": "itags-problem/1", "name": name, "traits": ["payload"], "map": "open",
        "species": species, "robots": robots, "tasks": tasks,
        "precedence": precedence, "mutex": mutex
    }))
}

/// big-1 (payload 4, speed 1) and small-1 (2, speed 1) at x = 0, fast-1 (2,
/// speed 2) at x = 10. heavy needs 4 at x = 4 for 10 s; light needs 2 at
/// x = 10, 5 s, then carries to x = 16; after needs 2 at x = 16 for 2 s and
/// follows light.
fn three_tasks() -> Problem {
    line_problem(
        "three-tasks",
        json!([
            {"name": "big", "traits": {"payload": 4}, "speed": 1, "space": "ground"},
            {"name": "small", "traits": {"payload": 2}, "speed": 1, "space": "ground"},
            {"name": "fast", "traits": {"payload": 2}, "speed": 2, "space": "ground"}
        ]),
        json!([
            {"name": "big-1", "species": "big", "at": [0, 0]},
            {"name": "small-1", "species": "small", "at": [0, 0]},
            {"name": "fast-1", "species": "fast", "at": [10, 0]}
        ]),
        json!([
            {"name": "heavy", "requires": {"payload": 4}, "duration": 10, "from": [4, 0]},
            {"name": "light", "requires": {"payload": 2}, "duration": 5, "from": [10, 0], "to": [16, 0]},
            {"name": "after", "requires": {"payload": 2}, "duration": 2, "from": [16, 0]}
        ]),
        json!([["light", "after"]]),
        json!([]),
    )
}

#[test]
fn cfla_look_ahead_picks_the_task_that_unlocks_another() {
    // Step 0, everyone free. ECF(heavy): size 1, only big-1 (4) meets 4:
    // arrives 4, exec 10, [4, 14]. ECF(light): size 1: big-1 or small-1
    // arrive 10 and take 5 + 6/1 = 11 (ends 21); fast-1 is there and takes
    // 5 + 6/2 = 8: [0, 8]. after is not available (light not done).
    // Degree(heavy) = 1 (light; after waits for light). Degree(light) = 2:
    // heavy, and after, whose predecessor light will be done.
    // -> light to fast-1, [0, 8].
    // Step 1: ECF(heavy) among big-1, small-1: big-1 arrives 1 + 4 = 5,
    // [5, 15]. -> heavy to big-1.
    // Step 2: nothing to allocate; next event: light ends at 8.
    // Step 8: after is available. ECF among small-1 (x = 0, arrives 24) and
    // fast-1 (at x = 16 already): fast-1, 2 s: [8, 10].
    // Everything done at step 15: makespan 15.
    let p = three_tasks();
    for baseline in [Baseline::Cfla, Baseline::Cfla2] {
        let r = solve(&p, baseline);
        assert_eq!(r.status, Status::Solved, "{:?}", r.reason);
        assert_eq!(task(&p, &r, "light"), (0.0, 8.0, names(&["fast-1"])));
        assert_eq!(task(&p, &r, "heavy"), (5.0, 15.0, names(&["big-1"])));
        assert_eq!(task(&p, &r, "after"), (8.0, 10.0, names(&["fast-1"])));
        assert_eq!(r.solution.makespan, Some(15.0));
        assert_eq!(r.stats.steps, 15);
        assert_eq!(r.stats.tasks_allocated, 3);
        // big-1 left at step 1 and waited at x = 4 from 5 s.
        let legs = &r.solution.robots.as_ref().unwrap()[0].legs;
        assert_eq!((legs[0].depart, legs[0].arrive), (1.0, 5.0));
    }
}

#[test]
fn ccf_sends_each_free_robot_to_the_nearest_task() {
    // Step 0: big-1 (x = 0): heavy (4 steps) before light (10) -> heavy,
    // arrives 4. small-1: heavy was taken this step -> light, arrives 10.
    // fast-1 (x = 10): both taken this step -> stays free.
    // Step 1: fast-1: heavy (3 steps) and light (0) both have a robot on
    // the way -> nearest, light: it is there, works alone (meets 2), so
    // light starts: 5 + 6/2 = 8 s, [1, 9].
    // Step 4: big-1 arrives, heavy starts: [4, 14].
    // Step 9: light ends; fast-1 free at x = 16; after is available and
    // there: [9, 11].
    // Step 10: small-1 reaches light, which has ended: a wasted trip. It
    // heads for the nearest task not complete: heavy and after are both 6
    // away, heavy has the lower index (arrives 16).
    // Step 11: after ends; fast-1 heads for heavy too (6 away, arrives 17).
    // Step 14: heavy ends; all done.
    let p = three_tasks();
    let r = solve(&p, Baseline::Ccf);
    assert_eq!(r.status, Status::Solved, "{:?}", r.reason);
    assert_eq!(task(&p, &r, "light"), (1.0, 9.0, names(&["fast-1"])));
    assert_eq!(task(&p, &r, "heavy"), (4.0, 14.0, names(&["big-1"])));
    assert_eq!(task(&p, &r, "after"), (9.0, 11.0, names(&["fast-1"])));
    assert_eq!(r.solution.makespan, Some(14.0));
    assert_eq!(r.stats.steps, 14);
    // small-1 went to light and to heavy for nothing and has no leg.
    let small: Vec<_> = r.trace.trips[1]
        .iter()
        .map(|t| (t.depart, t.arrive, t.task, t.joined))
        .collect();
    assert_eq!(
        small,
        vec![
            (0.0, 10.0, TaskId(1), false),
            (10.0, 16.0, TaskId(0), false)
        ]
    );
    assert!(r.solution.robots.as_ref().unwrap()[1].legs.is_empty());
    assert_eq!(r.trace.trips[2].len(), 3);
    // small-1 came to light too late to count as working on it.
    let light: Vec<RobotId> = r.allocation.coalition(TaskId(1)).collect();
    assert_eq!(light, vec![RobotId(2)]);
    assert_eq!(r.stats.tasks_allocated, 3);
}

/// r-1 at x = 0 and r-2 at x = 1, payload 2 each; long (x = 0, 10 s) and
/// then next (x = 2, 1 s) each need 2.
fn long_then_next() -> Problem {
    line_problem(
        "long-then-next",
        json!([{"name": "two", "traits": {"payload": 2}, "speed": 1, "space": "ground"}]),
        json!([
            {"name": "r-1", "species": "two", "at": [0, 0]},
            {"name": "r-2", "species": "two", "at": [1, 0]}
        ]),
        json!([
            {"name": "long", "requires": {"payload": 2}, "duration": 10, "from": [0, 0]},
            {"name": "next", "requires": {"payload": 2}, "duration": 1, "from": [2, 0]}
        ]),
        json!([["long", "next"]]),
        json!([]),
    )
}

#[test]
fn ccf_holds_a_robot_at_a_task_that_started_without_it() {
    // Step 0: r-1 is at long and starts it alone: [0, 10]. r-2: long was
    // taken this step, next is not available: free.
    // Step 1: r-2 heads for long (under way, the only task): arrives 2 and
    // is held there, outside the coalition, until long ends.
    // Step 10: both free at x = 0; r-1 takes next (arrives 12), r-2 finds
    // it taken this step. Step 11: r-2 heads for next (arrives 13).
    // Step 12: r-1 starts next alone: [12, 13]. Step 13: all done.
    let p = long_then_next();
    let r = solve(&p, Baseline::Ccf);
    assert_eq!(r.status, Status::Solved, "{:?}", r.reason);
    assert_eq!(task(&p, &r, "long"), (0.0, 10.0, names(&["r-1"])));
    assert_eq!(task(&p, &r, "next"), (12.0, 13.0, names(&["r-1"])));
    let held: Vec<_> = r.trace.trips[1]
        .iter()
        .map(|t| (t.depart, t.arrive, t.task, t.joined))
        .collect();
    assert_eq!(
        held,
        vec![(1.0, 2.0, TaskId(0), false), (11.0, 13.0, TaskId(1), false)]
    );
    // r-2 worked on long (held there) but not on next (came too late).
    let long: Vec<RobotId> = r.allocation.coalition(TaskId(0)).collect();
    assert_eq!(long, vec![RobotId(0), RobotId(1)]);
    assert_eq!(r.allocation.coalition(TaskId(1)).count(), 1);
    // CFLA, for contrast. Step 0: ECF(long) r-1 [0, 10] (r-2 would end at
    // 11). Step 10: ECF(next): r-2 (1 away) [11, 12] beats r-1 (2 away).
    let r = solve(&p, Baseline::Cfla);
    assert_eq!(task(&p, &r, "next"), (11.0, 12.0, names(&["r-2"])));
}

/// big-1 (payload 4) far away at x = 20, small-1 and small-2 (2 each) at
/// x = 0; lift needs 4 at x = 2 for 1 s.
fn one_lift() -> Problem {
    line_problem(
        "one-lift",
        json!([
            {"name": "big", "traits": {"payload": 4}, "speed": 1, "space": "ground"},
            {"name": "small", "traits": {"payload": 2}, "speed": 1, "space": "ground"}
        ]),
        json!([
            {"name": "big-1", "species": "big", "at": [20, 0]},
            {"name": "small-1", "species": "small", "at": [0, 0]},
            {"name": "small-2", "species": "small", "at": [0, 0]}
        ]),
        json!([{"name": "lift", "requires": {"payload": 4}, "duration": 1, "from": [2, 0]}]),
        json!([]),
        json!([]),
    )
}

#[test]
fn cfla_ecf_takes_the_smallest_coalition() {
    // ECF: size 1 first; big-1 alone meets 4: arrives 18, [18, 19]. The
    // pair of smalls (done by 3) is never looked at.
    let p = one_lift();
    let r = solve(&p, Baseline::Cfla);
    assert_eq!(r.status, Status::Solved);
    assert_eq!(task(&p, &r, "lift"), (18.0, 19.0, names(&["big-1"])));
    assert_eq!(r.stats.steps, 19);
}

#[test]
fn ccf_takes_one_robot_per_task_per_step() {
    // Step 0: big-1 takes lift (18 steps); the smalls find it taken this
    // step. Step 1: small-1 takes it (arrives 3). Step 2: small-2 (arrives
    // 4). Step 3: small-1 alone has 2 of 4: no work. Step 4: 2 + 2 = 4,
    // lift starts, 1 s: [4, 5]. big-1 is still on its way.
    let p = one_lift();
    let r = solve(&p, Baseline::Ccf);
    assert_eq!(r.status, Status::Solved);
    assert_eq!(
        task(&p, &r, "lift"),
        (4.0, 5.0, names(&["small-1", "small-2"]))
    );
    assert_eq!(r.stats.steps, 5);
    let robots = r.solution.robots.as_ref().unwrap();
    assert_eq!(
        (robots[1].legs[0].depart, robots[1].legs[0].arrive),
        (1.0, 3.0)
    );
    assert_eq!(
        (robots[2].legs[0].depart, robots[2].legs[0].arrive),
        (2.0, 4.0)
    );
    assert!(robots[0].legs.is_empty());
    assert_eq!(r.stats.tasks_allocated, 1);
}

/// Two robots of payload 2 at x = 0 and x = 10; west (x = 1) and east
/// (x = 9) each need 4 for 3 s.
fn two_heavy() -> Problem {
    line_problem(
        "two-heavy",
        json!([{"name": "half", "traits": {"payload": 2}, "speed": 1, "space": "ground"}]),
        json!([
            {"name": "h-1", "species": "half", "at": [0, 0]},
            {"name": "h-2", "species": "half", "at": [10, 0]}
        ]),
        json!([
            {"name": "west", "requires": {"payload": 4}, "duration": 3, "from": [1, 0]},
            {"name": "east", "requires": {"payload": 4}, "duration": 3, "from": [9, 0]}
        ]),
        json!([]),
        json!([]),
    )
}

#[test]
fn ccf_robots_get_stuck_on_tasks_they_cannot_do_alone() {
    // Step 0: h-1 takes west (1 step), h-2 east (1 step). Step 1: both
    // arrive, 2 of 4 each: no work. Step 2: nothing changed, nobody is
    // moving, nothing is running: stuck.
    let p = two_heavy();
    let r = solve(&p, Baseline::Ccf);
    assert_eq!(r.status, Status::Incomplete);
    assert_eq!(r.stats.steps, 2);
    assert_eq!((r.stats.tasks_allocated, r.stats.tasks_completed), (2, 0));
    let reason = r.reason.unwrap();
    assert!(reason.starts_with("0 of 2 tasks completed"), "{reason}");
    assert!(
        reason.contains("task \"west\": robots [\"h-1\"] wait at it with only payload 2 of 4"),
        "{reason}"
    );
    assert_eq!(r.solution.stats["share_completed"], json!(0.0));
    assert_eq!(r.solution.stats["share_allocated"], json!(1.0));
}

#[test]
fn a_reason_names_the_first_unfinished_tasks_and_counts_the_rest() {
    // two_heavy with 14 tasks: CCF's robots again wait at tasks they cannot
    // do alone, and all 14 stay unfinished.
    let tasks: Vec<_> = (0..14)
        .map(|i| json!({"name": format!("t-{i}"), "requires": {"payload": 4}, "duration": 3, "from": [1 + i % 9, 0]}))
        .collect();
    let p = line_problem(
        "fourteen-heavy",
        json!([{"name": "half", "traits": {"payload": 2}, "speed": 1, "space": "ground"}]),
        json!([
            {"name": "h-1", "species": "half", "at": [0, 0]},
            {"name": "h-2", "species": "half", "at": [10, 0]}
        ]),
        json!(tasks),
        json!([]),
        json!([]),
    );
    let r = solve(&p, Baseline::Ccf);
    assert_eq!((r.status, r.stats.tasks_completed), (Status::Incomplete, 0));
    let reason = r.reason.unwrap();
    assert!(reason.starts_with("0 of 14 tasks completed"), "{reason}");
    assert_eq!(
        reason.matches("task \"t-").count(),
        itags::baselines::UNFINISHED_LISTED,
        "{reason}"
    );
    assert!(
        reason.ends_with("; and 4 more unfinished tasks"),
        "{reason}"
    );
}

#[test]
fn cfla_sends_both_robots_to_one_task_then_the_other() {
    // Step 0: size 1 meets neither task; size 2 {h-1, h-2}: for west they
    // arrive 1 and 9, [9, 12]; for east 9 and 1, [9, 12]. Each leaves the
    // other completable (degree 1): tie, west. Step 1: nobody free. Step
    // 12: both at x = 1, 8 to east: [20, 23].
    let p = two_heavy();
    let r = solve(&p, Baseline::Cfla);
    assert_eq!(r.status, Status::Solved);
    assert_eq!(task(&p, &r, "west"), (9.0, 12.0, names(&["h-1", "h-2"])));
    assert_eq!(task(&p, &r, "east"), (20.0, 23.0, names(&["h-1", "h-2"])));
    assert_eq!(r.stats.steps, 23);
}

/// r-1 at x = 0, r-2 at x = 10, payload 1 each. a (x = 0, 4 s) and b
/// (x = 10, 2 s) are mutex; milestone m (3 s, nothing required) follows a,
/// and c (x = 5, 1 s) follows m.
fn mutex_and_milestone() -> Problem {
    line_problem(
        "mutex-milestone",
        json!([{"name": "one", "traits": {"payload": 1}, "speed": 1, "space": "ground"}]),
        json!([
            {"name": "r-1", "species": "one", "at": [0, 0]},
            {"name": "r-2", "species": "one", "at": [10, 0]}
        ]),
        json!([
            {"name": "a", "requires": {"payload": 1}, "duration": 4, "from": [0, 0]},
            {"name": "b", "requires": {"payload": 1}, "duration": 2, "from": [10, 0]},
            {"name": "m", "requires": {}, "duration": 3, "from": [5, 0]},
            {"name": "c", "requires": {"payload": 1}, "duration": 1, "from": [5, 0]}
        ]),
        json!([["a", "m"], ["m", "c"]]),
        json!([["a", "b"]]),
    )
}

#[test]
fn ccf_keeps_mutex_pairs_apart_and_runs_milestones() {
    // Step 0: r-1 is at a, r-2 at b (0 steps each), both meet their task.
    // a starts [0, 4]; b would overlap it and waits.
    // Step 4: a ends; m starts [4, 7]; r-1 (c not yet available) goes to
    // b, where r-2 waits (10 steps); b starts now: [4, 6].
    // Step 6: b ends, r-2 free; c waits for m. Step 7: m ends; r-2 takes
    // c (5 steps): arrives 12, [12, 13]. r-1's trip to b was wasted.
    let p = mutex_and_milestone();
    let r = solve(&p, Baseline::Ccf);
    assert_eq!(r.status, Status::Solved, "{:?}", r.reason);
    assert_eq!(task(&p, &r, "a"), (0.0, 4.0, names(&["r-1"])));
    assert_eq!(task(&p, &r, "b"), (4.0, 6.0, names(&["r-2"])));
    assert_eq!(task(&p, &r, "m"), (4.0, 7.0, vec![]));
    assert_eq!(task(&p, &r, "c"), (12.0, 13.0, names(&["r-2"])));
    assert_eq!(r.stats.steps, 13);
}

#[test]
fn cfla_keeps_mutex_pairs_apart_and_runs_milestones() {
    // Step 0: ECF(a) r-1 [0, 4]; ECF(b) r-2 [0, 2]. Degree(a) = 2 (b, and c
    // behind the milestone m that a unlocks); degree(b) = 1 (a). -> a.
    // Step 1: ECF(b): r-2, there at 1, but a holds [0, 4]: [4, 6].
    // Step 4: a ends, m runs [4, 7]. Step 7: c available; r-1 (x = 0) and
    // r-2 (x = 10) both arrive 12: tie, r-1: [12, 13].
    let p = mutex_and_milestone();
    let r = solve(&p, Baseline::Cfla);
    assert_eq!(r.status, Status::Solved, "{:?}", r.reason);
    assert_eq!(task(&p, &r, "a"), (0.0, 4.0, names(&["r-1"])));
    assert_eq!(task(&p, &r, "b"), (4.0, 6.0, names(&["r-2"])));
    assert_eq!(task(&p, &r, "m"), (4.0, 7.0, vec![]));
    assert_eq!(task(&p, &r, "c"), (12.0, 13.0, names(&["r-1"])));
    assert_eq!(r.stats.steps, 13);
}

#[test]
fn a_coarser_step_rounds_travel_and_work_up() {
    // Step of 4 s on one-lift with CFLA: big-1 needs 18 s = 4.5 steps -> 5
    // steps (20 s); the lift takes 1 s -> 1 step: [20, 24].
    let p = one_lift();
    let options = BaselineOptions {
        step: 4.0,
        ..BaselineOptions::new(Baseline::Cfla)
    };
    let r = run(&p, &options);
    replay(&p, &r, &options);
    assert_eq!(task(&p, &r, "lift"), (20.0, 24.0, names(&["big-1"])));
    assert_eq!(r.stats.steps, 6);
}

#[test]
fn unreachable_tasks_are_reported_not_reached() {
    // Two ground regions that do not touch: the robot stands in the left
    // one, far's point is in the right one.
    let p = parse(json!({
        "format": "itags-problem/1", "name": "islands", "traits": ["payload"],
        "map": {"bounds": {"min": [0, 0], "max": [30, 10]}, "obstacles": [],
                "regions": [{"polygon": [[0, 0], [10, 0], [10, 10], [0, 10]], "spaces": ["ground"]},
                            {"polygon": [[20, 0], [30, 0], [30, 10], [20, 10]], "spaces": ["ground"]}]},
        "species": [{"name": "s", "traits": {"payload": 1}, "speed": 1, "space": "ground"}],
        "robots": [{"name": "r", "species": "s", "at": [5, 5]}],
        "tasks": [{"name": "near", "requires": {"payload": 1}, "duration": 1, "from": [6, 5]},
                  {"name": "far", "requires": {"payload": 1}, "duration": 1, "from": [25, 5]}]
    }));
    for baseline in Baseline::ALL {
        let r = solve(&p, baseline);
        assert_eq!(r.status, Status::Incomplete, "{baseline:?}");
        assert_eq!(r.stats.tasks_completed, 1);
        let reason = r.reason.unwrap();
        let expected = match baseline {
            Baseline::Ccf => "task \"far\": robots [\"r\"] are free but cannot reach it",
            _ => "task \"far\": no robot can reach it from where the robots are",
        };
        assert!(reason.contains(expected), "{baseline:?}: {reason}");
        assert!(!reason.contains("\"near\""), "{reason}");
    }
}

#[test]
fn limits_and_bad_options_end_runs_cleanly() {
    let p = three_tasks();
    let options = BaselineOptions {
        time_limit: Some(Duration::ZERO),
        ..BaselineOptions::new(Baseline::Ccf)
    };
    let r = run(&p, &options);
    assert_eq!(r.status, Status::Limit);
    assert_eq!(r.solution.status, Status::Limit);
    replay(&p, &r, &options);
    // A tiny step: the same schedule, in a trillion steps.
    let options = BaselineOptions {
        step: 1e-9,
        ..BaselineOptions::new(Baseline::Ccf)
    };
    let r = run(&p, &options);
    replay(&p, &r, &options);
    assert!((r.solution.makespan.unwrap() - 14.0).abs() < 1e-9);
    assert!(r.stats.steps.abs_diff(14_000_000_000) <= 2);
    for step in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let options = BaselineOptions {
            step,
            ..BaselineOptions::default()
        };
        let r = run(&p, &options);
        assert_eq!(r.status, Status::Incomplete);
        assert!(r.reason.unwrap().contains("step must be a positive"));
    }
}

#[test]
fn names_parse_and_print() {
    use itags::problem::Algorithm;
    for b in Baseline::ALL {
        let a: Algorithm = b.name().parse().unwrap();
        assert_eq!(Baseline::try_from(a), Ok(b));
        assert!(a.is_baseline());
    }
    assert_eq!(Baseline::try_from(Algorithm::Itags), Err(Algorithm::Itags));
    assert_eq!("cts".parse::<Algorithm>(), Ok(Algorithm::Ccf));
    let e = "cfla3".parse::<Algorithm>().unwrap_err().to_string();
    assert!(
        e.contains("itags, sequential, exact, cfla, cfla2, ccf"),
        "{e}"
    );
    assert_eq!(Baseline::try_from(Algorithm::Exact), Err(Algorithm::Exact));
}

/// The solution JSON without the wall-clock times.
fn timeless(r: &BaselineRun) -> String {
    let mut s = r.solution.clone();
    s.stats.retain(|k, _| !k.ends_with("seconds"));
    serde_json::to_string(&s).unwrap()
}

fn random_params(seed: u64) -> RandomProblem {
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    RandomProblem {
        robots: rng.gen_range(2..7),
        tasks: rng.gen_range(1..9),
        traits: rng.gen_range(1..4),
        cells: [0, 4, 6][seed as usize % 3],
        building_density: 0.3,
        precedence_density: 0.2,
        mutex_pairs: rng.gen_range(0..3),
        ..RandomProblem::default()
    }
}

#[test]
fn every_run_replays_and_every_complete_run_verifies_on_random_problems() {
    let mut complete: BTreeMap<&str, usize> = BTreeMap::new();
    for seed in 0..120u64 {
        let (problem, _) = Problem::from_file(&random_params(seed).generate(seed), None).unwrap();
        for baseline in Baseline::ALL {
            let options = BaselineOptions {
                baseline,
                planner: if seed % 5 == 1 {
                    PlannerKind::LazyPrm
                } else {
                    PlannerKind::Visibility
                },
                seed,
                step: [1.0, 0.5, 2.5][seed as usize % 3],
                time_limit: None,
                cancel: None,
            };
            let r = run(&problem, &options);
            replay(&problem, &r, &options);
            *complete.entry(baseline.name()).or_default() +=
                usize::from(r.status == Status::Solved);
            if let Some(makespan) = r.solution.makespan {
                // The bound holds for every algorithm's solutions.
                let bound = itags::schedule::lower_bound(&problem);
                assert!(
                    bound <= makespan + 1e-9 * makespan,
                    "seed {seed}: {bound} > {makespan}"
                );
            }
        }
    }
    // CFLA only allocates coalitions that meet the traits, so on these
    // connected maps it completes everything; CCF gets stuck now and then.
    assert_eq!(complete["cfla"], 120, "{complete:?}");
    assert_eq!(complete["cfla2"], 120, "{complete:?}");
    assert!(complete["ccf"] >= 30, "{complete:?}");
}

#[test]
fn every_run_replays_and_every_complete_run_verifies_on_icra2021_problems() {
    let domain = Icra2021 {
        robots: 3..=6,
        tasks: 4..=10,
        ..Icra2021::default()
    };
    for seed in 0..20u64 {
        let (problem, _) = Problem::from_file(&domain.generate(seed), None).unwrap();
        for baseline in Baseline::ALL {
            let options = BaselineOptions {
                seed,
                ..BaselineOptions::new(baseline)
            };
            let r = run(&problem, &options);
            replay(&problem, &r, &options);
        }
    }
}

#[test]
fn runs_are_deterministic() {
    let (p, _) = Problem::from_file(&random_params(7).generate(7), None).unwrap();
    for baseline in Baseline::ALL {
        let options = BaselineOptions::new(baseline);
        let (a, b) = (run(&p, &options), run(&p, &options));
        assert_eq!(timeless(&a), timeless(&b));
        assert_eq!(a.trace, b.trace);
    }
}

/// The paper's third experiment at 5 problems: `cargo test --release -p
/// itags --test it baselines:: -- --ignored --nocapture`.
#[test]
#[ignore]
fn figures_on_large_icra2021_problems() {
    for seed in 0..5u64 {
        let (problem, _) = Problem::from_file(&Icra2021::large().generate(seed), None).unwrap();
        for baseline in Baseline::ALL {
            let r = run(&problem, &BaselineOptions::new(baseline));
            replay(&problem, &r, &BaselineOptions::new(baseline));
            println!(
                "seed {seed} {:5} {:10} completed {:2}/{} allocated {:2} steps {:6} makespan {:>8} pre {:.2} s alloc {:.3} s total {:.2} s",
                baseline.name(),
                r.solution.status,
                r.stats.tasks_completed,
                r.stats.tasks,
                r.stats.tasks_allocated,
                r.stats.steps,
                r.solution
                    .makespan
                    .map_or("-".to_string(), |m| format!("{m}")),
                r.stats.preprocessing_seconds,
                r.stats.allocation_seconds,
                r.stats.seconds,
            );
        }
    }
}
