//! One test per class of mistake a user can make in a problem file: each
//! feeds a malformed file and checks that the message names the right item
//! (path, name, numbers) and where it is.

use itags::problem::{Diagnostic, Location, Problem, ProblemFile, Report, Severity};
use serde_json::{Value, json};

/// A small valid problem whose numbers the tests below refer to.
///
/// Map 100 x 100 with one building [40, 60]^2 that blocks ground. Trucks
/// (ground, water 10, radius 1) and a drone (air, camera 1). Team water: 20.
fn base() -> Value {
    json!({
        "format": "itags-problem/1",
        "name": "base",
        "traits": ["water", "camera"],
        "map": {
            "bounds": {"min": [0, 0], "max": [100, 100]},
            "obstacles": [
                {"name": "block", "polygon": [[40, 40], [60, 40], [60, 60], [40, 60]], "blocks": ["ground"]}
            ]
        },
        "places": {"depot": [90, 90]},
        "species": [
            {"name": "truck", "traits": {"water": 10}, "speed": 5, "radius": 1, "space": "ground"},
            {"name": "drone", "traits": {"camera": 1}, "speed": 10, "radius": 0.5, "space": "air"}
        ],
        "robots": [
            {"name": "t1", "species": "truck", "at": [10, 10]},
            {"name": "t2", "species": "truck", "at": [10, 20]},
            {"name": "d1", "species": "drone", "at": [50, 50]}
        ],
        "tasks": [
            {"name": "fire", "requires": {"water": 15}, "duration": 30, "from": [30, 30]},
            {"name": "photo", "requires": {"camera": 1}, "duration": 5, "from": [50, 50]},
            {"name": "deliver", "requires": {"water": 5}, "duration": 10, "from": [20, 80], "to": "depot"}
        ],
        "precedence": [["fire", "deliver"]],
        "mutex": [["fire", "photo"]]
    })
}

fn text(v: &Value) -> String {
    serde_json::to_string_pretty(v).unwrap()
}

fn parse(v: &Value) -> Result<(Problem, Vec<Diagnostic>), Report> {
    Problem::parse(&text(v), None)
}

/// The diagnostics of a file that must be invalid.
fn errors_of(v: &Value) -> Vec<Diagnostic> {
    match parse(v) {
        Ok(_) => panic!("expected the file to be invalid:\n{}", text(v)),
        Err(report) => report.errors().cloned().collect(),
    }
}

/// The single error at `path` whose text contains every `needle`.
#[track_caller]
fn expect_error(v: &Value, path: &str, needles: &[&str]) -> Diagnostic {
    let errors = errors_of(v);
    let found: Vec<&Diagnostic> = errors
        .iter()
        .filter(|d| d.path.to_string() == path)
        .collect();
    assert_eq!(
        found.len(),
        1,
        "expected one error at {path}, got:\n{}",
        itags::problem::render(&errors, None)
    );
    let d = found[0];
    let rendered = d.to_string();
    for n in needles {
        assert!(rendered.contains(n), "{rendered:?} does not contain {n:?}");
    }
    assert!(d.location.is_some(), "no location for {rendered}");
    d.clone()
}

fn mutated(f: impl FnOnce(&mut Value)) -> Value {
    let mut v = base();
    f(&mut v);
    v
}

#[test]
fn base_problem_is_valid_with_dense_matrices() {
    let (p, warnings) = parse(&base()).unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(p.robot_traits().row(0), &[10.0, 0.0]);
    assert_eq!(p.robot_traits().row(2), &[0.0, 1.0]);
    assert_eq!(p.desired_traits().row(2), &[5.0, 0.0]);
    // "deliver" goes to the depot: its terminal point is the place's point.
    let deliver = &p.tasks()[2];
    assert_eq!(
        p.point(deliver.to.point),
        itags::geometry::Point::new(90.0, 90.0)
    );
    assert!(p.network().precedes(0, 2));
}

