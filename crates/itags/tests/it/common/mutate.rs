//! Mutants of the example problems: byte mutations and structural
//! mutations of their JSON, from a seeded generator (deterministic).
#![allow(dead_code)] // each test file uses what it needs

use std::path::PathBuf;

use rand::Rng;
use rand::seq::SliceRandom;
use rand_pcg::Pcg64Mcg;
use serde_json::{Value, json};

/// The folder of the example problems.
pub fn examples_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// Every `examples/*.json`: (path, text), sorted by path.
pub fn example_texts() -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = std::fs::read_dir(examples_dir())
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

/// `text` with 1 to 3 bytes replaced, removed or inserted (from JSON's
/// alphabet), or None when that leaves no UTF-8.
pub fn byte_mutant(text: &str, rng: &mut Pcg64Mcg) -> Option<String> {
    let alphabet = b"{}[],:\"-+.0123456789eEaz \n\\";
    let mut bytes = text.to_string().into_bytes();
    for _ in 0..rng.gen_range(1..4) {
        let at = rng.gen_range(0..bytes.len());
        match rng.gen_range(0..3) {
            0 => bytes[at] = *alphabet.choose(rng).unwrap(),
            1 => {
                bytes.remove(at);
            }
            _ => bytes.insert(at, *alphabet.choose(rng).unwrap()),
        }
    }
    String::from_utf8(bytes).ok()
}

/// Paths to every node of a JSON value.
pub fn nodes(v: &Value, path: Vec<Value>, out: &mut Vec<Vec<Value>>) {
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

/// Values a structural mutation puts in place of a node.
pub fn odd_values() -> Vec<Value> {
    vec![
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
    ]
}

/// The structural mutants of one document: each of 1 or 2 mutations
/// (remove a key or element, duplicate an element, replace a node with
/// one of [`odd_values`]) at nodes drawn by `rng`.
pub struct Structural {
    original: Value,
    all: Vec<Vec<Value>>,
    odd: Vec<Value>,
}

impl Structural {
    /// The mutants of `text` (a JSON document).
    pub fn new(text: &str) -> Structural {
        let original: Value = serde_json::from_str(text).unwrap();
        let mut all = Vec::new();
        nodes(&original, Vec::new(), &mut all);
        Structural {
            original,
            all,
            odd: odd_values(),
        }
    }

    /// The next mutant, pretty-printed.
    pub fn mutant(&self, rng: &mut Pcg64Mcg) -> String {
        let mut v = self.original.clone();
        for _ in 0..rng.gen_range(1..3) {
            let path = self.all.choose(rng).unwrap().clone();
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
                        *target = self.odd.choose(rng).unwrap().clone();
                    }
                }
            }
        }
        serde_json::to_string_pretty(&v).unwrap()
    }
}
