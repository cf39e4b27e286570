//! An experiment's plan: the problems of a folder, the configurations, the
//! runs in their fixed order, which of them one shard does, which a results
//! file already holds, and the arguments a cluster's shards are given. The
//! front ends keep only how runs are carried out (a pool, a progress bar,
//! signals).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::Duration;

use super::{Config, Prior, Record, RunLimits, SlurmPlan, Suite, prior, shards, solve_options};
use crate::problem::{Problem, Report};

/// Every run of an experiment: each problem with each configuration, under
/// the same limits and seed.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The suite whose configurations come first.
    pub suite: Suite,
    /// The configurations given besides the suite's.
    pub extra: Vec<Config>,
    /// The suite's configurations, then the extra ones.
    pub configs: Vec<Config>,
    /// The folder the problems were read from.
    pub dir: PathBuf,
    /// Each problem with its name (its file's stem), in file name order.
    pub problems: Vec<(String, Problem)>,
    /// Limits of every run.
    pub limits: RunLimits,
    /// The seed of every run.
    pub seed: u64,
    /// Runs at a time.
    pub jobs: usize,
    /// `(k, n)`: only the runs of shard k (from 0) of n.
    pub shard: Option<(usize, usize)>,
}

/// A warning that several problems of the folder share (a generator's
/// unused trait), said once.
#[derive(Clone, Debug, PartialEq)]
pub struct SharedWarning {
    /// The warning, in words.
    pub text: String,
    /// The first file that has it.
    pub first: PathBuf,
    /// How many files have it.
    pub files: usize,
}

/// Why there is no plan.
#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    /// Neither the suite nor the extra configurations give one.
    #[error("no configuration: give a suite or a configuration of your own")]
    NoConfiguration,
    /// The problems' folder cannot be listed.
    #[error("cannot read {}: {source}", dir.display())]
    Folder {
        /// The folder.
        dir: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// The folder has no `*.json` file.
    #[error("no problem files (*.json) in {}", .0.display())]
    NoProblems(PathBuf),
    /// A problem file does not validate.
    #[error("{} is not a valid problem", file.display())]
    Invalid {
        /// The file.
        file: PathBuf,
        /// Its errors.
        report: Report,
    },
}

/// What a results file leaves to do of a plan (or of its shard).
#[derive(Clone, Debug, PartialEq)]
pub struct Todo<'a> {
    /// The runs to do: (problem index, configuration), in order.
    pub runs: Vec<(usize, &'a Config)>,
    /// Runs the file already has, with the same options.
    pub done: usize,
    /// Runs of this shard (all runs without one).
    pub share: usize,
}

/// Runs a results file has with other options than the plan's: one line
/// each, `problem configuration: what differs`. They are not mixed in.
#[derive(Clone, Debug, PartialEq)]
pub struct Differs(pub Vec<String>);

/// Where `--slurm` writes a job array, and how it is cut.
#[derive(Clone, Debug, PartialEq)]
pub struct Cluster {
    /// The folder of the scripts, results and logs.
    pub dir: PathBuf,
    /// Array tasks.
    pub shards: usize,
    /// Array tasks at once.
    pub max_running: usize,
}

impl Plan {
    /// The plan of `suite` and `extra` over the problems in `dir` (every
    /// `*.json`, which must all validate), with the warnings they share.
    pub fn new(
        suite: Suite,
        extra: Vec<Config>,
        dir: &Path,
        (limits, seed, jobs): (RunLimits, u64, usize),
        shard: Option<(usize, usize)>,
    ) -> Result<(Plan, Vec<SharedWarning>), PlanError> {
        let configs: Vec<Config> = suite.configs().into_iter().chain(extra.clone()).collect();
        if configs.is_empty() {
            return Err(PlanError::NoConfiguration);
        }
        let (problems, warnings) = load_problems(dir)?;
        let plan = Plan {
            suite,
            extra,
            configs,
            dir: dir.to_path_buf(),
            problems,
            limits,
            seed,
            jobs,
            shard,
        };
        Ok((plan, warnings))
    }

