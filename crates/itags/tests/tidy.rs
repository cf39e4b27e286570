//! Checks on the library's sources themselves, in the style of
//! rust-analyzer's `tidy`: the layers only look down, and files and
//! functions stay short enough to read.

#[path = "tidy/public_api.rs"]
mod public_api;

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The library's layers, lowest first. A module may use modules of lower
/// layers only: never one above it, never one beside it in its own layer.
/// This is the one place the order is written (ARCHITECTURE.md explains it).
const LAYERS: &[&[&str]] = &[
    &[
        "geometry", "bitset", "bytes", "names", "stats", "stop", "sweep",
    ],
    &["files"],
    &["world"],
    &["problem"],
    &["solution"],
    &["motion", "render"],
    &["schedule", "domain"],
    &["allocate", "baselines"],
    &["solve"],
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
/// `src/problem/validate/map/mod.rs`, `stats` for `src/stats.rs`).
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

/// The names lib.rs re-exports at the root (`pub use motion::{A, B};`),
/// each with the module that defines it.
fn root_exports(lib: &str) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    for item in lib.split(';') {
        let Some(path) = item.trim_start().strip_prefix("pub use ") else {
            continue;
        };
        let path: String = path.split_whitespace().collect();
        let Some((module, rest)) = path.split_once("::") else {
            continue;
        };
        let names = rest
            .rsplit_once('{')
            .map_or(rest, |(_, g)| g.trim_end_matches('}'));
        for name in names.split(',').filter(|n| !n.is_empty()) {
            let last = name.rsplit("::").next().unwrap_or(name);
            out.insert(last.to_string(), module.to_string());
        }
    }
    out
}

/// Every use of a module that is not below its user, and every use of a
/// root re-export (which would hide the module it comes from), in words.
fn violations(module: &str, code: &str, exports: &BTreeMap<String, String>) -> Vec<String> {
    let Some(own) = layer_of(module) else {
        return vec![format!(
            "module `{module}` is in no layer; add it to LAYERS in tests/tidy.rs"
        )];
    };
    let mut out = Vec::new();
    for used in crate_references(code) {
        if let Some(from) = exports.get(&used).filter(|_| layer_of(&used).is_none()) {
            out.push(format!(
                "`{module}` uses `crate::{used}`, the root's re-export: name `crate::{from}::{used}`"
            ));
        } else if used != module && layer_of(&used).is_some_and(|l| l >= own) {
            out.push(format!(
                "`{module}` uses `crate::{used}`, which is not below it"
            ));
        }
    }
    out
}

fn lib_exports() -> BTreeMap<String, String> {
    root_exports(&std::fs::read_to_string(src().join("lib.rs")).unwrap())
}

#[test]
fn layers_only_look_down() {
    let mut files = Vec::new();
    sources(&src(), &mut files);
    files.sort();
    let (mut errors, exports) = (Vec::new(), lib_exports());
    for file in &files {
        let module = module_of(file);
        if module == "lib" {
            continue;
        }
        let code = library_code(&std::fs::read_to_string(file).unwrap());
        for e in violations(&module, &code, &exports) {
            errors.push(format!("{}: {e}", file.display()));
        }
    }
    assert!(errors.is_empty(), "{}", errors.join("\n"));
}

#[test]
fn an_import_up_or_sideways_is_a_violation() {
    let none = BTreeMap::new();
    let up = library_code("use crate::problem::Problem;\nuse crate::solve::Solver;\n");
    assert_eq!(
        violations("allocate", &up, &none),
        ["`allocate` uses `crate::solve`, which is not below it"]
    );
    let beside = "use crate::{baselines::Baseline, motion::Motion};";
    assert_eq!(
        violations("allocate", beside, &none),
        ["`allocate` uses `crate::baselines`, which is not below it"]
    );
    // Comments and test modules do not count.
    let tests = "// crate::solve\n#[cfg(test)]\nmod tests { use crate::solve::Solver; }";
    assert!(violations("allocate", &library_code(tests), &none).is_empty());
    assert_eq!(violations("newcomer", "", &none).len(), 1);
}

/// A root re-export names the module it comes from, so that a use of it
/// inside the library is caught even when that module is below.
#[test]
fn a_use_of_a_root_re_export_is_a_violation() {
    let lib = "pub use names::UnknownName;\npub use problem::{\n    Algorithm, Allocation,\n};\npub use solve::{a::B, c::D};";
    let exports = root_exports(lib);
    let pairs: Vec<(&str, &str)> = exports
        .iter()
        .map(|(k, v)| (k.as_str(), v.as_str()))
        .collect();
    assert_eq!(
        pairs,
        [
            ("Algorithm", "problem"),
            ("Allocation", "problem"),
            ("B", "solve"),
            ("D", "solve"),
            ("UnknownName", "names")
        ]
    );
    assert_eq!(
        violations("problem", "use crate::UnknownName;", &exports),
        [
            "`problem` uses `crate::UnknownName`, the root's re-export: name `crate::names::UnknownName`"
        ]
    );
    assert!(violations("problem", "use crate::names::UnknownName;", &exports).is_empty());
}

/// Longest a source file may be, in lines (the library's, the other
/// crates', tests and benches alike).
const MAX_FILE_LINES: usize = 800;
/// Longest a function may be, in lines, unless a `// Long:` comment above
/// it says why.
const MAX_FN_LINES: usize = 100;

