//! Problem generators: deterministic, valid, the promised sizes and
//! structure, and solvable (every solution verifies).

use crate::common;

use common::generated::{assert_trait_feasible, stands, task_named};

use std::path::Path;

use itags::domain::emergency::Emergency;
use itags::domain::icra2021::Icra2021;
use itags::domain::{MapKind, RobocupMapFile, rebase_map_file};
use itags::geometry::Point;
use itags::motion::{Motion, PlannerKind};
use itags::problem::{Problem, SpeciesId, to_pretty_json};
use itags::solution::verify;
use itags::solve::{SolveOptions, Solver, Status};
use itags::world::{Map, robocup};

#[test]
fn icra2021_problems_have_the_papers_shape() {
    for seed in 0..30 {
        let file = Icra2021::default().generate(seed);
        assert_eq!(
            file,
            Icra2021::default().generate(seed),
            "not deterministic"
        );
        let (p, warnings) = Problem::from_file(&file, None)
            .unwrap_or_else(|r| panic!("seed {seed}: {}", r.render(None)));
        assert!((6..=12).contains(&p.robots().len()));
        assert!((12..=45).contains(&p.tasks().len()));
        // Only payload is ever required; speed and map class are warned about.
        assert_eq!(p.traits(), ["speed", "map_class", "payload"]);
        for t in 0..p.tasks().len() {
            assert_eq!(p.desired_traits().get(t, 0), 0.0);
            assert_eq!(p.desired_traits().get(t, 1), 0.0);
        }
        assert_eq!(warnings.len(), 2, "{warnings:?}");
        // Everyone starts at the hangar.
        let hangar = p
            .places()
            .iter()
            .find(|pl| pl.name == "hangar")
            .unwrap()
            .point;
        assert!(p.robots().iter().all(|r| r.at.point == hangar));
        // Fires: water before supplies before repair, with their numbers.
        for (i, t) in p.tasks().iter().enumerate() {
            if t.name.starts_with("repair-") {
                assert_eq!((t.duration, p.desired_traits().get(i, 2)), (3600.0, 1.0));
                let supplies = p
                    .task_by_name(&t.name.replace("repair", "supplies"))
                    .unwrap();
                let water = p.task_by_name(&t.name.replace("repair", "water")).unwrap();
                assert!(p.network().precedes(water.index(), supplies.index()));
                assert!(p.network().precedes(supplies.index(), i));
            }
            if t.name.starts_with("food-") {
                let need = p.desired_traits().get(i, 2);
                assert!((3.0..=4.9).contains(&need) && t.duration == 300.0);
            }
        }
    }
    assert_ne!(
        Icra2021::default().generate(1),
        Icra2021::default().generate(2)
    );
    let (p, _) = Problem::from_file(&Icra2021::large().generate(5), None).unwrap();
    assert_eq!((p.robots().len(), p.tasks().len()), (20, 40));
}

#[test]
fn icra2021_problems_solve_and_verify() {
    let small = Icra2021 {
        robots: 6..=8,
        tasks: 12..=16,
        ..Icra2021::default()
    };
    let city = Icra2021 {
        map: itags::domain::MapKind::City,
        ..small.clone()
    };
    for seed in 0..4 {
        let params = if seed % 2 == 0 { &small } else { &city };
        let (p, _) = Problem::from_file(&params.generate(seed), None).unwrap();
        let outcome = Solver::new(&p, SolveOptions::default()).solve();
        assert_eq!(
            outcome.status,
            Status::Solved,
            "seed {seed}: {:?}",
            outcome.reason
        );
        assert!(verify(&p, &outcome.solution).is_empty());
    }
}

