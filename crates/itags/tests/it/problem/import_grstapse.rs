//! `import grstapse` on hand-written problems in grstapse's ITAGS input
//! form (`tests/data/grstapse`): values, the map read as grstapse reads it,
//! a solve the verifier accepts, and an error naming the entry for each
//! kind of broken source.
//!
//! The map `maps/wall.pgm` is 20 x 10 cells of 0.5 m from the origin
//! (-1, -2). grstapse reads image row j as y in [-2 + 0.5 j, -1.5 + 0.5 j)
//! and a sample below 127 as an obstacle, so the 0s of rows 0 to 6,
//! columns 8 to 11 are a wall over x in [3, 5), y in [-2, 1.5); the 126 of
//! row 9, column 19 blocks x in [8.5, 9), y in [2.5, 3); the 127 of row 9,
//! column 0 is free. Read as map_server reads it (rows from the top, the
//! YAML's `negate: 1`), the wall would hang from the top edge instead.

use std::path::{Path, PathBuf};

use itags::domain::import::grstapse::{Options, import};
use itags::domain::import::{ImportError, Imported};
use itags::geometry::{Point, polyline_length};
use itags::motion::{Motion, PlannerKind};
use itags::problem::file::{MapSpec, PointSpec};
use itags::problem::{Problem, SpeciesId};
use itags::solution::verify;
use itags::solve::{SolveOptions, Solver, Status};
use serde_json::{Value, json};

fn data() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/grstapse")
}

fn problems() -> PathBuf {
    data().join("problems")
}

fn source(name: &str) -> Value {
    serde_json::from_str(&std::fs::read_to_string(problems().join(name)).unwrap()).unwrap()
}

/// Options for a source in `problems/`, the problem written there too.
fn options(traits: Option<&[&str]>) -> Options {
    Options {
        traits: traits.map(|t| t.iter().map(|s| s.to_string()).collect()),
        folder: problems(),
        root: None,
        out_dir: Some(problems()),
    }
}

fn run(doc: &Value, options: &Options) -> Result<Imported, ImportError> {
    import(&doc.to_string(), "wall", options)
}

fn load(imported: &Imported) -> Problem {
    Problem::from_file(&imported.file, Some(&problems()))
        .unwrap_or_else(|r| panic!("{}", r.render(None)))
        .0
}

#[test]
fn imports_species_robots_tasks_and_precedence() {
    let imported = run(
        &source("wall.json"),
        &options(Some(&["sense", "lift", "carry"])),
    )
    .unwrap();
    let f = &imported.file;
    assert_eq!(f.traits, ["sense", "lift", "carry"]);
    let MapSpec::Object(map) = &f.map else {
        panic!("{:?}", f.map)
    };
    // Relative to the problem's folder, and read as grstapse reads it.
    assert_eq!(map.ros.as_deref(), Some("../maps/wall.yaml"));
    assert_eq!(map.convention.as_deref(), Some("grstapse"));
    let scout = &f.species[0];
    assert_eq!(
        (scout.name.as_str(), scout.speed, scout.radius),
        ("scout", 1.0, 0.0)
    );
    // Zero entries are left out (a trait left out counts as 0).
    assert_eq!(
        scout.traits.0,
        [("sense".to_string(), 1.0), ("carry".to_string(), 0.5)]
    );
    assert_eq!(f.species[1].radius, 0.2);
    assert_eq!(f.species[1].speed, 0.5);
    assert!(f.species.iter().all(|s| s.space == "ground"));
    let names: Vec<&str> = f.robots.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(names, ["scout-1", "scout-2", "lifter-1", "lifter-2"]);
    assert_eq!(f.robots[3].species, "lifter");
    assert_eq!(f.robots[3].at, PointSpec::At(Point::new(7.0, 2.5)));
    // The plan tasks only ("spare" is not in plan_task_indices).
    let tasks: Vec<&str> = f.tasks.iter().map(|t| t.name.as_str()).collect();
    assert_eq!(tasks, ["survey", "lift", "report"]);
    let lift = &f.tasks[1];
    assert_eq!(lift.requires.0, [("lift".to_string(), 3.0)]);
    assert_eq!(lift.duration, 5.0);
    assert_eq!(lift.from, PointSpec::At(Point::new(1.0, 2.0)));
    assert_eq!(lift.to, Some(PointSpec::At(Point::new(7.0, 2.0))));
    // The same initial and terminal configuration: no `to`.
    assert_eq!(f.tasks[0].to, None);
    assert!(f.tasks[2].requires.is_empty());
    assert_eq!(f.precedence, [("survey".to_string(), "lift".to_string())]);
    let w = imported.warnings.join("\n");
    assert!(w.contains("itags_parameters, scheduler_parameters"), "{w}");
    assert!(w.contains("left out") && w.contains("spare"), "{w}");
    // lifter-2 starts with yaw 1.57.
    assert!(w.contains("yaw is ignored"), "{w}");
    let p = load(&imported);
    assert_eq!((p.robots().len(), p.tasks().len()), (4, 3));
}

