//! From a [`Problem`] back to a [`ProblemFile`], for writing problems out:
//! the inverse of validation.

use super::file::{
    BoundsSpec, Entries, MapObject, MapSpec, ObstacleSpec, PROBLEM_FORMAT, PointSpec, ProblemFile,
    RegionSpec, RobotSpec, SolverSpec, SpeciesSpec, TaskSpec,
};
use super::{Problem, Site, TaskId};
use crate::world::{Map, MapFileFormat, MapSource, SpaceId};

/// The document that reads back as `p`.
pub(super) fn to_file(p: &Problem) -> ProblemFile {
    let traits = |row: &[f64]| {
        Entries(
            row.iter()
                .enumerate()
                .filter(|&(_, &v)| v != 0.0)
                .map(|(u, &v)| (p.traits[u].clone(), v))
                .collect(),
        )
    };
    let site = |s: Site| match s.place {
        Some(pl) => PointSpec::Place(p.places[pl.index()].name.clone()),
        None => PointSpec::At(p.point(s.point)),
    };
    let task_pair = |&(a, b): &(TaskId, TaskId)| {
        (
            p.tasks[a.index()].name.clone(),
            p.tasks[b.index()].name.clone(),
        )
    };
    ProblemFile {
        format: PROBLEM_FORMAT.to_string(),
        name: p.name.clone(),
        description: p.description.clone(),
        traits: p.traits.clone(),
        map: map_spec(p),
        places: Entries(
            p.places
                .iter()
                .filter(|pl| !pl.from_map)
                .map(|pl| (pl.name.clone(), p.point(pl.point)))
                .collect(),
        ),
        species: p
            .species
            .iter()
            .map(|s| SpeciesSpec {
                name: s.name.clone(),
                traits: traits(&s.traits),
                speed: s.speed,
                radius: s.radius,
                space: space_name(p, s.space),
            })
            .collect(),
        robots: p
            .robots
            .iter()
            .map(|r| RobotSpec {
                name: r.name.clone(),
                species: p.species[r.species.index()].name.clone(),
                at: site(r.at),
            })
            .collect(),
        tasks: p
            .tasks
            .iter()
            .map(|t| TaskSpec {
                name: t.name.clone(),
                requires: traits(&t.requires),
                duration: t.duration,
                from: site(t.from),
                to: t.to_given.then(|| site(t.to)),
            })
            .collect(),
        precedence: p.precedence.iter().map(task_pair).collect(),
        mutex: p.mutex.iter().map(task_pair).collect(),
        solver: (p.solver != SolverSpec::default()).then(|| p.solver.clone()),
    }
}

/// The `map` member of the document that reads back as `p`.
fn map_spec(p: &Problem) -> MapSpec {
    match &p.map {
        Map::Open => MapSpec::Open,
        Map::Polygons(m) => MapSpec::Object(MapObject {
            bounds: Some(BoundsSpec {
                min: m.bounds.min,
                max: m.bounds.max,
            }),
            obstacles: m
                .obstacles
                .iter()
                .map(|o| ObstacleSpec {
                    name: o.name.clone(),
                    polygon: o.polygon.clone(),
                    blocks: o.blocks.iter().map(|&s| space_name(p, s)).collect(),
                })
                .collect(),
            regions: m
                .regions
                .iter()
                .map(|r| RegionSpec {
                    name: r.name.clone(),
                    polygon: r.polygon.clone(),
                    spaces: r.spaces.iter().map(|&s| space_name(p, s)).collect(),
                })
                .collect(),
            ..MapObject::default()
        }),
        Map::File {
            file,
            source: MapSource::RobocupGml { scale },
            ..
        } => MapSpec::Object(MapObject {
            file: Some(file.clone()),
            format: Some(MapFileFormat::RobocupGml.name().to_string()),
            scale: *scale,
            ..MapObject::default()
        }),
        Map::File {
            file,
            source:
                MapSource::Ros {
                    blocks,
                    unknown,
                    convention,
                },
            ..
        } => MapSpec::Object(MapObject {
            ros: Some(file.clone()),
            blocks: blocks
                .as_ref()
                .map(|b| b.iter().map(|&s| space_name(p, s)).collect()),
            unknown: unknown.map(|u| u.name().to_string()),
            convention: convention.map(|c| c.name().to_string()),
            ..MapObject::default()
        }),
    }
}

/// The name of space `id`.
fn space_name(p: &Problem, id: SpaceId) -> String {
    p.spaces[id.index()].clone()
}
