//! The verifier against hand-made solutions: each correct solution gives no
//! violation, and each mutation of one breaks exactly the rule it targets,
//! with the names and numbers in the message.

use itags::problem::Problem;
use itags::solution::verify::{verify, Rule, Violation, TIME_TOLERANCE};
use itags::solution::SolutionFile;
use serde_json::{json, Value};

fn problem(v: &Value) -> Problem {
    match Problem::parse(&v.to_string(), None) {
        Ok((p, _)) => p,
        Err(report) => panic!("test problem is invalid: {report:?}"),
    }
}

fn solution(v: &Value) -> SolutionFile {
    serde_json::from_value(v.clone()).expect("test solution reads")
}

fn check(p: &Problem, s: &Value) -> Vec<Violation> {
    verify(p, &solution(s))
}

fn show(v: &[Violation]) -> String {
    v.iter().map(|x| format!("  {x}\n")).collect()
}

#[track_caller]
fn expect_valid(p: &Problem, s: &Value) {
    let v = check(p, s);
    assert!(v.is_empty(), "expected no violation, got:\n{}", show(&v));
}

/// Every violation is of `rule`, there is at least one, and the messages
/// together contain every needle.
#[track_caller]
fn expect_only(p: &Problem, s: &Value, rule: Rule, needles: &[&str]) -> Vec<Violation> {
    let v = check(p, s);
    assert!(!v.is_empty(), "expected a {rule} violation, got none");
    assert!(
        v.iter().all(|x| x.rule == rule),
        "expected only {rule} violations, got:\n{}",
        show(&v)
    );
    let text = show(&v);
    for n in needles {
        assert!(text.contains(n), "{text:?} does not contain {n:?}");
    }
    v
}

fn task<'a>(s: &'a mut Value, name: &str) -> &'a mut Value {
    s["tasks"]
        .as_array_mut()
        .unwrap()
        .iter_mut()
        .find(|t| t["name"] == name)
        .unwrap_or_else(|| panic!("no task {name}"))
}

fn leg<'a>(s: &'a mut Value, robot: &str, k: usize) -> &'a mut Value {
    let r = s["robots"]
        .as_array_mut()
        .unwrap()
        .iter_mut()
        .find(|r| r["name"] == robot)
        .unwrap_or_else(|| panic!("no robot {robot}"));
    &mut r["legs"][k]
}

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
    // pick ends a hair early: 10 - 1e-9 is within 1e-6.
    task(&mut s, "pick")["end"] = json!(10.0 - TIME_TOLERANCE * 1e-3);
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
// A polygon map: two touching boxes that block ground.

/// Bounds [0, 20]^2; "box" [8, 12]^2 and "box2" [12, 16] x [8, 12] share the
/// edge x = 12. Robot p ("dot", radius 0) at (2, 10) serves tp at (18, 10);
/// robot d ("disc", radius 1) at (2, 4) serves td at (18, 4). Speed 1.
fn blocks(with_box2: bool) -> Value {
    let mut obstacles = vec![
        json!({"name": "box", "polygon": [[8, 8], [12, 8], [12, 12], [8, 12]], "blocks": ["ground"]}),
    ];
    if with_box2 {
        obstacles.push(json!({"name": "box2", "polygon": [[12, 8], [16, 8], [16, 12], [12, 12]], "blocks": ["ground"]}));
    }
    json!({
        "format": "itags-problem/1",
        "name": "blocks",
        "traits": ["x", "y"],
        "map": {"bounds": {"min": [0, 0], "max": [20, 20]}, "obstacles": obstacles},
        "species": [
            {"name": "dot", "traits": {"x": 1}, "speed": 1, "radius": 0, "space": "ground"},
            {"name": "disc", "traits": {"y": 1}, "speed": 1, "radius": 1, "space": "ground"}
        ],
        "robots": [
            {"name": "p", "species": "dot", "at": [2, 10]},
            {"name": "d", "species": "disc", "at": [2, 4]}
        ],
        "tasks": [
            {"name": "tp", "requires": {"x": 1}, "duration": 1, "from": [18, 10]},
            {"name": "td", "requires": {"y": 1}, "duration": 1, "from": [18, 4]}
        ]
    })
}

