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

pub mod diagnostic;
pub mod file;
mod json;
mod locate;
mod network;
pub mod robocup;
mod validate;
mod write;

use std::path::{Path, PathBuf};

pub use diagnostic::{render, Diagnostic, JsonPath, Location, Report, Severity};
pub use file::{ProblemFile, PROBLEM_FORMAT};
pub use json::to_pretty_json;
pub use network::TaskNetwork;
pub use validate::{ALGORITHMS, PLANNERS, TRAIT_TOLERANCE};

use crate::geometry::{disc_hits_ring, ring_contains, Point, Rect};

macro_rules! id_type {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub struct $name(pub u32);

        impl $name {
            pub fn index(self) -> usize {
                self.0 as usize
            }
        }

        impl From<usize> for $name {
            fn from(i: usize) -> $name {
                $name(i as u32)
            }
        }
    };
}

id_type!(
    /// A column of the trait matrices.
    TraitId
);
id_type!(
    /// A named space (`ground`, `air`, ...) that decides which obstacles apply.
    SpaceId
);
id_type!(SpeciesId);
id_type!(RobotId);
id_type!(TaskId);
id_type!(PlaceId);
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
    pub fn new(rows: usize, cols: usize) -> TraitMatrix {
        TraitMatrix {
            cols,
            data: vec![0.0; rows * cols],
        }
    }

    pub fn rows(&self) -> usize {
        self.data.len().checked_div(self.cols).unwrap_or(0)
    }

    pub fn cols(&self) -> usize {
        self.cols
    }

    pub fn row(&self, r: usize) -> &[f64] {
        &self.data[r * self.cols..(r + 1) * self.cols]
    }

    pub fn get(&self, r: usize, c: usize) -> f64 {
        self.data[r * self.cols + c]
    }

    fn row_mut(&mut self, r: usize) -> &mut [f64] {
        &mut self.data[r * self.cols..(r + 1) * self.cols]
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Species {
    pub name: String,
    /// One value per trait column.
    pub traits: Vec<f64>,
    pub speed: f64,
    pub radius: f64,
    pub space: SpaceId,
}

/// A point as the file gave it: coordinates, or a place (kept so that
/// writing the problem back keeps the name).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Site {
    pub point: PointId,
    pub place: Option<PlaceId>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    pub name: String,
    pub species: SpeciesId,
    pub at: Site,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Task {
    pub name: String,
    /// One value per trait column; all zero for a milestone.
    pub requires: Vec<f64>,
    /// The static duration, in seconds.
    pub duration: f64,
    pub from: Site,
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

#[derive(Clone, Debug, PartialEq)]
pub struct Place {
    pub name: String,
    pub point: PointId,
    /// Defined by the map file's scenario rather than the problem file.
    pub from_map: bool,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Obstacle {
    pub name: Option<String>,
    pub polygon: Vec<Point>,
    pub blocks: Vec<SpaceId>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    pub name: Option<String>,
    pub polygon: Vec<Point>,
    pub spaces: Vec<SpaceId>,
}

/// Bounds, obstacles and regions given in the problem file.
#[derive(Clone, Debug, PartialEq)]
pub struct PolygonMap {
    pub bounds: Rect,
    pub obstacles: Vec<Obstacle>,
    pub regions: Vec<Region>,
}

/// Why a disc cannot stand at a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Blocked {
    OutsideBounds,
    Obstacle(usize),
    OutsideRegions,
}

impl PolygonMap {
    /// Whether a robot of radius `r` moving in `space` can stand at `p`.
    ///
    /// The disc must lie inside the bounds and clear of every obstacle that
    /// blocks the space; for regions only the centre is checked (a disc may
    /// straddle adjacent regions; the motion layer checks the union exactly).
    pub fn stand(&self, space: SpaceId, p: Point, r: f64) -> Result<(), Blocked> {
        if !self.bounds.contains_disc(p, r) {
            return Err(Blocked::OutsideBounds);
        }
        if let Some(i) = self
            .obstacles
            .iter()
            .position(|o| o.blocks.contains(&space) && disc_hits_ring(&o.polygon, p, r))
        {
            return Err(Blocked::Obstacle(i));
        }
        let mut regions = self
            .regions
            .iter()
            .filter(|g| g.spaces.contains(&space))
            .peekable();
        if regions.peek().is_some() && !regions.any(|g| ring_contains(&g.polygon, p)) {
            return Err(Blocked::OutsideRegions);
        }
        Ok(())
    }
}

/// The supported formats of external map files.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MapFileFormat {
    RobocupGml,
}

impl MapFileFormat {
    pub const NAMES: &'static [&'static str] = &["robocup-gml"];

    pub fn name(self) -> &'static str {
        match self {
            MapFileFormat::RobocupGml => "robocup-gml",
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum Map {
    /// No obstacles: every straight line is a path.
    Open,
    Polygons(PolygonMap),
    /// A map in another file, loaded by the motion layer.
    File {
        /// As written in the problem.
        file: String,
        /// Resolved against the problem file's folder.
        path: PathBuf,
        format: MapFileFormat,
        /// As written (default 1).
        scale: Option<f64>,
        /// What the file holds, as bounds, obstacles and regions.
        geometry: PolygonMap,
    },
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
    /// that relative map paths are resolved against (`None`: not checked).
    pub fn parse(text: &str, base: Option<&Path>) -> Result<Validated, Report> {
        validate::parse(text, base)
    }

    /// Reads and validates a problem file.
    pub fn load(path: &Path) -> Result<Validated, Report> {
        let text = std::fs::read_to_string(path).map_err(|e| Report {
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

    pub fn name(&self) -> &str {
        &self.name
    }

    pub fn description(&self) -> Option<&str> {
        self.description.as_deref()
    }

    /// Trait names, in column order.
    pub fn traits(&self) -> &[String] {
        &self.traits
    }

    pub fn spaces(&self) -> &[String] {
        &self.spaces
    }

    pub fn species(&self) -> &[Species] {
        &self.species
    }

    pub fn robots(&self) -> &[Robot] {
        &self.robots
    }

    pub fn tasks(&self) -> &[Task] {
        &self.tasks
    }

    pub fn places(&self) -> &[Place] {
        &self.places
    }

    /// Every distinct point named in the problem, indexed by [`PointId`].
    pub fn points(&self) -> &[Point] {
        &self.points
    }

    pub fn point(&self, id: PointId) -> Point {
        self.points[id.index()]
    }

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

    /// Solver defaults the file carries.
    pub fn solver_defaults(&self) -> &file::SolverSpec {
        &self.solver
    }

    pub fn robot_species(&self, r: RobotId) -> &Species {
        &self.species[self.robots[r.index()].species.index()]
    }

    pub fn task_by_name(&self, name: &str) -> Option<TaskId> {
        self.tasks
            .iter()
            .position(|t| t.name == name)
            .map(TaskId::from)
    }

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
