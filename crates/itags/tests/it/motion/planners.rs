//! The motion layer against numbers worked out by hand, and against a brute
//! force shortest path on many random maps.

use std::sync::Arc;

use itags::domain::random::RandomProblem;
use itags::geometry::{Point, Rect, polyline_length};
use itags::motion::straight::Straight;
use itags::motion::visibility::Visibility;
use itags::motion::{FreeSpace, Motion, MotionError, NotFree, PlannerKind, SpacePlanner};
use itags::problem::{Problem, SpeciesId};
use itags::world::Map;
use proptest::prelude::*;

fn p(x: f64, y: f64) -> Point {
    Point::new(x, y)
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<Point> {
    vec![p(x0, y0), p(x1, y0), p(x1, y1), p(x0, y1)]
}

fn bounds(w: f64, h: f64) -> Option<Rect> {
    Some(Rect {
        min: p(0.0, 0.0),
        max: p(w, h),
    })
}

fn visibility(space: FreeSpace) -> Visibility {
    Visibility::new(Arc::new(space))
}

#[test]
fn around_one_square_point_robot_exact() {
    // Square [4, 6]^2; from (2, 5) to (8, 5) the path goes over two corners:
    // |(2,5)-(4,6)| + 2 + |(6,6)-(8,5)| = sqrt(5) + 2 + sqrt(5).
    let v = visibility(FreeSpace::new(
        bounds(10.0, 10.0),
        vec![rect(4.0, 4.0, 6.0, 6.0)],
        vec![],
        0.0,
    ));
    let path = v.plan(p(2.0, 5.0), p(8.0, 5.0)).unwrap();
    let expected = 2.0 + 2.0 * 5f64.sqrt();
    assert!((polyline_length(&path) - expected).abs() < 1e-9, "{path:?}");
    assert_eq!(path.len(), 4);
    assert_eq!((path[0], path[3]), (p(2.0, 5.0), p(8.0, 5.0)));
}

/// Building the visibility graph (quadratic in the corners) stops when told
/// to, asking once per corner, and leaves nothing half built: the planner
/// then answers as one that never stopped.
#[test]
fn preparing_the_visibility_graph_stops_when_told() {
    let space = || {
        FreeSpace::new(
            bounds(10.0, 10.0),
            vec![rect(4.0, 4.0, 6.0, 6.0), rect(1.0, 7.0, 2.0, 9.0)],
            vec![],
            0.0,
        )
    };
    let (from, to) = (p(2.0, 5.0), p(8.0, 5.0));
    let fresh = visibility(space()).plan(from, to).unwrap();
    let corners = space().corners().len();
    assert_eq!(corners, 8);
    for stop_after in [0, 1, corners - 1] {
        let v = visibility(space());
        let asked = std::cell::Cell::new(0);
        let stop = || {
            asked.set(asked.get() + 1);
            asked.get() > stop_after
        };
        assert!(!v.prepare(&stop), "stopped after {stop_after}");
        assert_eq!(asked.get(), stop_after + 1);
        assert_eq!(v.plan(from, to).unwrap(), fresh);
    }
    let v = visibility(space());
    let asked = std::cell::Cell::new(0);
    assert!(v.prepare(&|| {
        asked.set(asked.get() + 1);
        false
    }));
    assert_eq!(asked.get(), corners);
    assert!(v.prepare(&|| true), "built once, not again");
    assert_eq!(v.plan(from, to).unwrap(), fresh);
}

#[test]
fn a_point_in_line_with_a_grown_side_is_reached_along_it() {
    // Square [4, 6]^2, radius 1: the grown square's top is y = 7 and its
    // right side x = 7, the mitre node (7, 7) (plus its slack). From (2, 7)
    // to (7, 6.9) the path runs along the top, then 0.1 down the side: 5.1,
    // either way. The short last leg lies exactly on the node's tangent
    // line, which the node's offset slack must not tip into the obstacle
    // (grid maps line such points up often); around the other side it
    // would be 12.
    let v = visibility(FreeSpace::new(
        bounds(10.0, 10.0),
        vec![rect(4.0, 4.0, 6.0, 6.0)],
        vec![],
        1.0,
    ));
    for (a, b) in [(p(2.0, 7.0), p(7.0, 6.9)), (p(7.0, 6.9), p(2.0, 7.0))] {
        let path = v.plan(a, b).unwrap();
        assert!((polyline_length(&path) - 5.1).abs() < 1e-6, "{path:?}");
    }
}

#[test]
fn around_one_square_disc_uses_the_grown_square() {
    // Radius 1: the square grows to [3, 7]^2 (mitre corners (3, 7) and (7, 7)).
    // From (1, 5) to (9, 5): |(1,5)-(3,7)| + 4 + |(7,7)-(9,5)| = 4 + 4 sqrt(2).
    let v = visibility(FreeSpace::new(
        bounds(10.0, 10.0),
        vec![rect(4.0, 4.0, 6.0, 6.0)],
        vec![],
        1.0,
    ));
    let path = v.plan(p(1.0, 5.0), p(9.0, 5.0)).unwrap();
    let expected = 4.0 + 4.0 * 2f64.sqrt();
    assert!((polyline_length(&path) - expected).abs() < 1e-6, "{path:?}");
}

#[test]
fn a_gap_narrower_than_the_diameter_is_closed() {
    // A wall across the map at x in [9, 11] with a gap y in (4.5, 5.5): 1 wide.
    let wall = || vec![rect(9.0, 0.0, 11.0, 4.5), rect(9.0, 5.5, 11.0, 10.0)];
    let small = visibility(FreeSpace::new(bounds(20.0, 10.0), wall(), vec![], 0.4));
    let path = small.plan(p(2.0, 5.0), p(18.0, 5.0)).unwrap();
    assert_eq!(
        path,
        vec![p(2.0, 5.0), p(18.0, 5.0)],
        "straight through the gap"
    );
    let large = visibility(FreeSpace::new(bounds(20.0, 10.0), wall(), vec![], 0.6));
    assert_eq!(
        large.plan(p(2.0, 5.0), p(18.0, 5.0)),
        Err(MotionError::Unreachable)
    );
    // Exactly 2r = 1: the disc just fits.
    let exact = visibility(FreeSpace::new(bounds(20.0, 10.0), wall(), vec![], 0.5));
    assert!(exact.plan(p(2.0, 5.0), p(18.0, 5.0)).is_ok());
}

#[test]
fn air_flies_over_what_ground_goes_around() {
    let text = r#"{
      "format": "itags-problem/1", "name": "over", "traits": ["t"],
      "map": {"bounds": {"min": [0, 0], "max": [10, 10]},
              "obstacles": [{"name": "b", "polygon": [[4, 4], [6, 4], [6, 6], [4, 6]], "blocks": ["ground"]}]},
      "species": [{"name": "car", "traits": {"t": 1}, "speed": 1, "radius": 0, "space": "ground"},
                  {"name": "drone", "traits": {"t": 1}, "speed": 1, "radius": 0, "space": "air"}],
      "robots": [{"name": "c", "species": "car", "at": [2, 5]}, {"name": "d", "species": "drone", "at": [2, 5]}],
      "tasks": [{"name": "x", "requires": {"t": 1}, "duration": 0, "from": [8, 5]}]
    }"#;
    let (problem, _) = Problem::parse(text, None).unwrap();
    let motion = Motion::new(&problem, PlannerKind::Visibility, 0);
    let (a, b) = (problem.robots()[0].at.point, problem.tasks()[0].from.point);
    let ground = motion.length(SpeciesId(0), a, b).unwrap();
    let air = motion.length(SpeciesId(1), a, b).unwrap();
    assert!((air - 6.0).abs() < 1e-12);
    assert!((ground - (2.0 + 2.0 * 5f64.sqrt())).abs() < 1e-9);
    assert_eq!(motion.stats().free_spaces, 2);
}

