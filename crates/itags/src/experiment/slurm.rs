//! Slurm job arrays for an experiment: one array task per shard (see
//! [`shards`](super::shards)), each writing its own results file, and a
//! merge job that runs once every shard is done.

use std::fmt::Write;
use std::time::Duration;

/// What the scripts run and ask of the cluster.
#[derive(Clone, Debug, PartialEq)]
pub struct SlurmPlan {
    /// The `itags` binary the jobs run (an absolute path on a file system
    /// the nodes share).
    pub itags: String,
    /// The arguments of `itags experiment` that every shard takes (the
    /// suite, `--problems`, limits, configurations), without `-o` and
    /// `--shard`.
    pub arguments: Vec<String>,
    /// The folder of the scripts, the shards' results and the logs
    /// (absolute).
    pub dir: String,
    /// The merged results file (absolute).
    pub output: String,
    /// The job name.
    pub name: String,
    /// The number of shards (array tasks).
    pub shards: usize,
    /// How many array tasks may run at once.
    pub max_running: usize,
    /// The most runs of any shard.
    pub runs_per_shard: usize,
    /// Each run's time limit.
    pub time_limit: Duration,
    /// Each run's memory limit, bytes, and how many runs go at once.
    pub memory_limit: u64,
    /// Runs at a time in each shard.
    pub jobs: usize,
}

/// A shell word: quoted when it holds anything but plain characters.
fn quoted(word: &str) -> String {
    let plain = |c: char| c.is_ascii_alphanumeric() || "-_./:=+,%@".contains(c);
    if !word.is_empty() && word.chars().all(plain) {
        word.to_string()
    } else {
        format!("'{}'", word.replace('\'', "'\\''"))
    }
}

/// `HH:MM:SS`, rounded up to a whole minute.
fn clock(d: Duration) -> String {
    let minutes = d.as_secs().div_ceil(60);
    format!("{:02}:{:02}:00", minutes / 60, minutes % 60)
}

impl SlurmPlan {
    /// An array task's wall time: its runs one after another at their time
    /// limit (spread over `jobs`), a fifth more for loading and planning,
    /// and five minutes.
    pub fn task_time(&self) -> Duration {
        let rounds = self.runs_per_shard.div_ceil(self.jobs.max(1)) as f64;
        Duration::from_secs_f64(rounds * self.time_limit.as_secs_f64() * 1.2 + 300.0)
    }

    /// An array task's memory, MiB: the search limit of each run at once,
    /// and 1 GiB for the rest of the process.
    pub fn task_memory_mib(&self) -> u64 {
        (self.memory_limit / (1 << 20)) * self.jobs.max(1) as u64 + 1024
    }