    /// Every run, in the fixed order: by problem, then configuration.
    pub fn runs(&self) -> Vec<(usize, &Config)> {
        (0..self.problems.len())
            .flat_map(|i| self.configs.iter().map(move |c| (i, c)))
            .collect()
    }

    /// Each run's cost for sharding, in [`Plan::runs`] order: its
    /// problem's robots x tasks.
    pub fn costs(&self) -> Vec<f64> {
        self.runs()
            .iter()
            .map(|&(i, _)| {
                let p = &self.problems[i].1;
                (p.robots().len() * p.tasks().len()) as f64
            })
            .collect()
    }

    /// What `records` (a results file) leaves to do of this plan's shard;
    /// [`Differs`] when it has some of them with other options (the first
    /// record of a run is the one compared).
    pub fn todo(&self, records: &[Record]) -> Result<Todo<'_>, Differs> {
        let recorded: HashMap<(&str, &str), &Record> = records
            .iter()
            .rev()
            .map(|r| ((r.problem.as_str(), r.config.as_str()), r))
            .collect();
        let all = self.runs();
        let mine: Vec<bool> = match self.shard {
            None => vec![true; all.len()],
            Some((k, n)) => shards(&self.costs(), n)
                .into_iter()
                .map(|s| s == k)
                .collect(),
        };
        let mut todo = Todo {
            runs: Vec::new(),
            done: 0,
            share: 0,
        };
        let mut differ = Vec::new();
        for (&(i, c), _) in all.iter().zip(&mine).filter(|&(_, &m)| m) {
            todo.share += 1;
            let (name, problem) = &self.problems[i];
            let options = solve_options(problem, c, self.limits, self.seed);
            let recorded = recorded.get(&(name.as_str(), c.name.as_str())).copied();
            match prior(recorded, &options) {
                Prior::New => todo.runs.push((i, c)),
                Prior::Done => todo.done += 1,
                Prior::Differs(what) => {
                    differ.push(format!("{name} {}: {}", c.name, what.join(", ")))
                }
            }
        }
        match differ.is_empty() {
            true => Ok(todo),
            false => Err(Differs(differ)),
        }
    }

    /// The arguments of `itags experiment` every shard of a cluster run is
    /// given: this plan's suite, folder, configurations, limits and seed,
    /// `progress` and, when not the default, `max_file_size`.
    pub fn shard_arguments(&self, progress: Duration, max_file_size: u64) -> Vec<String> {
        let mut out = vec![
            self.suite.to_string(),
            "--problems".to_string(),
            absolute(&self.dir),
        ];
        for c in &self.extra {
            out.extend(["--config".to_string(), c.text()]);
        }
        let seconds = |d: Duration| d.as_secs_f64().to_string();
        let memory = self
            .limits
            .memory
            .unwrap_or(crate::solve::DEFAULT_MEMORY_LIMIT);
        for (flag, value) in [
            ("--time-limit", seconds(self.limits.time)),
            ("--open-limit", self.limits.open.to_string()),
            ("--memory-limit", memory.to_string()),
            ("--jobs", self.jobs.to_string()),
            ("--seed", self.seed.to_string()),
            ("--progress", seconds(progress)),
        ] {
            out.extend([flag.to_string(), value]);
        }
        if let Some(i) = self.limits.improve {
            out.extend(["--improve".to_string(), seconds(i)]);
        }
        if max_file_size != crate::files::DEFAULT_MAX_FILE_SIZE {
            out.extend(["--max-file-size".to_string(), max_file_size.to_string()]);
        }
        out
    }

    /// The Slurm job array of this plan on `cluster`, running `itags` (the
    /// binary's path) and merging into `output`; `progress` and
    /// `max_file_size` as in [`Plan::shard_arguments`].
    pub fn slurm(
        &self,
        cluster: &Cluster,
        itags: String,
        output: &Path,
        (progress, max_file_size): (Duration, u64),
    ) -> SlurmPlan {
        let costs = self.costs();
        let n = cluster.shards.min(costs.len().max(1));
        let mut per_shard = vec![0usize; n];
        for s in shards(&costs, n) {
            per_shard[s] += 1;
        }
        SlurmPlan {
            itags,
            arguments: self.shard_arguments(progress, max_file_size),
            dir: absolute(&cluster.dir),
            output: absolute(output),
            name: format!("itags-{}", self.suite),
            shards: n,
            max_running: cluster.max_running.min(n),
            runs_per_shard: per_shard.iter().copied().max().unwrap_or(0),
            time_limit: self.limits.time,
            memory_limit: self.limits.memory.unwrap_or(2 << 30),
            jobs: self.jobs,
        }
    }
}

