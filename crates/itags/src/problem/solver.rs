//! The solver choices a problem file (and the command line) names: which
//! algorithm and which motion planner. Typed here, in the problem layer,
//! because validation checks the names and every layer above uses them.

use strum::{Display, EnumIter, EnumString, IntoStaticStr};

use crate::names::{UnknownName, serde_by_name, unknown};

/// Which algorithm solves a problem.
///
/// ```
/// use itags::problem::Algorithm;
/// assert_eq!("sequential".parse::<Algorithm>(), Ok(Algorithm::Sequential));
/// assert_eq!("cts".parse::<Algorithm>(), Ok(Algorithm::Ccf)); // CCF's later name
/// assert_eq!(Algorithm::Cfla2.to_string(), "cfla2");
/// let e = "rrt".parse::<Algorithm>().unwrap_err();
/// assert_eq!(e.to_string(), "unknown algorithm \"rrt\"; known: itags, sequential, exact, cfla, cfla2, ccf");
/// ```
#[derive(
    Clone,
    Copy,
    Debug,
    PartialEq,
    Eq,
    Hash,
    PartialOrd,
    Ord,
    Display,
    EnumIter,
    EnumString,
    IntoStaticStr,
)]
#[strum(parse_err_ty = UnknownName, parse_err_fn = unknown_algorithm)]
pub enum Algorithm {
    /// ITAGS: every child is scheduled; TETAQ guides the search and
    /// infeasible allocations are pruned as they appear.
    #[strum(serialize = "itags")]
    Itags,
    /// ITAGS_S, the paper's sequential baseline: search on APR alone until
    /// the traits are met, then schedule; if that fails, search on.
    #[strum(serialize = "sequential")]
    Sequential,
    /// A proven optimum for small problems: branch and bound over task
    /// orders and coalitions, from ITAGS's solution.
    #[strum(serialize = "exact")]
    Exact,
    /// The CFLA baseline (Ramchurn et al., AAMAS 2010).
    #[strum(serialize = "cfla")]
    Cfla,
    /// The CFLA2 baseline (Capezzuto et al., EUMAS 2020).
    #[strum(serialize = "cfla2")]
    Cfla2,
    /// The CCF baseline (Capezzuto et al., EUMAS 2020; later called CTS).
    #[strum(to_string = "ccf", serialize = "cts")]
    Ccf,
}

fn unknown_algorithm(s: &str) -> UnknownName {
    unknown::<Algorithm>("algorithm", s)
}

impl Algorithm {
    /// The name in files and on the command line.
    pub fn name(self) -> &'static str {
        self.into()
    }

    /// Whether this is one of the time-stepped baselines (CFLA, CFLA2, CCF)
    /// rather than an allocation search.
    pub fn is_baseline(self) -> bool {
        !matches!(
            self,
            Algorithm::Itags | Algorithm::Sequential | Algorithm::Exact
        )
    }
}

/// Which motion planner answers "how long from a to b for this species".
///
/// ```
/// use itags::problem::PlannerKind;
/// assert_eq!("lazy-prm".parse::<PlannerKind>(), Ok(PlannerKind::LazyPrm));
/// assert_eq!(PlannerKind::Visibility.name(), "visibility");
/// ```
#[derive(
    Clone,
    Copy,
    Debug,
    PartialEq,
    Eq,
    Hash,
    PartialOrd,
    Ord,
    Display,
    EnumIter,
    EnumString,
    IntoStaticStr,
)]
#[strum(parse_err_ty = UnknownName, parse_err_fn = unknown_planner)]
pub enum PlannerKind {
    /// The lazy probabilistic roadmap of the paper (sampled, seeded).
    #[strum(serialize = "lazy-prm")]
    LazyPrm,
    /// Shortest paths on the visibility graph of the obstacles' corners
    /// (exact for polygonal maps).
    #[strum(serialize = "visibility")]
    Visibility,
    /// The straight segment, or no path when it is blocked.
    #[strum(serialize = "straight")]
    Straight,
}

fn unknown_planner(s: &str) -> UnknownName {
    unknown::<PlannerKind>("planner", s)
}

impl PlannerKind {
    /// The name in files and on the command line.
    pub fn name(self) -> &'static str {
        self.into()
    }
}

serde_by_name!(Algorithm);
serde_by_name!(PlannerKind);

/// The solver options a problem file carries (its `solver` object), typed;
/// command-line flags override them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SolverDefaults {
    /// Weight of NSQ in TETAQ.
    pub alpha: Option<f64>,
    /// The algorithm to run.
    pub algorithm: Option<Algorithm>,
    /// The motion planner.
    pub planner: Option<PlannerKind>,
    /// Wall-time limit.
    pub time_limit: Option<std::time::Duration>,
    /// Limit on expanded search nodes.
    pub node_limit: Option<u64>,
    /// Limit on search nodes held in the open list.
    pub open_limit: Option<u64>,
    /// Time to keep improving the first solution.
    pub improve: Option<std::time::Duration>,
    /// Seed of every random choice.
    pub seed: Option<u64>,
}

impl SolverDefaults {
    /// The planner and seed of a motion query or a schedule: those given,
    /// else these, else the visibility planner and seed 0 (`itags path`,
    /// `itags schedule` and their Python twins).
    pub fn motion(&self, planner: Option<PlannerKind>, seed: Option<u64>) -> (PlannerKind, u64) {
        (
            planner.or(self.planner).unwrap_or(PlannerKind::Visibility),
            seed.or(self.seed).unwrap_or(0),
        )
    }

    /// The typed form of a validated `solver` object: validation parsed its
    /// names with these same types, so they parse here.
    pub(crate) fn from_spec(spec: &super::file::SolverSpec) -> SolverDefaults {
        SolverDefaults {
            alpha: spec.alpha,
            algorithm: spec.algorithm.as_deref().and_then(|a| a.parse().ok()),
            planner: spec.planner.as_deref().and_then(|p| p.parse().ok()),
            // A limit too long for a Duration is no limit in practice.
            time_limit: spec.time_limit.map(|t| {
                std::time::Duration::try_from_secs_f64(t).unwrap_or(std::time::Duration::MAX)
            }),
            node_limit: spec.node_limit,
            open_limit: spec.open_limit,
            improve: spec.improve.map(|t| {
                std::time::Duration::try_from_secs_f64(t).unwrap_or(std::time::Duration::MAX)
            }),
            seed: spec.seed,
        }
    }
}
