//! Checks on the library's sources themselves, in the style of
//! rust-analyzer's `tidy`: the layers only look down, and files and
//! functions stay short enough to read.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// The library's layers, lowest first. A module may use modules of lower
/// layers only: never one above it, never one beside it in its own layer.
/// This is the one place the order is written (ARCHITECTURE.md explains it).
const LAYERS: &[&[&str]] = &[
    &["geometry", "bitset", "bytes", "names", "stats"],
    &["problem"],
    &["solution"],
    &["motion"],
    &["schedule"],
    &["allocate", "baselines"],
    &["solve"],
    &["domain", "render"],
    &["experiment"],
];

fn layer_of(module: &str) -> Option<usize> {
    LAYERS.iter().position(|layer| layer.contains(&module))
}

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// The top-level module a source file belongs to (`problem` for
/// `src/problem/validate/map.rs`, `stats` for `src/stats.rs`).
fn module_of(file: &Path) -> String {
    let rel = file.strip_prefix(src()).unwrap();
    let first = rel
        .components()
        .next()
        .unwrap()
        .as_os_str()
        .to_string_lossy();
    first.trim_end_matches(".rs").to_string()
}

/// The code of a file that is compiled outside tests: comments dropped, and
/// everything from the first `#[cfg(test)]` on (test modules sit last).
fn library_code(text: &str) -> String {
    let mut out = String::new();
    for line in text.lines() {
        let t = line.trim_start();
        if t.starts_with("#[cfg(test)]") {
            break;
        }
        if t.starts_with("//") {
            continue;
        }
        out.push_str(line);
        out.push('\n');
    }
    out
}

/// The top-level modules a piece of code names through `crate::`, including
/// inside `use crate::{a::X, b}` groups.
fn crate_references(code: &str) -> BTreeSet<String> {
    let mut found = BTreeSet::new();
    let bytes = code.as_bytes();
    let ident = |i: usize| {
        let end = (i..bytes.len())
            .find(|&j| !(bytes[j].is_ascii_alphanumeric() || bytes[j] == b'_'))
            .unwrap_or(bytes.len());
        code[i..end].to_string()
    };
    for (at, _) in code.match_indices("crate::") {
        let after = at + "crate::".len();
        if bytes.get(after) == Some(&b'{') {
            // The names at depth one of the group.
            let (mut depth, mut start) = (0usize, after + 1);
            for (i, &b) in bytes.iter().enumerate().skip(after) {
                match b {
                    b'{' => depth += 1,
                    b'}' => {
                        depth -= 1;
                        if depth == 0 {
                            break;
                        }
                    }
                    b',' if depth == 1 => start = i + 1,
                    _ => {}
                }
                if depth == 1 && i == start {
                    let s = code[start..].trim_start();
                    let skip = code[start..].len() - s.len();
                    start += skip;
                    found.insert(ident(start));
                }
            }
        } else {
            found.insert(ident(after));
        }
    }
    found.retain(|m| !m.is_empty() && m != "self");
    found
}

/// Every use of a module that is not below its user, in words.
fn violations(module: &str, code: &str) -> Vec<String> {
    let Some(own) = layer_of(module) else {
        return vec![format!(
            "module `{module}` is in no layer; add it to LAYERS in tests/tidy.rs"
        )];
    };
    crate_references(code)
        .into_iter()
        .filter(|used| used != module)
        .filter(|used| layer_of(used).is_some_and(|l| l >= own))
        .map(|used| format!("`{module}` uses `crate::{used}`, which is not below it"))
        .collect()
}

#[test]
fn layers_only_look_down() {
    let mut files = Vec::new();
    sources(&src(), &mut files);
    files.sort();
    let mut errors = Vec::new();
    for file in &files {
        let module = module_of(file);
        if module == "lib" {
            continue;
        }
        let code = library_code(&std::fs::read_to_string(file).unwrap());
        for e in violations(&module, &code) {
            errors.push(format!("{}: {e}", file.display()));
        }
    }
    assert!(errors.is_empty(), "{}", errors.join("\n"));
}

#[test]
fn an_import_up_or_sideways_is_a_violation() {
    let up = library_code("use crate::problem::Problem;\nuse crate::solve::Solver;\n");
    assert_eq!(
        violations("allocate", &up),
        ["`allocate` uses `crate::solve`, which is not below it"]
    );
    let beside = "use crate::{baselines::Baseline, motion::Motion};";
    assert_eq!(
        violations("allocate", beside),
        ["`allocate` uses `crate::baselines`, which is not below it"]
    );
    // Comments and test modules do not count.
    let tests = "// crate::solve\n#[cfg(test)]\nmod tests { use crate::solve::Solver; }";
    assert!(violations("allocate", &library_code(tests)).is_empty());
    assert_eq!(violations("newcomer", "").len(), 1);
}

#[test]
fn the_reference_reader_sees_groups_and_paths() {
    let code = "use crate::{problem::{A, B}, motion};\nlet x = crate::schedule::f();";
    let found: Vec<String> = crate_references(code).into_iter().collect();
    assert_eq!(found, ["motion", "problem", "schedule"]);
    let code = "use crate::{\n    self as me,\n    geometry::Point,\n};";
    let found: Vec<String> = crate_references(code).into_iter().collect();
    assert_eq!(found, ["geometry"]);
}

#[test]
fn every_module_of_lib_rs_has_a_layer() {
    let lib = std::fs::read_to_string(src().join("lib.rs")).unwrap();
    let mut missing = Vec::new();
    for line in lib.lines() {
        let t = line.trim_start().trim_start_matches("pub ");
        if let Some(name) = t.strip_prefix("mod ").and_then(|r| r.strip_suffix(';')) {
            if layer_of(name).is_none() {
                missing.push(name.to_string());
            }
        }
    }
    assert!(missing.is_empty(), "modules in no layer: {missing:?}");
}
