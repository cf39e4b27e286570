//! ROS occupancy-grid maps: a synthetic indoor map of 1000 x 1700 cells at
//! 0.03 m (30 m x 51 m: rooms, corridors, walls 3 to 6 cells thick,
//! furniture, unexplored rooms, unknown beyond the outer walls;
//! `itags::domain::indoor`), written as a PGM and YAML file, and a problem
//! on it with a ground robot of radius 0.25 m:
//!
//! - `ros_map/load`: `Problem::load` (YAML, PGM, tracing and simplifying
//!   the obstacle polygons, validation);
//! - `ros_map/load_and_prepare`: that, then the species' free space and
//!   its visibility graph (`Visibility::prepare`);
//! - `ros_map/cold_query`: one uncached query on a fresh planner whose
//!   graph is built (no edge checked yet), cycling through 100 random pairs
//!   of points in the largest connected part of the free space;
//! - `ros_map/warm_query`: uncached queries on one planner, edges checked
//!   by earlier queries kept.
//!
//! Before the benchmarks it prints the map's figures and the medians over
//! the 100 pairs, and compares path lengths with 8-connected grid paths.
//! Run with `cargo bench -p itags --bench maps`.

#[path = "../tests/it/common/grid.rs"]
mod grid;

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use criterion::{BatchSize, Criterion, SamplingMode, black_box, criterion_group, criterion_main};
use itags::domain::indoor::{IndoorMap, indoor, write_ros_map};
use itags::geometry::{Point, polyline_length};
use itags::motion::visibility::Visibility;
use itags::motion::{FreeSpace, Motion, SpacePlanner, free_spaces};
use itags::problem::{Problem, SpeciesId};
use itags::world::Map;
use itags::world::ros::{self, OccupancyGrid, UnknownCells};
use rand::{Rng, SeedableRng};

const RESOLUTION: f64 = 0.03;
const RADIUS: f64 = 0.25;
const PAIRS: usize = 100;

struct Fixture {
    problem_path: PathBuf,
    grid: OccupancyGrid,
    clear: Vec<bool>,
    /// Cells of the largest connected part of the clear cells.
    part: Vec<usize>,
    pairs: Vec<(Point, Point)>,
}

fn fixture() -> Fixture {
    let dir = std::env::temp_dir().join(format!("itags-bench-maps-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let image = indoor(&IndoorMap::default(), 1);
    let yaml = write_ros_map(&dir, "indoor", &image, RESOLUTION, Point::new(-5.0, -3.0)).unwrap();
    let grid = ros::load(&yaml).unwrap();
    let clear = grid::clear_cells(&grid, UnknownCells::Blocked, RADIUS + 1.5 * RESOLUTION);
    let part = grid::largest_part(&grid, &clear);
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(7);
    let mut pick = || grid::centre(&grid, part[rng.gen_range(0..part.len())]);
    let pairs: Vec<(Point, Point)> = (0..PAIRS).map(|_| (pick(), pick())).collect();
    let problem_path = dir.join("indoor.json");
    std::fs::write(&problem_path, problem_text(pairs[0].0, pairs[0].1)).unwrap();
    Fixture {
        problem_path,
        grid,
        clear,
        part,
        pairs,
    }
}

fn problem_text(at: Point, to: Point) -> String {
    format!(
        r#"{{"format": "itags-problem/1", "name": "indoor-bench", "traits": ["carry"],
 "map": {{"ros": "indoor.yaml"}},
 "species": [{{"name": "bot", "traits": {{"carry": 1}}, "speed": 1, "radius": {RADIUS}, "space": "ground"}}],
 "robots": [{{"name": "bot-1", "species": "bot", "at": [{}, {}]}}],
 "tasks": [{{"name": "fetch", "requires": {{"carry": 1}}, "duration": 1, "from": [{}, {}]}}]}}"#,
        at.x, at.y, to.x, to.y
    )
}

fn load(path: &Path) -> Problem {
    Problem::load(path)
        .unwrap_or_else(|r| panic!("{}", r.render(None)))
        .0
}

