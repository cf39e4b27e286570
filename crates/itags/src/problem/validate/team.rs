//! Checks that need robots, tasks and the map together: starting positions,
//! task points, trait capacity, and what is unused.

use super::map::blocked_reason;
use super::map::rosmap::GridCells;
use super::{Checker, item_name, root};
use crate::geometry::num;
use crate::problem::diagnostic::Diagnostic;
use crate::problem::traits::unmet;
use crate::problem::{PointId, Robot, Site, Species, Task};
use crate::world::{Blocked, MapBoxes, PolygonMap};

/// What the team checks share: the species, the robots whose species and
/// start resolved, and the map to stand on.
struct Team<'x> {
    species: &'x [Option<Species>],
    /// Robots whose species and start resolved, with their index.
    members: Vec<(usize, &'x Robot, &'x Species)>,
    /// How many robots there are, resolved or not.
    robots: usize,
    /// Whether every robot resolved.
    complete: bool,
    map: Option<&'x PolygonMap>,
    /// The map's polygons' boxes, for `stand`.
    boxes: Option<MapBoxes>,
    /// A ROS map's cells, for messages.
    grid: Option<&'x GridCells>,
}

impl Team<'_> {
    fn space_name(&self, c: &Checker, s: &Species) -> String {
        c.spaces[s.space.index()].clone()
    }

    /// Whether a robot of species `s` can stand at `p` (always on maps
    /// without polygons).
    fn stand(&self, c: &Checker, s: &Species, p: PointId) -> Result<(), Blocked> {
        self.map.zip(self.boxes.as_ref()).map_or(Ok(()), |(m, b)| {
            m.stand_among(b, s.space, c.points[p.index()], s.radius)
        })
    }
}

/// Checks that need robots, tasks and the map together: starting positions,
/// task points, trait capacity, and what is unused.
pub(super) fn team_checks(
    c: &mut Checker,
    species: &[Option<Species>],
    robots: &[Option<Robot>],
    tasks: &[Option<Task>],
    (map, grid): (Option<&PolygonMap>, Option<&GridCells>),
) {
    // Robots whose species and start resolved.
    let members: Vec<(usize, &Robot, &Species)> = robots
        .iter()
        .enumerate()
        .filter_map(|(i, r)| {
            let r = r.as_ref()?;
            Some((i, r, species[r.species.index()].as_ref()?))
        })
        .collect();
    let team = Team {
        species,
        complete: members.len() == robots.len(),
        members,
        robots: robots.len(),
        map,
        boxes: map.map(PolygonMap::boxes),
        grid,
    };

    starts(c, &team);
    for (ti, t) in tasks.iter().enumerate() {
        let Some(t) = t else { continue };
        if t.is_milestone() {
            continue;
        }
        let points_ok = task_points(c, &team, ti, t);
        capacity(c, &team, ti, t, points_ok);
    }
    unused(c, &team, tasks);
}

/// Every resolved robot must be able to stand where it starts.
fn starts(c: &mut Checker, team: &Team) {
    for &(i, r, s) in &team.members {
        if let (Err(b), Some(m)) = (team.stand(c, s, r.at.point), team.map) {
            let p = c.points[r.at.point.index()];
            let reason = blocked_reason(m, team.grid, b, p, s.radius, &team.space_name(c, s));
            c.error(
                Diagnostic::error(
                    root().key("robots").index(i).key("at"),
                    format!(
                        "robot cannot start at {}: {reason}",
                        c.points[r.at.point.index()]
                    ),
                )
                .item(item_name("robot", &r.name))
                .help(format!(
                    "move the robot to free space for species \"{}\"",
                    s.name
                )),
            );
        }
    }
}

/// Whether species `s` has some of the `n_traits` traits task `t` requires.
fn contributes(n_traits: usize, t: &Task, s: &Species) -> bool {
    (0..n_traits).any(|u| t.requires[u] > 0.0 && s.traits[u] > 0.0)
}

/// Task points: some contributing species must be able to stand there.
/// Returns whether that holds at both ends of task `ti`.
fn task_points(c: &mut Checker, team: &Team, ti: usize, t: &Task) -> bool {
    let n_traits = c.file.traits.len();
    let path = root().key("tasks").index(ti);
    let item = item_name("task", &t.name);
    let mut points_ok = true;
    let ends: &[(&str, Site)] = if t.to.point == t.from.point {
        &[("from", t.from)]
    } else {
        &[("from", t.from), ("to", t.to)]
    };
    for &(key, site) in ends {
        let helpers: Vec<&Species> = team
            .species
            .iter()
            .flatten()
            .filter(|s| contributes(n_traits, t, s))
            .collect();
        if helpers.is_empty() {
            continue; // reported by the capacity check
        }
        if helpers.iter().any(|s| team.stand(c, s, site.point).is_ok()) {
            continue;
        }
        points_ok = false;
        let m = team.map.expect("points are only blocked on polygon maps");
        let why: Vec<String> = helpers
            .iter()
            .map(|s| {
                let b = team.stand(c, s, site.point).unwrap_err();
                let p = c.points[site.point.index()];
                let space = team.space_name(c, s);
                format!(
                    "{}: {}",
                    s.name,
                    blocked_reason(m, team.grid, b, p, s.radius, &space)
                )
            })
            .collect();
        c.error(
            Diagnostic::error(
                path.key(key),
                format!(
                    "no species that can contribute to this task can stand at {} ({})",
                    c.points[site.point.index()],
                    why.join("; ")
                ),
            )
            .item(&item)
            .help("move the task point to free space, or change the obstacles"),
        );
    }
    points_ok
}

