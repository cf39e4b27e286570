//! The problem's `solver` options: alpha, algorithm and planner names, and
//! limits.

use super::{root, Checker};
use crate::problem::diagnostic::Diagnostic;
use crate::problem::file::SolverSpec;

/// Algorithms a problem's `solver` options may name.
pub const ALGORITHMS: &[&str] = &["itags", "sequential", "cfla", "cfla2", "ccf"];
/// Motion planners a problem's `solver` options may name.
pub const PLANNERS: &[&str] = &["lazy-prm", "visibility", "straight"];

/// Checks the `solver` options a problem file carries.
pub(super) fn solver(c: &mut Checker, s: &SolverSpec) {
    let path = root().key("solver");
    if let Some(a) = s.alpha {
        if !(0.0..=1.0).contains(&a) {
            c.error(
                Diagnostic::error(
                    path.key("alpha"),
                    format!("alpha is {a}; it must lie in [0, 1]"),
                )
                .help("alpha = 0 searches on APR alone, alpha = 1 on NSQ alone"),
            );
        }
    }
    for (key, value, known) in [
        ("algorithm", &s.algorithm, ALGORITHMS),
        ("planner", &s.planner, PLANNERS),
    ] {
        if let Some(v) = value {
            if !known.contains(&v.as_str()) {
                c.error(
                    Diagnostic::error(path.key(key), format!("unknown {key} \"{v}\""))
                        .help(format!("known: {}", known.join(", "))),
                );
            }
        }
    }
    if let Some(t) = s.time_limit {
        c.number(t, path.key("time_limit"), "solver", "time_limit", true);
    }
    for (key, v) in [("node_limit", s.node_limit), ("open_limit", s.open_limit)] {
        if v == Some(0) {
            c.error(Diagnostic::error(
                path.key(key),
                format!("{key} is 0; it must be at least 1"),
            ));
        }
    }
}
