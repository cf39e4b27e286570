//! The library's public names, read from its sources, against the list in
//! `tests/public-api.txt`: growing (or shrinking) the API is a visible
//! decision. After a deliberate change, `ITAGS_BLESS=1 cargo test -p itags
//! --test tidy public_api` writes the new list; review its diff like code.
//!
//! A name is public when every module on its path is declared `pub mod`
//! (or it is re-exported with `pub use` from one that is). Listed: modules,
//! free items (`fn`, `struct`, `enum`, `trait`, `type`, `const`, `static`,
//! macros), re-exports, and the `pub fn`s of impls of a public type in its
//! module's own file, as `Type::name`. Items under `#[doc(hidden)]` and test modules are left out.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// The file of module `name` declared in `file` (`a/mod.rs` or `a.rs`
/// beside `file`, or under its folder when `file` is not a `mod.rs`).
fn module_file(file: &Path, name: &str) -> Option<PathBuf> {
    let stem = file.file_stem()?.to_str()?;
    let dir = match stem {
        "lib" | "mod" => file.parent()?.to_path_buf(),
        _ => file.parent()?.join(stem),
    };
    [
        dir.join(name).join("mod.rs"),
        dir.join(format!("{name}.rs")),
    ]
    .into_iter()
    .find(|p| p.exists())
}

/// The first word after a keyword, up to a character that ends a name.
fn name_after(rest: &str) -> &str {
    let end = rest
        .find(|c: char| !(c.is_alphanumeric() || c == '_'))
        .unwrap_or(rest.len());
    &rest[..end]
}

/// The type an `impl` line is for: `impl<T> Trait for Name<T> {` is `Name`.
fn impl_type(line: &str) -> String {
    let head = line.trim_end_matches('{').trim();
    let target = head.rsplit(" for ").next().unwrap_or(head);
    let target = target.strip_prefix("impl").unwrap_or(target).trim_start();
    // Skip the impl's own generics.
    let target = match target.strip_prefix('<') {
        Some(t) => {
            let mut depth = 1;
            let at = t
                .char_indices()
                .find(|&(_, c)| {
                    depth += match c {
                        '<' => 1,
                        '>' => -1,
                        _ => 0,
                    };
                    depth == 0
                })
                .map_or(0, |(i, _)| i + 1);
            t[at..].trim_start()
        }
        None => target,
    };
    let target = target.rsplit("::").next().unwrap_or(target);
    name_after(target).to_string()
}

/// The public names of module `path` (its file `file`), and those of its
/// public submodules.
fn collect(
    file: &Path,
    path: &str,
    out: &mut BTreeSet<String>,
    methods: &mut Vec<(String, String)>,
) {
    let text = std::fs::read_to_string(file).unwrap();
    let code: String = text
        .split("\n#[cfg(test)]")
        .next()
        .unwrap_or("")
        .to_string();
    let join = |name: &str| match path {
        "" => name.to_string(),
        p => format!("{p}::{name}"),
    };
    let (mut hidden, mut in_impl) = (false, None::<String>);
    let mut statement = String::new();
    for line in code.lines() {
        let t = line.trim_start();
        let indent = line.len() - t.len();
        if !statement.is_empty() {
            statement.push_str(t);
            if t.ends_with(';') {
                reexports(&statement, &join, out);
                statement.clear();
            }
            continue;
        }
        if t.starts_with("#[doc(hidden)]") {
            hidden = true;
            continue;
        }
        if t.starts_with("#[") || t.starts_with("//") || t.is_empty() {
            continue;
        }
        let was_hidden = std::mem::take(&mut hidden);
        if indent == 0 {
            in_impl = None;
            if t.starts_with("impl") {
                in_impl = Some(impl_type(t));
                continue;
            }
        }
        if let (Some(ty), 4) = (&in_impl, indent) {
            if let Some(rest) = t
                .strip_prefix("pub fn ")
                .or(t.strip_prefix("pub const fn "))
            {
                if !was_hidden {
                    methods.push((join(ty), join(&format!("{ty}::{}", name_after(rest)))));
                }
            }
            continue;
        }
        if indent != 0 || was_hidden {
            continue;
        }
        if let Some(rest) = t.strip_prefix("pub use ") {
            statement.push_str(rest);
            if t.ends_with(';') {
                reexports(&statement, &join, out);
                statement.clear();
            }
            continue;
        }
        if let Some(rest) = t.strip_prefix("pub mod ") {
            let name = name_after(rest);
            out.insert(join(name));
            if let Some(f) = module_file(file, name) {
                collect(&f, &join(name), out, methods);
            }
            continue;
        }
        for kind in [
            "fn ",
            "const fn ",
            "struct ",
            "enum ",
            "trait ",
            "type ",
            "const ",
            "static ",
        ] {
            if let Some(rest) = t.strip_prefix("pub ").and_then(|r| r.strip_prefix(kind)) {
                out.insert(join(name_after(rest)));
                break;
            }
        }
    }
}

