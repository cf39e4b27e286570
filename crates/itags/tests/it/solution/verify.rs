//! The verifier against hand-made solutions on an open map: each correct
//! solution gives no violation, and each mutation of one breaks exactly the
//! rule it targets, with the names and numbers in the message. Maps, roads
//! and agreement with the motion layer: verify_maps.rs.

use crate::common;

use common::verify::*;
use itags::solution::verify::{Rule, tolerance};
use serde_json::{Value, json};

// ---------------------------------------------------------------------------
// An open map: two robots, three tasks and two milestones.

/// Robots: s1 ("slow": a 1, speed 1) at (0, 0); f1 ("fast": a 1, b 1,
/// speed 2) at (0, 16). Radius 0.5 (irrelevant on an open map).
///
/// - pick (a 1, duration 5) at (3, 4);
/// - carry (a 2, duration 2) from (6, 8) to (6, 0): needs both robots;
/// - scan (b 1, duration 3) at (6, 0): f1 only;
/// - done (milestone, 4) after scan; rest (milestone, 3) mutex with pick.
fn yard() -> Value {
    json!({
        "format": "itags-problem/1",
        "name": "yard",
        "traits": ["a", "b"],
        "map": "open",
        "species": [
            {"name": "slow", "traits": {"a": 1}, "speed": 1, "radius": 0.5, "space": "ground"},
            {"name": "fast", "traits": {"a": 1, "b": 1}, "speed": 2, "radius": 0.5, "space": "ground"}
        ],
        "robots": [
            {"name": "s1", "species": "slow", "at": [0, 0]},
            {"name": "f1", "species": "fast", "at": [0, 16]}
        ],
        "tasks": [
            {"name": "pick", "requires": {"a": 1}, "duration": 5, "from": [3, 4]},
            {"name": "carry", "requires": {"a": 2}, "duration": 2, "from": [6, 8], "to": [6, 0]},
            {"name": "scan", "requires": {"b": 1}, "duration": 3, "from": [6, 0]},
            {"name": "done", "requires": {}, "duration": 4, "from": [0, 0]},
            {"name": "rest", "requires": {}, "duration": 3, "from": [0, 0]}
        ],
        "precedence": [["pick", "carry"], ["scan", "done"]],
        "mutex": [["pick", "rest"]]
    })
}

/// The schedule, worked out by hand:
///
/// - rest: no robots, [0, 3] (before pick: mutex).
/// - s1 goes (0,0) -> (3,4): length 5 at speed 1, [0, 5]; pick [5, 10].
/// - s1 goes (3,4) -> (6,8): length 5, [10, 15].
///   f1 goes (0,16) -> (6,8): length 10 at speed 2, [0, 5].
///   carry starts at 15 (s1 is last); execution (6,8) -> (6,0), length 8:
///   s1 8 s, f1 4 s, so exec 8; end 15 + 8 + 2 = 25.
/// - f1 is at (6,0) already: a one-point leg [25, 25]; scan [25, 28].
/// - done: after scan, [28, 32]. Makespan 32.
fn yard_solution() -> Value {
    json!({
        "format": "itags-solution/1",
        "problem": "yard",
        "status": "solved",
        "makespan": 32,
        "allocation": {"pick": ["s1"], "carry": ["s1", "f1"], "scan": ["f1"], "done": [], "rest": []},
        "tasks": [
            {"name": "rest", "coalition": [], "start": 0, "end": 3, "paths": {}},
            {"name": "pick", "coalition": ["s1"], "start": 5, "end": 10, "paths": {"s1": [[3, 4]]}},
            {"name": "carry", "coalition": ["s1", "f1"], "start": 15, "end": 25,
             "paths": {"s1": [[6, 8], [6, 0]], "f1": [[6, 8], [6, 0]]}},
            {"name": "scan", "coalition": ["f1"], "start": 25, "end": 28, "paths": {"f1": [[6, 0]]}},
            {"name": "done", "coalition": [], "start": 28, "end": 32, "paths": {}}
        ],
        "robots": [
            {"name": "s1", "legs": [
                {"to_task": "pick", "depart": 0, "arrive": 5, "path": [[0, 0], [3, 4]]},
                {"to_task": "carry", "depart": 10, "arrive": 15, "path": [[3, 4], [6, 8]]}
            ]},
            {"name": "f1", "legs": [
                {"to_task": "carry", "depart": 0, "arrive": 5, "path": [[0, 16], [6, 8]]},
                {"to_task": "scan", "depart": 25, "arrive": 25, "path": [[6, 0]]}
            ]}
        ],
        "stats": {}
    })
}

