//! The names on the map: one block of text per point that has names (the
//! place there, the robots starting there, the tasks starting there), and
//! the names of robots whose colour repeats beside their paths. Blocks are
//! placed by [`super::labels::place`] so that none covers another.

use std::collections::BTreeMap;
use std::fmt::Write;

use super::Frame;
use super::labels::{Label, place};
use super::palette::{colour, repeats};
use super::shapes::robot_marker;
use super::text::{ASCENT, DESCENT, escape, width};
use crate::geometry::{Point, Rect, lerp, polyline_length};
use crate::problem::Problem;
use crate::solution::SolutionFile;

/// Font size of map names.
const FONT: f64 = 10.0;
/// Height of a line of names.
const LINE: f64 = 12.0;
/// Room for the swatch before each name.
const SWATCH: f64 = 11.0;
/// Most lines in one column of a block; longer blocks get more columns.
const MAX_ROWS: usize = 10;
/// Room between columns.
const COLUMN_GAP: f64 = 8.0;
/// The colour of task names: the task markers' orange, darkened to read.
pub const TASK_INK: &str = "#7a3c00";
/// The colour of place names (which are also set in italics).
pub const PLACE_INK: &str = "#444444";

/// What a line names, which sets its swatch and colour.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Place,
    /// A robot: its species and index.
    Robot(usize, usize),
    Task,
}

/// A name and what it names.
struct Line {
    text: String,
    kind: Kind,
}

/// Names at one point of the picture.
struct Block {
    at: Point,
    lines: Vec<Line>,
    /// Whether robot names have a swatch (their marker in their colour)
    /// before them; the other lines are then indented to match.
    swatches: bool,
}

impl Block {
    /// A block of `lines` at `at`: robots' swatches when there is more than
    /// one line (a lone name beside its marker needs none).
    fn new(at: Point, lines: Vec<Line>) -> Block {
        let swatches = lines.len() > 1 && lines.iter().any(|l| matches!(l.kind, Kind::Robot(..)));
        Block {
            at,
            lines,
            swatches,
        }
    }

    fn columns(&self) -> Vec<&[Line]> {
        let count = self.lines.len().div_ceil(MAX_ROWS).max(1);
        let rows = self.lines.len().div_ceil(count).max(1);
        self.lines.chunks(rows).collect()
    }

    fn swatch_width(&self) -> f64 {
        if self.swatches { SWATCH } else { 0.0 }
    }

    fn column_width(&self, column: &[Line]) -> f64 {
        column
            .iter()
            .map(|l| self.swatch_width() + width(&l.text, FONT))
            .fold(0.0, f64::max)
    }

    fn size(&self) -> (f64, f64) {
        let columns = self.columns();
        let w: f64 = columns.iter().map(|c| self.column_width(c)).sum::<f64>()
            + COLUMN_GAP * (columns.len() as f64 - 1.0);
        let rows = columns.first().map_or(0, |c| c.len());
        (w, LINE * rows as f64)
    }
}

/// The boxes of the markers drawn on the map, for labels to avoid.
pub fn marker_boxes(problem: &Problem, frame: &Frame) -> Vec<Rect> {
    let around = |p: Point, r: f64| {
        let q = frame.at(p);
        Rect {
            min: Point::new(q.x - r, q.y - r),
            max: Point::new(q.x + r, q.y + r),
        }
    };
    let robots = problem
        .robots()
        .iter()
        .map(|r| around(problem.point(r.at.point), 5.0));
    let tasks = problem
        .tasks()
        .iter()
        .map(|t| around(problem.point(t.from.point), 4.0));
    let places = shown_places(problem).map(|pl| around(problem.point(pl.point), 2.5));
    robots.chain(tasks).chain(places).collect()
}

/// The places drawn: all of the problem's own, a map's only when there are
/// few of them.
pub fn shown_places(problem: &Problem) -> impl Iterator<Item = &crate::problem::Place> {
    let few = problem.places().len() < 40;
    problem
        .places()
        .iter()
        .filter(move |pl| !pl.from_map || few)
}

