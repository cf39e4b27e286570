//! The `itags-solution/1` document, key for key with FORMAT.md.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use strum::{Display, EnumIter, EnumString, IntoStaticStr};

use crate::geometry::Point;
use crate::names::{UnknownName, serde_by_name, unknown};

/// The format tag this build reads and writes.
pub const SOLUTION_FORMAT: &str = "itags-solution/1";

/// An `itags-solution/1` document: the allocation, the schedule and the paths of a solution, or why there is none, and the run's stats.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SolutionFile {
    /// Always [`SOLUTION_FORMAT`].
    pub format: String,
    /// The problem's name.
    pub problem: String,
    /// `solved`, or why there is no solution (`infeasible`, `limit`, ...).
    pub status: Status,
    /// Why there is no solution, in words (absent when solved).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// When the last task ends, seconds (when solved).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub makespan: Option<f64>,
    /// Task name to the names of its coalition's robots.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub allocation: Option<BTreeMap<String, Vec<String>>>,
    /// Every task, in the schedule's order (when solved).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tasks: Option<Vec<TaskPlan>>,
    /// Every robot, in problem order (when solved).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robots: Option<Vec<RobotPlan>>,
    /// The options the run used and what it measured; the keys depend on the algorithm (FORMAT.md).
    #[serde(default)]
    pub stats: serde_json::Map<String, serde_json::Value>,
}

impl SolutionFile {
    /// A solution: status `solved`, no reason, no stats yet.
    pub fn solved(
        problem: &str,
        makespan: f64,
        allocation: BTreeMap<String, Vec<String>>,
        tasks: Vec<TaskPlan>,
        robots: Vec<RobotPlan>,
    ) -> SolutionFile {
        SolutionFile {
            format: SOLUTION_FORMAT.to_string(),
            problem: problem.to_string(),
            status: Status::Solved,
            reason: None,
            makespan: Some(makespan),
            allocation: Some(allocation),
            tasks: Some(tasks),
            robots: Some(robots),
            stats: serde_json::Map::new(),
        }
    }

    /// Sets `stats` to `stats` written as a JSON object (its fields in
    /// order); anything that does not serialise to an object leaves it empty.
    pub fn set_stats(&mut self, stats: &impl Serialize) {
        self.stats = match serde_json::to_value(stats) {
            Ok(serde_json::Value::Object(map)) => map,
            _ => serde_json::Map::new(),
        };
    }
}

/// How a run ended: the `status` of a solution file.
///
/// ```
/// use itags::solution::Status;
/// assert_eq!("limit".parse::<Status>(), Ok(Status::Limit));
/// assert_eq!(Status::Solved.to_string(), "solved");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Display, EnumIter, EnumString, IntoStaticStr)]
#[strum(parse_err_ty = UnknownName, parse_err_fn = unknown_status)]
pub enum Status {
    /// Every task has a coalition, a time and paths.
    #[strum(serialize = "solved")]
    Solved,
    /// No allocation can work; the reason says why.
    #[strum(serialize = "infeasible")]
    Infeasible,
    /// A time, node or memory limit ended the run first.
    #[strum(serialize = "limit")]
    Limit,
    /// A baseline ended with tasks it could not complete (the reason names
    /// them); nothing more could happen.
    #[strum(serialize = "incomplete")]
    Incomplete,
}

fn unknown_status(s: &str) -> UnknownName {
    unknown::<Status>("status", s)
}

impl Status {
    /// The name in files.
    pub fn name(self) -> &'static str {
        self.into()
    }
}

serde_by_name!(Status);

/// One task of a solution: its coalition, its interval and each member's execution path.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TaskPlan {
    /// The task's name.
    pub name: String,
    /// The names of the robots that do it.
    pub coalition: Vec<String>,
    /// When every member is there and work starts, seconds.
    pub start: f64,
    /// When it ends: start + duration + the slowest member's path, seconds.
    pub end: f64,
    /// Each member's execution path, from the task's `from` to its `to`.
    pub paths: BTreeMap<String, Vec<Point>>,
}

/// One robot of a solution: its travels between its tasks.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobotPlan {
    /// The robot's name.
    pub name: String,
    /// The robot's travels in order, one before each of its tasks.
    pub legs: Vec<Leg>,
}

/// One travel of a robot, to the start of one of its tasks.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Leg {
    /// The task it travels to.
    pub to_task: String,
    /// When it leaves, seconds: when its previous task ends, or 0.
    pub depart: f64,
    /// When it arrives: depart + path length / speed, seconds.
    pub arrive: f64,
    /// From where the robot was (its `at`, or the previous task's `to`) to
    /// the task's `from`.
    pub path: Vec<Point>,
}