#[test]
fn json_syntax_error_has_line_and_column() {
    // Line 3 lacks the comma after "name": the parser stops at line 4, column 3.
    let text = "{\n  \"format\": \"itags-problem/1\",\n  \"name\": \"x\"\n  \"traits\": []\n}";
    let report = Problem::parse(text, None).unwrap_err();
    let d = &report.diagnostics[0];
    assert_eq!(d.location, Some(Location { line: 4, column: 3 }));
    assert!(d.message.contains("expected `,` or `}`"), "{}", d.message);
    // A truncated file reports its end.
    let report = Problem::parse("{\n  \"format\": ", None).unwrap_err();
    assert!(report.diagnostics[0].message.contains("EOF"));
    assert_eq!(report.diagnostics[0].location.unwrap().line, 2);
}

#[test]
fn type_error_names_the_path() {
    let v = mutated(|v| v["tasks"][1]["duration"] = json!("five"));
    let report = parse(&v).unwrap_err();
    let d = &report.diagnostics[0];
    assert_eq!(d.path.to_string(), "tasks[1].duration");
    assert!(
        d.message.contains("invalid type: string \"five\""),
        "{}",
        d.message
    );
    assert!(d.location.is_some());
}

#[test]
fn unknown_format_version() {
    let v = mutated(|v| v["format"] = json!("itags-problem/2"));
    expect_error(
        &v,
        "format",
        &[
            "unknown format version \"itags-problem/2\"",
            "itags-problem/1",
        ],
    );
    let v = mutated(|v| v["format"] = json!("itags-solution/1"));
    expect_error(&v, "format", &["solution file", "itags verify"]);
    let v = mutated(|v| {
        v.as_object_mut().unwrap().remove("format");
    });
    expect_error(&v, "(document)", &["missing key \"format\""]);
}

#[test]
fn duplicate_names() {
    let v = mutated(|v| v["robots"][1]["name"] = json!("t1"));
    let d = expect_error(&v, "robots[1].name", &["duplicate robot name \"t1\""]);
    // robots[1] is on the line after robots[0]'s in the pretty text.
    assert!(d.location.unwrap().line > 1);
    let v = mutated(|v| v["tasks"][2]["name"] = json!("fire"));
    expect_error(&v, "tasks[2].name", &["duplicate task name \"fire\""]);
    let v = mutated(|v| v["species"][1]["name"] = json!("truck"));
    expect_error(&v, "species[1].name", &["duplicate species name \"truck\""]);
    let v = mutated(|v| v["traits"] = json!(["water", "camera", "water"]));
    expect_error(&v, "traits[2]", &["duplicate trait name \"water\""]);
    let v = mutated(|v| {
        let o = v["map"]["obstacles"][0].clone();
        v["map"]["obstacles"].as_array_mut().unwrap().push(o);
    });
    expect_error(
        &v,
        "map.obstacles[1].name",
        &["duplicate obstacle name \"block\""],
    );
}

#[test]
fn repeated_keys_in_trait_maps_and_places_are_errors() {
    // serde_json::Value cannot hold a repeated key, so write the text by hand.
    let t = text(&base()).replacen("\"water\": 15", "\"water\": 15, \"water\": 3", 1);
    let report = Problem::parse(&t, None).unwrap_err();
    let d = report.errors().next().unwrap();
    assert_eq!(d.path.to_string(), "tasks[0].requires.water");
    assert!(d.message.contains("trait \"water\" appears twice"));
    let t = text(&base()).replacen("\"depot\": [", "\"depot\": [1, 1], \"depot\": [", 1);
    let report = Problem::parse(&t, None).unwrap_err();
    assert!(
        report
            .errors()
            .any(|d| d.message.contains("duplicate place name \"depot\""))
    );
}

