//! Charts of experiment results as SVG: box plots (one box per
//! configuration, as the paper's Fig. 4 and 5) on a linear or a log axis,
//! and bar charts.

use std::fmt::Write;

use super::palette::colour;
use super::text::escape;
use super::ticks::{log_tick_text, log_ticks, tick_text, ticks};

/// A named sample: one box or bar.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// The label under the box or bar: an experiment configuration, e.g.
    /// `itags-a0.5` or `sequential`.
    pub name: String,
    /// The sample: every value for a box plot (non-finite ones, such as
    /// unsolved runs, are left out), only the first for a bar chart.
    pub values: Vec<f64>,
}

const WIDTH: f64 = 640.0;
const HEIGHT: f64 = 400.0;
const LEFT: f64 = 70.0;
const RIGHT: f64 = 20.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 70.0;
const PLOT_HEIGHT: f64 = HEIGHT - TOP - BOTTOM;

/// The quartiles (linear interpolation, as numpy's default) of sorted values.
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let pos = q * (sorted.len() - 1) as f64;
    let (i, frac) = (pos.floor() as usize, pos.fract());
    match sorted.get(i + 1) {
        Some(next) => sorted[i] + frac * (next - sorted[i]),
        None => sorted[i],
    }
}

/// A value axis: its ticks, and on a log axis the floor that values at or
/// below zero are drawn at.
struct Axis {
    ticks: Vec<f64>,
    /// For a log axis: the floor, and how many values were raised to it.
    log: Option<(f64, usize)>,
}

impl Axis {
    /// A linear axis covering `values` and 0.
    fn linear(values: &[f64]) -> Axis {
        let lo = values.iter().copied().fold(0.0, f64::min);
        let hi = values.iter().copied().fold(0.0, f64::max);
        Axis {
            ticks: ticks(lo, hi, 6),
            log: None,
        }
    }

    /// A log axis covering the positive `values`. Values at or below zero
    /// have no place on it: they are drawn at a floor, the power of ten
    /// below the smallest positive value (1 when there is none), and the
    /// chart says how many.
    fn log(values: &[f64]) -> Axis {
        let positive = || values.iter().copied().filter(|&v| v > 0.0);
        let lo = positive().fold(f64::INFINITY, f64::min);
        let hi = positive().fold(0.0, f64::max);
        let raised = values.iter().filter(|&&v| v <= 0.0).count();
        let floor = match lo {
            lo if lo.is_finite() => {
                let power = 10f64.powi(lo.log10().floor() as i32);
                if power < lo { power } else { power / 10.0 }
            }
            _ => 1.0,
        };
        let (lo, hi) = match (raised > 0, lo.is_finite()) {
            (true, true) => (floor, hi),
            (true, false) => (floor, floor),
            (false, _) => (lo, hi),
        };
        Axis {
            ticks: log_ticks(lo, hi),
            log: Some((floor, raised)),
        }
    }

    /// Where `v` sits along the axis: itself, or on a log axis the log of
    /// it (of the floor, for values at or below zero). Box statistics are
    /// taken of these, so a log axis shows the box of the logs.
    fn position(&self, v: f64) -> f64 {
        match self.log {
            None => v,
            Some((floor, _)) => v.max(floor).log10(),
        }
    }

    /// The picture y of a position.
    fn y(&self, position: f64) -> f64 {
        let (p0, p1) = (
            self.position(self.ticks[0]),
            self.position(self.ticks[self.ticks.len() - 1]),
        );
        TOP + (p1 - position) / (p1 - p0) * PLOT_HEIGHT
    }

    fn label(&self, v: f64) -> String {
        match self.log {
            None => tick_text(v),
            Some(_) => log_tick_text(v),
        }
    }

    /// The value marked with a darker line: 0, or 1 on a log axis (where
    /// a ratio equals the baseline).
    fn neutral(&self) -> f64 {
        match self.log {
            None => 0.0,
            Some(_) => 1.0,
        }
    }
}

