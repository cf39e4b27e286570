//! `itags`: trait-based task allocation, scheduling and motion planning for
//! heterogeneous robot teams, after "An Interleaved Approach to Trait-Based
//! Task Allocation and Scheduling" (Neville, Messing et al., ICRA 2021).
//!
//! The modules follow the paper's layers. Data flows one way: the problem
//! model feeds every layer; nothing here keeps global state.
//!
//! - [`problem`]: the problem model, the `itags-problem/1` format, validation.
//! - [`geometry`]: plane geometry shared by the layers and the verifier.
//! - [`domain`]: problem generators.

pub mod allocate;
pub mod baselines;
pub mod bitset;
mod bytes;
pub mod domain;
pub mod experiment;
pub mod geometry;
pub mod motion;
mod names;
pub mod problem;
pub mod render;
pub mod schedule;
pub mod solution;
pub mod solve;
pub mod stats;