#[test]
fn unknown_references_suggest_the_closest_name() {
    let v = mutated(|v| v["tasks"][0]["requires"] = json!({"watr": 15}));
    expect_error(
        &v,
        "tasks[0].requires.watr",
        &[
            "task \"fire\"",
            "unknown trait \"watr\"",
            "did you mean \"water\"",
        ],
    );
    let v = mutated(|v| v["robots"][0]["species"] = json!("truk"));
    expect_error(
        &v,
        "robots[0].species",
        &[
            "robot \"t1\"",
            "unknown species \"truk\"",
            "did you mean \"truck\"",
        ],
    );
    let v = mutated(|v| v["tasks"][2]["to"] = json!("depto"));
    expect_error(
        &v,
        "tasks[2].to",
        &["unknown place \"depto\"", "did you mean \"depot\""],
    );
    let v = mutated(|v| v["precedence"][0][1] = json!("delivr"));
    expect_error(
        &v,
        "precedence[0][1]",
        &["unknown task \"delivr\"", "did you mean \"deliver\""],
    );
    let v = mutated(|v| v["mutex"][0][0] = json!("nothing-like-it"));
    let d = expect_error(
        &v,
        "mutex[0][0]",
        &[
            "unknown task \"nothing-like-it\"",
            "known tasks: deliver, fire, photo",
        ],
    );
    assert!(!d.to_string().contains("did you mean"));
    let v = mutated(|v| v["species"][0]["traits"] = json!({"wather": 10}));
    expect_error(
        &v,
        "species[0].traits.wather",
        &["species \"truck\"", "unknown trait"],
    );
}

#[test]
fn negative_and_non_finite_numbers() {
    let v = mutated(|v| v["tasks"][1]["duration"] = json!(-5));
    expect_error(
        &v,
        "tasks[1].duration",
        &["task \"photo\"", "duration is -5", "must not be negative"],
    );
    let v = mutated(|v| v["species"][1]["traits"]["camera"] = json!(-1));
    expect_error(
        &v,
        "species[1].traits.camera",
        &["species \"drone\"", "-1", "must not be negative"],
    );
    let v = mutated(|v| v["tasks"][0]["requires"]["water"] = json!(-15));
    expect_error(&v, "tasks[0].requires.water", &["-15"]);
    // JSON cannot spell infinity; 1e999 overflows and is refused by the parser.
    let t = text(&base()).replacen("\"duration\": 30", "\"duration\": 1e999", 1);
    let report = Problem::parse(&t, None).unwrap_err();
    assert!(
        report.diagnostics[0]
            .message
            .contains("number out of range")
    );
    // A document built in code can hold non-finite numbers.
    let mut file: ProblemFile = serde_json::from_value(base()).unwrap();
    file.tasks[0].duration = f64::NAN;
    file.species[0].speed = f64::INFINITY;
    file.robots[0].at =
        itags::problem::file::PointSpec::At(itags::geometry::Point::new(f64::NAN, 1.0));
    let report = Problem::from_file(&file, None).unwrap_err();
    let paths: Vec<String> = report.errors().map(|d| d.path.to_string()).collect();
    assert_eq!(
        paths,
        ["species[0].speed", "robots[0].at", "tasks[0].duration"]
    );
    assert!(
        report
            .errors()
            .all(|d| d.message.contains("not finite") || d.message.contains("not a finite"))
    );
}

#[test]
fn speed_must_be_positive_and_radius_not_negative() {
    let v = mutated(|v| v["species"][0]["speed"] = json!(0));
    expect_error(
        &v,
        "species[0].speed",
        &["species \"truck\"", "speed is 0", "greater than 0"],
    );
    let v = mutated(|v| v["species"][0]["speed"] = json!(-3));
    expect_error(&v, "species[0].speed", &["speed is -3"]);
    let v = mutated(|v| v["species"][1]["radius"] = json!(-0.5));
    expect_error(
        &v,
        "species[1].radius",
        &["species \"drone\"", "radius is -0.5"],
    );
    // Radius 0 is a point robot, allowed.
    assert!(parse(&mutated(|v| v["species"][1]["radius"] = json!(0))).is_ok());
}