/// Frame, title, y axis with grid lines and the x labels.
fn frame(title: &str, y_label: &str, names: &[&str], axis: &Axis) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}" font-family="sans-serif" font-size="11">"#
    );
    let _ = writeln!(
        out,
        r##"<rect width="100%" height="100%" fill="#ffffff"/>"##
    );
    let _ = writeln!(
        out,
        r#"<text x="{:.1}" y="22" text-anchor="middle" font-size="14" font-weight="bold">{}</text>"#,
        WIDTH / 2.0,
        escape(title)
    );
    if let Some((floor, raised @ 1..)) = axis.log {
        let _ = writeln!(
            out,
            r##"<text class="note" x="{:.1}" y="35" text-anchor="middle" font-size="10" fill="#a00">{raised} {} at or below 0, drawn at {}</text>"##,
            WIDTH / 2.0,
            if raised == 1 { "value" } else { "values" },
            log_tick_text(floor)
        );
    }
    for &v in &axis.ticks {
        let y = axis.y(axis.position(v));
        let neutral = v == axis.neutral();
        let _ = writeln!(
            out,
            r##"<line x1="{LEFT}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{}" stroke-width="{}"/>"##,
            WIDTH - RIGHT,
            if neutral { "#666" } else { "#e4e4e4" },
            if neutral { 1.0 } else { 0.7 }
        );
        let _ = writeln!(
            out,
            r#"<text class="tick" x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"#,
            LEFT - 6.0,
            y + 4.0,
            axis.label(v)
        );
    }
    let y_label = match axis.log {
        None => escape(y_label),
        Some(_) => format!("{} (log scale)", escape(y_label)),
    };
    let _ = writeln!(
        out,
        r#"<text transform="translate(16 {:.1}) rotate(-90)" text-anchor="middle">{y_label}</text>"#,
        TOP + PLOT_HEIGHT / 2.0,
    );
    let slot = (WIDTH - LEFT - RIGHT) / names.len().max(1) as f64;
    for (i, name) in names.iter().enumerate() {
        let _ = writeln!(
            out,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            LEFT + slot * (i as f64 + 0.5),
            HEIGHT - BOTTOM + 18.0,
            escape(name)
        );
    }
    out
}

/// A box per series on a linear axis: the box spans the quartiles with a
/// line at the median, whiskers reach the furthest values within 1.5
/// interquartile ranges, and values beyond are dots. Empty series get "no
/// data".
pub fn box_plot(title: &str, y_label: &str, series: &[Series]) -> String {
    let axis = Axis::linear(&finite_values(series));
    boxes(title, y_label, series, &axis)
}

/// The same on a log axis, for values that span orders of magnitude (such
/// as ratios of run times): ticks at powers of ten, the statistics taken
/// of the values' logs, a darker line at 1. Values at or below zero are
/// drawn at a floor, a power of ten below the smallest positive value, and
/// a note under the title says how many.
pub fn log_box_plot(title: &str, y_label: &str, series: &[Series]) -> String {
    let axis = Axis::log(&finite_values(series));
    boxes(title, y_label, series, &axis)
}

fn finite_values(series: &[Series]) -> Vec<f64> {
    series
        .iter()
        .flat_map(|s| s.values.iter().copied())
        .filter(|v| v.is_finite())
        .collect()
}

fn boxes(title: &str, y_label: &str, series: &[Series], axis: &Axis) -> String {
    let names: Vec<&str> = series.iter().map(|s| s.name.as_str()).collect();
    let mut out = frame(title, y_label, &names, axis);
    let y = |p: f64| axis.y(p);
    let slot = (WIDTH - LEFT - RIGHT) / series.len().max(1) as f64;
    for (i, s) in series.iter().enumerate() {
        let cx = LEFT + slot * (i as f64 + 0.5);
        let half = (slot * 0.3).min(40.0);
        let mut v: Vec<f64> = s
            .values
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .map(|v| axis.position(v))
            .collect();
        if v.is_empty() {
            let _ = writeln!(
                out,
                r##"<text x="{cx:.1}" y="{:.1}" text-anchor="middle" fill="#888">no data</text>"##,
                TOP + PLOT_HEIGHT / 2.0
            );
            continue;
        }
        v.sort_by(f64::total_cmp);
        let (q1, q2, q3) = (quantile(&v, 0.25), quantile(&v, 0.5), quantile(&v, 0.75));
        let reach = 1.5 * (q3 - q1);
        let low = v.iter().copied().find(|&x| x >= q1 - reach).unwrap_or(q1);
        let high = v
            .iter()
            .rev()
            .copied()
            .find(|&x| x <= q3 + reach)
            .unwrap_or(q3);
        let c = colour(i);
        let _ = writeln!(
            out,
            r#"<line x1="{cx:.1}" y1="{:.1}" x2="{cx:.1}" y2="{:.1}" stroke="{c}"/>"#,
            y(high),
            y(low)
        );
        for w in [low, high] {
            let _ = writeln!(
                out,
                r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{c}"/>"#,
                cx - half / 2.0,
                y(w),
                cx + half / 2.0,
                y(w)
            );
        }
        let _ = writeln!(
            out,
            r#"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="{c}" fill-opacity="0.35" stroke="{c}"/>"#,
            cx - half,
            y(q3),
            2.0 * half,
            (y(q1) - y(q3)).max(0.5)
        );
        let _ = writeln!(
            out,
            r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{c}" stroke-width="2.5"/>"#,
            cx - half,
            y(q2),
            cx + half,
            y(q2)
        );
        for &x in v.iter().filter(|&&x| x < low || x > high) {
            let _ = writeln!(
                out,
                r#"<circle cx="{cx:.1}" cy="{:.1}" r="2.5" fill="none" stroke="{c}"/>"#,
                y(x)
            );
        }
        let _ = writeln!(
            out,
            r##"<text x="{cx:.1}" y="{:.1}" text-anchor="middle" fill="#555">n = {}</text>"##,
            HEIGHT - BOTTOM + 34.0,
            v.len()
        );
    }
    out.push_str("</svg>\n");
    out
}

