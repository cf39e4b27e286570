//! `itags validate`.

use std::path::PathBuf;
use std::process::ExitCode;

use itags::problem::{render, Problem};

use crate::common::*;

pub fn validate(files: &[PathBuf], quiet: bool) -> ExitCode {
    let mut all_valid = true;
    for path in files {
        let name = path.display().to_string();
        match Problem::load(path) {
            Ok((problem, warnings)) => {
                out!("{name}: ok: {}", problem.summary());
                if !quiet {
                    out_raw!("{}", render(&warnings, Some(&name)));
                }
            }
            Err(report) => {
                all_valid = false;
                let errors: Vec<_> = report.errors().cloned().collect();
                let warnings: Vec<_> = report.warnings().cloned().collect();
                out_raw!("{}", render(&errors, Some(&name)));
                if !quiet {
                    out_raw!("{}", render(&warnings, Some(&name)));
                }
                out!(
                    "{name}: invalid: {} error{}, {} warning{}",
                    errors.len(),
                    if errors.len() == 1 { "" } else { "s" },
                    warnings.len(),
                    if warnings.len() == 1 { "" } else { "s" },
                );
            }
        }
    }
    ExitCode::from(if all_valid { EXIT_OK } else { EXIT_INVALID })
}
