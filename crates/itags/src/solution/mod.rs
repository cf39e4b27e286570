//! Solutions: the `itags-solution/1` document, and the independent verifier
//! that checks one against its problem.

mod file;
pub mod verify;

pub use file::{Leg, RobotPlan, SOLUTION_FORMAT, SolutionFile, Status, TaskPlan};
pub use verify::{Rule, Violation, verify};