/// p: (2,10) -> (8,8) -> (16,8) -> (18,10), hugging the boxes' bottom edges:
/// 6.32 + 8 + 2.83 = 17.15, so [0, 18]; tp [18, 19].
/// d: (2,4) -> (18,4), 4 below the boxes: 16, [0, 16]; td [16, 17].
/// Makespan 19.
fn blocks_solution() -> Value {
    json!({
        "format": "itags-solution/1",
        "problem": "blocks",
        "status": "solved",
        "makespan": 19,
        "allocation": {"tp": ["p"], "td": ["d"]},
        "tasks": [
            {"name": "tp", "coalition": ["p"], "start": 18, "end": 19, "paths": {"p": [[18, 10]]}},
            {"name": "td", "coalition": ["d"], "start": 16, "end": 17, "paths": {"d": [[18, 4]]}}
        ],
        "robots": [
            {"name": "p", "legs": [{"to_task": "tp", "depart": 0, "arrive": 18,
                                    "path": [[2, 10], [8, 8], [16, 8], [18, 10]]}]},
            {"name": "d", "legs": [{"to_task": "td", "depart": 0, "arrive": 16,
                                    "path": [[2, 4], [18, 4]]}]}
        ]
    })
}

#[test]
fn paths_around_obstacles_are_valid() {
    expect_valid(&problem(&blocks(true)), &blocks_solution());
    expect_valid(&problem(&blocks(false)), &blocks_solution());
}

#[test]
fn point_robot_through_an_obstacle() {
    let p = problem(&blocks(true));
    let mut s = blocks_solution();
    // Straight along y = 10 through box (length 16 <= 18 s).
    leg(&mut s, "p", 0)["path"] = json!([[2, 10], [18, 10]]);
    let v = expect_only(
        &p,
        &s,
        Rule::Path,
        &["\"p\"", "\"tp\"", "enters obstacle \"box\""],
    );
    assert_eq!(v.len(), 1);
}

#[test]
fn disc_too_close_to_an_obstacle() {
    let p = problem(&blocks(true));
    let mut s = blocks_solution();
    // Through (10, 7.5): 0.5 below box, less than the radius 1. Length
    // 2 * sqrt(8^2 + 3.5^2) = 17.46, so arrive at 18 and td [18, 19].
    leg(&mut s, "d", 0)["path"] = json!([[2, 4], [10, 7.5], [18, 4]]);
    leg(&mut s, "d", 0)["arrive"] = json!(18);
    task(&mut s, "td")["start"] = json!(18);
    task(&mut s, "td")["end"] = json!(19);
    let v = expect_only(
        &p,
        &s,
        Rule::Path,
        &[
            "\"d\"",
            "comes within 0.5 of obstacle \"box\"",
            "(10, 7.5)",
            "radius 1",
        ],
    );
    assert_eq!(v.len(), 1);
}

#[test]
fn disc_outside_the_shrunk_bounds() {
    let p = problem(&blocks(true));
    let mut s = blocks_solution();
    // Through (10, 0.5): the disc of radius 1 sticks out below y = 0.
    leg(&mut s, "d", 0)["path"] = json!([[2, 4], [10, 0.5], [18, 4]]);
    leg(&mut s, "d", 0)["arrive"] = json!(18);
    task(&mut s, "td")["start"] = json!(18);
    task(&mut s, "td")["end"] = json!(19);
    expect_only(&p, &s, Rule::Path, &["\"d\"", "map bounds", "(10, 0.5)"]);
}

/// p goes over box's top edge and down the edge x = 12: (2,10) -> (8,12) ->
/// (12,12) -> (12,8) -> (16,8) -> (18,10): 6.32 + 4 + 4 + 4 + 2.83 = 21.15,
/// so [0, 22] and tp [22, 23].
fn down_the_seam() -> Value {
    let mut s = blocks_solution();
    leg(&mut s, "p", 0)["path"] = json!([[2, 10], [8, 12], [12, 12], [12, 8], [16, 8], [18, 10]]);
    leg(&mut s, "p", 0)["arrive"] = json!(22);
    task(&mut s, "tp")["start"] = json!(22);
    task(&mut s, "tp")["end"] = json!(23);
    s["makespan"] = json!(23);
    s
}

#[test]
fn seam_between_touching_obstacles_is_blocked_for_a_point_robot() {
    // Alone, box's right edge may be followed (free space on the right).
    expect_valid(&problem(&blocks(false)), &down_the_seam());
    // With box2 on the right, x = 12 is a seam with no free side.
    let v = expect_only(
        &problem(&blocks(true)),
        &down_the_seam(),
        Rule::Path,
        &[
            "\"p\"",
            "segment 3",
            "seam",
            "obstacle \"box\"",
            "obstacle \"box2\"",
        ],
    );
    assert_eq!(v.len(), 1);
}