/// Capacity of task `ti`: the whole team, then those that can stand at
/// both ends (only when `points_ok` and every robot resolved).
fn capacity(c: &mut Checker, team: &Team, ti: usize, t: &Task, points_ok: bool) {
    let file = c.file;
    let path = root().key("tasks").index(ti);
    let item = item_name("task", &t.name);
    // Which species can stand at both ends: once per species, not per
    // robot and trait (400 robots x 400 tasks took seconds).
    let stands: Vec<bool> = team
        .species
        .iter()
        .map(|s| {
            s.as_ref().is_some_and(|s| {
                team.stand(c, s, t.from.point).is_ok() && team.stand(c, s, t.to.point).is_ok()
            })
        })
        .collect();
    for u in 0..file.traits.len() {
        let need = t.requires[u];
        if need <= 0.0 {
            continue;
        }
        let trait_name = &file.traits[u];
        let at = path.key("requires").member(
            file.tasks[ti]
                .requires
                .0
                .iter()
                .position(|(k, _)| k == trait_name)
                .unwrap_or(0),
            trait_name,
        );
        let total = team
            .members
            .iter()
            .map(|(_, _, s)| s.traits[u])
            .fold(0.0, |a, b| a + b);
        let (need_text, total_text) = (num(need), num(total));
        // Robots that did not resolve count as the best species, so that
        // the error is certain whatever they turn out to be.
        let best = team
            .species
            .iter()
            .flatten()
            .map(|s| s.traits[u])
            .fold(0.0, f64::max);
        let bound = total + (team.robots - team.members.len()) as f64 * best;
        if unmet(need, bound) > 0.0 {
            let has = if team.complete {
                format!("has only {total_text}")
            } else {
                format!("has at most {}", num(bound))
            };
            c.error(
                Diagnostic::error(
                    at,
                    format!("requires {trait_name} {need_text}, but the whole team {has}"),
                )
                .item(&item)
                .help(format!(
                    "lower the requirement or add robots with {trait_name}"
                )),
            );
            continue;
        }
        if !points_ok || !team.complete {
            continue;
        }
        // Folded from +0 (an empty sum of f64 is -0).
        let reachable = team
            .members
            .iter()
            .filter(|(_, r, _)| stands[r.species.index()])
            .map(|(_, _, s)| s.traits[u])
            .fold(0.0, |a, b| a + b);
        if unmet(need, reachable) > 0.0 {
            c.error(
                Diagnostic::error(
                    at,
                    format!(
                        "requires {trait_name} {need_text}, but the robots that can stand at the task's from and to have only {} (the team has {total_text})",
                        num(reachable)
                    ),
                )
                .item(&item)
                .help("move the task points to where robots with this trait can stand, or lower the requirement"),
            );
        }
    }
}

/// Warnings about what nothing uses: traits no task requires, robots that
/// can contribute to no task. Given only when every task resolved.
fn unused(c: &mut Checker, team: &Team, tasks: &[Option<Task>]) {
    let file = c.file;
    let n_traits = file.traits.len();
    let required: Vec<bool> = (0..n_traits)
        .map(|u| tasks.iter().flatten().any(|t| t.requires[u] > 0.0))
        .collect();
    if tasks.iter().all(Option::is_some) {
        for (u, name) in file.traits.iter().enumerate() {
            if !required[u] && c.traits.get(name) == Some(u) {
                c.diags.push(
                    Diagnostic::warning(
                        root().key("traits").index(u),
                        format!("no task requires trait \"{name}\""),
                    )
                    .item(item_name("trait", name))
                    .help("remove it, or ignore this if it is kept for other problems"),
                );
            }
        }
        for &(i, r, s) in &team.members {
            if !(0..n_traits).any(|u| required[u] && s.traits[u] > 0.0) {
                c.diags.push(
                    Diagnostic::warning(
                        root().key("robots").index(i),
                        "robot can contribute to no task: its species has none of the traits the tasks require",
                    )
                    .item(item_name("robot", &r.name))
                    .help("it will never be allocated; remove it or give its species useful traits"),
                );
            }
        }
    }
}
