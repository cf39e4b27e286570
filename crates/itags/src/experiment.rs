//! Experiment suites: named sets of solver configurations run over a set of
//! problems, one JSON record per (problem, configuration), as the paper's
//! experiments do (Section V).
//!
//! ```
//! use itags::experiment::{Suite, Record};
//! let configs = Suite::Alpha.configs();
//! assert_eq!(configs.iter().map(|c| c.name.as_str()).collect::<Vec<_>>(),
//!            ["itags-a0", "itags-a0.25", "itags-a0.5", "itags-a0.75", "itags-a1"]);
//! ```

use std::time::Duration;

use serde::{Deserialize, Serialize};

use strum::{Display, EnumIter, EnumString, IntoStaticStr};

use crate::names::{unknown, UnknownName};
use crate::problem::Problem;
use crate::solve::{Algorithm, PlannerKind, SolveOptions, Solver, Status};
use crate::stats::median;

/// A named solver configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    /// Its name in results files and reports (`itags-a0.5`, `cfla2`).
    pub name: String,
    /// The algorithm it runs.
    pub algorithm: Algorithm,
    /// TETAQ's alpha (ITAGS; the others ignore it).
    pub alpha: f64,
}

impl Config {
    /// The configuration of `algorithm` with `alpha`, named after both.
    pub fn new(algorithm: Algorithm, alpha: f64) -> Config {
        let name = match algorithm {
            Algorithm::Itags => format!("itags-a{alpha}"),
            other => other.name().to_string(),
        };
        Config {
            name,
            algorithm,
            alpha,
        }
    }

    /// Parses `itags:0.5`, `sequential`, `cfla`, `cfla2` or `ccf`.
    ///
    /// ```
    /// use itags::experiment::{Config, ConfigError};
    /// assert_eq!(Config::parse("itags:0.25").unwrap().name, "itags-a0.25");
    /// assert!(matches!(Config::parse("itags:2"), Err(ConfigError::Alpha(_))));
    /// assert!(matches!(Config::parse("rrt"), Err(ConfigError::Algorithm(_))));
    /// ```
    pub fn parse(text: &str) -> Result<Config, ConfigError> {
        let (algo, alpha) = match text.split_once(':') {
            Some((a, x)) => (a, Some(x)),
            None => (text, None),
        };
        let algorithm: Algorithm = algo.parse()?;
        let alpha = match alpha {
            Some(x) => x
                .parse::<f64>()
                .ok()
                .filter(|a| (0.0..=1.0).contains(a))
                .ok_or_else(|| ConfigError::Alpha(text.to_string()))?,
            None => 0.5,
        };
        Ok(Config::new(algorithm, alpha))
    }
}

/// Why a configuration does not parse.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// The algorithm before the `:` is unknown.
    #[error(transparent)]
    Algorithm(#[from] UnknownName),
    /// The alpha after the `:` is not a number in [0, 1].
    #[error("configuration {0:?}: alpha must be a number in [0, 1]")]
    Alpha(String),
}

/// The paper's experiments.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Display, EnumIter, EnumString, IntoStaticStr)]
#[strum(parse_err_ty = UnknownName, parse_err_fn = unknown_suite)]
pub enum Suite {
    /// First experiment: ITAGS with alpha in {0, 0.25, 0.5, 0.75, 1}.
    #[strum(serialize = "alpha")]
    Alpha,
    /// Second experiment: ITAGS alpha = 0.5 against ITAGS_S.
    #[strum(serialize = "sequential")]
    Sequential,
    /// Third experiment: ITAGS alpha = 0.5 against CFLA2 and CCF.
    #[strum(serialize = "baselines")]
    Baselines,
    /// No configuration of its own: only those given explicitly.
    #[strum(serialize = "custom")]
    Custom,
}

fn unknown_suite(s: &str) -> UnknownName {
    unknown::<Suite>("suite", s)
}

impl Suite {
    /// The configurations the suite runs, in report order.
    pub fn configs(self) -> Vec<Config> {
        match self {
            Suite::Alpha => [0.0, 0.25, 0.5, 0.75, 1.0]
                .iter()
                .map(|&a| Config::new(Algorithm::Itags, a))
                .collect(),
            Suite::Sequential => vec![
                Config::new(Algorithm::Itags, 0.5),
                Config::new(Algorithm::Sequential, 0.5),
            ],
            Suite::Baselines => vec![
                Config::new(Algorithm::Itags, 0.5),
                Config::new(Algorithm::Cfla2, 0.5),
                Config::new(Algorithm::Ccf, 0.5),
            ],
            Suite::Custom => Vec::new(),
        }
    }
}

