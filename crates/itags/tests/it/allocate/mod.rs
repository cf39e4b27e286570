//! The allocation search: end to end, anytime, improvement, the exact solver, the lower bound, cancelling.

mod anytime;
mod bound;
mod cancel;
mod exact;
mod improve;
mod solve;