#[test]
fn hand_made_schedule_is_valid() {
    expect_valid(&problem(&yard()), &yard_solution());
}

#[test]
fn slack_is_allowed_and_the_tolerance_absorbs_rounding() {
    let p = problem(&yard());
    let mut s = yard_solution();
    // Waiting is fine: f1 leaves late and dawdles, carry runs long.
    leg(&mut s, "f1", 0)["depart"] = json!(1);
    leg(&mut s, "f1", 0)["arrive"] = json!(14);
    // pick ends a hair early, within the tolerance at 10 s.
    task(&mut s, "pick")["end"] = json!(10.0 - 0.5 * tolerance(&[10.0]));
    expect_valid(&p, &s);
}

#[test]
fn start_moved_earlier_breaks_arrival() {
    let p = problem(&yard());
    let mut s = yard_solution();
    // s1 arrives at 5; pick now starts at 4 (ending at 10 is still enough).
    task(&mut s, "pick")["start"] = json!(4);
    let v = expect_only(&p, &s, Rule::Arrival, &["\"s1\"", "\"pick\"", "5", "4"]);
    assert_eq!(v.len(), 1);
}

#[test]
fn removed_member_breaks_traits() {
    let p = problem(&yard());
    let mut s = yard_solution();
    // carry without f1: a is 1 of 2. f1 then goes straight to scan from its
    // start: (0,16) -> (6,0), length 17.09 at speed 2 = 8.5 s, well before 25.
    s["allocation"]["carry"] = json!(["s1"]);
    task(&mut s, "carry")["coalition"] = json!(["s1"]);
    task(&mut s, "carry")["paths"] = json!({"s1": [[6, 8], [6, 0]]});
    s["robots"][1]["legs"] = json!([
        {"to_task": "scan", "depart": 0, "arrive": 25, "path": [[0, 16], [6, 0]]}
    ]);
    let v = expect_only(
        &p,
        &s,
        Rule::Traits,
        &["\"carry\"", "\"s1\"", "a 1", "requires 2"],
    );
    assert_eq!(v.len(), 1);
}

#[test]
fn broken_precedence_is_reported_with_both_times() {
    let p = problem(&yard());
    let mut s = yard_solution();
    // done before scan ends (28); the makespan follows scan.
    task(&mut s, "done")["start"] = json!(26);
    task(&mut s, "done")["end"] = json!(30);
    s["makespan"] = json!(30);
    let v = expect_only(&p, &s, Rule::Precedence, &[]);
    assert_eq!(v.len(), 1);
    assert_eq!(
        v[0].to_string(),
        "precedence: task \"done\" starts at 26 before task \"scan\" ends at 28"
    );
}

#[test]
fn overlap_on_one_robot() {
    let p = problem(&yard());
    let mut s = yard_solution();
    // f1's scan starts at 24, while carry (f1 a member) runs to 25; its leg
    // to scan is consistent with that start.
    task(&mut s, "scan")["start"] = json!(24);
    task(&mut s, "scan")["end"] = json!(27);
    leg(&mut s, "f1", 1)["depart"] = json!(24);
    leg(&mut s, "f1", 1)["arrive"] = json!(24);
    let v = expect_only(
        &p,
        &s,
        Rule::OneTaskAtATime,
        &["\"f1\"", "\"scan\" starts at 24", "\"carry\" ends at 25"],
    );
    assert_eq!(v.len(), 1);
}

#[test]
fn leg_not_starting_where_the_robot_was() {
    let p = problem(&yard());
    let mut s = yard_solution();
    // After pick s1 is at (3, 4); this leg claims (3, 5) (and is shorter:
    // 4.24, so the time is still enough).
    leg(&mut s, "s1", 1)["path"] = json!([[3, 5], [6, 8]]);
    expect_only(
        &p,
        &s,
        Rule::Legs,
        &[
            "\"s1\"",
            "leg 2",
            "\"carry\"",
            "(3, 5)",
            "(3, 4)",
            "\"pick\"",
        ],
    );
}

