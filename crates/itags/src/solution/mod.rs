//! Solutions: the `itags-solution/1` document, and the independent verifier
//! that checks one against its problem.

mod file;
pub mod verify;

pub use file::{Leg, RobotPlan, SolutionFile, Status, TaskPlan, SOLUTION_FORMAT};
pub use verify::{verify, Rule, Violation};
