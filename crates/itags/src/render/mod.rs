//! Pictures of problems and solutions as SVG: the map (bounds, regions and
//! obstacles per space), robot starts, task sites and, with a solution, each
//! robot's paths in its own colour and a Gantt chart (a row per robot:
//! travel and task bars, the makespan line).
//!
//! ```
//! let (p, _) = itags::problem::Problem::load(std::path::Path::new("../../examples/small.json")).unwrap();
//! let svg = itags::render::svg(&p, None);
//! assert!(svg.starts_with("<svg") && svg.contains("town-hall"));
//! ```

use std::fmt::Write;

pub(crate) mod chart;
pub mod palette;
#[cfg(feature = "png")]
mod png;
pub mod text;
pub mod ticks;
#[cfg(feature = "png")]
pub use png::{png, Png, PngError, Rasteriser};

use crate::geometry::{Point, Rect};
use crate::problem::{Map, PolygonMap, Problem};
use crate::solution::SolutionFile;
use palette::colour;
use text::escape;

const MAP_WIDTH: f64 = 800.0;
const MARGIN: f64 = 20.0;
const ROW: f64 = 22.0;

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
    let frame = Frame { view, scale };

    let mut out = String::new();
    header(&mut out, problem, solution, &frame, map_height);
    if let Some(m) = geometry {
        map(&mut out, problem, &frame, m);
    }
    // Paths under the markers.
    if let Some(s) = solution {
        paths(&mut out, problem, &frame, s);
    }
    task_sites(&mut out, problem, &frame);
    robot_starts(&mut out, problem, &frame);
    places(&mut out, problem, &frame);
    if let Some(s) = solution {
        gantt(&mut out, problem, s, map_height + 2.0 * MARGIN);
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

    /// The points of `pts` as an SVG `points` list.
    fn ring(&self, pts: &[Point]) -> String {
        pts.iter()
            .map(|&p| format!("{:.2},{:.2}", self.x(p), self.y(p)))
            .collect::<Vec<_>>()
            .join(" ")
    }
}

/// The opening tag, title, background and map area.
fn header(
    out: &mut String,
    problem: &Problem,
    solution: Option<&SolutionFile>,
    frame: &Frame,
    map_height: f64,
) {
    let robots = problem.robots().len();
    let gantt_height = solution.map_or(0.0, |_| 60.0 + ROW * robots as f64);
    let (width, height) = (
        MAP_WIDTH + 2.0 * MARGIN,
        map_height + 2.0 * MARGIN + gantt_height,
    );
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="sans-serif" font-size="10">"#
    );
    let _ = writeln!(out, r#"<title>{}</title>"#, escape(problem.name()));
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
            r##"<polygon points="{}" fill="#dcdcdc" stroke="#c8c8c8" stroke-width="0.5"/>"##,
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
            r##"<polygon points="{}" fill="{fill}" stroke="#333" stroke-width="0.5"><title>{} (blocks {})</title></polygon>"##,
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

/// A marker per task at its start, with a line to its end if it moves.
fn task_sites(out: &mut String, problem: &Problem, frame: &Frame) {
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
            r##"<rect x="{:.2}" y="{:.2}" width="7" height="7" fill="#e08000" stroke="#603000"><title>task {}</title></rect>"##,
            frame.x(a) - 3.5,
            frame.y(a) - 3.5,
            escape(&t.name)
        );
    }
}

/// A marker per robot at its start, in the robot's colour.
fn robot_starts(out: &mut String, problem: &Problem, frame: &Frame) {
    for (i, r) in problem.robots().iter().enumerate() {
        let p = problem.point(r.at.point);
        let _ = writeln!(
            out,
            r##"<circle cx="{:.2}" cy="{:.2}" r="4" fill="{}" stroke="#000" stroke-width="0.5"><title>robot {} ({})</title></circle>"##,
            frame.x(p),
            frame.y(p),
            colour(i),
            escape(&r.name),
            escape(&problem.species()[r.species.index()].name)
        );
    }
}

