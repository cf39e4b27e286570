//! Pictures of problems and solutions as SVG: the map (bounds, regions and
//! obstacles per space), robot starts (a colour per robot, a shape per
//! species), task sites, places, and the names of all of them placed so
//! that none covers another; a legend; and, with a solution, each robot's
//! paths in its colour and a Gantt chart (a row per robot: travel and task
//! bars with the tasks' names, the makespan line).
//!
//! ```
//! let (p, _) = itags::problem::Problem::load(std::path::Path::new("../../examples/small.json")).unwrap();
//! let svg = itags::render::svg(&p, None);
//! assert!(svg.starts_with("<svg") && svg.contains("<title>town-hall (blocks ground)</title>"));
//! // Robots, tasks and places are named in text.
//! assert!(svg.contains(">ft-1</text>") && svg.contains(">fire-north</text>") && svg.contains(">depot</text>"));
//! ```

use std::fmt::Write;

pub(crate) mod chart;
mod gantt;
pub mod labels;
mod legend;
mod names;
mod palette;
#[cfg(feature = "png")]
mod png;
mod shapes;
mod text;
mod ticks;
pub use palette::PALETTE;
#[cfg(feature = "png")]
pub use png::{MAX_PIXELS, Png, PngError, Rasteriser, png};

use crate::geometry::{Point, Rect};
use crate::problem::Problem;
use crate::solution::SolutionFile;
use crate::world::{Map, PolygonMap};
use palette::colour;
use text::escape;

const MAP_WIDTH: f64 = 800.0;
const MARGIN: f64 = 20.0;
/// Room between the map, the legend and the chart.
const SPACING: f64 = 10.0;
/// The halo behind names drawn over the map and beside bars, so they read
/// on any background.
const STYLE: &str = "<style>.label, .outside { stroke: #ffffff; stroke-width: 3px; stroke-linejoin: round; stroke-opacity: 0.85; paint-order: stroke; }</style>";

/// What kind of picture a file name asks for, by its extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PictureKind {
    /// `.svg`: the drawing as it is.
    Svg,
    /// `.png`: the drawing rasterised.
    Png,
}

impl PictureKind {
    /// The kind `path` names (`.svg` or `.png`, in any case), or None.
    ///
    /// ```
    /// use itags::render::PictureKind;
    /// assert_eq!(PictureKind::of("map.PNG".as_ref()), Some(PictureKind::Png));
    /// assert_eq!(PictureKind::of("map.gif".as_ref()), None);
    /// ```
    pub fn of(path: &std::path::Path) -> Option<PictureKind> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "svg" => Some(PictureKind::Svg),
            "png" => Some(PictureKind::Png),
            _ => None,
        }
    }
}

/// Why a picture of `solution` would mislead, if it would: it claims to be
/// solved but fails verification (another problem's solution, paths
/// through buildings), and would look like an answer. Says how many
/// violations there are and the first.
pub fn misleading(problem: &Problem, solution: &SolutionFile) -> Option<String> {
    if solution.status != crate::solution::Status::Solved {
        return None;
    }
    let violations = crate::solution::verify(problem, solution);
    let first = violations.first()?;
    Some(format!(
        "the solution fails verification ({} violations; the first: {first})",
        violations.len()
    ))
}

/// The picture of `problem`, with `solution`'s paths and Gantt chart when
/// given.
pub fn svg(problem: &Problem, solution: Option<&SolutionFile>) -> String {
    let (geometry, bounds) = match problem.map() {
        Map::Open => (None, None),
        Map::Polygons(m) | Map::File { geometry: m, .. } => (Some(m), Some(m.bounds)),
    };
    let view = view(problem, solution, bounds);
    let scale = MAP_WIDTH / view.width().max(1e-9);
    let map_height = view.height() * scale;
    let area = Rect {
        min: Point::new(MARGIN, MARGIN),
        max: Point::new(MARGIN + view.width() * scale, MARGIN + map_height),
    };
    let frame = Frame { view, scale };
    let legend_top = MARGIN + map_height + SPACING;
    let (legend, legend_height) = legend::legend(
        problem,
        solution.is_some(),
        MARGIN,
        MARGIN + MAP_WIDTH,
        legend_top,
    );
    let chart_top = legend_top + legend_height + SPACING;
    let height = chart_top + solution.map_or(MARGIN - SPACING, |_| gantt::height(problem));

    let mut out = String::new();
    header(&mut out, problem, &frame, map_height, height);
    if let Some(m) = geometry {
        map(&mut out, problem, &frame, m);
    }
    // Paths under the markers, names over everything.
    if let Some(s) = solution {
        paths(&mut out, problem, &frame, s);
    }
    markers(&mut out, problem, &frame);
    names::names(&mut out, problem, solution, &frame, area);
    out.push_str(&legend);
    if let Some(s) = solution {
        gantt::gantt(&mut out, problem, s, chart_top);
    }
    out.push_str("</svg>\n");
    out
}

/// The part of the map shown: its bounds, else a margin around every point
/// and path.
fn view(problem: &Problem, solution: Option<&SolutionFile>, bounds: Option<Rect>) -> Rect {
    let mut all: Vec<Point> = problem.points().to_vec();
    if let Some(s) = solution {
        for r in s.robots.iter().flatten() {
            for leg in &r.legs {
                all.extend(leg.path.iter().copied());
            }
        }
    }
    bounds
        .or_else(|| {
            Rect::around(all.iter().copied())
                .map(|r| r.expanded(r.width().max(r.height()).max(1.0) * 0.05))
        })
        .unwrap_or(Rect {
            min: Point::new(0.0, 0.0),
            max: Point::new(1.0, 1.0),
        })
}

