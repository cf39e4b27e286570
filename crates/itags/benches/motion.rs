//! Motion-layer benchmarks on the default generated city (1 km square,
//! 10 x 10 blocks, at least 300 buildings), for a ground disc of radius 1
//! (and a point robot where the visibility planner differs):
//!
//! - `free_space/build`: `FreeSpace::new` (walls R-tree, convex corners);
//! - `visibility/first_query`: the first query on a fresh planner, which
//!   builds the candidate visibility graph (space and planner are built
//!   outside the timed part);
//! - `query/*`: uncached `plan` on a warm planner, cycling through 50 fixed
//!   pairs of free points;
//! - `motion/cached_length`: `Motion::length` once every pair is memoised.
//!
//! Run with `cargo bench -p itags --bench motion`; the whole run takes about
//! two minutes on two cores.

use std::sync::Arc;
use std::time::{Duration, Instant};

use criterion::{BatchSize, Criterion, SamplingMode, black_box, criterion_group, criterion_main};
use itags::domain::maps::{CityMap, blocking_polygons, city, free_points, map_bounds};
use itags::geometry::{Point, polyline_length};
use itags::motion::lazy_prm::{LazyPrm, LazyPrmOptions};
use itags::motion::straight::Straight;
use itags::motion::visibility::Visibility;
use itags::motion::{FreeSpace, Motion, PlannerKind, SpacePlanner};
use itags::problem::file::{
    Entries, MapObject, MapSpec, PROBLEM_FORMAT, PointSpec, ProblemFile, RobotSpec, SpeciesSpec,
    TaskSpec,
};
use itags::problem::{PointId, Problem, SpeciesId};

const MAP_SEED: u64 = 1;
const PAIRS: usize = 50;

/// The default city and 50 fixed pairs of points free for a radius-1 disc.
struct Fixture {
    map: MapObject,
    polygons: Vec<Vec<Point>>,
    pairs: Vec<(Point, Point)>,
}

fn fixture() -> Fixture {
    let map = city(&CityMap::default(), MAP_SEED);
    let polygons = blocking_polygons(&map, "ground");
    let points = free_points(&map, "ground", 1.0, 2 * PAIRS, 2);
    assert_eq!(points.len(), 2 * PAIRS);
    let pairs = points.chunks(2).map(|c| (c[0], c[1])).collect();
    Fixture {
        map,
        polygons,
        pairs,
    }
}

fn space(f: &Fixture, radius: f64) -> FreeSpace {
    FreeSpace::new(map_bounds(&f.map), f.polygons.clone(), vec![], radius)
}

/// Prints what is being measured, and checks that every pair has a path.
fn describe(f: &Fixture) {
    eprintln!("city: {} buildings", f.map.obstacles.len());
    for radius in [0.0, 1.0] {
        let planner = Visibility::new(Arc::new(space(f, radius)));
        let s = space(f, radius);
        let mut failed = 0;
        let mut total = 0.0;
        for &(a, b) in &f.pairs {
            match planner.plan(a, b) {
                Ok(path) => total += polyline_length(&path),
                Err(e) => {
                    failed += 1;
                    eprintln!("  radius {radius}: no path {a} to {b}: {e}");
                }
            }
        }
        // Warm now: how far apart the pairs are.
        let mut times: Vec<f64> = f
            .pairs
            .iter()
            .map(|&(a, b)| {
                let t = Instant::now();
                let _ = black_box(planner.plan(a, b));
                t.elapsed().as_secs_f64() * 1e3
            })
            .collect();
        times.sort_by(f64::total_cmp);
        eprintln!(
            "radius {radius}: {} corners, {PAIRS} pairs, {failed} without a path, mean length {:.1}; \
             warm query min {:.3} ms, median {:.3} ms, max {:.3} ms",
            s.corners().len(),
            total / (PAIRS - failed).max(1) as f64,
            times[0],
            times[PAIRS / 2],
            times[PAIRS - 1]
        );
    }
}

/// The first pair that the straight line does not join, so that a query
/// needs the visibility graph.
fn bent_pair(f: &Fixture, s: &FreeSpace) -> (Point, Point) {
    *f.pairs
        .iter()
        .find(|(a, b)| !s.segment_free(*a, *b))
        .expect("some pair is not in line of sight")
}

fn free_space_build(c: &mut Criterion) {
    let f = fixture();
    describe(&f);
    let bounds = map_bounds(&f.map);
    let mut g = c.benchmark_group("free_space");
    g.sampling_mode(SamplingMode::Flat)
        .sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    for radius in [0.0, 1.0] {
        g.bench_function(format!("build/r{radius}"), |b| {
            b.iter_batched(
                || f.polygons.clone(),
                |polygons| FreeSpace::new(bounds, polygons, vec![], black_box(radius)),
                BatchSize::SmallInput,
            )
        });
    }
    g.finish();
}

fn visibility_graph(c: &mut Criterion) {
    let f = fixture();
    let mut g = c.benchmark_group("visibility");
    g.sampling_mode(SamplingMode::Flat)
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(8));
    for radius in [0.0, 1.0] {
        let (a, b) = bent_pair(&f, &space(&f, radius));
        g.bench_function(format!("first_query/r{radius}"), |bench| {
            bench.iter_batched(
                || Visibility::new(Arc::new(space(&f, radius))),
                |planner| {
                    black_box(planner.plan(black_box(a), black_box(b)).ok());
                    planner
                },
                BatchSize::PerIteration,
            )
        });
    }
    g.finish();
}

