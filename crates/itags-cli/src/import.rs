//! `itags import`: problems written for other tools.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use itags::domain::import::{Imported, grstapse, mrta};
use itags::problem::{Problem, to_pretty_json};

use crate::common::*;

/// The source formats `itags import` reads.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum ImportFormat {
    /// The multi-robot task allocation benchmark form (Q, R, T_e, T_t,
    /// task_locations, precedence_constraints).
    Mrta,
    /// grstapse's ITAGS problem inputs (motion_planners with PGM maps,
    /// species, robots, tasks, precedence_constraints).
    Grstapse,
}

/// The options only `grstapse` reads.
pub struct GrstapseArgs {
    /// `--traits`.
    pub traits: Option<Vec<String>>,
    /// `--root`.
    pub root: Option<PathBuf>,
}

pub fn import(
    format: ImportFormat,
    file: &Path,
    output: Option<&Path>,
    args: &GrstapseArgs,
) -> ExitCode {
    if matches!(format, ImportFormat::Mrta) && (args.traits.is_some() || args.root.is_some()) {
        return usage("--traits and --root are read only by `itags import grstapse`");
    }
    let text = match itags::files::read_text(file) {
        Ok(t) => t,
        Err(e) => return fail(format!("cannot read {}: {e}", file.display())),
    };
    let name = file
        .file_stem()
        .map_or("imported".into(), |s| s.to_string_lossy().to_string());
    // The folder the problem is written to (map paths are relative to it).
    let out_dir = output.map(folder);
    let result = match format {
        ImportFormat::Mrta => mrta::import(&text, &name),
        ImportFormat::Grstapse => {
            let options = grstapse::Options {
                traits: args.traits.clone(),
                folder: folder(file),
                root: args.root.clone(),
                out_dir: out_dir.clone(),
            };
            grstapse::import(&text, &name, &options)
        }
    };
    let imported: Imported = match result {
        Ok(i) => i,
        Err(e) => return fail(format!("{}: {e}", file.display())),
    };
    for w in &imported.warnings {
        say!("{}: warning: {w}", file.display());
    }
    // What is written must load: validation names anything the source
    // holds that a problem cannot (a task no robot can do, say).
    if let Err(report) = Problem::from_file(&imported.file, out_dir.as_deref()) {
        say_raw!("{}", report.render(Some(&file.display().to_string())));
        return ExitCode::from(EXIT_INVALID);
    }
    if let Err(e) = write_output(&to_pretty_json(&imported.file), output) {
        return e.exit();
    }
    if let Some(out) = output.filter(|o| !is_stdout(o)) {
        say!("wrote {}", out.display());
    }
    ExitCode::from(EXIT_OK)
}

/// The folder `file` is in (`.` for a bare file name).
fn folder(file: &Path) -> PathBuf {
    match file.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}
