//! Problem generators and map generators.
//!
//! [`icra2021`] is the paper's emergency-response domain, [`emergency`] a
//! richer one of this project's; both are set on a [`MapKind`]: a generated
//! map or a RoboCup Rescue map file with its scenario. [`mrta`] is a small
//! multi-robot benchmark with MILP-proven optima (0/1 skills, an open grid,
//! optionally a return to a depot). [`random`] makes random valid problems
//! for tests and benchmarks, [`maps`] the generated maps, [`indoor`]
//! synthetic occupancy grids written as ROS maps. [`import`] reads
//! problems written for other tools.

mod build;
pub mod emergency;
pub mod icra2021;
pub mod import;
pub mod indoor;
mod map_kind;
pub mod maps;
pub mod mrta;
pub mod random;
mod sites;

pub use map_kind::{MapKind, MapKindError, RobocupMapFile, rebase_map_file};

use std::ops::RangeInclusive;

use strum::{Display, EnumIter, EnumString, IntoStaticStr};

use crate::names::{UnknownName, unknown};
use crate::problem::file::ProblemFile;

/// The problem domains, by name.
///
/// ```
/// use itags::domain::Domain;
/// assert_eq!("emergency".parse::<Domain>(), Ok(Domain::Emergency));
/// assert!("warehouse".parse::<Domain>().unwrap_err().to_string().contains("icra2021, emergency, mrta"));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Display, EnumIter, EnumString, IntoStaticStr)]
#[strum(parse_err_ty = UnknownName, parse_err_fn = unknown_domain)]
pub enum Domain {
    /// The paper's emergency-response problems ([`icra2021`]).
    #[strum(serialize = "icra2021")]
    Icra2021,
    /// This project's richer emergency domain ([`emergency`]).
    #[strum(serialize = "emergency")]
    Emergency,
    /// The small skill-based benchmark ([`mrta`]).
    #[strum(serialize = "mrta")]
    Mrta,
}

fn unknown_domain(s: &str) -> UnknownName {
    unknown::<Domain>("domain", s)
}

/// A problem generator chosen by name, as on a command line.
///
/// ```
/// use itags::domain::{Domain, Generator, MapKind};
/// let g = Generator::new(Domain::Emergency, Some(6..=6), None, MapKind::City);
/// assert_eq!(g.generate(3).robots.len(), 6);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub enum Generator {
    /// The paper's generator.
    Icra2021(icra2021::Icra2021),
    /// The emergency domain's generator.
    Emergency(emergency::Emergency),
    /// The skill benchmark's generator.
    Mrta(mrta::Mrta),
}

/// How many times a generated problem on a RoboCup map is drawn again when
/// some task of it cannot be met by the robots that can reach it (see
/// [`motion::unreachable`](crate::motion::unreachable)).
pub const REDRAWS: u64 = 20;

/// Mixed into the seed of a problem drawn again.
const REDRAW_SALT: u64 = 0x9e37_79b9_7f4a_7c15;

/// The problem for `seed` on `map`, made by `draw`. On a RoboCup map, whose
/// road network may fall apart into pieces a ground robot cannot leave, a
/// problem in which some task cannot be met by the robots that can reach it
/// is drawn again from a seed derived from `seed` (keeping its name), up to
/// [`REDRAWS`] times, so that what is generated can be solved. A problem
/// that can be solved the first time is unchanged, and so is every problem
/// on a generated map.
pub(crate) fn redrawn(map: &MapKind, seed: u64, draw: impl Fn(u64) -> ProblemFile) -> ProblemFile {
    let mut file = draw(seed);
    if !matches!(map, MapKind::Robocup(_)) {
        return file;
    }
    for k in 1..=REDRAWS {
        if solvable(&file) {
            break;
        }
        let name = std::mem::take(&mut file.name);
        file = draw(seed ^ REDRAW_SALT.wrapping_mul(k));
        file.name = name;
    }
    file
}