/// A dot and label per place (a map's own places only when there are few).
fn places(out: &mut String, problem: &Problem, frame: &Frame) {
    for pl in problem
        .places()
        .iter()
        .filter(|pl| !pl.from_map || problem.places().len() < 40)
    {
        let p = problem.point(pl.point);
        // Labels near the right edge end at their place instead of starting there.
        let (dx, anchor) = if frame.x(p) > MARGIN + MAP_WIDTH - 90.0 {
            (-5.0, "end")
        } else {
            (5.0, "start")
        };
        let _ = writeln!(
            out,
            r##"<circle cx="{:.2}" cy="{:.2}" r="2" fill="#222"/><text x="{:.2}" y="{:.2}" fill="#222" text-anchor="{anchor}">{}</text>"##,
            frame.x(p),
            frame.y(p),
            frame.x(p) + dx,
            frame.y(p) - 5.0,
            escape(&pl.name)
        );
    }
}

/// A row per robot below the map: thin bars for travel, thick for tasks.
fn gantt(out: &mut String, problem: &Problem, s: &SolutionFile, top: f64) {
    let makespan = s.makespan.unwrap_or(0.0).max(1e-9);
    let (left, width) = (MARGIN + 90.0, MAP_WIDTH - 90.0);
    let t = |time: f64| left + time / makespan * width;
    let _ = writeln!(
        out,
        r##"<text x="{MARGIN}" y="{:.1}" font-weight="bold">schedule (makespan {makespan:.1} s)</text>"##,
        top + 12.0
    );
    let tasks: std::collections::BTreeMap<&str, (f64, f64)> = s
        .tasks
        .iter()
        .flatten()
        .map(|p| (p.name.as_str(), (p.start, p.end)))
        .collect();
    for (row, r) in problem.robots().iter().enumerate() {
        let y = top + 24.0 + ROW * row as f64;
        let _ = writeln!(
            out,
            r#"<text x="{MARGIN}" y="{:.1}">{}</text>"#,
            y + 12.0,
            escape(&r.name)
        );
        let plan = s.robots.iter().flatten().find(|p| p.name == r.name);
        for leg in plan.map(|p| p.legs.as_slice()).unwrap_or(&[]) {
            let _ = writeln!(
                out,
                r#"<rect x="{:.2}" y="{:.1}" width="{:.2}" height="4" fill="{}" opacity="0.5"/>"#,
                t(leg.depart),
                y + 7.0,
                (t(leg.arrive) - t(leg.depart)).max(0.5),
                colour(row)
            );
            if let Some(&(start, end)) = tasks.get(leg.to_task.as_str()) {
                let _ = writeln!(
                    out,
                    r##"<rect x="{:.2}" y="{:.1}" width="{:.2}" height="14" fill="{}" stroke="#000" stroke-width="0.3"><title>{} {start:.1}-{end:.1} s</title></rect>"##,
                    t(start),
                    y + 2.0,
                    (t(end) - t(start)).max(0.5),
                    colour(row),
                    escape(&leg.to_task)
                );
            }
        }
    }
    let bottom = top + 24.0 + ROW * problem.robots().len() as f64;
    for tick in ticks::ticks(0.0, makespan, 8)
        .into_iter()
        .filter(|&v| v <= makespan)
    {
        let _ = writeln!(
            out,
            r##"<line x1="{x:.2}" y1="{:.1}" x2="{x:.2}" y2="{:.1}" stroke="#bbb" stroke-width="0.5"/><text x="{x:.2}" y="{:.1}" text-anchor="middle" fill="#444">{tick} s</text>"##,
            top + 18.0,
            bottom + 3.0,
            bottom + 14.0,
            x = t(tick)
        );
    }
    let _ = writeln!(
        out,
        r##"<line x1="{:.2}" y1="{:.1}" x2="{:.2}" y2="{bottom:.1}" stroke="#c00" stroke-width="1"/>"##,
        t(makespan),
        top + 18.0,
        t(makespan)
    );
}
