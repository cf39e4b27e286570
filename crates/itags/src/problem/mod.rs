//! The problem model of the paper's Section III, read from and written to
//! `itags-problem/1` files.
//!
//! A [`Problem`] exists only after validation: every name is resolved to a
//! dense index, every number is finite and in range, precedence is acyclic,
//! and the team has enough of every trait. Later layers rely on this and do
//! not check again.
//!
//! ```
//! use itags::problem::Problem;
//! let text = r#"{
//!   "format": "itags-problem/1", "name": "one-box", "traits": ["payload"],
//!   "map": "open",
//!   "species": [{"name": "cart", "traits": {"payload": 5}, "speed": 1, "radius": 0.5, "space": "ground"}],
//!   "robots": [{"name": "c1", "species": "cart", "at": [0, 0]},
//!              {"name": "c2", "species": "cart", "at": [0, 2]}],
//!   "tasks": [{"name": "lift", "requires": {"payload": 8}, "duration": 10, "from": [3, 4]}]
//! }"#;
//! let (problem, warnings) = Problem::parse(text, None).unwrap();
//! assert!(warnings.is_empty());
//! assert_eq!(problem.desired_traits().get(0, 0), 8.0);
//! assert_eq!(problem.robot_traits().row(1), &[5.0]);
//! ```

mod allocation;
mod diagnostic;
pub mod file;
mod json;
mod locate;
mod network;
pub mod ranges;
mod solver;
pub mod traits;
mod validate;
mod write;

use std::path::Path;

pub use allocation::{Allocation, AllocationError, read_allocation};
pub use diagnostic::{Diagnostic, JsonPath, Location, Report, Segment, Severity, render};
pub use file::{PROBLEM_FORMAT, ProblemFile};
pub use json::to_pretty_json;
pub use network::TaskNetwork;
pub use solver::{Algorithm, PlannerKind, SolverDefaults};
pub use traits::TRAIT_TOLERANCE;

use crate::geometry::Point;
use crate::world::{Map, SpaceId, id_type};

id_type!(
    /// A column of the trait matrices.
    TraitId
);
id_type!(
    /// A species (`species[]`): robots of one kind share traits, speed,
    /// radius and space.
    SpeciesId
);
id_type!(
    /// A robot (`robots[]`): a row of Q.
    RobotId
);
id_type!(
    /// A task (`tasks[]`): a row of Y*.
    TaskId
);
id_type!(
    /// A named place (`places`), or one a map file's scenario defines.
    PlaceId
);
id_type!(
    /// One of the distinct points any motion query can need (robot starts,
    /// task configurations, places), numbered up front.
    PointId
);

/// A dense row-major matrix of trait values: Q (robots x traits) or
/// Y* (tasks x traits).
#[derive(Clone, Debug, PartialEq)]
pub struct TraitMatrix {
    cols: usize,
    data: Vec<f64>,
}

impl TraitMatrix {
    /// A `rows` x `cols` matrix of zeros.
    pub fn new(rows: usize, cols: usize) -> TraitMatrix {
        TraitMatrix {
            cols,
            data: vec![0.0; rows * cols],
        }
    }

    /// The number of rows (robots or tasks).
    pub fn rows(&self) -> usize {
        self.data.len().checked_div(self.cols).unwrap_or(0)
    }

    /// The number of columns (traits).
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Row `r`: one value per trait.
    pub fn row(&self, r: usize) -> &[f64] {
        &self.data[r * self.cols..(r + 1) * self.cols]
    }

    /// The value of trait `c` in row `r`.
    pub fn get(&self, r: usize, c: usize) -> f64 {
        self.data[r * self.cols + c]
    }

    fn row_mut(&mut self, r: usize) -> &mut [f64] {
        &mut self.data[r * self.cols..(r + 1) * self.cols]
    }
}

/// A kind of robot (`species[]`): what each of its robots brings and how it
/// moves.
#[derive(Clone, Debug, PartialEq)]
pub struct Species {
    /// Its name, unique among species.
    pub name: String,
    /// One value per trait column.
    pub traits: Vec<f64>,
    /// Travel speed, map units per second (positive).
    pub speed: f64,
    /// Radius of the disc the robot occupies, map units (0: a point).
    pub radius: f64,
    /// The space it moves in, which decides the obstacles that block it.
    pub space: SpaceId,
}

