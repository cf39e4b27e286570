//! No input makes reading panic: truncated, byte-mutated and structurally
//! mutated versions of the examples only ever give a problem or a report
//! with at least one error. Accepted mutants must also round-trip.

use crate::common;

use common::mutate::{Structural, byte_mutant, example_texts};
use std::path::PathBuf;

use itags::problem::Problem;
use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;

#[derive(Default, Debug)]
struct Tally {
    accepted: usize,
    rejected: usize,
}

/// Reads `text`; an accepted problem must write and read back equal, a
/// rejected one must come with an error.
fn check(text: &str, tally: &mut Tally) {
    // Map files (examples/ros-depot.json's) are relative to the examples.
    let base = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    match Problem::parse(text, Some(&base)) {
        Ok((p, _)) => {
            tally.accepted += 1;
            let (back, _) =
                Problem::parse(&p.to_json(), Some(&base)).expect("accepted problem reads back");
            assert_eq!(back, p);
        }
        Err(report) => {
            tally.rejected += 1;
            assert!(
                report.errors().next().is_some(),
                "a rejection without an error: {report:?}"
            );
            // Rendering must not panic either.
            let _ = report.render(Some("x.json"));
        }
    }
}

#[test]
fn truncated_files_are_rejected_cleanly() {
    for (name, text) in example_texts() {
        let mut tally = Tally::default();
        let cuts: Vec<usize> = text.char_indices().map(|(i, _)| i).collect();
        let step = (cuts.len() / 400).max(1);
        for &cut in cuts.iter().step_by(step) {
            check(&text[..cut], &mut tally);
        }
        // Every proper prefix is missing its closing brace.
        assert_eq!(tally.accepted, 0, "{name}: {tally:?}");
    }
}

#[test]
fn byte_mutations_never_panic() {
    for (i, (_, text)) in example_texts().into_iter().enumerate() {
        let mut rng = Pcg64Mcg::seed_from_u64(1000 + i as u64);
        let mut tally = Tally::default();
        for _ in 0..common::sweep(600) {
            if let Some(t) = byte_mutant(&text, &mut rng) {
                check(&t, &mut tally);
            }
        }
        assert!(tally.rejected > 0);
    }
}

#[test]
fn structural_mutations_never_panic() {
    for (i, (name, text)) in example_texts().into_iter().enumerate() {
        let mutants = Structural::new(&text);
        let mut rng = Pcg64Mcg::seed_from_u64(2000 + i as u64);
        let mut tally = Tally::default();
        let n = common::sweep(800) as usize;
        for _ in 0..n {
            check(&mutants.mutant(&mut rng), &mut tally);
        }
        eprintln!("{name}: {tally:?}");
        // Of the full 800: more than 100 rejected and 10 accepted.
        assert!(
            tally.rejected * 8 > n && tally.accepted * 80 > n,
            "{name}: {tally:?}"
        );
    }
}