#[test]
fn an_enclosed_goal_is_unreachable() {
    // A courtyard: four walls around (5, 5) that touch at the corners.
    let walls = vec![
        rect(3.0, 3.0, 7.0, 4.0),
        rect(3.0, 6.0, 7.0, 7.0),
        rect(3.0, 4.0, 4.0, 6.0),
        rect(6.0, 4.0, 7.0, 6.0),
    ];
    for r in [0.0, 0.2] {
        let v = visibility(FreeSpace::new(bounds(10.0, 10.0), walls.clone(), vec![], r));
        assert_eq!(
            v.plan(p(1.0, 1.0), p(5.0, 5.0)),
            Err(MotionError::Unreachable),
            "r = {r}"
        );
        assert_eq!(
            v.plan(p(5.0, 5.0), p(1.0, 1.0)),
            Err(MotionError::Unreachable),
            "r = {r}"
        );
    }
}

#[test]
fn endpoints_that_are_not_free_are_named() {
    let v = visibility(FreeSpace::new(
        bounds(10.0, 10.0),
        vec![rect(4.0, 4.0, 6.0, 6.0)],
        vec![],
        1.0,
    ));
    assert_eq!(
        v.plan(p(5.0, 5.0), p(1.0, 1.0)),
        Err(MotionError::StartNotFree(
            p(5.0, 5.0),
            NotFree::InObstacle(0)
        ))
    );
    match v.plan(p(1.0, 1.0), p(9.5, 5.0)) {
        Err(MotionError::GoalNotFree(_, NotFree::TooClose { clearance })) => {
            assert!((clearance - 0.5).abs() < 1e-12)
        }
        other => panic!("{other:?}"),
    }
    let s = Straight::new(Arc::new(FreeSpace::new(
        bounds(10.0, 10.0),
        vec![rect(4.0, 4.0, 6.0, 6.0)],
        vec![],
        0.0,
    )));
    assert_eq!(s.plan(p(2.0, 5.0), p(8.0, 5.0)), Err(MotionError::Blocked));
    assert_eq!(s.plan(p(2.0, 2.0), p(8.0, 2.0)).unwrap().len(), 2);
    assert_eq!(s.plan(p(2.0, 2.0), p(2.0, 2.0)).unwrap(), vec![p(2.0, 2.0)]);
}

