//! Generated and mutated inputs: nothing crashes, every answer verifies (sized by ITAGS_FUZZ_SCALE).

mod extreme;
mod robustness;
mod solve_mutants;
