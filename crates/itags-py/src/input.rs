//! Python values in: documents given as dicts, JSON text or paths; the
//! errors they raise.

use std::path::{Path, PathBuf};

use pyo3::exceptions::{PyOSError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};

use itags::problem::{Diagnostic, Problem, Severity};

use crate::{ProblemWarning, ValidationError};

/// A document as the caller gave it.
pub enum Source {
    /// A file to read; relative paths in it resolve against its folder.
    File(PathBuf),
    /// JSON text; relative paths in it resolve against the working
    /// directory.
    Text(String),
    /// Python data, as JSON text: line and column in it mean nothing to
    /// the caller, so messages give the JSON path alone.
    Data(String),
}

impl Source {
    /// What to call the document in messages: the file, or nothing.
    pub fn name(&self) -> Option<String> {
        match self {
            Source::File(p) => Some(p.display().to_string()),
            Source::Text(_) | Source::Data(_) => None,
        }
    }

    /// The text: the file read (an `OSError` naming it when it cannot be),
    /// or the text given.
    pub fn text(&self) -> PyResult<String> {
        match self {
            Source::File(path) => read(path),
            Source::Text(t) | Source::Data(t) => Ok(t.clone()),
        }
    }

    /// The folder relative paths in the document resolve against.
    pub fn base(&self) -> Option<&Path> {
        match self {
            Source::File(p) => Some(p.parent().unwrap_or(Path::new("."))),
            Source::Text(_) | Source::Data(_) => None,
        }
    }
}

/// Reads a file; an `OSError` of the right kind (`FileNotFoundError`, ...)
/// with the CLI's words when it cannot be read.
pub fn read(path: &Path) -> PyResult<String> {
    itags::files::read_text(path).map_err(|e| {
        let message = format!("cannot read {}: {e}", path.display());
        match e.raw_os_error() {
            // OSError(errno, text, filename) picks the subclass by errno.
            Some(errno) => PyOSError::new_err((errno, message, path.display().to_string())),
            None => PyOSError::new_err(message),
        }
    })
}

/// `what` (a dict, a JSON string, or a path as `str` or `os.PathLike`) as a
/// source; `noun` names the argument in a `TypeError`.
pub fn source(what: &Bound<'_, PyAny>, noun: &str) -> PyResult<Source> {
    let py = what.py();
    if what.is_instance_of::<PyDict>() || what.is_instance_of::<PyList>() {
        return json_text(what).map(Source::Data);
    }
    if what.is_instance_of::<PyString>() {
        let s: String = what.extract()?;
        return Ok(if s.trim_start().starts_with(['{', '[']) {
            Source::Text(s)
        } else {
            Source::File(PathBuf::from(s))
        });
    }
    let fspath = py.import("os")?.getattr("fspath")?;
    match fspath.call1((what,)) {
        Ok(p) => Ok(Source::File(p.extract::<PathBuf>()?)),
        Err(_) => Err(PyTypeError::new_err(format!(
            "{noun} must be a dict, a JSON string or a path, not {}",
            what.get_type().name()?
        ))),
    }
}

/// `value` as JSON text, by Python's own `json.dumps` (NaN and infinities
/// refused: JSON has none).
pub fn json_text(value: &Bound<'_, PyAny>) -> PyResult<String> {
    let json = value.py().import("json")?;
    let kwargs = PyDict::new(value.py());
    kwargs.set_item("allow_nan", false)?;
    json.getattr("dumps")?
        .call((value,), Some(&kwargs))?
        .extract()
}

/// JSON text as Python data, by `json.loads` (every number exactly as
/// written: Rust prints the shortest text that reads back as the same
/// float, and so does Python).
pub fn from_json<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.getattr("loads")?.call1((text,))
}

