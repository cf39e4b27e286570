#![warn(missing_docs)]
#![forbid(unsafe_code)]
//! `itags`: trait-based task allocation, scheduling and motion planning for
//! heterogeneous robot teams, after "An Interleaved Approach to Trait-Based
//! Task Allocation and Scheduling" (Neville, Messing et al., ICRA 2021).
//!
//! Robots bring continuous traits (water, payload, ...); tasks require them,
//! in a network of precedence and mutual exclusion, on a map. A solution
//! says **who** does each task (a coalition per task), **when** (a schedule)
//! and **how** (collision-free paths), and [`verify()`] checks any solution
//! with code of its own.
//!
//! ```
//! use itags::{solve, verify, Problem, SolveOptions, Status};
//! let text = r#"{
//!   "format": "itags-problem/1", "name": "two-fires", "traits": ["water"],
//!   "map": "open",
//!   "species": [{"name": "truck", "traits": {"water": 5}, "speed": 2, "space": "ground"}],
//!   "robots": [{"name": "t1", "species": "truck", "at": [0, 0]},
//!              {"name": "t2", "species": "truck", "at": [0, 10]}],
//!   "tasks": [{"name": "small", "requires": {"water": 5}, "duration": 10, "from": [4, 0]},
//!             {"name": "large", "requires": {"water": 10}, "duration": 20, "from": [4, 10]}],
//!   "precedence": [["small", "large"]]
//! }"#;
//! let (problem, _warnings) = Problem::parse(text, None)?;
//! let outcome = solve(&problem, SolveOptions::from_problem(&problem));
//! assert_eq!(outcome.status, Status::Solved);
//! assert!(verify(&problem, &outcome.solution).is_empty());
//! // Both trucks fight the large fire after the small one: t1 is at the
//! // small fire at 2 s and done at 12 s, then drives 10 m at 2 m/s.
//! assert_eq!(outcome.solution.makespan, Some(12.0 + 5.0 + 20.0));
//! println!("makespan {} s", outcome.solution.makespan.unwrap());
//! # Ok::<(), itags::Report>(())
//! ```
//!
//! The modules follow the paper's layers, and each uses only those below
//! it (ARCHITECTURE.md; a test enforces it):
//!
//! - [`problem`]: the problem model, the `itags-problem/1` format,
//!   validation, allocations and trait arithmetic.
//! - [`solution`]: the `itags-solution/1` format and the verifier.
//! - [`motion`]: free space per species and the planners; implement
//!   [`SpacePlanner`] and pass it to [`motion::Motion::with_planner`] to
//!   use your own.
//! - [`schedule`]: the schedule of an allocation (precedence, mutual
//!   exclusion, travel; tabu search over orderings).
//! - [`allocate`]: ITAGS and ITAGS_S, the search over allocations guided by
//!   TETAQ; [`baselines`]: CFLA, CFLA2 and CCF beside it.
//! - [`solve`](mod@solve): one entry point for every algorithm.
//! - [`domain`]: problem generators and maps; [`render`]: pictures;
//!   [`experiment`]: suites of runs and their reports.

pub mod allocate;
pub mod baselines;
pub(crate) mod bitset;
mod bytes;
pub mod domain;
pub mod experiment;
pub mod files;
pub mod geometry;
pub mod motion;
mod names;
pub mod problem;
pub mod render;
pub mod schedule;
pub mod solution;
pub mod solve;
pub mod stats;
mod stop;
#[cfg(test)]
mod sweep;
pub mod world;

pub use motion::{MotionError, SpacePlanner};
pub use names::UnknownName;
pub use problem::{Algorithm, Allocation, Diagnostic, PlannerKind, Problem, Report};
pub use schedule::ScheduleError;
pub use solution::{SolutionFile, Status, Violation, verify};
pub use solve::{ByteSizeError, Outcome, SolveOptions, Solver, solve};
pub use stop::Cancel;

/// The examples of docs/library.md, run as doctests so the guide stays true.
#[cfg(doctest)]
#[doc = include_str!("../../../docs/library.md")]
struct LibraryGuide;
