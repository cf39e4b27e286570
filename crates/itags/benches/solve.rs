//! `solve` on generated problems of 20 robots and 40 tasks (ground and air
//! species, buildings): ITAGS with alpha = 0.5 and ITAGS_S. Prints, per
//! problem, wall time, nodes per second and the makespans of both, then
//! criterion times one problem with each algorithm, the baselines CFLA2 and
//! CCF included (their times include the complete graph's motion queries).

use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use itags::baselines::Baseline;
use itags::domain::random::RandomProblem;
use itags::problem::Problem;
use itags::solve::{Algorithm, SolveOptions, Solver, Status};

fn problem(seed: u64) -> Problem {
    let params = RandomProblem {
        robots: 20,
        tasks: 40,
        traits: 3,
        species: 4,
        cells: 10,
        cell_size: 100.0,
        building_density: 0.3,
        precedence_density: 0.02,
        mutex_pairs: 2,
    };
    Problem::from_file(&params.generate(seed), None)
        .expect("generated problems are valid")
        .0
}

fn options(algorithm: Algorithm) -> SolveOptions {
    SolveOptions {
        algorithm,
        alpha: 0.5,
        time_limit: Some(std::time::Duration::from_secs(60)),
        ..SolveOptions::default()
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn survey() {
    let (mut wall, mut wall_s, mut ratio) = (Vec::new(), Vec::new(), Vec::new());
    let mut rates = Vec::new();
    for seed in 0..10 {
        let p = problem(seed);
        let t = Instant::now();
        let a = Solver::new(&p, options(Algorithm::Itags)).solve();
        let ta = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let b = Solver::new(&p, options(Algorithm::Sequential)).solve();
        let tb = t.elapsed().as_secs_f64();
        let (ma, mb) = (
            a.solution.makespan.unwrap_or(f64::NAN),
            b.solution.makespan.unwrap_or(f64::NAN),
        );
        eprintln!(
            "seed {seed}: itags {:?} {ta:.3} s ({} expanded, {:.0} nodes/s, motion {:.3} s) makespan {ma:.1}; sequential {:?} {tb:.3} s makespan {mb:.1}",
            a.status,
            a.stats.expanded,
            a.stats.generated as f64 / ta,
            a.stats.motion_seconds,
            b.status
        );
        if a.status == Status::Solved && b.status == Status::Solved {
            ratio.push(mb / ma);
        }
        wall.push(ta);
        wall_s.push(tb);
        rates.push(a.stats.generated as f64 / ta);
    }
    eprintln!(
        "median wall: itags {:.3} s, sequential {:.3} s; median generated nodes/s {:.0}; median makespan sequential/itags {:.3}",
        median(wall),
        median(wall_s),
        median(rates),
        median(ratio)
    );
}

fn solve(c: &mut Criterion) {
    survey();
    let p = problem(0);
    let mut g = c.benchmark_group("solve");
    g.sample_size(10);
    g.bench_function("itags/20x40", |b| {
        b.iter(|| Solver::new(&p, options(Algorithm::Itags)).solve())
    });
    g.bench_function("sequential/20x40", |b| {
        b.iter(|| Solver::new(&p, options(Algorithm::Sequential)).solve())
    });
    for baseline in [Baseline::Cfla2, Baseline::Ccf] {
        g.bench_function(format!("{}/20x40", baseline.name()), |b| {
            b.iter(|| Solver::new(&p, options(baseline.into())).solve())
        });
    }
    g.finish();
}

criterion_group!(benches, solve);
criterion_main!(benches);