#[test]
fn polygon_defects() {
    let path = "map.obstacles[0].polygon";
    let set = |poly: Value| mutated(|v| v["map"]["obstacles"][0]["polygon"] = poly);
    expect_error(
        &set(json!([[0, 0], [1, 0]])),
        path,
        &["obstacle \"block\"", "has 2 points", "at least 3"],
    );
    expect_error(
        &set(json!([[40, 40], [60, 40], [60, 60], [40, 40]])),
        path,
        &["repeats point (40, 40) at positions 0 and 3"],
    );
    expect_error(
        &set(json!([[40, 40], [60, 60], [60, 40], [40, 60]])),
        path,
        &[
            "intersects itself",
            "edge 0 (40, 40)-(60, 60)",
            "edge 2 (60, 40)-(40, 60)",
        ],
    );
    let v = mutated(|v| {
        v["map"]["regions"] =
            json!([{"name": "road", "polygon": [[0, 0], [1, 1], [2, 2]], "spaces": ["ground"]}])
    });
    expect_error(
        &v,
        "map.regions[0].polygon",
        &["region \"road\"", "zero area"],
    );
}

#[test]
fn bounds_must_not_be_empty() {
    let v = mutated(|v| v["map"]["bounds"] = json!({"min": [0, 0], "max": [0, 100]}));
    expect_error(&v, "map.bounds", &["empty or not finite"]);
}

#[test]
fn precedence_cycles_are_printed_and_self_loops_refused() {
    let v = mutated(|v| {
        v["precedence"] = json!([["fire", "deliver"], ["deliver", "photo"], ["photo", "fire"]]);
        v["mutex"] = json!([]);
    });
    expect_error(
        &v,
        "precedence[2]",
        &["precedence cycle: fire -> deliver -> photo -> fire"],
    );
    let v = mutated(|v| v["precedence"] = json!([["photo", "photo"]]));
    expect_error(
        &v,
        "precedence[0]",
        &["task \"photo\" cannot precede itself"],
    );
}

#[test]
fn mutex_with_itself() {
    let v = mutated(|v| v["mutex"] = json!([["photo", "photo"]]));
    expect_error(
        &v,
        "mutex[0]",
        &["task \"photo\" cannot be mutually exclusive with itself"],
    );
}

#[test]
fn points_outside_the_bounds() {
    let v = mutated(|v| v["tasks"][0]["from"] = json!([130, 30]));
    expect_error(
        &v,
        "tasks[0].from",
        &[
            "task \"fire\"",
            "(130, 30) is outside the map bounds (0, 0) to (100, 100)",
        ],
    );
    let v = mutated(|v| v["places"]["depot"] = json!([90, -1]));
    expect_error(
        &v,
        "places.depot",
        &["place \"depot\"", "outside the map bounds"],
    );
    let v = mutated(|v| v["robots"][0]["at"] = json!([-5, 10]));
    expect_error(
        &v,
        "robots[0].at",
        &["robot \"t1\"", "outside the map bounds"],
    );
}

#[test]
fn robot_starting_in_an_obstacle_of_its_space() {
    let v = mutated(|v| v["robots"][0]["at"] = json!([50, 45]));
    expect_error(
        &v,
        "robots[0].at",
        &[
            "robot \"t1\"",
            "cannot start at (50, 45)",
            "obstacle \"block\"",
            "blocks ground",
        ],
    );
    // Outside the building but closer than the truck's radius 1: 60.5 is 0.5 away.
    let v = mutated(|v| v["robots"][0]["at"] = json!([60.5, 50]));
    expect_error(
        &v,
        "robots[0].at",
        &["within radius 1 of obstacle \"block\""],
    );
    // 1.0 away touches without overlap: allowed.
    assert!(parse(&mutated(|v| v["robots"][0]["at"] = json!([61, 50]))).is_ok());
    // The drone starts over the building (base problem): air is not blocked.
    assert!(parse(&base()).is_ok());
    // A disc that leaves the bounds: the truck at x = 0.5 with radius 1.
    let v = mutated(|v| v["robots"][1]["at"] = json!([0.5, 20]));
    expect_error(
        &v,
        "robots[1].at",
        &["radius 1 there leaves the map bounds"],
    );
    // Outside every region of its space.
    let v = mutated(|v| {
        v["map"]["regions"] =
            json!([{"polygon": [[0, 0], [35, 0], [35, 100], [0, 100]], "spaces": ["ground"]}]);
        v["tasks"][2]["to"] = json!([20, 90]);
        v.as_object_mut().unwrap().remove("places");
    });
    // Every ground point lies on the road x < 35: valid.
    assert!(parse(&v).is_ok());
    let v2 = mutated(|v| {
        v["map"]["regions"] =
            json!([{"polygon": [[0, 0], [35, 0], [35, 100], [0, 100]], "spaces": ["ground"]}]);
        v["robots"][0]["at"] = json!([70, 10]);
    });
    expect_error(
        &v2,
        "robots[0].at",
        &["outside every region of space ground"],
    );
}

