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
    let mut text = String::new();
    for v in &violations {
        text.push_str(&format!("{name}: {v}\n"));
    }
    let code = if violations.is_empty() {
        text.push_str(&format!(
            "{name}: valid: makespan {}\n",
            file.makespan.unwrap_or(0.0)
        ));
        EXIT_OK
    } else {
        text.push_str(&format!(
            "{name}: invalid: {} violation{}\n",
            violations.len(),
            if violations.len() == 1 { "" } else { "s" }
        ));
        EXIT_INVALID
    };
    match print(&text) {
        Ok(()) => ExitCode::from(code),
        Err(e) => e.exit(),
    }
}