/// Times `plan` over the pairs in turn, one pair per iteration.
fn cycle<'a>(
    planner: &'a dyn SpacePlanner,
    pairs: &'a [(Point, Point)],
) -> impl FnMut() -> usize + 'a {
    let mut k = 0;
    move || {
        let (a, b) = pairs[k % pairs.len()];
        k += 1;
        planner
            .plan(black_box(a), black_box(b))
            .map_or(0, |path| black_box(path).len())
    }
}

fn queries(c: &mut Criterion) {
    let f = fixture();
    let mut g = c.benchmark_group("query");
    g.warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5))
        .sample_size(30);
    for radius in [0.0, 1.0] {
        let planner = Visibility::new(Arc::new(space(&f, radius)));
        // Warm: the graph is built and the edges these pairs need are checked.
        for &(a, b) in &f.pairs {
            let _ = planner.plan(a, b);
        }
        g.bench_function(format!("visibility/r{radius}"), |bench| {
            bench.iter(cycle(&planner, &f.pairs))
        });
    }
    let straight = Straight::new(Arc::new(space(&f, 1.0)));
    g.bench_function("straight/r1", |bench| {
        bench.iter(cycle(&straight, &f.pairs))
    });
    let prm = lazy_prm(&f, 1.0);
    for &(a, b) in &f.pairs {
        let _ = prm.plan(a, b);
    }
    g.bench_function("lazy_prm/r1", |bench| bench.iter(cycle(&prm, &f.pairs)));
    g.finish();
}

fn lazy_prm(f: &Fixture, radius: f64) -> LazyPrm {
    let s = space(f, radius);
    let area = s.bounds().expect("the city is bounded");
    LazyPrm::new(Arc::new(s), LazyPrmOptions::default(), 1, area)
}

/// Uncached queries: a fresh planner with its graph or first roadmap level
/// built (not timed), then one query whose edges are all still unchecked.
fn cold_queries(c: &mut Criterion) {
    let f = fixture();
    let mut g = c.benchmark_group("cold_query");
    g.sampling_mode(SamplingMode::Flat)
        .sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(6));
    let mut k = 0;
    let mut next = || {
        k += 1;
        f.pairs[k % f.pairs.len()]
    };
    g.bench_function("visibility/r1", |bench| {
        bench.iter_batched(
            || {
                let planner = Visibility::new(Arc::new(space(&f, 1.0)));
                planner.prepare(&|| false);
                (planner, next())
            },
            |(planner, (a, b))| black_box(planner.plan(a, b).ok()),
            BatchSize::PerIteration,
        )
    });
    g.bench_function("lazy_prm/r1", |bench| {
        bench.iter_batched(
            || {
                let planner = lazy_prm(&f, 1.0);
                planner.prepare();
                (planner, next())
            },
            |(planner, (a, b))| black_box(planner.plan(a, b).ok()),
            BatchSize::PerIteration,
        )
    });
    g.bench_function("lazy_prm_roadmap_build/r1", |bench| {
        bench.iter_batched(
            || lazy_prm(&f, 1.0),
            |planner| {
                planner.prepare();
                planner
            },
            BatchSize::PerIteration,
        )
    });
    g.finish();
}

/// A small problem on the city: one ground species of radius 1, 10 robots
/// and 20 tasks at free points.
fn city_problem(f: &Fixture) -> Problem {
    let points = free_points(&f.map, "ground", 1.0, 30, 3);
    let file = ProblemFile {
        format: PROBLEM_FORMAT.to_string(),
        name: "city-bench".to_string(),
        description: None,
        traits: vec!["carry".to_string()],
        map: MapSpec::Object(f.map.clone()),
        places: Entries::default(),
        species: vec![SpeciesSpec {
            name: "truck".to_string(),
            traits: Entries(vec![("carry".to_string(), 1.0)]),
            speed: 10.0,
            radius: 1.0,
            space: "ground".to_string(),
        }],
        robots: (0..10)
            .map(|i| RobotSpec {
                name: format!("truck-{i}"),
                species: "truck".to_string(),
                at: PointSpec::At(points[i]),
            })
            .collect(),
        tasks: (10..30)
            .map(|i| TaskSpec {
                name: format!("task-{i}"),
                requires: Entries(vec![("carry".to_string(), 1.0)]),
                duration: 10.0,
                from: PointSpec::At(points[i]),
                to: None,
            })
            .collect(),
        precedence: vec![],
        mutex: vec![],
        solver: None,
    };
    match Problem::from_file(&file, None) {
        Ok((problem, _)) => problem,
        Err(report) => panic!("the bench problem is invalid: {report:?}"),
    }
}

fn cached(c: &mut Criterion) {
    let f = fixture();
    let problem = city_problem(&f);
    let motion = Motion::new(&problem, PlannerKind::Visibility, 0);
    let truck = SpeciesId(0);
    let n = problem.points().len();
    let pairs: Vec<(PointId, PointId)> = (0..n)
        .flat_map(|i| (0..n).map(move |j| (PointId::from(i), PointId::from(j))))
        .collect();
    let failed = pairs
        .iter()
        .filter(|&&(a, b)| motion.length(truck, a, b).is_err())
        .count();
    eprintln!(
        "cached: {n} points, {} ordered pairs, {failed} without a path",
        pairs.len()
    );
    let mut g = c.benchmark_group("motion");
    g.warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    g.bench_function("cached_length/r1", |bench| {
        let mut k = 0;
        bench.iter(|| {
            let (a, b) = pairs[k % pairs.len()];
            k += 1;
            motion
                .length(black_box(truck), black_box(a), black_box(b))
                .ok()
        })
    });
    g.finish();
}

criterion_group!(
    benches,
    free_space_build,
    visibility_graph,
    queries,
    cold_queries,
    cached
);
criterion_main!(benches);
