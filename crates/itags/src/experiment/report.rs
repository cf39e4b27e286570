//! Reports of experiment records: Markdown tables with significance tests,
//! and the figures.

use super::Record;
use crate::solve::Status;
use crate::stats::median;

/// A metric's value for one solved run.
type Metric = fn(&Record) -> f64;

/// The metrics a report tabulates over solved runs.
const METRICS: &[(&str, Metric)] = &[
    ("makespan", |r| r.makespan.unwrap_or(f64::NAN)),
    ("seconds", |r| r.seconds),
    // The paper's third experiment: allocation and scheduling only.
    ("seconds without motion", |r| {
        (r.seconds - r.motion_seconds).max(0.0)
    }),
    ("nodes expanded", |r| r.nodes_expanded as f64),
    ("nodes generated", |r| r.nodes_generated as f64),
];

/// Configurations in first-seen order.
fn configs_of(records: &[Record]) -> Vec<&str> {
    let mut configs: Vec<&str> = Vec::new();
    for r in records {
        if !configs.contains(&r.config.as_str()) {
            configs.push(&r.config);
        }
    }
    configs
}

fn runs_of<'r>(records: &'r [Record], config: &'r str) -> impl Iterator<Item = &'r Record> + 'r {
    records.iter().filter(move |r| r.config == config)
}

fn solved_of<'r>(records: &'r [Record], config: &'r str) -> impl Iterator<Item = &'r Record> + 'r {
    runs_of(records, config).filter(|r| r.status == Status::Solved)
}

/// Per solved run of `config`, value / baseline value on the same problem,
/// where the baseline solved it too.
fn ratios(records: &[Record], config: &str, baseline: &str, value: Metric) -> Vec<f64> {
    solved_of(records, config)
        .filter_map(|r| {
            let b = solved_of(records, baseline).find(|b| b.problem == r.problem)?;
            let (v, bv) = (value(r), value(b));
            (bv > 0.0 && v.is_finite()).then(|| v / bv)
        })
        .collect()
}

/// The ratios less 1 (the paper's Fig. 4 and 5: 0 is the baseline).
fn ratios_less_one(records: &[Record], config: &str, baseline: &str, value: Metric) -> Vec<f64> {
    ratios(records, config, baseline, value)
        .into_iter()
        .map(|r| r - 1.0)
        .collect()
}

/// The metrics whose figures have a log axis: run times, whose ratios
/// span orders of magnitude.
const LOG_AXIS: &[&str] = &["seconds", "seconds without motion"];

/// Per run of `config`, the percentage of its problem's tasks that `count`
/// counts (allocated, or completed).
fn task_percent(records: &[Record], config: &str, count: fn(&Record) -> u64) -> Vec<f64> {
    runs_of(records, config)
        .map(|r| {
            if r.tasks == 0 {
                100.0
            } else {
                100.0 * count(r) as f64 / r.tasks as f64
            }
        })
        .collect()
}

fn completed_percent(records: &[Record], config: &str) -> Vec<f64> {
    task_percent(records, config, |r| r.tasks_completed)
}

fn solved_percent(records: &[Record], config: &str) -> f64 {
    let runs = runs_of(records, config).count();
    100.0 * solved_of(records, config).count() as f64 / runs.max(1) as f64
}