/// The names a `pub use` brings into the module (`a::{B, c::D as E}` gives
/// B and E; `a::*` gives `a::*`).
fn reexports(statement: &str, join: &dyn Fn(&str) -> String, out: &mut BTreeSet<String>) {
    let s: String = statement.split_whitespace().collect::<Vec<_>>().join(" ");
    let s = s.trim_end_matches(';');
    let names = match s.split_once('{') {
        Some((_, group)) => group.trim_end_matches('}').to_string(),
        None => s.rsplit("::").next().unwrap_or(s).to_string(),
    };
    for name in names.split(',').map(str::trim).filter(|n| !n.is_empty()) {
        let last = name.rsplit(" as ").next().unwrap_or(name);
        let last = last.rsplit("::").next().unwrap_or(last);
        if last == "*" {
            out.insert(join(&format!("{}::*", s.trim_end_matches("::*"))));
        } else if last != "self" {
            out.insert(join(last));
        }
    }
}

/// The names under `lib`: items, then the methods of those that are types.
fn names_from(lib: &Path) -> BTreeSet<String> {
    let (mut out, mut methods) = (BTreeSet::new(), Vec::new());
    collect(lib, "", &mut out, &mut methods);
    for (ty, method) in methods {
        if out.contains(&ty) {
            out.insert(method);
        }
    }
    out
}

fn public_names() -> Vec<String> {
    names_from(&src().join("lib.rs")).into_iter().collect()
}

#[test]
fn the_public_names_are_the_listed_ones() {
    let list = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/public-api.txt");
    let now = public_names().join("\n") + "\n";
    if std::env::var_os("ITAGS_BLESS").is_some() {
        std::fs::write(&list, &now).unwrap();
        return;
    }
    let listed = std::fs::read_to_string(&list).unwrap_or_default();
    let (was, is): (BTreeSet<&str>, BTreeSet<&str>) =
        (listed.lines().collect(), now.lines().collect());
    let added: Vec<&&str> = is.difference(&was).collect();
    let removed: Vec<&&str> = was.difference(&is).collect();
    assert!(
        added.is_empty() && removed.is_empty(),
        "the public API changed; if that is meant, run `ITAGS_BLESS=1 cargo test -p itags --test tidy public_api` and commit tests/public-api.txt\nadded: {added:?}\nremoved: {removed:?}"
    );
}

/// The reader on a made-up module: what it lists and what it leaves out.
#[test]
fn the_reader_lists_public_items_only() {
    let dir = std::env::temp_dir().join(format!("itags-public-api-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("a")).unwrap();
    std::fs::write(
        dir.join("lib.rs"),
        "pub mod a;\nmod b;\npub use b::{C, d::E as F};\npub fn top() {}\npub(crate) fn inner() {}\n#[doc(hidden)]\npub fn hidden() {}\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("a/mod.rs"),
        "pub struct S;\nimpl S {\n    pub fn new() -> S { S }\n    fn private() {}\n}\nimpl<T> From<T> for S {\n    pub fn odd() {}\n}\npub enum K { X }\nstruct Hidden;\nimpl Hidden {\n    pub fn unseen() {}\n}\n#[cfg(test)]\nmod tests { pub fn t() {} }\n",
    )
    .unwrap();
    let out = names_from(&dir.join("lib.rs"));
    let got: Vec<&str> = out.iter().map(String::as_str).collect();
    assert_eq!(
        got,
        [
            "C",
            "F",
            "a",
            "a::K",
            "a::S",
            "a::S::new",
            "a::S::odd",
            "top"
        ]
    );
    std::fs::remove_dir_all(dir).unwrap();
}
