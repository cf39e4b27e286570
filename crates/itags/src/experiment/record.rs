//! The results file: one [`Record`] per run, the options it ran with, and
//! reading a file that a kill or a full disk may have left damaged.

use serde::{Deserialize, Serialize};

use crate::solve::{Algorithm, PlannerKind, SolveOptions, Status};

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

/// What `recorded`, the results file's record of a run (if any), says of
/// running it with `options` (see [`solve_options`](super::solve_options)).
pub fn prior(recorded: Option<&Record>, options: &SolveOptions) -> Prior {
    let now = RunOptions::of(options);
    let Some(r) = recorded else {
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

/// A line of a results file that is not a record.
#[derive(Clone, Debug, PartialEq)]
pub struct Damaged {
    /// The file's name, as given to [`read_results`].
    pub file: String,
    /// Its line number, from 1.
    pub line: usize,
    /// The line.
    pub text: String,
    /// Why it is not a record.
    pub why: String,
}

/// A results file read: its records, the lines that are not records, and
/// where a damaged last line begins.
#[derive(Clone, Debug, PartialEq)]
pub struct Results {
    /// The records, in file order.
    pub records: Vec<Record>,
    /// Where each record is: the file's name and the line number (from 1).
    pub lines: Vec<(String, usize)>,
    /// The lines that are not records.
    pub damaged: Vec<Damaged>,
    /// The length of the text without a damaged last line (a run cut short
    /// as it wrote): what to keep when resuming.
    pub whole: usize,
}

/// Reads the text of the results file `name` (JSON lines); blank lines are
/// skipped.
///
/// ```
/// let r = itags::experiment::read_results("r.jsonl", "{\"problem\": \"torn");
/// assert!(r.records.is_empty());
/// assert_eq!((r.damaged.len(), r.whole), (1, 0));
/// ```
pub fn read_results(name: &str, text: &str) -> Results {
    let mut out = Results {
        records: Vec::new(),
        lines: Vec::new(),
        damaged: Vec::new(),
        whole: text.len(),
    };
    let mut start = 0;
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    for (i, line) in lines.iter().enumerate() {
        let body = line.trim_end();
        if !body.is_empty() {
            match serde_json::from_str::<Record>(body) {
                // A whole record whose end of line is missing is kept.
                Ok(r) => {
                    out.records.push(r);
                    out.lines.push((name.to_string(), i + 1));
                }
                Err(e) => {
                    out.damaged.push(Damaged {
                        file: name.to_string(),
                        line: i + 1,
                        text: body.to_string(),
                        why: e.to_string(),
                    });
                    if i + 1 == lines.len() {
                        out.whole = start;
                    }
                }
            }
        }
        start += line.len();
    }
    out
}

/// The records of several results files (shards of one experiment, say)
/// as one: a record found twice exactly is kept once; two different
/// records of one (problem, configuration) are a conflict, named in the
/// error (`p-1 itags-a0.5: a.jsonl:3 and b.jsonl:7 differ`). `files` holds
/// each file's name and text; records keep file order.
///
/// ```
/// use itags::experiment::merge;
/// let line = r#"{"problem":"p","config":"c","algorithm":"itags","alpha":0.5,"status":"solved","robots":1,"tasks":1,"seconds":1.0,"allocation_seconds":0.5,"scheduling_seconds":0.5,"motion_seconds":0.0,"nodes_expanded":1,"nodes_generated":1,"nodes_evaluated":1,"nodes_pruned":0}"#;
/// let a = format!("{line}\n");
/// assert_eq!(merge(&[("a", &a), ("b", &a)]).unwrap().records.len(), 1);
/// let other = a.replace(r#""seconds":1.0"#, r#""seconds":2.0"#);
/// assert!(merge(&[("a", &a), ("b", &other)]).unwrap_err().to_string().contains("p c: a:1 and b:1 differ"));
/// ```
pub fn merge(files: &[(&str, &str)]) -> Result<Results, Conflicts> {
    let mut out = Results {
        records: Vec::new(),
        lines: Vec::new(),
        damaged: Vec::new(),
        whole: 0,
    };
    // Where each (problem, configuration) was first kept.
    let mut seen: std::collections::HashMap<(String, String), usize> =
        std::collections::HashMap::new();
    let mut conflicts = Vec::new();
    for (name, text) in files {
        let read = read_results(name, text);
        for (r, (file, line)) in read.records.into_iter().zip(read.lines) {
            let key = (r.problem.clone(), r.config.clone());
            match seen.get(&key) {
                None => {
                    seen.insert(key, out.records.len());
                    out.records.push(r);
                    out.lines.push((file, line));
                }
                Some(&at) if out.records[at] == r => {}
                Some(&at) => conflicts.push(format!(
                    "{} {}: {}:{} and {file}:{line} differ",
                    key.0, key.1, out.lines[at].0, out.lines[at].1
                )),
            }
        }
        out.damaged.extend(read.damaged);
    }
    match conflicts.is_empty() {
        true => Ok(out),
        false => Err(Conflicts(conflicts)),
    }
}

/// Runs that several files record differently, one line each
/// (`problem configuration: a:3 and b:7 differ`): a merge keeps none.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{} conflicting records ({}{}); keep one of each", .0.len(), .0[0], if .0.len() > 1 { ", ..." } else { "" })]
pub struct Conflicts(pub Vec<String>);

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::experiment::{Config, RunLimits, solve_options};
    use crate::problem::Problem;
    use std::time::Duration;

    pub(crate) fn record(
        config: &str,
        problem: &str,
        status: &str,
        allocated: u64,
        completed: u64,
    ) -> Record {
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
        let r = read_results("r", &text);
        assert_eq!(r.records, [a.clone(), b.clone()]);
        assert_eq!(r.damaged.iter().map(|d| d.line).collect::<Vec<_>>(), [3, 5]);
        assert_eq!(&text[r.whole..], &line(&a)[..20]);
        // A whole record without its end of line is kept.
        let r = read_results("r", &format!("{}\n{}", line(&a), line(&b)));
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
        assert_eq!(prior(None, &options), Prior::New);
        assert!(matches!(prior(Some(&r), &options), Prior::Differs(_)));
        r.options = Some(RunOptions::of(&options));
        assert_eq!(prior(Some(&r), &options), Prior::Done);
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
            prior(Some(&r), &later),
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
}
