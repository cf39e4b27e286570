//! The motion planners, and where the motion layer meets the verifier.

mod planners;
mod seams;