#[test]
fn task_point_no_contributing_species_can_stand_on() {
    // "fire" needs water; only trucks have it and (50, 50) is inside the building.
    let v = mutated(|v| v["tasks"][0]["from"] = json!([50, 50]));
    expect_error(
        &v,
        "tasks[0].from",
        &[
            "task \"fire\"",
            "no species that can contribute",
            "(50, 50)",
            "truck: it is inside or within radius 1 of obstacle \"block\"",
        ],
    );
    // The same point is fine for "photo": the drone flies.
    assert!(parse(&base()).is_ok());
    // A terminal point inside the building.
    let v = mutated(|v| v["tasks"][2]["to"] = json!([45, 55]));
    expect_error(&v, "tasks[2].to", &["task \"deliver\"", "(45, 55)"]);
}

#[test]
fn task_requiring_more_than_the_team_has() {
    let v = mutated(|v| v["tasks"][0]["requires"]["water"] = json!(25));
    expect_error(
        &v,
        "tasks[0].requires.water",
        &[
            "task \"fire\"",
            "requires water 25, but the whole team has only 20",
        ],
    );
    // Exactly the team's total is enough.
    assert!(parse(&mutated(|v| v["tasks"][0]["requires"]["water"] = json!(20))).is_ok());
    // A trait nobody has.
    let v = mutated(|v| {
        v["traits"] = json!(["water", "camera", "lift"]);
        v["tasks"][1]["requires"]["lift"] = json!(1);
    });
    expect_error(
        &v,
        "tasks[1].requires.lift",
        &["requires lift 1, but the whole team has only 0"],
    );
}

/// Extreme numbers in messages are written as people write them, not as
/// hundreds of digits (they once were: `requires camera 0.000...0005`),
/// and a sum over no robot is 0, not -0.
#[test]
fn messages_write_extreme_numbers_briefly() {
    let v = mutated(|v| {
        v["species"][1]["traits"]["camera"] = json!(1e-300);
        v["tasks"][1]["requires"]["camera"] = json!(5e-300);
    });
    let d = expect_error(
        &v,
        "tasks[1].requires.camera",
        &["requires camera 5e-300, but the whole team has only 1e-300"],
    );
    assert!(d.to_string().len() < 200, "{d}");
    // "photo" is inside the building: only the drone stands there, and it
    // has no water.
    let v = mutated(|v| v["tasks"][1]["requires"]["water"] = json!(5));
    expect_error(
        &v,
        "tasks[1].requires.water",
        &["can stand at the task's from and to have only 0 (the team has 20)"],
    );
    // Points too.
    let v = mutated(|v| v["robots"][0]["at"] = json!([5e-324, 10]));
    let d = expect_error(
        &v,
        "robots[0].at",
        &["(5e-324, 10)", "leaves the map bounds"],
    );
    assert!(d.to_string().len() < 200, "{d}");
}

