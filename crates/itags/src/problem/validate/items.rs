//! The items of the problem one by one: species, robots and tasks, each
//! checked on its own and with its references resolved.

use super::names::Names;
use super::places::Sites;
use super::{Checker, item_name, root};
use crate::problem::diagnostic::{Diagnostic, JsonPath};
use crate::problem::file::SpeciesSpec;
use crate::problem::{Robot, Species, SpeciesId, Task, ranges};

/// Checks every species, then their names. A species is `None` when it
/// cannot be built at all.
pub(super) fn all_species<'f>(c: &mut Checker<'f>) -> (Vec<Option<Species>>, Names<'f>) {
    let file = c.file;
    let species: Vec<Option<Species>> = file
        .species
        .iter()
        .enumerate()
        .map(|(i, s)| species(c, s, root().key("species").index(i)))
        .collect();
    let species_names = Names::build(
        "species",
        file.species
            .iter()
            .enumerate()
            .map(|(i, s)| (root().key("species").index(i).key("name"), s.name.as_str())),
        &mut c.diags,
    );
    (species, species_names)
}

/// Checks one species.
fn species(c: &mut Checker, s: &SpeciesSpec, path: JsonPath) -> Option<Species> {
    let item = item_name("species", &s.name);
    let traits = c.trait_row(&s.traits, path.key("traits"), &item);
    let speed_ok = c.in_range(
        s.speed,
        path.key("speed"),
        &item,
        "speed",
        ranges::SPEED,
        (true, false),
    );
    let radius_ok = c.in_range(
        s.radius,
        path.key("radius"),
        &item,
        "radius",
        ranges::RADIUS,
        (false, true),
    );
    if s.space.trim().is_empty() {
        c.error(
            Diagnostic::error(path.key("space"), "space is empty")
                .item(&item)
                .help("name the space this species moves in, e.g. \"ground\" or \"air\""),
        );
        return None;
    }
    let space = c.space(&s.space);
    // Kept even with a bad speed or radius (already reported), so that checks
    // of the team's traits still count this species; the problem is not built.
    Some(Species {
        name: s.name.clone(),
        traits,
        speed: if speed_ok { s.speed } else { 1.0 },
        radius: if radius_ok { s.radius } else { 0.0 },
        space,
    })
}

/// Checks the robots' names, then each robot's species and start. A robot
/// is `None` when something of it did not resolve.
pub(super) fn robots(c: &mut Checker, species_names: &Names, sites: &Sites) -> Vec<Option<Robot>> {
    let file = c.file;
    let robot_names = Names::build(
        "robot",
        file.robots
            .iter()
            .enumerate()
            .map(|(i, r)| (root().key("robots").index(i).key("name"), r.name.as_str())),
        &mut c.diags,
    );
    let mut robots: Vec<Option<Robot>> = Vec::new();
    for (i, r) in file.robots.iter().enumerate() {
        let path = root().key("robots").index(i);
        let item = item_name("robot", &r.name);
        let sp = species_names.resolve(&r.species, &path.key("species"), &item, &mut c.diags);
        let at = sites.resolve(c, &r.at, path.key("at"), &item);
        robots.push(match (sp, at) {
            (Some(s), Some(at)) if robot_names.get(&r.name) == Some(i) => Some(Robot {
                name: r.name.clone(),
                species: SpeciesId::from(s),
                at,
            }),
            _ => None,
        });
    }
    robots
}

/// Checks the tasks' names, then each task's requirements, duration and
/// points. A task is `None` when something of it did not resolve.
pub(super) fn tasks<'f>(c: &mut Checker<'f>, sites: &Sites) -> (Vec<Option<Task>>, Names<'f>) {
    let file = c.file;
    let task_names = Names::build(
        "task",
        file.tasks
            .iter()
            .enumerate()
            .map(|(i, t)| (root().key("tasks").index(i).key("name"), t.name.as_str())),
        &mut c.diags,
    );
    let mut tasks: Vec<Option<Task>> = Vec::new();
    for (i, t) in file.tasks.iter().enumerate() {
        let path = root().key("tasks").index(i);
        let item = item_name("task", &t.name);
        let requires = c.trait_row(&t.requires, path.key("requires"), &item);
        let duration_ok = c.number(
            t.duration,
            path.key("duration"),
            &item,
            "duration",
            (false, ranges::DURATION),
        );
        let from = sites.resolve(c, &t.from, path.key("from"), &item);
        let to = match &t.to {
            Some(spec) => sites.resolve(c, spec, path.key("to"), &item),
            None => from,
        };
        tasks.push(match (from, to) {
            (Some(from), Some(to)) if duration_ok && task_names.get(&t.name) == Some(i) => {
                Some(Task {
                    name: t.name.clone(),
                    requires,
                    duration: t.duration,
                    from,
                    to,
                    to_given: t.to.is_some(),
                })
            }
            _ => None,
        });
    }
    (tasks, task_names)
}
