//! `experiment --shard K/N` and `report FILE...`: shards that together are
//! the whole experiment, and merging their files.

use crate::common;

use common::{itags, succeed};

use std::collections::BTreeSet;
use std::path::Path;
use std::process::Command;

/// The (problem, configuration, makespan) of every record in `path`.
fn runs(path: &Path) -> Vec<(String, String, String)> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).unwrap();
            (
                v["problem"].as_str().unwrap().to_string(),
                v["config"].as_str().unwrap().to_string(),
                v["makespan"].to_string(),
            )
        })
        .collect()
}

#[test]
fn three_shards_are_the_whole_experiment_and_merge_back() {
    let dir = std::env::temp_dir().join(format!("itags-cli-shards-{}", std::process::id()));
    let problems = dir.join("problems");
    common::generated(
        &problems,
        &["--count", "5", "--robots", "6..8", "--tasks", "12..20"],
    );
    let run = |out: &Path, shard: Option<&str>| match shard {
        Some(s) => two_alphas(&problems, out, &["--shard", s]),
        None => two_alphas(&problems, out, &[]),
    };
    let whole = dir.join("all.jsonl");
    run(&whole, None);
    let mut union = Vec::new();
    let parts: Vec<_> = (1..=3).map(|k| dir.join(format!("s{k}.jsonl"))).collect();
    for (k, part) in parts.iter().enumerate() {
        let said = run(part, Some(&format!("{}/3", k + 1)));
        assert!(said.contains(&format!("shard {} of 3", k + 1)), "{said}");
        let mine = runs(part);
        assert!(!mine.is_empty(), "every shard of 10 runs has some");
        union.extend(mine);
    }
    // Disjoint, and together the unsharded run, with the same answers.
    let as_set: BTreeSet<_> = union.iter().cloned().collect();
    assert_eq!(as_set.len(), union.len(), "a run in two shards");
    assert_eq!(as_set, runs(&whole).into_iter().collect::<BTreeSet<_>>());
    // The report of the three files has the whole run's first table.
    let report = |files: &[&Path]| {
        let mut c = itags();
        c.arg("report").args(files);
        c.output().unwrap()
    };
    let first_table = |o: &std::process::Output| {
        let text = String::from_utf8_lossy(&o.stdout).to_string();
        text.split("\n\n").next().unwrap().to_string()
    };
    let merged = report(&[&parts[0], &parts[1], &parts[2]]);
    assert!(
        merged.status.success(),
        "{}",
        String::from_utf8_lossy(&merged.stderr)
    );
    assert_eq!(first_table(&merged), first_table(&report(&[&whole])));
    assert!(first_table(&merged).contains("| itags-a0.5 | 5 |"));
    // `experiment merge` writes the three as one file: the whole run's
    // records, each once.
    let merged_file = dir.join("merged.jsonl");
    let m = itags()
        .args(["experiment", "merge"])
        .args(&parts)
        .arg("-o")
        .arg(&merged_file)
        .output()
        .unwrap();
    assert!(m.status.success(), "{}", String::from_utf8_lossy(&m.stderr));
    let back: BTreeSet<_> = runs(&merged_file).into_iter().collect();
    assert_eq!(back, as_set);
    assert_eq!(runs(&merged_file).len(), 10);
    let clash = itags()
        .args(["experiment", "merge"])
        .arg(&parts[0])
        .arg(&whole)
        .arg("-o")
        .arg(dir.join("clash.jsonl"))
        .output()
        .unwrap();
    assert_eq!(clash.status.code(), Some(1));
    // A file given twice is the same records; another run of the same
    // experiment is a conflict, named.
    assert!(report(&[&parts[0], &parts[0]]).status.success());
    let clash = report(&[&parts[0], &whole]);
    assert_eq!(clash.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&clash.stderr);
    assert!(
        stderr.contains("conflicting records") && stderr.contains("s1.jsonl:1"),
        "{stderr}"
    );
    let bad = itags()
        .args(["experiment", "alpha", "--shard", "4/3", "--problems"])
        .arg(&problems)
        .arg("-o")
        .arg(dir.join("x.jsonl"))
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    // Standard error is not a terminal here: progress lines instead of a
    // bar, at the interval asked.
    let logged = itags()
        .args([
            "experiment",
            "custom",
            "--config",
            "itags:0.5",
            "--progress",
            "0.001",
            "--problems",
        ])
        .arg(&problems)
        .arg("-o")
        .arg(dir.join("logged.jsonl"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&logged.stderr);
    assert!(
        stderr.contains("progress: ") && stderr.contains("/5 runs done ("),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn an_interrupt_says_how_many_runs_were_saved() {
    let dir = std::env::temp_dir().join(format!("itags-cli-interrupt-{}", std::process::id()));
    let problems = dir.join("problems");
    common::generated(&problems, &["--count", "20"]);
    let results = dir.join("r.jsonl");
    // Pure NSQ runs to its 0.5 s limit: 20 runs take 10 s.
    let child = itags()
        .args([
            "experiment",
            "custom",
            "--config",
            "itags:1",
            "--time-limit",
            "0.5",
            "--problems",
        ])
        .arg(&problems)
        .arg("-o")
        .arg(&results)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    while std::fs::read_to_string(&results).map_or(0, |t| t.lines().count()) < 2 {
        assert!(start.elapsed().as_secs() < 60, "no record written");
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130));
    let stderr = String::from_utf8_lossy(&out.stderr);
    let saved = std::fs::read_to_string(&results).unwrap().lines().count();
    assert!(saved < 20, "the run ended before the interrupt");
    assert!(
        stderr.contains(&format!("interrupted: {saved} of 20 runs saved in")),
        "{stderr}"
    );
    // A custom experiment without the default baseline: the report compares
    // with its first configuration, and says so.
    let report = itags().arg("report").arg(&results).output().unwrap();
    assert!(report.status.success());
    assert!(String::from_utf8_lossy(&report.stderr).contains("comparing with itags-a1"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn slurm_scripts_run_as_shards_and_merge_to_the_whole_experiment() {
    let dir = std::env::temp_dir().join(format!("itags-cli-slurm-{}", std::process::id()));
    let problems = dir.join("problems");
    common::generated(
        &problems,
        &["--count", "6", "--robots", "6..8", "--tasks", "12..16"],
    );
    let experiment = |extra: &[&str], out: &Path| two_alphas(&problems, out, extra);
    let cluster = dir.join("cluster");
    let merged = dir.join("merged results.jsonl");
    let said = experiment(
        &[
            "--slurm",
            cluster.to_str().unwrap(),
            "--shards",
            "3",
            "--max-running",
            "2",
        ],
        &merged,
    );
    assert!(said.contains("3 shards of at most"), "{said}");
    assert!(!merged.exists(), "--slurm writes scripts and runs nothing");
    let array = std::fs::read_to_string(cluster.join("array.sbatch")).unwrap();
    assert!(array.contains("#SBATCH --array=1-3%2\n"), "{array}");
    // 12 runs in 3 shards of 4: 4 x 60 s x 1.2 + 300 s = 588 s, 10 min.
    assert!(array.contains("#SBATCH --time=00:10:00\n"), "{array}");
    assert!(array.contains("#SBATCH --mem=3072M\n"), "{array}");
    // The scripts run as Slurm would run them: each array task with its
    // id, then the merge.
    for k in 1..=3 {
        let o = Command::new("bash")
            .arg(cluster.join("array.sbatch"))
            .env("SLURM_ARRAY_TASK_ID", k.to_string())
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let o = Command::new("bash")
        .arg(cluster.join("merge.sbatch"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let local = dir.join("local.jsonl");
    experiment(&[], &local);
    let set = |p: &Path| runs(p).into_iter().collect::<BTreeSet<_>>();
    assert_eq!(runs(&merged).len(), 12);
    assert_eq!(set(&merged), set(&local));
    std::fs::remove_dir_all(&dir).ok();
}

/// `itags experiment custom --config itags:0.5 --config itags:0` on
/// `problems` into `out`, with `extra` arguments, which must succeed; what
/// it said on standard error.
fn two_alphas(problems: &Path, out: &Path, extra: &[&str]) -> String {
    let o = succeed(
        itags()
            .args([
                "experiment",
                "custom",
                "--config",
                "itags:0.5",
                "--config",
                "itags:0",
            ])
            .arg("--problems")
            .arg(problems)
            .arg("-o")
            .arg(out)
            .args(extra),
    );
    String::from_utf8_lossy(&o.stderr).to_string()
}