/// A Markdown report of experiment records: per configuration the share
/// solved and of tasks completed and allocated, then per metric the median and mean over
/// solved runs and, as in the paper's Fig. 4 and 5, the median over
/// problems of value / baseline value - 1 (0 is the baseline; above is
/// larger), on the problems both solved; with Kruskal-Wallis over all
/// configurations and Dunn's test against the baseline (Holm-adjusted; `*`
/// below 0.05), as the paper reports. Configurations appear in first-seen
/// order.
///
/// ```
/// use itags::experiment::{report, Record};
/// use itags::solve::{Algorithm, Status};
/// let rec = |config: &str, problem: &str, makespan: f64| Record {
///     problem: problem.into(), config: config.into(), algorithm: Algorithm::Itags, alpha: 0.5, options: None,
///     status: Status::Solved, makespan: Some(makespan), lower_bound: None, reason: None, robots: 2, tasks: 3,
///     seconds: 1.0, allocation_seconds: 0.5, scheduling_seconds: 0.5, motion_seconds: 0.1,
///     nodes_expanded: 10, nodes_generated: 20, nodes_evaluated: 20, nodes_pruned: 0,
///     tasks_allocated: 3, tasks_completed: 3,
/// };
/// let records = [rec("a", "p1", 100.0), rec("b", "p1", 150.0), rec("a", "p2", 10.0), rec("b", "p2", 10.0)];
/// let text = report(&records, "a");
/// assert!(text.contains("| b | 2 | 100.0 | 100.0 | 100.0 |"), "{text}");
/// assert!(text.contains("| b | 80.000 | 80.000 | +0.250 |"), "{text}");
/// ```
pub fn report(records: &[Record], baseline: &str) -> String {
    let configs = configs_of(records);
    let mut out = String::from(
        "| configuration | runs | solved % | tasks completed % (mean) | tasks allocated % (mean) |\n|---|---|---|---|---|\n",
    );
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    for c in &configs {
        let completed = completed_percent(records, c);
        let allocated = task_percent(records, c, |r| r.tasks_allocated);
        out.push_str(&format!(
            "| {c} | {} | {:.1} | {:.1} | {:.1} |\n",
            completed.len(),
            solved_percent(records, c),
            mean(&completed),
            mean(&allocated)
        ));
    }
    let base = configs.iter().position(|c| *c == baseline);
    for (name, value) in METRICS {
        // Significance: Kruskal-Wallis over all configurations, then Dunn
        // against the baseline, Holm-adjusted over those comparisons.
        let groups: Vec<Vec<f64>> = configs
            .iter()
            .map(|c| {
                solved_of(records, c)
                    .map(value)
                    .filter(|v| v.is_finite())
                    .collect()
            })
            .collect();
        let (h, p_all) = crate::stats::kruskal_wallis(&groups);
        let mut p_vs = vec![f64::NAN; configs.len()];
        if let Some(b) = base {
            let pairs: Vec<(usize, f64)> = crate::stats::dunn(&groups)
                .into_iter()
                .filter_map(|((i, j), p)| match (i == b, j == b) {
                    (true, _) => Some((j, p)),
                    (_, true) => Some((i, p)),
                    _ => None,
                })
                .filter(|&(c, _)| !groups[c].is_empty())
                .collect();
            let adjusted = crate::stats::holm(&pairs.iter().map(|x| x.1).collect::<Vec<_>>());
            for ((c, _), p) in pairs.iter().zip(adjusted) {
                p_vs[*c] = p;
            }
        }
        out.push_str(&format!(
            "\n### {name}\n\nKruskal-Wallis H = {h:.3}, p = {p_all:.4}\n\n| configuration | median | mean | vs {baseline} (median of ratio - 1) | p vs {baseline} (Dunn, Holm) |\n|---|---|---|---|---|\n"
        ));
        for (ci, (c, values)) in configs.iter().zip(&groups).enumerate() {
            let mean = if values.is_empty() {
                f64::NAN
            } else {
                values.iter().sum::<f64>() / values.len() as f64
            };
            let ratios = ratios_less_one(records, c, baseline, *value);
            let vs = if ratios.is_empty() {
                "-".to_string()
            } else {
                format!("{:+.3}", median(ratios))
            };
            let p = match p_vs[ci] {
                p if p.is_nan() => "-".to_string(),
                p => format!("{p:.4}{}", if p < 0.05 { " *" } else { "" }),
            };
            out.push_str(&format!(
                "| {c} | {} | {} | {vs} | {p} |\n",
                fmt(median(values.clone())),
                fmt(mean)
            ));
        }
    }
    out
}

/// A chart of a report, as SVG.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// A file stem: `solved`, `makespan`, ...
    pub name: String,
    /// The chart as a standalone SVG document.
    pub svg: String,
}

