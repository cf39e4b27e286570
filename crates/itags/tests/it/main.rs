//! The library's integration tests, one binary (one link of the library);
//! a module per layer of the library, fixtures in `common`. `tidy` stays apart: it reads
//! the sources, not the library.

mod common;

mod allocate;
mod baselines;
mod domain;
mod fuzz;
mod motion;
mod problem;
mod render;
mod schedule;
mod solution;
mod world;