#[test]
fn traits_are_named_trait_k_by_default() {
    let imported = run(&source("wall.json"), &options(None)).unwrap();
    assert_eq!(imported.file.traits, ["trait-0", "trait-1", "trait-2"]);
}

#[test]
fn the_map_is_read_as_grstapse_reads_it() {
    let p = load(&run(&source("wall.json"), &options(None)).unwrap());
    let motion = Motion::new(&p, PlannerKind::Visibility, 0);
    let scout = motion.free_space(SpeciesId(0));
    // The wall rises from the bottom edge: x in [3, 5), y in [-2, 1.5).
    for (x, y, free) in [
        (4.0, -1.0, false),
        (4.0, 1.4, false),
        (4.0, 1.6, true),
        (4.0, 2.5, true),
        (2.9, -1.0, true),
        (5.1, -1.0, true),
        // Row 9, column 0: 127 is free; column 19: 126 is an obstacle.
        (-0.75, 2.75, true),
        (8.75, 2.75, false),
        (8.4, 2.75, true),
    ] {
        assert_eq!(scout.point_free(Point::new(x, y)), free, "({x}, {y})");
    }
    assert_eq!(
        scout.bounds().map(|b| (b.min, b.max)),
        Some((Point::new(-1.0, -2.0), Point::new(9.0, 3.0)))
    );
    // Around the wall's top corners (3, 1.5) and (5, 1.5): two legs of
    // sqrt(2^2 + 2.5^2) and 2 m across.
    let path = motion
        .plan(SpeciesId(0), Point::new(1.0, -1.0), Point::new(7.0, -1.0))
        .unwrap();
    let expected = 2.0 * (2.0f64 * 2.0 + 2.5 * 2.5).sqrt() + 2.0;
    assert!(
        (polyline_length(&path) - expected).abs() < 1e-9,
        "{path:?}: {} m, not {expected}",
        polyline_length(&path)
    );
    verify::check_path(&p, SpeciesId(0), &path).unwrap();
}

#[test]
fn a_point_in_an_obstacle_is_reported_by_validation() {
    // scout-1 starts in the wall and survey is in the 126 cell: both are
    // imported, and validation names them.
    let imported = run(&source("in_obstacle.json"), &options(None)).unwrap();
    let f = &imported.file;
    assert_eq!(f.robots[0].at, PointSpec::At(Point::new(4.0, -1.0)));
    assert_eq!(f.tasks[0].from, PointSpec::At(Point::new(8.75, 2.75)));
    let report = Problem::from_file(f, Some(&problems())).unwrap_err();
    let text = report.render(None);
    assert!(
        text.contains("robots[0].at (robot \"scout-1\")") && text.contains("occupied cell"),
        "{text}"
    );
    assert!(
        text.contains("tasks[0]") && text.contains("survey"),
        "{text}"
    );
    assert_eq!(report.errors().count(), 2, "{text}");
}