#[test]
fn first_leg_from_the_wrong_start() {
    let p = problem(&yard());
    let mut s = yard_solution();
    // f1 starts at (0, 16); its leg claims (0, 12) (length 7.2, 3.6 s).
    leg(&mut s, "f1", 0)["path"] = json!([[0, 12], [6, 8]]);
    expect_only(
        &p,
        &s,
        Rule::Legs,
        &["\"f1\"", "(0, 12)", "(0, 16)", "its start"],
    );
}

#[test]
fn travel_faster_than_speed() {
    let p = problem(&yard());
    let mut s = yard_solution();
    // Length 5 at speed 1 needs 5 s; departing at 1 leaves 4.
    leg(&mut s, "s1", 0)["depart"] = json!(1);
    let v = expect_only(
        &p,
        &s,
        Rule::Travel,
        &["\"s1\"", "\"pick\"", "4 s", "length 5", "5 s"],
    );
    assert_eq!(v.len(), 1);
}

#[test]
fn wrong_makespan() {
    let p = problem(&yard());
    let mut s = yard_solution();
    s["makespan"] = json!(30);
    let v = expect_only(&p, &s, Rule::Makespan, &["30", "\"done\"", "32"]);
    assert_eq!(v.len(), 1);
}

#[test]
fn unknown_robot_in_a_coalition() {
    let p = problem(&yard());
    let mut s = yard_solution();
    s["allocation"]["carry"] = json!(["s1", "f1", "ghost"]);
    task(&mut s, "carry")["coalition"] = json!(["s1", "f1", "ghost"]);
    expect_only(&p, &s, Rule::Allocation, &["\"ghost\"", "\"carry\""]);
}

#[test]
fn unknown_robot_in_robots() {
    let p = problem(&yard());
    let mut s = yard_solution();
    s["robots"]
        .as_array_mut()
        .unwrap()
        .push(json!({"name": "ghost", "legs": []}));
    expect_only(&p, &s, Rule::Allocation, &["unknown robot \"ghost\""]);
}

#[test]
fn repeated_robot_and_mismatched_coalition() {
    let p = problem(&yard());
    let mut s = yard_solution();
    s["allocation"]["carry"] = json!(["s1", "s1", "f1"]);
    expect_only(
        &p,
        &s,
        Rule::Allocation,
        &["\"s1\" more than once", "\"carry\""],
    );
    let mut s = yard_solution();
    s["allocation"]["carry"] = json!(["s1"]);
    expect_only(
        &p,
        &s,
        Rule::Allocation,
        &["\"carry\"", "differs from allocation"],
    );
}

#[test]
fn missing_task() {
    let p = problem(&yard());
    let mut s = yard_solution();
    // Without done (a milestone, no legs point to it) the last end is 28.
    s["allocation"].as_object_mut().unwrap().remove("done");
    s["tasks"]
        .as_array_mut()
        .unwrap()
        .retain(|t| t["name"] != "done");
    s["makespan"] = json!(28);
    let v = expect_only(&p, &s, Rule::Allocation, &["\"done\" is missing"]);
    // Once from allocation, once from tasks.
    assert_eq!(v.len(), 2, "{}", show(&v));
}

#[test]
fn milestone_with_a_wrong_end() {
    let p = problem(&yard());
    let mut s = yard_solution();
    // done (duration 4) starts at 28 but ends at 33 instead of 32.
    task(&mut s, "done")["end"] = json!(33);
    s["makespan"] = json!(33);
    let v = expect_only(
        &p,
        &s,
        Rule::Milestone,
        &["\"done\"", "28", "4", "32", "33"],
    );
    assert_eq!(v.len(), 1);
}

#[test]
fn mutex_overlap() {
    let p = problem(&yard());
    let mut s = yard_solution();
    // rest [4, 7] against pick [5, 10].
    task(&mut s, "rest")["start"] = json!(4);
    task(&mut s, "rest")["end"] = json!(7);
    let v = expect_only(
        &p,
        &s,
        Rule::Mutex,
        &["\"pick\" [5, 10]", "\"rest\" [4, 7]"],
    );
    assert_eq!(v.len(), 1);
}

#[test]
fn execution_path_must_reach_the_task_end() {
    let p = problem(&yard());
    let mut s = yard_solution();
    task(&mut s, "carry")["paths"]["s1"] = json!([[6, 8], [6, 1]]);
    expect_only(
        &p,
        &s,
        Rule::Execution,
        &["\"carry\"", "\"s1\"", "(6, 1)", "(6, 0)"],
    );
    let mut s = yard_solution();
    task(&mut s, "carry")["paths"]
        .as_object_mut()
        .unwrap()
        .remove("f1");
    expect_only(
        &p,
        &s,
        Rule::Execution,
        &["\"carry\"", "no execution path for robot \"f1\""],
    );
}

