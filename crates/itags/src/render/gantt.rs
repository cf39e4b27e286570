//! The Gantt chart under the map: a row per robot (its marker and name),
//! thin bars for travel, thick bars for tasks with the task's name on the
//! bar where it fits (else just after it when the row has room there, else
//! left out: the bar's hover title still names it), a time axis and the
//! makespan as a red line. Its legend sits on the title line.

use std::collections::BTreeMap;
use std::fmt::Write;

use super::palette::{colour, ink};
use super::shapes::robot_marker;
use super::text::{escape, width};
use super::ticks::ticks;
use super::{MAP_WIDTH, MARGIN};
use crate::problem::Problem;
use crate::solution::SolutionFile;

/// Height of a robot's row.
const ROW: f64 = 22.0;
/// Font size of the task names on bars.
const BAR_FONT: f64 = 9.0;
/// Room kept between a name and the ends of its bar.
const PAD: f64 = 2.0;

/// The chart's height for `problem`'s robots.
pub fn height(problem: &Problem) -> f64 {
    60.0 + ROW * problem.robots().len() as f64
}

/// A task bar in a row: start and end (picture x), task name, hover title.
struct Bar {
    x0: f64,
    x1: f64,
    name: String,
    title: String,
}

/// Draws the chart of `s` from `top`.
pub fn gantt(out: &mut String, problem: &Problem, s: &SolutionFile, top: f64) {
    let makespan = s.makespan.unwrap_or(0.0).max(1e-9);
    let names = problem
        .robots()
        .iter()
        .map(|r| width(&r.name, 10.0))
        .fold(0.0, f64::max);
    let left = MARGIN + (names + 20.0).clamp(90.0, MAP_WIDTH / 3.0);
    let right = MARGIN + MAP_WIDTH;
    let t = |time: f64| left + time / makespan * (right - left);
    title(out, makespan, top);
    let bottom = top + 24.0 + ROW * problem.robots().len() as f64;
    grid(out, makespan, top, bottom, &t);
    let tasks: BTreeMap<&str, (f64, f64)> = s
        .tasks
        .iter()
        .flatten()
        .map(|p| (p.name.as_str(), (p.start, p.end)))
        .collect();
    for (row, r) in problem.robots().iter().enumerate() {
        let y = top + 24.0 + ROW * row as f64;
        let c = colour(row);
        let _ = writeln!(
            out,
            r#"{}<text x="{:.1}" y="{:.1}">{}</text>"#,
            robot_marker(r.species.index(), MARGIN + 5.0, y + 9.0, 4.0, c),
            MARGIN + 14.0,
            y + 12.5,
            escape(&r.name)
        );
        let plan = s.robots.iter().flatten().find(|p| p.name == r.name);
        let mut bars = Vec::new();
        for leg in plan.map(|p| p.legs.as_slice()).unwrap_or(&[]) {
            let _ = writeln!(
                out,
                r#"<rect x="{:.2}" y="{:.1}" width="{:.2}" height="4" fill="{c}" opacity="0.5"/>"#,
                t(leg.depart),
                y + 7.0,
                (t(leg.arrive) - t(leg.depart)).max(0.5),
            );
            if let Some(&(start, end)) = tasks.get(leg.to_task.as_str()) {
                bars.push(Bar {
                    x0: t(start),
                    x1: t(start) + (t(end) - t(start)).max(0.5),
                    name: leg.to_task.clone(),
                    title: format!("{} {start:.1}-{end:.1} s", leg.to_task),
                });
            }
        }
        bars.sort_by(|a, b| a.x0.total_cmp(&b.x0));
        task_bars(out, &bars, y, c, right);
    }
    let _ = writeln!(
        out,
        r##"<line x1="{x:.2}" y1="{:.1}" x2="{x:.2}" y2="{bottom:.1}" stroke="#c00" stroke-width="1"/>"##,
        top + 18.0,
        x = t(makespan)
    );
}

/// The task bars of a row at `y`, in colour `c`, sorted by start, each
/// with its name inside, or after it when there is room before the next
/// bar (or the chart's `right` edge).
fn task_bars(out: &mut String, bars: &[Bar], y: f64, c: &str, right: f64) {
    for (k, bar) in bars.iter().enumerate() {
        let _ = writeln!(
            out,
            r##"<rect class="task-bar" x="{:.2}" y="{:.1}" width="{:.2}" height="14" fill="{c}" stroke="#000" stroke-width="0.3"><title>{}</title></rect>"##,
            bar.x0,
            y + 2.0,
            bar.x1 - bar.x0,
            escape(&bar.title)
        );
        let w = width(&bar.name, BAR_FONT);
        let next = bars.get(k + 1).map_or(right, |b| b.x0);
        let baseline = y + 9.0 + 0.35 * BAR_FONT;
        if w + 2.0 * PAD <= bar.x1 - bar.x0 {
            let _ = writeln!(
                out,
                r#"<text class="bar-label" x="{:.2}" y="{baseline:.2}" font-size="{BAR_FONT}" text-anchor="middle" fill="{}">{}</text>"#,
                (bar.x0 + bar.x1) / 2.0,
                ink(c),
                escape(&bar.name)
            );
        } else if bar.x1 + PAD + w + PAD <= next {
            let _ = writeln!(
                out,
                r##"<text class="bar-label outside" x="{:.2}" y="{baseline:.2}" font-size="{BAR_FONT}" fill="#222">{}</text>"##,
                bar.x1 + PAD,
                escape(&bar.name)
            );
        }
    }
}

/// The title, and the legend beside it: travel bar, task bar, makespan.
fn title(out: &mut String, makespan: f64, top: f64) {
    let title = format!("schedule (makespan {makespan:.1} s)");
    let y = top + 12.0;
    let _ = writeln!(
        out,
        r#"<text x="{MARGIN}" y="{y:.1}" font-weight="bold">{title}</text>"#
    );
    let mut x = MARGIN + width(&title, 10.0) + 30.0;
    let samples = [
        (r##"height="4" fill="#777" opacity="0.5""##, 4.0, "travel"),
        (
            r##"height="10" fill="#777" stroke="#000" stroke-width="0.3""##,
            10.0,
            "task (its name on the bar where it fits)",
        ),
    ];
    for (style, h, text) in samples {
        let _ = writeln!(
            out,
            r##"<rect x="{x:.1}" y="{:.1}" width="16" {style}/><text class="legend" x="{:.1}" y="{y:.1}">{text}</text>"##,
            y - 4.0 - h / 2.0,
            x + 20.0
        );
        x += 20.0 + width(text, 10.0) + 14.0;
    }
    let _ = writeln!(
        out,
        r##"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="#c00" stroke-width="1"/><text class="legend" x="{:.1}" y="{y:.1}">makespan</text>"##,
        y - 10.0,
        y + 2.0,
        x + 5.0
    );
}

/// Grid lines and tick labels of the time axis, between `top` and
/// `bottom`.
fn grid(out: &mut String, makespan: f64, top: f64, bottom: f64, t: &dyn Fn(f64) -> f64) {
    for tick in ticks(0.0, makespan, 8)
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
}