#[test]
fn an_imported_problem_solves_and_verifies() {
    let p = load(&run(&source("wall.json"), &options(None)).unwrap());
    let o = Solver::new(&p, SolveOptions::default()).solve();
    assert_eq!(o.status, Status::Solved, "{:?}", o.reason);
    assert!(verify(&p, &o.solution).is_empty());
    let plans = o.solution.tasks.as_deref().unwrap();
    let lift = plans.iter().find(|t| t.name == "lift").unwrap();
    assert_eq!(lift.coalition, ["lifter-1", "lifter-2"]);
    let survey = plans.iter().find(|t| t.name == "survey").unwrap();
    // survey (3 s after scout-1's 8.40 m walk) ends before lift starts.
    assert!(survey.end >= 3.0 + 8.403124 - 1e-6, "{}", survey.end);
    assert!(lift.start >= survey.end - 1e-9);
}

#[test]
fn maps_are_found_in_parent_folders_or_under_root() {
    // Not under problems/, but under its parent.
    let imported = run(&source("wall.json"), &options(None)).unwrap();
    let MapSpec::Object(map) = &imported.file.map else {
        panic!()
    };
    assert_eq!(map.ros.as_deref(), Some("../maps/wall.yaml"));
    // --root says where; written absolute with no output folder.
    let rooted = Options {
        root: Some(data()),
        folder: PathBuf::from("/"),
        out_dir: None,
        ..options(None)
    };
    let imported = run(&source("wall.json"), &rooted).unwrap();
    let MapSpec::Object(map) = &imported.file.map else {
        panic!()
    };
    let ros = map.ros.clone().unwrap();
    assert!(Path::new(&ros).is_absolute(), "{ros}");
    assert_eq!(
        std::fs::canonicalize(&ros).unwrap(),
        std::fs::canonicalize(data().join("maps/wall.yaml")).unwrap()
    );
    // A root without the file: every path tried is named.
    let wrong = Options {
        root: Some(problems()),
        ..options(None)
    };
    let e = run(&source("wall.json"), &wrong).unwrap_err();
    assert_eq!(
        e.entry,
        "motion_planners[0].environment_parameters.yaml_filepath"
    );
    assert!(
        e.message
            .contains(&problems().join("maps/wall.yaml").display().to_string()),
        "{e}"
    );
}

#[test]
fn a_missing_map_names_every_path_tried() {
    let mut doc = source("wall.json");
    doc["motion_planners"][1]["environment_parameters"]["yaml_filepath"] = json!("maps/none.yaml");
    let e = run(&doc, &options(None)).unwrap_err();
    assert_eq!(
        e.entry,
        "motion_planners[1].environment_parameters.yaml_filepath"
    );
    for dir in [problems(), data()] {
        let tried = std::fs::canonicalize(dir).unwrap().join("maps/none.yaml");
        assert!(e.message.contains(&tried.display().to_string()), "{e}");
    }
}

/// An edit of a source, the entry its error must name, and words the
/// message must contain.
type Case = (Box<dyn FnOnce(&mut Value)>, &'static str, &'static str);

/// The error of importing `wall.json` changed by `edit`.
fn broken(edit: impl FnOnce(&mut Value)) -> ImportError {
    let mut doc = source("wall.json");
    edit(&mut doc);
    run(&doc, &options(None)).unwrap_err()
}