#[test]
fn task_ending_before_its_execution_is_done() {
    let p = problem(&yard());
    let mut s = yard_solution();
    // carry: 15 + 8 (s1: length 8 at speed 1) + 2 = 25, not 24.
    task(&mut s, "carry")["end"] = json!(24);
    let v = expect_only(
        &p,
        &s,
        Rule::TaskEnd,
        &["\"carry\" ends at 24", "execution 8", "\"s1\"", "= 25"],
    );
    assert_eq!(v.len(), 1);
}

#[test]
fn missing_and_foreign_legs() {
    let p = problem(&yard());
    let mut s = yard_solution();
    s["robots"][0]["legs"].as_array_mut().unwrap().pop();
    expect_only(&p, &s, Rule::Legs, &["\"s1\"", "\"carry\"", "no leg"]);
    let mut s = yard_solution();
    // A third leg for s1 to scan, which it is not in.
    s["robots"][0]["legs"]
        .as_array_mut()
        .unwrap()
        .push(json!({"to_task": "scan", "depart": 25, "arrive": 25, "path": [[6, 0]]}));
    let v = check(&p, &s);
    assert!(
        v.iter()
            .any(|x| x.rule == Rule::Legs && x.message.contains("not in its coalition")),
        "{}",
        show(&v)
    );
}

#[test]
fn status_other_than_solved_has_nothing_to_verify() {
    let p = problem(&yard());
    let s = json!({
        "format": "itags-solution/1", "problem": "yard", "status": "infeasible",
        "reason": "no coalition can lift it"
    });
    let v = check(&p, &s);
    assert_eq!(v.len(), 1, "{}", show(&v));
    assert_eq!(v[0].rule, Rule::Format);
    assert!(v[0].message.contains("\"infeasible\""), "{}", v[0]);
}

#[test]
fn document_level_mistakes() {
    let p = problem(&yard());
    let mut s = yard_solution();
    s["problem"] = json!("other");
    expect_only(&p, &s, Rule::Format, &["\"other\"", "\"yard\""]);
    let mut s = yard_solution();
    s["format"] = json!("itags-solution/2");
    expect_only(&p, &s, Rule::Format, &["itags-solution/2"]);
    let mut s = yard_solution();
    s.as_object_mut().unwrap().remove("tasks");
    expect_only(&p, &s, Rule::Format, &["\"tasks\""]);
}

#[test]
fn every_violation_displays_its_rule() {
    let p = problem(&yard());
    let mut s = yard_solution();
    task(&mut s, "pick")["start"] = json!(4);
    s["makespan"] = json!(1);
    let v = check(&p, &s);
    assert!(v.len() >= 2);
    for x in &v {
        assert!(x.to_string().starts_with(&format!("{}: ", x.rule.name())));
    }
}

// ---------------------------------------------------------------------------
// Exact at every scale: solver answers on problems moved far from the
// origin and stretched in time verify, and any one of their times or
// points moved by a millisecond or a millimetre the wrong way does not.

/// `v` with every `[x, y]` moved by (`offset`, `offset`) and every task
/// duration multiplied by `stretch`.
fn moved(v: &mut Value, offset: f64, stretch: f64) {
    match v {
        Value::Array(items) if items.len() == 2 && items.iter().all(Value::is_number) => {
            for c in items.iter_mut() {
                *c = json!(c.as_f64().unwrap() + offset);
            }
        }
        Value::Array(items) => items.iter_mut().for_each(|i| moved(i, offset, stretch)),
        Value::Object(members) => {
            for (key, value) in members.iter_mut() {
                match (key.as_str(), value.as_f64()) {
                    ("duration", Some(d)) => *value = json!(d * stretch),
                    _ => moved(value, offset, stretch),
                }
            }
        }
        _ => {}
    }
}

/// One change to a solution document.
type Mutation<'a> = Box<dyn Fn(&mut Value) + 'a>;

