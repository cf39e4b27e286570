//! Problems written for other tools, read into `itags-problem/1` documents:
//! [`mrta`], the published multi-robot task allocation benchmark form, and
//! [`grstapse`], the ITAGS problem inputs of the authors' grstapse.
//!
//! An importer never drops what it cannot express: it fails with an
//! [`ImportError`] that names the offending entry, and says in
//! [`Imported::warnings`] where the result differs from the source.

pub mod grstapse;
pub mod mrta;
mod read;

use crate::problem::file::ProblemFile;

/// An imported problem and what differs from its source.
#[derive(Clone, Debug, PartialEq)]
pub struct Imported {
    /// The problem (validate it with
    /// [`Problem::from_file`](crate::problem::Problem::from_file)).
    pub file: ProblemFile,
    /// Where the problem does not say exactly what the source did, in
    /// words.
    pub warnings: Vec<String>,
}

/// Why a source cannot be imported: the entry at fault, e.g. `R[3][1]`, and
/// what is wrong with it.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{entry}: {message}")]
pub struct ImportError {
    /// Where in the source, e.g. `T_e[4]` (`(document)` for the whole).
    pub entry: String,
    /// What is wrong, and how to fix it when that is not plain.
    pub message: String,
}

impl ImportError {
    pub(crate) fn new(entry: impl Into<String>, message: impl Into<String>) -> ImportError {
        ImportError {
            entry: entry.into(),
            message: message.into(),
        }
    }
}
