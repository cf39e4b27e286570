//! No accepted input crashes the solver or gets an unverified answer:
//! every structural mutant of the examples that validation accepts, and a
//! sample of the accepted byte mutants, is solved with every algorithm
//! under a node limit (common::outcome::RUNS), and each run ends solved
//! with a solution that verifies, infeasible, at a limit or (a baseline)
//! incomplete, with its reason.

use crate::common;

use std::time::{Duration, Instant};

use common::mutate::{Structural, byte_mutant, example_texts, examples_dir};
use common::outcome::{Tally, solve_all};
use itags::Problem;
use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;
use rayon::prelude::*;

/// A safety net only: the node limits end the searches first.
const TIME_LIMIT: Duration = Duration::from_secs(2);
/// Structural mutants per example (about 45 % are accepted).
const MUTANTS: u64 = 500;

/// Solves every accepted text (in parallel: each run is deterministic);
/// the failures, each with the file its mutant was written to.
fn solve_accepted(label: &str, texts: &[String], tally: &mut Tally) -> Vec<String> {
    let results: Vec<(Tally, Option<String>)> = texts
        .par_iter()
        .enumerate()
        .filter_map(|(k, text)| {
            let (problem, _) = Problem::parse(text, Some(&examples_dir())).ok()?;
            let mut mine = Tally::default();
            let failure = solve_all(&problem, TIME_LIMIT, &mut mine).err().map(|e| {
                let file = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
                    .join(format!("mutant-{label}-{k}.json"));
                std::fs::write(&file, text).unwrap();
                format!("{}: {e}", file.display())
            });
            Some((mine, failure))
        })
        .collect();
    let mut failures = Vec::new();
    for (mine, failure) in results {
        tally.merge(&mine);
        failures.extend(failure);
    }
    failures
}

fn stem(name: &str) -> String {
    std::path::Path::new(name)
        .file_stem()
        .unwrap()
        .to_string_lossy()
        .into_owned()
}

#[test]
fn accepted_structural_mutants_solve_and_verify() {
    let started = Instant::now();
    let (mut tally, mut failures, mut accepted) = (Tally::default(), Vec::new(), 0);
    for (i, (name, text)) in example_texts().into_iter().enumerate() {
        let mutants = Structural::new(&text);
        // The seed of tests/it/fuzz/robustness.rs: the first of its 800.
        let mut rng = Pcg64Mcg::seed_from_u64(2000 + i as u64);
        let n = common::sweep(MUTANTS) as usize;
        let texts: Vec<String> = (0..n).map(|_| mutants.mutant(&mut rng)).collect();
        let ok = texts
            .iter()
            .filter(|t| Problem::parse(t, Some(&examples_dir())).is_ok())
            .count();
        accepted += ok;
        // Of the full 500, more than 10.
        assert!(ok * 50 > n, "{name}: only {ok} of {n} mutants accepted");
        failures.extend(solve_accepted(
            &format!("s-{}", stem(&name)),
            &texts,
            &mut tally,
        ));
    }
    eprintln!(
        "{accepted} accepted mutants: {tally:?} in {:.1?}",
        started.elapsed()
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(tally.solved > accepted, "{tally:?}");
    assert!(
        tally.limit > 0 && tally.infeasible + tally.incomplete > 0,
        "{tally:?}"
    );
}

#[test]
fn accepted_byte_mutants_solve_and_verify() {
    let (mut tally, mut failures, mut accepted) = (Tally::default(), Vec::new(), 0);
    for (i, (name, text)) in example_texts().into_iter().enumerate() {
        let mut rng = Pcg64Mcg::seed_from_u64(3000 + i as u64);
        // The first 15 accepted of up to 3000 mutants.
        let texts: Vec<String> = (0..3000)
            .filter_map(|_| byte_mutant(&text, &mut rng))
            .filter(|t| Problem::parse(t, Some(&examples_dir())).is_ok())
            .take(15)
            .collect();
        accepted += texts.len();
        failures.extend(solve_accepted(
            &format!("b-{}", stem(&name)),
            &texts,
            &mut tally,
        ));
    }
    eprintln!("{accepted} accepted byte mutants: {tally:?}");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(
        accepted >= 30 && tally.solved > accepted,
        "{accepted}: {tally:?}"
    );
}