#[test]
fn execution_paths_are_checked_too() {
    let p = problem(&blocks(true));
    let mut s = blocks_solution();
    // tp's execution goes out and back through box2 (from == to).
    task(&mut s, "tp")["paths"]["p"] = json!([[18, 10], [14, 10], [18, 10]]);
    task(&mut s, "tp")["end"] = json!(27);
    s["makespan"] = json!(27);
    expect_only(
        &p,
        &s,
        Rule::Path,
        &[
            "\"tp\"",
            "execution path of robot \"p\"",
            "obstacle \"box2\"",
            "1 more segment",
        ],
    );
}

// ---------------------------------------------------------------------------
// Roads: a space with regions.

/// Bounds [0, 20]^2; ground lies on "road-1" [0, 16] x [0, 4] and "road-2"
/// [16, 20] x [0, 20] (an L, touching along x = 16). Robot d (radius 1,
/// speed 1) at (2, 2) serves "far" at (18, 18).
fn roads() -> Value {
    json!({
        "format": "itags-problem/1",
        "name": "roads",
        "traits": ["y"],
        "map": {
            "bounds": {"min": [0, 0], "max": [20, 20]},
            "regions": [
                {"name": "road-1", "polygon": [[0, 0], [16, 0], [16, 4], [0, 4]], "spaces": ["ground"]},
                {"name": "road-2", "polygon": [[16, 0], [20, 0], [20, 20], [16, 20]], "spaces": ["ground"]}
            ]
        },
        "species": [{"name": "disc", "traits": {"y": 1}, "speed": 1, "radius": 1, "space": "ground"}],
        "robots": [{"name": "d", "species": "disc", "at": [2, 2]}],
        "tasks": [{"name": "far", "requires": {"y": 1}, "duration": 1, "from": [18, 18]}]
    })
}

/// Along the middle of both roads, across their shared edge:
/// (2,2) -> (18,2) -> (18,18), 16 + 16 = 32: [0, 32], far [32, 33].
fn roads_solution() -> Value {
    json!({
        "format": "itags-solution/1",
        "problem": "roads",
        "status": "solved",
        "makespan": 33,
        "allocation": {"far": ["d"]},
        "tasks": [{"name": "far", "coalition": ["d"], "start": 32, "end": 33, "paths": {"d": [[18, 18]]}}],
        "robots": [{"name": "d", "legs": [{"to_task": "far", "depart": 0, "arrive": 32,
                                           "path": [[2, 2], [18, 2], [18, 18]]}]}]
    })
}

#[test]
fn path_along_the_roads_is_valid() {
    expect_valid(&problem(&roads()), &roads_solution());
}

#[test]
fn path_leaving_the_roads() {
    let p = problem(&roads());
    let mut s = roads_solution();
    // The diagonal cuts across the corner, off both roads (length 22.6).
    leg(&mut s, "d", 0)["path"] = json!([[2, 2], [18, 18]]);
    expect_only(
        &p,
        &s,
        Rule::Path,
        &["\"d\"", "\"far\"", "leaves the regions of space \"ground\""],
    );
}

#[test]
fn disc_sticking_out_of_the_road() {
    let p = problem(&roads());
    let mut s = roads_solution();
    // The centre stays on road-1 (y 3.5 < 4) but the disc reaches y 4.5:
    // only the probes around the samples see it. Length 2 * 8.14 + 16 =
    // 32.28: [0, 33], far [33, 34].
    leg(&mut s, "d", 0)["path"] = json!([[2, 2], [10, 3.5], [18, 2], [18, 18]]);
    leg(&mut s, "d", 0)["arrive"] = json!(33);
    task(&mut s, "far")["start"] = json!(33);
    task(&mut s, "far")["end"] = json!(34);
    s["makespan"] = json!(34);
    expect_only(
        &p,
        &s,
        Rule::Path,
        &[
            "\"d\"",
            "leaves the regions of space \"ground\"",
            "radius 1",
        ],
    );
}

// ---------------------------------------------------------------------------
// Agreement with the motion layer: schedules built from its paths verify.
// (The verifier does not use the motion layer; this test does, to show the
// two agree on what is free.)

use itags::geometry::polyline_length;
use itags::motion::{Motion, PlannerKind};
use itags::problem::{PointId, RobotId, SpeciesId};
use itags::solution::verify::check_path;
use itags::solution::{Leg, RobotPlan, TaskPlan};
use std::collections::BTreeMap;

