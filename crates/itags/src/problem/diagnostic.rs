//! Errors and warnings about a problem file, each naming the item at fault.

use crate::names::edit_distance;
use std::fmt;

/// One step of a path into a JSON document.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Segment {
    /// An object member, found by key (the first one with that key).
    Key(String),
    /// The `n`-th member of an object (its key kept for display); used where
    /// keys may repeat, such as trait maps and places.
    Member(usize, String),
    /// An array element.
    Index(usize),
}

/// Where in the document an item lives, e.g. `tasks[2].requires.water`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct JsonPath(pub Vec<Segment>);

impl JsonPath {
    /// The path of the whole document (displayed as `(document)`), where
    /// every path starts.
    pub fn root() -> JsonPath {
        JsonPath(Vec::new())
    }

    /// Whether this is the whole document.
    pub fn is_root(&self) -> bool {
        self.0.is_empty()
    }

    /// This path extended into the object member `key`, e.g. `.tasks`.
    pub fn key(&self, key: &str) -> JsonPath {
        self.with(Segment::Key(key.to_string()))
    }

    /// This path extended into array element `i` (from 0), e.g. `[2]`.
    pub fn index(&self, i: usize) -> JsonPath {
        self.with(Segment::Index(i))
    }

    /// This path extended into the `i`-th member (from 0) of an object, whose
    /// key is `key`: for objects that may repeat a key (trait maps,
    /// `places`), so that the right one is located.
    pub fn member(&self, i: usize, key: &str) -> JsonPath {
        self.with(Segment::Member(i, key.to_string()))
    }

    fn with(&self, s: Segment) -> JsonPath {
        let mut v = self.0.clone();
        v.push(s);
        JsonPath(v)
    }
}

impl fmt::Display for JsonPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            return f.write_str("(document)");
        }
        for (i, s) in self.0.iter().enumerate() {
            match s {
                Segment::Key(k) | Segment::Member(_, k) => {
                    if i > 0 {
                        f.write_str(".")?;
                    }
                    f.write_str(k)?;
                }
                Segment::Index(n) => write!(f, "[{n}]")?,
            }
        }
        Ok(())
    }
}

/// How bad a [`Diagnostic`] is. Ordered: `Warning < Error`, so that sorting
/// in reverse puts errors first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Severity {
    /// Suspicious but readable (an unknown key, a trait no task requires):
    /// the problem still loads.
    Warning,
    /// The problem cannot be used as written; loading fails.
    Error,
}

/// A line and column in the source text, both counted from 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Location {
    /// Line number, from 1.
    pub line: usize,
    /// Column number, from 1.
    pub column: usize,
}

/// One finding about a problem file.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    /// Whether the finding stops the problem from loading.
    pub severity: Severity,
    /// Where the offending value is.
    pub path: JsonPath,
    /// The item at fault in words, e.g. `task "fire-1"`, when there is one.
    pub item: Option<String>,
    /// What is wrong, in a sentence without the path or item (those are
    /// printed before it), e.g. `duration is -1; it must not be negative`.
    pub message: String,
    /// How to fix it.
    pub help: Option<String>,
    /// Line and column of `path` in the source, when the source is known.
    pub location: Option<Location>,
}

impl Diagnostic {
    /// An error at `path`, with no item, help or location yet (add them with
    /// [`Diagnostic::item`] and [`Diagnostic::help`]; the parser fills in the
    /// location).
    pub fn error(path: JsonPath, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Error,
            path,
            item: None,
            message: message.into(),
            help: None,
            location: None,
        }
    }

    /// A warning at `path`; otherwise as [`Diagnostic::error`].
    pub fn warning(path: JsonPath, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Warning,
            ..Diagnostic::error(path, message)
        }
    }

    /// The same diagnostic naming the item at fault, e.g. `task "fire-1"`.
    pub fn item(mut self, item: impl Into<String>) -> Diagnostic {
        self.item = Some(item.into());
        self
    }

    /// The same diagnostic with a hint on how to fix it.
    pub fn help(mut self, help: impl Into<String>) -> Diagnostic {
        self.help = Some(help.into());
        self
    }

    /// Whether its severity is [`Severity::Error`].
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

impl fmt::Display for Diagnostic {
    /// `LINE:COL: error: PATH (ITEM): MESSAGE` and, on the next line, the
    /// help; the path of the whole document is left out.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(loc) = self.location {
            write!(f, "{}:{}: ", loc.line, loc.column)?;
        }
        let level = match self.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        write!(f, "{level}: ")?;
        // The whole document needs no name.
        match (self.path.0.is_empty(), &self.item) {
            (false, Some(item)) => write!(f, "{} ({item}): ", self.path)?,
            (false, None) => write!(f, "{}: ", self.path)?,
            (true, Some(item)) => write!(f, "{item}: ")?,
            (true, None) => {}
        }
        f.write_str(&self.message)?;
        if let Some(help) = &self.help {
            write!(f, "\n    help: {help}")?;
        }
        Ok(())
    }
}

/// Why a problem could not be read: every error found, and the warnings.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{}", render(.diagnostics, None))]
pub struct Report {
    /// Every finding. From text ([`Problem::parse`](super::Problem::parse),
    /// [`Problem::load`](super::Problem::load)): errors before warnings, each
    /// in document order (by line and column); from a document built in code,
    /// in the order of the checks.
    pub diagnostics: Vec<Diagnostic>,
}

impl Report {
    /// The diagnostics of severity [`Severity::Error`], in order.
    pub fn errors(&self) -> impl Iterator<Item = &Diagnostic> {
        self.diagnostics.iter().filter(|d| d.is_error())
    }

    /// The diagnostics of severity [`Severity::Warning`], in order.
    pub fn warnings(&self) -> impl Iterator<Item = &Diagnostic> {
        self.diagnostics.iter().filter(|d| !d.is_error())
    }

    /// Every diagnostic, one per line (help on the next), each prefixed with
    /// `file:` when a file name is given.
    pub fn render(&self, file: Option<&str>) -> String {
        render(&self.diagnostics, file)
    }
}

/// Renders diagnostics one per entry, prefixed with `file:` when given.
pub fn render(diagnostics: &[Diagnostic], file: Option<&str>) -> String {
    let mut out = String::new();
    for d in diagnostics {
        if let Some(file) = file {
            out.push_str(file);
            // `file:LINE:COL: error: ...`, or `file: error: ...`.
            out.push_str(if d.location.is_some() { ":" } else { ": " });
        }
        out.push_str(&d.to_string());
        out.push('\n');
    }
    out
}

/// The candidate closest to `name` by edit distance, when it is close enough
/// to be a likely typo.
pub fn closest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (name.chars().count() / 3).max(1);
    candidates
        .into_iter()
        .map(|c| (edit_distance(name, c), c))
        .filter(|&(d, _)| d <= limit)
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_and_suggestions() {
        let p = JsonPath::root()
            .key("tasks")
            .index(2)
            .key("requires")
            .member(1, "wter");
        assert_eq!(p.to_string(), "tasks[2].requires.wter");
        assert_eq!(edit_distance("wter", "water"), 1);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("depto", "depot"), 1);
        assert_eq!(closest("wter", ["payload", "water"]), Some("water"));
        assert_eq!(closest("xyz", ["payload", "water"]), None);
    }
}
