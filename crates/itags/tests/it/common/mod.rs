//! What several test files share.

pub mod generated;
pub mod mutate;
pub mod outcome;
pub mod verify;

use std::path::PathBuf;

#[path = "../../../src/sweep.rs"]
mod sweep;
pub use sweep::sweep;

/// The RoboCup Rescue test map bundled in `examples/maps/robocup-test`
/// (canonical path); a missing fixture fails the test.
#[allow(dead_code)] // each test file uses what it needs
pub fn robocup_test_map() -> PathBuf {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/maps/robocup-test/map.gml");
    path.canonicalize()
        .unwrap_or_else(|e| panic!("the RoboCup test map {}: {e}", path.display()))
}

/// A random valid problem: `robots` and `tasks` drawn from the ranges by a
/// generator seeded with `seed`, 1 to 3 traits, an open map or one with
/// buildings (by `seed` mod 3), some precedence and at most one mutex pair.
#[allow(dead_code)] // each test file uses what it needs
pub fn random_problem(
    seed: u64,
    robots: std::ops::Range<usize>,
    tasks: std::ops::Range<usize>,
) -> itags::Problem {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(seed);
    let params = itags::domain::random::RandomProblem {
        robots: rng.gen_range(robots),
        tasks: rng.gen_range(tasks),
        traits: rng.gen_range(1..4),
        cells: [0, 4, 6][seed as usize % 3],
        building_density: 0.3,
        precedence_density: 0.2,
        mutex_pairs: rng.gen_range(0..2),
        ..Default::default()
    };
    itags::Problem::from_file(&params.generate(seed), None)
        .expect("random problems are valid")
        .0
}

pub mod grid;
