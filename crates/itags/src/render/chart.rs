//! Charts of experiment results as SVG: box plots (one box per
//! configuration, as the paper's Fig. 4 and 5) and bar charts.

use std::fmt::Write;

use super::{colour, escape};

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

/// Round tick values covering [lo, hi], about `n` of them: steps of 1, 2
/// or 5 times a power of ten.
pub fn ticks(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.5, lo + 0.5)
    };
    let raw = (hi - lo) / n.max(1) as f64;
    let power = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * power)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * power);
    let first = (lo / step).floor() as i64;
    let last = (hi / step).ceil() as i64;
    (first..=last).map(|i| i as f64 * step).collect()
}

/// The quartiles (linear interpolation, as numpy's default) of sorted values.
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let pos = q * (sorted.len() - 1) as f64;
    let (i, frac) = (pos.floor() as usize, pos.fract());
    match sorted.get(i + 1) {
        Some(next) => sorted[i] + frac * (next - sorted[i]),
        None => sorted[i],
    }
}

/// Frame, title, y axis with grid lines and the x labels; returns the SVG
/// so far and the map from value to y.
fn frame(title: &str, y_label: &str, names: &[&str], lo: f64, hi: f64) -> (String, Vec<f64>) {
    let ticks = ticks(lo, hi, 6);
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
    let plot_h = HEIGHT - TOP - BOTTOM;
    let (t0, t1) = (ticks[0], ticks[ticks.len() - 1]);
    for &v in &ticks {
        let y = TOP + (t1 - v) / (t1 - t0) * plot_h;
        let _ = writeln!(
            out,
            r##"<line x1="{LEFT}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{}" stroke-width="{}"/>"##,
            WIDTH - RIGHT,
            if v == 0.0 { "#666" } else { "#e4e4e4" },
            if v == 0.0 { 1.0 } else { 0.7 }
        );
        let _ = writeln!(
            out,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"#,
            LEFT - 6.0,
            y + 4.0,
            tick_text(v)
        );
    }
    let _ = writeln!(
        out,
        r#"<text transform="translate(16 {:.1}) rotate(-90)" text-anchor="middle">{}</text>"#,
        TOP + plot_h / 2.0,
        escape(y_label)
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
    (out, vec![t0, t1])
}

fn tick_text(v: f64) -> String {
    let t = format!("{v:.6}");
    let t = t.trim_end_matches('0').trim_end_matches('.');
    if t == "-0" {
        "0".to_string()
    } else {
        t.to_string()
    }
}

/// A box per series: the box spans the quartiles with a line at the median,
/// whiskers reach the furthest values within 1.5 interquartile ranges, and
/// values beyond are dots. Empty series get "no data".
pub fn box_plot(title: &str, y_label: &str, series: &[Series]) -> String {
    let finite: Vec<f64> = series
        .iter()
        .flat_map(|s| s.values.iter().copied())
        .filter(|v| v.is_finite())
        .collect();
    let lo = finite.iter().copied().fold(0.0, f64::min);
    let hi = finite.iter().copied().fold(0.0, f64::max);
    let names: Vec<&str> = series.iter().map(|s| s.name.as_str()).collect();
    let (mut out, range) = frame(title, y_label, &names, lo, hi);
    let plot_h = HEIGHT - TOP - BOTTOM;
    let y = |v: f64| TOP + (range[1] - v) / (range[1] - range[0]) * plot_h;
    let slot = (WIDTH - LEFT - RIGHT) / series.len().max(1) as f64;
    for (i, s) in series.iter().enumerate() {
        let cx = LEFT + slot * (i as f64 + 0.5);
        let half = (slot * 0.3).min(40.0);
        let mut v: Vec<f64> = s.values.iter().copied().filter(|v| v.is_finite()).collect();
        if v.is_empty() {
            let _ = writeln!(
                out,
                r##"<text x="{cx:.1}" y="{:.1}" text-anchor="middle" fill="#888">no data</text>"##,
                TOP + plot_h / 2.0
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
    let (mut out, range) = frame(title, y_label, &names, lo, hi);
    let plot_h = HEIGHT - TOP - BOTTOM;
    let y = |v: f64| TOP + (range[1] - v) / (range[1] - range[0]) * plot_h;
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
    fn ticks_are_round_and_cover_the_range() {
        assert_eq!(ticks(0.0, 9.0, 5), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        assert_eq!(ticks(-0.3, 1.2, 4), vec![-0.5, 0.0, 0.5, 1.0, 1.5]);
    }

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
