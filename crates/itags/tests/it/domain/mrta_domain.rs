//! The `mrta` generator: the skill benchmark's shape, sizes, precedence and
//! return depot, solved and verified.

use crate::common;

use common::generated::{assert_trait_feasible, task_named};
use itags::domain::mrta::Mrta;
use itags::geometry::Point;
use itags::problem::{Problem, to_pretty_json};
use itags::world::Map;

use itags::solve::Status;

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
        assert!(
            [at.x, at.y]
                .iter()
                .all(|c| c.fract() == 0.0 && (0.0..=100.0).contains(c))
        );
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
            assert!(
                p.precedence()
                    .iter()
                    .any(|&(a, b)| (a.index(), b.index()) == (t, end))
            );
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
