//! `itags import` as a user runs it.

use crate::common;

use common::{itags, succeed};

use std::path::PathBuf;

#[test]
fn import_mrta_writes_a_problem_that_solves_to_the_published_optimum() {
    let dir = std::env::temp_dir().join(format!("itags-cli-import-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let source = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../itags/tests/data/mrta-benchmark/problem_instance_1p_000001.json");
    let problem = dir.join("bench.json");
    succeed(
        itags()
            .args(["import", "mrta"])
            .arg(&source)
            .arg("-o")
            .arg(&problem),
    );
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&problem).unwrap()).unwrap();
    assert_eq!(file["name"], "problem_instance_1p_000001");
    // The pair [1, 7] of task rows.
    assert!(
        file["precedence"]
            .as_array()
            .unwrap()
            .contains(&serde_json::json!(["task-1", "task-7"]))
    );
    let solution = dir.join("bench.solution.json");
    let out = itags()
        .arg("solve")
        .arg(&problem)
        .args(["--algorithm", "exact", "-o"])
        .arg(&solution)
        .output()
        .unwrap();
    assert!(out.status.success());
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&solution).unwrap()).unwrap();
    // The dataset's MILP optimum, 541.91373 s.
    assert!((s["makespan"].as_f64().unwrap() - 541.91373).abs() < 2e-5);
    common::assert_verified(&problem, &solution);

    // A broken source: the entry at fault, exit status 1.
    let broken = dir.join("broken.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&source).unwrap()).unwrap();
    v["R"][4] = serde_json::json!([1, 0]);
    std::fs::write(&broken, v.to_string()).unwrap();
    let out = itags()
        .args(["import", "mrta"])
        .arg(&broken)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("R[4]: has 2 entries, row 0 has 3"),
        "{stderr}"
    );
    let out = itags()
        .args(["import", "cplex"])
        .arg(&broken)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).ok();
}

fn grstapse_data() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../itags/tests/data/grstapse")
}

#[test]
fn import_grstapse_writes_a_problem_that_solves_and_verifies() {
    let dir = std::env::temp_dir().join(format!("itags-cli-grstapse-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let source = grstapse_data().join("problems/wall.json");
    let problem = dir.join("wall.json");
    let out = itags()
        .args(["import", "grstapse"])
        .arg(&source)
        .args(["--traits", "sense,lift,carry", "-o"])
        .arg(&problem)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    // Warnings name what was left out.
    assert!(
        stderr.contains("warning: ignored") && stderr.contains("itags_parameters"),
        "{stderr}"
    );
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&problem).unwrap()).unwrap();
    assert_eq!(
        file["traits"],
        serde_json::json!(["sense", "lift", "carry"])
    );
    assert_eq!(file["map"]["convention"], "grstapse");
    // The map is found in the source's parent folder and written relative
    // to the output's.
    let ros = dir.join(file["map"]["ros"].as_str().unwrap());
    assert_eq!(
        std::fs::canonicalize(ros).unwrap(),
        std::fs::canonicalize(grstapse_data().join("maps/wall.yaml")).unwrap()
    );
    let solution = dir.join("wall.solution.json");
    succeed(itags().arg("solve").arg(&problem).arg("-o").arg(&solution));
    common::assert_verified(&problem, &solution);

    // --root says where the map paths start; a wrong one is named with
    // every path tried.
    let rooted = dir.join("rooted.json");
    succeed(
        itags()
            .args(["import", "grstapse"])
            .arg(&source)
            .arg("--root")
            .arg(grstapse_data())
            .arg("-o")
            .arg(&rooted),
    );
    let out = itags()
        .args(["import", "grstapse"])
        .arg(&source)
        .arg("--root")
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("motion_planners[0].environment_parameters.yaml_filepath: map file \"maps/wall.yaml\" not found")
            && stderr.contains(&dir.join("maps/wall.yaml").display().to_string()),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn import_grstapse_names_the_entry_at_fault() {
    let dir = std::env::temp_dir().join(format!("itags-cli-grstapse-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let source = grstapse_data().join("problems/wall.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&source).unwrap()).unwrap();
    v["precedence_constraints"] = serde_json::json!([[0, 7]]);
    // Next to the original, so that the map is found.
    let broken = grstapse_data().join(format!("problems/broken-{}.json", std::process::id()));
    std::fs::write(&broken, v.to_string()).unwrap();
    let out = itags()
        .args(["import", "grstapse"])
        .arg(&broken)
        .output()
        .unwrap();
    std::fs::remove_file(&broken).unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains(
            "precedence_constraints[0][1]: is 7; expected an index into plan_task_indices, 0 to 2"
        ),
        "{stderr}"
    );
    // --traits of the wrong length.
    let out = itags()
        .args(["import", "grstapse"])
        .arg(&source)
        .args(["--traits", "a,b"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("--traits: gives 2 names"), "{stderr}");
    // A point in an obstacle: imported, then refused by validation.
    let out = itags()
        .args(["import", "grstapse"])
        .arg(grstapse_data().join("problems/in_obstacle.json"))
        .arg("-o")
        .arg(dir.join("in_obstacle.json"))
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("robot \"scout-1\"") && stderr.contains("occupied cell"),
        "{stderr}"
    );
    assert!(!dir.join("in_obstacle.json").exists());
    // --traits is not read by mrta.
    let out = itags()
        .args(["import", "mrta", "x.json", "--traits", "a"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).ok();
}
