//! The independent verifier (in progress).
