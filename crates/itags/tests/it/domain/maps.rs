//! The generated maps: deterministic, simple polygons, corridors open, free
//! points really free, and usable in a valid problem. Distances are checked
//! by brute force over every vertex and edge, independently of the
//! generators.

use std::sync::Arc;

use itags::domain::maps::{
    BlocksMap, CityMap, blocking_polygons, blocks, city, free_points, map_bounds,
};
use itags::geometry::{
    Point, check_ring, ring_boundary_distance, ring_contains, ring_edges, segments_intersect,
};
use itags::motion::visibility::Visibility;
use itags::motion::{FreeSpace, SpacePlanner};
use itags::problem::Problem;
use itags::problem::file::{
    Entries, MapObject, MapSpec, PROBLEM_FORMAT, PointSpec, ProblemFile, RobotSpec, SpeciesSpec,
    TaskSpec,
};

/// Distance between two rings: 0 when edges meet or one holds a vertex of
/// the other, else the least vertex-to-edge distance both ways (for
/// segments that do not cross, the closest points include an end point).
fn ring_distance(a: &[Point], b: &[Point]) -> f64 {
    for (p, q) in ring_edges(a) {
        for (r, s) in ring_edges(b) {
            if segments_intersect(p, q, r, s) {
                return 0.0;
            }
        }
    }
    if a.iter().any(|&p| ring_contains(b, p)) || b.iter().any(|&p| ring_contains(a, p)) {
        return 0.0;
    }
    let one_way = |a: &[Point], b: &[Point]| {
        a.iter()
            .map(|&p| ring_boundary_distance(b, p))
            .fold(f64::INFINITY, f64::min)
    };
    one_way(a, b).min(one_way(b, a))
}

fn small_blocks() -> BlocksMap {
    BlocksMap {
        size: 400.0,
        buildings: 15,
        ..BlocksMap::default()
    }
}

fn small_city() -> CityMap {
    CityMap {
        size: 400.0,
        blocks: 4,
        ..CityMap::default()
    }
}

/// Every polygon simple, at least `gap` from the bounds and (pairwise, brute
/// force) from every other building.
fn assert_sound(map: &MapObject, gap: f64) {
    let b = map_bounds(map).expect("generated maps have bounds");
    let n = map.obstacles.len();
    for (i, o) in map.obstacles.iter().enumerate() {
        assert_eq!(o.name.as_deref(), Some(format!("building-{i}").as_str()));
        assert_eq!(check_ring(&o.polygon), Ok(()), "building-{i}");
        assert!(o.blocks.iter().any(|s| s == "ground"));
        for p in &o.polygon {
            let margin = (p.x - b.min.x)
                .min(b.max.x - p.x)
                .min(p.y - b.min.y)
                .min(b.max.y - p.y);
            assert!(
                margin >= gap - 1e-9,
                "building-{i} vertex {p} is {margin} from the bounds"
            );
        }
    }
    let mut closest = f64::INFINITY;
    for i in 0..n {
        for j in i + 1..n {
            let d = ring_distance(&map.obstacles[i].polygon, &map.obstacles[j].polygon);
            assert!(
                d >= gap - 1e-9,
                "building-{i} and building-{j} are only {d} apart"
            );
            closest = closest.min(d);
        }
    }
    assert!(closest.is_finite() || n < 2);
}

#[test]
fn same_seed_same_map_other_seed_other_map() {
    let (b, c) = (BlocksMap::default(), CityMap::default());
    assert_eq!(blocks(&b, 11), blocks(&b, 11));
    assert_ne!(blocks(&b, 11), blocks(&b, 12));
    assert_eq!(city(&c, 11), city(&c, 11));
    assert_ne!(city(&c, 11), city(&c, 12));
    let map = city(&c, 11);
    assert_eq!(
        free_points(&map, "ground", 1.0, 20, 5),
        free_points(&map, "ground", 1.0, 20, 5)
    );
    assert_ne!(
        free_points(&map, "ground", 1.0, 20, 5),
        free_points(&map, "ground", 1.0, 20, 6)
    );
}