/// The report's figures: solved % per configuration, tasks completed per
/// run, and per metric a box plot over problems of value / baseline - 1 (the
/// paper's Fig. 4 and 5); for run times, whose ratios span orders of
/// magnitude, of value / baseline on a log axis.
///
/// ```
/// use itags::experiment::{figures, Record};
/// use itags::solve::{Algorithm, Status};
/// let rec = |config: &str, makespan: f64| Record {
///     problem: "p1".into(), config: config.into(), algorithm: Algorithm::Itags, alpha: 0.5, options: None,
///     status: Status::Solved, makespan: Some(makespan), lower_bound: None, reason: None, robots: 2, tasks: 3,
///     seconds: 1.0, allocation_seconds: 0.5, scheduling_seconds: 0.5, motion_seconds: 0.1,
///     nodes_expanded: 10, nodes_generated: 20, nodes_evaluated: 20, nodes_pruned: 0,
///     tasks_allocated: 3, tasks_completed: 3,
/// };
/// let figs = figures(&[rec("a", 100.0), rec("b", 150.0)], "a");
/// let names: Vec<&str> = figs.iter().map(|f| f.name.as_str()).collect();
/// assert_eq!(names[..3], ["solved", "tasks-completed", "makespan"]);
/// ```
pub fn figures(records: &[Record], baseline: &str) -> Vec<Figure> {
    use crate::render::chart::{Series, bar_chart, box_plot, log_box_plot};
    let configs = configs_of(records);
    let series = |f: &dyn Fn(&str) -> Vec<f64>| -> Vec<Series> {
        configs
            .iter()
            .map(|c| Series {
                name: c.to_string(),
                values: f(c),
            })
            .collect()
    };
    let mut out = vec![
        Figure {
            name: "solved".into(),
            svg: bar_chart(
                "problems solved",
                "solved %",
                &series(&|c| vec![solved_percent(records, c)]),
            ),
        },
        Figure {
            name: "tasks-completed".into(),
            svg: box_plot(
                "tasks allocated and completed, per run",
                "tasks completed %",
                &series(&|c| completed_percent(records, c)),
            ),
        },
    ];
    for (name, value) in METRICS {
        let title = format!("{name} relative to {baseline}");
        let svg = if LOG_AXIS.contains(name) {
            log_box_plot(
                &title,
                &format!("{name} / {baseline}"),
                &series(&|c| ratios(records, c, baseline, *value)),
            )
        } else {
            box_plot(
                &title,
                &format!("{name} / {baseline} - 1"),
                &series(&|c| ratios_less_one(records, c, baseline, *value)),
            )
        };
        out.push(Figure {
            name: name
                .split(|c: char| !c.is_alphanumeric())
                .filter(|w| !w.is_empty())
                .collect::<Vec<_>>()
                .join("-"),
            svg,
        });
    }
    out
}

fn fmt(v: f64) -> String {
    if v.is_nan() {
        "-".to_string()
    } else if v.abs() >= 100.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.3}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::record::tests::record;

    #[test]
    fn shares_of_tasks_are_means_over_runs() {
        // ccf: 3 of 3 and 1 of 3 completed (mean 66.7 %), 3 and 2 of 3
        // allocated (83.3 %); one of two runs solved (50 %). Seconds without
        // motion: 1 - 0.25 = 0.75 for every run.
        let records = [
            record("itags-a0.5", "p1", "solved", 3, 3),
            record("itags-a0.5", "p2", "solved", 3, 3),
            record("ccf", "p1", "solved", 3, 3),
            record("ccf", "p2", "incomplete", 2, 1),
        ];
        let text = report(&records, "itags-a0.5");
        assert!(text.contains("| ccf | 2 | 50.0 | 66.7 | 83.3 |"), "{text}");
        assert!(text.contains("| ccf | 0.750 | 0.750 | +0.000 |"), "{text}");
        let figures = figures(&records, "itags-a0.5");
        let completed = &figures[1];
        assert_eq!(completed.name, "tasks-completed");
        assert!(completed.svg.contains("n = 2"));
    }
}