/// A serial schedule: tasks one after another in precedence order (so that
/// precedence, mutex and one task at a time hold), each done by every robot
/// that contributes and can get there. None when some task cannot be staffed.
fn serial_schedule(p: &Problem, motion: &Motion) -> Option<SolutionFile> {
    let robots = p.robots();
    let mut pos: Vec<PointId> = robots.iter().map(|r| r.at.point).collect();
    let mut free_at = vec![0.0f64; robots.len()];
    let mut legs: Vec<Vec<Leg>> = vec![Vec::new(); robots.len()];
    let mut plans = Vec::new();
    let mut allocation = BTreeMap::new();
    let mut now = 0.0f64;
    for &t in p.network().topological_order() {
        let task = &p.tasks()[t];
        let mut coalition = Vec::new();
        let mut paths = BTreeMap::new();
        let (mut ready, mut exec) = (now, 0.0f64);
        if !task.is_milestone() {
            for (i, r) in robots.iter().enumerate() {
                let s = p.robot_species(RobotId::from(i));
                if !(0..p.traits().len()).any(|u| task.requires[u] > 0.0 && s.traits[u] > 0.0) {
                    continue;
                }
                let sp = r.species;
                let (Ok(go), Ok(run)) = (
                    motion.path(sp, pos[i], task.from.point),
                    motion.path(sp, task.from.point, task.to.point),
                ) else {
                    continue;
                };
                let depart = free_at[i];
                let arrive = depart + polyline_length(&go) / s.speed;
                ready = ready.max(arrive);
                exec = exec.max(polyline_length(&run) / s.speed);
                legs[i].push(Leg {
                    to_task: task.name.clone(),
                    depart,
                    arrive,
                    path: go,
                });
                paths.insert(r.name.clone(), run);
                coalition.push(i);
            }
            for u in 0..p.traits().len() {
                let have: f64 = coalition.iter().map(|&i| p.robot_traits().get(i, u)).sum();
                if have < task.requires[u] {
                    return None;
                }
            }
        }
        let (start, end) = (ready, ready + exec + task.duration);
        for &i in &coalition {
            free_at[i] = end;
            pos[i] = task.to.point;
        }
        now = end;
        let names: Vec<String> = coalition.iter().map(|&i| robots[i].name.clone()).collect();
        allocation.insert(task.name.clone(), names.clone());
        plans.push(TaskPlan {
            name: task.name.clone(),
            coalition: names,
            start,
            end,
            paths,
        });
    }
    Some(SolutionFile {
        format: "itags-solution/1".to_string(),
        problem: p.name().to_string(),
        status: itags::solution::Status::Solved,
        reason: None,
        makespan: Some(now),
        allocation: Some(allocation),
        tasks: Some(plans),
        robots: Some(
            robots
                .iter()
                .zip(legs)
                .map(|(r, legs)| RobotPlan {
                    name: r.name.clone(),
                    legs,
                })
                .collect(),
        ),
        stats: Default::default(),
    })
}

fn agreement_problems() -> Vec<Problem> {
    let mut out = Vec::new();
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    for name in ["tiny.json", "small.json", "medium.json"] {
        let path = dir.join(name);
        if path.exists() {
            out.push(Problem::load(&path).expect("example loads").0);
        }
    }
    out.push(problem(&blocks(true)));
    out.push(problem(&roads()));
    out.push(problem(&grid()));
    out.push(problem(&generated(
        itags::domain::maps::city(&itags::domain::maps::CityMap::default(), 4),
        "city",
    )));
    out.push(problem(&generated(
        itags::domain::maps::blocks(&itags::domain::maps::BlocksMap::default(), 4),
        "blocks-map",
    )));
    for seed in 0..6 {
        let file = itags::domain::random::RandomProblem::default().generate(seed);
        out.push(Problem::from_file(&file, None).expect("random problem").0);
    }
    out
}

/// A generated map with a truck (radius 1), a point robot and a drone
/// (radius 0.5, air), all able to carry; robots and tasks at free points.
fn generated(map: itags::problem::file::MapObject, name: &str) -> Value {
    const SPECIES: [&str; 3] = ["truck", "dot", "drone"];
    let points = itags::domain::maps::free_points(&map, "ground", 1.0, 9, 5);
    json!({
        "format": "itags-problem/1",
        "name": name,
        "traits": ["carry"],
        "map": serde_json::to_value(&map).unwrap(),
        "species": [
            {"name": "truck", "traits": {"carry": 1}, "speed": 8, "radius": 1, "space": "ground"},
            {"name": "dot", "traits": {"carry": 1}, "speed": 3, "radius": 0, "space": "ground"},
            {"name": "drone", "traits": {"carry": 1}, "speed": 15, "radius": 0.5, "space": "air"}
        ],
        "robots": (0..3).map(|i| json!({
            "name": format!("r{i}"), "species": SPECIES[i], "at": points[i]
        })).collect::<Vec<_>>(),
        "tasks": (3..9).map(|i| json!({
            "name": format!("t{i}"), "requires": {"carry": 1 + (i % 2)}, "duration": 5,
            "from": points[i], "to": points[(i + 1) % 9]
        })).collect::<Vec<_>>()
    })
}