/// One run's result: a line of the results file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// The problem file's name, without `.json`.
    pub problem: String,
    /// The configuration's name.
    pub config: String,
    /// The algorithm the configuration runs.
    pub algorithm: Algorithm,
    /// TETAQ's alpha.
    pub alpha: f64,
    /// The options it ran with (absent in records written before they were
    /// kept): a resumed experiment skips a run only when they match.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub options: Option<RunOptions>,
    /// How the run ended.
    pub status: Status,
    /// The solution's makespan, seconds (when solved).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub makespan: Option<f64>,
    /// A sound lower bound on the problem's optimal makespan (absent in
    /// records written before it existed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lower_bound: Option<f64>,
    /// Why there is no solution, in words.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// Robots in the problem.
    pub robots: usize,
    /// Tasks in the problem.
    pub tasks: usize,
    /// Wall time of the run.
    pub seconds: f64,
    /// Of which in the search (or a baseline's algorithm) itself.
    pub allocation_seconds: f64,
    /// Of which in scheduling.
    pub scheduling_seconds: f64,
    /// Time inside motion planners.
    pub motion_seconds: f64,
    /// Search nodes expanded (0 for baselines).
    pub nodes_expanded: u64,
    /// Search nodes generated.
    pub nodes_generated: u64,
    /// Search nodes scheduled.
    pub nodes_evaluated: u64,
    /// Search nodes pruned as infeasible.
    pub nodes_pruned: u64,
    /// Tasks given a coalition, and tasks completed (all or none for ITAGS;
    /// baselines may stop part way).
    #[serde(default)]
    pub tasks_allocated: u64,
    /// Tasks completed.
    #[serde(default)]
    pub tasks_completed: u64,
}

/// What a run was asked to do beyond its configuration: everything that
/// can change its answer, and the `itags` version that gave it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunOptions {
    /// The motion planner.
    pub planner: PlannerKind,
    /// The seed of every random choice.
    pub seed: u64,
    /// The wall-time limit, seconds.
    pub time_limit: Option<f64>,
    /// The open-list limit, nodes.
    pub open_limit: Option<u64>,
    /// The memory limit, bytes.
    pub memory_limit: Option<u64>,
    /// Seconds of improvement after the first solution.
    pub improve: Option<f64>,
    /// Which children ITAGS schedules as it generates them (`all` or a
    /// number).
    pub evaluate: String,
    /// Seconds per time step of the baselines.
    pub step: f64,
    /// The `itags` version (the library's).
    pub version: String,
}

impl RunOptions {
    /// The options of a run with `options`.
    pub fn of(options: &SolveOptions) -> RunOptions {
        RunOptions {
            planner: options.planner,
            seed: options.seed,
            time_limit: options.time_limit.map(|d| d.as_secs_f64()),
            open_limit: options.open_limit,
            memory_limit: options.memory_limit,
            improve: options.improve.map(|d| d.as_secs_f64()),
            evaluate: options.evaluate.to_string(),
            step: options.baseline_step,
            version: env!("CARGO_PKG_VERSION").to_string(),
        }
    }

    /// What differs from `now`, in words: `time_limit 60 (now 30)`.
    pub fn differences(&self, now: &RunOptions) -> Vec<String> {
        let (a, b) = (
            serde_json::to_value(self).expect("options serialise"),
            serde_json::to_value(now).expect("options serialise"),
        );
        let (Some(a), Some(b)) = (a.as_object(), b.as_object()) else {
            return Vec::new();
        };
        a.iter()
            .filter(|(k, v)| b.get(*k) != Some(v))
            .map(|(k, v)| format!("{k} {} (now {})", shown(v), shown(&b[k])))
            .collect()
    }
}