fn space(problem: &Problem) -> Arc<FreeSpace> {
    free_spaces(problem).0.remove(0)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Prints the map's figures, the time to load and prepare, the medians of
/// cold and warm queries, and path lengths against grid paths.
fn describe(f: &Fixture) {
    let t = Instant::now();
    let problem = load(&f.problem_path);
    let loaded = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let s = space(&problem);
    let built = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let planner = Visibility::new(s.clone());
    planner.prepare(&|| false);
    let prepared = t.elapsed().as_secs_f64();
    let Map::File { geometry, .. } = problem.map() else {
        unreachable!()
    };
    let vertices: usize = geometry.obstacles.iter().map(|o| o.polygon.len()).sum();
    let blocked = f.grid.blocked(UnknownCells::Blocked);
    eprintln!(
        "map: {} x {} cells, {} blocked, {} obstacle polygons, {vertices} vertices, {} corners (radius {RADIUS}); clear part {} cells",
        f.grid.width,
        f.grid.height,
        blocked.iter().filter(|&&b| b).count(),
        geometry.obstacles.len(),
        s.corners().len(),
        f.part.len()
    );
    eprintln!(
        "load {:.0} ms, free space {:.0} ms, visibility graph {:.0} ms: {:.0} ms in all",
        loaded * 1e3,
        built * 1e3,
        prepared * 1e3,
        (loaded + built + prepared) * 1e3
    );
    let mut cold = Vec::new();
    let mut ratios = Vec::new();
    for (k, &(a, b)) in f.pairs.iter().enumerate() {
        let fresh = Visibility::new(s.clone());
        fresh.prepare(&|| false);
        let t = Instant::now();
        let path = fresh.plan(a, b);
        cold.push(t.elapsed().as_secs_f64() * 1e3);
        let path = path.unwrap_or_else(|e| panic!("pair {k} {a} -> {b}: {e}"));
        if k < 10 {
            let from = f
                .grid
                .cell_at(a)
                .map(|(c, r)| r * f.grid.width + c)
                .unwrap();
            let to = f
                .grid
                .cell_at(b)
                .map(|(c, r)| r * f.grid.width + c)
                .unwrap();
            let (dist, _) = grid::dijkstra(&f.grid, &f.clear, from);
            ratios.push(polyline_length(&path) / dist[to].max(1e-9));
        }
    }
    let mut warm = Vec::new();
    for &(a, b) in &f.pairs {
        let t = Instant::now();
        let _ = black_box(planner.plan(a, b));
        warm.push(t.elapsed().as_secs_f64() * 1e3);
    }
    eprintln!(
        "{PAIRS} pairs: cold query median {:.2} ms (max {:.2}), warm median {:.2} ms; itags length / 8-connected grid length over 10 pairs: max {:.3}, median {:.3}",
        median(cold.clone()),
        cold.iter().cloned().fold(0.0, f64::max),
        median(warm),
        ratios.iter().cloned().fold(0.0, f64::max),
        median(ratios)
    );
}

fn ros_map(c: &mut Criterion) {
    let f = fixture();
    describe(&f);
    let mut g = c.benchmark_group("ros_map");
    g.sampling_mode(SamplingMode::Flat)
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(10));
    g.bench_function("load", |b| b.iter(|| black_box(load(&f.problem_path))));
    g.bench_function("load_and_prepare", |b| {
        b.iter(|| {
            let problem = load(&f.problem_path);
            let motion = Motion::with_planner(&problem, 0, |space, _, _| {
                let planner = Visibility::new(space);
                planner.prepare(&|| false);
                Box::new(planner)
            });
            black_box(motion.free_space(SpeciesId(0)).corners().len())
        })
    });
    let problem = load(&f.problem_path);
    let s = space(&problem);
    let mut k = 0;
    let mut next = || {
        k += 1;
        f.pairs[k % f.pairs.len()]
    };
    g.bench_function("cold_query", |b| {
        b.iter_batched(
            || {
                let planner = Visibility::new(s.clone());
                planner.prepare(&|| false);
                (planner, next())
            },
            |(planner, (a, b))| black_box(planner.plan(a, b).ok()),
            BatchSize::PerIteration,
        )
    });
    let planner = Visibility::new(s.clone());
    for &(a, b) in &f.pairs {
        let _ = planner.plan(a, b);
    }
    g.bench_function("warm_query", |b| {
        b.iter(|| {
            let (a, b) = next();
            black_box(planner.plan(a, b).ok())
        })
    });
    g.finish();
}

criterion_group!(benches, ros_map);
criterion_main!(benches);