#[test]
fn counts_follow_the_parameters() {
    for seed in 0..5 {
        let map = city(&CityMap::default(), seed);
        assert!(
            map.obstacles.len() >= 300,
            "seed {seed}: {} buildings",
            map.obstacles.len()
        );
        assert!(map.regions.is_empty());
        let map = blocks(&BlocksMap::default(), seed);
        assert_eq!(map.obstacles.len(), 60);
        let tall = map
            .obstacles
            .iter()
            .filter(|o| o.blocks == ["ground", "air"])
            .count();
        assert_eq!(tall, 6, "10% of 60 block the air too");
        assert_eq!(blocking_polygons(&map, "air").len(), 6);
    }
    // Some city buildings are L-shaped, and blocks have varied polygons.
    let map = city(&CityMap::default(), 0);
    assert!(map.obstacles.iter().any(|o| o.polygon.len() == 6));
    assert!(map.obstacles.iter().any(|o| o.polygon.len() == 4));
    let map = blocks(&BlocksMap::default(), 0);
    let sizes: std::collections::BTreeSet<usize> =
        map.obstacles.iter().map(|o| o.polygon.len()).collect();
    assert!(sizes.len() >= 4, "{sizes:?}");
}

#[test]
fn blocks_are_simple_and_apart() {
    for seed in 0..3 {
        assert_sound(&blocks(&BlocksMap::default(), seed), 10.0);
    }
    let wide = BlocksMap {
        gap: 25.0,
        buildings: 30,
        ..BlocksMap::default()
    };
    assert_sound(&blocks(&wide, 1), 25.0);
}

#[test]
fn city_buildings_are_simple_and_a_street_apart() {
    assert_sound(&city(&CityMap::default(), 0), 20.0);
    let narrow = CityMap {
        street: 8.0,
        blocks: 6,
        size: 500.0,
    };
    assert_sound(&city(&narrow, 3), 8.0);
}

#[test]
fn a_crowded_square_gets_fewer_buildings() {
    let crowded = BlocksMap {
        size: 200.0,
        buildings: 500,
        ..BlocksMap::default()
    };
    let map = blocks(&crowded, 2);
    assert!(!map.obstacles.is_empty() && map.obstacles.len() < 500);
    assert_sound(&map, 10.0);
}

#[test]
fn free_points_are_clear_of_what_blocks_their_space() {
    let maps = [
        blocks(&BlocksMap::default(), 3),
        city(&CityMap::default(), 3),
    ];
    for map in &maps {
        let b = map_bounds(map).unwrap();
        for (space, radius) in [("ground", 0.0), ("ground", 2.0), ("air", 1.0)] {
            let points = free_points(map, space, radius, 200, 1);
            assert_eq!(points.len(), 200);
            let clearance = radius + 1.0;
            for &p in &points {
                assert!(b.contains_disc(p, clearance), "{p} near the bounds");
                for o in map
                    .obstacles
                    .iter()
                    .filter(|o| o.blocks.iter().any(|s| s == space))
                {
                    assert!(!ring_contains(&o.polygon, p), "{p} inside");
                    assert!(
                        ring_boundary_distance(&o.polygon, p) >= clearance - 1e-9,
                        "{p} too close to {:?}",
                        o.name
                    );
                }
            }
        }
    }
    // Air points may sit where only ground is blocked, e.g. over low
    // buildings: over many points, some do.
    let map = &maps[0];
    let air = free_points(map, "air", 0.0, 2000, 4);
    assert!(
        air.iter()
            .any(|&p| map.obstacles.iter().any(|o| ring_contains(&o.polygon, p)))
    );
}

