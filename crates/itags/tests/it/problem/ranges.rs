//! Numbers are bounded (problem::ranges): problems that once crashed the
//! solver or got a wrong answer from extreme numbers are rejected by
//! validation, naming the number; numbers at the edges of their ranges
//! solve and verify.

use std::path::PathBuf;

use itags::problem::ranges;
use itags::solution::verify;
use itags::{Problem, SolveOptions, Status, solve};
use serde_json::Value;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/repro")
        .join(name)
}

#[test]
fn reproducers_are_rejected_naming_the_number() {
    let cases = [
        (
            "huge_bounds.json",
            "map.bounds",
            "(-1e154, -1e154) is farther than 1e7 m",
        ),
        (
            "huge_time_limit.json",
            "solver.time_limit",
            "time_limit is 1e20; it must be between 0 and 1e9",
        ),
        (
            "tiny_speed.json",
            "species[0].speed",
            "speed is 5e-324; it must be between 0.001 and 100000",
        ),
        (
            "huge_durations.json",
            "tasks[0].duration",
            "duration is 1e308; it must be between 0 and 1e7",
        ),
        (
            "tiny_radius.json",
            "species[0].radius",
            "radius is 1e-9; it must be 0 or between 0.001 and 10000",
        ),
        (
            "far_vertex.json",
            "map.obstacles[13]",
            "(719.52, 1e30) is farther than 1e7 m",
        ),
        (
            "wrong_times.json",
            "tasks[19].duration",
            "duration is 1e308",
        ),
    ];
    for (file, path, words) in cases {
        let report = match Problem::load(&data(file)) {
            Ok(_) => panic!("{file}: accepted"),
            Err(report) => report,
        };
        let text = report.render(Some(file));
        let line = text
            .lines()
            .find(|l| l.contains(path))
            .unwrap_or_else(|| panic!("{file}: no error at {path}:\n{text}"));
        assert!(
            line.contains("error") && line.contains(words),
            "{file}: {line}"
        );
        assert!(text.contains("Ranges"), "{file}: no hint:\n{text}");
    }
}

/// `examples/small.json` (buildings, two spaces) with `edit` applied.
fn small(edit: impl Fn(&mut Value)) -> Problem {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/small.json");
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    edit(&mut v);
    Problem::parse(&v.to_string(), Some(path.parent().unwrap()))
        .unwrap_or_else(|r| panic!("{}", r.render(None)))
        .0
}

/// A change to a problem's JSON.
type Edit = Box<dyn Fn(&mut Value)>;

fn each(v: &mut Value, list: &str, key: &str, value: f64) {
    for item in v[list].as_array_mut().unwrap() {
        item[key] = value.into();
    }
}

#[test]
fn numbers_at_the_edges_of_their_ranges_solve_and_verify() {
    let (lo, hi) = ranges::SPEED;
    let variants: Vec<(&str, Edit)> = vec![
        (
            "slowest",
            Box::new(move |v| each(v, "species", "speed", lo)),
        ),
        (
            "fastest",
            Box::new(move |v| each(v, "species", "speed", hi)),
        ),
        (
            "smallest radius",
            Box::new(|v| each(v, "species", "radius", ranges::RADIUS.0)),
        ),
        (
            "longest tasks",
            Box::new(|v| each(v, "tasks", "duration", ranges::DURATION)),
        ),
        (
            "widest map",
            Box::new(|v| {
                let c = ranges::COORDINATE;
                v["map"]["bounds"] = serde_json::json!({"min": [-c, -c], "max": [c, c]});
            }),
        ),
    ];
    for (name, edit) in variants {
        let p = small(edit);
        let o = solve(&p, SolveOptions::default());
        assert_eq!(o.status, Status::Solved, "{name}: {:?}", o.reason);
        let makespan = o.solution.makespan.unwrap();
        assert!(makespan.is_finite() && makespan > 0.0, "{name}: {makespan}");
        let v = verify(&p, &o.solution);
        assert!(v.is_empty(), "{name}: {v:#?}");
    }
}

#[test]
fn just_outside_the_ranges_is_an_error() {
    let cases: Vec<(&str, Edit)> = vec![
        (
            "species[0].speed",
            Box::new(|v| v["species"][0]["speed"] = (ranges::SPEED.0 / 2.0).into()),
        ),
        (
            "species[0].radius",
            Box::new(|v| v["species"][0]["radius"] = (ranges::RADIUS.0 / 2.0).into()),
        ),
        (
            "tasks[0].duration",
            Box::new(|v| v["tasks"][0]["duration"] = (ranges::DURATION * 2.0).into()),
        ),
        (
            "species[0].traits",
            Box::new(|v| v["species"][0]["traits"]["water"] = (ranges::TRAIT * 2.0).into()),
        ),
        (
            "map.bounds",
            Box::new(|v| v["map"]["bounds"]["max"][0] = (ranges::COORDINATE * 2.0).into()),
        ),
    ];
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/small.json");
    let text = std::fs::read_to_string(&path).unwrap();
    for (at, edit) in cases {
        let mut v: Value = serde_json::from_str(&text).unwrap();
        edit(&mut v);
        let report = Problem::parse(&v.to_string(), Some(path.parent().unwrap()))
            .err()
            .unwrap_or_else(|| panic!("{at}: accepted"));
        let rendered = report.render(None);
        assert!(
            rendered.contains(at) && rendered.contains("error"),
            "{at}:\n{rendered}"
        );
    }
}
