//! The verifier against hand-made solutions on polygon maps and roads, and
//! against schedules built from the motion layer's paths.

use crate::common;

use common::verify::*;
use itags::problem::Problem;
use itags::solution::SolutionFile;
use itags::solution::verify::{Rule, verify};
use serde_json::{Value, json};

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
    assert!(
        v[0].message
            .starts_with("the solution is for problem \"medium\", not \"small\"")
    );
}
