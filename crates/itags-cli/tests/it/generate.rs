//! The `itags` binary's generators, experiments and baselines, end to end.

use crate::common;

use common::{assert_verifies, examples, itags, read_records, succeed};

#[test]
fn generate_writes_valid_deterministic_problems() {
    let dir = std::env::temp_dir().join(format!("itags-cli-generate-{}", std::process::id()));
    // Roof survivors: a share in [0, 1], and for icra2021 only.
    let roofs = |domain: &str, share: &str| {
        itags()
            .args(["generate", domain, "--roof-survivors", share])
            .output()
            .unwrap()
    };
    let out = roofs("icra2021", "1");
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("\"roof-survivor-"));
    assert_eq!(roofs("icra2021", "1.5").status.code(), Some(2));
    let out = roofs("emergency", "0.5");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("for icra2021 only"));
    let run = |out: &std::path::Path| {
        itags()
            .args([
                "generate", "icra2021", "--count", "3", "--seed", "7", "--robots", "6..8",
                "--tasks", "12",
            ])
            .arg("--out-dir")
            .arg(out)
            .output()
            .unwrap()
    };
    assert!(run(&dir.join("a")).status.success());
    assert!(run(&dir.join("b")).status.success());
    for seed in 7..10 {
        let name = format!("icra2021-{seed}.json");
        let a = std::fs::read(dir.join("a").join(&name)).unwrap();
        assert_eq!(
            a,
            std::fs::read(dir.join("b").join(&name)).unwrap(),
            "{name} differs between runs"
        );
        let out = itags()
            .arg("validate")
            .arg("-q")
            .arg(dir.join("a").join(&name))
            .output()
            .unwrap();
        let stdout = String::from_utf8(out.stdout).unwrap();
        assert!(
            out.status.success() && stdout.contains("12 tasks"),
            "{stdout}"
        );
    }
    let out = itags()
        .args(["generate", "icra2021", "--robots", "9..3"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("give N or LO..HI"));
    // One problem to a file, or many to a folder; the old `--out` is the
    // folder's synonym.
    let single = dir.join("single.json");
    let out = itags()
        .args([
            "generate", "icra2021", "--seed", "7", "--robots", "6..8", "--tasks", "12", "-o",
        ])
        .arg(&single)
        .output()
        .unwrap();
    assert!(out.status.success());
    assert_eq!(
        std::fs::read(&single).unwrap(),
        std::fs::read(dir.join("a").join("icra2021-7.json")).unwrap()
    );
    let out = itags()
        .args(["generate", "icra2021", "--count", "2", "--out"])
        .arg(dir.join("c"))
        .output()
        .unwrap();
    assert!(out.status.success());
    assert!(dir.join("c").join("icra2021-1.json").exists());
    let out = itags()
        .args(["generate", "icra2021", "--count", "2"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--out-dir"));
    let out = itags().args(["generate", "warehouse"]).output().unwrap();
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown domain \"warehouse\""));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn generate_mrta_takes_its_own_options_and_no_others() {
    let run = |args: &[&str]| itags().arg("generate").args(args).output().unwrap();
    let args = [
        "mrta",
        "--robots",
        "3",
        "--tasks",
        "8",
        "--skills",
        "3",
        "--precedence",
        "4",
        "--return-depot",
        "--seed",
        "1",
    ];
    let (a, b) = (run(&args), run(&args));
    assert!(a.status.success(), "{}", String::from_utf8_lossy(&a.stderr));
    assert_eq!(a.stdout, b.stdout, "same seed, same bytes");
    let file: serde_json::Value = serde_json::from_slice(&a.stdout).unwrap();
    assert_eq!(file["name"], "mrta-1");
    assert_eq!(file["robots"].as_array().unwrap().len(), 3);
    let tasks = file["tasks"].as_array().unwrap();
    assert_eq!(tasks.len(), 9);
    assert_eq!(tasks[8]["name"], "end-depot");
    assert_eq!(tasks[8]["duration"], 0.0);
    assert_eq!(file["precedence"].as_array().unwrap().len(), 4 + 8);
    assert_eq!(file["map"], "open");
    // Defaults: 3 robots, 8 tasks, 3 skills, one precedence pair.
    let plain: serde_json::Value = serde_json::from_slice(&run(&["mrta"]).stdout).unwrap();
    assert_eq!(plain["traits"].as_array().unwrap().len(), 3);
    assert_eq!(plain["tasks"].as_array().unwrap().len(), 8);
    assert_eq!(plain["precedence"].as_array().unwrap().len(), 1);
    for (args, message) in [
        (
            &["emergency", "--skills", "2"][..],
            "--skills is for mrta only",
        ),
        (
            &["icra2021", "--return-depot"][..],
            "--return-depot is for mrta only",
        ),
        (
            &["icra2021", "--precedence", "2"][..],
            "--precedence is for mrta only",
        ),
        (&["mrta", "--map", "city"][..], "not for mrta"),
        (
            &["mrta", "--roof-survivors", "0.5"][..],
            "for icra2021 only",
        ),
    ] {
        let out = run(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(message), "{args:?}: {stderr}");
    }
    assert_eq!(run(&["mrta", "--skills", "0"]).status.code(), Some(2));
}

#[test]
fn experiment_writes_a_line_per_run_and_resumes() {
    let dir = std::env::temp_dir().join(format!("itags-cli-experiment-{}", std::process::id()));
    let problems = dir.join("problems");
    let generated = itags()
        .args([
            "generate",
            "icra2021",
            "--count",
            "2",
            "--robots",
            "6",
            "--tasks",
            "12..13",
            "--out-dir",
        ])
        .arg(&problems)
        .output()
        .unwrap();
    assert!(generated.status.success());
    let results = dir.join("results.jsonl");
    let run = |extra: &[&str]| {
        itags()
            .args(["experiment", "sequential", "--problems"])
            .arg(&problems)
            .arg("--output")
            .arg(&results)
            .args(["--time-limit", "30"])
            .args(extra)
            .output()
            .unwrap()
    };
    let out = run(&[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines: Vec<serde_json::Value> = read_records(&results);
    assert_eq!(lines.len(), 4, "2 problems x (itags-a0.5, sequential)");
    assert!(lines.iter().all(|l| l["tasks_completed"] == l["tasks"]));
    let mut keys: Vec<(String, String)> = lines
        .iter()
        .map(|l| {
            (
                l["problem"].as_str().unwrap().to_string(),
                l["config"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    keys.sort();
    assert_eq!(
        keys[0],
        ("icra2021-0".to_string(), "itags-a0.5".to_string())
    );
    assert_eq!(
        keys[3],
        ("icra2021-1".to_string(), "sequential".to_string())
    );
    assert!(
        lines
            .iter()
            .all(|l| l["status"] == "solved" && l["makespan"].as_f64().unwrap() > 0.0)
    );
    // Again with one more configuration: only its two runs are added.
    let out = run(&["--config", "itags:0.25"]);
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("2 runs to do"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        std::fs::read_to_string(&results).unwrap().lines().count(),
        6
    );
    // Records carry their options: resuming with another time limit is
    // refused, naming what differs, and the file is left as it was.
    let out = itags()
        .args(["experiment", "alpha", "--problems"])
        .arg(&problems)
        .arg("--output")
        .arg(&results)
        .args(["--time-limit", "1"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("4 runs in") && stderr.contains("time_limit 30.0 (now 1.0)"),
        "{stderr}"
    );
    assert_eq!(read_records(&results).len(), 6);
    let record = &read_records(&results)[0];
    assert_eq!(record["options"]["planner"], "visibility");
    assert_eq!(record["options"]["seed"], 0);
    assert_eq!(record["options"]["version"], env!("CARGO_PKG_VERSION"));
    // A run cut short as it wrote its record: the torn line is set aside in
    // results.jsonl.damaged and its run done again.
    let whole = std::fs::read_to_string(&results).unwrap();
    let mut lines: Vec<&str> = whole.lines().collect();
    let torn = lines.pop().unwrap();
    let cut = format!("{}\n{}", lines.join("\n"), &torn[..torn.len() / 2]);
    std::fs::write(&results, &cut).unwrap();
    let out = run(&[
        "--config",
        "itags:0.25",
        "--config",
        "itags:0",
        "--config",
        "itags:0.75",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("5 runs to do") && stderr.contains("cut short"),
        "{stderr}"
    );
    let aside = std::fs::read_to_string(dir.join("results.jsonl.damaged")).unwrap();
    assert_eq!(aside, format!("{}\n", &torn[..torn.len() / 2]));
    let lines: Vec<serde_json::Value> = read_records(&results);
    assert_eq!(lines.len(), 10);
    assert!(lines.iter().all(|l| l["status"] == "solved"), "{lines:?}");
    // The report has a row per configuration in each table.
    let out = itags().arg("report").arg(&results).output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    let text_before_damage = text.clone();
    assert!(out.status.success(), "{text}");
    assert!(
        text.contains("| itags-a0.5 | 2 | 100.0 |")
            && text.contains("| sequential | 2 | 100.0 |")
            && text.contains("| itags-a0 | 2 | 100.0 |"),
        "{text}"
    );
    assert!(
        text.contains("### makespan") && text.contains("### nodes expanded"),
        "{text}"
    );
    // With --out: the same report as a file, and each figure as SVG and PNG.
    let figures = dir.join("report");
    let out = itags()
        .arg("report")
        .arg(&results)
        .arg("--out-dir")
        .arg(&figures)
        .output()
        .unwrap();
    assert!(out.status.success());
    assert_eq!(
        std::fs::read_to_string(figures.join("report.md")).unwrap(),
        text
    );
    for name in ["solved", "tasks-completed", "makespan", "seconds"] {
        let svg = std::fs::read_to_string(figures.join(format!("{name}.svg"))).unwrap();
        assert!(svg.contains("itags-a0.25") && svg.contains("sequential"));
        let png = std::fs::read(figures.join(format!("{name}.png"))).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    }
    let out = itags()
        .arg("report")
        .arg(&results)
        .args(["--baseline", "nope"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("it has itags-a0, itags-a0.25, itags-a0.5, itags-a0.75, sequential"),
        "{stderr}"
    );
    // A damaged line in the middle is reported and skipped.
    let text = std::fs::read_to_string(&results).unwrap();
    std::fs::write(&results, format!("{{\"torn\n{text}")).unwrap();
    let out = itags().arg("report").arg(&results).output().unwrap();
    assert!(out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr)
            .contains("results.jsonl:1: warning: not a result record")
    );
    assert_eq!(String::from_utf8(out.stdout).unwrap(), text_before_damage);
    // An empty problem folder is an error.
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let out = itags()
        .args(["experiment", "alpha", "--problems"])
        .arg(&empty)
        .args(["-o"])
        .arg(dir.join("none.jsonl"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no problem files"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn baselines_solve_verify_and_report_what_they_could_not_complete() {
    let dir = std::env::temp_dir().join(format!("itags-cli-baselines-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Every baseline completes small.json; its solution verifies.
    let small = examples().join("small.json");
    for algorithm in ["cfla", "cfla2", "ccf"] {
        let out = itags()
            .arg("solve")
            .arg(&small)
            .args(["--algorithm", algorithm])
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{algorithm}: {stderr}");
        assert!(
            stderr.contains("8 of 8 tasks allocated, 8 completed"),
            "{stderr}"
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["stats"]["algorithm"], algorithm);
        assert_verifies(&small, &out.stdout, &dir.join(format!("{algorithm}.json")));
    }
    // Steps of 4 s: every task starts and ends on a step, and it verifies.
    let out = itags()
        .arg("solve")
        .arg(&small)
        .args(["--algorithm", "cfla2", "--step", "4"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for t in v["tasks"].as_array().unwrap() {
        for key in ["start", "end"] {
            let x = t[key].as_f64().unwrap();
            assert_eq!(x % 4.0, 0.0, "{key} of {}", t["name"]);
        }
    }
    assert_verifies(&small, &out.stdout, &dir.join("step4.json"));
    // Two robots of payload 1, each nearest to its own task of payload 2:
    // CCF sends each to its nearest task, where each waits alone for ever.
    // Status incomplete, exit 4, the reason names the tasks; ITAGS puts
    // both robots on each task in turn.
    let stuck = dir.join("stuck.json");
    std::fs::write(
        &stuck,
        r#"{"format": "itags-problem/1", "name": "stuck", "traits": ["payload"], "map": "open",
            "species": [{"name": "cart", "traits": {"payload": 1}, "speed": 1, "space": "ground"}],
            "robots": [{"name": "west-cart", "species": "cart", "at": [0, 0]},
                       {"name": "east-cart", "species": "cart", "at": [100, 0]}],
            "tasks": [{"name": "west-crate", "requires": {"payload": 2}, "duration": 1, "from": [1, 0]},
                      {"name": "east-crate", "requires": {"payload": 2}, "duration": 1, "from": [99, 0]}]}"#,
    )
    .unwrap();
    let out = itags()
        .arg("solve")
        .arg(&stuck)
        .args(["--algorithm", "ccf"])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(4),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "incomplete");
    assert!(v["tasks"].is_null());
    assert_eq!(v["stats"]["tasks_allocated"], 2);
    assert_eq!(v["stats"]["tasks_completed"], 0);
    let reason = v["reason"].as_str().unwrap();
    assert!(
        reason.contains("west-crate") && reason.contains("east-crate"),
        "{reason}"
    );
    let out = itags().arg("solve").arg(&stuck).output().unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // Both carts on west-crate (arrive at 1 and 99, work 1 s: ends 100),
    // then on east-crate (west-cart travels 98: starts 198, ends 199); or
    // the mirror image.
    assert_eq!(v["makespan"], 199.0);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn generate_emergency_and_the_baselines_suite_end_to_end() {
    let dir = std::env::temp_dir().join(format!("itags-cli-emergency-{}", std::process::id()));
    let problems = dir.join("problems");
    let generated = |out: &std::path::Path| {
        itags()
            .args([
                "generate",
                "emergency",
                "--count",
                "2",
                "--seed",
                "7",
                "--robots",
                "6",
                "--tasks",
                "12",
                "--out-dir",
            ])
            .arg(out)
            .output()
            .unwrap()
    };
    assert!(generated(&problems).status.success());
    assert!(generated(&dir.join("again")).status.success());
    for name in ["emergency-7.json", "emergency-8.json"] {
        let a = std::fs::read(problems.join(name)).unwrap();
        assert_eq!(a, std::fs::read(dir.join("again").join(name)).unwrap());
        let v = itags()
            .arg("validate")
            .arg(problems.join(name))
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&v.stdout);
        assert!(
            stdout.contains("6 robots") && stdout.contains("12 tasks"),
            "{stdout}"
        );
    }
    let results = dir.join("results.jsonl");
    succeed(
        itags()
            .args(["experiment", "baselines", "--problems"])
            .arg(&problems)
            .arg("--output")
            .arg(&results)
            .args(["--time-limit", "30"]),
    );
    let records: Vec<serde_json::Value> = read_records(&results);
    let configs: Vec<&str> = records
        .iter()
        .map(|r| r["config"].as_str().unwrap())
        .collect();
    assert_eq!(configs.len(), 6);
    for c in ["itags-a0.5", "cfla2", "ccf"] {
        assert_eq!(
            configs.iter().filter(|&&x| x == c).count(),
            2,
            "{configs:?}"
        );
    }
    for r in &records {
        let completed = r["tasks_completed"].as_u64().unwrap();
        assert!(completed <= 12);
        assert_eq!(r["status"] == "solved", completed == 12, "{r}");
    }
    let out = itags().arg("report").arg(&results).output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("| cfla2 | 2 |") && text.contains("### seconds without motion"),
        "{text}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn experiment_defaults_are_the_librarys() {
    // Python's itags.run takes RunLimits::default(); the flags must agree.
    let help = itags().args(["experiment", "--help"]).output().unwrap();
    let help = String::from_utf8(help.stdout).unwrap();
    let d = itags::experiment::RunLimits::default();
    let default_of = |flag: &str| {
        let at = help
            .find(flag)
            .unwrap_or_else(|| panic!("{flag} in --help"));
        let rest = &help[at..];
        let start = rest.find("[default: ").unwrap() + "[default: ".len();
        rest[start..start + rest[start..].find(']').unwrap()].to_string()
    };
    assert_eq!(default_of("--time-limit"), d.time.as_secs().to_string());
    assert_eq!(default_of("--open-limit"), d.open.to_string());
    let memory = itags::solve::parse_bytes(&default_of("--memory-limit")).unwrap();
    assert_eq!(Some(memory), d.memory);
    assert_eq!(d.improve, None);
}