/// Problems with their names.
type Named = Vec<(String, Problem)>;

/// `path` made absolute (as it is when that fails), for scripts that run
/// elsewhere.
fn absolute(path: &Path) -> String {
    std::path::absolute(path)
        .unwrap_or_else(|_| path.to_path_buf())
        .display()
        .to_string()
}

/// Every `*.json` of `dir`, in file name order, validated and named by
/// its stem, with the warnings they share (each said once).
fn load_problems(dir: &Path) -> Result<(Named, Vec<SharedWarning>), PlanError> {
    let entries = std::fs::read_dir(dir).map_err(|source| PlanError::Folder {
        dir: dir.to_path_buf(),
        source,
    })?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(PlanError::NoProblems(dir.to_path_buf()));
    }
    let (mut problems, mut warned) = (Vec::new(), Vec::<SharedWarning>::new());
    for file in files {
        let (problem, warnings) = Problem::load(&file).map_err(|report| PlanError::Invalid {
            file: file.clone(),
            report,
        })?;
        for w in &warnings {
            let text = w.to_string();
            match warned.iter_mut().find(|s| s.text == text) {
                Some(seen) => seen.files += 1,
                None => warned.push(SharedWarning {
                    text,
                    first: file.clone(),
                    files: 1,
                }),
            }
        }
        let name = file.file_stem().unwrap_or_default().to_string_lossy();
        problems.push((name.to_string(), problem));
    }
    Ok((problems, warned))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::icra2021::Icra2021;
    use crate::solve::Algorithm;

    /// A folder of three small generated problems (a, b, c: 3 robots and
    /// 4, 5, 6 tasks) and a file that is not a problem.
    fn folder(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("itags-plan-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        for (name, tasks) in [("b", 5), ("a", 4), ("c", 6)] {
            let file = Icra2021 {
                robots: 3..=3,
                tasks: tasks..=tasks,
                ..Icra2021::default()
            }
            .generate(tasks as u64);
            let text = crate::problem::to_pretty_json(&file);
            std::fs::write(dir.join(format!("{name}.json")), text).unwrap();
        }
        std::fs::write(dir.join("notes.txt"), "not a problem").unwrap();
        dir
    }

    fn limits() -> RunLimits {
        RunLimits {
            time: Duration::from_secs(2),
            ..RunLimits::default()
        }
    }

    fn planned(dir: &Path, shard: Option<(usize, usize)>) -> Plan {
        let extra = vec![Config::parse("itags:0.25").unwrap()];
        Plan::new(Suite::Sequential, extra, dir, (limits(), 7, 2), shard)
            .unwrap()
            .0
    }

    /// Runs by problem (in file name order), then configuration (the
    /// suite's, then the extra); each costs its problem's robots x tasks.
    #[test]
    fn runs_come_in_a_fixed_order_with_their_costs() {
        let dir = folder("order");
        let plan = planned(&dir, None);
        let names: Vec<(&str, &str)> = plan
            .runs()
            .iter()
            .map(|&(i, c)| (plan.problems[i].0.as_str(), c.name.as_str()))
            .collect();
        let configs = ["itags-a0.5", "sequential", "itags-a0.25"];
        let expected: Vec<(&str, &str)> = ["a", "b", "c"]
            .iter()
            .flat_map(|p| configs.iter().map(move |c| (*p, *c)))
            .collect();
        assert_eq!(names, expected);
        let costs = plan.costs();
        assert_eq!(&costs[..4], &[12.0, 12.0, 12.0, 15.0]);
        assert_eq!(costs[8], 18.0);
        std::fs::remove_dir_all(dir).unwrap();
    }

    /// A results file's runs with the same options are done, the rest to
    /// do; one recorded with other options (another seed) is named, not
    /// mixed in; the shards share the runs out, each once.
    #[test]
    fn what_is_left_to_do_and_which_shard_does_it() {
        let dir = folder("todo");
        let plan = planned(&dir, None);
        let all = plan.runs();
        let fresh = plan.todo(&[]).unwrap();
        assert_eq!((fresh.runs.len(), fresh.done, fresh.share), (9, 0, 9));
        let (i, c) = all[4];
        let (name, problem) = &plan.problems[i];
        let record = super::super::run(name, problem, c, (plan.limits, plan.seed), None);
        let left = plan.todo(std::slice::from_ref(&record)).unwrap();
        assert_eq!((left.runs.len(), left.done), (8, 1));
        assert!(!left.runs.contains(&(i, c)));
        let other = super::super::run(name, problem, c, (plan.limits, 8), None);
        let Err(Differs(differ)) = plan.todo(&[other]) else {
            panic!("a run with another seed is not done");
        };
        assert_eq!(differ.len(), 1);
        assert!(differ[0].starts_with("b sequential: "), "{differ:?}");
        let mut seen = Vec::new();
        for k in 0..3 {
            let shard = planned(&dir, Some((k, 3)));
            let share = shard.todo(&[]).unwrap();
            assert_eq!(share.share, share.runs.len());
            assert!(share.share > 0, "shard {k} has nothing");
            seen.extend(share.runs.iter().map(|&(i, c)| (i, c.name.clone())));
        }
        seen.sort();
        let mut every: Vec<(usize, String)> =
            all.iter().map(|&(i, c)| (i, c.name.clone())).collect();
        every.sort();
        assert_eq!(seen, every);
        std::fs::remove_dir_all(dir).unwrap();
    }

    /// The shards are given the plan's own suite, folder, configurations,
    /// limits and seed; the file-size cap only when it is not the default.
    #[test]
    fn the_shards_arguments_are_the_plans() {
        let dir = folder("args");
        let mut plan = planned(&dir, None);
        plan.limits.improve = Some(Duration::from_millis(1500));
        let args =
            plan.shard_arguments(Duration::from_secs(30), crate::files::DEFAULT_MAX_FILE_SIZE);
        let folder = absolute(&dir);
        let expected = [
            "sequential",
            "--problems",
            &folder,
            "--config",
            "itags:0.25",
            "--time-limit",
            "2",
            "--open-limit",
            "2000000",
            "--memory-limit",
            "2147483648",
            "--jobs",
            "2",
            "--seed",
            "7",
            "--progress",
            "30",
            "--improve",
            "1.5",
        ];
        assert_eq!(args, expected);
        let capped = plan.shard_arguments(Duration::from_secs(30), 1000);
        assert_eq!(&capped[capped.len() - 2..], ["--max-file-size", "1000"]);
        std::fs::remove_dir_all(dir).unwrap();
    }

    /// No configuration, a folder that is not there, one without problems
    /// and one with a broken problem: each its own error.
    #[test]
    fn a_plan_that_cannot_be_made_says_why() {
        let dir = folder("errors");
        let make = |suite, extra: Vec<Config>, dir: &Path| {
            Plan::new(suite, extra, dir, (limits(), 0, 1), None).map(|_| ())
        };
        assert!(matches!(
            make(Suite::Custom, vec![], &dir),
            Err(PlanError::NoConfiguration)
        ));
        let one = vec![Config::new(Algorithm::Cfla2, 0.5)];
        assert!(matches!(make(Suite::Custom, one.clone(), &dir), Ok(())));
        let missing = dir.join("missing");
        assert!(matches!(
            make(Suite::Alpha, vec![], &missing),
            Err(PlanError::Folder { .. })
        ));
        std::fs::create_dir_all(&missing).unwrap();
        assert!(matches!(
            make(Suite::Alpha, vec![], &missing),
            Err(PlanError::NoProblems(_))
        ));
        std::fs::write(dir.join("d.json"), "{}").unwrap();
        match make(Suite::Alpha, vec![], &dir) {
            Err(PlanError::Invalid { file, .. }) => assert!(file.ends_with("d.json")),
            other => panic!("{other:?}"),
        }
        std::fs::remove_dir_all(dir).unwrap();
    }
}
