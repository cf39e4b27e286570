//! The `itags` binary as a user runs it: validate, path, schedule, verify,
//! solve. Generators, experiments and the baselines: generate.rs.

use crate::common;

use common::{assert_verifies, examples, itags, succeed};

#[test]
fn validate_prints_a_summary_per_valid_file() {
    let out = itags()
        .arg("validate")
        .args(["tiny.json", "small.json", "medium.json"].map(|f| examples().join(f)))
        .output()
        .unwrap();
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(out.status.success(), "{stdout}");
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), 3, "{stdout}");
    assert!(lines[0].ends_with(
        "tiny.json: ok: \"tiny\": 2 robots, 2 species, 3 tasks, 2 traits, 1 precedence, 0 mutex"
    ));
    assert!(lines[1].contains("small.json: ok: \"small\": 5 robots"));
    assert!(lines[2].contains("medium.json: ok: \"medium\": 10 robots"));
}

#[test]
fn validate_reports_every_error_and_fails() {
    let dir = std::env::temp_dir().join(format!("itags-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(examples().join("tiny.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["robots"][0]["species"] = "no-such-species".into();
    v["tasks"][0]["duration"] = (-1).into();
    let bad = dir.join("bad.json");
    std::fs::write(&bad, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    let out = itags()
        .arg("validate")
        .arg(examples().join("tiny.json"))
        .arg(&bad)
        .output()
        .unwrap();
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    let errors: Vec<&str> = stdout.lines().filter(|l| l.contains(": error: ")).collect();
    assert_eq!(errors.len(), 2, "{stdout}");
    assert!(
        errors[0].contains("bad.json:")
            && errors[0].contains("unknown species \"no-such-species\"")
    );
    assert!(errors[1].contains("duration is -1"));
    assert!(
        stdout.contains("bad.json: invalid: 2 errors, 0 warnings"),
        "{stdout}"
    );
    // A missing file is an invalid input, not a crash.
    let out = itags()
        .args(["validate", "/nonexistent/x.json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(
        String::from_utf8(out.stdout)
            .unwrap()
            .contains("cannot read /nonexistent/x.json")
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn usage_errors_exit_with_2() {
    let out = itags().arg("validate").output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn path_prints_length_and_polyline_as_json() {
    let small = examples().join("small.json");
    let out = itags()
        .args([
            "path",
            small.to_str().unwrap(),
            "--species",
            "firetruck",
            "--from",
            "depot",
            "--to",
            "hospital",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "ok");
    // depot (12, 138) to hospital (185, 140): a free straight line.
    let expected = (173f64.powi(2) + 2f64.powi(2)).sqrt();
    assert!(
        (v["length"].as_f64().unwrap() - expected).abs() < 1e-9,
        "{v}"
    );
    assert_eq!(
        v["path"],
        serde_json::json!([[12.0, 138.0], [185.0, 140.0]])
    );

    // Inside a building: no path, exit 1, the building named.
    let out = itags()
        .args([
            "path",
            small.to_str().unwrap(),
            "--species",
            "firetruck",
            "--from",
            "45,45",
            "--to",
            "hospital",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "start-not-free");
    assert!(
        v["message"].as_str().unwrap().contains("\"town-hall\""),
        "{v}"
    );

    // Bad arguments are named.
    let out = itags()
        .args([
            "path",
            small.to_str().unwrap(),
            "--species",
            "tank",
            "--from",
            "1,1",
            "--to",
            "2,2",
        ])
        .output()
        .unwrap();
    // A name the problem does not have is a usage error.
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown species \"tank\""));
    let out = itags()
        .args([
            "path",
            small.to_str().unwrap(),
            "--species",
            "drone",
            "--from",
            "1;1",
            "--to",
            "2,2",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("\"1;1\" is neither X,Y nor a place"));
}

#[test]
fn schedule_writes_a_solution_for_an_allocation() {
    let dir = std::env::temp_dir().join(format!("itags-cli-schedule-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out_file = dir.join("tiny.solution.json");
    succeed(
        itags()
            .arg("schedule")
            .arg(examples().join("tiny.json"))
            .arg("--allocation")
            .arg(examples().join("allocations/tiny.json"))
            .arg("-o")
            .arg(&out_file),
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out_file).unwrap()).unwrap();
    // Worked out in docs/format.md: survey [10, 14], move-crate [24, 49],
    // clear-debris [64, 70].
    assert_eq!(v["status"], "solved");
    assert_eq!(v["makespan"], 70.0);
    let starts: Vec<(String, f64)> = v["tasks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| {
            (
                t["name"].as_str().unwrap().to_string(),
                t["start"].as_f64().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        starts,
        [
            ("survey".to_string(), 10.0),
            ("move-crate".to_string(), 24.0),
            ("clear-debris".to_string(), 64.0)
        ]
    );
    assert_eq!(v["stats"]["planner"], "straight");

    // An allocation that leaves a requirement unmet is infeasible, and says why.
    let partial = dir.join("partial.json");
    std::fs::write(
        &partial,
        r#"{"survey": ["scout-1"], "move-crate": ["carrier-1"]}"#,
    )
    .unwrap();
    let out = itags()
        .arg("schedule")
        .arg(examples().join("tiny.json"))
        .arg("--allocation")
        .arg(&partial)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "infeasible");
    assert!(
        v["reason"]
            .as_str()
            .unwrap()
            .contains("task \"clear-debris\""),
        "{v}"
    );
    assert!(v.get("tasks").is_none());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn verify_accepts_a_schedule_and_names_each_violation() {
    let dir = std::env::temp_dir().join(format!("itags-cli-verify-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let solution = dir.join("tiny.solution.json");
    let tiny = examples().join("tiny.json");
    let status = itags()
        .arg("schedule")
        .arg(&tiny)
        .arg("--allocation")
        .arg(examples().join("allocations/tiny.json"))
        .arg("-o")
        .arg(&solution)
        .output()
        .unwrap()
        .status;
    assert!(status.success());
    let out = itags()
        .arg("verify")
        .arg(&tiny)
        .arg(&solution)
        .output()
        .unwrap();
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(out.status.success(), "{stdout}");
    assert!(stdout.contains("valid: makespan 70"), "{stdout}");

    // move-crate starts at 24 when the scout arrives; 20 is too early, and a
    // wrong makespan is a second violation.
    let text = std::fs::read_to_string(&solution).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["tasks"][1]["start"] = 20.0.into();
    v["makespan"] = 60.0.into();
    let bad = dir.join("bad.json");
    std::fs::write(&bad, v.to_string()).unwrap();
    let out = itags().arg("verify").arg(&tiny).arg(&bad).output().unwrap();
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(
        stdout.contains(
            "arrival: robot \"scout-1\" arrives at task \"move-crate\" at 24, after it starts at 20"
        ),
        "{stdout}"
    );
    assert!(stdout.contains("makespan"), "{stdout}");
    assert!(stdout.contains("invalid: 2 violations"), "{stdout}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn solve_prints_a_verified_solution_and_documented_exit_codes() {
    let dir = std::env::temp_dir().join(format!("itags-cli-solve-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for name in ["tiny.json", "small.json", "medium.json"] {
        let problem = examples().join(name);
        let out = itags().arg("solve").arg(&problem).output().unwrap();
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.starts_with("solved: makespan"), "{stderr}");
        assert_verifies(&problem, &out.stdout, &dir.join(name));
    }
    // tiny: the known optimum of its description, 70 s.
    let out = itags()
        .arg("solve")
        .arg(examples().join("tiny.json"))
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["makespan"], 70.0);
    assert_eq!(v["stats"]["algorithm"], "itags");
    // A node limit: status limit, exit 3.
    let out = itags()
        .args([
            "solve",
            examples().join("medium.json").to_str().unwrap(),
            "--alpha",
            "1",
            "--node-limit",
            "3",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(3));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "limit");
    // A memory limit: the same, and the reason says which limit.
    let out = itags()
        .arg("solve")
        .arg(examples().join("medium.json"))
        .args(["--alpha", "1", "--memory-limit", "20KiB"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(3));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let reason = v["reason"].as_str().unwrap();
    assert!(
        reason.starts_with("memory limit of 20.0 KiB reached: the"),
        "{reason}"
    );
    // Held against the search's own count and the process's resident
    // memory (which is megabytes: the run ends before its first
    // expansion).
    if reason.contains("the search holds") {
        assert!(v["stats"]["memory_peak_bytes"].as_u64().unwrap() > 20 << 10);
    } else {
        assert!(reason.contains("the process holds"), "{reason}");
        assert_eq!(v["stats"]["nodes_expanded"], 0);
    }
    let out = itags()
        .arg("solve")
        .arg(examples().join("tiny.json"))
        .args(["--memory-limit", "lots"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("\"lots\" is not a size"));
    // Pictures: SVG or PNG by the file's extension; anything else is refused.
    let solution = dir.join("tiny.json");
    for picture in ["tiny.svg", "tiny.png"] {
        let path = dir.join(picture);
        succeed(
            itags()
                .arg("render")
                .arg(examples().join("tiny.json"))
                .arg(&solution)
                .arg("-o")
                .arg(&path),
        );
        let bytes = std::fs::read(&path).unwrap();
        match picture.ends_with(".png") {
            true => assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n"),
            false => assert!(bytes.starts_with(b"<svg")),
        }
    }
    let out = itags()
        .arg("render")
        .arg(examples().join("tiny.json"))
        .args(["-o", "tiny.gif"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("name the picture .svg or .png"));
    // Another problem's solution is refused, and drawn with --force.
    let render_small = |force: bool| {
        let mut c = itags();
        c.arg("render")
            .arg(examples().join("small.json"))
            .arg(&solution)
            .arg("-o")
            .arg(dir.join("wrong.svg"));
        if force {
            c.arg("--force");
        }
        c.output().unwrap()
    };
    let out = render_small(false);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("fails verification") && err.contains("--force"),
        "{err}"
    );
    let out = render_small(true);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("warning"));
    // Bad flags are named.
    let out = itags()
        .args([
            "solve",
            examples().join("tiny.json").to_str().unwrap(),
            "--alpha",
            "2",
        ])
        .output()
        .unwrap();
    // A usage error, like every bad flag value: status 2.
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("\"2\" is not a share between 0 and 1"));
    for (flag, value) in [
        ("--node-limit", "0"),
        ("--time-limit", "0"),
        ("--time-limit", "1e20"),
        ("--time-limit", "-5"),
        ("--node-limit", "-1"),
        ("--improve", "-1"),
        ("--memory-limit", "0"),
    ] {
        let out = itags()
            .args([
                "solve",
                examples().join("tiny.json").to_str().unwrap(),
                flag,
                value,
            ])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{flag} {value}");
        assert!(
            String::from_utf8_lossy(&out.stderr).contains(flag),
            "{flag} {value}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_dash_for_the_output_file_is_standard_output() {
    let dir = std::env::temp_dir().join(format!("itags-dash-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let run = |args: &[&str]| itags().args(args).current_dir(&dir).output().unwrap();
    let tiny = examples().join("tiny.json");
    let tiny = tiny.to_str().unwrap();
    let dashed = run(&["solve", tiny, "-o", "-"]);
    let plain = run(&["solve", tiny]);
    assert!(dashed.status.success());
    let text = String::from_utf8(dashed.stdout).unwrap();
    assert!(
        text.starts_with("{\n  \"format\": \"itags-solution/1\""),
        "{text}"
    );
    // The same document as without -o, but for the measured times.
    let strip = |t: &str| {
        t.lines()
            .filter(|l| !l.contains("seconds\""))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(
        strip(&text),
        strip(&String::from_utf8(plain.stdout).unwrap())
    );
    let generated = run(&["generate", "mrta", "-o", "-"]);
    assert!(generated.status.success());
    assert!(
        String::from_utf8(generated.stdout)
            .unwrap()
            .contains("\"name\": \"mrta-0\"")
    );
    assert!(
        !String::from_utf8(generated.stderr)
            .unwrap()
            .contains("wrote")
    );
    assert!(!dir.join("-").exists(), "no file named -");
    std::fs::remove_dir_all(&dir).unwrap();
}
