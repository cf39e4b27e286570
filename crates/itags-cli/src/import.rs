//! `itags import`: problems written for other tools.

use std::path::Path;
use std::process::ExitCode;

use itags::domain::import::{mrta, Imported};
use itags::problem::{to_pretty_json, Problem};

use crate::common::*;

/// The source formats `itags import` reads.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum ImportFormat {
    /// The multi-robot task allocation benchmark form (Q, R, T_e, T_t,
    /// task_locations, precedence_constraints).
    Mrta,
}

pub fn import(format: ImportFormat, file: &Path, output: Option<&Path>) -> ExitCode {
    let text = match std::fs::read_to_string(file) {
        Ok(t) => t,
        Err(e) => return fail(format!("cannot read {}: {e}", file.display())),
    };
    let name = file
        .file_stem()
        .map_or("imported".into(), |s| s.to_string_lossy().to_string());
    let imported: Imported = match format {
        ImportFormat::Mrta => match mrta::import(&text, &name) {
            Ok(i) => i,
            Err(e) => return fail(format!("{}: {e}", file.display())),
        },
    };
    for w in &imported.warnings {
        say!("{}: warning: {w}", file.display());
    }
    // What is written must load: validation names anything the source
    // holds that a problem cannot (a task no robot can do, say).
    let base = output.and_then(Path::parent);
    if let Err(report) = Problem::from_file(&imported.file, base) {
        say_raw!("{}", report.render(Some(&file.display().to_string())));
        return ExitCode::from(EXIT_INVALID);
    }
    if let Err(e) = write_output(&to_pretty_json(&imported.file), output) {
        return fail(e);
    }
    if let Some(out) = output {
        say!("wrote {}", out.display());
    }
    ExitCode::from(EXIT_OK)
}
