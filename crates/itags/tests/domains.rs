//! Problem generators: deterministic, valid, the promised sizes and
//! structure, and solvable (every solution verifies).

use itags::allocate::{SolveOptions, Solver, Status};
use itags::domain::icra2021::Icra2021;
use itags::problem::Problem;
use itags::solution::verify;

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
        map: itags::domain::icra2021::MapKind::City,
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
    assert_eq!(count("<polygon "), m.obstacles.len() + m.regions.len());
    assert_eq!(count("<circle "), p.robots().len());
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
    assert_eq!(count("height=\"14\""), members);
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    // Without a solution: no paths, no chart.
    let plain = itags::render::svg(&p, None);
    assert_eq!(plain.matches("<polyline ").count(), 0);
    assert!(!plain.contains("schedule (makespan"));
}