/// Whether every task of `file` can be met by the robots that can reach it
/// (a file that does not load is left for the caller's validation to
/// report).
fn solvable(file: &ProblemFile) -> bool {
    match crate::problem::Problem::from_file(file, None) {
        Ok((problem, _)) => {
            let motion =
                crate::motion::Motion::new(&problem, crate::problem::PlannerKind::Visibility, 0);
            crate::motion::unreachable(&problem, &motion).is_none()
        }
        Err(_) => true,
    }
}

/// Why a generator cannot have its options, or cannot make solvable
/// problems. Options are named by their [`DomainOptions`] field (the
/// Python keyword); [`GeneratorError::spelled`] names them another way.
#[derive(Clone, Debug, PartialEq)]
pub enum GeneratorError {
    /// An option of the mrta domain given for another.
    MrtaOnly(&'static str, Domain),
    /// `roof_survivors` outside [0, 1].
    Share(f64),
    /// `roof_survivors` for a domain other than icra2021.
    RoofsIcra2021Only(Domain),
    /// An icra2021 team smaller than its tasks need (the smallest size given).
    TooFewRobots(usize),
}

impl GeneratorError {
    /// The error with its option named in `name`'s words (`--return-depot`).
    pub fn spelled(&self, name: impl Fn(&str) -> String) -> String {
        let roof = || name("roof_survivors");
        match *self {
            GeneratorError::MrtaOnly(option, domain) => {
                format!("{} is for mrta only, not {domain}", name(option))
            }
            GeneratorError::Share(share) => {
                format!("{}: {share} is not a share between 0 and 1", roof())
            }
            GeneratorError::RoofsIcra2021Only(domain) => {
                let why = match domain {
                    Domain::Emergency => "has roof sites of its own",
                    _ => "has no survivors",
                };
                format!("{} is for icra2021 only ({domain} {why})", roof())
            }
            GeneratorError::TooFewRobots(start) => format!(
                "icra2021 needs at least {} robots: its tasks need up to 4.9 payload, and the first two robots carry 7.5 together (5 when survivors are on roofs); the team size starts at {start}",
                icra2021::MIN_ROBOTS
            ),
        }
    }
}

impl std::fmt::Display for GeneratorError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.spelled(str::to_string))
    }
}

impl std::error::Error for GeneratorError {}

/// The options of one domain, as the flags of `itags generate` and the
/// keywords of `itags.generate` give them; `None` (and `false`) keep the
/// domain's default.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DomainOptions {
    /// icra2021: the share of survivors put on roofs, in [0, 1].
    pub roof_survivors: Option<f64>,
    /// mrta: the number of skills.
    pub skills: Option<usize>,
    /// mrta: random precedence pairs between the tasks.
    pub precedence: Option<usize>,
    /// mrta: the robots end at a second depot.
    pub return_depot: bool,
}

impl Generator {
    /// The generator of `domain` with its default sizes, save those given.
    /// `map` is ignored for [`Domain::Mrta`], whose map is always open.
    pub fn new(
        domain: Domain,
        robots: Option<RangeInclusive<usize>>,
        tasks: Option<RangeInclusive<usize>>,
        map: MapKind,
    ) -> Generator {
        match domain {
            Domain::Icra2021 => {
                let d = icra2021::Icra2021::default();
                Generator::Icra2021(icra2021::Icra2021 {
                    robots: robots.unwrap_or(d.robots),
                    tasks: tasks.unwrap_or(d.tasks),
                    map,
                    ..d
                })
            }
            Domain::Emergency => {
                let d = emergency::Emergency::default();
                Generator::Emergency(emergency::Emergency {
                    robots: robots.unwrap_or(d.robots),
                    tasks: tasks.unwrap_or(d.tasks),
                    map,
                })
            }
            Domain::Mrta => {
                let d = mrta::Mrta::default();
                Generator::Mrta(mrta::Mrta {
                    robots: robots.unwrap_or(d.robots),
                    tasks: tasks.unwrap_or(d.tasks),
                    ..d
                })
            }
        }
    }

