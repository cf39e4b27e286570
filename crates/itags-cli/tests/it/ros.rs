//! The `itags` binary on a problem with a ROS map (examples/ros-depot.json
//! on examples/maps/ros-depot): validate, solve, verify, path, render.

use crate::common;

use common::{itags, succeed};

use std::path::PathBuf;

fn depot() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/ros-depot.json")
}

#[test]
fn the_depot_solves_and_verifies() {
    let dir = std::env::temp_dir().join(format!("itags-cli-ros-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = itags().arg("validate").arg(depot()).output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}");
    assert!(stdout.contains("ok: \"ros-depot\": 4 robots"), "{stdout}");

    let solution = dir.join("depot-solution.json");
    let out = itags()
        .arg("solve")
        .arg(depot())
        .arg("-o")
        .arg(&solution)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.starts_with("solved: makespan"), "{stderr}");
    common::assert_verified(&depot(), &solution);

    // The same bytes again: deterministic.
    let again = dir.join("again.json");
    itags()
        .arg("solve")
        .arg(depot())
        .arg("-o")
        .arg(&again)
        .output()
        .unwrap();
    let strip = |p: &PathBuf| {
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap();
        v.as_object_mut().unwrap().remove("stats");
        v
    };
    assert_eq!(strip(&solution), strip(&again));

    let picture = dir.join("depot.svg");
    succeed(
        itags()
            .arg("render")
            .arg(depot())
            .arg(&solution)
            .arg("-o")
            .arg(&picture),
    );
    let svg = std::fs::read_to_string(&picture).unwrap();
    assert!(svg.matches("<polygon").count() > 10, "the map's polygons");
}

#[test]
fn path_goes_round_the_walls_and_names_the_cells_it_cannot_start_in() {
    let out = succeed(itags().arg("path").arg(depot()).args([
        "--species",
        "forklift",
        "--from",
        "dock",
        "--to",
        "1.0,1.5",
    ]));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "ok");
    let straight = (3.6f64.powi(2) + 0.6f64.powi(2)).sqrt();
    let length = v["length"].as_f64().unwrap();
    assert!(length > straight + 0.1, "round the walls: {v}");
    assert!(v["path"].as_array().unwrap().len() > 2, "{v}");

    // (4.0, 3.0) is in the wall of the corridor.
    let out = itags()
        .arg("path")
        .arg(depot())
        .args(["--species", "picker", "--from", "4.0,3.0", "--to", "dock"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "start-not-free");
    let message = v["message"].as_str().unwrap();
    assert!(
        message.contains("of maps/ros-depot/depot.yaml"),
        "{message}"
    );
}
