//! The problem's `solver` options: alpha, algorithm and planner names, and
//! limits.

use super::{Checker, root};
use crate::names::UnknownName;
use crate::problem::diagnostic::Diagnostic;
use crate::problem::file::SolverSpec;
use crate::problem::{Algorithm, PlannerKind, ranges};

/// Checks the `solver` options a problem file carries.
pub(super) fn solver(c: &mut Checker, s: &SolverSpec) {
    let path = root().key("solver");
    if let Some(a) = s.alpha {
        if !(0.0..=1.0).contains(&a) {
            c.error(
                Diagnostic::error(
                    path.key("alpha"),
                    format!("alpha is {}; it must lie in [0, 1]", ranges::num(a)),
                )
                .help("alpha = 0 searches on APR alone, alpha = 1 on NSQ alone"),
            );
        }
    }
    // Parsed with the types every later layer uses, so the names accepted
    // here are exactly those the solver knows.
    let unknown = [
        (
            "algorithm",
            s.algorithm
                .as_deref()
                .map(|a| a.parse::<Algorithm>().map(drop)),
        ),
        (
            "planner",
            s.planner
                .as_deref()
                .map(|p| p.parse::<PlannerKind>().map(drop)),
        ),
    ];
    for (key, parsed) in unknown {
        if let Some(Err(UnknownName { given, known, .. })) = parsed {
            c.error(
                Diagnostic::error(path.key(key), format!("unknown {key} \"{given}\""))
                    .help(format!("known: {}", known.join(", "))),
            );
        }
    }
    if let Some(t) = s.time_limit {
        c.number(
            t,
            path.key("time_limit"),
            "solver",
            "time_limit",
            (true, ranges::SECONDS),
        );
    }
    if let Some(t) = s.improve {
        c.number(
            t,
            path.key("improve"),
            "solver",
            "improve",
            (true, ranges::SECONDS),
        );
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
