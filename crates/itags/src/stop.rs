//! Stopping a run early: [`Cancel`], a flag another thread raises, and
//! `Deadline`, the one test every loop that cuts work short asks (the time
//! limit or a raised flag).

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// A flag that stops a solve from another thread: clone it into the
/// options, raise it with [`Cancel::cancel`] (a Ctrl-C handler, a cancelled
/// action goal), and the run returns soon after as if a limit had ended
/// it: status `limit` with a reason that starts with "cancelled", or, when
/// a solution was already found (while improving it), that solution with
/// `stopped_by` saying so. Clones share one flag; a flag once raised stays
/// raised.
///
/// It changes nothing else: a run that is never cancelled gives the same
/// result with or without one, and it is never written to any output. Two
/// `Cancel`s are equal when they are the same flag.
///
/// ```
/// use std::time::Duration;
/// use itags::domain::icra2021::Icra2021;
/// use itags::{solve, verify, Cancel, Problem, SolveOptions, Status};
/// let (problem, _) = Problem::from_file(&Icra2021::large().generate(1), None)?;
/// let cancel = Cancel::new();
/// let options = SolveOptions {
///     // Improve for an hour: only the cancel ends it.
///     improve: Some(Duration::from_secs(3600)),
///     cancel: Some(cancel.clone()),
///     ..SolveOptions::from_problem(&problem)
/// };
/// let outcome = std::thread::scope(|s| {
///     let run = s.spawn(|| solve(&problem, options));
///     std::thread::sleep(Duration::from_millis(100));
///     cancel.cancel();
///     run.join().unwrap()
/// });
/// match outcome.status {
///     Status::Limit => assert!(outcome.reason.unwrap().starts_with("cancelled")),
///     _ => {
///         assert_eq!(outcome.status, Status::Solved);
///         assert!(outcome.stats.stopped_by.unwrap().starts_with("cancelled"));
///         assert!(verify(&problem, &outcome.solution).is_empty());
///     }
/// }
/// # Ok::<(), itags::Report>(())
/// ```
#[derive(Clone, Debug, Default)]
pub struct Cancel(Arc<AtomicBool>);

impl Cancel {
    /// A flag not raised.
    pub fn new() -> Cancel {
        Cancel::default()
    }

    /// Raises the flag: every run that holds a clone stops at its next
    /// check.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Release);
    }

    /// Whether the flag was raised.
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Acquire)
    }
}

impl PartialEq for Cancel {
    fn eq(&self, other: &Cancel) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

impl Eq for Cancel {}

/// The reason a run gives when a raised [`Cancel`] ends it.
pub(crate) const CANCELLED: &str = "cancelled by the caller";

/// When work is cut short: at an instant (a time limit, an improvement
/// budget's end), when a [`Cancel`] is raised, both, or never (default).
#[derive(Clone, Debug, Default)]
pub(crate) struct Deadline {
    at: Option<Instant>,
    cancel: Option<Cancel>,
}

impl Deadline {
    /// At `at` (None: no instant), or when `cancel` is raised.
    pub(crate) fn new(at: Option<Instant>, cancel: Option<Cancel>) -> Deadline {
        Deadline { at, cancel }
    }

    /// `limit` after `clock` (None, or too far to be an instant: no
    /// instant), or when `cancel` is raised.
    pub(crate) fn after(clock: Instant, limit: Option<Duration>, cancel: Option<&Cancel>) -> Self {
        Deadline::new(limit.and_then(|l| clock.checked_add(l)), cancel.cloned())
    }

    /// Whether the work should stop: the flag is raised or the instant has
    /// come.
    pub(crate) fn passed(&self) -> bool {
        self.cancelled() || self.at.is_some_and(|d| Instant::now() >= d)
    }

    /// Whether the flag is raised.
    pub(crate) fn cancelled(&self) -> bool {
        self.cancel.as_ref().is_some_and(Cancel::is_cancelled)
    }

    /// The flag, if any.
    pub(crate) fn cancel(&self) -> Option<Cancel> {
        self.cancel.clone()
    }

    /// The instant, if any.
    pub(crate) fn at(&self) -> Option<Instant> {
        self.at
    }

    /// The same flag, at the earlier of this instant and `at`.
    pub(crate) fn until(&self, at: Instant) -> Deadline {
        let at = self.at.map_or(at, |l| l.min(at));
        Deadline::new(Some(at), self.cancel.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_deadline_passes_at_its_instant_or_when_cancelled() {
        let now = Instant::now();
        assert!(!Deadline::default().passed());
        assert!(Deadline::new(Some(now), None).passed());
        let cancel = Cancel::new();
        let d = Deadline::after(now, Some(Duration::from_secs(3600)), Some(&cancel));
        assert!(!d.passed() && !d.cancelled());
        cancel.cancel();
        assert!(d.passed() && d.cancelled());
        let later = now + Duration::from_secs(10);
        assert_eq!(d.until(later).at(), Some(later));
        assert_eq!(Deadline::new(Some(now), None).until(later).at(), Some(now));
        assert!(d.until(later).cancelled());
    }
}