#[test]
fn each_malformed_field_is_named() {
    let cases: Vec<Case> = vec![
        (
            Box::new(|d| d["species"][1]["traits"] = json!([1, 2])),
            "species[1].traits",
            "has 2 entries, species[0].traits has 3",
        ),
        (
            Box::new(|d| d["species"][0]["speed"] = json!("fast")),
            "species[0].speed",
            "expected a number",
        ),
        (
            Box::new(|d| d["species"][0]["speed"] = json!(0)),
            "species[0].speed",
            "more than 0",
        ),
        (
            Box::new(|d| d["species"][0]["bounding_radius"] = json!(-1.0)),
            "species[0].bounding_radius",
            "0 or more",
        ),
        (
            Box::new(|d| d["species"][1]["mp_index"] = json!(2)),
            "species[1].mp_index",
            "0 to 1",
        ),
        (
            Box::new(|d| d["species"][1]["traits"][0] = json!(-2)),
            "species[1].traits[0]",
            "0 or more",
        ),
        (
            Box::new(|d| d["robots"][2]["species"] = json!("crane")),
            "robots[2].species",
            "\"crane\"",
        ),
        (
            Box::new(|d| d["robots"][1]["name"] = json!("scout-1")),
            "robots[1].name",
            "taken",
        ),
        (
            Box::new(|d| d["robots"][0]["initial_configuration"]["x"] = json!(null)),
            "robots[0].initial_configuration.x",
            "expected a number",
        ),
        (
            Box::new(|d| {
                d["robots"][0]["initial_configuration"]["state_space_type"] = json!("se3")
            }),
            "robots[0].initial_configuration.state_space_type",
            "\"se3\"",
        ),
        (
            Box::new(|d| {
                d["tasks"][1]["initial_configuration"] =
                    json!({"configuration_type": "graph", "id": 3})
            }),
            "tasks[1].initial_configuration.configuration_type",
            "graph",
        ),
        (
            Box::new(|d| d["tasks"][0]["desired_traits"] = json!([1])),
            "tasks[0].desired_traits",
            "has 1 entries",
        ),
        (
            Box::new(|d| d["tasks"][0]["duration"] = json!(-3)),
            "tasks[0].duration",
            "0 or more",
        ),
        (
            Box::new(|d| {
                d["tasks"][2]
                    .as_object_mut()
                    .unwrap()
                    .remove("terminal_configuration");
            }),
            "tasks[2].terminal_configuration",
            "missing",
        ),
        (
            Box::new(|d| d["precedence_constraints"] = json!([[0, 3]])),
            "precedence_constraints[0][1]",
            "0 to 2",
        ),
        (
            Box::new(|d| d["precedence_constraints"] = json!([[1, 1]])),
            "precedence_constraints[0]",
            "itself",
        ),
        (
            Box::new(|d| d["precedence_constraints"] = json!([[0, 1, 2]])),
            "precedence_constraints[0]",
            "has 3 entries",
        ),
        (
            Box::new(|d| d["plan_task_indices"] = json!([0, 0])),
            "plan_task_indices[1]",
            "twice",
        ),
        (
            Box::new(|d| d["plan_task_indices"] = json!([4])),
            "plan_task_indices[0]",
            "0 to 3",
        ),
        (
            Box::new(|d| d["motion_planners"][0]["environment_parameters"]["dubins"] = json!(true)),
            "motion_planners[0].environment_parameters.dubins",
            "Dubins",
        ),
        (
            Box::new(|d| {
                d["motion_planners"][0]["environment_parameters"]["configuration_type"] =
                    json!("graph")
            }),
            "motion_planners[0].environment_parameters.configuration_type",
            "graph",
        ),
        (
            Box::new(|d| d["species"] = json!({})),
            "species",
            "expected an array",
        ),
        (
            Box::new(|d| d["mutex_constraints"] = json!([[0, 2]])),
            "mutex_constraints",
            "mutex constraints are not imported",
        ),
        (
            Box::new(|d| d["deadlines"] = json!([10, 20, 30])),
            "deadlines",
            "unknown key",
        ),
        (
            Box::new(|d| d["pddl"] = json!({"domain_filepath": "d.pddl"})),
            "pddl",
            "task planning",
        ),
        (
            Box::new(|d| {
                d["robot_traits_matrix_reduction"] =
                    json!({"reduction_types": [["summation", "maximum"]]})
            }),
            "robot_traits_matrix_reduction.reduction_types[0][1]",
            "summation",
        ),
    ];
    for (edit, entry, words) in cases {
        let e = broken(edit);
        assert_eq!(e.entry, entry, "{e}");
        assert!(e.message.contains(words), "{e}");
    }
}

#[test]
fn summation_reductions_and_solver_parameters_are_accepted() {
    let mut doc = source("wall.json");
    doc["robot_traits_matrix_reduction"] =
        json!({"reduction_types": [["summation", "summation"], ["summation", "summation"]]});
    doc["alpha"] = json!(0.5);
    let imported = run(&doc, &options(None)).unwrap();
    assert!(
        imported.warnings[0].contains("alpha"),
        "{:?}",
        imported.warnings
    );
}

