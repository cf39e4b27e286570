//! Problem generators: deterministic, valid, the promised sizes and
//! structure, and solvable (every solution verifies).

mod common;

use std::path::Path;

use itags::domain::emergency::Emergency;
use itags::domain::icra2021::Icra2021;
use itags::domain::mrta::Mrta;
use itags::domain::{rebase_map_file, MapKind, RobocupMapFile};
use itags::geometry::Point;
use itags::motion::{Motion, PlannerKind};
use itags::problem::{robocup, to_pretty_json, Map, PointId, Problem, SpeciesId};
use itags::solution::verify;
use itags::solve::{SolveOptions, Solver, Status};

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
    let itags::problem::Map::Polygons(m) = p.map() else {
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

/// Whether a robot of `species` can stand at `point` (the map's own rule:
/// bounds, blocking obstacles, and the centre inside the space's regions).
fn stands(p: &Problem, species: SpeciesId, point: PointId) -> bool {
    let s = &p.species()[species.index()];
    match p.map() {
        Map::Open => true,
        Map::Polygons(m) | Map::File { geometry: m, .. } => {
            m.stand(s.space, p.point(point), s.radius).is_ok()
        }
    }
}

/// The checks every generated problem must pass: the team covers every
/// requirement, and so do the robots that can get to each task (stand at
/// its ends and, with `motion`, travel from their start to `from` and on to
/// `to`).
fn assert_trait_feasible(p: &Problem, motion: Option<&Motion>) {
    let (q, y) = (p.robot_traits(), p.desired_traits());
    let reaches = |r: usize, t: usize| {
        let robot = &p.robots()[r];
        let task = &p.tasks()[t];
        let (s, from, to) = (robot.species, task.from.point, task.to.point);
        stands(p, s, from)
            && stands(p, s, to)
            && motion.is_none_or(|m| {
                m.length(s, robot.at.point, from).is_ok() && m.length(s, from, to).is_ok()
            })
    };
    for (t, task) in p.tasks().iter().enumerate() {
        if task.is_milestone() {
            continue;
        }
        let able: Vec<usize> = (0..p.robots().len()).filter(|&r| reaches(r, t)).collect();
        for (u, name) in p.traits().iter().enumerate() {
            let need = y.get(t, u);
            let team: f64 = (0..p.robots().len()).map(|r| q.get(r, u)).sum();
            let reachable: f64 = able.iter().map(|&r| q.get(r, u)).sum();
            assert!(
                team >= need - 1e-9,
                "{}: {name} {need} > team {team}",
                task.name
            );
            assert!(
                reachable >= need - 1e-9,
                "{}: {name} {need} > {reachable} of the robots that reach it",
                task.name
            );
        }
    }
}

fn task_named<'p>(p: &'p Problem, name: &str) -> &'p itags::problem::Task {
    &p.tasks()[p
        .task_by_name(name)
        .unwrap_or_else(|| panic!("no task {name}"))
        .index()]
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
                assert!(p
                    .mutex()
                    .iter()
                    .any(|&pair| pair == (shutoff, clear) || pair == (clear, shutoff)));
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
    // Interleaving prunes what the roofs rule out, and still solves.
    let (p, _) = Problem::from_file(&roofs.generate(0), None).unwrap();
    let outcome = Solver::new(&p, SolveOptions::default()).solve();
    assert_eq!(outcome.status, Status::Solved);
    assert!(outcome.stats.pruned_motion > 0);
    assert!(verify(&p, &outcome.solution).is_empty());
}

/// Where the place `name` is.
fn place(p: &Problem, name: &str) -> Point {
    let place = p.places().iter().find(|pl| pl.name == name);
    p.point(place.unwrap_or_else(|| panic!("no place {name}")).point)
}

/// The skills robot `r` has (trait columns `skill-*` of value 1); every
/// value is 0 or 1.
fn robot_skills(p: &Problem, r: usize) -> Vec<usize> {
    let q = p.robot_traits();
    (0..p.traits().len())
        .filter(|&u| {
            let v = q.get(r, u);
            assert!(v == 0.0 || v == 1.0, "robot {r}: {} = {v}", p.traits()[u]);
            p.traits()[u].starts_with("skill-") && v == 1.0
        })
        .collect()
}