/// A bar per series, its height the first value (missing: no bar), labelled
/// with the value.
pub fn bar_chart(title: &str, y_label: &str, series: &[Series]) -> String {
    let values: Vec<f64> = series
        .iter()
        .map(|s| s.values.first().copied().unwrap_or(f64::NAN))
        .collect();
    let hi = values
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let lo = values
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0, f64::min);
    let names: Vec<&str> = series.iter().map(|s| s.name.as_str()).collect();
    let axis = Axis::linear(&[lo, hi]);
    let mut out = frame(title, y_label, &names, &axis);
    let y = |v: f64| axis.y(v);
    let slot = (WIDTH - LEFT - RIGHT) / series.len().max(1) as f64;
    for (i, &v) in values.iter().enumerate() {
        if !v.is_finite() {
            continue;
        }
        let cx = LEFT + slot * (i as f64 + 0.5);
        let half = (slot * 0.3).min(40.0);
        let (top, bottom) = (y(v.max(0.0)), y(v.min(0.0)));
        let _ = writeln!(
            out,
            r#"<rect x="{:.1}" y="{top:.1}" width="{:.1}" height="{:.1}" fill="{}"/>"#,
            cx - half,
            2.0 * half,
            (bottom - top).max(0.5),
            colour(i)
        );
        let _ = writeln!(
            out,
            r#"<text x="{cx:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            top - 5.0,
            tick_text((v * 10.0).round() / 10.0)
        );
    }
    out.push_str("</svg>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_box_plot_names_every_series() {
        let svg = box_plot(
            "makespan vs itags-a0.5",
            "ratio - 1",
            &[
                Series {
                    name: "itags-a0".into(),
                    values: vec![0.1, 0.4, 0.2],
                },
                Series {
                    name: "sequential".into(),
                    values: vec![1.5, 2.0],
                },
            ],
        );
        assert!(svg.starts_with("<svg") && svg.contains("sequential"));
    }

    #[test]
    fn quartiles_match_numpy() {
        // numpy.percentile([1, 2, 3, 4, 10], [25, 50, 75]) = [2, 3, 4];
        // numpy.percentile([1, 2, 3, 4], [25, 50, 75]) = [1.75, 2.5, 3.25].
        let a = [1.0, 2.0, 3.0, 4.0, 10.0];
        assert_eq!([0.25, 0.5, 0.75].map(|q| quantile(&a, q)), [2.0, 3.0, 4.0]);
        let b = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(
            [0.25, 0.5, 0.75].map(|q| quantile(&b, q)),
            [1.75, 2.5, 3.25]
        );
    }

    #[test]
    fn a_box_is_drawn_where_its_quartiles_are() {
        // Values 1, 2, 3, 4, 10: quartiles 2, 3, 4; whiskers reach 1 and 4
        // (10 > 4 + 1.5 * 2 = 7 is an outlier). Ticks 0, 2, ..., 10 span the
        // 290-unit plot from y = 330 (0) to y = 40 (10): 29 units per 1.
        let svg = box_plot(
            "t",
            "v",
            &[Series {
                name: "a".into(),
                values: vec![1.0, 2.0, 3.0, 4.0, 10.0],
            }],
        );
        // The box from 4 (y = 214) down to 2 (y = 272).
        assert!(
            svg.contains(r#"y="214.0" width="80.0" height="58.0""#),
            "{svg}"
        );
        // The median line at 3: y = 243.
        assert!(svg.contains(r#"y1="243.0" x2="385.0" y2="243.0""#), "{svg}");
        // One outlier dot at 10: y = 40.
        assert_eq!(svg.matches("<circle").count(), 1);
        assert!(svg.contains(r#"cy="40.0""#));
        assert!(svg.contains("n = 5"));
    }

    /// The contents of the `<text>` elements of `class`, in order.
    fn texts<'a>(svg: &'a str, class: &str) -> Vec<&'a str> {
        let start = format!(r#"<text class="{class}""#);
        svg.match_indices(&start)
            .map(|(i, _)| {
                let rest = &svg[i..];
                let open = rest.find('>').unwrap() + 1;
                &rest[open..rest.find("</text>").unwrap()]
            })
            .collect()
    }

    fn series(values: &[f64]) -> Vec<Series> {
        vec![Series {
            name: "a".into(),
            values: values.to_vec(),
        }]
    }

    #[test]
    fn a_log_box_plot_ticks_powers_of_ten() {
        // Ratios from 0.096 to 214: ticks at each power of ten from 0.01 to
        // 1000, labelled as plain numbers.
        let svg = log_box_plot("t", "seconds / base", &series(&[0.096, 1.0, 3.0, 214.0]));
        assert_eq!(
            texts(&svg, "tick"),
            ["0.01", "0.1", "1", "10", "100", "1000"]
        );
        assert!(svg.contains(">seconds / base (log scale)</text>"), "{svg}");
        assert!(!svg.contains(r#"class="note""#));
        // Two decades: 2 and 5 between the powers.
        let svg = log_box_plot("t", "v", &series(&[0.3, 8.0]));
        assert_eq!(texts(&svg, "tick"), ["0.2", "0.5", "1", "2", "5", "10"]);
        // The linear plot of the same keeps its linear ticks.
        let svg = box_plot("t", "v", &series(&[0.3, 8.0]));
        assert_eq!(texts(&svg, "tick"), ["0", "2", "4", "6", "8"]);
    }

    #[test]
    fn a_log_box_is_drawn_where_the_logs_of_its_quartiles_are() {
        // Values 1, 100, 10000: logs 0, 2, 4, quartiles of the logs 1, 2,
        // 3. Ticks 1 to 10000 span the 290-unit plot from y = 330 (1) to
        // y = 40 (10000): 72.5 units a decade.
        let svg = log_box_plot("t", "v", &series(&[1.0, 100.0, 10000.0]));
        assert_eq!(texts(&svg, "tick"), ["1", "10", "100", "1000", "10000"]);
        // The median line at 100, the box from 1000 (y = 112.5) to 10
        // (y = 257.5).
        assert!(svg.contains(r#"y1="185.0" x2="385.0" y2="185.0""#), "{svg}");
        assert!(
            svg.contains(r#"y="112.5" width="80.0" height="145.0""#),
            "{svg}"
        );
        // The darker line at 1 (the baseline of a ratio), at the bottom.
        assert!(svg.contains(r##"y1="330.0" x2="620.0" y2="330.0" stroke="#666""##));
    }

    #[test]
    fn a_log_axis_puts_values_at_or_below_zero_on_a_floor_and_says_so() {
        // 0 has no logarithm: with 0.5 the smallest positive value, the
        // floor is 0.1, the axis's bottom, where the lower whisker ends.
        let svg = log_box_plot("t", "v", &series(&[0.0, 0.5, 2.0]));
        assert_eq!(texts(&svg, "tick"), ["0.1", "0.2", "0.5", "1", "2"]);
        assert_eq!(texts(&svg, "note"), ["1 value at or below 0, drawn at 0.1"]);
        assert!(
            svg.contains(r#"x1="325.0" y1="330.0" x2="365.0" y2="330.0""#),
            "{svg}"
        );
        // Only zeros: they sit at 1, on an axis around it.
        let svg = log_box_plot("t", "v", &series(&[0.0, -1.0]));
        assert_eq!(texts(&svg, "tick"), ["0.5", "1", "2"]);
        assert_eq!(texts(&svg, "note"), ["2 values at or below 0, drawn at 1"]);
    }

    #[test]
    fn empty_series_say_so() {
        let svg = box_plot(
            "t",
            "v",
            &[Series {
                name: "none".into(),
                values: vec![f64::NAN],
            }],
        );
        assert!(svg.contains("no data"));
        let bars = bar_chart(
            "solved",
            "%",
            &[
                Series {
                    name: "a".into(),
                    values: vec![100.0],
                },
                Series {
                    name: "b".into(),
                    values: vec![7.5],
                },
            ],
        );
        assert!(bars.contains(">7.5</text>") && bars.contains(">100</text>"));
    }
}
