//! Hostile arguments and environments (issue 24): the largest seed, a step
//! that rounds to zero, more jobs than runs, files without end, a full or
//! closed standard output, signals. Each asserts the exit status, the
//! message and what was written.

use crate::common;

use common::{examples, itags, succeed};

/// An empty folder of the temporary directory, `name` and the process id.
fn fresh_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("{name}-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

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

/// `validate /dev/zero`, `solve /dev/zero` and a ROS map whose image is
/// /dev/zero read until killed (7-12 GB): every read stops at the cap and
/// names the file and the flag that raises it.
#[cfg(unix)]
#[test]
fn a_file_without_end_is_refused_at_the_cap() {
    let dir = fresh_dir("itags-cli-dev-zero");
    // examples/ros-depot.json with its map's image /dev/zero.
    let depot = std::fs::read_to_string(examples().join("ros-depot.json")).unwrap();
    let problem = dir.join("problem.json");
    std::fs::write(
        &problem,
        depot.replace("maps/ros-depot/depot.yaml", "m.yaml"),
    )
    .unwrap();
    std::fs::write(
        dir.join("m.yaml"),
        "image: /dev/zero\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n\
         occupied_thresh: 0.65\nfree_thresh: 0.196\n",
    )
    .unwrap();
    let zero = std::path::Path::new("/dev/zero");
    for (command, file) in [
        ("validate", zero),
        ("solve", zero),
        ("validate", problem.as_path()),
        ("solve", problem.as_path()),
    ] {
        let start = std::time::Instant::now();
        let out = itags()
            .arg(command)
            .arg(file)
            .args(["--max-file-size", "4MiB"])
            .output()
            .unwrap();
        assert!(
            start.elapsed().as_secs() < 20,
            "{command} {}",
            file.display()
        );
        assert_eq!(out.status.code(), Some(1), "{command} {}", file.display());
        let said = String::from_utf8_lossy(if command == "validate" {
            &out.stdout
        } else {
            &out.stderr
        })
        .to_string();
        assert!(
            said.contains("cannot read /dev/zero")
                && said.contains("more than the 4.0 MiB (4194304 bytes) allowed")
                && said.contains("--max-file-size"),
            "{command} {}: {said}",
            file.display()
        );
    }
    // The default cap, 1 GiB, holds too.
    let out = itags().args(["validate", "/dev/zero"]).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&out.stdout)
            .contains("more than the 1.0 GiB (1073741824 bytes) allowed")
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Every command that reads a file reads it within the cap: a file larger
/// than it is refused by its length, naming the file and the flag.
#[test]
fn every_file_read_is_held_to_the_cap() {
    let dir = fresh_dir("itags-cli-cap");
    let small = examples().join("small.json");
    // 5000 bytes, above the 4 KiB cap (small.json is below it).
    let big = dir.join("big.json");
    std::fs::write(&big, format!("{{{}}}", " ".repeat(4998))).unwrap();
    let results = dir.join("results");
    std::fs::create_dir_all(&results).unwrap();
    std::fs::copy(&big, results.join("big.json")).unwrap();
    let (s, b, out) = (
        small.to_str().unwrap(),
        big.to_str().unwrap(),
        dir.join("out.svg").to_str().unwrap().to_string(),
    );
    let problems = results.to_str().unwrap();
    let runs: Vec<Vec<&str>> = vec![
        vec!["validate", b],
        vec!["solve", b],
        vec!["path", b, "--species", "x", "--from", "0,0", "--to", "1,1"],
        vec!["schedule", s, "--allocation", b],
        vec!["verify", s, b],
        vec!["render", s, b, "-o", &out],
        vec!["import", "mrta", b],
        vec!["import", "grstapse", b],
        vec!["report", b],
        vec!["experiment", "merge", b, "-o", &out],
        vec![
            "experiment",
            "custom",
            "--config",
            "cfla",
            "--problems",
            problems,
            "-o",
            b,
        ],
    ];
    for args in runs {
        let run = itags()
            .args(&args)
            .args(["--max-file-size", "4KiB"])
            .output()
            .unwrap();
        assert_eq!(run.status.code(), Some(1), "{args:?}");
        let said = format!(
            "{}{}",
            String::from_utf8_lossy(&run.stdout),
            String::from_utf8_lossy(&run.stderr)
        );
        assert!(
            said.contains(&format!("cannot read {}", big.display()))
                || said.contains(&format!("{}: cannot read it", big.display()))
                || said.contains(&format!(
                    "cannot read {}",
                    results.join("big.json").display()
                )),
            "{args:?}: {said}"
        );
        assert!(
            said.contains("4.9 KiB (5000 bytes), more than the 4.0 KiB (4096 bytes) allowed")
                && said.contains("--max-file-size"),
            "{args:?}: {said}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// `> /dev/full` exited 0 with the output lost: every command that prints
/// (or writes a file named /dev/full) exits 1 and says why.
#[cfg(target_os = "linux")]
#[test]
fn a_full_standard_output_is_an_error_for_every_command() {
    let dir = std::env::temp_dir().join(format!("itags-cli-full-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    let problems = dir.join("problems");
    succeed(
        itags()
            .args(["generate", "mrta", "--count", "2", "--out-dir"])
            .arg(&problems),
    );
    let results = dir.join("r.jsonl");
    succeed(
        itags()
            .args([
                "experiment",
                "custom",
                "--config",
                "cfla",
                "--time-limit",
                "5",
            ])
            .arg("--problems")
            .arg(&problems)
            .arg("-o")
            .arg(&results),
    );
    let tiny = examples().join("tiny.json");
    let solution = dir.join("tiny-solution.json");
    succeed(itags().arg("solve").arg(&tiny).arg("-o").arg(&solution));
    let mrta = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../itags/tests/data/mrta-benchmark/problem_instance_1p_000001.json");
    let allocation = examples().join("allocations/tiny.json");
    let (t, s, r, a, m) = (
        tiny.to_str().unwrap(),
        solution.to_str().unwrap(),
        results.to_str().unwrap(),
        allocation.to_str().unwrap(),
        mrta.to_str().unwrap(),
    );
    let runs: Vec<Vec<&str>> = vec![
        vec!["solve", t],
        vec!["solve", t, "-o", "/dev/full"],
        vec!["schedule", t, "--allocation", a],
        vec!["generate", "mrta"],
        vec!["generate", "icra2021", "-o", "/dev/full"],
        vec![
            "path",
            t,
            "--species",
            "carrier",
            "--from",
            "0,0",
            "--to",
            "1,1",
        ],
        vec!["validate", t],
        vec!["verify", t, s],
        vec!["import", "mrta", m],
        vec!["report", r],
        vec!["experiment", "merge", r, "-o", "/dev/full"],
        vec!["--help"],
        vec!["solve", "--help"],
        vec!["--version"],
    ];
    for args in runs {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let out = itags().args(&args).stdout(full).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(
            stderr.contains("cannot write to standard output: No space left on device")
                || stderr.contains("cannot write /dev/full: No space left on device"),
            "{args:?}: {stderr}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A reader that closes the pipe early (`itags ... | head`) ends the
/// command quietly with status 141, as SIGPIPE would, never a panic.
#[test]
fn a_closed_pipe_ends_the_command_quietly() {
    let mut child = itags()
        .args(["generate", "icra2021", "--robots", "60", "--tasks", "300"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Closed at once; the problem (72 KB) is more than a pipe holds, so a
    // write begun before the close still fails.
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(141));
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Sends `signal` (`-TERM`, `-INT`) to `child` after `after`, and gives its
/// output and the seconds it took to stop.
#[cfg(unix)]
fn signalled(
    child: std::process::Child,
    signal: &str,
    after: std::time::Duration,
) -> (std::process::Output, f64) {
    std::thread::sleep(after);
    let sent = std::time::Instant::now();
    let kill = std::process::Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let out = child.wait_with_output().unwrap();
    (out, sent.elapsed().as_secs_f64())
}

/// SIGTERM during `solve --improve` killed it (status 143) and lost the
/// best answer: the run stops, writes it whole (status solved, stopped by
/// the cancel), says so and exits 130.
#[cfg(unix)]
#[test]
fn sigterm_during_solve_writes_the_best_solution_and_exits_130() {
    let dir = fresh_dir("itags-cli-sigterm");
    let medium = examples().join("medium.json");
    let solution = dir.join("s.json");
    // Improves for 10 minutes unless stopped; its first answer comes within
    // a second.
    let child = itags()
        .arg("solve")
        .arg(&medium)
        .args(["--time-limit", "600", "--improve", "600", "-o"])
        .arg(&solution)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let (out, stopping) = signalled(child, "-TERM", std::time::Duration::from_secs(3));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert!(stopping < 2.0, "took {stopping} s to stop");
    assert!(
        stderr.contains("interrupted: wrote the best solution found (makespan ")
            && stderr.contains(&format!(") to {}", solution.display())),
        "{stderr}"
    );
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&solution).unwrap()).unwrap();
    assert_eq!(file["status"], "solved");
    assert_eq!(file["stats"]["stopped_by"], "interrupted");
    common::assert_verified(&medium, &solution);
    // Nothing else is left in the folder (no temporary file).
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
    std::fs::remove_dir_all(&dir).ok();
}

/// SIGINT before a first answer: no file at all (not an empty or half
/// one), a message, status 130.
#[cfg(unix)]
#[test]
fn sigint_before_a_solution_writes_no_file() {
    let dir = fresh_dir("itags-cli-sigint");
    let problem = dir.join("big.json");
    // Without the dive, ITAGS needs many expansions of 150 x 500 before
    // any answer (9.5 s in a release build; 60 x 300 took 1.9 s once the
    // children's keys got faster, too near the signal at 1 s).
    succeed(
        itags()
            .args(["generate", "icra2021", "--robots", "150", "--tasks", "500"])
            .arg("-o")
            .arg(&problem),
    );
    let solution = dir.join("s.json");
    let child = itags()
        .arg("solve")
        .arg(&problem)
        .args(["--no-dive", "--time-limit", "600", "-o"])
        .arg(&solution)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let (out, stopping) = signalled(child, "-INT", std::time::Duration::from_secs(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert!(stopping < 2.0, "took {stopping} s to stop");
    assert!(
        stderr.contains(&format!(
            "interrupted before a solution was found: nothing written to {}",
            solution.display()
        )),
        "{stderr}"
    );
    assert!(!solution.exists());
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
    std::fs::remove_dir_all(&dir).ok();
}

/// SIGTERM during another command (here `schedule` of a problem whose
/// reading is slow: a FIFO nobody writes to) exits 130 with a message and
/// writes nothing.
#[cfg(unix)]
#[test]
fn sigterm_during_another_command_exits_130() {
    let dir = fresh_dir("itags-cli-sigterm-fifo");
    let fifo = dir.join("allocation.json");
    assert!(
        std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let solution = dir.join("s.json");
    let child = itags()
        .arg("schedule")
        .arg(examples().join("tiny.json"))
        .arg("--allocation")
        .arg(&fifo)
        .arg("-o")
        .arg(&solution)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let (out, stopping) = signalled(child, "-TERM", std::time::Duration::from_secs(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert!(stopping < 2.0, "took {stopping} s to stop");
    assert!(stderr.trim_end().ends_with("interrupted"), "{stderr}");
    assert!(!solution.exists());
    std::fs::remove_dir_all(&dir).ok();
}

/// The largest peak resident memory of any child this test process has
/// waited for, bytes (Linux reports kilobytes). An upper bound on one
/// child's: tests run side by side, and every one of them counts.
#[cfg(target_os = "linux")]
fn children_peak_bytes() -> u64 {
    // SAFETY: getrusage only writes the struct it is given.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    assert_eq!(
        unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, &mut usage) },
        0
    );
    usage.ru_maxrss as u64 * 1024
}

/// examples/tiny.json with `n` robots, alternately of its two species, on
/// a grid a centimetre apart (the reproducers of issue 24).
fn tiny_with_robots(dir: &std::path::Path, n: usize) -> std::path::PathBuf {
    let text = std::fs::read_to_string(examples().join("tiny.json")).unwrap();
    let mut p: serde_json::Value = serde_json::from_str(&text).unwrap();
    let species: Vec<String> = p["species"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap().to_string())
        .collect();
    p["robots"] = (0..n)
        .map(|i| {
            serde_json::json!({
                "name": format!("r{i}"),
                "species": species[i % species.len()],
                "at": [(i % 1000) as f64 * 0.01, (i / 1000) as f64 * 0.01],
            })
        })
        .collect();
    let path = dir.join(format!("tiny-{n}.json"));
    std::fs::write(&path, p.to_string()).unwrap();
    path
}

/// 40,000 robots aborted in the motion layer (a dense table of every pair
/// of points: 38 GB); 10,000 peaked at 4.7 GB under a 1 GiB limit. Each
/// now ends with an answer or at a limit, within the memory limit, and
/// near its time limit (the bound is generous: this machine is shared).
#[cfg(target_os = "linux")]
#[test]
fn large_teams_end_within_the_limits() {
    let dir = fresh_dir("itags-cli-large-teams");
    for n in [10_000, 40_000] {
        let problem = tiny_with_robots(&dir, n);
        let out = dir.join(format!("tiny-{n}.solution.json"));
        let clock = std::time::Instant::now();
        let run = itags()
            .arg("solve")
            .arg(&problem)
            .args(["--time-limit", "3", "--memory-limit", "1GiB", "-o"])
            .arg(&out)
            .output()
            .unwrap();
        let seconds = clock.elapsed().as_secs_f64();
        let stderr = String::from_utf8_lossy(&run.stderr);
        let code = run.status.code();
        assert!(
            matches!(code, Some(0) | Some(3)),
            "{n} robots: {code:?}\n{stderr}"
        );
        let peak = children_peak_bytes();
        assert!(peak < 1100 << 20, "{n} robots: peak {peak} bytes\n{stderr}");
        assert!(seconds < 3.0 + 10.0, "{n} robots: {seconds} s\n{stderr}");
        if code == Some(0) {
            common::assert_verified(&problem, &out);
        } else {
            assert!(stderr.contains("limit"), "{stderr}");
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}