#[test]
fn species_on_different_maps_are_refused() {
    let mut doc = source("wall.json");
    // Another map file (the same map under another name).
    let dir = std::env::temp_dir().join(format!("itags-grstapse-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(data().join("maps/wall.yaml"), dir.join("other.yaml")).unwrap();
    let other = dir.join("other.yaml").display().to_string();
    doc["motion_planners"][1]["environment_parameters"]["yaml_filepath"] = json!(other);
    let e = run(&doc, &options(None)).unwrap_err();
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(e.entry, "species[1].mp_index");
    assert!(e.message.contains("one map"), "{e}");
    // Planners on one file are one map, whatever else differs.
    assert!(run(&source("wall.json"), &options(None)).is_ok());
}

#[test]
fn a_traits_list_of_the_wrong_length_names_both_lengths() {
    let e = run(&source("wall.json"), &options(Some(&["a", "b"]))).unwrap_err();
    assert_eq!(e.entry, "--traits");
    assert!(
        e.message.contains("gives 2 names") && e.message.contains("have 3 entries"),
        "{e}"
    );
    let e = run(&source("wall.json"), &options(Some(&["a", "b", "a"]))).unwrap_err();
    assert_eq!(e.entry, "--traits");
}

#[test]
fn a_bad_convention_is_named_by_validation() {
    let mut imported = run(&source("wall.json"), &options(None)).unwrap();
    let MapSpec::Object(map) = &mut imported.file.map else {
        panic!()
    };
    map.convention = Some("grstaps".into());
    let text = Problem::from_file(&imported.file, Some(&problems()))
        .unwrap_err()
        .render(None);
    assert!(
        text.contains("map.convention") && text.contains("\"grstapse\""),
        "{text}"
    );
}

#[test]
fn under_map_servers_convention_the_same_files_mean_another_map() {
    // The point of the convention: without it, the wall hangs from the top
    // (and negate: 1 inverts the image), so scout-1's start would not be
    // where grstapse puts it.
    let mut imported = run(&source("wall.json"), &options(None)).unwrap();
    let MapSpec::Object(map) = &mut imported.file.map else {
        panic!()
    };
    map.convention = None;
    assert!(Problem::from_file(&imported.file, Some(&problems())).is_err());
}

#[test]
fn the_grstapse_convention_reads_only_what_grstapse_reads() {
    use itags::world::ros::{CellState, MapConvention, load_as};
    let dir = std::env::temp_dir().join(format!("itags-grstapse-yaml-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // No negate or thresholds, and an origin of two numbers: enough for
    // grstapse, not for map_server.
    std::fs::write(
        dir.join("m.yaml"),
        "image: m.pgm\nresolution: 1.0\norigin: [10.0, 20.0]\n",
    )
    .unwrap();
    // 3 x 2: top row of the file 0 126 127, bottom 255 128 200.
    std::fs::write(dir.join("m.pgm"), "P2\n3 2\n255\n0 126 127\n255 128 200\n").unwrap();
    let g = load_as(&dir.join("m.yaml"), MapConvention::Grstapse).unwrap();
    assert_eq!(g.origin, Point::new(10.0, 20.0));
    // Row 0 of the grid (the bottom, y in [20, 21)) is the file's first.
    let states: Vec<CellState> = (0..2)
        .flat_map(|row| (0..3).map(move |col| (col, row)))
        .map(|(col, row)| g.state(col, row))
        .collect();
    use CellState::{Free, Occupied};
    assert_eq!(states, [Occupied, Occupied, Free, Free, Free, Free]);
    assert_eq!(g.cell_at(Point::new(11.5, 20.5)), Some((1, 0)));
    let e = load_as(&dir.join("m.yaml"), MapConvention::MapServer).unwrap_err();
    assert!(
        e.to_string().contains("origin") || e.to_string().contains("negate"),
        "{e}"
    );
    // grstapse reads PGM only, one byte per sample.
    std::fs::write(dir.join("m.pgm"), b"P5\n1 1\n65535\n\x00\x01").unwrap();
    let e = load_as(&dir.join("m.yaml"), MapConvention::Grstapse).unwrap_err();
    assert!(e.to_string().contains("one byte per sample"), "{e}");
    std::fs::write(dir.join("m.pgm"), b"\x89PNG\r\n\x1a\nrest").unwrap();
    let e = load_as(&dir.join("m.yaml"), MapConvention::Grstapse).unwrap_err();
    assert!(e.to_string().contains("PGM images only"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}