#[test]
fn the_verifier_is_exact_at_every_scale() {
    use itags::domain::random::RandomProblem;
    use itags::{SolveOptions, Status, solve};
    // Offsets up to the edge of the coordinate range (1e7 m), durations up
    // to 6e6 s (the range ends at 1e7 s): clocks past 1e7 s.
    let scales = [(0.0, 1.0), (1e4, 100.0), (1e6, 1e4), (9.9e6, 1e5)];
    let delta = 1e-3;
    let (mut solved, mut rejected, mut far) = (0, 0, 0);
    for seed in 0..24u64 {
        let params = RandomProblem {
            robots: 2 + seed as usize % 4,
            tasks: 3 + seed as usize % 6,
            cells: [0, 4][seed as usize % 2],
            ..RandomProblem::default()
        };
        let base = serde_json::to_value(params.generate(seed)).unwrap();
        for &(offset, stretch) in &scales {
            let mut v = base.clone();
            moved(&mut v, offset, stretch);
            let p = problem(&v);
            // Long durations beside short moves leave the search many
            // ties; a node limit ends it with its best answer.
            let options = SolveOptions {
                node_limit: Some(300),
                ..SolveOptions::default()
            };
            let outcome = solve(&p, options);
            if outcome.status != Status::Solved {
                continue;
            }
            solved += 1;
            let good = serde_json::to_value(&outcome.solution).unwrap();
            let at = format!("seed {seed}, offset {offset}, stretch {stretch}");
            assert!(
                check(&p, &good).is_empty(),
                "{at}: {}",
                show(&check(&p, &good))
            );
            let makespan = good["makespan"].as_f64().unwrap();
            far += usize::from(makespan > 1e7);
            let worked: Vec<usize> = (0..good["tasks"].as_array().unwrap().len())
                .filter(|&i| !good["tasks"][i]["coalition"].as_array().unwrap().is_empty())
                .collect();
            let legs: Vec<(usize, usize)> = good["robots"]
                .as_array()
                .unwrap()
                .iter()
                .enumerate()
                .flat_map(|(r, robot)| {
                    let n = robot["legs"].as_array().unwrap().len();
                    (0..n).map(move |k| (r, k))
                })
                .collect();
            let i = worked[seed as usize % worked.len()];
            let (r, k) = legs[seed as usize % legs.len()];
            let robot = good["robots"][r]["name"].as_str().unwrap().to_string();
            let add = |x: &Value, by: f64| json!(x.as_f64().unwrap() + by);
            // Each mutation is one number moved the way that breaks a rule
            // the answer meets exactly: the solver ends a task as early as
            // its members allow, and a leg arrives as early as its path.
            let mutations: Vec<(&str, Mutation)> = vec![
                (
                    "end earlier",
                    Box::new(|s| s["tasks"][i]["end"] = add(&s["tasks"][i]["end"], -delta)),
                ),
                (
                    "start later",
                    Box::new(|s| s["tasks"][i]["start"] = add(&s["tasks"][i]["start"], delta)),
                ),
                (
                    "makespan later",
                    Box::new(|s| s["makespan"] = add(&s["makespan"], delta)),
                ),
                (
                    "makespan earlier",
                    Box::new(|s| s["makespan"] = add(&s["makespan"], -delta)),
                ),
                (
                    "arrive earlier",
                    Box::new(|s| {
                        let leg = &mut s["robots"][r]["legs"][k];
                        leg["arrive"] = add(&leg["arrive"], -delta);
                    }),
                ),
                (
                    "leg ends beside the task",
                    Box::new(|s| {
                        let path = s["robots"][r]["legs"][k]["path"].as_array_mut().unwrap();
                        let last = path.last_mut().unwrap();
                        last[0] = add(&last[0], delta);
                    }),
                ),
                (
                    "execution starts beside the task",
                    Box::new(|s| {
                        let member = s["tasks"][i]["coalition"][0].as_str().unwrap().to_string();
                        let path = &mut s["tasks"][i]["paths"][member.as_str()];
                        path[0][1] = add(&path[0][1], -delta);
                    }),
                ),
            ];
            for (what, mutate) in &mutations {
                let mut bad = good.clone();
                mutate(&mut bad);
                assert!(
                    !check(&p, &bad).is_empty(),
                    "{at}: {what} (task {i}, robot {robot} leg {k}) still verifies"
                );
                rejected += 1;
            }
        }
    }
    assert!(
        solved >= 80 && far >= 10,
        "{solved} solved, {far} past 1e7 s"
    );
    assert_eq!(rejected, 7 * solved);
}
