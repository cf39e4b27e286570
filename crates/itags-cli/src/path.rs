//! `itags path`: one motion query.

use std::process::ExitCode;

use itags::geometry::Point;
use itags::motion::path_document;
use itags::problem::PlannerKind;
use itags::problem::to_pretty_json;

use crate::common::*;

pub fn path(
    file: &std::path::Path,
    species: &str,
    from: &str,
    to: &str,
    planner: Option<PlannerKind>,
    seed: Option<u64>,
) -> ExitCode {
    let Some(problem) = load(file) else {
        return ExitCode::from(EXIT_INVALID);
    };
    let sid = match problem.species_named(species) {
        Ok(s) => s,
        Err(e) => return usage(&e.to_string()),
    };
    let point = |text: &str| -> Result<Point, String> {
        if let Some(p) = problem.place_point(text) {
            return Ok(p);
        }
        let parsed: Option<Vec<f64>> = text.split(',').map(|v| v.trim().parse().ok()).collect();
        match parsed.as_deref() {
            Some(&[x, y]) if x.is_finite() && y.is_finite() => Ok(Point::new(x, y)),
            _ => Err(format!(
                "\"{text}\" is neither X,Y nor a place of the problem"
            )),
        }
    };
    let (a, b) = match (point(from), point(to)) {
        (Ok(a), Ok(b)) => (a, b),
        (Err(e), _) | (_, Err(e)) => return usage(&e),
    };
    let choice = problem.solver_options().motion(planner, seed);
    let (found, out) = path_document(&problem, sid, (a, b), choice);
    let code = if found { EXIT_OK } else { EXIT_INVALID };
    match print(&to_pretty_json(&out)) {
        Ok(()) => ExitCode::from(code),
        Err(e) => e.exit(),
    }
}