#[test]
fn roads_as_regions_keep_the_path_on_them() {
    // An L of two roads; the shortest way from one end to the other turns
    // at the inner corner (2, 2) of the L: |(1,9)-(1,..)|... worked out:
    // road A: x in [0, 2], y in [0, 10]; road B: x in [0, 10], y in [0, 2].
    // From (1, 9) to (9, 1) with r = 0 the path bends at (2, 2):
    // |(1,9)-(2,2)| + |(2,2)-(9,1)| = 2 sqrt(50).
    let roads = vec![rect(0.0, 0.0, 2.0, 10.0), rect(2.0, 0.0, 10.0, 2.0)];
    let v = visibility(FreeSpace::new(bounds(10.0, 10.0), vec![], roads, 0.0));
    let path = v.plan(p(1.0, 9.0), p(9.0, 1.0)).unwrap();
    assert!(
        (polyline_length(&path) - 2.0 * 50f64.sqrt()).abs() < 1e-9,
        "{path:?}"
    );
    assert_eq!(path[1], p(2.0, 2.0));
}

#[test]
fn memo_is_symmetric_and_counts_hits_and_failures() {
    let (problem, _) = Problem::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/small.json"
    )))
    .unwrap();
    let motion = Motion::new(&problem, PlannerKind::Visibility, 0);
    let s = SpeciesId(0);
    let (a, b) = (problem.robots()[0].at.point, problem.tasks()[1].from.point);
    let forward = motion.path(s, a, b).unwrap();
    let mut backward = motion.path(s, b, a).unwrap();
    backward.reverse();
    assert_eq!(forward, backward);
    assert_eq!((motion.stats().queries, motion.stats().hits), (2, 1));
    assert_eq!(*forward.first().unwrap(), problem.point(a));
    assert_eq!(*forward.last().unwrap(), problem.point(b));
}

/// Whether segment a-b enters the open interior of axis-aligned rectangle
/// `r`: clip the segment to the closed rectangle (Liang-Barsky) and test the
/// middle of what is left. Independent of the library's wall machinery.
fn enters(a: Point, b: Point, r: &Rect) -> bool {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (pp, q) in [
        (-dx, a.x - r.min.x),
        (dx, r.max.x - a.x),
        (-dy, a.y - r.min.y),
        (dy, r.max.y - a.y),
    ] {
        if pp == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let t = q / pp;
            if pp < 0.0 {
                t0 = t0.max(t)
            } else {
                t1 = t1.min(t)
            }
        }
    }
    if t1 - t0 <= 1e-12 {
        return false;
    }
    let m = Point::new(a.x + dx * (t0 + t1) / 2.0, a.y + dy * (t0 + t1) / 2.0);
    let eps = 1e-7;
    m.x > r.min.x + eps && m.x < r.max.x - eps && m.y > r.min.y + eps && m.y < r.max.y - eps
}