/// A JSON value as a person reads it: `none` for null, strings unquoted.
fn shown(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::Null => "none".to_string(),
        serde_json::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// What a results file says about a run to do.
#[derive(Clone, Debug, PartialEq)]
pub enum Prior {
    /// No record of it.
    New,
    /// A record with the same options: the run is done.
    Done,
    /// A record with other options (or none recorded), and what differs.
    Differs(Vec<String>),
}

/// What `records` say of running `config` on problem `name` with `options`
/// (see [`solve_options`]).
pub fn prior(records: &[Record], name: &str, config: &Config, options: &SolveOptions) -> Prior {
    let now = RunOptions::of(options);
    let Some(r) = records
        .iter()
        .find(|r| r.problem == name && r.config == config.name)
    else {
        return Prior::New;
    };
    match &r.options {
        Some(o) if *o == now => Prior::Done,
        Some(o) => Prior::Differs(o.differences(&now)),
        None => Prior::Differs(vec!["options not recorded (an older itags)".to_string()]),
    }
}

impl Record {
    /// Appends this record to a results file as one line, in one `write`
    /// call: a signal or a kill leaves the line whole or absent, never torn
    /// (a file opened for appending gets the whole line at its end).
    pub fn append_to(&self, out: &mut impl std::io::Write) -> std::io::Result<()> {
        let mut line = serde_json::to_string(self).expect("records serialise");
        line.push('\n');
        let written = out.write(line.as_bytes())?;
        if written < line.len() {
            // A short write (a full disk, say): the rest follows.
            out.write_all(&line.as_bytes()[written..])?;
        }
        out.flush()
    }
}

/// A results file read: its records, the lines that are not records, and
/// where a damaged last line begins.
#[derive(Clone, Debug, PartialEq)]
pub struct Results {
    /// The records, in file order.
    pub records: Vec<Record>,
    /// The lines that are not records: line number (from 1), text, why.
    pub damaged: Vec<(usize, String, String)>,
    /// The length of the text without a damaged last line (a run cut short
    /// as it wrote): what to keep when resuming.
    pub whole: usize,
}

/// Reads a results file's text (JSON lines); blank lines are skipped.
///
/// ```
/// let r = itags::experiment::read_results("{\"problem\": \"torn");
/// assert!(r.records.is_empty());
/// assert_eq!((r.damaged.len(), r.whole), (1, 0));
/// ```
pub fn read_results(text: &str) -> Results {
    let mut out = Results {
        records: Vec::new(),
        damaged: Vec::new(),
        whole: text.len(),
    };
    let mut start = 0;
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    for (i, line) in lines.iter().enumerate() {
        let last = i + 1 == lines.len();
        let body = line.trim_end();
        if !body.is_empty() {
            match serde_json::from_str::<Record>(body) {
                // A whole record whose end of line is missing is kept.
                Ok(r) => out.records.push(r),
                Err(e) => {
                    out.damaged.push((i + 1, body.to_string(), e.to_string()));
                    if last {
                        out.whole = start;
                    }
                }
            }
        }
        start += line.len();
    }
    out
}

/// Limits every run of an experiment gets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunLimits {
    /// Wall time of each run.
    pub time: Duration,
    /// Open-list nodes.
    pub open: u64,
    /// Bytes the search may hold (see [`SolveOptions::memory_limit`]).
    pub memory: Option<u64>,
    /// Time to keep improving each first solution (see
    /// [`SolveOptions::improve`]); None: the problem's `solver.improve`.
    pub improve: Option<Duration>,
}

/// The solver options of a run of `config` on `problem` under `limits`:
/// the problem's own, overridden by the configuration and the limits.
pub fn solve_options(
    problem: &Problem,
    config: &Config,
    limits: RunLimits,
    seed: u64,
) -> SolveOptions {
    let options = SolveOptions {
        algorithm: config.algorithm,
        alpha: config.alpha,
        seed,
        time_limit: Some(limits.time),
        open_limit: Some(limits.open),
        memory_limit: limits.memory,
        ..SolveOptions::from_problem(problem)
    };
    SolveOptions {
        improve: limits.improve.or(options.improve),
        ..options
    }
}