#[test]
fn a_disc_of_radius_two_reaches_every_free_point() {
    for map in [blocks(&small_blocks(), 5), city(&small_city(), 5)] {
        let space = FreeSpace::new(
            map_bounds(&map),
            blocking_polygons(&map, "ground"),
            vec![],
            2.0,
        );
        let planner = Visibility::new(Arc::new(space));
        let points = free_points(&map, "ground", 2.0, 12, 8);
        for w in points.windows(2) {
            let path = planner.plan(w[0], w[1]);
            assert!(path.is_ok(), "{} to {}: {path:?}", w[0], w[1]);
        }
    }
}

/// A problem on the map: a truck (ground, radius 1) and a drone (air), both
/// able to carry, robots and tasks at free points of the ground.
fn problem_on(map: MapObject, seed: u64) -> ProblemFile {
    let points = free_points(&map, "ground", 1.0, 8, seed);
    assert_eq!(points.len(), 8);
    let species = |name: &str, radius: f64, space: &str| SpeciesSpec {
        name: name.to_string(),
        traits: Entries(vec![("carry".to_string(), 1.0)]),
        speed: 2.0,
        radius,
        space: space.to_string(),
    };
    ProblemFile {
        format: PROBLEM_FORMAT.to_string(),
        name: "generated-map".to_string(),
        description: None,
        traits: vec!["carry".to_string()],
        map: MapSpec::Object(map),
        places: Entries::default(),
        species: vec![
            species("truck", 1.0, "ground"),
            species("drone", 0.0, "air"),
        ],
        robots: (0..4)
            .map(|i| RobotSpec {
                name: format!("robot-{i}"),
                species: if i % 2 == 0 { "truck" } else { "drone" }.to_string(),
                at: PointSpec::At(points[i]),
            })
            .collect(),
        tasks: (4..8)
            .map(|i| TaskSpec {
                name: format!("task-{i}"),
                requires: Entries(vec![("carry".to_string(), 1.0)]),
                duration: 5.0,
                from: PointSpec::At(points[i]),
                to: None,
            })
            .collect(),
        precedence: vec![],
        mutex: vec![],
        solver: None,
    }
}

#[test]
fn generated_maps_embed_in_valid_problems() {
    for map in [
        blocks(&BlocksMap::default(), 6),
        city(&CityMap::default(), 6),
    ] {
        let n = map.obstacles.len();
        let file = problem_on(map, 7);
        let (problem, warnings) = match Problem::from_file(&file, None) {
            Ok(v) => v,
            Err(report) => panic!("{report:?}"),
        };
        assert!(warnings.is_empty(), "{warnings:?}");
        assert_eq!(problem.tasks().len(), 4);
        match problem.map() {
            itags::world::Map::Polygons(m) => assert_eq!(m.obstacles.len(), n),
            other => panic!("{other:?}"),
        }
        // And the file reads back from its own JSON.
        let text = serde_json::to_string(&file).unwrap();
        assert!(Problem::parse(&text, None).is_ok());
    }
}

#[test]
fn the_distance_check_itself() {
    let sq = |x: f64, y: f64, s: f64| {
        vec![
            Point::new(x, y),
            Point::new(x + s, y),
            Point::new(x + s, y + s),
            Point::new(x, y + s),
        ]
    };
    assert!((ring_distance(&sq(0.0, 0.0, 2.0), &sq(5.0, 0.0, 2.0)) - 3.0).abs() < 1e-12);
    // Diagonal neighbours: corner to corner.
    let d = ring_distance(&sq(0.0, 0.0, 2.0), &sq(5.0, 6.0, 2.0));
    assert!((d - 5.0).abs() < 1e-12, "{d}");
    assert_eq!(ring_distance(&sq(0.0, 0.0, 2.0), &sq(1.0, 1.0, 2.0)), 0.0);
    assert_eq!(
        ring_distance(&sq(0.0, 0.0, 9.0), &sq(1.0, 1.0, 2.0)),
        0.0,
        "nested"
    );
}
