//! The legend under the map: the marker shape of each species, task sites,
//! places and, with a solution, the two kinds of path; task and place
//! entries are set in the style of those names on the map. Entries flow
//! in rows across the picture's width.

use std::fmt::Write;

use super::names::{PLACE_INK, TASK_INK, shown_places};
use super::shapes::{robot_marker, task_marker};
use super::text::{escape, width};
use crate::problem::Problem;

/// Font size of legend text.
const FONT: f64 = 10.0;
/// Height of a row of entries.
const ROW: f64 = 16.0;
/// Width of a swatch, and the room after it.
const SWATCH: f64 = 16.0;
/// Room after an entry.
const SPACING: f64 = 14.0;

/// What an entry's swatch shows.
enum Swatch {
    /// A heading: no swatch, bold text.
    Heading,
    Species(usize),
    Task,
    TaskMoves,
    Place,
    Travel,
    Working,
}

/// The legend's entries, in order.
fn entries(problem: &Problem, with_paths: bool) -> Vec<(Swatch, String)> {
    let mut out = vec![(
        Swatch::Heading,
        "robots (a colour each; a shape per species):".to_string(),
    )];
    for (i, s) in problem.species().iter().enumerate() {
        out.push((Swatch::Species(i), s.name.clone()));
    }
    out.push((Swatch::Heading, "map:".to_string()));
    out.push((Swatch::Task, "task site".to_string()));
    if problem.tasks().iter().any(|t| t.from.point != t.to.point) {
        out.push((Swatch::TaskMoves, "where a task ends".to_string()));
    }
    if shown_places(problem).next().is_some() {
        out.push((Swatch::Place, "place".to_string()));
    }
    if with_paths {
        out.push((Swatch::Travel, "travel path".to_string()));
        out.push((Swatch::Working, "path while doing a task".to_string()));
    }
    out
}

/// The legend drawn from `top` between `left` and `right`, and its height.
pub fn legend(
    problem: &Problem,
    with_paths: bool,
    left: f64,
    right: f64,
    top: f64,
) -> (String, f64) {
    let mut out = String::new();
    let (mut x, mut y) = (left, top);
    for (swatch, text) in entries(problem, with_paths) {
        let heading = matches!(swatch, Swatch::Heading);
        let w = if heading { 0.0 } else { SWATCH } + width(&text, FONT) + SPACING;
        // A heading starts a row, unless it is the first.
        if x > left && (x + w > right || heading) {
            (x, y) = (left, y + ROW);
        }
        let (cx, cy) = (x + 5.0, y + ROW / 2.0);
        let drawing = match swatch {
            Swatch::Heading => String::new(),
            Swatch::Species(s) => robot_marker(s, cx, cy, 4.0, "#bbbbbb"),
            Swatch::Task => task_marker(cx, cy, 7.0),
            Swatch::TaskMoves => line(x, cy, "#b06000", "0.8", r#" stroke-dasharray="2 2""#),
            Swatch::Place => format!(r##"<circle cx="{cx:.2}" cy="{cy:.2}" r="2" fill="#222"/>"##),
            Swatch::Travel => line(x, cy, "#444", "1.5", ""),
            Swatch::Working => line(x, cy, "#444", "2.5", r#" stroke-dasharray="4 2""#),
        };
        // Task and place entries are set as their names are on the map.
        let style = match swatch {
            Swatch::Heading => r#" font-weight="bold""#.to_string(),
            Swatch::Task => format!(r#" fill="{TASK_INK}""#),
            Swatch::Place => format!(r#" fill="{PLACE_INK}" font-style="italic""#),
            _ => String::new(),
        };
        let _ = writeln!(
            out,
            r#"{drawing}<text class="legend" x="{:.2}" y="{:.2}"{style}>{}</text>"#,
            x + if heading { 0.0 } else { SWATCH },
            cy + 3.5,
            escape(&text)
        );
        x += w;
    }
    (out, y + ROW - top)
}

/// A short sample of a line, from `x` at height `y`.
fn line(x: f64, y: f64, stroke: &str, width: &str, extra: &str) -> String {
    format!(
        r#"<line x1="{x:.2}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="{stroke}" stroke-width="{width}"{extra}/>"#,
        x + 12.0
    )
}