/// A point as the file gave it: coordinates, or a place (kept so that
/// writing the problem back keeps the name).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Site {
    /// Where it is.
    pub point: PointId,
    /// The place the file named, if it named one.
    pub place: Option<PlaceId>,
}

/// One robot of the team (`robots[]`).
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    /// Its name, unique among robots.
    pub name: String,
    /// Its species: traits, speed, radius, space.
    pub species: SpeciesId,
    /// Where it starts.
    pub at: Site,
}

/// A task (`tasks[]`): the traits its coalition must bring, how long it
/// takes, and where it starts and ends.
#[derive(Clone, Debug, PartialEq)]
pub struct Task {
    /// Its name, unique among tasks.
    pub name: String,
    /// One value per trait column; all zero for a milestone.
    pub requires: Vec<f64>,
    /// The static duration, in seconds.
    pub duration: f64,
    /// Where the coalition gathers to start it.
    pub from: Site,
    /// Where it ends (the coalition moves from `from` to `to` while working).
    pub to: Site,
    /// Whether the file gave `to` (it defaults to `from`).
    pub to_given: bool,
}

impl Task {
    /// A task that requires nothing needs no robot.
    pub fn is_milestone(&self) -> bool {
        self.requires.iter().all(|&v| v == 0.0)
    }
}

/// A named point (`places`): depot, hospital, ...
#[derive(Clone, Debug, PartialEq)]
pub struct Place {
    /// Its name, unique among places.
    pub name: String,
    /// Where it is.
    pub point: PointId,
    /// Defined by the map file's scenario rather than the problem file.
    pub from_map: bool,
}

/// A species name the problem does not have, with those it has.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown species \"{given}\"; known species: {}", known.join(", "))]
pub struct UnknownSpecies {
    /// The name given.
    pub given: String,
    /// The problem's species, in its order.
    pub known: Vec<String>,
}

/// A validated problem. Immutable; build one with [`Problem::parse`],
/// [`Problem::load`] or [`Problem::from_file`].
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    name: String,
    description: Option<String>,
    traits: Vec<String>,
    spaces: Vec<String>,
    species: Vec<Species>,
    robots: Vec<Robot>,
    tasks: Vec<Task>,
    places: Vec<Place>,
    points: Vec<Point>,
    map: Map,
    network: TaskNetwork,
    precedence: Vec<(TaskId, TaskId)>,
    mutex: Vec<(TaskId, TaskId)>,
    robot_traits: TraitMatrix,
    desired_traits: TraitMatrix,
    solver: file::SolverSpec,
}

/// A validated problem and the warnings found on the way.
pub type Validated = (Problem, Vec<Diagnostic>);

impl Problem {
    /// Reads and validates a problem from JSON text. `base` is the folder
    /// that relative map paths are resolved against (`None`: the current folder).
    pub fn parse(text: &str, base: Option<&Path>) -> Result<Validated, Report> {
        validate::parse(text, base)
    }

    /// Reads and validates a problem file.
    pub fn load(path: &Path) -> Result<Validated, Report> {
        let text = crate::files::read_text(path).map_err(|e| Report {
            diagnostics: vec![Diagnostic::error(
                JsonPath::root(),
                format!("cannot read {}: {e}", path.display()),
            )],
        })?;
        Problem::parse(&text, Some(path.parent().unwrap_or(Path::new("."))))
    }

    /// Validates a document built in code (by a generator, say).
    pub fn from_file(file: &ProblemFile, base: Option<&Path>) -> Result<Validated, Report> {
        validate::validate(file, base)
    }

    /// The document that reads back as this problem.
    pub fn to_file(&self) -> ProblemFile {
        write::to_file(self)
    }

    /// The problem as pretty-printed `itags-problem/1` JSON.
    pub fn to_json(&self) -> String {
        to_pretty_json(&self.to_file())
    }