/// Shortest path for a point among rectangles, by Dijkstra over every
/// rectangle corner with brute-force visibility.
fn brute_force(rects: &[Rect], a: Point, b: Point) -> Option<f64> {
    let mut nodes = vec![a, b];
    for r in rects {
        nodes.extend([
            r.min,
            Point::new(r.max.x, r.min.y),
            r.max,
            Point::new(r.min.x, r.max.y),
        ]);
    }
    let n = nodes.len();
    let visible = |i: usize, j: usize| !rects.iter().any(|r| enters(nodes[i], nodes[j], r));
    let mut dist = vec![f64::INFINITY; n];
    let mut done = vec![false; n];
    dist[0] = 0.0;
    loop {
        let u = (0..n)
            .filter(|&i| !done[i])
            .min_by(|&i, &j| dist[i].total_cmp(&dist[j]))?;
        if dist[u].is_infinite() {
            return None;
        }
        if u == 1 {
            return Some(dist[1]);
        }
        done[u] = true;
        for v in 0..n {
            if !done[v] && visible(u, v) {
                dist[v] = dist[v].min(dist[u] + nodes[u].distance(nodes[v]));
            }
        }
    }
}

/// Checks a path independently: ends, and for each segment, densely sampled
/// clearance from every obstacle of the space and the bounds.
fn assert_path_free(
    path: &[Point],
    from: Point,
    to: Point,
    obstacles: &[Vec<Point>],
    bounds: Rect,
    r: f64,
) {
    assert_eq!(path.first(), Some(&from));
    assert_eq!(path.last(), Some(&to));
    for w in path.windows(2) {
        let steps = (w[0].distance(w[1]) / 0.05).ceil().max(1.0) as usize;
        for k in 0..=steps {
            let q = itags::geometry::lerp(w[0], w[1], k as f64 / steps as f64);
            assert!(bounds.contains_disc(q, r - 1e-7), "{q} leaves the bounds");
            for o in obstacles {
                assert!(
                    !itags::geometry::ring_contains(o, q),
                    "{q} inside an obstacle"
                );
                let d = itags::geometry::ring_boundary_distance(o, q);
                assert!(d >= r - 1e-7, "{q} is {d} from an obstacle, radius {r}");
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(60))]

    #[test]
    fn planners_give_free_paths_and_visibility_is_shortest(
        seed in any::<u64>(),
        cells in 3usize..7,
        density in 0.1f64..0.5,
        radius in prop_oneof![Just(0.0), 0.1f64..2.0],
    ) {
        let file = RandomProblem { robots: 3, tasks: 5, cells, building_density: density, ..RandomProblem::default() }.generate(seed);
        let (problem, _) = Problem::from_file(&file, None).map_err(|r| TestCaseError::fail(r.render(None)))?;
        let Map::Polygons(map) = problem.map() else { unreachable!() };
        let ground: Vec<Vec<Point>> = map.obstacles.iter()
            .filter(|o| o.blocks.iter().any(|s| problem.spaces()[s.index()] == "ground"))
            .map(|o| o.polygon.clone()).collect();
        let space = Arc::new(FreeSpace::new(Some(map.bounds), ground.clone(), vec![], radius));
        let vis = Visibility::new(space.clone());
        let straight = Straight::new(space.clone());
        // Grown rectangles for the brute force (mitre growth of a right angle
        // is the rectangle grown by r).
        let grown: Vec<Rect> = ground.iter().map(|o| Rect::around(o.iter().copied()).unwrap().expanded(radius)).collect();
        let points = problem.points();
        for (i, &a) in points.iter().enumerate() {
            for &b in &points[i + 1..] {
                let v = vis.plan(a, b);
                let brute = brute_force(&grown, a, b);
                match (&v, brute) {
                    (Ok(path), Some(best)) => {
                        assert_path_free(path, a, b, &ground, map.bounds, radius);
                        let len = polyline_length(path);
                        prop_assert!(len <= best + 1e-6, "visibility {len} longer than brute force {best}");
                        if radius == 0.0 {
                            prop_assert!((len - best).abs() < 1e-6, "visibility {len} != brute force {best}");
                        }
                        prop_assert!(len >= a.distance(b) - 1e-12);
                    }
                    (Ok(path), None) => {
                        // Rounded corners can open a way the grown rectangles close.
                        prop_assert!(radius > 0.0, "found a path where brute force found none");
                        assert_path_free(path, a, b, &ground, map.bounds, radius);
                    }
                    (Err(MotionError::Unreachable), None) => {}
                    (Err(e), _) => prop_assert!(false, "{e} from {a} to {b} (brute force {brute:?})"),
                }
                if let Ok(path) = straight.plan(a, b) {
                    prop_assert_eq!(path.len(), 2);
                    assert_path_free(&path, a, b, &ground, map.bounds, radius);
                    prop_assert!((polyline_length(&v.unwrap()) - a.distance(b)).abs() < 1e-9);
                }
            }
        }
    }
}

fn lazy_prm(space: FreeSpace, seed: u64) -> itags::motion::lazy_prm::LazyPrm {
    let area = space.bounds().unwrap();
    itags::motion::lazy_prm::LazyPrm::new(Arc::new(space), Default::default(), seed, area)
}

#[test]
fn validation_accepts_exactly_the_planner_names() {
    use strum::IntoEnumIterator;
    let tiny = std::fs::read_to_string("../../examples/tiny.json").unwrap();
    let with_planner = |name: &str| {
        let mut v: serde_json::Value = serde_json::from_str(&tiny).unwrap();
        v["solver"] = serde_json::json!({ "planner": name });
        itags::problem::Problem::parse(&v.to_string(), None)
    };
    let names: Vec<&str> = PlannerKind::iter().map(PlannerKind::name).collect();
    assert_eq!(names, ["lazy-prm", "visibility", "straight"]);
    for kind in PlannerKind::iter() {
        assert_eq!(kind.name().parse::<PlannerKind>(), Ok(kind));
        let (p, _) = with_planner(kind.name()).unwrap();
        assert_eq!(p.solver_options().planner, Some(kind));
    }
    let report = with_planner("rrt").unwrap_err();
    let text = report.diagnostics[0].to_string();
    assert!(text.contains("unknown planner \"rrt\""), "{text}");
    assert!(text.contains("lazy-prm, visibility, straight"), "{text}");
}

#[test]
fn lazy_prm_goes_around_and_gives_up_on_an_enclosed_goal() {
    let v = lazy_prm(
        FreeSpace::new(
            bounds(10.0, 10.0),
            vec![rect(4.0, 4.0, 6.0, 6.0)],
            vec![],
            0.0,
        ),
        1,
    );
    let path = v.plan(p(2.0, 5.0), p(8.0, 5.0)).unwrap();
    let len = polyline_length(&path);
    // Never shorter than the exact 2 + 2 sqrt(5), and close after shortcutting.
    assert!(
        len >= 2.0 + 2.0 * 5f64.sqrt() - 1e-9 && len < 1.15 * (2.0 + 2.0 * 5f64.sqrt()),
        "{len}"
    );
    let walls = vec![
        rect(3.0, 3.0, 7.0, 4.0),
        rect(3.0, 6.0, 7.0, 7.0),
        rect(3.0, 4.0, 4.0, 6.0),
        rect(6.0, 4.0, 7.0, 6.0),
    ];
    let v = lazy_prm(FreeSpace::new(bounds(10.0, 10.0), walls, vec![], 0.2), 1);
    match v.plan(p(1.0, 1.0), p(5.0, 5.0)) {
        Err(MotionError::NotFound { nodes }) => assert_eq!(nodes, 16_000),
        other => panic!("{other:?}"),
    }
}

#[test]
fn lazy_prm_answers_do_not_depend_on_query_order() {
    let space = || {
        FreeSpace::new(
            bounds(20.0, 10.0),
            vec![
                rect(9.0, 0.0, 11.0, 4.0),
                rect(9.0, 6.0, 11.0, 10.0),
                rect(3.0, 2.0, 5.0, 8.0),
            ],
            vec![],
            0.3,
        )
    };
    let queries = [
        (p(1.0, 1.0), p(19.0, 9.0)),
        (p(1.0, 9.0), p(19.0, 1.0)),
        (p(6.0, 5.0), p(15.0, 5.0)),
    ];
    let first = lazy_prm(space(), 7);
    let forward: Vec<_> = queries
        .iter()
        .map(|&(a, b)| first.plan(a, b).unwrap())
        .collect();
    let second = lazy_prm(space(), 7);
    let backward: Vec<_> = queries
        .iter()
        .rev()
        .map(|&(a, b)| second.plan(a, b).unwrap())
        .collect();
    assert_eq!(forward, backward.into_iter().rev().collect::<Vec<_>>());
}

/// On many random maps, lazy-prm paths are free and their lengths are close
/// to the exact visibility lengths (the issue asks: within 15% on the median).
#[test]
fn lazy_prm_lengths_are_close_to_visibility_on_the_median() {
    let mut ratios = Vec::new();
    // Only the queries where the exact path bends (no straight line).
    let mut bending = Vec::new();
    let mut not_found = 0;
    for seed in 0..30u64 {
        let file = RandomProblem {
            robots: 3,
            tasks: 4,
            cells: 6,
            building_density: 0.35,
            ..RandomProblem::default()
        }
        .generate(seed);
        let (problem, _) = Problem::from_file(&file, None).unwrap();
        let Map::Polygons(map) = problem.map() else {
            unreachable!()
        };
        let ground: Vec<Vec<Point>> = map
            .obstacles
            .iter()
            .filter(|o| {
                o.blocks
                    .iter()
                    .any(|s| problem.spaces()[s.index()] == "ground")
            })
            .map(|o| o.polygon.clone())
            .collect();
        let radius = [0.0, 0.5, 1.5][seed as usize % 3];
        let space = Arc::new(FreeSpace::new(
            Some(map.bounds),
            ground.clone(),
            vec![],
            radius,
        ));
        let vis = Visibility::new(space.clone());
        let prm =
            itags::motion::lazy_prm::LazyPrm::new(space, Default::default(), seed, map.bounds);
        let points = problem.points();
        for (i, &a) in points.iter().enumerate() {
            for &b in &points[i + 1..] {
                match (vis.plan(a, b), prm.plan(a, b)) {
                    (Ok(v), Ok(l)) => {
                        assert_path_free(&l, a, b, &ground, map.bounds, radius);
                        let (lv, ll) = (polyline_length(&v), polyline_length(&l));
                        assert!(
                            ll >= lv - 1e-6 || radius > 0.0,
                            "lazy-prm {ll} shorter than exact {lv}"
                        );
                        ratios.push(if lv > 0.0 { ll / lv } else { 1.0 });
                        if v.len() > 2 {
                            bending.push(ll / lv);
                        }
                    }
                    (Err(MotionError::Unreachable), Err(MotionError::NotFound { .. })) => {}
                    (Ok(_), Err(MotionError::NotFound { .. })) => not_found += 1,
                    (v, l) => panic!("visibility {v:?}, lazy-prm {l:?}"),
                }
            }
        }
    }
    ratios.sort_by(f64::total_cmp);
    let median = ratios[ratios.len() / 2];
    let worst = ratios[ratios.len() - 1];
    eprintln!(
        "lazy-prm / visibility over {} queries: median {median:.4}, 90% {:.4}, worst {worst:.4}; not found {not_found}",
        ratios.len(),
        ratios[ratios.len() * 9 / 10]
    );
    bending.sort_by(f64::total_cmp);
    let bent = bending[bending.len() / 2];
    eprintln!(
        "  where the exact path bends ({} queries): median {bent:.4}",
        bending.len()
    );
    assert!(
        median <= 1.15 && bent <= 1.15,
        "median ratio {median}, bending {bent}"
    );
    assert!(
        not_found * 20 <= ratios.len(),
        "lazy-prm missed {not_found} reachable goals"
    );
}

#[test]
fn lazy_prm_deadline_gives_timeout() {
    let walls = vec![rect(9.0, 0.0, 11.0, 9.0)];
    let space = Arc::new(FreeSpace::new(bounds(20.0, 10.0), walls, vec![], 0.2));
    let options = itags::motion::lazy_prm::LazyPrmOptions {
        deadline: Some(std::time::Duration::ZERO),
        ..Default::default()
    };
    let prm = itags::motion::lazy_prm::LazyPrm::new(
        space.clone(),
        options,
        1,
        bounds(20.0, 10.0).unwrap(),
    );
    assert_eq!(
        prm.plan(p(2.0, 2.0), p(18.0, 2.0)),
        Err(MotionError::Timeout {
            seconds: 0.0,
            nodes: 0
        })
    );
    // A straight line needs no search, so no deadline applies.
    assert!(prm.plan(p(2.0, 2.0), p(2.0, 8.0)).is_ok());
    // Without a deadline the same query goes over the wall.
    let prm = itags::motion::lazy_prm::LazyPrm::new(
        space,
        Default::default(),
        1,
        bounds(20.0, 10.0).unwrap(),
    );
    assert!(prm.plan(p(2.0, 2.0), p(18.0, 2.0)).is_ok());
}
