//! Seams and corners: the motion layer and the verifier agree on which
//! short pieces of a point robot's path are free. A seam (two touching
//! obstacles, an obstacle touching the bounds) is closed however short the
//! piece along it, and a piece leaving a corner of the bounds into the open
//! is free however short. Both once probed at distances of their own
//! (geometry::seam_probe now): the verifier rejected valid legs from a
//! corner, and the planner let short pieces through seams.

use std::path::PathBuf;

use itags::geometry::Point;
use itags::motion::Motion;
use itags::problem::{PlannerKind, SpeciesId};
use itags::solution::verify::{check_path, verify};
use itags::{Problem, SolveOptions, Status, solve};
use serde_json::json;

/// Bounds [0, 1]^2 with obstacles: `edge` touching the right side of the
/// bounds, `left` and `right` touching each other along x = 0.4, `near`
/// 1e-9 from the left side of the bounds; one point robot species.
fn problem() -> Problem {
    let rect = |x0: f64, y0: f64, x1: f64, y1: f64| json!([[x0, y0], [x1, y0], [x1, y1], [x0, y1]]);
    let v = json!({
        "format": "itags-problem/1", "name": "seams", "traits": ["q"],
        "map": {"bounds": {"min": [0, 0], "max": [1, 1]}, "obstacles": [
            {"name": "edge", "polygon": rect(0.9, 0.2, 1.0, 0.4), "blocks": ["ground"]},
            {"name": "left", "polygon": rect(0.2, 0.2, 0.4, 0.4), "blocks": ["ground"]},
            {"name": "right", "polygon": rect(0.4, 0.2, 0.6, 0.4), "blocks": ["ground"]},
            {"name": "near", "polygon": rect(1e-9, 0.6, 0.3, 0.8), "blocks": ["ground"]},
        ]},
        "species": [{"name": "s", "traits": {"q": 1}, "speed": 1, "space": "ground"}],
        "robots": [{"name": "r", "species": "s", "at": [0.5, 0.5]}],
        "tasks": [{"name": "t", "requires": {"q": 1}, "duration": 1, "from": [0.5, 0.9]}],
    });
    Problem::parse(&v.to_string(), None)
        .unwrap_or_else(|r| panic!("{}", r.render(None)))
        .0
}

#[test]
fn planner_and_verifier_agree_on_seams_and_corners() {
    let p = problem();
    let motion = Motion::new(&p, PlannerKind::Visibility, 0);
    let s = SpeciesId::from(0);
    let space = motion.free_space(s);
    let pt = Point::new;
    let up = |x: f64, y: f64, len: f64| (pt(x, y), pt(x, y + len));
    let cases = [
        // Leaving a corner of the bounds into the open.
        ("corner, 2.8e-9", (pt(0.0, 0.0), pt(2e-9, 2e-9)), true),
        (
            "corner, 1.4e-12",
            (pt(0.0, 1.0), pt(1e-12, 1.0 - 1e-12)),
            true,
        ),
        ("corner, 0.14", (pt(0.0, 0.0), pt(0.1, 0.1)), true),
        // Along the seam of the bounds and an obstacle touching them.
        ("bounds seam, 5e-7", up(1.0, 0.3, 5e-7), false),
        ("bounds seam, 0.1", up(1.0, 0.25, 0.1), false),
        // Along the seam of two touching obstacles.
        ("obstacle seam, 5e-7", up(0.4, 0.3, 5e-7), false),
        ("obstacle seam, 0.1", up(0.4, 0.25, 0.1), false),
        // Along an edge with free space on the other side.
        ("obstacle edge, 5e-7", up(0.2, 0.3, 5e-7), true),
        ("obstacle edge, 0.1", up(0.2, 0.25, 0.1), true),
        ("bounds edge, 5e-7", up(0.0, 0.1, 5e-7), true),
        // Between the bounds and an obstacle 1e-9 away: below the
        // resolution, closed.
        ("1e-9 gap, 5e-7", up(1e-9, 0.7, 5e-7), false),
        ("1e-9 gap, 0.1", up(1e-9, 0.65, 0.1), false),
    ];
    let mut wrong = Vec::new();
    for (name, (a, b), free) in cases {
        let planner = space.segment_free(a, b);
        let verifier = check_path(&p, s, &[a, b]);
        if planner != free || verifier.is_ok() != free {
            wrong.push(format!(
                "{name}: expected free {free}, planner {planner}, verifier {verifier:?}"
            ));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

/// The proptest reproducer (tests/it/fuzz/extreme.proptest-regressions) at its
/// smallest: the solver's answer is right and now verifies.
#[test]
fn a_leg_from_a_corner_of_the_bounds_verifies() {
    let file = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/repro/corner_leg.json");
    let (p, _) = Problem::load(&file).unwrap_or_else(|r| panic!("{}", r.render(None)));
    for planner in [
        PlannerKind::Visibility,
        PlannerKind::Straight,
        PlannerKind::LazyPrm,
    ] {
        let o = solve(
            &p,
            SolveOptions {
                planner,
                ..SolveOptions::default()
            },
        );
        assert_eq!(o.status, Status::Solved, "{planner:?}: {:?}", o.reason);
        let v = verify(&p, &o.solution);
        assert!(v.is_empty(), "{planner:?}: {v:#?}");
    }
}
