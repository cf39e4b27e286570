//! A problem on the RoboCup Rescue test map: it validates, its scenario
//! places can be used, and ground paths between them stay on roads.

use crate::common;

use itags::geometry::{lerp, ring_contains, ring_contains_or_touches};
use itags::motion::{Motion, PlannerKind};
use itags::problem::{Problem, SpeciesId};
use itags::world::Map;

fn problem_text(map: &std::path::Path, radius: f64) -> String {
    format!(
        r#"{{
  "format": "itags-problem/1", "name": "gml", "traits": ["medical"],
  "map": {{"file": {file}, "format": "robocup-gml"}},
  "species": [
    {{"name": "ambulance", "traits": {{"medical": 1}}, "speed": 10, "radius": {radius}, "space": "ground"}},
    {{"name": "drone", "traits": {{"medical": 1}}, "speed": 20, "radius": 0.2, "space": "air"}}
  ],
  "robots": [{{"name": "a1", "species": "ambulance", "at": "ambulanceteam-0"}},
             {{"name": "d1", "species": "drone", "at": "ambulanceteam-0"}}],
  "tasks": [{{"name": "rescue", "requires": {{"medical": 1}}, "duration": 30, "from": "civilian-0", "to": "refuge-1"}}]
}}"#,
        file = serde_json::to_string(&map.display().to_string()).unwrap()
    )
}

#[test]
fn scenario_places_are_usable_and_ground_paths_stay_on_roads() {
    let map = common::robocup_test_map();
    let (problem, warnings) =
        Problem::parse(&problem_text(&map, 0.3), Some(std::path::Path::new("/")))
            .unwrap_or_else(|r| panic!("{}", r.render(None)));
    assert!(warnings.is_empty(), "{warnings:?}");
    let Map::File { geometry, .. } = problem.map() else {
        panic!("expected a map file")
    };
    assert!(!geometry.regions.is_empty() && !geometry.obstacles.is_empty());
    let names: Vec<&str> = problem.places().iter().map(|p| p.name.as_str()).collect();
    assert!(
        names.contains(&"refuge-1") && names.contains(&"civilian-4"),
        "{names:?}"
    );

    let motion = Motion::new(&problem, PlannerKind::Visibility, 0);
    let task = &problem.tasks()[0];
    let start = problem.robots()[0].at.point;
    for (a, b) in [
        (start, task.from.point),
        (task.from.point, task.to.point),
        (start, task.to.point),
    ] {
        let path = motion
            .path(SpeciesId(0), a, b)
            .unwrap_or_else(|e| panic!("{} -> {}: {e}", problem.point(a), problem.point(b)));
        assert_eq!(path[0], problem.point(a));
        assert_eq!(*path.last().unwrap(), problem.point(b));
        // Densely sampled, every point is on a road and in no building.
        for w in path.windows(2) {
            let steps = (w[0].distance(w[1]) / 0.05).ceil() as usize;
            for k in 0..=steps {
                let q = lerp(w[0], w[1], k as f64 / steps.max(1) as f64);
                assert!(
                    geometry
                        .regions
                        .iter()
                        .any(|r| ring_contains_or_touches(&r.polygon, q)),
                    "{q} is off the roads"
                );
                assert!(
                    !geometry
                        .obstacles
                        .iter()
                        .any(|o| ring_contains(&o.polygon, q)),
                    "{q} is in a building"
                );
            }
        }
        // The drone flies straight.
        let air = motion.length(SpeciesId(1), a, b).unwrap();
        assert!((air - problem.point(a).distance(problem.point(b))).abs() < 1e-9);
        assert!(motion.length(SpeciesId(0), a, b).unwrap() >= air - 1e-9);
    }
    // Writing keeps the file reference, not the scenario's places.
    let text = problem.to_json();
    assert!(text.contains("robocup-gml") && !text.contains("civilian-0\": ["));
    let (back, _) = Problem::parse(&text, Some(std::path::Path::new("/"))).unwrap();
    assert_eq!(back, problem);
}

#[test]
fn a_missing_or_broken_map_file_is_an_error() {
    let map = common::robocup_test_map();
    let missing = map.with_file_name("no-such-map.gml");
    let report = Problem::parse(&problem_text(&missing, 0.3), None).unwrap_err();
    assert!(
        report
            .errors()
            .any(|d| d.path.to_string() == "map.file" && d.message.contains("does not exist"))
    );
    let dir = std::env::temp_dir().join(format!("itags-gml-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let broken = dir.join("broken.gml");
    std::fs::write(
        &broken,
        "<rcr:map xmlns:rcr=\"urn:roborescue:map:gml\"><oops></rcr:map>",
    )
    .unwrap();
    let report = Problem::parse(&problem_text(&broken, 0.3), None).unwrap_err();
    assert!(
        report
            .errors()
            .any(|d| d.message.contains("cannot load the map")),
        "{}",
        report.render(None)
    );
    std::fs::remove_dir_all(&dir).ok();
}