/// A polygon that is not on one line but encloses next to nothing is
/// rejected for what it is, not as "all points on a line".
#[test]
fn a_sliver_polygon_is_too_small_not_collinear() {
    let v = mutated(|v| {
        v["map"]["obstacles"][0]["polygon"] = json!([
            [40, 40],
            [40.00001, 40],
            [40.00001, 40.00001],
            [40, 40.00001]
        ])
    });
    let d = expect_error(
        &v,
        "map.obstacles[0].polygon",
        &[
            "obstacle \"block\"",
            "encloses only 1.00e-10 square map units",
            "too small or too thin",
        ],
    );
    assert!(!d.to_string().contains("on a line"), "{d}");
}

#[test]
fn solver_options_out_of_range() {
    let v = mutated(|v| {
        v["solver"] = json!({"alpha": 1.5, "planner": "rrt", "algorithm": "itags", "node_limit": 0})
    });
    expect_error(&v, "solver.alpha", &["alpha is 1.5", "[0, 1]"]);
    expect_error(
        &v,
        "solver.planner",
        &["unknown planner \"rrt\"", "lazy-prm, visibility, straight"],
    );
    expect_error(&v, "solver.node_limit", &["node_limit is 0"]);
    let v = mutated(|v| {
        v["solver"] = json!({"alpha": 0.25, "planner": "visibility", "seed": 3, "time_limit": 10})
    });
    let (p, _) = parse(&v).unwrap();
    assert_eq!(p.solver_defaults().alpha, Some(0.25));
}

#[test]
fn map_file_references() {
    let v = mutated(|v| v["map"] = json!({"file": "city.gml", "format": "shapefile"}));
    expect_error(
        &v,
        "map.format",
        &["unknown map format \"shapefile\"", "robocup-gml"],
    );
    let v = mutated(|v| {
        v["map"] = json!({"file": "no-such-map.gml", "format": "robocup-gml"});
        v.as_object_mut().unwrap().remove("places");
        v["tasks"][2]["to"] = json!([1, 1]);
    });
    let report =
        Problem::parse(&text(&v), Some(std::path::Path::new("/nonexistent-dir"))).unwrap_err();
    assert!(
        report
            .errors()
            .any(|d| d.path.to_string() == "map.file" && d.message.contains("does not exist"))
    );
    let v = mutated(|v| v["map"] = json!("closed"));
    let report = parse(&v).unwrap_err();
    assert_eq!(report.diagnostics[0].path.to_string(), "map");
    assert!(report.diagnostics[0].message.contains("expected \"open\""));
}

#[test]
fn warnings_for_unused_traits_useless_robots_and_unknown_keys() {
    let v = mutated(|v| {
        v["traits"] = json!(["water", "camera", "lift"]);
        v["species"][1]["traits"] = json!({"lift": 2});
        v["tasks"][1]["requires"] = json!({"water": 1});
        v["tasks"][1]["from"] = json!([30, 70]);
        v["tasks"][0]["colour"] = json!("red");
    });
    let (_, warnings) = parse(&v).unwrap();
    let text: Vec<String> = warnings.iter().map(|d| d.to_string()).collect();
    assert!(warnings.iter().all(|d| d.severity == Severity::Warning));
    let has = |path: &str, needle: &str| {
        warnings
            .iter()
            .any(|d| d.path.to_string() == path && d.to_string().contains(needle))
    };
    assert!(
        has("traits[1]", "no task requires trait \"camera\""),
        "{text:#?}"
    );
    assert!(
        has("traits[2]", "no task requires trait \"lift\""),
        "{text:#?}"
    );
    assert!(has("robots[2]", "robot \"d1\""), "{text:#?}");
    assert!(
        has("tasks[0].colour", "unknown key \"colour\" is ignored"),
        "{text:#?}"
    );
    assert_eq!(warnings.len(), 4, "{text:#?}");
}