/// The checks of every mrta problem: the form of issue 13, with `skills`
/// skills and `precedence` pairs asked for.
fn assert_mrta_form(p: &Problem, skills: usize, precedence: usize, return_depot: bool) {
    let n_robots = p.robots().len();
    let n_tasks = p.tasks().len() - usize::from(return_depot);
    let names: Vec<String> = (1..=skills).map(|s| format!("skill-{s}")).collect();
    assert_eq!(p.traits()[..skills], names[..]);
    assert_eq!(
        p.traits().len(),
        skills + if return_depot { n_robots } else { 0 }
    );
    assert!(matches!(p.map(), Map::Open));
    let depot = place(p, "depot");
    let mut covered = vec![false; skills];
    for (r, robot) in p.robots().iter().enumerate() {
        assert_eq!(robot.name, format!("robot-{}", r + 1));
        assert_eq!(
            p.point(robot.at.point),
            depot,
            "{} starts at the depot",
            robot.name
        );
        assert_eq!(p.robot_species(itags::problem::RobotId::from(r)).speed, 1.0);
        let has = robot_skills(p, r);
        assert!(!has.is_empty(), "{} has no skill", robot.name);
        for u in has {
            covered[u] = true;
        }
    }
    assert!(
        covered.iter().all(|&c| c),
        "a skill no robot has: {covered:?}"
    );
    let y = p.desired_traits();
    let mut sites = vec![depot];
    for (i, t) in p.tasks().iter().take(n_tasks).enumerate() {
        assert_eq!(t.name, format!("task-{}", i + 1));
        let needs: Vec<usize> = (0..skills).filter(|&u| y.get(i, u) > 0.0).collect();
        assert!(!needs.is_empty(), "{} needs nothing", t.name);
        assert!(needs.iter().all(|&u| y.get(i, u) == 1.0));
        assert!((skills..p.traits().len()).all(|u| y.get(i, u) == 0.0));
        // Every needed skill is some robot's.
        for &u in &needs {
            assert!((0..n_robots).any(|r| p.robot_traits().get(r, u) == 1.0));
        }
        assert!((50.0..=100.0).contains(&t.duration) && t.duration.fract() == 0.0);
        let at = p.point(t.from.point);
        assert_eq!(t.from.point, t.to.point);
        assert!([at.x, at.y]
            .iter()
            .all(|c| c.fract() == 0.0 && (0.0..=100.0).contains(c)));
        sites.push(at);
    }
    let distinct: std::collections::BTreeSet<(i64, i64)> =
        sites.iter().map(|s| (s.x as i64, s.y as i64)).collect();
    assert_eq!(distinct.len(), sites.len(), "two sites on one grid point");
    // The asked-for pairs among the tasks (as many as there are), distinct.
    let among: Vec<_> = p
        .precedence()
        .iter()
        .filter(|(a, b)| a.index() < n_tasks && b.index() < n_tasks)
        .collect();
    let possible = n_tasks * n_tasks.saturating_sub(1) / 2;
    assert_eq!(among.len(), precedence.min(possible));
    let unique: std::collections::BTreeSet<_> = among.iter().collect();
    assert_eq!(unique.len(), among.len(), "a pair twice");
}

#[test]
fn mrta_problems_are_deterministic_valid_and_skill_feasible() {
    for seed in 0..40 {
        let params = Mrta {
            skills: 1 + seed as usize % 5,
            precedence: seed as usize % 4,
            return_depot: seed % 2 == 1,
            ..Mrta::default()
        };
        let file = params.generate(seed);
        assert_eq!(
            to_pretty_json(&file),
            to_pretty_json(&params.generate(seed)),
            "seed {seed}: not byte-identical"
        );
        let (p, _) = Problem::from_file(&file, None)
            .unwrap_or_else(|r| panic!("seed {seed}: {}", r.render(None)));
        assert_eq!(file.name, format!("mrta-{seed}"));
        assert_eq!(p.robots().len(), 3, "seed {seed}");
        assert_eq!(p.tasks().len(), 8 + usize::from(params.return_depot));
        assert_mrta_form(&p, params.skills, params.precedence, params.return_depot);
        assert_trait_feasible(&p, None);
    }
    assert_ne!(Mrta::default().generate(1), Mrta::default().generate(2));
    // The precedence count changes the pairs only.
    for seed in 0..5 {
        let none = Mrta {
            precedence: 0,
            ..Mrta::default()
        }
        .generate(seed);
        let some = Mrta {
            precedence: 5,
            ..Mrta::default()
        }
        .generate(seed);
        assert_eq!((none.precedence.len(), some.precedence.len()), (0, 5));
        assert_eq!(
            (&none.species, &none.tasks, &none.places),
            (&some.species, &some.tasks, &some.places)
        );
    }
    // Pinned draws of seed 1, so that a seed keeps naming the same problem.
    let (p, _) = Problem::from_file(&Mrta::default().generate(1), None).unwrap();
    assert_eq!(place(&p, "depot"), Point::new(73.0, 37.0));
    let first = task_named(&p, "task-1");
    assert_eq!(
        (p.point(first.from.point), first.duration),
        (Point::new(85.0, 91.0), 59.0)
    );
}