/// A problem from a source, validated; its warnings are returned with it.
/// A problem validation rejects raises `ValidationError`.
pub fn problem(py: Python<'_>, source: &Source) -> PyResult<(Problem, Vec<Diagnostic>)> {
    let text = source.text()?;
    let base = source.base().map(Path::to_path_buf);
    let loaded = crate::run::detached(py, || {}, || Problem::parse(&text, base.as_deref()))?;
    let (problem, mut warnings) = loaded.map_err(|mut report| {
        unlocated(source, &mut report.diagnostics);
        let message = report.render(source.name().as_deref());
        let err = ValidationError::new_err(message.trim_end().to_string());
        // Errors first, then warnings, as `itags validate` prints them.
        let ordered: Vec<Diagnostic> = report.errors().chain(report.warnings()).cloned().collect();
        match diagnostics(py, &ordered) {
            Ok(list) => match err.value(py).setattr("diagnostics", list) {
                Ok(()) => err,
                Err(e) => e,
            },
            Err(e) => e,
        }
    })?;
    unlocated(source, &mut warnings);
    Ok((problem, warnings))
}

/// Line and column in JSON text made from Python data mean nothing to the
/// caller: the JSON path alone says where.
fn unlocated(source: &Source, diagnostics: &mut [Diagnostic]) {
    if let Source::Data(_) = source {
        for d in diagnostics {
            d.location = None;
        }
    }
}

/// A problem from a source, as [`problem`] loads it, its warnings
/// (suspicious keys, unused traits) given to Python's `warnings.warn` with
/// the words the command line prints.
pub fn problem_warned(py: Python<'_>, source: &Source) -> PyResult<Problem> {
    let (problem, warnings) = problem(py, source)?;
    let warn = py.import("warnings")?.getattr("warn")?;
    for w in &warnings {
        let text = itags::problem::render(std::slice::from_ref(w), source.name().as_deref());
        let category = py.get_type::<ProblemWarning>();
        warn.call1((text.trim_end(), category))?;
    }
    Ok(problem)
}

/// Diagnostics as a list of dicts: `severity` ("error" or "warning"),
/// `message`, `path` (the JSON path of the value at fault, "" for the whole
/// document), `item` (the task, robot, ... named), `hint` (how to fix it),
/// `line` and `column` (from 1, when known) and `text`, the whole line as
/// the command line prints it.
pub fn diagnostics<'py>(py: Python<'py>, list: &[Diagnostic]) -> PyResult<Bound<'py, PyList>> {
    let out = PyList::empty(py);
    for d in list {
        let entry = PyDict::new(py);
        let severity = match d.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        entry.set_item("severity", severity)?;
        entry.set_item("message", &d.message)?;
        let path = if d.path.is_root() {
            String::new()
        } else {
            d.path.to_string()
        };
        entry.set_item("path", path)?;
        entry.set_item("item", &d.item)?;
        entry.set_item("hint", &d.help)?;
        entry.set_item("line", d.location.as_ref().map(|l| l.line))?;
        entry.set_item("column", d.location.as_ref().map(|l| l.column))?;
        entry.set_item("text", d.to_string())?;
        out.append(entry)?;
    }
    Ok(out)
}

/// A name parsed by `FromStr` (an algorithm, a planner, a domain), or a
/// `ValueError` with the library's words (which list the known names).
pub fn named<T>(text: Option<&str>, what: &str) -> PyResult<Option<T>>
where
    T: std::str::FromStr,
    T::Err: std::fmt::Display,
{
    text.map(|t| {
        t.parse()
            .map_err(|e| PyValueError::new_err(format!("{what}: {e}")))
    })
    .transpose()
}

/// A whole number of at least `min`, or a `ValueError` naming `what`.
pub fn whole(value: Option<&Bound<'_, PyAny>>, what: &str, min: u64) -> PyResult<Option<u64>> {
    let Some(value) = value else {
        return Ok(None);
    };
    match value.extract::<u64>() {
        Ok(n) if n >= min => Ok(Some(n)),
        _ => Err(PyValueError::new_err(format!(
            "{what}: {} is not a whole number of at least {min}",
            value.repr()?
        ))),
    }
}
