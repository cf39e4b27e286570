//! Name tables: each kind of item's names mapped to their indices, with
//! empty, repeated and unknown names reported.

use std::collections::BTreeMap;

use crate::problem::diagnostic::{Diagnostic, JsonPath, closest};

/// Name-to-index table of one kind of item, reporting empty and repeated
/// names as it is built.
pub(super) struct Names<'a> {
    kind: &'static str,
    plural: &'static str,
    pub(super) index: BTreeMap<&'a str, usize>,
}

impl<'a> Names<'a> {
    pub(super) fn build(
        kind: &'static str,
        names: impl IntoIterator<Item = (JsonPath, &'a str)>,
        diags: &mut Vec<Diagnostic>,
    ) -> Names<'a> {
        let mut index = BTreeMap::new();
        for (i, (path, name)) in names.into_iter().enumerate() {
            if name.trim().is_empty() {
                diags.push(
                    Diagnostic::error(path, format!("{kind} name is empty"))
                        .help(format!("give every {kind} a unique, non-empty name")),
                );
            } else if index.contains_key(name) {
                diags.push(
                    Diagnostic::error(path, format!("duplicate {kind} name \"{name}\""))
                        .item(format!("{kind} \"{name}\""))
                        .help(format!("{kind} names must be unique; rename one of them")),
                );
            } else {
                index.insert(name, i);
            }
        }
        let plural = match kind {
            "species" => "species",
            "trait" => "traits",
            "place" => "places",
            "robot" => "robots",
            "task" => "tasks",
            "obstacle" => "obstacles",
            _ => "regions",
        };
        Names {
            kind,
            plural,
            index,
        }
    }

    /// The index of the first item named `name`, if there is one.
    pub(super) fn get(&self, name: &str) -> Option<usize> {
        self.index.get(name).copied()
    }

    /// Resolves a reference, reporting an unknown name with a suggestion.
    pub(super) fn resolve(
        &self,
        name: &str,
        path: &JsonPath,
        item: &str,
        diags: &mut Vec<Diagnostic>,
    ) -> Option<usize> {
        if let Some(i) = self.get(name) {
            return Some(i);
        }
        let mut help = match closest(name, self.index.keys().copied()) {
            Some(c) => format!("did you mean \"{c}\"? "),
            None => String::new(),
        };
        if self.index.is_empty() {
            help.push_str(&format!("no {} is defined", self.kind));
        } else {
            let known: Vec<&str> = self.index.keys().copied().take(12).collect();
            help.push_str(&format!("known {}: {}", self.plural, known.join(", ")));
            if self.index.len() > 12 {
                help.push_str(", ...");
            }
        }
        diags.push(
            Diagnostic::error(path.clone(), format!("unknown {} \"{name}\"", self.kind))
                .item(item)
                .help(help),
        );
        None
    }
}