/// A key within two edits of a known one is a typo, and an error: ignored,
/// it would silently change what the problem means.
#[test]
fn a_misspelt_key_is_an_error_naming_the_key_meant() {
    for (edit, path, meant) in [
        (("tasks", "requries"), "tasks[0].requries", "requires"),
        (("tasks", "duraton"), "tasks[0].duraton", "duration"),
        (("species", "sped"), "species[0].sped", "speed"),
        (("robots", "At"), "robots[0].At", "at"),
    ] {
        let v = mutated(|v| v[edit.0][0][edit.1] = json!(1));
        let report = parse(&v).unwrap_err();
        let d = report
            .errors()
            .find(|d| d.path.to_string() == path)
            .unwrap_or_else(|| panic!("{path}: {}", report.render(None)));
        assert!(
            d.message.contains(&format!("did you mean \"{meant}\"")),
            "{path}: {}",
            d.message
        );
    }
    // Top level and solver options too.
    let v = mutated(|v| v["precedense"] = json!([]));
    assert!(
        parse(&v)
            .unwrap_err()
            .render(None)
            .contains("did you mean \"precedence\"")
    );
    let v = mutated(|v| v["solver"] = json!({"alpah": 0.5}));
    assert!(
        parse(&v)
            .unwrap_err()
            .render(None)
            .contains("did you mean \"alpha\"")
    );
}

#[test]
fn five_mistakes_are_all_reported() {
    let v = mutated(|v| {
        v["tasks"][0]["requires"] = json!({"watr": 15}); // unknown trait
        v["robots"][1]["name"] = json!("t1"); // duplicate robot
        v["species"][1]["speed"] = json!(0); // speed <= 0
        v["precedence"] = json!([["fire", "deliver"], ["deliver", "fire"]]); // cycle
        v["tasks"][1]["from"] = json!([150, 50]); // outside the bounds
    });
    let errors = errors_of(&v);
    let paths: Vec<String> = errors.iter().map(|d| d.path.to_string()).collect();
    assert_eq!(
        paths,
        [
            "species[1].speed",
            "robots[1].name",
            "tasks[0].requires.watr",
            "tasks[1].from",
            "precedence[1]"
        ],
        "{}",
        itags::problem::render(&errors, None)
    );
    // Sorted by where they are in the file.
    let lines: Vec<usize> = errors.iter().map(|d| d.location.unwrap().line).collect();
    assert!(lines.windows(2).all(|w| w[0] <= w[1]), "{lines:?}");
}

#[test]
fn milestone_needs_no_robot_and_point_checks_skip_it() {
    let v = mutated(|v| {
        v["tasks"]
            .as_array_mut()
            .unwrap()
            .push(json!({"name": "healed", "duration": 0, "from": [50, 50]}));
        v["precedence"]
            .as_array_mut()
            .unwrap()
            .push(json!(["deliver", "healed"]));
    });
    let (p, warnings) = parse(&v).unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    assert!(p.tasks()[3].is_milestone());
}

#[test]
fn text_that_is_not_a_problem_file_says_what_one_is() {
    let render = |text: &str| {
        Problem::parse(text, None)
            .expect_err("not a problem")
            .render(Some("p.json"))
    };
    assert_eq!(
        render("  \n"),
        "p.json: error: the file is empty\n    help: a problem file is a JSON object, \
         {\"format\": \"itags-problem/1\", ...} (see docs/format.md)\n"
    );
    let yaml = render("name: x\nrobots: []\n");
    assert!(
        yaml.starts_with("p.json:1:2: error: not JSON (expected ident)\n"),
        "{yaml}"
    );
    assert!(
        yaml.contains("YAML, TOML and other formats are not read"),
        "{yaml}"
    );
    // JSON cut short: where, counted from column 1, and the JSON hint.
    let cut = render("{\"format\": \"itags-problem/1\",\n");
    assert!(
        cut.starts_with("p.json:2:1: error: EOF while parsing"),
        "{cut}"
    );
    assert!(cut.contains("fix the JSON syntax"), "{cut}");
    let missing = Problem::load(std::path::Path::new("/nonexistent/p.json"))
        .expect_err("no such file")
        .render(Some("p.json"));
    assert!(
        missing.starts_with("p.json: error: cannot read /nonexistent/p.json: "),
        "{missing}"
    );
}
