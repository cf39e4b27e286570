//! Reading, writing and reading again keeps a problem equal, for the bundled
//! examples and for randomly generated problems; generated problems validate.

use std::path::PathBuf;

use itags::domain::random::RandomProblem;
use itags::problem::Problem;
use proptest::prelude::*;

fn examples() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("examples/ exists")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    files.sort();
    files
}

/// Writes `p`, reads it back (map files relative to `base`), and checks
/// both the problem and the text.
fn assert_round_trip_in(p: &Problem, base: Option<&std::path::Path>) {
    let text = p.to_json();
    let (back, _) = Problem::parse(&text, base).unwrap_or_else(|r| {
        panic!(
            "written problem does not read back:\n{}\n{text}",
            r.render(None)
        )
    });
    assert_eq!(&back, p);
    assert_eq!(back.to_json(), text, "writing is not stable");
}

/// [`assert_round_trip_in`] for a problem without map files.
fn assert_round_trip(p: &Problem) {
    assert_round_trip_in(p, None);
}

#[test]
fn examples_validate_without_warnings_and_round_trip() {
    let files = examples();
    assert!(
        files.len() >= 3,
        "expected at least three examples, found {files:?}"
    );
    for path in files {
        let (p, warnings) = Problem::load(&path)
            .unwrap_or_else(|r| panic!("{} is invalid:\n{}", path.display(), r.render(None)));
        assert!(warnings.is_empty(), "{}: {warnings:?}", path.display());
        assert_round_trip_in(&p, path.parent());
    }
}

#[test]
fn examples_have_the_promised_sizes() {
    let load = |name: &str| {
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../examples")
            .join(name);
        Problem::load(&path).unwrap().0
    };
    let tiny = load("tiny.json");
    assert_eq!((tiny.robots().len(), tiny.tasks().len()), (2, 3));
    assert_eq!(tiny.map(), &itags::world::Map::Open);
    let small = load("small.json");
    assert_eq!((small.robots().len(), small.tasks().len()), (5, 8));
    let spaces: Vec<&str> = small.spaces().iter().map(String::as_str).collect();
    assert!(spaces.contains(&"ground") && spaces.contains(&"air"));
    assert!(matches!(small.map(), itags::world::Map::Polygons(m) if !m.obstacles.is_empty()));
    let medium = load("medium.json");
    assert_eq!((medium.robots().len(), medium.tasks().len()), (10, 20));
}

fn sizes() -> impl Strategy<Value = (RandomProblem, u64)> {
    (
        1usize..12,
        0usize..16,
        1usize..5,
        1usize..5,
        prop_oneof![Just(0usize), 2usize..10],
        0.0f64..0.6,
        0.0f64..0.4,
        0usize..4,
        any::<u64>(),
    )
        .prop_map(
            |(robots, tasks, traits, species, cells, density, prec, mutex, seed)| {
                let params = RandomProblem {
                    robots,
                    tasks,
                    traits,
                    species,
                    cells,
                    building_density: density,
                    precedence_density: prec,
                    mutex_pairs: mutex,
                    ..RandomProblem::default()
                };
                (params, seed)
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn random_valid_problems_validate_and_round_trip((params, seed) in sizes()) {
        let file = params.generate(seed);
        let (p, _warnings) = Problem::from_file(&file, None)
            .map_err(|r| TestCaseError::fail(r.render(None)))?;
        prop_assert_eq!(p.robots().len(), params.robots);
        prop_assert_eq!(p.tasks().len(), params.tasks);
        // Every requirement is within the team's total, as validation promised.
        for t in 0..p.tasks().len() {
            for u in 0..p.traits().len() {
                let team: f64 = (0..p.robots().len()).map(|r| p.robot_traits().get(r, u)).sum();
                prop_assert!(p.desired_traits().get(t, u) <= team * (1.0 + itags::problem::TRAIT_TOLERANCE));
            }
        }
        assert_round_trip(&p);
        // The generator is deterministic.
        prop_assert_eq!(params.generate(seed), file);
    }
}

#[test]
fn the_example_in_docs_format_md_is_valid() {
    let doc = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../docs/format.md"),
    )
    .unwrap();
    let start = doc
        .find("```json\n")
        .expect("docs/format.md has a JSON example")
        + 8;
    let end = start + doc[start..].find("```").unwrap();
    let (p, warnings) =
        Problem::parse(&doc[start..end], None).unwrap_or_else(|r| panic!("{}", r.render(None)));
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(p.name(), "warehouse-fire");
    assert_round_trip(&p);
}