/// Where map points land in the picture: the view scaled into the map area.
struct Frame {
    view: Rect,
    scale: f64,
}

impl Frame {
    /// The picture x of `p`.
    fn x(&self, p: Point) -> f64 {
        MARGIN + (p.x - self.view.min.x) * self.scale
    }

    /// The picture y of `p` (map y grows upwards; SVG y downwards).
    fn y(&self, p: Point) -> f64 {
        MARGIN + (self.view.max.y - p.y) * self.scale
    }

    /// Where `p` lands in the picture.
    fn at(&self, p: Point) -> Point {
        Point::new(self.x(p), self.y(p))
    }

    /// The points of `pts` as an SVG `points` list.
    fn ring(&self, pts: &[Point]) -> String {
        pts.iter()
            .map(|&p| format!("{:.2},{:.2}", self.x(p), self.y(p)))
            .collect::<Vec<_>>()
            .join(" ")
    }
}

/// The opening tag, title, style, background and map area.
fn header(out: &mut String, problem: &Problem, frame: &Frame, map_height: f64, height: f64) {
    let width = MAP_WIDTH + 2.0 * MARGIN;
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="sans-serif" font-size="10">"#
    );
    let _ = writeln!(out, r#"<title>{}</title>"#, escape(problem.name()));
    out.push_str(STYLE);
    out.push('\n');
    let _ = writeln!(
        out,
        r##"<rect width="100%" height="100%" fill="#ffffff"/>"##
    );
    let _ = writeln!(
        out,
        r##"<rect x="{MARGIN}" y="{MARGIN}" width="{:.2}" height="{map_height:.2}" fill="#f7f7f2" stroke="#555"/>"##,
        frame.view.width() * frame.scale
    );
}

/// The map's regions, then its obstacles (darker where they block the air).
fn map(out: &mut String, problem: &Problem, frame: &Frame, m: &PolygonMap) {
    for r in &m.regions {
        let _ = writeln!(
            out,
            r##"<polygon class="region" points="{}" fill="#dcdcdc" stroke="#c8c8c8" stroke-width="0.5"/>"##,
            frame.ring(&r.polygon)
        );
    }
    for (i, o) in m.obstacles.iter().enumerate() {
        let blocks_air = o
            .blocks
            .iter()
            .any(|s| problem.spaces()[s.index()] == "air");
        let fill = if blocks_air { "#5a4040" } else { "#8a8a8a" };
        let name = o.name.clone().unwrap_or_else(|| format!("obstacle {i}"));
        let spaces: Vec<&str> = o
            .blocks
            .iter()
            .map(|s| problem.spaces()[s.index()].as_str())
            .collect();
        let _ = writeln!(
            out,
            r##"<polygon class="obstacle" points="{}" fill="{fill}" stroke="#333" stroke-width="0.5"><title>{} (blocks {})</title></polygon>"##,
            frame.ring(&o.polygon),
            escape(&name),
            escape(&spaces.join(", "))
        );
    }
}

/// The solution's paths: each robot's legs, then the paths robots take
/// while doing a task (dashed).
fn paths(out: &mut String, problem: &Problem, frame: &Frame, s: &SolutionFile) {
    for (i, r) in s.robots.iter().flatten().enumerate() {
        let c = problem.robot_by_name(&r.name).map_or(i, |id| id.index());
        for leg in &r.legs {
            let _ = writeln!(
                out,
                r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="1.5" stroke-opacity="0.8"><title>{} to {}</title></polyline>"#,
                frame.ring(&leg.path),
                colour(c),
                escape(&r.name),
                escape(&leg.to_task)
            );
        }
    }
    for t in s.tasks.iter().flatten() {
        for (robot, path) in &t.paths {
            if path.len() > 1 {
                let c = problem.robot_by_name(robot).map_or(0, |id| id.index());
                let _ = writeln!(
                    out,
                    r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="2.5" stroke-dasharray="4 2"/>"#,
                    frame.ring(path),
                    colour(c)
                );
            }
        }
    }
}

/// The markers: a square per task at its start (with a dotted line to its
/// end if it moves), a dot per place shown, a marker per robot start in the
/// robot's colour and its species' shape.
fn markers(out: &mut String, problem: &Problem, frame: &Frame) {
    for t in problem.tasks() {
        let (a, b) = (problem.point(t.from.point), problem.point(t.to.point));
        if a != b {
            let _ = writeln!(
                out,
                r##"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="#b06000" stroke-width="0.8" stroke-dasharray="2 2"/>"##,
                frame.x(a),
                frame.y(a),
                frame.x(b),
                frame.y(b)
            );
        }
        let _ = writeln!(
            out,
            r#"<g class="task-site"><title>task {}</title>{}</g>"#,
            escape(&t.name),
            shapes::task_marker(frame.x(a), frame.y(a), 7.0)
        );
    }
    for pl in names::shown_places(problem) {
        let p = problem.point(pl.point);
        let _ = writeln!(
            out,
            r##"<circle class="place" cx="{:.2}" cy="{:.2}" r="2" fill="#222"><title>{}</title></circle>"##,
            frame.x(p),
            frame.y(p),
            escape(&pl.name)
        );
    }
    for (i, r) in problem.robots().iter().enumerate() {
        let p = problem.point(r.at.point);
        let _ = writeln!(
            out,
            r#"<g class="robot-start"><title>robot {} ({})</title>{}</g>"#,
            escape(&r.name),
            escape(&problem.species()[r.species.index()].name),
            shapes::robot_marker(r.species.index(), frame.x(p), frame.y(p), 4.5, colour(i))
        );
    }
}