/// The blocks: per point, its place, robots and tasks (one block, or when
/// that would need more than a column, one for the place and robots and
/// one for the tasks), the largest first, so they get the room nearest
/// their points; then a block per robot whose colour repeats, at the
/// middle of its longest leg.
fn blocks(problem: &Problem, solution: Option<&SolutionFile>, frame: &Frame) -> Vec<Block> {
    let mut order: Vec<(i64, i64)> = Vec::new();
    let mut at: BTreeMap<(i64, i64), (Point, Vec<Line>)> = BTreeMap::new();
    let mut add = |p: Point, text: &str, kind: Kind| {
        let q = frame.at(p);
        // Points closer than a tenth of a unit are one point in the picture.
        let key = ((q.x * 10.0).round() as i64, (q.y * 10.0).round() as i64);
        let (_, lines) = at.entry(key).or_insert_with(|| {
            order.push(key);
            (q, Vec::new())
        });
        lines.push(Line {
            text: text.to_string(),
            kind,
        });
    };
    for pl in shown_places(problem) {
        add(problem.point(pl.point), &pl.name, Kind::Place);
    }
    for (i, r) in problem.robots().iter().enumerate() {
        add(
            problem.point(r.at.point),
            &r.name,
            Kind::Robot(r.species.index(), i),
        );
    }
    for t in problem.tasks() {
        add(problem.point(t.from.point), &t.name, Kind::Task);
    }
    let mut out: Vec<Block> = Vec::new();
    for (q, lines) in order.iter().filter_map(|k| at.remove(k)) {
        let has_robots = lines.iter().any(|l| matches!(l.kind, Kind::Robot(..)));
        if lines.len() <= MAX_ROWS || !has_robots {
            out.push(Block::new(q, lines));
        } else {
            let (tasks, rest): (Vec<Line>, Vec<Line>) =
                lines.into_iter().partition(|l| l.kind == Kind::Task);
            out.push(Block::new(q, rest));
            if !tasks.is_empty() {
                out.push(Block::new(q, tasks));
            }
        }
    }
    out.sort_by_key(|b| std::cmp::Reverse(b.lines.len()));
    for plan in solution
        .and_then(|s| s.robots.as_ref())
        .into_iter()
        .flatten()
    {
        let Some(id) = problem.robot_by_name(&plan.name) else {
            continue;
        };
        let longest = plan
            .legs
            .iter()
            .map(|l| &l.path)
            .max_by(|a, b| polyline_length(a).total_cmp(&polyline_length(b)));
        if let (true, Some(path)) = (repeats(id.index()), longest) {
            let species = problem.robots()[id.index()].species.index();
            let line = Line {
                text: plan.name.clone(),
                kind: Kind::Robot(species, id.index()),
            };
            out.push(Block {
                at: frame.at(halfway(path)),
                lines: vec![line],
                swatches: true,
            });
        }
    }
    out
}

/// The point halfway along `path`.
fn halfway(path: &[Point]) -> Point {
    let mut left = polyline_length(path) / 2.0;
    for w in path.windows(2) {
        let d = w[0].distance(w[1]);
        if d >= left && d > 0.0 {
            return lerp(w[0], w[1], left / d);
        }
        left -= d;
    }
    path.first().copied().unwrap_or(Point::new(0.0, 0.0))
}

/// Draws the names of `problem` (and of `solution`'s robots whose colour
/// repeats) inside `area`, avoiding `markers`.
pub fn names(
    out: &mut String,
    problem: &Problem,
    solution: Option<&SolutionFile>,
    frame: &Frame,
    area: Rect,
) {
    let blocks = blocks(problem, solution, frame);
    let labels: Vec<Label> = blocks
        .iter()
        .map(|b| {
            let (width, height) = b.size();
            Label {
                at: b.at,
                width,
                height,
            }
        })
        .collect();
    let placed = place(&labels, &marker_boxes(problem, frame), area);
    for (b, p) in blocks.iter().zip(&placed) {
        if p.leader {
            let end = p.nearest(b.at);
            let _ = writeln!(
                out,
                r##"<line class="leader" x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="#666" stroke-width="0.6"/>"##,
                b.at.x, b.at.y, end.x, end.y
            );
        }
    }
    for (b, p) in blocks.iter().zip(&placed) {
        draw_block(out, b, p.frame.min);
    }
}

/// The lines of `b`, column by column, from the top left corner `at`.
fn draw_block(out: &mut String, b: &Block, at: Point) {
    let mut x = at.x;
    for column in b.columns() {
        for (row, line) in column.iter().enumerate() {
            let top = at.y + LINE * row as f64;
            let (cx, cy) = (x + 4.5, top + LINE / 2.0);
            let (mut swatch, fill, style) = match line.kind {
                Kind::Robot(species, i) => {
                    (robot_marker(species, cx, cy, 3.5, colour(i)), "#111111", "")
                }
                Kind::Task => (String::new(), TASK_INK, ""),
                Kind::Place => (String::new(), PLACE_INK, r#" font-style="italic""#),
            };
            if !b.swatches {
                swatch.clear();
            }
            let _ = writeln!(
                out,
                r#"{swatch}<text class="label" x="{:.2}" y="{:.2}" fill="{fill}"{style}>{}</text>"#,
                x + b.swatch_width(),
                top + (LINE - (ASCENT + DESCENT) * FONT) / 2.0 + ASCENT * FONT,
                escape(&line.text)
            );
        }
        x += b.column_width(column) + COLUMN_GAP;
    }
}