/// A grid of roads (three each way, 6 wide, overlapping at the crossings)
/// with a parked truck narrowing one road to 3, and a tower that blocks
/// air between the roads. A point robot, a disc of radius 1 and a drone.
fn grid() -> Value {
    let mut regions = Vec::new();
    for (i, k) in [0, 20, 40].iter().enumerate() {
        let (lo, hi) = (*k, k + 6);
        regions.push(json!({"name": format!("h{i}"), "polygon": [[0, lo], [46, lo], [46, hi], [0, hi]], "spaces": ["ground"]}));
        regions.push(json!({"name": format!("v{i}"), "polygon": [[lo, 0], [hi, 0], [hi, 46], [lo, 46]], "spaces": ["ground"]}));
    }
    json!({
        "format": "itags-problem/1",
        "name": "grid",
        "traits": ["a", "b", "c"],
        "map": {
            "bounds": {"min": [0, 0], "max": [46, 46]},
            "obstacles": [
                {"name": "truck", "polygon": [[10, 3], [12, 3], [12, 6], [10, 6]], "blocks": ["ground"]},
                {"name": "tower", "polygon": [[30, 30], [36, 30], [36, 36], [30, 36]], "blocks": ["air"]}
            ],
            "regions": regions
        },
        "species": [
            {"name": "dot", "traits": {"a": 1}, "speed": 1, "radius": 0, "space": "ground"},
            {"name": "disc", "traits": {"a": 1, "b": 1}, "speed": 2, "radius": 1, "space": "ground"},
            {"name": "drone", "traits": {"c": 1}, "speed": 3, "radius": 0.5, "space": "air"}
        ],
        "robots": [
            {"name": "p", "species": "dot", "at": [3, 3]},
            {"name": "d", "species": "disc", "at": [3, 1.5]},
            {"name": "q", "species": "drone", "at": [3, 23]}
        ],
        "tasks": [
            {"name": "t1", "requires": {"a": 1}, "duration": 1, "from": [43, 43]},
            {"name": "t2", "requires": {"a": 2, "b": 1}, "duration": 2, "from": [23, 23], "to": [43, 3]},
            {"name": "t3", "requires": {"c": 1}, "duration": 1, "from": [33, 43], "to": [40, 28]},
            {"name": "t4", "requires": {"a": 1}, "duration": 1, "from": [20, 44.5], "to": [1, 1]}
        ],
        "precedence": [["t2", "t1"]]
    })
}

#[test]
fn schedules_from_the_motion_layer_verify() {
    let mut checked = 0;
    for p in agreement_problems() {
        for planner in [PlannerKind::Visibility, PlannerKind::LazyPrm] {
            let motion = Motion::new(&p, planner, 3);
            let Some(s) = serial_schedule(&p, &motion) else {
                continue;
            };
            let v = verify(&p, &s);
            assert!(
                v.is_empty(),
                "{} with {}:\n{}",
                p.name(),
                planner.name(),
                show(&v)
            );
            checked += 1;
        }
    }
    assert!(checked >= 6, "only {checked} schedules could be built");
}

#[test]
fn motion_paths_between_all_points_are_free() {
    for p in agreement_problems() {
        let motion = Motion::new(&p, PlannerKind::Visibility, 0);
        let n = p.points().len();
        for s in 0..p.species().len() {
            let sp = SpeciesId::from(s);
            for a in 0..n {
                for b in a..n {
                    if let Ok(path) = motion.path(sp, PointId::from(a), PointId::from(b)) {
                        if let Err(why) = check_path(&p, sp, &path) {
                            panic!("{}: species {s}: {why}", p.name());
                        }
                    }
                }
            }
        }
    }
}

/// Another problem's solution gets one violation, that one, and nothing
/// after it.
#[test]
fn another_problems_solution_stops_at_the_mismatch() {
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let (small, _) = itags::Problem::load(&dir.join("small.json")).unwrap();
    let (medium, _) = itags::Problem::load(&dir.join("medium.json")).unwrap();
    let solution = itags::solve(&medium, itags::SolveOptions::default()).solution;
    let v = itags::verify(&small, &solution);
    assert_eq!(v.len(), 1, "{v:#?}");
    assert!(v[0]
        .message
        .starts_with("the solution is for problem \"medium\", not \"small\""));
}