/// Functions of a file's library code longer than [`MAX_FN_LINES`] without
/// a `// Long:` reason: (name, first line, length).
fn long_functions(text: &str) -> Vec<(String, usize, usize)> {
    let lines: Vec<&str> = text.lines().collect();
    let end = lines
        .iter()
        .position(|l| l.trim_start().starts_with("#[cfg(test)]"))
        .unwrap_or(lines.len());
    let mut out = Vec::new();
    for i in 0..end {
        let t = lines[i].trim_start();
        let Some(rest) = ["pub fn ", "pub(crate) fn ", "pub(super) fn ", "fn "]
            .iter()
            .find_map(|p| t.strip_prefix(p))
        else {
            continue;
        };
        let name: String = rest
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        // The body: from the first `{` to its match (a `;` first: no body).
        let (mut depth, mut opened, mut last) = (0i64, false, None);
        'scan: for (j, line) in lines.iter().enumerate().take(end).skip(i) {
            let code = line.split("//").next().unwrap_or("");
            for c in code.chars() {
                match c {
                    ';' if !opened => break 'scan,
                    '{' => (depth, opened) = (depth + 1, true),
                    '}' => depth -= 1,
                    _ => {}
                }
                if opened && depth == 0 {
                    last = Some(j);
                    break 'scan;
                }
            }
        }
        let Some(last) = last else { continue };
        let length = last - i + 1;
        let reasoned = lines[..i]
            .iter()
            .rev()
            .take_while(|l| {
                let l = l.trim_start();
                l.starts_with("//") || l.starts_with("#[")
            })
            .any(|l| l.trim_start().starts_with("// Long:"));
        if length > MAX_FN_LINES && !reasoned {
            out.push((name, i + 1, length));
        }
    }
    out
}

#[test]
fn files_and_functions_are_short_enough_to_read() {
    // The library's sources and every other crate's: one rule for all.
    let mut files = Vec::new();
    let crates = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    for entry in std::fs::read_dir(&crates).unwrap() {
        let dir = entry.unwrap().path().join("src");
        if dir.is_dir() {
            sources(&dir, &mut files);
        }
    }
    files.sort();
    let mut errors = Vec::new();
    for file in &files {
        let text = std::fs::read_to_string(file).unwrap();
        let n = text.lines().count();
        if n > MAX_FILE_LINES {
            errors.push(format!(
                "{}: {n} lines; split it along its seams (at most {MAX_FILE_LINES})",
                file.display()
            ));
        }
        for (name, line, length) in long_functions(&text) {
            errors.push(format!(
                "{}:{line}: fn {name} is {length} lines; split it or say why in a `// Long:` comment above it",
                file.display()
            ));
        }
    }
    assert!(errors.is_empty(), "{}", errors.join("\n"));
}

#[test]
fn test_files_are_short_enough_to_read() {
    // Every crate's tests, and the sources of the other crates.
    let crates = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut files = Vec::new();
    for entry in std::fs::read_dir(&crates).unwrap() {
        let dir = entry.unwrap().path();
        for sub in ["tests", "benches", "src"] {
            let d = dir.join(sub);
            if d.is_dir() && !(sub == "src" && d == src()) {
                sources(&d, &mut files);
            }
        }
    }
    files.sort();
    assert!(files.len() > 40, "found only {} files", files.len());
    let long: Vec<String> = files
        .iter()
        .filter_map(|f| {
            let n = std::fs::read_to_string(f).unwrap().lines().count();
            (n > MAX_FILE_LINES).then(|| {
                format!(
                    "{}: {n} lines; split it along its seams (at most {MAX_FILE_LINES})",
                    f.display()
                )
            })
        })
        .collect();
    assert!(long.is_empty(), "{}", long.join("\n"));
}

#[test]
fn long_functions_are_found_and_reasons_accepted() {
    let body =
        |name: &str, n: usize| format!("fn {name}() {{\n{}}}\n", "    let x = 1;\n".repeat(n));
    let text = format!(
        "{}{}// Long: a table of cases.\n{}fn decl();\n",
        body("short", 10),
        body("long", 120),
        body("reasoned", 120)
    );
    assert_eq!(long_functions(&text), [("long".to_string(), 13, 122)]);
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

/// Every input file is read by `files::read` within the size cap: no other
/// library source reads a file whole (bytes.rs reads /proc/self/status).
#[test]
fn files_are_read_only_through_the_capped_reader() {
    let mut files = Vec::new();
    sources(&src(), &mut files);
    let mut found = Vec::new();
    for file in files {
        let name = file.strip_prefix(src()).unwrap().display().to_string();
        if name == "files.rs" {
            continue;
        }
        let code = library_code(&std::fs::read_to_string(&file).unwrap());
        for call in [
            "fs::read(",
            "fs::read_to_string(",
            "File::open(",
            "read_to_end(",
        ] {
            let allowed = name == "bytes.rs" && code.contains("\"/proc/self/status\"");
            if code.contains(call) && !allowed {
                found.push(format!("{name}: {call}"));
            }
        }
    }
    assert!(found.is_empty(), "reads past itags::files: {found:?}");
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
