//! Checks every generated problem must pass, for the generator tests.
#![allow(dead_code)] // each test file uses what it needs

use itags::motion::Motion;
use itags::problem::{PointId, Problem, SpeciesId};
use itags::world::Map;

/// Whether a robot of `species` can stand at `point` (the map's own rule:
/// bounds, blocking obstacles, and the centre inside the space's regions).
pub fn stands(p: &Problem, species: SpeciesId, point: PointId) -> bool {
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
pub fn assert_trait_feasible(p: &Problem, motion: Option<&Motion>) {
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

/// The task called `name`.
pub fn task_named<'p>(p: &'p Problem, name: &str) -> &'p itags::problem::Task {
    &p.tasks()[p
        .task_by_name(name)
        .unwrap_or_else(|| panic!("no task {name}"))
        .index()]
}
