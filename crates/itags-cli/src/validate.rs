//! `itags validate`.

use std::path::PathBuf;
use std::process::ExitCode;

use itags::problem::{Problem, render};

use crate::common::*;

pub fn validate(files: &[PathBuf], quiet: bool) -> ExitCode {
    let mut all_valid = true;
    for path in files {
        let name = path.display().to_string();
        // Each file's lines at once, every write checked.
        let text = match Problem::load(path) {
            Ok((problem, warnings)) => {
                let mut text = format!("{name}: ok: {}\n", problem.summary());
                if !quiet {
                    text.push_str(&render(&warnings, Some(&name)));
                }
                text
            }
            Err(report) => {
                all_valid = false;
                let errors: Vec<_> = report.errors().cloned().collect();
                let warnings: Vec<_> = report.warnings().cloned().collect();
                let mut text = render(&errors, Some(&name));
                if !quiet {
                    text.push_str(&render(&warnings, Some(&name)));
                }
                text.push_str(&format!(
                    "{name}: invalid: {} error{}, {} warning{}\n",
                    errors.len(),
                    if errors.len() == 1 { "" } else { "s" },
                    warnings.len(),
                    if warnings.len() == 1 { "" } else { "s" },
                ));
                text
            }
        };
        if let Err(e) = print(&text) {
            return e.exit();
        }
    }
    ExitCode::from(if all_valid { EXIT_OK } else { EXIT_INVALID })
}
