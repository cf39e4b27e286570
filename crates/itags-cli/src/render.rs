//! `itags render`: pictures of problems and solutions.

use std::process::ExitCode;

use crate::common::*;

pub fn render_picture(
    problem: &std::path::Path,
    solution: Option<&std::path::Path>,
    output: &std::path::Path,
    scale: f32,
    force: bool,
) -> ExitCode {
    if itags::render::PictureKind::of(output).is_none() {
        return usage(&format!(
            "{}: name the picture .svg or .png",
            output.display()
        ));
    }
    let Some(p) = load(problem) else {
        return ExitCode::from(EXIT_INVALID);
    };
    let solution_path = solution;
    let solution = match solution {
        None => None,
        Some(path) => match itags::files::read_text(path)
            .map_err(|e| format!("cannot read it: {e}"))
            .and_then(|t| {
                serde_json::from_str::<itags::solution::SolutionFile>(&t).map_err(|e| e.to_string())
            }) {
            Ok(s) => Some(s),
            Err(e) => return fail(format!("{}: {e}", path.display())),
        },
    };
    // A picture of a wrong solution (another problem's, paths through
    // buildings) would look like an answer: refuse it unless asked.
    if let (Some(s), Some(path)) = (&solution, solution_path) {
        if let Some(why) = itags::render::misleading(&p, s) {
            if !force {
                return fail(format!(
                    "{}: {why}; run itags verify to see them, or add --force to draw it anyway",
                    path.display()
                ));
            }
            say!(
                "warning: {}: drawing a solution that {}",
                path.display(),
                why.trim_start_matches("the solution ")
            );
        }
    }
    match write_picture(
        &itags::render::svg(&p, solution.as_ref()),
        output,
        scale,
        &mut None,
    ) {
        Ok(()) => ExitCode::from(EXIT_OK),
        Err(e) => fail(e),
    }
}