    /// The scripts, by file name: `array.sbatch` (the shards),
    /// `merge.sbatch` (their results into the output) and `submit.sh`
    /// (both, the merge after the whole array has succeeded).
    ///
    /// ```
    /// use itags::experiment::SlurmPlan;
    /// let plan = SlurmPlan {
    ///     itags: "/opt/itags".into(), arguments: vec!["alpha".into(), "--problems".into(), "/data/p".into()],
    ///     dir: "/data/run".into(), output: "/data/alpha.jsonl".into(), name: "itags-alpha".into(),
    ///     shards: 8, max_running: 4, runs_per_shard: 66, time_limit: std::time::Duration::from_secs(60),
    ///     memory_limit: 2 << 30, jobs: 1,
    /// };
    /// let scripts = plan.scripts();
    /// let array = &scripts[0].1;
    /// assert!(array.contains("#SBATCH --array=1-8%4\n"));
    /// // 66 runs x 60 s x 1.2 + 5 min = 84.2 min, rounded up.
    /// assert!(array.contains("#SBATCH --time=01:25:00\n"));
    /// assert!(array.contains("--shard \"$SLURM_ARRAY_TASK_ID/8\""));
    /// ```
    pub fn scripts(&self) -> Vec<(&'static str, String)> {
        let results = format!("{}/results", self.dir);
        let logs = format!("{}/logs", self.dir);
        let mut array = String::new();
        let _ = writeln!(array, "#!/bin/bash");
        let _ = writeln!(
            array,
            "# Written by `itags experiment --slurm`: one array task per shard of the experiment."
        );
        let _ = writeln!(array, "#SBATCH --job-name={}", self.name);
        let _ = writeln!(
            array,
            "#SBATCH --array=1-{}%{}",
            self.shards,
            self.max_running.max(1)
        );
        let _ = writeln!(array, "#SBATCH --time={}", clock(self.task_time()));
        let _ = writeln!(array, "#SBATCH --mem={}M", self.task_memory_mib());
        let _ = writeln!(array, "#SBATCH --cpus-per-task={}", self.jobs.max(1));
        let _ = writeln!(array, "#SBATCH --output={logs}/shard-%a.log");
        let _ = writeln!(array, "set -euo pipefail");
        let args: Vec<String> = self.arguments.iter().map(|a| quoted(a)).collect();
        let _ = writeln!(
            array,
            "exec {} experiment {} -o {}/shard-\"$SLURM_ARRAY_TASK_ID\".jsonl --shard \"$SLURM_ARRAY_TASK_ID/{}\"",
            quoted(&self.itags),
            args.join(" "),
            quoted(&results),
            self.shards
        );
        let mut merge = String::new();
        let _ = writeln!(merge, "#!/bin/bash");
        let _ = writeln!(
            merge,
            "# Written by `itags experiment --slurm`: the shards' results as one file."
        );
        let _ = writeln!(merge, "#SBATCH --job-name={}-merge", self.name);
        let _ = writeln!(merge, "#SBATCH --time=00:15:00");
        let _ = writeln!(merge, "#SBATCH --mem=2048M");
        let _ = writeln!(merge, "#SBATCH --output={logs}/merge.log");
        let _ = writeln!(merge, "set -euo pipefail");
        let _ = writeln!(
            merge,
            "exec {} experiment merge {}/shard-*.jsonl -o {}",
            quoted(&self.itags),
            quoted(&results),
            quoted(&self.output)
        );
        let mut submit = String::new();
        let _ = writeln!(submit, "#!/bin/bash");
        let _ = writeln!(
            submit,
            "# Submits the shards as a job array, then the merge once all of them succeed."
        );
        let _ = writeln!(submit, "set -euo pipefail");
        let _ = writeln!(submit, "cd {}", quoted(&self.dir));
        let _ = writeln!(submit, "array=$(sbatch --parsable array.sbatch)");
        let _ = writeln!(submit, "array=${{array%%;*}}");
        let _ = writeln!(
            submit,
            "merge=$(sbatch --parsable --dependency=afterok:\"$array\" merge.sbatch)"
        );
        let _ = writeln!(
            submit,
            "echo \"submitted: shards as job $array, the merge as job $merge (after them)\""
        );
        vec![
            ("array.sbatch", array),
            ("merge.sbatch", merge),
            ("submit.sh", submit),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_are_quoted_for_the_shell_only_when_needed() {
        assert_eq!(quoted("/data/p-1"), "/data/p-1");
        assert_eq!(quoted("my problems"), "'my problems'");
        assert_eq!(quoted("it's"), "'it'\\''s'");
        assert_eq!(quoted(""), "''");
    }

    #[test]
    fn time_and_memory_follow_the_limits() {
        let plan = SlurmPlan {
            itags: "/x/itags".into(),
            arguments: vec![],
            dir: "/d".into(),
            output: "/o.jsonl".into(),
            name: "n".into(),
            shards: 3,
            max_running: 3,
            runs_per_shard: 10,
            time_limit: Duration::from_secs(30),
            memory_limit: 4 << 30,
            jobs: 2,
        };
        // 5 rounds of 30 s, x 1.2, + 300 s = 480 s = 8 min.
        assert_eq!(clock(plan.task_time()), "00:08:00");
        assert_eq!(plan.task_memory_mib(), 2 * 4096 + 1024);
        assert_eq!(clock(Duration::from_secs(3601)), "01:01:00");
    }
}
