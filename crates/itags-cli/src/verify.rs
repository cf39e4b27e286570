//! `itags verify`: the independent check of a solution.

use std::process::ExitCode;

use crate::common::*;

pub fn verify(problem: &std::path::Path, solution: &std::path::Path) -> ExitCode {
    let Some(p) = load(problem) else {
        return ExitCode::from(EXIT_INVALID);
    };
    let name = solution.display().to_string();
    let text = match itags::files::read_text(solution) {
        Ok(t) => t,
        Err(e) => {
            say!("error: cannot read {name}: {e}");
            return ExitCode::from(EXIT_INVALID);
        }
    };
    let file: itags::solution::SolutionFile = match serde_json::from_str(&text) {
        Ok(f) => f,
        Err(e) => {
            say!("{name}: error: not an itags-solution/1 file: {e}");
            return ExitCode::from(EXIT_INVALID);
        }
    };
    let violations = itags::solution::verify(&p, &file);
    for v in &violations {
        out!("{name}: {v}");
    }
    if violations.is_empty() {
        out!("{name}: valid: makespan {}", file.makespan.unwrap_or(0.0));
        ExitCode::from(EXIT_OK)
    } else {
        out!(
            "{name}: invalid: {} violation{}",
            violations.len(),
            if violations.len() == 1 { "" } else { "s" }
        );
        ExitCode::from(EXIT_INVALID)
    }
}