/// Solves `problem` (named `name`) with `config` under `limits`.
pub fn run(name: &str, problem: &Problem, config: &Config, limits: RunLimits, seed: u64) -> Record {
    let options = solve_options(problem, config, limits, seed);
    let recorded = RunOptions::of(&options);
    let outcome = Solver::new(problem, options).solve();
    let s = &outcome.stats;
    Record {
        problem: name.to_string(),
        config: config.name.clone(),
        algorithm: config.algorithm,
        alpha: config.alpha,
        options: Some(recorded),
        status: outcome.status,
        makespan: outcome.solution.makespan,
        lower_bound: Some(s.lower_bound),
        reason: outcome.reason.clone(),
        robots: problem.robots().len(),
        tasks: problem.tasks().len(),
        seconds: s.seconds,
        allocation_seconds: s.allocation_seconds,
        scheduling_seconds: s.scheduling_seconds,
        motion_seconds: s.motion_seconds,
        nodes_expanded: s.expanded,
        nodes_generated: s.generated,
        nodes_evaluated: s.evaluated,
        nodes_pruned: s.pruned_motion,
        tasks_allocated: s.tasks_allocated,
        tasks_completed: s.tasks_completed,
    }
}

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
    use crate::render::chart::{bar_chart, box_plot, log_box_plot, Series};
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

    /// A writer that keeps each `write` call's bytes apart.
    #[derive(Default)]
    struct Calls(Vec<Vec<u8>>);

    impl std::io::Write for Calls {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            self.0.push(buf.to_vec());
            Ok(buf.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn results_set_a_torn_last_line_aside_and_keep_a_whole_one() {
        let line = |r: &Record| serde_json::to_string(r).unwrap();
        let (a, b) = (
            record("x", "p-1", "solved", 3, 3),
            record("y", "p-1", "solved", 3, 3),
        );
        let text = format!("{}\n\n{{oops\n{}\n{}", line(&a), line(&b), &line(&a)[..20]);
        let r = read_results(&text);
        assert_eq!(r.records, [a.clone(), b.clone()]);
        assert_eq!(r.damaged.iter().map(|d| d.0).collect::<Vec<_>>(), [3, 5]);
        assert_eq!(&text[r.whole..], &line(&a)[..20]);
        // A whole record without its end of line is kept.
        let r = read_results(&format!("{}\n{}", line(&a), line(&b)));
        assert_eq!((r.records.len(), r.damaged.len()), (2, 0));
        assert_eq!(r.whole, line(&a).len() + 1 + line(&b).len());
    }

    #[test]
    fn a_run_is_done_only_with_the_same_options() {
        let file = crate::domain::random::RandomProblem::default().generate(1);
        let (p, _) = Problem::from_file(&file, None).unwrap();
        let config = Config::new(Algorithm::Itags, 0.5);
        let limits = RunLimits {
            time: Duration::from_secs(30),
            open: 1000,
            memory: None,
            improve: None,
        };
        let options = solve_options(&p, &config, limits, 0);
        let mut r = record("itags-a0.5", "p-1", "solved", 3, 3);
        assert_eq!(prior(&[r.clone()], "p-2", &config, &options), Prior::New);
        assert!(matches!(
            prior(&[r.clone()], "p-1", &config, &options),
            Prior::Differs(_)
        ));
        r.options = Some(RunOptions::of(&options));
        assert_eq!(prior(&[r.clone()], "p-1", &config, &options), Prior::Done);
        let later = solve_options(
            &p,
            &config,
            RunLimits {
                time: Duration::from_secs(5),
                ..limits
            },
            7,
        );
        assert_eq!(
            prior(&[r], "p-1", &config, &later),
            Prior::Differs(vec![
                "seed 0 (now 7)".into(),
                "time_limit 30.0 (now 5.0)".into()
            ])
        );
    }

    #[test]
    fn a_record_is_appended_as_one_whole_line_in_one_write() {
        let r = record("itags-a0.5", "p-1", "solved", 3, 3);
        let mut calls = Calls::default();
        r.append_to(&mut calls).unwrap();
        r.append_to(&mut calls).unwrap();
        assert_eq!(calls.0.len(), 2, "one write per record");
        let line = String::from_utf8(calls.0[0].clone()).unwrap();
        assert_eq!(line.matches('\n').count(), 1);
        assert!(line.ends_with('\n'));
        let back: Record = serde_json::from_str(line.trim_end()).unwrap();
        assert_eq!(back, r);
    }

    fn record(config: &str, problem: &str, status: &str, allocated: u64, completed: u64) -> Record {
        Record {
            problem: problem.into(),
            config: config.into(),
            algorithm: Algorithm::Itags,
            alpha: 0.5,
            options: None,
            status: status.parse().unwrap(),
            makespan: (status == "solved").then_some(100.0),
            lower_bound: None,
            reason: None,
            robots: 2,
            tasks: 3,
            seconds: 1.0,
            allocation_seconds: 1.0,
            scheduling_seconds: 0.0,
            motion_seconds: 0.25,
            nodes_expanded: 0,
            nodes_generated: 0,
            nodes_evaluated: 0,
            nodes_pruned: 0,
            tasks_allocated: allocated,
            tasks_completed: completed,
        }
    }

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
