//! The ranges a problem's numbers must lie in. Within them every time the
//! solver computes (travel, execution, a makespan over thousands of tasks)
//! stays finite and keeps sub-second precision, and every clearance test
//! keeps its margin; validation rejects a number outside them, naming it.
//! docs/format.md lists them.

/// Coordinates (points, map bounds, polygon vertices), metres from the
/// origin in x and in y: 10,000 km.
pub const COORDINATE: f64 = 1e7;
/// Task durations, seconds: about 115 days.
pub const DURATION: f64 = 1e7;
/// Species speeds, metres per second.
pub const SPEED: (f64, f64) = (1e-3, 1e5);
/// A positive species radius, metres (0 is a point robot).
pub const RADIUS: (f64, f64) = (1e-3, 1e4);
/// Trait amounts a species has or a task requires.
pub const TRAIT: f64 = 1e12;
/// Solver times (`time_limit`, `improve`), seconds: about 31 years.
pub const SECONDS: f64 = 1e9;

/// Seconds per time step of the baselines (`--step`): at least a
/// millisecond, so that no step rounds to zero (a solver time is held to
/// the nanosecond) and a step added to a clock of 1e11 s (a makespan over
/// thousands of the longest tasks) still moves it.
pub const STEP: (f64, f64) = (1e-3, SECONDS);

pub use crate::geometry::num;

/// A solver time or step outside its range.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum RangeError {
    /// A baseline step outside [`STEP`].
    #[error("{} is not a step between {} and {} seconds (a smaller step would round to zero)", num(*.0), num(STEP.0), num(STEP.1))]
    Step(f64),
    /// A solver time not above 0 or above [`SECONDS`].
    #[error("{} is not a number of seconds above 0 and at most {}", num(*.0), num(SECONDS))]
    Seconds(f64),
}

/// `v` seconds as a baseline step: within [`STEP`].
pub fn step(v: f64) -> Result<f64, RangeError> {
    match v.is_finite() && (STEP.0..=STEP.1).contains(&v) {
        true => Ok(v),
        false => Err(RangeError::Step(v)),
    }
}

/// `v` seconds as a solver time (a time limit, an improvement budget):
/// above 0 and at most [`SECONDS`].
pub fn solver_seconds(v: f64) -> Result<std::time::Duration, RangeError> {
    match v.is_finite() && v > 0.0 && v <= SECONDS {
        true => Ok(std::time::Duration::from_secs_f64(v)),
        false => Err(RangeError::Seconds(v)),
    }
}

/// Why `v` is outside `[min, max]`, in words (`what` names it), or None.
/// With `positive`, 0 is outside even when `min` is 0, and with
/// `zero_ok`, 0 is inside even when `min` is above it.
pub(crate) fn out_of_range(
    v: f64,
    what: &str,
    (min, max): (f64, f64),
    positive: bool,
    zero_ok: bool,
) -> Option<String> {
    if !v.is_finite() {
        return Some(format!("{what} is not a finite number"));
    }
    if zero_ok && v == 0.0 {
        return None;
    }
    if positive && v <= 0.0 {
        return Some(format!("{what} is {}; it must be greater than 0", num(v)));
    }
    if v < 0.0 && min >= 0.0 {
        return Some(format!("{what} is {}; it must not be negative", num(v)));
    }
    if v < min || v > max {
        let zero = if zero_ok { "0 or " } else { "" };
        return Some(format!(
            "{what} is {}; it must be {zero}between {} and {}",
            num(v),
            num(min),
            num(max)
        ));
    }
    None
}