#[test]
fn mrta_sizes_and_precedence_counts_are_what_was_asked() {
    // (robots, tasks, skills, precedence): impossible counts give every pair.
    let cases = [
        (1..=1, 1..=1, 4, 3),
        (2..=5, 3..=3, 2, 10),
        (4..=6, 10..=14, 8, 12),
        (3..=3, 5..=5, 1, 10),
        (7..=9, 20..=25, 6, 40),
        (2..=2, 0..=0, 2, 1),
    ];
    for (robots, tasks, skills, precedence) in cases {
        for seed in 0..8 {
            for return_depot in [false, true] {
                let params = Mrta {
                    robots: robots.clone(),
                    tasks: tasks.clone(),
                    skills,
                    precedence,
                    return_depot,
                };
                let (p, _) = Problem::from_file(&params.generate(seed), None)
                    .unwrap_or_else(|r| panic!("seed {seed}: {}", r.render(None)));
                assert!(robots.contains(&p.robots().len()), "seed {seed}");
                let n_tasks = p.tasks().len() - usize::from(return_depot);
                assert!(tasks.contains(&n_tasks), "seed {seed}");
                assert_mrta_form(&p, skills, precedence, return_depot);
                assert_trait_feasible(&p, None);
            }
        }
    }
    // 5 tasks have 10 pairs: asking for all of them orders the tasks totally.
    let all = Mrta {
        tasks: 5..=5,
        precedence: 100,
        ..Mrta::default()
    };
    let (p, _) = Problem::from_file(&all.generate(3), None).unwrap();
    assert_eq!(p.precedence().len(), 10);
    let order = p.network().topological_order();
    assert!(order.windows(2).all(|w| p.network().precedes(w[0], w[1])));
}

#[test]
fn mrta_return_depot_ends_with_everyone_at_the_end_depot() {
    let plain = Mrta {
        precedence: 2,
        ..Mrta::default()
    };
    let back = Mrta {
        return_depot: true,
        ..plain.clone()
    };
    for seed in 0..6 {
        let (p, _) = Problem::from_file(&back.generate(seed), None).unwrap();
        let (q, _) = Problem::from_file(&plain.generate(seed), None).unwrap();
        let n = p.robots().len();
        let end = p.task_by_name("end-depot").expect("the end task").index();
        assert_eq!(end, p.tasks().len() - 1);
        let task = &p.tasks()[end];
        assert_eq!(task.duration, 0.0);
        assert_eq!(task.from.point, task.to.point);
        let end_depot = place(&p, "end-depot");
        assert_eq!(p.point(task.from.point), end_depot);
        // Each robot has an end trait of its own, and the end task needs all.
        for r in 0..n {
            let u = p
                .traits()
                .iter()
                .position(|t| *t == format!("at-end-robot-{}", r + 1))
                .unwrap();
            assert_eq!(p.desired_traits().get(end, u), 1.0);
            for k in 0..n {
                let own = if k == r { 1.0 } else { 0.0 };
                assert_eq!(p.robot_traits().get(k, u), own);
            }
        }
        for t in 0..end {
            assert!(p
                .precedence()
                .iter()
                .any(|&(a, b)| (a.index(), b.index()) == (t, end)));
            assert!(p.network().precedes(t, end));
        }
        assert_eq!(p.precedence().len(), 2 + end);
        // The rest is the problem without the return.
        let facts = |p: &Problem, t: &itags::problem::Task| {
            (
                t.name.clone(),
                t.duration,
                t.requires.clone(),
                p.point(t.from.point),
            )
        };
        assert_eq!(end, q.tasks().len());
        for (a, b) in p.tasks().iter().zip(q.tasks()) {
            let mut b = facts(&q, b);
            b.2.resize(p.traits().len(), 0.0);
            assert_eq!(facts(&p, a), b);
        }
        assert_eq!(&p.precedence()[..2], q.precedence());
        for r in 0..n {
            assert_eq!(robot_skills(&p, r), robot_skills(&q, r));
        }

        let outcome = itags::solve(&p, itags::SolveOptions::default());
        assert_eq!(
            outcome.status,
            Status::Solved,
            "seed {seed}: {:?}",
            outcome.reason
        );
        let violations = itags::verify(&p, &outcome.solution);
        assert!(violations.is_empty(), "seed {seed}: {violations:?}");
        let makespan = outcome.solution.makespan.unwrap();
        let plans = outcome.solution.tasks.as_ref().unwrap();
        let last = plans.iter().find(|t| t.name == "end-depot").unwrap();
        let mut coalition = last.coalition.clone();
        coalition.sort();
        let team: Vec<String> = (1..=n).map(|k| format!("robot-{k}")).collect();
        assert_eq!(coalition, team, "seed {seed}");
        assert_eq!(last.end, makespan, "seed {seed}");
        assert!(plans.iter().all(|t| t.end <= last.start + 1e-9));
        // At speed 1 no robot is back before it has gone depot -> end depot.
        assert!(makespan >= place(&p, "depot").distance(end_depot) - 1e-9);
    }
}
