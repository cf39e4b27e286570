//! The problem model and its file: validation messages, round trips, number ranges, importers.

mod import;
mod import_grstapse;
mod ranges;
mod roundtrip;
mod validation;