    /// Whether every problem this generator makes can be solved; why not,
    /// naming the size to change.
    ///
    /// ```
    /// use itags::domain::{Domain, Generator, MapKind};
    /// let g = Generator::new(Domain::Icra2021, Some(1..=4), None, MapKind::Blocks);
    /// assert!(g.check().unwrap_err().to_string().contains("at least 2 robots"));
    /// ```
    pub fn check(&self) -> Result<(), GeneratorError> {
        match self {
            Generator::Icra2021(g) if *g.robots.start() < icra2021::MIN_ROBOTS => {
                Err(GeneratorError::TooFewRobots(*g.robots.start()))
            }
            _ => Ok(()),
        }
    }

    /// This generator with the options of its domain set. An option given
    /// for another domain is an error naming it (by its [`DomainOptions`]
    /// field; [`GeneratorError::spelled`] names it a front end's way), as
    /// is a share of roof survivors outside [0, 1].
    ///
    /// ```
    /// use itags::domain::{Domain, DomainOptions, Generator, MapKind};
    /// let g = Generator::new(Domain::Mrta, None, None, MapKind::Blocks);
    /// let o = DomainOptions { skills: Some(5), ..DomainOptions::default() };
    /// let Generator::Mrta(m) = g.clone().with_options(&o).unwrap() else { panic!() };
    /// assert_eq!(m.skills, 5);
    /// let o = DomainOptions { roof_survivors: Some(0.5), ..DomainOptions::default() };
    /// let e = g.with_options(&o).unwrap_err();
    /// assert_eq!(e.to_string(), "roof_survivors is for icra2021 only (mrta has no survivors)");
    /// assert_eq!(e.spelled(|o| format!("--{o}")), "--roof_survivors is for icra2021 only (mrta has no survivors)");
    /// ```
    pub fn with_options(self, options: &DomainOptions) -> Result<Generator, GeneratorError> {
        let domain = self.domain();
        let mrta_only = [
            ("skills", options.skills.is_some()),
            ("precedence", options.precedence.is_some()),
            ("return_depot", options.return_depot),
        ];
        if domain != Domain::Mrta {
            if let Some(&(option, _)) = mrta_only.iter().find(|(_, given)| *given) {
                return Err(GeneratorError::MrtaOnly(option, domain));
            }
        }
        match (self, options.roof_survivors) {
            (_, Some(share)) if !(0.0..=1.0).contains(&share) => Err(GeneratorError::Share(share)),
            (Generator::Icra2021(g), Some(share)) => Ok(Generator::Icra2021(icra2021::Icra2021 {
                roof_survivors: share,
                ..g
            })),
            (Generator::Emergency(_), Some(_)) | (Generator::Mrta(_), Some(_)) => {
                Err(GeneratorError::RoofsIcra2021Only(domain))
            }
            (Generator::Mrta(g), None) => Ok(Generator::Mrta(mrta::Mrta {
                skills: options.skills.unwrap_or(g.skills),
                precedence: options.precedence.unwrap_or(g.precedence),
                return_depot: options.return_depot,
                ..g
            })),
            (g, None) => Ok(g),
        }
    }

    /// The domain this generator makes problems of.
    pub fn domain(&self) -> Domain {
        match self {
            Generator::Icra2021(_) => Domain::Icra2021,
            Generator::Emergency(_) => Domain::Emergency,
            Generator::Mrta(_) => Domain::Mrta,
        }
    }

    /// The problem for `seed`.
    pub fn generate(&self, seed: u64) -> ProblemFile {
        match self {
            Generator::Icra2021(g) => g.generate(seed),
            Generator::Emergency(g) => g.generate(seed),
            Generator::Mrta(g) => g.generate(seed),
        }
    }
}
