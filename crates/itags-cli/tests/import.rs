//! `itags import` as a user runs it.

mod common;

use common::itags;

use std::path::PathBuf;

#[test]
fn import_mrta_writes_a_problem_that_solves_to_the_published_optimum() {
    let dir = std::env::temp_dir().join(format!("itags-cli-import-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let source = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../itags/tests/data/mrta-benchmark/problem_instance_1p_000001.json");
    let problem = dir.join("bench.json");
    let out = itags()
        .args(["import", "mrta"])
        .arg(&source)
        .arg("-o")
        .arg(&problem)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&problem).unwrap()).unwrap();
    assert_eq!(file["name"], "problem_instance_1p_000001");
    // The pair [1, 7] of task rows.
    assert!(file["precedence"]
        .as_array()
        .unwrap()
        .contains(&serde_json::json!(["task-1", "task-7"])));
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
