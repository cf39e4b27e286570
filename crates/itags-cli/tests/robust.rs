//! Hostile arguments and environments (issue 24): the largest seed, a step
//! that rounds to zero, more jobs than runs, files without end, a full or
//! closed standard output, signals. Each asserts the exit status, the
//! message and what was written.

mod common;

use common::{examples, itags, succeed};

/// The seeds at the top of the range generate, and the ones after the
/// largest wrap to 0 with the same bytes as `--seed 0`: `seed..seed + count`
/// overflowed there, and a release build wrote nothing and said nothing.
#[test]
fn generate_accepts_the_largest_seeds_and_wraps_to_zero() {
    let dir = std::env::temp_dir().join(format!("itags-cli-top-seed-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    let out = succeed(
        itags()
            .args([
                "generate",
                "mrta",
                "--seed",
                "18446744073709551614",
                "--count",
                "3",
            ])
            .arg("--out-dir")
            .arg(&dir),
    );
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "mrta-0.json",
            "mrta-18446744073709551614.json",
            "mrta-18446744073709551615.json"
        ],
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let zero = succeed(itags().args(["generate", "mrta", "--seed", "0"]));
    assert_eq!(std::fs::read(dir.join("mrta-0.json")).unwrap(), zero.stdout);
    let top = succeed(itags().args(["generate", "icra2021", "--seed", "18446744073709551615"]));
    let file: serde_json::Value = serde_json::from_slice(&top.stdout).unwrap();
    assert_eq!(file["name"], "icra2021-18446744073709551615");
    std::fs::remove_dir_all(&dir).ok();
}

/// `--step 1e-300` rounded to a zero step and ended the run with status
/// incomplete (exit 4): it is a usage error, with the reason.
#[test]
fn a_step_that_rounds_to_zero_is_a_usage_error() {
    let small = examples().join("small.json");
    for step in ["1e-300", "0.0009", "0"] {
        let out = itags()
            .arg("solve")
            .arg(&small)
            .args(["--algorithm", "cfla", "--step", step])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "--step {step}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            stderr.contains("--step") && stderr.contains("round to zero"),
            "{stderr}"
        );
        assert!(out.stdout.is_empty());
    }
    let out = succeed(itags().arg("solve").arg(&small).args([
        "--algorithm",
        "cfla",
        "--step",
        "0.001",
        "--time-limit",
        "20",
    ]));
    let file: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(file["stats"]["step"], 0.001);
}

/// `--jobs 10000` started ten thousand threads for four one-millisecond
/// runs and saved none in 30 s: the jobs are held to the runs to do.
#[test]
fn experiment_jobs_are_capped_at_the_runs_to_do() {
    let dir = std::env::temp_dir().join(format!("itags-cli-jobs-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    let problems = dir.join("problems");
    succeed(
        itags()
            .args([
                "generate",
                "mrta",
                "--seed",
                "100",
                "--count",
                "4",
                "--out-dir",
            ])
            .arg(&problems),
    );
    let results = dir.join("r.jsonl");
    let start = std::time::Instant::now();
    let out = succeed(
        itags()
            .args([
                "experiment",
                "custom",
                "--config",
                "cfla",
                "--time-limit",
                "1",
            ])
            .args(["--jobs", "10000", "--problems"])
            .arg(&problems)
            .arg("-o")
            .arg(&results),
    );
    assert!(start.elapsed().as_secs() < 20, "{:?}", start.elapsed());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("--jobs 10000: running "), "{stderr}");
    assert_eq!(common::read_records(&results).len(), 4);
    std::fs::remove_dir_all(&dir).ok();
}