    /// The problem's name (`name`).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// What the problem is about, if the file says (`description`).
    pub fn description(&self) -> Option<&str> {
        self.description.as_deref()
    }

    /// Trait names, in column order.
    pub fn traits(&self) -> &[String] {
        &self.traits
    }

    /// Space names (`ground`, `air`, ...), indexed by [`SpaceId`].
    pub fn spaces(&self) -> &[String] {
        &self.spaces
    }

    /// The species, indexed by [`SpeciesId`].
    pub fn species(&self) -> &[Species] {
        &self.species
    }

    /// The robots, indexed by [`RobotId`].
    pub fn robots(&self) -> &[Robot] {
        &self.robots
    }

    /// The tasks, indexed by [`TaskId`].
    pub fn tasks(&self) -> &[Task] {
        &self.tasks
    }

    /// The named places, the map scenario's included, indexed by [`PlaceId`].
    pub fn places(&self) -> &[Place] {
        &self.places
    }

    /// Every distinct point named in the problem, indexed by [`PointId`].
    pub fn points(&self) -> &[Point] {
        &self.points
    }

    /// The coordinates of a point.
    pub fn point(&self, id: PointId) -> Point {
        self.points[id.index()]
    }

    /// The map robots move on.
    pub fn map(&self) -> &Map {
        &self.map
    }

    /// Precedence among tasks (indices are [`TaskId`] indices).
    pub fn network(&self) -> &TaskNetwork {
        &self.network
    }

    /// Precedence pairs `(a, b)` (a ends before b starts) as the file gave
    /// them, without repeats.
    pub fn precedence(&self) -> &[(TaskId, TaskId)] {
        &self.precedence
    }

    /// Pairs of tasks that must not overlap in time.
    pub fn mutex(&self) -> &[(TaskId, TaskId)] {
        &self.mutex
    }

    /// Q: one row per robot, one column per trait.
    pub fn robot_traits(&self) -> &TraitMatrix {
        &self.robot_traits
    }

    /// Y*: one row per task, one column per trait.
    pub fn desired_traits(&self) -> &TraitMatrix {
        &self.desired_traits
    }

    /// Solver defaults the file carries, as written.
    pub fn solver_defaults(&self) -> &file::SolverSpec {
        &self.solver
    }

    /// Solver defaults the file carries, typed.
    pub fn solver_options(&self) -> SolverDefaults {
        SolverDefaults::from_spec(&self.solver)
    }

    /// The species of robot `r`.
    pub fn robot_species(&self, r: RobotId) -> &Species {
        &self.species[self.robots[r.index()].species.index()]
    }

    /// The task of that name, if there is one.
    pub fn task_by_name(&self, name: &str) -> Option<TaskId> {
        self.tasks
            .iter()
            .position(|t| t.name == name)
            .map(TaskId::from)
    }

    /// The species of that name, or why there is none, naming the known
    /// ones (the words of `itags path` and `itags.path`).
    pub fn species_named(&self, name: &str) -> Result<SpeciesId, UnknownSpecies> {
        match self.species.iter().position(|s| s.name == name) {
            Some(i) => Ok(SpeciesId::from(i)),
            None => Err(UnknownSpecies {
                given: name.to_string(),
                known: self.species.iter().map(|s| s.name.clone()).collect(),
            }),
        }
    }

    /// Where the place of that name is, if there is one.
    pub fn place_point(&self, name: &str) -> Option<Point> {
        let place = self.places.iter().find(|p| p.name == name)?;
        Some(self.point(place.point))
    }

    /// The robot of that name, if there is one.
    pub fn robot_by_name(&self, name: &str) -> Option<RobotId> {
        self.robots
            .iter()
            .position(|r| r.name == name)
            .map(RobotId::from)
    }

    /// A one-line summary: counts of robots, species, tasks, traits,
    /// precedence and mutex pairs.
    pub fn summary(&self) -> String {
        format!(
            "\"{}\": {} robots, {} species, {} tasks, {} traits, {} precedence, {} mutex",
            self.name,
            self.robots.len(),
            self.species.len(),
            self.tasks.len(),
            self.traits.len(),
            self.precedence.len(),
            self.mutex.len()
        )
    }
}
