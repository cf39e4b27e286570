//! What several test files share.

pub mod mutate;
pub mod outcome;

use std::path::PathBuf;

/// The RoboCup Rescue test map in `shared/data` beside the checkout
/// (canonical path), or None, with a message, when it is absent; under CI
/// (`CI=true`) its absence is a failure.
#[allow(dead_code)] // each test file uses what it needs
pub fn robocup_test_map() -> Option<PathBuf> {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/robocup/test/map.gml");
    if path.exists() {
        return Some(path.canonicalize().expect("an existing path"));
    }
    assert!(
        std::env::var("CI").as_deref() != Ok("true"),
        "the RoboCup test map {} is missing (required on CI)",
        path.display()
    );
    eprintln!("skipping: RoboCup test map {} not found", path.display());
    None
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