#[test]
fn render_draws_every_obstacle_robot_task_and_leg() {
    let path = std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/small.json"
    ));
    let (p, _) = Problem::load(path).unwrap();
    let outcome = Solver::new(&p, SolveOptions::default()).solve();
    let svg = itags::render::svg(&p, Some(&outcome.solution));
    let count = |needle: &str| svg.matches(needle).count();
    let itags::world::Map::Polygons(m) = p.map() else {
        panic!()
    };
    assert_eq!(count(r#"<polygon class="obstacle""#), m.obstacles.len());
    assert_eq!(count(r#"<polygon class="region""#), m.regions.len());
    // A marker per robot start and a dot per named place.
    assert_eq!(count(r#"class="robot-start""#), p.robots().len());
    assert_eq!(count(r#"class="place""#), p.places().len());
    assert_eq!(count("<title>task "), p.tasks().len());
    let legs: usize = outcome
        .solution
        .robots
        .iter()
        .flatten()
        .map(|r| r.legs.len())
        .sum();
    assert!(count("<polyline ") >= legs);
    // Gantt: one task bar per (task, member).
    let members: usize = outcome
        .solution
        .tasks
        .iter()
        .flatten()
        .map(|t| t.coalition.len())
        .sum();
    assert_eq!(count(r#"class="task-bar""#), members);
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    // Without a solution: no paths, no chart.
    let plain = itags::render::svg(&p, None);
    assert_eq!(plain.matches("<polyline ").count(), 0);
    assert!(!plain.contains("schedule (makespan"));
}

#[test]
fn emergency_problems_are_deterministic_valid_and_trait_feasible() {
    let mut large_fires = 0;
    let mut roofs = 0;
    for seed in 0..32 {
        let params = Emergency {
            map: if seed % 4 == 3 {
                MapKind::City
            } else {
                MapKind::Blocks
            },
            ..Emergency::default()
        };
        let file = params.generate(seed);
        assert_eq!(
            to_pretty_json(&file),
            to_pretty_json(&params.generate(seed)),
            "seed {seed}: not byte-identical"
        );
        let (p, warnings) = Problem::from_file(&file, None)
            .unwrap_or_else(|r| panic!("seed {seed}: {}", r.render(None)));
        assert!(warnings.is_empty(), "seed {seed}: {warnings:?}");
        assert!((6..=12).contains(&p.robots().len()), "seed {seed}");
        assert!((12..=45).contains(&p.tasks().len()), "seed {seed}");
        assert_eq!(
            p.traits(),
            ["water", "medical", "payload", "lift", "survey"]
        );
        let names: Vec<&str> = p.species().iter().map(|s| s.name.as_str()).collect();
        assert_eq!(
            names,
            ["fire-truck", "ambulance", "crane", "supply-truck", "drone"]
        );
        // Motion on a few (it is the slow part); standing on all.
        let motion = (seed % 8 == 0).then(|| Motion::new(&p, PlannerKind::Visibility, 0));
        assert_trait_feasible(&p, motion.as_ref());

        let net = p.network();
        let mut clears = 0;
        for (i, t) in p.tasks().iter().enumerate() {
            let id = |name: String| p.task_by_name(&name).unwrap().index();
            if let Some(k) = t.name.strip_prefix("clear-") {
                clears += 1;
                // Survey, then clear the rubble, then rebuild.
                assert!(net.precedes(id(format!("survey-{k}")), i));
                assert!(net.precedes(i, id(format!("rebuild-{k}"))));
                let shutoff = p.task_by_name(&format!("shutoff-{k}")).unwrap();
                let clear = p.task_by_name(&t.name).unwrap();
                assert!(
                    p.mutex()
                        .iter()
                        .any(|&pair| pair == (shutoff, clear) || pair == (clear, shutoff))
                );
                assert_eq!(
                    t.from.point,
                    task_named(&p, &format!("rebuild-{k}")).from.point
                );
                assert!(p.desired_traits().get(i, 3) >= 3.0);
            }
            if let Some(k) = t.name.strip_prefix("extinguish-") {
                assert!(net.precedes(i, id(format!("inspect-{k}"))));
                let water = p.desired_traits().get(i, 0);
                assert!((2.0..=8.0).contains(&water), "{water}");
                if water > 4.0 {
                    // More than one fire truck holds, and the team has more.
                    large_fires += 1;
                    assert_eq!(t.duration, 1800.0);
                }
            }
            if let Some(k) = t.name.strip_prefix("carry-") {
                assert!(net.precedes(id(format!("stabilise-{k}")), i));
                let to = p.places().iter().find(|pl| pl.point == t.to.point).unwrap();
                assert!(to.name.starts_with("hospital-"), "{}", to.name);
            }
            if t.name.starts_with("airdrop-") {
                // Only the air reaches a roof.
                roofs += 1;
                for (s, species) in p.species().iter().enumerate() {
                    let ground = p.spaces()[species.space.index()] == "ground";
                    assert_eq!(
                        stands(&p, SpeciesId(s as u32), t.to.point),
                        !ground,
                        "{}",
                        t.name
                    );
                }
            }
        }
        assert!(clears >= 1, "seed {seed}: no damaged building");
    }
    assert!(large_fires >= 3 && roofs >= 3, "{large_fires} {roofs}");
    assert_ne!(
        Emergency::default().generate(1),
        Emergency::default().generate(2)
    );
}

#[test]
fn emergency_sizes_follow_the_ranges_and_small_teams_stay_feasible() {
    for (robots, tasks) in [(3..=4, 5..=7), (1..=2, 1..=3), (15..=20, 50..=60)] {
        for seed in 0..6 {
            let params = Emergency {
                robots: robots.clone(),
                tasks: tasks.clone(),
                map: MapKind::Blocks,
            };
            let (p, _) = Problem::from_file(&params.generate(seed), None)
                .unwrap_or_else(|r| panic!("seed {seed}: {}", r.render(None)));
            assert!(robots.contains(&p.robots().len()), "seed {seed}");
            assert!(tasks.contains(&p.tasks().len()), "seed {seed}");
            assert_trait_feasible(&p, None);
        }
    }
}

#[test]
fn emergency_problems_solve_and_verify() {
    let params = Emergency {
        robots: 6..=7,
        tasks: 10..=12,
        map: MapKind::Blocks,
    };
    for seed in 0..2 {
        let (p, _) = Problem::from_file(&params.generate(seed), None).unwrap();
        let options = SolveOptions {
            node_limit: Some(20_000),
            ..SolveOptions::default()
        };
        let outcome = Solver::new(&p, options).solve();
        assert_eq!(
            outcome.status,
            Status::Solved,
            "seed {seed}: {:?}",
            outcome.reason
        );
        let violations = verify(&p, &outcome.solution);
        assert!(violations.is_empty(), "seed {seed}: {violations:?}");
    }
}

/// The test map's scenario places by kind (`refuge`, `civilian`, ...).
fn scenario_points(path: &Path, kinds: &[&str]) -> Vec<Point> {
    robocup::load(path, 1.0)
        .unwrap()
        .places
        .into_iter()
        .filter(|(name, _)| kinds.iter().any(|k| name.rsplit_once('-').unwrap().0 == *k))
        .map(|(_, p)| p)
        .collect()
}

/// Writes `file` into a fresh folder, with its map path rebased, and loads
/// it from there.
fn write_and_load(file: &itags::problem::file::ProblemFile, tag: &str) -> Problem {
    let dir = std::env::temp_dir().join(format!("itags-domains-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut file = file.clone();
    rebase_map_file(&mut file, &dir).unwrap();
    let itags::problem::file::MapSpec::Object(map) = &file.map else {
        panic!("a map file")
    };
    let written = map.file.as_deref().unwrap();
    assert!(Path::new(written).is_relative(), "{written}");
    let target = dir.join(format!("{}.json", file.name));
    std::fs::write(&target, to_pretty_json(&file)).unwrap();
    let (p, _) = Problem::load(&target).unwrap_or_else(|r| panic!("{}: {}", tag, r.render(None)));
    std::fs::remove_dir_all(&dir).ok();
    p
}

#[test]
fn both_domains_use_the_robocup_scenario() {
    let path = common::robocup_test_map();
    let map = MapKind::Robocup(RobocupMapFile::load(&path, 1.0).unwrap());
    assert_eq!(
        map,
        MapKind::named(path.to_str().unwrap(), None).unwrap(),
        "a .gml path names a RoboCup map"
    );
    let refuges = scenario_points(&path, &["refuge"]);
    let civilians = scenario_points(&path, &["civilian"]);
    let agents = scenario_points(&path, &["firebrigade", "policeforce", "ambulanceteam"]);
    assert!(!refuges.is_empty() && !civilians.is_empty() && agents.len() == 3);
    for seed in 0..4 {
        let files = [
            Icra2021 {
                map: map.clone(),
                ..Icra2021::default()
            }
            .generate(seed),
            Emergency {
                map: map.clone(),
                ..Emergency::default()
            }
            .generate(seed),
        ];
        for file in files {
            let (p, _) = Problem::from_file(&file, None)
                .unwrap_or_else(|r| panic!("{} : {}", file.name, r.render(None)));
            assert!(matches!(p.map(), Map::File { .. }));
            let back = write_and_load(&file, &file.name);
            let geometry = |p: &Problem| match p.map() {
                Map::File { geometry, .. } => geometry.clone(),
                _ => panic!("a map file"),
            };
            assert!(
                back.points() == p.points()
                    && back.places() == p.places()
                    && back.tasks() == p.tasks()
                    && back.robots() == p.robots()
                    && geometry(&back) == geometry(&p),
                "{}: differs when loaded from where it was written",
                file.name
            );
            let motion = Motion::new(&p, PlannerKind::Visibility, 0);
            assert_trait_feasible(&p, Some(&motion));
            // Robot r starts at agent r, cycling.
            for (r, robot) in p.robots().iter().enumerate() {
                assert_eq!(p.point(robot.at.point), agents[r % agents.len()]);
            }
            let mut survivors = 0;
            for t in p.tasks() {
                let (from, to) = (p.point(t.from.point), p.point(t.to.point));
                let kind = t.name.rsplit_once('-').unwrap().0;
                if matches!(kind, "carry" | "hospital-meds" | "healed") {
                    assert!(refuges.contains(&to), "{} to {to}", t.name);
                }
                if matches!(kind, "treat" | "stabilise" | "carry") {
                    survivors += 1;
                    assert!(civilians.contains(&from), "{} from {from}", t.name);
                }
                if matches!(kind, "medicine" | "food") && file.name.starts_with("icra") {
                    survivors += 1;
                    assert!(civilians.contains(&to), "{} to {to}", t.name);
                }
                if matches!(kind, "medicine" | "food" | "water" | "supplies" | "airdrop") {
                    // The depot: the first agent (the map has no centre).
                    assert_eq!(from, agents[0], "{}", t.name);
                }
            }
            assert!(survivors > 0, "{}", file.name);
        }
    }
}

#[test]
fn a_robocup_emergency_problem_solves_and_verifies() {
    let path = common::robocup_test_map();
    let params = Emergency {
        robots: 6..=6,
        tasks: 9..=10,
        map: MapKind::Robocup(RobocupMapFile::load(&path, 1.0).unwrap()),
    };
    let (p, _) = Problem::from_file(&params.generate(3), None).unwrap();
    let options = SolveOptions {
        node_limit: Some(20_000),
        ..SolveOptions::default()
    };
    let outcome = Solver::new(&p, options).solve();
    assert_eq!(outcome.status, Status::Solved, "{:?}", outcome.reason);
    let violations = verify(&p, &outcome.solution);
    assert!(violations.is_empty(), "{violations:?}");
}

#[test]
fn map_names_parse() {
    use itags::domain::MapKindError;
    assert_eq!("blocks".parse::<MapKind>().unwrap(), MapKind::Blocks);
    assert_eq!(MapKind::named("city", Some(1.0)).unwrap(), MapKind::City);
    let e = MapKind::named("city", Some(0.001)).unwrap_err();
    assert!(matches!(e, MapKindError::Scale(s, _) if s == 0.001));
    assert!(e.to_string().contains("RoboCup map file"), "{e}");
    let e = "harbour".parse::<MapKind>().unwrap_err();
    assert!(matches!(e, MapKindError::Unknown(_)));
    assert!(e.to_string().contains("unknown map"), "{e}");
    let missing = MapKind::named("no/such/map.gml", None).unwrap_err();
    assert!(matches!(missing, MapKindError::Robocup(_)));
    assert!(missing.to_string().contains("cannot read"), "{missing}");
}

#[test]
fn roof_survivors_are_for_the_air_only_and_leave_the_rest_alone() {
    let roofs = Icra2021 {
        roof_survivors: 0.5,
        ..Icra2021::default()
    };
    let mut on_roofs = 0;
    for seed in 0..12 {
        let plain = Icra2021::default().generate(seed);
        let file = roofs.generate(seed);
        assert_eq!(file, roofs.generate(seed), "not deterministic");
        let (p, _) = Problem::from_file(&file, None)
            .unwrap_or_else(|r| panic!("seed {seed}: {}", r.render(None)));
        let (q, _) = Problem::from_file(&plain, None).unwrap();
        // The same tasks, durations and requirements as the paper's problem
        // of the seed: only survivor sites move.
        assert_eq!(p.tasks().len(), q.tasks().len());
        for (a, b) in p.tasks().iter().zip(q.tasks()) {
            assert_eq!((&a.name, a.duration), (&b.name, b.duration));
        }
        assert_eq!(p.desired_traits(), q.desired_traits());
        assert_trait_feasible(&p, None);
        let aerial = p.species().iter().position(|s| s.name == "aerial").unwrap();
        for pl in p
            .places()
            .iter()
            .filter(|pl| pl.name.starts_with("roof-survivor-"))
        {
            on_roofs += 1;
            // On a roof: the air stands there, no ground species does.
            for (s, species) in p.species().iter().enumerate() {
                assert_eq!(
                    stands(&p, SpeciesId::from(s), pl.point),
                    s == aerial,
                    "seed {seed}: {} at {}",
                    species.name,
                    pl.name
                );
            }
        }
        if p.places()
            .iter()
            .any(|pl| pl.name.starts_with("roof-survivor-"))
        {
            let aerials = p
                .robots()
                .iter()
                .filter(|r| r.species.index() == aerial)
                .count();
            assert!(aerials >= 2, "seed {seed}: {aerials} aerial robots");
        }
    }
    assert!(
        on_roofs >= 12,
        "only {on_roofs} roof survivors in 12 problems"
    );
    // The search leaves out the robots the roofs rule out, and still
    // solves: every roof task's coalition flies.
    let (p, _) = Problem::from_file(&roofs.generate(0), None).unwrap();
    let outcome = Solver::new(&p, SolveOptions::default()).solve();
    assert_eq!(outcome.status, Status::Solved);
    assert!(verify(&p, &outcome.solution).is_empty());
    let roof_points: Vec<_> = p
        .places()
        .iter()
        .filter(|pl| pl.name.starts_with("roof-survivor-"))
        .map(|pl| pl.point)
        .collect();
    let allocation = outcome.solution.allocation.as_ref().unwrap();
    let mut roof_tasks = 0;
    for task in p
        .tasks()
        .iter()
        .filter(|t| roof_points.contains(&t.from.point))
    {
        roof_tasks += 1;
        for name in &allocation[&task.name] {
            let robot = p.robots().iter().find(|r| &r.name == name).unwrap();
            assert_eq!(
                robot.species.index(),
                aerial_of(&p),
                "{name} on {}",
                task.name
            );
        }
    }
    assert!(roof_tasks > 0, "no roof task in seed 0");
}

fn aerial_of(p: &Problem) -> usize {
    p.species().iter().position(|s| s.name == "aerial").unwrap()
}
