//! No input makes reading panic: truncated, byte-mutated and structurally
//! mutated versions of the examples only ever give a problem or a report
//! with at least one error. Accepted mutants must also round-trip.

use std::path::PathBuf;

use itags::problem::Problem;
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;
use serde_json::{json, Value};

fn example_texts() -> Vec<(String, String)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut out: Vec<(String, String)> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .map(|p| {
            (
                p.display().to_string(),
                std::fs::read_to_string(&p).unwrap(),
            )
        })
        .collect();
    out.sort();
    assert!(!out.is_empty());
    out
}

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
    let alphabet = b"{}[],:\"-+.0123456789eEaz \n\\";
    for (i, (_, text)) in example_texts().into_iter().enumerate() {
        let mut rng = Pcg64Mcg::seed_from_u64(1000 + i as u64);
        let mut tally = Tally::default();
        for _ in 0..600 {
            let mut bytes = text.clone().into_bytes();
            for _ in 0..rng.gen_range(1..4) {
                let at = rng.gen_range(0..bytes.len());
                match rng.gen_range(0..3) {
                    0 => bytes[at] = *alphabet.choose(&mut rng).unwrap(),
                    1 => {
                        bytes.remove(at);
                    }
                    _ => bytes.insert(at, *alphabet.choose(&mut rng).unwrap()),
                }
            }
            if let Ok(t) = String::from_utf8(bytes) {
                check(&t, &mut tally);
            }
        }
        assert!(tally.rejected > 0);
    }
}

/// Paths to every node of a JSON value.
fn nodes(v: &Value, path: Vec<Value>, out: &mut Vec<Vec<Value>>) {
    out.push(path.clone());
    match v {
        Value::Object(m) => {
            for (k, c) in m {
                let mut p = path.clone();
                p.push(json!(k));
                nodes(c, p, out);
            }
        }
        Value::Array(a) => {
            for (i, c) in a.iter().enumerate() {
                let mut p = path.clone();
                p.push(json!(i));
                nodes(c, p, out);
            }
        }
        _ => {}
    }
}

/// The node at `path`, if an earlier mutation left it there.
fn at<'a>(v: &'a mut Value, path: &[Value]) -> Option<&'a mut Value> {
    path.iter().try_fold(v, |v, seg| match seg {
        Value::String(k) => v.get_mut(k.as_str()),
        Value::Number(i) => v.get_mut(i.as_u64().unwrap() as usize),
        _ => None,
    })
}

#[test]
fn structural_mutations_never_panic() {
    let odd = [
        json!(null),
        json!(true),
        json!(-1),
        json!(0),
        json!(1e308),
        json!(-1e308),
        json!(1e-320),
        json!(""),
        json!("open"),
        json!("hospital"),
        json!([]),
        json!({}),
        json!([1]),
        json!([0, 0]),
        json!([[0, 0], [0, 0], [0, 0]]),
        json!({"min": [0, 0], "max": [-1, -1]}),
        json!(["a", "a"]),
        json!("x".repeat(1000)),
    ];
    for (i, (name, text)) in example_texts().into_iter().enumerate() {
        let original: Value = serde_json::from_str(&text).unwrap();
        let mut all = Vec::new();
        nodes(&original, Vec::new(), &mut all);
        let mut rng = Pcg64Mcg::seed_from_u64(2000 + i as u64);
        let mut tally = Tally::default();
        for _ in 0..800 {
            let mut v = original.clone();
            for _ in 0..rng.gen_range(1..3) {
                let path = all.choose(&mut rng).unwrap().clone();
                if path.is_empty() {
                    continue;
                }
                let (parent_path, last) = path.split_at(path.len() - 1);
                match rng.gen_range(0..4) {
                    // Remove a key or an array element.
                    0 => match (at(&mut v, parent_path), &last[0]) {
                        (Some(Value::Object(m)), Value::String(k)) => {
                            m.shift_remove(k);
                        }
                        (Some(Value::Array(a)), Value::Number(n))
                            if (n.as_u64().unwrap() as usize) < a.len() =>
                        {
                            a.remove(n.as_u64().unwrap() as usize);
                        }
                        _ => {}
                    },
                    // Duplicate an array element (duplicate names, pairs).
                    1 => {
                        if let (Some(Value::Array(a)), Value::Number(n)) =
                            (at(&mut v, parent_path), &last[0])
                        {
                            if let Some(e) = a.get(n.as_u64().unwrap() as usize).cloned() {
                                a.push(e);
                            }
                        }
                    }
                    // Replace with an odd value.
                    _ => {
                        if let Some(target) = at(&mut v, &path) {
                            *target = odd.choose(&mut rng).unwrap().clone();
                        }
                    }
                }
            }
            check(&serde_json::to_string_pretty(&v).unwrap(), &mut tally);
        }
        eprintln!("{name}: {tally:?}");
        assert!(
            tally.rejected > 100 && tally.accepted > 10,
            "{name}: {tally:?}"
        );
    }
}
